// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// NATURAL gaze scripts (behaviour-spec 2.4 and N3/N4): from rest a
// one-target script is NATURAL's single shift to the bit (in
// script_values_test.cc with the other modes); here, across retargets and
// from any pose: every channel continuous with a continuous first
// derivative at every onset, no acceleration above 100,000 deg/s^2 densely
// and at 1000 fps, peak eye velocity agreeing at 500 and 1000 fps, the eye
// inside its ellipse, the gaze on target once landed and the head ending at
// h0 + r (target - h0) per axis.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "gtest/gtest.h"
#include "headeye/model/frame.h"
#include "headeye/model/script.h"
#include "model/internal/pitch.h"
#include "tests/model/script_test_util.h"
#include "tests/support/tolerance.h"

namespace headeye {
namespace {

using ::headeye::testing::Near;
using ::headeye::testing::RandomScript;
using ::headeye::testing::ScriptDataOf;
using ::headeye::testing::TestRandom;

constexpr double kMaxAcceleration = 100000.0;  // deg/s^2 (N3).

enum Channel { kHeadYaw, kHeadPitch, kEyeYaw, kEyePitch, kGazeYaw, kGazePitch };
constexpr Channel kChannels[] = {kHeadYaw,  kHeadPitch, kEyeYaw,
                                 kEyePitch, kGazeYaw,   kGazePitch};
double ChannelOf(const Frame& f, Channel c) {
  switch (c) {
    case kHeadYaw:
      return f.head_yaw_deg;
    case kHeadPitch:
      return f.head_pitch_deg;
    case kEyeYaw:
      return f.eye_yaw_deg;
    case kEyePitch:
      return f.eye_pitch_deg;
    case kGazeYaw:
      return f.gaze_yaw_deg;
    case kGazePitch:
      return f.gaze_pitch_deg;
  }
  return 0.0;
}

// Scripts that retarget often (onsets 20 ms to 1.2 s apart, so most land
// mid-saccade or mid-head-movement), from start poses up to 95 % of the
// range (inside the soft limit's band).
GazeScript Retargeting(uint64_t seed, double fps = 1000.0) {
  return RandomScript(seed, 12, 0.02, 1.2, true, SynthesisMode::kNatural, fps);
}

// C1 at every onset: positions agree, and the derivative from the left
// equals the one from the right (a step of 1 deg/s would show).
TEST(NaturalScriptTest, FirstDerivativeContinuousAtEveryOnset) {
  int in_flight = 0, near_limit = 0;
  for (uint64_t seed = 1; seed <= 40; ++seed) {
    const GazeScript s = Retargeting(seed);
    const internal::ScriptPlanData plan = ScriptDataOf(s);
    for (size_t k = 1; k < plan.shifts.size(); ++k) {
      const double t = plan.shifts[k].onset_s;
      const double h = 1e-6;
      const Frame l = EvaluateScriptAt(plan, t - h);
      const Frame m = EvaluateScriptAt(plan, t);
      const Frame r = EvaluateScriptAt(plan, t + h);
      const Frame just = EvaluateScriptAt(plan, std::nextafter(t, 0.0));
      for (Channel c : kChannels) {
        const std::string what = "seed " + std::to_string(seed) + " onset " +
                                 std::to_string(k) + " channel " +
                                 std::to_string(c);
        ASSERT_TRUE(Near(ChannelOf(m, c), ChannelOf(just, c), 1e-9, what));
        const double left = (ChannelOf(m, c) - ChannelOf(l, c)) / h;
        const double right = (ChannelOf(r, c) - ChannelOf(m, c)) / h;
        ASSERT_LT(std::fabs(left - right), 1.0) << what;
      }
      in_flight += plan.shifts[k].natural.gaze_braking ||
                   plan.shifts[k].natural.head_braking;
      near_limit += plan.shifts[k].natural.width_blend;
    }
  }
  // The retargets really were mid-motion, and some near the eye's limit.
  EXPECT_GT(in_flight, 200);
  EXPECT_GT(near_limit, 0);
}

// Densely (every 10 us) over whole scripts: no channel accelerates faster
// than 100,000 deg/s^2 (which also bounds every velocity step, so the
// curves are C1 at every part boundary and band edge too), and the eye
// stays inside its ellipse.
TEST(NaturalScriptTest, DenseAccelerationBoundAndRange) {
  for (uint64_t seed = 41; seed <= 52; ++seed) {
    const GazeScript s = Retargeting(seed);
    const internal::ScriptPlanData plan = ScriptDataOf(s);
    const double dt = 1e-5;
    Frame a = EvaluateScriptAt(plan, 0.0), b = EvaluateScriptAt(plan, dt);
    for (double t = 2 * dt; t <= plan.end_time_s; t += dt) {
      const Frame c = EvaluateScriptAt(plan, t);
      for (Channel ch : kChannels) {
        const double acc =
            (ChannelOf(c, ch) - 2 * ChannelOf(b, ch) + ChannelOf(a, ch)) /
            (dt * dt);
        ASSERT_LE(std::fabs(acc), kMaxAcceleration)
            << "seed " << seed << " channel " << ch << " at t = " << t - dt;
      }
      ASSERT_LE(OculomotorRadius(plan.oculomotor_range, c.eye_yaw_deg,
                                 c.eye_pitch_deg),
                1.0 + 1e-12);
      a = b;
      b = c;
    }
  }
}

// As a client sees it: at 1000 fps no channel's acceleration (second
// difference of frames) exceeds 100,000 deg/s^2, and the peak eye velocity
// measured at 500 and 1000 fps agrees within 5 %.
TEST(NaturalScriptTest, FrameRatesAgreeAndAccelerationBounded) {
  for (uint64_t seed = 60; seed < 80; ++seed) {
    double peak[2] = {0, 0};
    const double rates[2] = {500.0, 1000.0};
    for (int k = 0; k < 2; ++k) {
      const internal::ScriptPlanData plan =
          ScriptDataOf(Retargeting(seed, rates[k]));
      std::vector<Frame> frames(plan.frame_count);
      EvaluateScriptFrames(plan, 0, absl::MakeSpan(frames));
      for (size_t i = 1; i < frames.size(); ++i) {
        const double v =
            std::hypot(frames[i].eye_yaw_deg - frames[i - 1].eye_yaw_deg,
                       frames[i].eye_pitch_deg - frames[i - 1].eye_pitch_deg);
        peak[k] = std::max(peak[k], v * rates[k]);
      }
      if (k == 0) continue;
      for (size_t i = 1; i + 1 < frames.size(); ++i) {
        for (Channel c : kChannels) {
          const double acc =
              (ChannelOf(frames[i + 1], c) - 2 * ChannelOf(frames[i], c) +
               ChannelOf(frames[i - 1], c)) *
              1e6;
          ASSERT_LE(std::fabs(acc), kMaxAcceleration)
              << "seed " << seed << " channel " << c << " frame " << i;
        }
      }
    }
    EXPECT_LE(std::fabs(peak[0] - peak[1]), 0.05 * peak[1]) << seed;
  }
}

// After the landing (the end of SACCADE), wherever the eye is well inside
// its range, the gaze is on the target (VOR gain 1).
TEST(NaturalScriptTest, GazeOnTargetOnceLanded) {
  int checked = 0;
  for (uint64_t seed = 100; seed < 130; ++seed) {
    const GazeScript s =
        RandomScript(seed, 10, 0.2, 3.0, true, SynthesisMode::kNatural, 200.0);
    const internal::ScriptPlanData plan = ScriptDataOf(s);
    for (uint32_t i = 0; i < plan.frame_count; ++i) {
      const Frame f = EvaluateScriptFrame(plan, i);
      const ShiftPlan& sh = plan.shifts[f.target_index];
      if (f.time_s < sh.onset_s) continue;
      const double tau = f.time_s - sh.onset_s;
      // Inside 1 - w0 / OMR the soft limit is the identity for any width.
      const bool inside = OculomotorRadius(plan.oculomotor_range, f.eye_yaw_deg,
                                           f.eye_pitch_deg) < 1.0 - 0.1 - 1e-9;
      if (tau >= sh.eye_saccade.end_s && inside) {
        ASSERT_NEAR(f.gaze_yaw_deg, sh.target.yaw_deg, 1e-9)
            << "seed " << seed << " frame " << i;
        ASSERT_NEAR(f.gaze_pitch_deg, sh.target.pitch_deg, 1e-9)
            << "seed " << seed << " frame " << i;
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 20000);
}

// Targets head and range allow, with time to settle: the gaze ends on each
// target and the head at h0 + r (target - h0) per axis (0.6 r in pitch),
// h0 the head at the onset, even when the onset came mid-motion.
TEST(NaturalScriptTest, EndsOnTargetWithTheHeadShare) {
  int braked = 0;
  for (uint64_t seed = 200; seed < 215; ++seed) {
    TestRandom r(seed);
    GazeScript s;
    s.fps = 60.0;
    s.mode = SynthesisMode::kNatural;
    double onset = 0.0;
    for (int k = 0; k < 12; ++k) {
      s.targets.push_back({onset, r.Uniform(-45, 45), r.Uniform(-30, 30), 0.0});
      // Every other target retargets at once (80-300 ms), the next one
      // settles (3 s).
      onset += k % 2 == 0 ? r.Uniform(0.08, 0.3) : 3.0;
    }
    const internal::ScriptPlanData plan = ScriptDataOf(s);
    for (size_t k = 1; k < s.targets.size(); k += 2) {
      const ShiftPlan& sh = plan.shifts[k];
      braked += sh.natural.head_braking || sh.natural.gaze_braking;
      const double t = k + 1 < s.targets.size()
                           ? std::nextafter(s.targets[k + 1].onset_s, 0.0)
                           : plan.end_time_s;
      const Frame f = EvaluateScriptAt(plan, t);
      EXPECT_NEAR(f.gaze_yaw_deg, s.targets[k].yaw_deg, 1e-9);
      EXPECT_NEAR(f.gaze_pitch_deg, s.targets[k].pitch_deg, 1e-9);
      EXPECT_NEAR(
          f.head_yaw_deg,
          sh.start.head_yaw_deg +
              sh.head_share * (s.targets[k].yaw_deg - sh.start.head_yaw_deg),
          1e-9);
      EXPECT_NEAR(f.head_pitch_deg,
                  sh.start.head_pitch_deg +
                      0.6 * sh.head_share *
                          (s.targets[k].pitch_deg - sh.start.head_pitch_deg),
                  1e-9);
      EXPECT_EQ(f.eye_phase, EyePhase::kFixation);
      EXPECT_EQ(f.head_phase, HeadPhase::kHold);
    }
  }
  EXPECT_GT(braked, 60);
}

// Phases follow the motion: SACCADE at once when a saccade was in flight at
// the onset, else LATENCY until the eye's onset; the head MOVEMENT at once
// when it was moving.
TEST(NaturalScriptTest, PhasesAtOnsetFollowTheMotionInFlight) {
  GazeScript s;
  s.fps = 1000.0;
  s.mode = SynthesisMode::kNatural;
  // Target 0's saccade (eye onset 13.42 table frames = 0.447 s at T = 2,
  // lasting 0.125 s) is in flight at 0.55 s; its head (onset 0.703 s) is
  // not yet moving.
  s.targets = {{0.0, 40.0, 0.0, 2.0}, {0.55, -10.0, 20.0, 0.0}};
  const internal::ScriptPlanData plan = ScriptDataOf(s);
  const Frame before = EvaluateScriptAt(plan, std::nextafter(0.55, 0.0));
  ASSERT_EQ(before.eye_phase, EyePhase::kSaccade);
  ASSERT_EQ(before.head_phase, HeadPhase::kLatency);
  const ShiftPlan& sh = plan.shifts[1];
  EXPECT_TRUE(sh.natural.gaze_braking);
  EXPECT_FALSE(sh.natural.head_braking);
  EXPECT_EQ(EvaluateScriptAt(plan, 0.55).eye_phase, EyePhase::kSaccade);
  EXPECT_EQ(EvaluateScriptAt(plan, 0.55).head_phase, HeadPhase::kLatency);
}

}  // namespace
}  // namespace headeye
