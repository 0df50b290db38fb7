// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// Gaze scripts against behaviour-spec 2.1-2.8: the single shift reproduced
// to the bit by a one-target script, every frame of random scripts against
// the independent reference (reference_script.h), oblique shifts worked out
// by hand, continuity at every onset and retarget, the gaze on target once
// landed, the eye inside its ellipse, exact zero pitch for yaw-only scripts,
// length, target_index, mirror symmetry and frames independent of how they
// are asked for.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "gtest/gtest.h"
#include "headeye/model/frame.h"
#include "headeye/model/plan.h"
#include "headeye/model/script.h"
#include "model/internal/pitch.h"
#include "tests/model/model_test_util.h"
#include "tests/model/reference_model.h"
#include "tests/model/reference_script.h"
#include "tests/model/script_test_util.h"
#include "tests/support/tolerance.h"

namespace headeye {
namespace {

using ::headeye::testing::FramesIdentical;
using ::headeye::testing::HandG;
using ::headeye::testing::kLockDeg;
using ::headeye::testing::Near;
using ::headeye::testing::PlanOf;
using ::headeye::testing::RandomScript;
using ::headeye::testing::Request;
using ::headeye::testing::SameBits;
using ::headeye::testing::ScriptDataOf;
using ::headeye::testing::TestRandom;
namespace ref = ::headeye::testing::reference;

// Every mode; the reference (reference_script.h) covers the first two,
// script_natural_test.cc NATURAL's own properties.
const SynthesisMode kModes[] = {SynthesisMode::kGazeLocked,
                                SynthesisMode::kPaper, SynthesisMode::kNatural};
const SynthesisMode kReferenceModes[] = {SynthesisMode::kGazeLocked,
                                         SynthesisMode::kPaper};

GazeScript OneTarget(double yaw, double display_time_s, double fps,
                     SynthesisMode mode) {
  GazeScript s;
  s.targets = {{0.0, yaw, 0.0, display_time_s}};
  s.fps = fps;
  s.mode = mode;
  return s;
}

// --- 2.2: one target from rest is the single shift ---------------------------

TEST(ScriptSingleShiftTest, OneTargetIsSynthesizeToTheBit) {
  std::vector<double> angles;
  for (int x = -90; x <= 90; x += 5) angles.push_back(x);
  for (double x : {-77.7, -0.25, 1e-6, 12.345, 61.3, 89.999}) {
    angles.push_back(x);
  }
  for (SynthesisMode mode : kModes) {
    for (double x : angles) {
      for (double t : {0.3, 0.5, 0.75, 1.0, 1.3, 2.0, 3.7, 60.0}) {
        for (double fps : {24.0, 29.97, 60.0, 1000.0}) {
          if (t == 60.0 && fps == 1000.0) continue;  // 60,001 frames; below.
          const GazePlan single = PlanOf(Request(x, t, fps, mode));
          const internal::ScriptPlanData script =
              ScriptDataOf(OneTarget(x, t, fps, mode));
          SCOPED_TRACE(::testing::Message()
                       << SynthesisModeName(mode) << " X=" << x << " T=" << t
                       << " fps=" << fps);
          ASSERT_EQ(script.frame_count, single.frame_count);
          ASSERT_EQ(script.end_time_s, single.end_time_s);
          for (uint32_t i = 0; i < single.frame_count; ++i) {
            // Every field, the new ones 0, to the bit.
            ASSERT_TRUE(FramesIdentical(EvaluateScriptFrame(script, i),
                                        EvaluateFrame(single, i)));
          }
        }
      }
    }
  }
}

TEST(ScriptSingleShiftTest, LongClipAndDefaultDisplayTime) {
  for (SynthesisMode mode : kModes) {
    // 60 s at 1000 fps: mostly the hold, every frame still the same.
    const GazePlan single = PlanOf(Request(-42.0, 60.0, 1000.0, mode));
    const internal::ScriptPlanData script =
        ScriptDataOf(OneTarget(-42.0, 60.0, 1000.0, mode));
    ASSERT_EQ(script.frame_count, single.frame_count);
    for (uint32_t i = 0; i < single.frame_count; i += 7) {
      ASSERT_TRUE(FramesIdentical(EvaluateScriptFrame(script, i),
                                  EvaluateFrame(single, i)));
    }
    // display_time_s = 0 on the only (last) target is 2.0 s.
    const GazePlan two = PlanOf(Request(33.0, 2.0, 60.0, mode));
    const internal::ScriptPlanData zero =
        ScriptDataOf(OneTarget(33.0, 0.0, 60.0, mode));
    ASSERT_EQ(zero.frame_count, two.frame_count);
    for (uint32_t i = 0; i < two.frame_count; ++i) {
      ASSERT_TRUE(
          FramesIdentical(EvaluateScriptFrame(zero, i), EvaluateFrame(two, i)));
    }
  }
}

// --- Random scripts against the reference ------------------------------------

std::vector<ref::Target> RefTargets(const GazeScript& s) {
  std::vector<ref::Target> out;
  for (const GazeTarget& t : s.targets) {
    out.push_back({t.onset_s, t.yaw_deg, t.pitch_deg, t.display_time_s});
  }
  return out;
}
ref::Pose RefStart(const GazeScript& s) {
  return {s.start.head_yaw_deg, s.start.head_pitch_deg, s.start.eye_yaw_deg,
          s.start.eye_pitch_deg};
}

TEST(ScriptReferenceTest, EveryFrameMatchesTheReference) {
  for (SynthesisMode mode : kReferenceModes) {
    const bool paper = mode == SynthesisMode::kPaper;
    for (uint64_t seed = 1; seed <= 24; ++seed) {
      const GazeScript s =
          RandomScript(seed, 8, 0.05, 2.5, seed % 4 != 0, mode, 120.0);
      SCOPED_TRACE(::testing::Message()
                   << SynthesisModeName(mode) << " seed " << seed);
      const internal::ScriptPlanData plan = ScriptDataOf(s);
      const auto targets = RefTargets(s);
      const ref::Pose start = RefStart(s);
      const double end = ref::ImpliedEnd(targets, start, paper);
      ASSERT_NEAR(plan.end_time_s, end, 1e-12);
      ASSERT_EQ(plan.frame_count,
                static_cast<uint32_t>(std::ceil(end * s.fps - 1e-9) + 1));
      for (uint32_t i = 0; i < plan.frame_count; ++i) {
        const Frame f = EvaluateScriptFrame(plan, i);
        const ref::ScriptSample e =
            ref::ScriptAt(targets, start, paper, i / s.fps);
        const std::string at = "frame " + std::to_string(i);
        ASSERT_TRUE(Near(f.head_yaw_deg, e.pose.head_yaw, kLockDeg, at));
        ASSERT_TRUE(Near(f.head_pitch_deg, e.pose.head_pitch, kLockDeg, at));
        ASSERT_TRUE(Near(f.eye_yaw_deg, e.pose.eye_yaw, kLockDeg, at));
        ASSERT_TRUE(Near(f.eye_pitch_deg, e.pose.eye_pitch, kLockDeg, at));
        ASSERT_TRUE(Near(f.gaze_yaw_deg, e.pose.head_yaw + e.pose.eye_yaw,
                         kLockDeg, at));
        ASSERT_TRUE(Near(f.gaze_pitch_deg, e.pose.head_pitch + e.pose.eye_pitch,
                         kLockDeg, at));
        ASSERT_EQ(static_cast<int>(f.eye_phase), e.eye_phase) << at;
        ASSERT_EQ(static_cast<int>(f.head_phase), e.head_phase) << at;
        ASSERT_EQ(f.target_index, e.target_index) << at;  // 2.7
        ASSERT_EQ(f.eyelid_closure, 0.0) << at;           // blinks off
      }
    }
  }
}

// --- Worked by hand: an oblique shift from rest ------------------------------
//
// Target (30, 40) at T = 2.0: A = 50, theta^E_2 = 0.24*50 + 27.18 = 39.18,
// theta^E_3 = -0.08*50 + 24.12 = 20.12, theta^H_2 = 0.58*50 + 1.56 = 30.56;
// r = 30.56 / (39.18 - 20.12 + 30.56) = 30.56 / 49.62. Eye onset 14.02/30 s,
// saccade 9.88/30 s, head onset 21.5/30 s, head movement 22.18/30 s.

constexpr double kR = 30.56 / 49.62;

GazeScript Oblique(SynthesisMode mode) {
  GazeScript s;
  s.targets = {{0.0, 30.0, 40.0, 2.0}};
  s.fps = 30.0;
  s.mode = mode;
  return s;
}

TEST(ScriptObliqueTest, GazeLockedByHand) {
  const internal::ScriptPlanData plan =
      ScriptDataOf(Oblique(SynthesisMode::kGazeLocked));
  ASSERT_EQ(plan.shifts.size(), 1u);
  EXPECT_NEAR(plan.shifts[0].amplitude_deg, 50.0, 1e-12);
  EXPECT_NEAR(plan.shifts[0].head_share, kR, 1e-12);
  // Mid-saccade, before the head moves: the eye carries the desired gaze.
  const double t_mid = (14.02 + 0.5 * 9.88) / 30.0;
  const double g = HandG(0.5, 1.21, 0.07);
  Frame f = EvaluateScriptAt(plan, t_mid);
  EXPECT_EQ(f.eye_phase, EyePhase::kSaccade);
  EXPECT_EQ(f.head_phase, HeadPhase::kLatency);
  EXPECT_NEAR(f.eye_yaw_deg, 30.0 * g, 1e-9);
  EXPECT_NEAR(f.eye_pitch_deg, 40.0 * g, 1e-9);
  EXPECT_EQ(f.head_yaw_deg, 0.0);
  EXPECT_EQ(f.head_pitch_deg, 0.0);
  // Halfway through the head's movement: head = r * target * g_H (yaw),
  // 0.6 r * target * g_H (pitch); gaze on target (VOR gain 1).
  const double t_head = (21.5 + 0.5 * 22.18) / 30.0;
  const double gh = HandG(0.5, -0.19, 1.08);
  f = EvaluateScriptAt(plan, t_head);
  EXPECT_EQ(f.eye_phase, EyePhase::kVor);
  EXPECT_NEAR(f.head_yaw_deg, kR * 30.0 * gh, 1e-9);
  EXPECT_NEAR(f.head_pitch_deg, 0.6 * kR * 40.0 * gh, 1e-9);
  EXPECT_NEAR(f.gaze_yaw_deg, 30.0, 1e-9);
  EXPECT_NEAR(f.gaze_pitch_deg, 40.0, 1e-9);
  // At the end: head r * 30 = 18.48 and 0.6 r * 40 = 14.78, eye the rest.
  f = EvaluateScriptFrame(plan, plan.frame_count - 1);
  EXPECT_EQ(f.eye_phase, EyePhase::kFixation);
  EXPECT_NEAR(f.head_yaw_deg, kR * 30.0, 1e-9);
  EXPECT_NEAR(f.head_pitch_deg, 0.6 * kR * 40.0, 1e-9);
  EXPECT_NEAR(f.eye_yaw_deg, 30.0 - kR * 30.0, 1e-9);
  EXPECT_NEAR(f.eye_pitch_deg, 40.0 - 0.6 * kR * 40.0, 1e-9);
}

TEST(ScriptObliqueTest, PaperByHand) {
  const internal::ScriptPlanData plan =
      ScriptDataOf(Oblique(SynthesisMode::kPaper));
  // The paper's curves at A = 50 along (0.6, 0.8).
  const Frame f = EvaluateScriptFrame(plan, plan.frame_count - 1);
  EXPECT_NEAR(f.eye_yaw_deg, 0.6 * (39.18 - 20.12), 1e-9);
  EXPECT_NEAR(f.eye_pitch_deg, 0.8 * (39.18 - 20.12), 1e-9);
  EXPECT_NEAR(f.head_yaw_deg, 0.6 * 30.56, 1e-9);
  EXPECT_NEAR(f.head_pitch_deg, 0.8 * 30.56, 1e-9);
  // Mid-saccade: 0.8 * theta^E_2 * g(0.5) in pitch.
  const double t_mid = (14.02 + 0.5 * 9.88) / 30.0;
  EXPECT_NEAR(EvaluateScriptAt(plan, t_mid).eye_pitch_deg,
              0.8 * 39.18 * HandG(0.5, 1.21, 0.07), 1e-9);
}

// The vertical range: from the head pitched down 40, a target 60 up asks the
// eye for more than 40 degrees of pitch; it stops on the ellipse's top.
TEST(ScriptVerticalRangeTest, EyeStopsAtTheVerticalSemiAxis) {
  GazeScript s;
  s.start.head_pitch_deg = -40.0;
  s.targets = {{0.0, 0.0, 60.0, 2.0}};
  s.fps = 60.0;
  const internal::ScriptPlanData plan = ScriptDataOf(s);
  ASSERT_EQ(plan.shifts[0].table_amplitude_deg, 90.0);  // |Delta| = 100.
  const Frame f = EvaluateScriptFrame(plan, plan.frame_count - 1);
  // r at A = 90, T = 2: 53.76 / (48.78 - 16.92 + 53.76).
  const double r = 53.76 / 85.62;
  EXPECT_NEAR(f.head_pitch_deg, -40.0 + 0.6 * r * 100.0, 1e-9);
  EXPECT_NEAR(f.eye_pitch_deg, 40.0, 1e-12);
  EXPECT_EQ(f.eye_yaw_deg, 0.0);
  EXPECT_LT(f.gaze_pitch_deg, 60.0 - 20.0);
}

// --- 2.1 and 2.4 -------------------------------------------------------------

TEST(ScriptStartTest, StartPoseHeldBeforeTheFirstOnset) {
  GazeScript s;
  s.start = {10.0, -5.0, 20.0, 8.0};
  s.targets = {{1.0, -20.0, 10.0, 0.0}};
  s.fps = 50.0;
  const internal::ScriptPlanData plan = ScriptDataOf(s);
  for (uint32_t i = 0; i < 50; ++i) {
    const Frame f = EvaluateScriptFrame(plan, i);
    ASSERT_EQ(f.head_yaw_deg, 10.0);
    ASSERT_EQ(f.head_pitch_deg, -5.0);
    ASSERT_EQ(f.eye_yaw_deg, 20.0);
    ASSERT_EQ(f.eye_pitch_deg, 8.0);
    ASSERT_EQ(f.gaze_yaw_deg, 30.0);
    ASSERT_EQ(f.gaze_pitch_deg, 3.0);
    ASSERT_EQ(f.eye_phase, EyePhase::kFixation);
    ASSERT_EQ(f.head_phase, HeadPhase::kHold);
    ASSERT_EQ(f.target_index, 0u);
  }
  // Frame 50 is the onset: latency of shift 0, pose unchanged.
  const Frame f = EvaluateScriptFrame(plan, 50);
  EXPECT_EQ(f.eye_phase, EyePhase::kLatency);
  EXPECT_EQ(f.gaze_yaw_deg, 30.0);
}

// Positions are continuous across every onset, retargets included.
TEST(ScriptContinuityTest, ContinuousAtEveryOnset) {
  int mid_shift = 0;
  for (SynthesisMode mode : kModes) {
    for (uint64_t seed = 100; seed < 140; ++seed) {
      const GazeScript s = RandomScript(seed, 12, 0.02, 1.2, true, mode, 60.0);
      const internal::ScriptPlanData plan = ScriptDataOf(s);
      for (size_t k = 1; k < s.targets.size(); ++k) {
        const double onset = s.targets[k].onset_s;
        const Frame before =
            EvaluateScriptAt(plan, std::nextafter(onset, -1e300));
        const Frame at = EvaluateScriptAt(plan, onset);
        const std::string what =
            "seed " + std::to_string(seed) + " onset " + std::to_string(k);
        EXPECT_EQ(before.target_index, k - 1);
        EXPECT_EQ(at.target_index, k);
        for (auto r :
             {Near(at.head_yaw_deg, before.head_yaw_deg, 1e-9, what),
              Near(at.head_pitch_deg, before.head_pitch_deg, 1e-9, what),
              Near(at.eye_yaw_deg, before.eye_yaw_deg, 1e-9, what),
              Near(at.eye_pitch_deg, before.eye_pitch_deg, 1e-9, what),
              Near(at.gaze_yaw_deg, before.gaze_yaw_deg, 1e-9, what),
              Near(at.gaze_pitch_deg, before.gaze_pitch_deg, 1e-9, what)}) {
          EXPECT_TRUE(r);
        }
        // Count the onsets that land while the previous shift still moves.
        if (before.eye_phase == EyePhase::kSaccade ||
            before.head_phase == HeadPhase::kMovement) {
          ++mid_shift;
        }
      }
    }
  }
  EXPECT_GT(mid_shift, 200);  // The test really covers retargets.
}

// A retarget mid-saccade: the new shift starts from where the eye is, and
// GAZE_LOCKED lands on the new target.
TEST(ScriptRetargetTest, MidSaccadeRetargetStartsFromTheCurrentPose) {
  GazeScript s;
  // Shift 0 at T = 0.5: eye onset (0.01*40 + 1.04)/30 = 0.048 s, saccade
  // (0.01*40 + 4.48)/30 = 0.163 s; at 0.15 s the saccade is under way.
  s.targets = {{0.0, 40.0, 0.0, 0.0}, {0.15, -20.0, 15.0, 0.0}};
  s.fps = 1000.0;
  const internal::ScriptPlanData plan = ScriptDataOf(s);
  const Frame mid = EvaluateScriptAt(plan, std::nextafter(0.15, 0.0));
  ASSERT_EQ(mid.eye_phase, EyePhase::kSaccade);
  ASSERT_GT(mid.gaze_yaw_deg, 5.0);
  ASSERT_LT(mid.gaze_yaw_deg, 39.0);
  const ShiftPlan& s1 = plan.shifts[1];
  EXPECT_NEAR(s1.start.eye_yaw_deg, mid.eye_yaw_deg, 1e-9);
  EXPECT_NEAR(s1.start.head_yaw_deg, mid.head_yaw_deg, 1e-9);
  EXPECT_NEAR(s1.delta_yaw_deg, -20.0 - mid.gaze_yaw_deg, 1e-9);
  EXPECT_NEAR(s1.delta_pitch_deg, 15.0, 1e-12);
  const Frame last = EvaluateScriptFrame(plan, plan.frame_count - 1);
  EXPECT_NEAR(last.gaze_yaw_deg, -20.0, 1e-9);
  EXPECT_NEAR(last.gaze_pitch_deg, 15.0, 1e-9);
  // Head ends at h0 + r (target - h0) per axis, 0.6 r in pitch.
  EXPECT_NEAR(
      last.head_yaw_deg,
      s1.start.head_yaw_deg + s1.head_share * (-20.0 - s1.start.head_yaw_deg),
      1e-9);
  EXPECT_NEAR(last.head_pitch_deg, 0.6 * s1.head_share * 15.0, 1e-9);
}

// --- GAZE_LOCKED: on target once landed, eye always inside the range ---------

TEST(ScriptGazeLockedTest, GazeOnEachTargetOnceLandedWhereRangeAllows) {
  int landed = 0, checked_targets = 0;
  for (uint64_t seed = 200; seed < 240; ++seed) {
    const GazeScript s = RandomScript(seed, 10, 0.2, 3.0, true,
                                      SynthesisMode::kGazeLocked, 100.0);
    const internal::ScriptPlanData plan = ScriptDataOf(s);
    std::vector<bool> target_landed(s.targets.size(), false);
    for (uint32_t i = 0; i < plan.frame_count; ++i) {
      const Frame f = EvaluateScriptFrame(plan, i);
      const ShiftPlan& sh = plan.shifts[f.target_index];
      if (f.time_s < sh.onset_s) continue;  // Before the first onset.
      const double tau = f.time_s - sh.onset_s;
      const bool saccade_done = tau >= sh.eye_saccade.end_s;
      const bool eye_free =
          OculomotorRadius(plan.oculomotor_range, f.eye_yaw_deg,
                           f.eye_pitch_deg) < 1.0 - 1e-9;
      if (saccade_done && eye_free) {
        ASSERT_TRUE(Near(f.gaze_yaw_deg, sh.target.yaw_deg, 0.05,
                         "gaze yaw at frame " + std::to_string(i)));
        ASSERT_TRUE(Near(f.gaze_pitch_deg, sh.target.pitch_deg, 0.05,
                         "gaze pitch at frame " + std::to_string(i)));
        // In fact exact up to rounding.
        ASSERT_NEAR(f.gaze_yaw_deg, sh.target.yaw_deg, 1e-9);
        target_landed[f.target_index] = true;
      }
    }
    for (bool b : target_landed) landed += b;
    checked_targets += static_cast<int>(s.targets.size());
  }
  // Many targets are reached; the others are retargeted before their
  // saccade ends or lie beyond what head and range allow. The property was
  // checked, not skipped.
  EXPECT_GT(landed, checked_targets * 3 / 5);
}

// Targets the head and range allow, with time to land: every one is hit.
TEST(ScriptGazeLockedTest, EveryReachableTargetIsHit) {
  for (uint64_t seed = 250; seed < 260; ++seed) {
    TestRandom r(seed);
    GazeScript s;
    s.fps = 60.0;
    for (int k = 0; k < 12; ++k) {
      s.targets.push_back(
          {2.5 * k, r.Uniform(-45, 45), r.Uniform(-30, 30), 0.0});
    }
    const internal::ScriptPlanData plan = ScriptDataOf(s);
    for (size_t k = 0; k < s.targets.size(); ++k) {
      // Just before the next onset (or at the end for the last).
      const double t = k + 1 < s.targets.size()
                           ? std::nextafter(s.targets[k + 1].onset_s, 0.0)
                           : plan.end_time_s;
      const Frame f = EvaluateScriptAt(plan, t);
      ASSERT_EQ(f.target_index, k);
      EXPECT_NEAR(f.gaze_yaw_deg, s.targets[k].yaw_deg, 1e-9)
          << seed << " " << k;
      EXPECT_NEAR(f.gaze_pitch_deg, s.targets[k].pitch_deg, 1e-9)
          << seed << " " << k;
    }
  }
}

TEST(ScriptGazeLockedTest, EyeInsideTheEllipseAlways) {
  double max_radius = 0.0;
  for (uint64_t seed = 300; seed < 340; ++seed) {
    GazeScript s = RandomScript(seed, 10, 0.03, 2.0, true,
                                SynthesisMode::kGazeLocked, 240.0);
    // Extremes: corners of the target range and a start at the edge.
    s.targets[2].yaw_deg = 90.0;
    s.targets[2].pitch_deg = 60.0;
    s.targets[5].yaw_deg = -90.0;
    s.targets[5].pitch_deg = -60.0;
    if (seed % 2 == 0) s.start = {-90.0, -60.0, 50.0, 0.0};
    const internal::ScriptPlanData plan = ScriptDataOf(s);
    for (uint32_t i = 0; i < plan.frame_count; ++i) {
      const Frame f = EvaluateScriptFrame(plan, i);
      const double rho = OculomotorRadius(plan.oculomotor_range, f.eye_yaw_deg,
                                          f.eye_pitch_deg);
      max_radius = std::max(max_radius, rho);
      ASSERT_LE(rho, 1.0 + 1e-12) << "seed " << seed << " frame " << i;
      ASSERT_LE(std::fabs(f.eye_yaw_deg), 50.0 + 1e-12);
      ASSERT_LE(std::fabs(f.eye_pitch_deg), 40.0 + 1e-12);
    }
  }
  EXPECT_GT(max_radius, 1.0 - 1e-9);  // The limit was reached.
}

// --- 2.5: yaw-only scripts have exactly zero pitch ---------------------------

TEST(ScriptPitchTest, YawOnlyScriptsHaveEveryPitchChannelExactlyZero) {
  for (SynthesisMode mode : kModes) {
    for (uint64_t seed = 400; seed < 420; ++seed) {
      GazeScript s = RandomScript(seed, 10, 0.02, 2.0, false, mode, 120.0);
      s.blinks = true;
      s.seed = seed;
      const internal::ScriptPlanData plan = ScriptDataOf(s);
      for (uint32_t i = 0; i < plan.frame_count; ++i) {
        const Frame f = EvaluateScriptFrame(plan, i);
        ASSERT_TRUE(SameBits(f.head_pitch_deg, 0.0)) << i;
        ASSERT_TRUE(SameBits(f.eye_pitch_deg, 0.0)) << i;
        ASSERT_TRUE(SameBits(f.gaze_pitch_deg, 0.0)) << i;
      }
    }
  }
}

// --- Mirror symmetry ---------------------------------------------------------

TEST(ScriptMirrorTest, NegatedYawsOrPitchesGiveNegatedChannels) {
  for (SynthesisMode mode : kModes) {
    for (uint64_t seed = 500; seed < 510; ++seed) {
      const GazeScript s = RandomScript(seed, 8, 0.05, 2.0, true, mode, 60.0);
      GazeScript yaw = s, pitch = s;
      yaw.start.head_yaw_deg = -s.start.head_yaw_deg;
      yaw.start.eye_yaw_deg = -s.start.eye_yaw_deg;
      pitch.start.head_pitch_deg = -s.start.head_pitch_deg;
      pitch.start.eye_pitch_deg = -s.start.eye_pitch_deg;
      for (size_t k = 0; k < s.targets.size(); ++k) {
        yaw.targets[k].yaw_deg = -s.targets[k].yaw_deg;
        pitch.targets[k].pitch_deg = -s.targets[k].pitch_deg;
      }
      const internal::ScriptPlanData p = ScriptDataOf(s);
      const internal::ScriptPlanData py = ScriptDataOf(yaw);
      const internal::ScriptPlanData pp = ScriptDataOf(pitch);
      ASSERT_EQ(py.frame_count, p.frame_count);
      ASSERT_EQ(pp.frame_count, p.frame_count);
      for (uint32_t i = 0; i < p.frame_count; ++i) {
        const Frame f = EvaluateScriptFrame(p, i);
        const Frame fy = EvaluateScriptFrame(py, i);
        const Frame fp = EvaluateScriptFrame(pp, i);
        ASSERT_EQ(fy.gaze_yaw_deg + 0.0, -f.gaze_yaw_deg + 0.0) << i;
        ASSERT_EQ(fy.eye_yaw_deg + 0.0, -f.eye_yaw_deg + 0.0) << i;
        ASSERT_EQ(fy.gaze_pitch_deg, f.gaze_pitch_deg) << i;
        ASSERT_EQ(fp.gaze_pitch_deg + 0.0, -f.gaze_pitch_deg + 0.0) << i;
        ASSERT_EQ(fp.head_pitch_deg + 0.0, -f.head_pitch_deg + 0.0) << i;
        ASSERT_EQ(fp.gaze_yaw_deg, f.gaze_yaw_deg) << i;
        ASSERT_EQ(fp.eye_phase, f.eye_phase) << i;
      }
    }
  }
}

// --- 2.6 and 2.7 -------------------------------------------------------------

TEST(ScriptLengthTest, EndTimeGivenOrImplied) {
  GazeScript s;
  s.targets = {{0.5, 30.0, 0.0, 0.0}, {1.0, -10.0, 5.0, 3.0}};
  s.fps = 30.0;
  // Implied: shift 1 ends at 1.0 + max(3.0, t_E4, t_H3) = 4.0.
  internal::ScriptPlanData plan = ScriptDataOf(s);
  EXPECT_NEAR(plan.end_time_s, 4.0, 1e-12);
  EXPECT_EQ(plan.frame_count, 121u);  // ceil(120 - 1e-9) + 1.
  // Given: exactly end_time_s, even when it cuts the last shift short.
  s.end_time_s = 1.2;
  plan = ScriptDataOf(s);
  EXPECT_EQ(plan.end_time_s, 1.2);
  EXPECT_EQ(plan.frame_count, 37u);
  s.end_time_s = 0.1;  // Before the first onset: the start pose only.
  plan = ScriptDataOf(s);
  EXPECT_EQ(plan.frame_count, 4u);
  for (uint32_t i = 0; i < 4; ++i) {
    EXPECT_EQ(EvaluateScriptFrame(plan, i).eye_phase, EyePhase::kFixation);
  }
}

TEST(ScriptTargetIndexTest, IndexFromOnsetToNextOnset) {
  GazeScript s;
  s.targets = {
      {0.25, 10.0, 0.0, 0.0}, {0.5, 20.0, 0.0, 0.0}, {0.75, 30.0, 0.0, 0.0}};
  s.fps = 100.0;
  const internal::ScriptPlanData plan = ScriptDataOf(s);
  for (uint32_t i = 0; i < plan.frame_count; ++i) {
    const uint32_t expected = i < 50 ? 0 : i < 75 ? 1 : 2;
    ASSERT_EQ(EvaluateScriptFrame(plan, i).target_index, expected) << i;
  }
}

// --- 2.8: frames do not depend on how they are asked for ---------------------

TEST(ScriptDeterminismTest, FramesIndependentOfStartFrameAndChunking) {
  for (SynthesisMode mode : kModes) {
    GazeScript s = RandomScript(77, 12, 0.05, 1.5, true, mode, 240.0);
    s.blinks = true;
    s.seed = 0xDEADBEEFCAFEF00DULL;
    const internal::ScriptPlanData plan = ScriptDataOf(s);
    const internal::ScriptPlanData again = ScriptDataOf(s);  // Another replica.
    const uint32_t n = plan.frame_count;
    std::vector<Frame> reference(n);
    for (uint32_t i = 0; i < n; ++i)
      reference[i] = EvaluateScriptFrame(plan, i);
    // A resumed stream from several start frames, in several chunk sizes,
    // on the other plan.
    for (uint32_t start : {0u, 1u, n / 3, n - 7, n - 1}) {
      for (uint32_t chunk : {1u, 7u, 64u, 4096u}) {
        std::vector<Frame> buffer(chunk);
        for (uint32_t first = start; first < n; first += chunk) {
          const uint32_t count = std::min(chunk, n - first);
          EvaluateScriptFrames(again, first,
                               absl::MakeSpan(buffer.data(), count));
          for (uint32_t j = 0; j < count; ++j) {
            ASSERT_TRUE(FramesIdentical(buffer[j], reference[first + j]))
                << "start " << start << " chunk " << chunk;
          }
        }
      }
    }
    // Backwards, one by one.
    for (uint32_t i = n; i-- > 0;) {
      ASSERT_TRUE(FramesIdentical(EvaluateScriptFrame(again, i), reference[i]));
    }
  }
}

}  // namespace
}  // namespace headeye
