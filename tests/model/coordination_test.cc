// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// NATURAL's eye-head coordination (docs/behaviour-spec.md 5.1-5.5) over
// sweeps of amplitudes, display times, start poses and frame rates, for
// single shifts and scripts: no stall, no reversal, every target reached,
// the eye home by the head's stop, small glances in the eyes. Each check
// also runs on GAZE_LOCKED or on the previous design's numbers where that
// shows it can fail.

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "gtest/gtest.h"
#include "headeye/model/frame.h"
#include "headeye/model/plan.h"
#include "headeye/model/script.h"
#include "model/internal/script_plan.h"
#include "tests/model/model_test_util.h"
#include "tests/model/script_test_util.h"

namespace headeye {
namespace {

using ::headeye::testing::PlanOf;
using ::headeye::testing::Request;
using ::headeye::testing::ScriptDataOf;
using ::headeye::testing::TestRandom;
using internal::EvaluateScriptAt;

constexpr double kDisplayTimes[] = {0.3, 0.5, 1.0, 2.0, 5.0};

// The gaze (yaw, pitch) of a frame.
struct Gaze {
  double yaw, pitch;
};

// 5.1 on a sampled gaze: from the first sample whose speed exceeds 20 deg/s
// until the gaze is within 2 deg of the target, every speed exceeds 20.
// Returns the slowest speed in that stretch (infinity if none).
template <typename At>
double SlowestBeforeArrival(At at, double t0, double t1, double dt,
                            Gaze target) {
  bool started = false;
  double slowest = INFINITY;
  Gaze prev = at(t0);
  for (double t = t0 + dt; t <= t1; t += dt) {
    const Gaze g = at(t);
    const double speed =
        std::hypot(g.yaw - prev.yaw, g.pitch - prev.pitch) / dt;
    prev = g;
    const double off = std::hypot(g.yaw - target.yaw, g.pitch - target.pitch);
    if (off <= 2.0) break;
    if (!started) {
      started = speed > 20.0;
      continue;
    }
    slowest = std::min(slowest, speed);
  }
  return slowest;
}

double SlowestSingle(const GazePlan& plan) {
  const double x = plan.request.angle_deg;
  return SlowestBeforeArrival(
      [&](double t) {
        return Gaze{EvaluateAt(plan, t).gaze_yaw_deg, 0.0};
      },
      0.0, plan.end_time_s, 1e-3, {x, 0.0});
}

// --- 5.1 No stall
// -------------------------------------------------------------

TEST(CoordinationTest, NoStallInSingleShifts) {
  int shifts = 0;
  for (double t : kDisplayTimes) {
    for (double x = 2; x <= 90; x += 1) {
      for (double sign : {1.0, -1.0}) {
        const GazePlan plan =
            PlanOf(Request(sign * x, t, 1000, SynthesisMode::kNatural));
        ASSERT_GT(SlowestSingle(plan), 20.0) << "X=" << sign * x << " T=" << t;
        ++shifts;
      }
    }
  }
  EXPECT_EQ(shifts, 5 * 89 * 2);
  // GAZE_LOCKED's clamp stalls beyond the eye's range: the check can fail.
  double locked_slowest = INFINITY;
  for (double t : kDisplayTimes) {
    for (double x = 50; x <= 90; x += 5) {
      locked_slowest = std::min(locked_slowest,
                                SlowestSingle(PlanOf(Request(
                                    x, t, 1000, SynthesisMode::kGazeLocked))));
    }
  }
  EXPECT_LT(locked_slowest, 1.0);
}

// Scripts from rest, the target anywhere in range, the head turned: the
// same, oblique shifts included.
TEST(CoordinationTest, NoStallInScriptsFromRest) {
  TestRandom r(7);
  for (int n = 0; n < 300; ++n) {
    GazeScript s;
    s.fps = 500;
    s.mode = SynthesisMode::kNatural;
    s.start.head_yaw_deg = n % 3 == 0 ? 0.0 : r.Uniform(-30, 30);
    GazeTarget target;
    target.onset_s = 0.1;
    const double a = r.Uniform(2, 90);
    const double dir = r.Uniform(-0.6, 0.6);
    target.yaw_deg =
        std::clamp(s.start.head_yaw_deg + a * std::cos(dir) * (n % 2 ? 1 : -1),
                   -90.0, 90.0);
    target.pitch_deg =
        n % 4 == 0 ? 0.0 : std::clamp(a * std::sin(dir), -60.0, 60.0);
    target.display_time_s = kDisplayTimes[n % 5];
    s.targets = {target};
    const internal::ScriptPlanData plan = ScriptDataOf(s);
    const double slowest = SlowestBeforeArrival(
        [&](double t) {
          const Frame f = EvaluateScriptAt(plan, t);
          return Gaze{f.gaze_yaw_deg, f.gaze_pitch_deg};
        },
        0.0, plan.end_time_s, 1e-3, {target.yaw_deg, target.pitch_deg});
    ASSERT_GT(slowest, 20.0)
        << "n=" << n << " target " << target.yaw_deg << ", " << target.pitch_deg
        << " head " << s.start.head_yaw_deg;
  }
}

// --- 5.2 No reversal, 5.3 reach, 5.4 home
// -------------------------------------

struct ShiftCheck {
  double worst_reversal = 0.0;  // Degrees a component backed away.
  double miss = 0.0;            // |gaze - target| at the clip's end.
  double eye_yaw_at_stop = 0.0, eye_pitch_at_stop = 0.0;
  double eye_yaw_late = 0.0, eye_pitch_late = 0.0;  // 1.5 s after landing.
};

// One target from `start` in a script long enough for the head to stop.
ShiftCheck CheckOne(const GazePose& start, double yaw, double pitch,
                    double display,
                    SynthesisMode mode = SynthesisMode::kNatural) {
  GazeScript s;
  s.fps = 200;
  s.mode = mode;
  s.start = start;
  s.targets = {{0.0, yaw, pitch, display}};
  s.end_time_s = 6.0;
  const internal::ScriptPlanData plan = ScriptDataOf(s);
  const ShiftPlan& shift = plan.shifts[0];
  const double target[2] = {yaw, pitch};
  const Frame f0 = EvaluateScriptAt(plan, 0.0);
  const double g0[2] = {f0.gaze_yaw_deg, f0.gaze_pitch_deg};
  double best[2] = {0.0, 0.0};  // The furthest progress towards the target.
  ShiftCheck c;
  for (double t = 0.0; t <= 6.0; t += 1e-3) {
    const Frame f = EvaluateScriptAt(plan, t);
    const double g[2] = {f.gaze_yaw_deg, f.gaze_pitch_deg};
    for (int k = 0; k < 2; ++k) {
      const double dir = target[k] >= g0[k] ? 1.0 : -1.0;
      const double progress = dir * (g[k] - g0[k]);
      best[k] = std::max(best[k], progress);
      c.worst_reversal = std::max(c.worst_reversal, best[k] - progress);
      // A component already on target may not leave it either.
      if (target[k] == g0[k]) {
        c.worst_reversal = std::max(c.worst_reversal, std::fabs(g[k] - g0[k]));
      }
    }
  }
  const Frame last = EvaluateScriptAt(plan, 6.0);
  c.miss = std::hypot(last.gaze_yaw_deg - yaw, last.gaze_pitch_deg - pitch);
  if (mode == SynthesisMode::kNatural) {
    const Frame stop = EvaluateScriptAt(plan, shift.natural.head_motion_end_s);
    c.eye_yaw_at_stop = stop.eye_yaw_deg;
    c.eye_pitch_at_stop = stop.eye_pitch_deg;
    const Frame late = EvaluateScriptAt(plan, shift.eye_saccade.end_s + 1.5);
    c.eye_yaw_late = late.eye_yaw_deg;
    c.eye_pitch_late = late.eye_pitch_deg;
  }
  return c;
}

TEST(CoordinationTest, NoReversalReachAndHomeFromAnyPose) {
  TestRandom r(11);
  int checked = 0;
  for (int n = 0; n < 400; ++n) {
    GazePose start;
    start.head_yaw_deg = r.Uniform(-90, 90);
    start.head_pitch_deg = r.Uniform(-60, 60);
    const double angle = r.Uniform(0, 2 * testing::kScriptPi);
    const double radius = r.Uniform(0, 0.99);
    start.eye_yaw_deg = radius * 50.0 * std::cos(angle);
    start.eye_pitch_deg = radius * 40.0 * std::sin(angle);
    // The corners and edges of the target range, and points inside.
    double yaw = r.Uniform(-90, 90), pitch = r.Uniform(-60, 60);
    if (n % 4 == 0) yaw = n % 8 == 0 ? 90.0 : -90.0;
    if (n % 3 == 0) pitch = n % 6 == 0 ? 60.0 : -60.0;
    const double display = kDisplayTimes[n % 5];
    const ShiftCheck c = CheckOne(start, yaw, pitch, display);
    SCOPED_TRACE(::testing::Message()
                 << "start head " << start.head_yaw_deg << ", "
                 << start.head_pitch_deg << " eye " << start.eye_yaw_deg << ", "
                 << start.eye_pitch_deg << " target " << yaw << ", " << pitch
                 << " T=" << display);
    EXPECT_LE(c.worst_reversal, 0.5);
    EXPECT_LE(c.miss, 0.1);
    EXPECT_LE(std::fabs(c.eye_yaw_at_stop), 40.0 + 1e-6);
    EXPECT_LE(std::fabs(c.eye_pitch_at_stop), 30.0 + 1e-6);
    EXPECT_LE(std::fabs(c.eye_yaw_late), 40.0 + 1e-6);
    EXPECT_LE(std::fabs(c.eye_pitch_late), 30.0 + 1e-6);
    ++checked;
  }
  EXPECT_EQ(checked, 400);
  // The checks can fail: GAZE_LOCKED leaves (80, 50) short, the eye pinned
  // on its range, and its eye stays at the limit after a 90 deg shift.
  EXPECT_GT(CheckOne({}, 80.0, 50.0, 1.0, SynthesisMode::kGazeLocked).miss,
            0.1);
  const GazePlan locked =
      PlanOf(Request(90, 0.5, 60, SynthesisMode::kGazeLocked));
  EXPECT_GT(EvaluateFrame(locked, locked.frame_count - 1).eye_yaw_deg, 40.0);
}

// The cases that failed before: after a shift to -80 deg the eye came back
// no further than -48.4; (0, -50) and (80, 50) were never reached.
TEST(CoordinationTest, FormerFailures) {
  for (const auto& [yaw, pitch] :
       {std::pair{-80.0, 0.0}, std::pair{0.0, -50.0}, std::pair{80.0, 50.0}}) {
    for (double display : kDisplayTimes) {
      const ShiftCheck c = CheckOne({}, yaw, pitch, display);
      EXPECT_LE(c.miss, 0.1) << yaw << ", " << pitch << " T=" << display;
      EXPECT_LE(c.worst_reversal, 0.5) << yaw << ", " << pitch;
      EXPECT_LE(std::fabs(c.eye_yaw_at_stop), 40.0 + 1e-6);
      EXPECT_LE(std::fabs(c.eye_pitch_at_stop), 30.0 + 1e-6);
    }
  }
}

// Single shifts over the sweep and at several frame rates: on target within
// 0.1 deg from the landing on, the eye home at the head's stop and at most
// 1.5 s after landing, and the SACCADE phase ending where the gaze's
// saccade (the desired gaze) does.
TEST(CoordinationTest, SingleShiftsReachAndComeHome) {
  for (double t : kDisplayTimes) {
    for (double fps : {24.0, 60.0, 1000.0}) {
      for (double x = -90; x <= 90; x += 2.5) {
        const GazePlan plan =
            PlanOf(Request(x, t, fps, SynthesisMode::kNatural));
        SCOPED_TRACE(::testing::Message()
                     << "X=" << x << " T=" << t << " fps=" << fps);
        ASSERT_EQ(plan.eye_saccade.end_s, plan.natural.desired_gaze.end_s);
        const Frame landed = EvaluateAt(plan, plan.eye_saccade.end_s);
        ASSERT_LE(std::fabs(landed.gaze_yaw_deg - x), 0.1);
        const double stop = plan.head_movement.end_s;
        ASSERT_LE(std::fabs(EvaluateAt(plan, stop).eye_yaw_deg), 40.0 + 1e-9);
        ASSERT_LE(
            std::fabs(
                EvaluateAt(plan, plan.eye_saccade.end_s + 1.5).eye_yaw_deg),
            40.0 + 1e-9);
        const Frame last = EvaluateFrame(plan, plan.frame_count - 1);
        ASSERT_LE(std::fabs(last.gaze_yaw_deg - x), 0.1);
        for (uint32_t i = 0; i < plan.frame_count; ++i) {
          const Frame f = EvaluateFrame(plan, i);
          if (f.time_s >= plan.eye_saccade.end_s) {
            ASSERT_LE(std::fabs(f.gaze_yaw_deg - x), 0.1) << i;
            ASSERT_NE(f.eye_phase, EyePhase::kSaccade) << i;
          } else if (f.time_s >= plan.eye_saccade.start_s) {
            ASSERT_EQ(f.eye_phase, EyePhase::kSaccade) << i;
          }
        }
      }
    }
  }
}

// --- 5.5 Small glances
// ---------------------------------------------------------

TEST(CoordinationTest, SmallGlancesStayInTheEyes) {
  for (double t : kDisplayTimes) {
    for (double x = 0.25; x <= 90; x += 0.25) {
      const GazePlan nat = PlanOf(Request(x, t, 60, SynthesisMode::kNatural));
      const GazePlan locked =
          PlanOf(Request(x, t, 60, SynthesisMode::kGazeLocked));
      const double head = std::fabs(nat.head_movement.amplitude_deg);
      SCOPED_TRACE(::testing::Message() << "X=" << x << " T=" << t);
      if (x <= 5) {
        ASSERT_LE(head, 0.25 * x);
        // The check can fail: the paper's share is far above it.
        ASSERT_GT(locked.head_share, 0.25);
      } else if (x >= 10) {
        // The paper's share, unless the head must turn further to bring
        // the eye home.
        if (x * (1 - locked.head_share) <= 40.0) {
          ASSERT_EQ(nat.head_share, locked.head_share);
        } else {
          ASSERT_NEAR(x - head, 40.0, 1e-9);
        }
      } else {
        ASSERT_LE(nat.head_share, locked.head_share);
      }
    }
  }
}

}  // namespace
}  // namespace headeye
