// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// NATURAL's life (docs/behaviour-spec.md 5.6-5.10 and blink_rate_per_min):
// the invalid-input matrix first, then each switch's statistics over long
// seeded runs, what each switch leaves alone, and determinism: one seed
// bit-identical across runs and chunkings, two seeds different.

#include "model/internal/life.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "headeye/model/clip.h"
#include "headeye/model/frame.h"
#include "headeye/model/limits.h"
#include "headeye/model/request.h"
#include "headeye/model/script.h"
#include "model/internal/blinks.h"
#include "model/internal/profiles.h"
#include "model/internal/script_plan.h"
#include "tests/model/script_test_util.h"
#include "tests/support/same_bits.h"

namespace headeye {
namespace {

using ::headeye::testing::ScriptDataOf;
using ::headeye::testing::TestRandom;
using internal::EvaluateScriptAt;
using internal::EvaluateScriptFrame;
using internal::EvaluateScriptFrames;
using internal::ScriptPlanData;
using ::testing::HasSubstr;

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

Life AllLife() {
  return {.microsaccades = true,
          .lids_follow_gaze = true,
          .blink_eye_dip = true,
          .corrective_saccades = true,
          .variability = true};
}

GazeScript Natural(std::vector<GazeTarget> targets, double fps = 500.0) {
  GazeScript s;
  s.targets = std::move(targets);
  s.fps = fps;
  s.mode = SynthesisMode::kNatural;
  return s;
}

// --- Invalid input
// ---------------------------------------------------------------

TEST(LifeValidationTest, LifeOnlyInNatural) {
  for (SynthesisMode mode :
       {SynthesisMode::kGazeLocked, SynthesisMode::kPaper}) {
    for (int k = 0; k < 5; ++k) {
      GazeScript s = Natural({{0.0, 20.0, 0.0, 1.0}});
      s.mode = mode;
      bool* sw[] = {&s.life.microsaccades, &s.life.lids_follow_gaze,
                    &s.life.blink_eye_dip, &s.life.corrective_saccades,
                    &s.life.variability};
      *sw[k] = true;
      const absl::Status status = ValidateGazeScript(s);
      EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
      EXPECT_EQ(InvalidField(status), "life") << status;
      EXPECT_THAT(std::string(status.message()), HasSubstr("NATURAL"));
      EXPECT_FALSE(Clip::Make(s).ok());
      s.mode = SynthesisMode::kNatural;
      EXPECT_TRUE(ValidateGazeScript(s).ok());
    }
  }
}

TEST(LifeValidationTest, BlinkRateRange) {
  for (double bad : {kNan, kInf, -kInf, -1.0, 0.5, std::nextafter(1.0, 0.0),
                     std::nextafter(60.0, 61.0), 61.0, 1000.0}) {
    GazeScript s = Natural({{0.0, 20.0, 0.0, 1.0}});
    s.blink_rate_per_min = bad;
    for (SynthesisMode mode :
         {SynthesisMode::kNatural, SynthesisMode::kGazeLocked}) {
      s.mode = mode;
      const absl::Status status = ValidateGazeScript(s);
      EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument) << bad;
      EXPECT_EQ(InvalidField(status), "blink_rate_per_min") << status;
      EXPECT_THAT(std::string(status.message()), HasSubstr("[1, 60]"));
    }
  }
  for (double good : {0.0, 1.0, 15.0, 37.5, 60.0}) {
    GazeScript s = Natural({{0.0, 20.0, 0.0, 1.0}});
    s.blink_rate_per_min = good;
    EXPECT_TRUE(ValidateGazeScript(s).ok()) << good;
  }
}

// --- blink_rate_per_min
// ---------------------------------------------------------

TEST(LifeBlinkRateTest, SpontaneousRateFollowsTheSetting) {
  for (double rate : {0.0, 6.0, 15.0, 30.0, 60.0}) {
    GazeScript s = Natural({{0.0, 0.0, 0.0, 0.0}});
    s.blinks = true;
    s.end_time_s = 600.0;
    s.blink_rate_per_min = rate;
    s.seed = 3;
    const ScriptPlanData plan = ScriptDataOf(s);
    const std::vector<Blink> blinks =
        SpontaneousBlinksBetween(plan.blinks, 0.0, 600.0);
    const double per_min = blinks.size() / 10.0;
    const double want = rate == 0 ? 15.0 : rate;
    EXPECT_NEAR(per_min, want, 0.05 * want + 0.2) << rate;
    for (size_t i = 1; i < blinks.size(); ++i) {
      ASSERT_GE(blinks[i].start_s, blinks[i - 1].end_s) << rate;
    }
  }
  // 0 is 15 exactly, to the bit.
  GazeScript a = Natural({{0.0, 10.0, 0.0, 0.0}});
  a.blinks = true;
  a.end_time_s = 60;
  GazeScript b = a;
  b.blink_rate_per_min = 15.0;
  const ScriptPlanData pa = ScriptDataOf(a), pb = ScriptDataOf(b);
  for (uint32_t i = 0; i < pa.frame_count; i += 3) {
    ASSERT_TRUE(testing::FramesIdentical(EvaluateScriptFrame(pa, i),
                                         EvaluateScriptFrame(pb, i)));
  }
}

// --- Each switch changes only its own channels
// ---------------------------------------

// A varied script: oblique shifts, blinks on.
GazeScript Varied(uint64_t seed) {
  GazeScript s = testing::RandomScript(seed, 12, 0.4, 2.5, true,
                                       SynthesisMode::kNatural, 250.0);
  s.blinks = true;
  s.seed = seed;
  s.end_time_s = s.targets.back().onset_s + 3.0;
  return s;
}

TEST(LifeSwitchTest, AllOffIsNaturalAndLidsTouchOnlyTheLid) {
  for (uint64_t seed = 1; seed <= 6; ++seed) {
    const GazeScript off = Varied(seed);
    GazeScript lids = off;
    lids.life.lids_follow_gaze = true;
    const ScriptPlanData p0 = ScriptDataOf(off), p1 = ScriptDataOf(lids);
    ASSERT_EQ(p0.frame_count, p1.frame_count);
    int moved = 0;
    for (uint32_t i = 0; i < p0.frame_count; ++i) {
      const Frame a = EvaluateScriptFrame(p0, i);
      Frame b = EvaluateScriptFrame(p1, i);
      ASSERT_EQ(a.upper_lid_deg, 0.0);
      ASSERT_EQ(b.upper_lid_deg, internal::UpperLidOf(b.eye_pitch_deg));
      moved += b.upper_lid_deg != 0.0;
      b.upper_lid_deg = 0.0;
      ASSERT_TRUE(testing::FramesIdentical(a, b)) << i;
    }
    EXPECT_GT(moved, 0);
  }
}

TEST(LifeSwitchTest, BlinkDipOnlyDuringBlinks) {
  int blinked = 0;
  for (uint64_t seed = 1; seed <= 6; ++seed) {
    const GazeScript off = Varied(seed);
    GazeScript dip = off;
    dip.life.blink_eye_dip = true;
    const ScriptPlanData p0 = ScriptDataOf(off), p1 = ScriptDataOf(dip);
    std::vector<Frame> run(p1.frame_count);
    EvaluateScriptFrames(p1, 0, absl::MakeSpan(run));
    for (uint32_t i = 0; i < p0.frame_count; ++i) {
      const Frame a = EvaluateScriptFrame(p0, i);
      const Frame b = EvaluateScriptFrame(p1, i);
      ASSERT_TRUE(testing::FramesIdentical(b, run[i])) << i;
      const double c = a.eyelid_closure;
      ASSERT_EQ(b.eyelid_closure, c);
      if (c == 0.0) {
        ASSERT_TRUE(testing::FramesIdentical(a, b)) << i;
        continue;
      }
      // Down by 2 deg and in by 1 deg at full closure (both within 1-3
      // deg of behaviour-spec 5.8), in proportion to the closure; the
      // left eye (+yaw side) turns to -yaw, the right to +yaw.
      ASSERT_NEAR(a.eye_pitch_deg - b.eye_pitch_deg, 2.0 * c, 1e-12);
      ASSERT_NEAR(b.left_eye_yaw_deg - a.left_eye_yaw_deg, -1.0 * c, 1e-12);
      ASSERT_NEAR(b.right_eye_yaw_deg - a.right_eye_yaw_deg, 1.0 * c, 1e-12);
      ASSERT_EQ(b.eye_yaw_deg, a.eye_yaw_deg);
      ASSERT_NEAR(b.gaze_pitch_deg, b.head_pitch_deg + b.eye_pitch_deg, 1e-12);
      if (c == 1.0) {
        const double down = a.eye_pitch_deg - b.eye_pitch_deg;
        ASSERT_GE(down, 1.0);
        ASSERT_LE(std::hypot(down, 1.0), 3.0);
        ++blinked;
      }
    }
  }
  EXPECT_GT(blinked, 10);
}

// --- 5.7 lids follow the gaze
// ----------------------------------------------------------

// Vertical saccades of 10-40 deg up and down: the lid is 1.0 x the pitch
// below the horizon and less above; its saccade starts within 10 ms of
// the eye's vertical saccade and ends with it.
TEST(LifeLidsTest, LidSaccadesWithTheEyes) {
  int checked = 0;
  for (double pitch : {-40.0, -25.0, -10.0, 10.0, 25.0, 35.0}) {
    GazeScript s = Natural({{0.2, 0.0, pitch, 1.5}}, 1000.0);
    s.life.lids_follow_gaze = true;
    const ScriptPlanData plan = ScriptDataOf(s);
    double eye_on = -1, lid_on = -1, eye_off = -1;
    double lid_peak = 0, lid_peak_t = -1, lid_after = 0;
    for (uint32_t i = 1; i < plan.frame_count; ++i) {
      const Frame a = EvaluateScriptFrame(plan, i - 1);
      const Frame b = EvaluateScriptFrame(plan, i);
      const double ve = std::fabs(b.eye_pitch_deg - a.eye_pitch_deg) * 1000;
      const double vl = std::fabs(b.upper_lid_deg - a.upper_lid_deg) * 1000;
      if (eye_on < 0 && ve > 20) eye_on = b.time_s;
      if (lid_on < 0 && vl > 20 * 0.7) lid_on = b.time_s;
      if (eye_on > 0 && eye_off < 0 && b.eye_phase != EyePhase::kSaccade) {
        eye_off = b.time_s;
      }
      if (vl > lid_peak) {
        lid_peak = vl;
        lid_peak_t = b.time_s;
      }
      // From 20 ms after the saccade's end on, the lid moves only with the
      // eye's slow counter-rotation.
      if (eye_off > 0 && b.time_s > eye_off + 0.02) {
        lid_after = std::max(lid_after, vl);
      }
      if (b.eye_pitch_deg < 0) {
        ASSERT_NEAR(b.upper_lid_deg, b.eye_pitch_deg, 1e-12);
      } else {
        ASSERT_LT(b.upper_lid_deg, b.eye_pitch_deg + 1e-12);
        ASSERT_GE(b.upper_lid_deg, 0.5 * b.eye_pitch_deg);
      }
    }
    ASSERT_GT(eye_on, 0) << pitch;
    // The lid saccade starts within 10 ms of the eye's vertical saccade,
    // peaks inside it and has ended with it.
    EXPECT_NEAR(lid_on, eye_on, 0.010) << pitch;
    EXPECT_GT(eye_off, eye_on);
    EXPECT_GE(lid_peak_t, eye_on);
    EXPECT_LE(lid_peak_t, eye_off);
    EXPECT_LT(lid_after, 0.25 * lid_peak) << pitch;
    ++checked;
  }
  EXPECT_EQ(checked, 6);
}

// --- 5.6 microsaccades and drift
// ---------------------------------------------------------

TEST(LifeMicrosaccadeTest, StatisticsOverLongFixations) {
  std::vector<double> amplitudes;
  double seconds = 0.0;
  int events = 0;
  double max_offset = 0.0;
  std::vector<double> drift_speeds;
  for (uint64_t seed = 1; seed <= 8; ++seed) {
    GazeScript s = Natural({{0.0, 12.0, -4.0, 0.0}}, 1000.0);
    s.seed = seed;
    s.end_time_s = 40.0;
    s.life.microsaccades = true;
    const ScriptPlanData plan = ScriptDataOf(s);
    const double start = plan.shifts[0].life.fixation_start_s;
    ASSERT_GE(start, plan.shifts[0].eye_saccade.end_s + 0.2);
    // Frames: detect microsaccades by speed (> 3 deg/s, drift stays below
    // 0.5), their amplitude as the displacement over the event.
    std::vector<Frame> f(plan.frame_count);
    EvaluateScriptFrames(plan, 0, absl::MakeSpan(f));
    bool in = false;
    double from[2] = {0, 0};
    double peak = 0;
    double stretch_start = -1;
    double stretch_from[2] = {0, 0};
    const uint32_t first = static_cast<uint32_t>(std::ceil(start * 1000)) + 1;
    for (uint32_t i = first; i < plan.frame_count; ++i) {
      const double dy = f[i].gaze_yaw_deg - f[i - 1].gaze_yaw_deg;
      const double dp = f[i].gaze_pitch_deg - f[i - 1].gaze_pitch_deg;
      const double speed = std::hypot(dy, dp) * 1000;
      max_offset = std::max(max_offset, std::hypot(f[i].gaze_yaw_deg - 12.0,
                                                   f[i].gaze_pitch_deg + 4.0));
      if (!in && speed > 3.0) {
        in = true;
        from[0] = f[i - 1].gaze_yaw_deg;
        from[1] = f[i - 1].gaze_pitch_deg;
        peak = speed;
        if (stretch_start >= 0 && f[i - 1].time_s - stretch_start > 0.2) {
          drift_speeds.push_back(
              std::hypot(f[i - 1].gaze_yaw_deg - stretch_from[0],
                         f[i - 1].gaze_pitch_deg - stretch_from[1]) /
              (f[i - 1].time_s - stretch_start));
        }
      } else if (in) {
        peak = std::max(peak, speed);
        if (speed < 3.0) {
          in = false;
          const double a = std::hypot(f[i].gaze_yaw_deg - from[0],
                                      f[i].gaze_pitch_deg - from[1]);
          amplitudes.push_back(a);
          ++events;
          // On the main sequence: the peak within the velocity bound of a
          // saccade of this size (Baloh's V(A), +35 %), and above half.
          EXPECT_LE(peak, 1.35 * MainSequencePeakVelocityDegS(a) + 3.0) << a;
          // A stretch of drift starts after it.
          stretch_start = f[i].time_s + 0.02;
          stretch_from[0] = f[i].gaze_yaw_deg;
          stretch_from[1] = f[i].gaze_pitch_deg;
        }
      }
    }
    seconds += plan.end_time_s - start;
    // Both eyes together.
    for (uint32_t i = 0; i < plan.frame_count; i += 97) {
      ASSERT_EQ(f[i].left_eye_yaw_deg, f[i].right_eye_yaw_deg);
      ASSERT_EQ(f[i].left_eye_pitch_deg, f[i].right_eye_pitch_deg);
    }
  }
  const double rate = events / seconds;
  std::printf("microsaccades: %d in %.0f s, rate %.2f/s\n", events, seconds,
              rate);
  EXPECT_GE(rate, 0.5);
  EXPECT_LE(rate, 2.5);
  std::sort(amplitudes.begin(), amplitudes.end());
  const double median = amplitudes[amplitudes.size() / 2];
  EXPECT_GE(median, 0.2);
  EXPECT_LE(median, 0.6);
  EXPECT_LE(amplitudes.back(), 1.0);
  std::printf("microsaccade median %.3f deg, max %.3f, gaze offset %.3f\n",
              median, amplitudes.back(), max_offset);
  EXPECT_LE(max_offset, 1.0);
  ASSERT_GT(drift_speeds.size(), 50u);
  std::sort(drift_speeds.begin(), drift_speeds.end());
  EXPECT_GE(drift_speeds[drift_speeds.size() / 10], 0.05 * 0.8);
  EXPECT_LE(drift_speeds[drift_speeds.size() * 9 / 10], 0.5);
}

// The offset is C1: at microsaccades, at the fixation's start and at the
// next onset.
TEST(LifeMicrosaccadeTest, ContinuousAcrossOnsetsAndMicrosaccades) {
  for (uint64_t seed = 1; seed <= 10; ++seed) {
    GazeScript s = Varied(seed);
    s.life.microsaccades = true;
    const ScriptPlanData plan = ScriptDataOf(s);
    const double h = 1e-6;
    std::vector<double> times;
    for (const ShiftPlan& sh : plan.shifts) {
      times.push_back(sh.onset_s);
      times.push_back(sh.life.fixation_start_s);
    }
    for (size_t k = 0; k < plan.shifts.size(); ++k) {
      for (const internal::Microsaccade& m : internal::MicrosaccadesBetween(
               s.seed, k, plan.shifts[k].life.fixation_start_s, 0,
               k + 1 < plan.shifts.size() ? plan.shifts[k + 1].onset_s
                                          : plan.end_time_s)) {
        times.push_back(m.start_s);
        times.push_back(m.start_s + m.duration_s);
      }
    }
    for (double t : times) {
      if (!(t > h) || !(t < plan.end_time_s - h)) continue;
      const Frame l = EvaluateScriptAt(plan, t - h);
      const Frame m = EvaluateScriptAt(plan, t);
      const Frame r = EvaluateScriptAt(plan, t + h);
      for (auto get : {+[](const Frame& f) { return f.gaze_yaw_deg; },
                       +[](const Frame& f) { return f.gaze_pitch_deg; },
                       +[](const Frame& f) { return f.eye_yaw_deg; }}) {
        ASSERT_NEAR(get(m), get(l), 1e-3) << t;
        const double left = (get(m) - get(l)) / h;
        const double right = (get(r) - get(m)) / h;
        ASSERT_LT(std::fabs(left - right), 1.0)
            << "seed " << seed << " t " << t;
      }
    }
  }
}

// A point target's eyes carry the fixational motion too: each eye moves by
// the same microsaccades and drift as the cyclopean eye (the vergence
// between them stays), where an angle target's do.
TEST(LifeMicrosaccadeTest, PointTargetsEyesMoveDuringTheFixation) {
  GazeScript s = Natural({{.onset_s = 0.2,
                           .display_time_s = 10.0,
                           .position = Vec3{0.3, 0.1, 1.5}}},
                         60.0);
  s.life.microsaccades = true;
  s.seed = 5;
  const ScriptPlanData plan = ScriptDataOf(s);
  double lo = kInf, hi = -kInf, vergence_lo = kInf, vergence_hi = -kInf;
  for (uint32_t i = 180; i < plan.frame_count; ++i) {
    const Frame f = internal::EvaluateScriptFrame(plan, i);
    lo = std::min(lo, f.left_eye_yaw_deg);
    hi = std::max(hi, f.left_eye_yaw_deg);
    const double vergence = f.left_eye_yaw_deg - f.right_eye_yaw_deg;
    vergence_lo = std::min(vergence_lo, vergence);
    vergence_hi = std::max(vergence_hi, vergence);
    ASSERT_NEAR(f.eye_yaw_deg, (f.left_eye_yaw_deg + f.right_eye_yaw_deg) / 2,
                1e-12);
  }
  EXPECT_GT(hi - lo, 0.1);
  EXPECT_LT(hi - lo, 3.0);
  EXPECT_LT(vergence_hi - vergence_lo, 1e-9);
}

// --- 5.9 corrective saccades
// --------------------------------------------------------------

TEST(LifeCorrectiveTest, UndershootThenCorrect) {
  int primaries = 0;
  TestRandom r(5);
  for (int n = 0; n < 120; ++n) {
    const double a = r.Uniform(2, 80) * (n % 2 ? 1 : -1);
    GazeScript s =
        Natural({{0.1, a, n % 3 ? 0.0 : 0.3 * std::fabs(a), 1.0}}, 1000.0);
    s.seed = 1000 + n;
    s.life.corrective_saccades = true;
    const ScriptPlanData plan = ScriptDataOf(s);
    const ShiftPlan& sh = plan.shifts[0];
    const double target[2] = {sh.target.yaw_deg, sh.target.pitch_deg};
    if (sh.amplitude_deg <= 10) {
      ASSERT_FALSE(sh.life.correcting);
      const Frame last = EvaluateScriptAt(plan, plan.end_time_s);
      EXPECT_LT(std::hypot(last.gaze_yaw_deg - target[0],
                           last.gaze_pitch_deg - target[1]),
                0.1);
      continue;
    }
    ++primaries;
    // The primary's end: where the gaze first slows below 10 deg/s after
    // its onset; the correction's landing: within 0.1 deg from then on.
    std::vector<Frame> f(plan.frame_count);
    EvaluateScriptFrames(plan, 0, absl::MakeSpan(f));
    double primary_end = -1, landed = -1;
    bool moving = false;
    for (uint32_t i = 1; i < f.size(); ++i) {
      const double v =
          std::hypot(f[i].gaze_yaw_deg - f[i - 1].gaze_yaw_deg,
                     f[i].gaze_pitch_deg - f[i - 1].gaze_pitch_deg) *
          1000;
      if (!moving && v > 30) moving = true;
      if (moving && primary_end < 0 && v < 10) {
        primary_end = f[i].time_s;
        const double done = std::hypot(f[i].gaze_yaw_deg - target[0],
                                       f[i].gaze_pitch_deg - target[1]) /
                            sh.amplitude_deg;
        EXPECT_GE(done, 0.05 - 0.01) << a;
        EXPECT_LE(done, 0.15 + 0.01) << a;
      }
      if (primary_end > 0 && landed < 0 &&
          std::hypot(f[i].gaze_yaw_deg - target[0],
                     f[i].gaze_pitch_deg - target[1]) < 0.1) {
        landed = f[i].time_s;
      }
    }
    ASSERT_GT(primary_end, 0) << a;
    ASSERT_GT(landed, 0) << a;
    EXPECT_GE(landed - primary_end, 0.100) << a;
    EXPECT_LE(landed - primary_end, 0.250) << a;
  }
  EXPECT_GT(primaries, 60);
}

// --- 5.10 variability
// -----------------------------------------------------------------------

TEST(LifeVariabilityTest, LatencyCvAndAmplitudeScatter) {
  std::vector<double> latency, head_lag;
  double worst_amplitude = 0.0;
  GazeScript s;
  s.fps = 1000;
  s.mode = SynthesisMode::kNatural;
  s.seed = 77;
  s.life.variability = true;
  for (int k = 0; k < 300; ++k) {
    s.targets.push_back({1.5 * k, k % 2 ? 20.0 : -20.0, 0.0, 1.0});
  }
  GazeScript base = s;
  base.life = {};
  const ScriptPlanData plan = ScriptDataOf(s), ref = ScriptDataOf(base);
  for (size_t k = 1; k < plan.shifts.size(); ++k) {
    const ShiftPlan& a = plan.shifts[k];
    const ShiftPlan& b = ref.shifts[k];
    latency.push_back(a.eye_saccade.start_s / b.eye_saccade.start_s);
    head_lag.push_back((a.head_movement.start_s - a.eye_saccade.start_s) -
                       (b.head_movement.start_s - b.eye_saccade.start_s));
    const Frame end = EvaluateScriptAt(plan, a.onset_s + 1.45);
    const Frame end_ref = EvaluateScriptAt(ref, b.onset_s + 1.45);
    worst_amplitude = std::max(
        worst_amplitude,
        std::fabs(end.gaze_yaw_deg - end_ref.gaze_yaw_deg) / b.amplitude_deg);
  }
  double mean = 0, var = 0;
  for (double x : latency) mean += x;
  mean /= latency.size();
  for (double x : latency) var += (x - mean) * (x - mean);
  const double cv = std::sqrt(var / (latency.size() - 1)) / mean;
  std::printf("latency cv %.3f mean %.3f amplitude worst %.3f\n", cv, mean,
              worst_amplitude);
  EXPECT_GE(cv, 0.10);
  EXPECT_LE(cv, 0.25);
  EXPECT_NEAR(mean, 1.0, 0.05);
  // The head's onset moves with the eye's (where not held at the onset).
  for (double d : head_lag) EXPECT_LT(std::fabs(d), 0.2);
  EXPECT_LE(worst_amplitude, 0.05);
  EXPECT_GT(worst_amplitude, 0.01);
}

// --- Determinism
// ----------------------------------------------------------------------------

TEST(LifeDeterminismTest, OneSeedSameBitsTwoSeedsDiffer) {
  GazeScript s = Varied(9);
  s.life = AllLife();
  const ScriptPlanData a = ScriptDataOf(s), b = ScriptDataOf(s);
  ASSERT_EQ(a.frame_count, b.frame_count);
  std::vector<Frame> whole(a.frame_count);
  EvaluateScriptFrames(a, 0, absl::MakeSpan(whole));
  // Any chunking, any start frame.
  for (uint32_t chunk : {1u, 7u, 64u, 1000u}) {
    for (uint32_t first = 0; first < a.frame_count; first += chunk) {
      const uint32_t n = std::min(chunk, a.frame_count - first);
      std::vector<Frame> part(n);
      EvaluateScriptFrames(b, first, absl::MakeSpan(part));
      for (uint32_t i = 0; i < n; ++i) {
        ASSERT_TRUE(testing::FramesIdentical(part[i], whole[first + i]))
            << first + i;
      }
    }
  }
  for (uint32_t i = 0; i < a.frame_count; i += 13) {
    ASSERT_TRUE(testing::FramesIdentical(EvaluateScriptFrame(b, i), whole[i]));
  }
  GazeScript other = s;
  other.seed = 10;
  const ScriptPlanData c = ScriptDataOf(other);
  int differ = 0;
  for (uint32_t i = 0; i < std::min(a.frame_count, c.frame_count); ++i) {
    differ += EvaluateScriptFrame(c, i).gaze_yaw_deg != whole[i].gaze_yaw_deg;
  }
  EXPECT_GT(differ, static_cast<int>(a.frame_count / 2));
}

// Causal (behaviour-spec 2.9): a script cut after target k gives the same
// frames up to target k + 1's onset.
TEST(LifeDeterminismTest, CausalPrefix) {
  GazeScript s = Varied(21);
  s.life = AllLife();
  s.end_time_s = 0.0;
  const ScriptPlanData whole = ScriptDataOf(s);
  for (size_t cut = 1; cut < s.targets.size(); cut += 3) {
    GazeScript prefix = s;
    prefix.targets.resize(cut);
    prefix.end_time_s = s.targets[cut].onset_s;
    for (GazeTarget& t : prefix.targets) {
      if (t.display_time_s == 0) t.display_time_s = 0;  // As given.
    }
    // The last kept target's display time 0 reads the next onset: give it
    // the full script's value.
    if (prefix.targets.back().display_time_s == 0) {
      prefix.targets.back().display_time_s =
          s.targets[cut].onset_s - s.targets[cut - 1].onset_s;
    }
    const ScriptPlanData p = ScriptDataOf(prefix);
    for (uint32_t i = 0; i < p.frame_count; ++i) {
      const Frame f = EvaluateScriptFrame(p, i);
      if (!(f.time_s < s.targets[cut].onset_s)) break;
      ASSERT_TRUE(testing::FramesIdentical(f, EvaluateScriptFrame(whole, i)))
          << "cut " << cut << " frame " << i;
    }
  }
}

}  // namespace
}  // namespace headeye
