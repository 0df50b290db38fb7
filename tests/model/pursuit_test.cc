// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// Moving targets (behaviour-spec 4.3, 4.4): smooth pursuit's latency and
// gain over 0.3-s windows without saccades, its velocity limit, catch-up
// saccades on a fast ramp with the error under 3 deg from 500 ms on, the
// stop (overshoot, stopping, back on the target), the head following, a
// path of points with vergence, C1 in NATURAL, determinism, chunk and
// start_frame invariance.

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "absl/types/span.h"
#include "gtest/gtest.h"
#include "headeye/model/clip.h"
#include "headeye/model/frame.h"
#include "headeye/model/script.h"
#include "model/internal/script_plan.h"
#include "tests/model/script_test_util.h"
#include "tests/support/same_bits.h"

namespace headeye {
namespace {

using ::headeye::testing::ScriptDataOf;

// A target that appears at `from` (yaw), holds there for `hold_s`, moves
// at `speed` deg/s for `move_s` and stops, at 1000 fps in NATURAL.
GazeScript Ramp(double from, double speed, double move_s, double hold_s = 1.0,
                double end_s = 0.0) {
  GazeScript s;
  s.fps = 1000.0;
  s.mode = SynthesisMode::kNatural;
  GazeTarget t;
  t.onset_s = 0.0;
  t.path = {{.time_s = 0.0, .yaw_deg = from},
            {.time_s = hold_s, .yaw_deg = from},
            {.time_s = hold_s + move_s, .yaw_deg = from + speed * move_s}};
  s.targets.push_back(t);
  s.end_time_s = end_s > 0 ? end_s : hold_s + move_s + 1.5;
  return s;
}

std::vector<Frame> FramesOf(const GazeScript& s) {
  const internal::ScriptPlanData plan = ScriptDataOf(s);
  std::vector<Frame> frames(plan.frame_count);
  EvaluateScriptFrames(plan, 0, absl::MakeSpan(frames));
  return frames;
}

bool Saccade(const Frame& f) { return f.eye_phase == EyePhase::kSaccade; }

// Steady-state gain: over every 0.3-s window without a saccade from 0.4 s
// after the motion starts to its end, gaze travel / target travel.
TEST(PursuitTest, GainWindowsUpTo30DegPerSecond) {
  for (double speed : {5.0, 10.0, 20.0, 30.0, -30.0}) {
    const double move = std::min(3.0, 60.0 / std::fabs(speed));
    const std::vector<Frame> f = FramesOf(Ramp(-speed * move / 2, speed, move));
    int windows = 0;
    for (size_t i = 1400; i + 300 < 1000 + move * 1000; i += 50) {
      bool clean = true;
      for (size_t j = i; j <= i + 300; ++j) clean = clean && !Saccade(f[j]);
      if (!clean) continue;
      ++windows;
      const double gain = (f[i + 300].gaze_yaw_deg - f[i].gaze_yaw_deg) /
                          (f[i + 300].target_yaw_deg - f[i].target_yaw_deg);
      EXPECT_GE(gain, 0.85) << speed << " at " << f[i].time_s;
      EXPECT_LE(gain, 1.0) << speed << " at " << f[i].time_s;
    }
    EXPECT_GT(windows, 3) << speed;
  }
}

// Faster targets: the smooth gain falls, at most 0.8 at 80 deg/s (frame to
// frame, outside saccades, from 0.4 s after the motion starts).
TEST(PursuitTest, GainFallsAbove30) {
  double previous = 1.0;
  for (double speed : {40.0, 60.0, 80.0}) {
    const double move = 160.0 / speed;
    const std::vector<Frame> f = FramesOf(Ramp(-80.0, speed, move));
    double gaze = 0.0, target = 0.0;
    for (size_t i = 1400; i < 1000 + move * 1000; ++i) {
      if (Saccade(f[i]) || Saccade(f[i - 1])) continue;
      gaze += f[i].gaze_yaw_deg - f[i - 1].gaze_yaw_deg;
      target += f[i].target_yaw_deg - f[i - 1].target_yaw_deg;
    }
    const double gain = gaze / target;
    EXPECT_LT(gain, previous) << speed;
    if (speed == 80.0) {
      EXPECT_LE(gain, 0.8);
    }
    previous = gain;
  }
}

// Latency: the gaze starts to follow 100-150 ms after the target starts
// to move (the first frame whose gaze velocity passes 10 % of the
// target's, allowing for the lag's rise).
TEST(PursuitTest, LatencyAfterMotionStarts) {
  for (double speed : {10.0, 30.0}) {
    const std::vector<Frame> f = FramesOf(Ramp(-10.0, speed, 1.0));
    double start = -1.0;
    for (size_t i = 1001; i < 1400 && start < 0; ++i) {
      const double v = (f[i].gaze_yaw_deg - f[i - 1].gaze_yaw_deg) * 1000;
      if (!Saccade(f[i]) && v > 0.1 * speed) start = f[i].time_s - 1.0;
    }
    EXPECT_GE(start, 0.1) << speed;
    EXPECT_LE(start, 0.15) << speed;
  }
}

// Pursuit alone never exceeds 100 deg/s, even after a target at 150.
TEST(PursuitTest, VelocityLimit) {
  const std::vector<Frame> f = FramesOf(Ramp(-90.0, 150.0, 1.2));
  double peak = 0.0;
  for (size_t i = 2; i < f.size(); ++i) {
    if (Saccade(f[i]) || Saccade(f[i - 1]) || Saccade(f[i - 2])) continue;
    peak = std::max(peak,
                    std::fabs(f[i].gaze_yaw_deg - f[i - 1].gaze_yaw_deg) * 1e3);
  }
  EXPECT_LE(peak, 100.0 + 1e-6);
  EXPECT_GT(peak, 60.0);
}

// A 2-s ramp at up to 40 deg/s: catch-up saccades happen, and outside
// saccades the gaze is within 3 deg of the target from 500 ms on; on the
// stop the eyes stop within 200 ms, overshoot by at most
// max(1, 0.15 s x speed), and are within 0.5 deg 400 ms after it.
TEST(PursuitTest, RampCatchUpAndStop) {
  for (double speed : {15.0, 25.0, 40.0, -40.0}) {
    const GazeScript s = Ramp(-speed, speed, 2.0);
    const internal::ScriptPlanData plan = ScriptDataOf(s);
    std::vector<Frame> f(plan.frame_count);
    EvaluateScriptFrames(plan, 0, absl::MakeSpan(f));
    const std::string what = "speed " + std::to_string(speed);
    // Catch-up saccades during the motion.
    int saccades = 0;
    for (const internal::CatchUpSaccade& q : plan.shifts[0].pursuit->saccades) {
      saccades += q.start_s > 1.0 && q.start_s < 3.0;
    }
    if (std::fabs(speed) >= 25.0) {
      EXPECT_GE(saccades, 2) << what;
    }
    double worst = 0.0;
    for (size_t i = 1500; i <= 3000; ++i) {
      if (Saccade(f[i])) continue;
      worst =
          std::max(worst, std::fabs(f[i].gaze_yaw_deg - f[i].target_yaw_deg));
    }
    EXPECT_LT(worst, 3.0) << what;
    // The stop at 3 s, at the target's end.
    const double end = f[3000].target_yaw_deg;
    const double sign = speed > 0 ? 1.0 : -1.0;
    double overshoot = 0.0;
    for (size_t i = 3000; i < 3400; ++i) {
      overshoot = std::max(overshoot, sign * (f[i].gaze_yaw_deg - end));
    }
    EXPECT_LE(overshoot, std::max(1.0, 0.15 * std::fabs(speed))) << what;
    for (size_t i = 3200; i < f.size(); ++i) {
      if (Saccade(f[i]) || Saccade(f[i - 1])) continue;
      const double v = (f[i].gaze_yaw_deg - f[i - 1].gaze_yaw_deg) * 1e3;
      ASSERT_LT(std::fabs(v), 0.05 * std::fabs(speed))
          << what << " at " << f[i].time_s;
    }
    for (size_t i = 3400; i < f.size(); ++i) {
      ASSERT_LT(std::fabs(f[i].gaze_yaw_deg - end), 0.5)
          << what << " at " << f[i].time_s;
    }
  }
}

// The head follows a moving target with its share, smoothly: it ends
// turned toward the ramp's end, further than after the first key alone.
TEST(PursuitTest, HeadFollows) {
  const std::vector<Frame> f = FramesOf(Ramp(-10.0, 20.0, 2.0));
  GazeScript fixed = Ramp(-10.0, 0.0, 2.0);
  const std::vector<Frame> g = FramesOf(fixed);
  EXPECT_GT(f.back().head_yaw_deg - g.back().head_yaw_deg, 10.0);
  EXPECT_LT(f.back().head_yaw_deg, 30.0);
}

// A person walking past at 2 m: a path of points. The target's fields
// follow the point from the eye midpoint, the eyes converge by the
// geometry's amount once it stops, and the gaze stays near it.
TEST(PursuitTest, PathOfPointsWithVergence) {
  GazeScript s;
  s.fps = 1000.0;
  s.mode = SynthesisMode::kNatural;
  GazeTarget t;
  t.path = {{.time_s = 0.0, .position = Vec3{-1.5, 0.1, 2.0}},
            {.time_s = 0.8, .position = Vec3{-1.5, 0.1, 2.0}},
            {.time_s = 3.8, .position = Vec3{1.5, 0.1, 2.0}}};
  s.targets.push_back(t);
  const internal::ScriptPlanData plan = ScriptDataOf(s);
  std::vector<Frame> f(plan.frame_count);
  EvaluateScriptFrames(plan, 0, absl::MakeSpan(f));
  double worst = 0.0;
  for (size_t i = 1300; i < 3800; ++i) {
    if (Saccade(f[i])) continue;
    worst = std::max(worst, std::fabs(f[i].gaze_yaw_deg - f[i].target_yaw_deg));
    EXPECT_GT(f[i].fixation_distance_m, 1.8);
  }
  EXPECT_LT(worst, 3.0);
  const Frame& last = f.back();
  EXPECT_NEAR(last.left_eye_yaw_deg - last.right_eye_yaw_deg,
              -2.0 * std::atan(0.0315 / last.fixation_distance_m) * 180 /
                  3.14159265358979323846,
              0.1);
  EXPECT_NEAR(last.target_yaw_deg, last.gaze_yaw_deg, 0.5);
}

// 4.4: C1 through a pursuit, its catch-up saccades, a retarget in the
// middle of it to a point, and a path of points.
TEST(PursuitTest, NaturalStaysC1) {
  GazeScript s;
  s.fps = 1000.0;
  s.mode = SynthesisMode::kNatural;
  GazeTarget a;
  a.path = {{.time_s = 0.0, .yaw_deg = -20.0, .pitch_deg = 5.0},
            {.time_s = 1.5, .yaw_deg = 30.0, .pitch_deg = -5.0}};
  s.targets.push_back(a);
  s.targets.push_back({.onset_s = 1.2, .position = Vec3{0.2, 0.1, 0.5}});
  GazeTarget b;
  b.onset_s = 1.9;
  b.path = {{.time_s = 0.0, .position = Vec3{-1.0, 0.3, 2.0}},
            {.time_s = 1.0, .position = Vec3{1.0, 0.0, 2.0}}};
  s.targets.push_back(b);
  s.end_time_s = 4.0;
  const internal::ScriptPlanData plan = ScriptDataOf(s);
  const double dt = 1e-5;
  const auto channels = [](const Frame& f) {
    return std::vector<double>{f.left_eye_yaw_deg,  f.left_eye_pitch_deg,
                               f.right_eye_yaw_deg, f.head_yaw_deg,
                               f.head_pitch_deg,    f.gaze_pitch_deg};
  };
  std::vector<double> x = channels(EvaluateScriptAt(plan, 0.0));
  std::vector<double> y = channels(EvaluateScriptAt(plan, dt));
  for (double t = 2 * dt; t <= plan.end_time_s; t += dt) {
    const std::vector<double> z = channels(EvaluateScriptAt(plan, t));
    for (size_t i = 0; i < z.size(); ++i) {
      ASSERT_LE(std::fabs(z[i] - 2 * y[i] + x[i]) / (dt * dt), 200000.0)
          << "channel " << i << " at " << t - dt;
    }
    x = y;
    y = z;
  }
}

// 4.4: the same frames whatever the chunking and first frame, and from a
// second plan of the same script.
TEST(PursuitTest, ChunkAndStartFrameInvariant) {
  GazeScript s = Ramp(-30.0, 40.0, 1.5);
  s.fps = 90.0;
  s.blinks = true;
  s.seed = 11;
  s.targets.push_back({.onset_s = 3.0, .position = Vec3{0.1, 0.2, 0.6}});
  s.end_time_s = 4.5;
  const absl::StatusOr<Clip> clip = Clip::Make(s);
  const absl::StatusOr<Clip> again = Clip::Make(s);
  ASSERT_TRUE(clip.ok() && again.ok());
  std::vector<Frame> whole(clip->frame_count());
  clip->Evaluate(0, absl::MakeSpan(whole));
  for (uint32_t chunk : {1u, 5u, 100u}) {
    for (uint32_t first = 0; first < whole.size(); first += chunk) {
      const uint32_t n = std::min<uint32_t>(
          chunk, static_cast<uint32_t>(whole.size()) - first);
      std::vector<Frame> part(n);
      again->Evaluate(first, absl::MakeSpan(part));
      for (uint32_t i = 0; i < n; ++i) {
        ASSERT_TRUE(::headeye::testing::SameFrame(part[i], whole[first + i]))
            << chunk << " " << first + i;
      }
    }
  }
  for (uint32_t i = 0; i < whole.size(); i += 7) {
    ASSERT_TRUE(
        ::headeye::testing::SameFrame(clip->EvaluateFrame(i), whole[i]));
  }
}

// The longest path (10000 keys) plans and its frames stay finite.
TEST(PursuitTest, LongPath) {
  GazeScript s;
  s.fps = 60.0;
  s.mode = SynthesisMode::kNatural;
  GazeTarget t;
  for (int j = 0; j < 10000; ++j) {
    t.path.push_back({.time_s = j * 0.05,
                      .yaw_deg = 40.0 * std::sin(j * 0.01),
                      .pitch_deg = 20.0 * std::cos(j * 0.013)});
  }
  s.targets.push_back(t);
  const absl::StatusOr<Clip> clip = Clip::Make(s);
  ASSERT_TRUE(clip.ok()) << clip.status();
  EXPECT_GT(clip->frame_count(), 60u * 500u);
  std::vector<Frame> f(clip->frame_count());
  clip->Evaluate(0, absl::MakeSpan(f));
  for (const Frame& x : f) ASSERT_TRUE(std::isfinite(x.gaze_yaw_deg));
}

}  // namespace
}  // namespace headeye
