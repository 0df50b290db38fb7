// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// Every property of model-spec section 6, over a sweep of angles (-90..90 in
// steps of 5 plus non-round values), display times (inside, between and
// outside the rows, up to the 60 s bound) and frame rates (24, 29.97, 30,
// 60, 120, 1000), in both modes; and every frame of the sweep against the
// independent reference model (tests/model/reference_model.h).

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "gtest/gtest.h"
#include "headeye/model/frame.h"
#include "headeye/model/plan.h"
#include "headeye/model/tables.h"
#include "model/internal/parameters.h"
#include "tests/model/model_test_util.h"
#include "tests/model/reference_model.h"
#include "tests/support/tolerance.h"

namespace headeye {
namespace {

using ::headeye::testing::Describe;
using ::headeye::testing::kLockDeg;
using ::headeye::testing::MatchesReference;
using ::headeye::testing::Near;
using ::headeye::testing::PlanOf;
using ::headeye::testing::Request;
namespace ref = ::headeye::testing::reference;

std::vector<double> SweepAngles() {
  std::vector<double> angles;
  for (int x = -90; x <= 90; x += 5) angles.push_back(x);
  for (double x : {-77.7, -33.3, -0.25, 1e-6, 0.001, 12.345, 61.3, 89.999}) {
    angles.push_back(x);
  }
  return angles;
}
const double kSweepTimes[] = {0.3, 0.5, 0.75, 1.0, 1.3, 2.0, 3.7, 60.0};
const double kSweepFps[] = {24.0, 29.97, 30.0, 60.0, 120.0, 1000.0};
const SynthesisMode kModes[] = {SynthesisMode::kGazeLocked,
                                SynthesisMode::kPaper};

// Calls `check` with the plan of every request of the sweep; stops at the
// first fatal failure so a broken model reports one request, not thousands.
void ForEachSweepPlan(const std::function<void(const GazePlan&)>& check) {
  for (SynthesisMode mode : kModes) {
    for (double x : SweepAngles()) {
      for (double t : kSweepTimes) {
        for (double fps : kSweepFps) {
          const GazeRequest request = Request(x, t, fps, mode);
          SCOPED_TRACE(Describe(request));
          check(PlanOf(request));
          if (::testing::Test::HasFatalFailure()) return;
        }
      }
    }
  }
}

bool IsPaper(const GazePlan& plan) {
  return plan.request.mode == SynthesisMode::kPaper;
}

// The frames of a clip match the spec's formulas (the reference model) to
// 1e-9 degrees, and N and every t_i are D6's.
TEST(SweepTest, EveryFrameFollowsTheFormulas) {
  ForEachSweepPlan([](const GazePlan& plan) {
    const GazeRequest& r = plan.request;
    ASSERT_EQ(plan.frame_count,
              ref::FrameCount(r.angle_deg, r.display_time_s, r.fps));
    for (uint32_t i = 0; i < plan.frame_count; ++i) {
      const Frame f = EvaluateFrame(plan, i);
      ASSERT_EQ(f.index, i);
      ASSERT_EQ(f.time_s, i / r.fps);
      ASSERT_TRUE(MatchesReference(
          f,
          ref::Evaluate(r.angle_deg, r.display_time_s, IsPaper(plan), f.time_s),
          kLockDeg, "frame " + std::to_string(i)));
    }
  });
}

// How far each curve of `plan` can move between t0 < t1 according to the
// spec: the total variation of each part's g over the interval times the
// part's amplitude, from the reference model's own parameters.
struct StepBounds {
  double head, eye, gaze;
};
StepBounds BoundsBetween(const GazePlan& plan, double t0, double t1) {
  const GazeRequest& r = plan.request;
  const double a = std::fabs(r.angle_deg);
  const ref::Params p = ref::ParamsAt(a, r.display_time_s);
  const ref::Timeline tl = ref::TimelineOf(p);
  const double v_sac =
      ref::PartVariation(t0, t1, tl.t_e2, tl.d_e2, ref::kAE2, ref::kBE2);
  const double v_vor =
      ref::PartVariation(t0, t1, tl.t_e3, tl.d_e3, ref::kAE3, ref::kBE3);
  const double v_head =
      ref::PartVariation(t0, t1, tl.t_h2, tl.d_h2, ref::kAH2, ref::kBH2);
  StepBounds b;
  if (IsPaper(plan)) {
    b.head = p.th_h2 * v_head;
    b.eye = p.th_e2 * v_sac + p.th_e3 * v_vor;
  } else {
    // E = clamp(G* - H): the clamp is 1-Lipschitz, so E moves no more than
    // G* and H together.
    b.head = ref::HeadShare(p) * a * v_head;
    b.eye = a * v_sac + b.head;
  }
  b.gaze = b.head + b.eye;
  return b;
}

// Asserts that no curve moved from `from` to `to` further than the spec's
// curves can in between (+ `slack` for rounding).
::testing::AssertionResult StepWithinBounds(const GazePlan& plan,
                                            const Frame& from, const Frame& to,
                                            double slack) {
  const StepBounds b = BoundsBetween(plan, from.time_s, to.time_s);
  const double steps[3] = {to.head_yaw_deg - from.head_yaw_deg,
                           to.eye_yaw_deg - from.eye_yaw_deg,
                           to.gaze_yaw_deg - from.gaze_yaw_deg};
  const double bounds[3] = {b.head, b.eye, b.gaze};
  const char* names[3] = {"head", "eye", "gaze"};
  for (int k = 0; k < 3; ++k) {
    if (!(std::fabs(steps[k]) <= bounds[k] + slack)) {
      return ::testing::AssertionFailure()
             << names[k] << " moved " << steps[k]
             << " between t = " << from.time_s << " and " << to.time_s
             << ", the curve allows " << bounds[k];
    }
  }
  return ::testing::AssertionSuccess();
}

// Continuity: between two frames a curve moves no further than the spec's
// curve can, so no part starts anywhere but where the previous one ended.
TEST(SweepTest, ContinuityStepsBoundedByTheCurve) {
  ForEachSweepPlan([](const GazePlan& plan) {
    Frame prev = EvaluateFrame(plan, 0);
    for (uint32_t i = 1; i < plan.frame_count; ++i) {
      const Frame f = EvaluateFrame(plan, i);
      ASSERT_TRUE(StepWithinBounds(plan, prev, f, 1e-9))
          << "frames " << i - 1 << ".." << i;
      prev = f;
    }
  });
}

// Continuity at each part boundary, probed on the continuous curves: from
// 1e-10 s before the boundary to the boundary, every curve moves only as
// far as the spec's curves do (each part starts where the previous one
// ended; every shape ends at exactly g(1) = 1). A part that started at a
// wrong value, or a shape not divided by its end value, jumps by far more.
TEST(BoundaryTest, EachPartStartsWherePreviousEnded) {
  for (SynthesisMode mode : kModes) {
    for (double x : SweepAngles()) {
      for (double t : kSweepTimes) {
        const GazePlan plan = PlanOf(Request(x, t, 30, mode));
        SCOPED_TRACE(Describe(plan.request));
        for (double b :
             {plan.eye_saccade.start_s, plan.eye_saccade.end_s,
              plan.eye_vor.end_s, plan.eye_paper_end_s,
              plan.head_movement.start_s, plan.head_movement.end_s}) {
          const Frame left = EvaluateAt(plan, b - 1e-10);
          const Frame at = EvaluateAt(plan, b);
          EXPECT_TRUE(StepWithinBounds(plan, left, at, 1e-10))
              << "boundary " << b;
        }
      }
    }
  }
}

// PAPER: end values theta^E_2 - theta^E_3 (eye), theta^H_2 (head) from the
// last motion on; the timeline is D6's.
TEST(SweepTest, PaperEndValuesAndTimes) {
  ForEachSweepPlan([](const GazePlan& plan) {
    if (!IsPaper(plan)) return;
    const GazeRequest& r = plan.request;
    const double s = ref::Sign(r.angle_deg);
    const ref::Params p =
        ref::ParamsAt(std::fabs(r.angle_deg), r.display_time_s);
    const ref::Timeline tl = ref::TimelineOf(p);
    ASSERT_NEAR(plan.eye_saccade.start_s, tl.t_e2, 1e-12);
    ASSERT_NEAR(plan.eye_saccade.end_s, tl.t_e3, 1e-12);
    ASSERT_NEAR(plan.eye_vor.end_s, tl.t_e4, 1e-12);
    ASSERT_NEAR(plan.head_movement.start_s, tl.t_h2, 1e-12);
    ASSERT_NEAR(plan.head_movement.end_s, tl.t_h3, 1e-12);
    ASSERT_NEAR(plan.end_time_s, std::max({r.display_time_s, tl.t_e4, tl.t_h3}),
                1e-12);
    const double eye_end = s * (p.th_e2 - p.th_e3), head_end = s * p.th_h2;
    const uint32_t first_still = static_cast<uint32_t>(std::ceil(
        std::max(plan.eye_vor.end_s, plan.head_movement.end_s) * r.fps));
    ASSERT_LT(first_still, plan.frame_count);  // t_end >= both ends.
    for (uint32_t i = first_still; i < plan.frame_count; ++i) {
      const Frame f = EvaluateFrame(plan, i);
      ASSERT_TRUE(Near(f.eye_yaw_deg, eye_end, 1e-9, "eye end"));
      ASSERT_TRUE(Near(f.head_yaw_deg, head_end, 1e-9, "head end"));
      ASSERT_TRUE(Near(f.gaze_yaw_deg, eye_end + head_end, 1e-9, "gaze end"));
      ASSERT_EQ(f.eye_phase, EyePhase::kFixation);
      ASSERT_EQ(f.head_phase, HeadPhase::kHold);
    }
  });
}

// GAZE_LOCKED: |G - X| < 1e-9 from max(t_E3, the time the eye leaves the OMR
// clamp for good) on; |E| <= OMR always; gaze velocity 0 during the VOR
// wherever the eye is inside its range (at the limit the head carries the
// gaze, see GazeLockedClampTest).
TEST(SweepTest, GazeLockedHoldsTheTarget) {
  ForEachSweepPlan([](const GazePlan& plan) {
    if (IsPaper(plan)) return;
    const GazeRequest& r = plan.request;
    const double x = r.angle_deg;
    // The last frame at which the eye is at its limit, -1 if none.
    int64_t last_clamped = -1;
    std::vector<Frame> frames(plan.frame_count);
    EvaluateFrames(plan, 0, absl::MakeSpan(frames));
    for (const Frame& f : frames) {
      ASSERT_LE(std::fabs(f.eye_yaw_deg), plan.oculomotor_range_deg)
          << "frame " << f.index;
      if (std::fabs(f.eye_yaw_deg) == plan.oculomotor_range_deg) {
        last_clamped = f.index;
      }
    }
    // Where the eye is at its limit, the reference agrees it must be there
    // (|X - H(t)| >= OMR), so the clamp is not an artefact.
    for (const Frame& f : frames) {
      if (std::fabs(f.eye_yaw_deg) == plan.oculomotor_range_deg) {
        const ref::Sample s =
            ref::Evaluate(x, r.display_time_s, false, f.time_s);
        ASSERT_GE(std::fabs(s.eye), ref::kOmrDeg - 1e-9) << f.index;
      }
    }
    const double t_lock =
        std::max(plan.eye_saccade.end_s,
                 last_clamped < 0 ? 0.0 : frames[last_clamped].time_s);
    for (const Frame& f : frames) {
      if (f.time_s >= t_lock && static_cast<int64_t>(f.index) > last_clamped) {
        ASSERT_LT(std::fabs(f.gaze_yaw_deg - x), kLockDeg)
            << "frame " << f.index << " t=" << f.time_s;
      }
    }
    for (size_t i = 1; i < frames.size(); ++i) {
      const Frame& a = frames[i - 1];
      const Frame& b = frames[i];
      if (a.eye_phase == EyePhase::kVor && b.eye_phase == EyePhase::kVor &&
          std::fabs(a.eye_yaw_deg) < plan.oculomotor_range_deg &&
          std::fabs(b.eye_yaw_deg) < plan.oculomotor_range_deg) {
        ASSERT_LT(std::fabs(b.gaze_yaw_deg - a.gaze_yaw_deg), kLockDeg)
            << "frames " << a.index << ".." << b.index;
      }
    }
    // If the head's final angle leaves the eye within range, the clip ends
    // on the target (model-spec section 5).
    const Frame& last = frames.back();
    if (std::fabs(x - last.head_yaw_deg) <= plan.oculomotor_range_deg) {
      ASSERT_LT(std::fabs(last.gaze_yaw_deg - x), kLockDeg);
    }
  });
}

// |E| <= OMR between frames too, densely.
TEST(GazeLockedTest, EyeWithinRangeDensely) {
  for (double x : {-90.0, -75.0, 70.0, 85.0, 90.0}) {
    for (double t : {0.5, 0.75, 1.0, 2.0}) {
      const GazePlan plan =
          PlanOf(Request(x, t, 30, SynthesisMode::kGazeLocked));
      for (int k = 0; k <= 20000; ++k) {
        const double time = plan.end_time_s * k / 20000;
        ASSERT_LE(std::fabs(EvaluateAt(plan, time).eye_yaw_deg), 50.0)
            << x << " " << t << " " << time;
      }
    }
  }
}

// Mirror symmetry (D2): -X gives the negated curves, to the bit, with the
// same phases and length.
TEST(SweepTest, MirrorSymmetry) {
  ForEachSweepPlan([](const GazePlan& plan) {
    const GazeRequest& r = plan.request;
    if (!(r.angle_deg > 0)) return;
    const GazePlan mirror =
        PlanOf(Request(-r.angle_deg, r.display_time_s, r.fps, r.mode));
    ASSERT_EQ(mirror.frame_count, plan.frame_count);
    ASSERT_EQ(mirror.end_time_s, plan.end_time_s);
    for (uint32_t i = 0; i < plan.frame_count; ++i) {
      const Frame f = EvaluateFrame(plan, i), m = EvaluateFrame(mirror, i);
      ASSERT_EQ(m.head_yaw_deg, -f.head_yaw_deg) << i;
      ASSERT_EQ(m.eye_yaw_deg, -f.eye_yaw_deg) << i;
      ASSERT_EQ(m.gaze_yaw_deg, -f.gaze_yaw_deg) << i;
      ASSERT_EQ(m.eye_phase, f.eye_phase) << i;
      ASSERT_EQ(m.head_phase, f.head_phase) << i;
      ASSERT_EQ(m.time_s, f.time_s) << i;
    }
  });
}

// Interpolation (D3): T = 0.75 gives parameters exactly halfway between rows
// 0.5 and 1.0 at every angle of the sweep (and likewise 1.25, 1.75).
TEST(SweepTest, InterpolationHalfway) {
  const ModelTables& tables = DefaultModelTables();
  const double pairs[][3] = {
      {0.5, 0.75, 1.0}, {1.0, 1.25, 1.5}, {1.5, 1.75, 2.0}};
  for (double x : SweepAngles()) {
    const double a = std::fabs(x);
    for (const auto& pair : pairs) {
      const ParameterSet<double> lo = EvaluateParameters(tables, a, pair[0]);
      const ParameterSet<double> mid = EvaluateParameters(tables, a, pair[1]);
      const ParameterSet<double> hi = EvaluateParameters(tables, a, pair[2]);
      const ref::Params rp = ref::ParamsAt(a, pair[1]);
      const double ref_values[8] = {rp.te1,   rp.te2, rp.te3, rp.th_e2,
                                    rp.th_e3, rp.th1, rp.th2, rp.th_h2};
      for (int p = 0; p < kParameterCount; ++p) {
        const double l = lo.*kParameterMembers<double>[p];
        const double h = hi.*kParameterMembers<double>[p];
        const double m = mid.*kParameterMembers<double>[p];
        EXPECT_EQ(m, (l + h) / 2) << x << " " << pair[1] << " " << p;
        EXPECT_NEAR(m, ref_values[p], 1e-12) << x << " " << pair[1] << " " << p;
      }
    }
    // The plan carries those parameters.
    const GazePlan plan = PlanOf(Request(x, 0.75, 30, SynthesisMode::kPaper));
    const ParameterSet<double> expected = EvaluateParameters(tables, a, 0.75);
    for (int p = 0; p < kParameterCount; ++p) {
      EXPECT_EQ(plan.parameters.*kParameterMembers<double>[p],
                expected.*kParameterMembers<double>[p]);
    }
  }
}

// Sampling (D1, D6): frame i at f Hz and frame 2i at 2f Hz are the same
// instant, and the curves there agree to 1e-9 degrees.
TEST(SweepTest, SamplingAgreesAcrossRates) {
  const double pairs[][2] = {
      {30, 60}, {60, 120}, {24, 48}, {29.97, 59.94}, {500, 1000}};
  for (SynthesisMode mode : kModes) {
    for (double x : SweepAngles()) {
      for (double t : kSweepTimes) {
        if (t > 4) continue;  // 60 s adds only hold frames here.
        for (const auto& pair : pairs) {
          const GazePlan slow = PlanOf(Request(x, t, pair[0], mode));
          const GazePlan fast = PlanOf(Request(x, t, pair[1], mode));
          SCOPED_TRACE(Describe(slow.request));
          for (uint32_t i = 0; i < slow.frame_count && 2 * i < fast.frame_count;
               ++i) {
            const Frame a = EvaluateFrame(slow, i);
            const Frame b = EvaluateFrame(fast, 2 * i);
            ASSERT_EQ(a.time_s, b.time_s) << i;
            ASSERT_LT(std::fabs(a.head_yaw_deg - b.head_yaw_deg), kLockDeg);
            ASSERT_LT(std::fabs(a.eye_yaw_deg - b.eye_yaw_deg), kLockDeg);
            ASSERT_LT(std::fabs(a.gaze_yaw_deg - b.gaze_yaw_deg), kLockDeg);
          }
          // Both clips reach the same t_end.
          ASSERT_EQ(slow.end_time_s, fast.end_time_s);
        }
      }
    }
  }
}

}  // namespace
}  // namespace headeye
