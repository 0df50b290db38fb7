// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// Mode NATURAL (behaviour-spec section 1, docs/model.md "NATURAL") checked
// as properties over a sweep: X = -90..90 in steps of 5, T in {0.5, 0.75,
// 1, 1.5, 2, 3}, fps in {24, 30, 60, 120, 240, 500, 1000}. Durations, peaks
// and accelerations are measured from the curves (densely sampled
// EvaluateAt or the frames), never taken from the plan's own numbers; what
// NATURAL keeps from GAZE_LOCKED is compared with GAZE_LOCKED's plans and
// frames; every frame is compared with an independent implementation
// (tests/model/natural_reference.h).

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "gtest/gtest.h"
#include "headeye/model/frame.h"
#include "headeye/model/plan.h"
#include "headeye/model/request.h"
#include "headeye/model/tables.h"
#include "model/internal/profiles.h"
#include "tests/model/model_test_util.h"
#include "tests/model/natural_reference.h"
#include "tests/model/reference_model.h"
#include "tests/support/tolerance.h"

namespace headeye {
namespace {

using ::headeye::testing::Describe;
using ::headeye::testing::kLockDeg;
using ::headeye::testing::PlanOf;
using ::headeye::testing::Request;
namespace nref = ::headeye::testing::natural_reference;

constexpr double kOmr = 50.0;
constexpr double kMaxAcceleration = 100000.0;  // N3, deg/s^2.

std::vector<double> SweepAngles() {
  std::vector<double> angles;
  for (int x = -90; x <= 90; x += 5) angles.push_back(x);
  return angles;
}
const double kSweepTimes[] = {0.5, 0.75, 1.0, 1.5, 2.0, 3.0};
const double kSweepFps[] = {24.0, 30.0, 60.0, 120.0, 240.0, 500.0, 1000.0};

GazePlan Natural(double x, double t, double fps) {
  return PlanOf(Request(x, t, fps, SynthesisMode::kNatural));
}
GazePlan Locked(double x, double t, double fps) {
  return PlanOf(Request(x, t, fps, SynthesisMode::kGazeLocked));
}

// Calls `check` with the NATURAL plan of every request of the sweep.
void ForEachSweepPlan(const std::function<void(const GazePlan&)>& check) {
  for (double x : SweepAngles()) {
    for (double t : kSweepTimes) {
      for (double fps : kSweepFps) {
        const GazePlan plan = Natural(x, t, fps);
        SCOPED_TRACE(Describe(plan.request));
        check(plan);
        if (::testing::Test::HasFatalFailure()) return;
      }
    }
  }
}

// Calls `check` with the NATURAL plan (at 1000 fps) of every (X, T) of the
// sweep, for the tests that sample the continuous curves.
void ForEachSweepShift(const std::function<void(const GazePlan&)>& check) {
  for (double x : SweepAngles()) {
    for (double t : kSweepTimes) {
      const GazePlan plan = Natural(x, t, 1000);
      SCOPED_TRACE(Describe(plan.request));
      check(plan);
      if (::testing::Test::HasFatalFailure()) return;
    }
  }
}

std::vector<Frame> FramesOf(const GazePlan& plan) {
  std::vector<Frame> frames(plan.frame_count);
  EvaluateFrames(plan, 0, absl::MakeSpan(frames));
  return frames;
}

// One channel of a curve sampled every dt seconds from t0, in the target's
// direction (multiplied by sign(X), so a movement towards the target is
// positive whatever the side).
struct Series {
  double t0 = 0, dt = 0;
  std::vector<double> v;
  double TimeAt(size_t k) const { return t0 + dt * static_cast<double>(k); }
  double Velocity(size_t k) const { return (v[k + 1] - v[k]) / dt; }
  double Acceleration(size_t k) const {
    return (v[k + 1] - 2 * v[k] + v[k - 1]) / (dt * dt);
  }
};
enum Channel { kHead, kEye, kGaze };
double ChannelOf(const Frame& f, Channel c) {
  return c == kHead ? f.head_yaw_deg
                    : (c == kEye ? f.eye_yaw_deg : f.gaze_yaw_deg);
}
Series Dense(const GazePlan& plan, Channel c, double t0, double t1, double dt) {
  Series s;
  s.t0 = t0;
  s.dt = dt;
  const double sign = plan.sign != 0 ? plan.sign : 1.0;
  const size_t n = static_cast<size_t>((t1 - t0) / dt) + 1;
  s.v.reserve(n);
  for (size_t k = 0; k < n; ++k) {
    s.v.push_back(sign * ChannelOf(EvaluateAt(plan, s.TimeAt(k)), c));
  }
  return s;
}

// How a sampled movement went: when it left its start value and reached its
// end value (to `eps`), its peak velocity and when, and the span over which
// the velocity exceeded a tenth of the peak.
struct Movement {
  double start_s = 0, end_s = 0;  // Departure and arrival.
  double peak_velocity = 0, peak_s = 0;
  double above_tenth_s = 0;  // Duration with velocity > 0.1 * peak.
  bool found = false;
};
Movement Measure(const Series& s, double eps) {
  Movement m;
  const double first = s.v.front(), last = s.v.back();
  size_t depart = 0, arrive = s.v.size() - 1;
  while (depart < s.v.size() && std::fabs(s.v[depart] - first) <= eps) {
    ++depart;
  }
  while (arrive > 0 && std::fabs(s.v[arrive - 1] - last) <= eps) --arrive;
  if (depart >= arrive) return m;
  m.found = true;
  m.start_s = s.TimeAt(depart - 1);
  m.end_s = s.TimeAt(arrive);
  size_t peak = 0;
  for (size_t k = 0; k + 1 < s.v.size(); ++k) {
    if (s.Velocity(k) > m.peak_velocity) {
      m.peak_velocity = s.Velocity(k);
      peak = k;
    }
  }
  m.peak_s = s.TimeAt(peak) + s.dt / 2;
  size_t lo = peak, hi = peak;
  while (lo > 0 && s.Velocity(lo - 1) > 0.1 * m.peak_velocity) --lo;
  while (hi + 2 < s.v.size() && s.Velocity(hi + 1) > 0.1 * m.peak_velocity) {
    ++hi;
  }
  m.above_tenth_s = s.dt * static_cast<double>(hi - lo + 1);
  return m;
}

// The number of velocity maxima of a sampled stretch [k0, k1): 1 for a
// single-peaked profile. Steps smaller than `noise` deg/s are ignored.
int VelocityPeaks(const Series& s, size_t k0, size_t k1, double noise) {
  int peaks = 0;
  int trend = 0;  // +1 rising, -1 falling.
  double ref = s.Velocity(k0);
  for (size_t k = k0 + 1; k < k1; ++k) {
    const double v = s.Velocity(k);
    if (v > ref + noise) {
      trend = 1;
      ref = v;
    } else if (v < ref - noise) {
      if (trend == 1) ++peaks;
      trend = -1;
      ref = v;
    }
  }
  if (trend == 1) ++peaks;  // Still rising at the end.
  return peaks;
}

// --- The mode itself --------------------------------------------------------

TEST(NaturalModeTest, NameAndValidation) {
  EXPECT_EQ(SynthesisModeName(SynthesisMode::kNatural), "NATURAL");
  GazeRequest r = Request(55, 2.0, 60, SynthesisMode::kNatural);
  EXPECT_TRUE(ValidateGazeRequest(r).ok());
  const absl::StatusOr<GazePlan> plan = MakeGazePlan(r);
  ASSERT_TRUE(plan.ok()) << plan.status();
  EXPECT_EQ(plan->request.mode, SynthesisMode::kNatural);
  // The enum's values are the wire's (headeye.v1.SynthesisMode).
  EXPECT_EQ(static_cast<int>(SynthesisMode::kGazeLocked), 1);
  EXPECT_EQ(static_cast<int>(SynthesisMode::kPaper), 2);
  EXPECT_EQ(static_cast<int>(SynthesisMode::kNatural), 3);
}

// --- Every frame against the independent implementation ---------------------

TEST(NaturalSweepTest, EveryFrameMatchesTheReference) {
  ForEachSweepPlan([](const GazePlan& plan) {
    const GazeRequest& r = plan.request;
    const nref::Shift sh = nref::ShiftOf(
        r.angle_deg, r.display_time_s,
        std::fabs(r.angle_deg) > 44.9 ? plan.natural.desired_gaze.duration_s
                                      : 0.0);
    ASSERT_NEAR(plan.eye_saccade.end_s, sh.landing, 1e-9) << "t_land";
    for (uint32_t i = 0; i < plan.frame_count; ++i) {
      const Frame f = EvaluateFrame(plan, i);
      const nref::Sample s = nref::Evaluate(sh, f.time_s);
      ASSERT_NEAR(f.head_yaw_deg, s.head, kLockDeg) << i;
      ASSERT_NEAR(f.eye_yaw_deg, s.eye, kLockDeg) << i;
      ASSERT_NEAR(f.gaze_yaw_deg, s.gaze, kLockDeg) << i;
      ASSERT_EQ(f.gaze_yaw_deg, f.head_yaw_deg + f.eye_yaw_deg) << i;
    }
  });
}

// --- Kept from GAZE_LOCKED
// ------------------------------------------------------

TEST(NaturalSweepTest, KeepsGazeLockedTimingLengthAndEnd) {
  ForEachSweepPlan([](const GazePlan& plan) {
    const GazeRequest& r = plan.request;
    const GazePlan locked = Locked(r.angle_deg, r.display_time_s, r.fps);
    const nref::Shift sh = nref::ShiftOf(r.angle_deg, r.display_time_s);
    // The parameters, the eye's onset, the head's duration, t_end and N;
    // the head's onset and share are the coordination's (the reference's).
    for (int p = 0; p < kParameterCount; ++p) {
      ASSERT_EQ(plan.parameters.*kParameterMembers<double>[p],
                locked.parameters.*kParameterMembers<double>[p]);
    }
    ASSERT_EQ(plan.eye_saccade.start_s, locked.eye_saccade.start_s);
    ASSERT_NEAR(plan.head_movement.start_s, sh.tl.t_h2, 1e-12);
    ASSERT_LE(plan.head_movement.start_s, locked.head_movement.start_s);
    ASSERT_EQ(plan.head_movement.duration_s, locked.head_movement.duration_s);
    ASSERT_NEAR(plan.head_movement.amplitude_deg, sh.s * sh.head_end, 1e-12);
    ASSERT_EQ(plan.eye_paper_end_s, locked.eye_paper_end_s);
    ASSERT_EQ(plan.end_time_s, locked.end_time_s);
    ASSERT_EQ(plan.frame_count, locked.frame_count);
    // Frame by frame: the eye's latency, and a still head and gaze before
    // their onsets.
    const std::vector<Frame> nat = FramesOf(plan), gl = FramesOf(locked);
    for (uint32_t i = 0; i < plan.frame_count; ++i) {
      const Frame& n = nat[i];
      ASSERT_EQ(n.time_s, gl[i].time_s);
      ASSERT_EQ(n.eye_phase == EyePhase::kLatency,
                gl[i].eye_phase == EyePhase::kLatency)
          << i;
      if (n.time_s < plan.head_movement.start_s) {
        ASSERT_EQ(n.head_yaw_deg, 0.0) << i;
      }
      if (n.time_s < plan.eye_saccade.start_s) {
        ASSERT_LT(std::fabs(n.gaze_yaw_deg), kLockDeg) << i;
      }
    }
    // The last frame: on the target, the eye home (behaviour-spec 5.3,
    // 5.4), the head at its end.
    ASSERT_LT(std::fabs(nat.back().gaze_yaw_deg - r.angle_deg), kLockDeg);
    ASSERT_LE(std::fabs(nat.back().eye_yaw_deg), 40.0 + 1e-9);
    ASSERT_EQ(nat.back().head_yaw_deg, plan.head_movement.amplitude_deg);
    ASSERT_EQ(plan.natural.final_gaze_deg, r.angle_deg + 0.0);
  });
}

// The onsets measured on the continuous curves: nothing moves before t_E2
// (gaze) and t_H2 (head), both move right after.
TEST(NaturalSweepTest, OnsetsMeasuredOnTheCurves) {
  ForEachSweepShift([](const GazePlan& plan) {
    if (plan.abs_angle_deg == 0) return;
    const double t_e2 = plan.eye_saccade.start_s;
    const double t_h2 = plan.head_movement.start_s;
    const double s = plan.sign;
    for (double t : {0.0, t_e2 / 2, t_e2 - 1e-9}) {
      ASSERT_LT(std::fabs(EvaluateAt(plan, t).gaze_yaw_deg), 1e-12) << t;
    }
    ASSERT_GT(s * EvaluateAt(plan, t_e2 + 1e-3).gaze_yaw_deg, 1e-6);
    for (double t : {0.0, t_h2 / 2, t_h2 - 1e-9}) {
      ASSERT_EQ(EvaluateAt(plan, t).head_yaw_deg, 0.0) << t;
    }
    if (plan.abs_angle_deg > 5) {
      ASSERT_GT(s * EvaluateAt(plan, t_h2 + 1e-3).head_yaw_deg, 0.0);
    }
  });
}

// VOR gain 1: once the gaze has landed it stays on the target to 1e-9 deg
// in every frame, the frames in VOR or FIXATION are exactly those, and the
// gaze does not move between them.
TEST(NaturalSweepTest, GazeHeldOnTargetOnceLanded) {
  ForEachSweepPlan([](const GazePlan& plan) {
    const double x = plan.request.angle_deg;
    const std::vector<Frame> frames = FramesOf(plan);
    const bool reachable = std::fabs(x - frames.back().head_yaw_deg) <= kOmr;
    if (!reachable) {
      // Head end + OMR short of the target: no VOR, the gaze moves with the
      // head to its end with the eye at the limit, then holds.
      for (const Frame& f : frames) {
        ASSERT_NE(f.eye_phase, EyePhase::kVor);
      }
      return;
    }
    for (const Frame& f : frames) {
      const bool on_target = std::fabs(f.gaze_yaw_deg - x) < kLockDeg;
      const bool landed =
          f.eye_phase == EyePhase::kVor || f.eye_phase == EyePhase::kFixation;
      if (landed) {
        ASSERT_TRUE(on_target) << "frame " << f.index;
      }
      if (x != 0 && f.eye_phase == EyePhase::kSaccade &&
          f.time_s < plan.eye_saccade.end_s - 1e-3) {
        // Well inside the saccade the gaze has not arrived yet.
        ASSERT_GT(std::fabs(f.gaze_yaw_deg - x), 1e-9) << "frame " << f.index;
      }
    }
    // Once on target, on target for good.
    size_t first = frames.size();
    for (size_t i = 0; i < frames.size(); ++i) {
      if (std::fabs(frames[i].gaze_yaw_deg - x) < kLockDeg) {
        first = i;
        break;
      }
    }
    for (size_t i = first; i < frames.size(); ++i) {
      ASSERT_LT(std::fabs(frames[i].gaze_yaw_deg - x), kLockDeg) << i;
    }
  });
}

// --- N1: the main sequence
// ---------------------------------------------------------

// For gaze saccades up to 40 deg, measured on the densely sampled gaze:
// duration (departure to arrival, and the span above a tenth of the peak
// velocity) within 25 % of D(A) = 21 ms + 2.2 ms/deg * A, peak velocity
// within 35 % of V(A) = 700 (1 - e^(-A / 14)) for A >= 5.
TEST(NaturalMainSequenceTest, DurationAndPeakVelocityUpTo40Deg) {
  ForEachSweepShift([](const GazePlan& plan) {
    const double a = plan.abs_angle_deg;
    if (a == 0 || a > 40) return;
    const double t_e2 = plan.eye_saccade.start_s;
    const Movement m =
        Measure(Dense(plan, kGaze, t_e2 - 0.01, t_e2 + 0.4, 1e-5), 1e-9);
    ASSERT_TRUE(m.found);
    const double d = nref::BahillDurationS(a);
    const double v = nref::BalohPeakVelocity(a);
    const double duration = m.end_s - m.start_s;
    EXPECT_GE(duration, 0.75 * d);
    EXPECT_LE(duration, 1.25 * d);
    EXPECT_GE(m.above_tenth_s, 0.75 * d);
    EXPECT_LE(m.above_tenth_s, 1.25 * d);
    EXPECT_GE(m.peak_velocity, 0.65 * v);
    EXPECT_LE(m.peak_velocity, 1.35 * v);
    // The measurement starts where the plan says the eye starts.
    EXPECT_NEAR(m.start_s, t_e2, 2e-5);
  });
}

// Larger shifts: the eye's saccade runs into its soft limit and the head
// carries the rest (Freedman and Sparks 1997), so the gaze shift lasts from
// the eye's onset until X - H(t) is back inside the eye's identity band
// (t_land), longer than the main sequence's D(A) wherever the target lies
// beyond the eye's band; and the gaze rises monotonically all the way.
TEST(NaturalMainSequenceTest, LargerShiftsExtendWithTheHead) {
  ForEachSweepShift([](const GazePlan& plan) {
    const double a = plan.abs_angle_deg;
    if (a <= 45) return;
    const double t_e2 = plan.eye_saccade.start_s;
    const double t_end =
        std::max(plan.eye_saccade.end_s, plan.head_movement.end_s) + 0.01;
    const Series gaze = Dense(plan, kGaze, t_e2 - 0.01, t_end, 1e-4);
    const Movement m = Measure(gaze, 1e-9);
    ASSERT_TRUE(m.found);
    EXPECT_GT(m.end_s - m.start_s, nref::BahillDurationS(a) * 1.149);
    EXPECT_NEAR(m.end_s, plan.eye_saccade.end_s, 2e-4);
    for (size_t k = 0; k + 1 < gaze.v.size(); ++k) {
      ASSERT_GE(gaze.Velocity(k), -1e-6) << gaze.TimeAt(k);
    }
    // The head carries what the eye cannot: the eye never enters its soft
    // limit's band (OMR - w0), the saccade lasts just long enough for that
    // (10 % shorter, the demand would leave the band), and it ends where
    // the desired gaze lands.
    const Series eye = Dense(plan, kEye, t_e2, t_end, 1e-4);
    for (double e : eye.v) ASSERT_LE(std::fabs(e), kOmr - 5.0);
    EXPECT_EQ(plan.eye_saccade.end_s, plan.natural.desired_gaze.end_s);
    const double d = plan.natural.desired_gaze.duration_s;
    if (d > 1.15 * MainSequenceDurationS(a) * 1.1) {
      double worst = 0;
      const double ts = plan.head_movement.start_s;
      for (int k = 0; k <= 4000; ++k) {
        const double t = t_e2 + 0.9 * d * k / 4000;
        const double g =
            a * SkewedMinimumJerk(k / 4000.0, plan.natural.saccade_skew);
        const double h = std::fabs(plan.head_movement.amplitude_deg) *
                         MinimumJerk((t - ts) / plan.head_movement.duration_s);
        worst = std::max(worst, g - h);
      }
      EXPECT_GT(worst, kOmr - 5.0) << a;
    }
  });
}

// --- N2: the profiles
// ---------------------------------------------------------------

// The gaze saccade wherever the eye carries it alone (A <= 45 deg, inside
// the eye's identity band): velocity from 0 to one peak and back to 0, the
// peak in the first half, about a third for large saccades.
TEST(NaturalProfileTest, GazeSaccadeSkewedSinglePeak) {
  ForEachSweepShift([](const GazePlan& plan) {
    const double a = plan.abs_angle_deg;
    if (a < 5 || a > 45) return;
    const double t_e2 = plan.eye_saccade.start_s;
    const Series g = Dense(plan, kGaze, t_e2 - 1e-3, t_e2 + 0.3, 1e-5);
    const Movement m = Measure(g, 1e-9);
    ASSERT_TRUE(m.found);
    const size_t k0 = static_cast<size_t>((m.start_s - g.t0) / g.dt);
    const size_t k1 = static_cast<size_t>((m.end_s - g.t0) / g.dt);
    EXPECT_EQ(VelocityPeaks(g, k0, k1, 1e-6), 1);
    // Zero velocity at both ends (the first and last sampled steps move
    // less than a tenth of a degree per second... per 10 us step).
    EXPECT_LT(g.Velocity(k0), 0.01 * m.peak_velocity);
    EXPECT_LT(std::fabs(g.Velocity(k1 - 1)), 0.01 * m.peak_velocity);
    const double fraction = (m.peak_s - m.start_s) / (m.end_s - m.start_s);
    EXPECT_LT(fraction, 0.5);
    EXPECT_GT(fraction, 0.25);
    if (a >= 30) {
      EXPECT_LT(fraction, 0.36);
    }
  });
}

// The eye's own saccade at every amplitude (also where it runs into its
// limit): one velocity peak from its onset until it stops moving towards
// the target, in the first half of the gaze saccade.
TEST(NaturalProfileTest, EyeSaccadeSinglePeakAtEveryAmplitude) {
  ForEachSweepShift([](const GazePlan& plan) {
    if (plan.abs_angle_deg < 5) return;
    const double t_e2 = plan.eye_saccade.start_s;
    const Series e = Dense(plan, kEye, t_e2, plan.eye_saccade.end_s, 1e-5);
    size_t stop = 1;
    double peak = 0;
    while (stop + 1 < e.v.size() &&
           !(peak > 0 && e.Velocity(stop) <= 1e-6 * peak)) {
      peak = std::max(peak, e.Velocity(stop));
      ++stop;
    }
    EXPECT_EQ(VelocityPeaks(e, 0, stop, 1e-6), 1);
  });
}

// The head: velocity 0 at start and end, one peak, never past its end
// angle, never back.
TEST(NaturalProfileTest, HeadSinglePeakNoOvershoot) {
  ForEachSweepShift([](const GazePlan& plan) {
    // Small glances (5 deg or less) do not move the head at all.
    if (plan.head_movement.amplitude_deg == 0) return;
    const PartPlan& hm = plan.head_movement;
    const double end = std::fabs(hm.amplitude_deg);
    const Series h =
        Dense(plan, kHead, hm.start_s - 0.01, hm.end_s + 0.01, 1e-5);
    for (size_t k = 0; k + 1 < h.v.size(); ++k) {
      ASSERT_GE(h.Velocity(k), -1e-6) << h.TimeAt(k);
      ASSERT_LE(h.v[k], end) << h.TimeAt(k);
    }
    EXPECT_EQ(VelocityPeaks(h, 0, h.v.size() - 1, 1e-6), 1);
    // Velocity at the onset and at the end, from one-sided differences.
    const double eps = 1e-6;
    const double s = plan.sign;
    EXPECT_LT(std::fabs(s *
                        (EvaluateAt(plan, hm.start_s + eps).head_yaw_deg -
                         EvaluateAt(plan, hm.start_s).head_yaw_deg) /
                        eps),
              1e-3);
    EXPECT_LT(std::fabs(s *
                        (EvaluateAt(plan, hm.end_s).head_yaw_deg -
                         EvaluateAt(plan, hm.end_s - eps).head_yaw_deg) /
                        eps),
              1e-3);
  });
}

// --- N3: smooth at any frame rate
// -------------------------------------------------

// C1 at every boundary the plan names: the derivative from the left and
// from the right agree (a velocity step of even 1 deg/s would show).
TEST(NaturalSmoothnessTest, FirstDerivativeContinuousAtBoundaries) {
  ForEachSweepShift([](const GazePlan& plan) {
    const NaturalPlan& n = plan.natural;
    const double h = 1e-7;
    for (double b :
         {n.desired_gaze.start_s,
          n.desired_gaze.start_s + n.saccade_skew * n.desired_gaze.duration_s,
          n.desired_gaze.end_s, plan.eye_saccade.end_s, plan.eye_vor.end_s,
          plan.head_movement.start_s, plan.head_movement.end_s}) {
      const Frame l = EvaluateAt(plan, b - h), m = EvaluateAt(plan, b),
                  r = EvaluateAt(plan, b + h);
      for (Channel c : {kHead, kEye, kGaze}) {
        const double left = (ChannelOf(m, c) - ChannelOf(l, c)) / h;
        const double right = (ChannelOf(r, c) - ChannelOf(m, c)) / h;
        ASSERT_LT(std::fabs(left - right), 0.1)
            << "channel " << c << " at t = " << b;
      }
    }
  });
}

// Everywhere, densely (every 10 us): no channel's acceleration (second
// difference) above 100,000 deg/s^2, which also bounds any velocity step
// to 1 deg/s (so the curves are C1 also at the soft limit's band edges,
// which the plan does not list); and |eye| <= OMR (N4).
TEST(NaturalSmoothnessTest, DenseAccelerationBoundAndRange) {
  ForEachSweepShift([](const GazePlan& plan) {
    const double t1 =
        std::max(plan.eye_vor.end_s, plan.eye_saccade.end_s) + 0.01;
    for (Channel c : {kHead, kEye, kGaze}) {
      const Series s = Dense(plan, c, 0, t1, 1e-5);
      for (size_t k = 1; k + 1 < s.v.size(); ++k) {
        ASSERT_LE(std::fabs(s.Acceleration(k)), kMaxAcceleration)
            << "channel " << c << " at t = " << s.TimeAt(k);
      }
      if (c == kEye) {
        for (double e : s.v) ASSERT_LE(std::fabs(e), kOmr);
      }
    }
  });
}

// From the frames as a client sees them: the peak eye velocity at 500 and
// at 1000 fps agree within 5 %, and no channel's acceleration at 1000 fps
// exceeds 100,000 deg/s^2.
TEST(NaturalSmoothnessTest, FrameRatesAgreeAndAccelerationBounded) {
  for (double x : SweepAngles()) {
    if (x == 0) continue;
    for (double t : kSweepTimes) {
      SCOPED_TRACE(std::to_string(x) + " " + std::to_string(t));
      double peak[2] = {0, 0};
      const double rates[2] = {500, 1000};
      for (int k = 0; k < 2; ++k) {
        const std::vector<Frame> frames = FramesOf(Natural(x, t, rates[k]));
        for (size_t i = 1; i < frames.size(); ++i) {
          peak[k] = std::max(peak[k], std::fabs(frames[i].eye_yaw_deg -
                                                frames[i - 1].eye_yaw_deg) *
                                          rates[k]);
        }
        if (rates[k] != 1000) continue;
        for (size_t i = 1; i + 1 < frames.size(); ++i) {
          for (Channel c : {kHead, kEye, kGaze}) {
            const double acc =
                (ChannelOf(frames[i + 1], c) - 2 * ChannelOf(frames[i], c) +
                 ChannelOf(frames[i - 1], c)) *
                1e6;
            ASSERT_LE(std::fabs(acc), kMaxAcceleration)
                << "channel " << c << " frame " << i;
          }
        }
      }
      EXPECT_LE(std::fabs(peak[0] - peak[1]), 0.05 * peak[1]);
    }
  }
}

// --- N4, N5
// --------------------------------------------------------------------------

TEST(NaturalSweepTest, EyeWithinRangeInEveryFrame) {
  ForEachSweepPlan([](const GazePlan& plan) {
    for (const Frame& f : FramesOf(plan)) {
      ASSERT_LE(std::fabs(f.eye_yaw_deg), plan.oculomotor_range_deg) << f.index;
    }
  });
}

// Phases: SACCADE while the gaze moves towards the target, VOR from its
// landing while the head has still to turn (as in GAZE_LOCKED, this
// includes waiting for a head that starts after the landing), the eye
// counter-rotating, FIXATION when nothing moves any more; in that order,
// each at most once.
TEST(NaturalSweepTest, PhasesFollowTheMotion) {
  ForEachSweepPlan([](const GazePlan& plan) {
    const std::vector<Frame> frames = FramesOf(plan);
    for (size_t i = 1; i < frames.size(); ++i) {
      ASSERT_GE(static_cast<int>(frames[i].eye_phase),
                static_cast<int>(frames[i - 1].eye_phase))
          << i;
      const Frame& a = frames[i - 1];
      const Frame& b = frames[i];
      if (a.eye_phase == EyePhase::kVor && b.eye_phase == EyePhase::kVor) {
        ASSERT_NE(b.head_phase, HeadPhase::kHold) << i;
        ASSERT_LT(std::fabs(b.gaze_yaw_deg - a.gaze_yaw_deg), kLockDeg) << i;
        // The eye turns against the head.
        ASSERT_LE(
            (b.eye_yaw_deg - a.eye_yaw_deg) * (b.head_yaw_deg - a.head_yaw_deg),
            0.0)
            << i;
      }
      if (a.eye_phase == EyePhase::kFixation) {
        ASSERT_EQ(b.head_phase, HeadPhase::kHold) << i;
        ASSERT_EQ(b.gaze_yaw_deg, a.gaze_yaw_deg) << i;
        ASSERT_EQ(b.eye_yaw_deg, a.eye_yaw_deg) << i;
      }
    }
  });
}

// --- Symmetry and sampling
// ---------------------------------------------------------

TEST(NaturalSweepTest, MirrorSymmetryToTheBit) {
  ForEachSweepPlan([](const GazePlan& plan) {
    const GazeRequest& r = plan.request;
    if (!(r.angle_deg > 0)) return;
    const GazePlan m = Natural(-r.angle_deg, r.display_time_s, r.fps);
    ASSERT_EQ(m.frame_count, plan.frame_count);
    ASSERT_EQ(m.eye_saccade.end_s, plan.eye_saccade.end_s);
    ASSERT_EQ(m.eye_vor.end_s, plan.eye_vor.end_s);
    ASSERT_EQ(m.natural.desired_gaze.amplitude_deg,
              -plan.natural.desired_gaze.amplitude_deg);
    for (uint32_t i = 0; i < plan.frame_count; ++i) {
      const Frame f = EvaluateFrame(plan, i), g = EvaluateFrame(m, i);
      ASSERT_EQ(g.head_yaw_deg, -f.head_yaw_deg) << i;
      ASSERT_EQ(g.eye_yaw_deg, -f.eye_yaw_deg) << i;
      ASSERT_EQ(g.gaze_yaw_deg, -f.gaze_yaw_deg) << i;
      ASSERT_EQ(g.eye_phase, f.eye_phase) << i;
      ASSERT_EQ(g.head_phase, f.head_phase) << i;
    }
  });
}

TEST(NaturalSweepTest, SamplingAgreesAcrossRates) {
  const double pairs[][2] = {{30, 60}, {24, 48}, {60, 120}, {500, 1000}};
  for (double x : SweepAngles()) {
    for (double t : kSweepTimes) {
      for (const auto& pair : pairs) {
        const GazePlan slow = Natural(x, t, pair[0]);
        const GazePlan fast = Natural(x, t, pair[1]);
        SCOPED_TRACE(Describe(slow.request));
        ASSERT_EQ(slow.end_time_s, fast.end_time_s);
        // Frame 2i of the faster clip is at frame i's time; its last frame
        // may come before the slower clip's last one's double.
        for (uint32_t i = 0; i < slow.frame_count && 2 * i < fast.frame_count;
             ++i) {
          const Frame a = EvaluateFrame(slow, i);
          const Frame b = EvaluateFrame(fast, 2 * i);
          ASSERT_EQ(a.time_s, b.time_s);
          ASSERT_LT(std::fabs(a.head_yaw_deg - b.head_yaw_deg), kLockDeg);
          ASSERT_LT(std::fabs(a.eye_yaw_deg - b.eye_yaw_deg), kLockDeg);
          ASSERT_LT(std::fabs(a.gaze_yaw_deg - b.gaze_yaw_deg), kLockDeg);
          ASSERT_EQ(a.eye_phase, b.eye_phase);
          ASSERT_EQ(a.head_phase, b.head_phase);
        }
      }
    }
  }
}

// --- The plan, by hand
// ----------------------------------------------------------------

// X = 20, T = 1.0: the desired gaze's saccade and the soft limit's
// constants, worked out from docs/model.md's formulas.
TEST(NaturalPlanTest, TwentyDegreesByHand) {
  const GazePlan plan = Natural(20, 1.0, 60);
  const NaturalPlan& n = plan.natural;
  // T^E_1 = -0.01 * 20 + 8.54 = 8.34 frames -> t_E2 = 0.278 s.
  EXPECT_NEAR(n.desired_gaze.start_s, 8.34 / 30, 1e-12);
  // D = 1.15 * (0.021 + 0.0022 * 20) = 1.15 * 0.065 = 0.07475 s.
  EXPECT_NEAR(n.desired_gaze.duration_s, 0.07475, 1e-12);
  EXPECT_NEAR(n.desired_gaze.end_s, 8.34 / 30 + 0.07475, 1e-12);
  EXPECT_EQ(n.desired_gaze.amplitude_deg, 20.0);
  // S = 1/3 + (0.45 - 1/3) e^(-(0.07475 - 0.02415) / 0.04).
  EXPECT_NEAR(n.saccade_skew,
              1.0 / 3 + (0.45 - 1.0 / 3) * std::exp(-0.0506 / 0.04), 1e-12);
  EXPECT_NEAR(n.desired_gaze_peak_velocity_deg_s, 1.875 * 20 / 0.07475, 1e-9);
  EXPECT_EQ(n.soft_limit_width_deg, 5.0);
  EXPECT_EQ(n.soft_limit_release_deg, 2.5);
  EXPECT_EQ(n.final_gaze_deg, 20.0);
  // The eye carries 20 deg alone: the gaze lands when G* does, and the
  // gaze saccade moved it by the whole 20 deg.
  EXPECT_EQ(plan.eye_saccade.end_s, n.desired_gaze.end_s);
  EXPECT_NEAR(plan.eye_saccade.amplitude_deg, 20.0, 1e-12);
  // Head: theta and r from the row T = 1.0 (model-spec section 5).
  const double th_e2 = 0.03 * 20 + 42.36, th_e3 = -0.09 * 20 + 25.21,
               th_h2 = 0.34 * 20 + 12.18;
  const double r = th_h2 / (th_e2 - th_e3 + th_h2);
  const double t_h2 = (0.11 * 20 + 8.49) / 30, d_h2 = (0.04 * 20 + 16.43) / 30;
  EXPECT_NEAR(n.head_peak_velocity_deg_s, 1.875 * r * 20 / d_h2, 1e-9);
  // The VOR: from G*'s landing to the head's end, the eye turns back by
  // the head's whole travel (the head had not started when the gaze
  // landed: t_H2 = 0.357 s > 0.353 s).
  ASSERT_LT(n.desired_gaze.end_s, t_h2);
  EXPECT_NEAR(plan.eye_vor.start_s, n.desired_gaze.end_s, 1e-12);
  EXPECT_NEAR(plan.eye_vor.end_s, t_h2 + d_h2, 1e-12);
  EXPECT_NEAR(plan.eye_vor.amplitude_deg, -r * 20, 1e-12);
  // Half-way through the head's movement (mj(1/2) = 1/2) the eye holds
  // 20 - r * 10 and the gaze 20.
  const Frame mid = EvaluateAt(plan, t_h2 + d_h2 / 2);
  EXPECT_NEAR(mid.head_yaw_deg, r * 10, 1e-12);
  EXPECT_NEAR(mid.eye_yaw_deg, 20 - r * 10, 1e-12);
  EXPECT_EQ(mid.eye_phase, EyePhase::kVor);
  // At the saccade's velocity peak (u = S) the gaze has covered S * 20.
  const Frame peak =
      EvaluateAt(plan, n.desired_gaze.start_s +
                           n.saccade_skew * n.desired_gaze.duration_s);
  EXPECT_NEAR(peak.gaze_yaw_deg, n.saccade_skew * 20, 1e-9);
  EXPECT_EQ(peak.eye_phase, EyePhase::kSaccade);
}

// X = 90, T = 0.5: the paper's head end, 38.15 deg, plus the OMR would
// fall short of 90 (model-spec section 5's 88.15 deg). The coordination
// turns the head to 50 deg so that the eye ends home at 40 deg: the target
// is reached, and the gaze saccade ends where the desired gaze lands.
TEST(NaturalPlanTest, NinetyDegreesBeyondReach) {
  const GazePlan plan = Natural(90, 0.5, 60);
  const double head_end = plan.head_movement.amplitude_deg;
  EXPECT_NEAR(head_end, 50.0, 1e-12);
  EXPECT_EQ(plan.natural.final_gaze_deg, 90.0);
  EXPECT_EQ(plan.eye_saccade.end_s, plan.natural.desired_gaze.end_s);
  EXPECT_LT(plan.head_movement.start_s, plan.eye_saccade.start_s);
  const Frame last = EvaluateFrame(plan, plan.frame_count - 1);
  EXPECT_NEAR(last.eye_yaw_deg, 40.0, 1e-12);
  EXPECT_EQ(last.eye_phase, EyePhase::kFixation);
  EXPECT_NEAR(last.gaze_yaw_deg, 90.0, kLockDeg);
}

// X = 85, T = 0.5: the eye would end at 46.8 deg with the paper's head
// share; the head turns to 45 deg instead and the gaze lands with the
// desired gaze, exactly on the target from then on.
TEST(NaturalPlanTest, EightyFiveDegreesJustReachable) {
  const GazePlan plan = Natural(85, 0.5, 1000);
  const double head_end = plan.head_movement.amplitude_deg;
  EXPECT_NEAR(85 - head_end, 40.0, 1e-12);
  EXPECT_EQ(plan.eye_saccade.end_s, plan.natural.desired_gaze.end_s);
  const Frame last = EvaluateFrame(plan, plan.frame_count - 1);
  EXPECT_LT(std::fabs(last.gaze_yaw_deg - 85), kLockDeg);
  const Frame landed = EvaluateAt(plan, plan.eye_saccade.end_s);
  EXPECT_LT(std::fabs(landed.gaze_yaw_deg - 85), kLockDeg);
  const Frame before = EvaluateAt(plan, plan.eye_saccade.end_s - 0.01);
  EXPECT_GT(std::fabs(before.gaze_yaw_deg - 85), 1e-6);
}

TEST(NaturalPlanTest, ZeroAngleHasNoMotion) {
  const GazePlan plan = Natural(0, 1.0, 120);
  for (const Frame& f : FramesOf(plan)) {
    ASSERT_EQ(f.head_yaw_deg, 0.0);
    ASSERT_EQ(f.eye_yaw_deg, 0.0);
    ASSERT_EQ(f.gaze_yaw_deg, 0.0);
    ASSERT_FALSE(std::signbit(f.eye_yaw_deg));
  }
  EXPECT_EQ(plan.frame_count, Locked(0, 1.0, 120).frame_count);
}

// Custom tables: a zero-length head movement (a step, model-spec D5), a
// narrow eye range, a head share of 0 and of 1: finite, within range,
// ending where GAZE_LOCKED ends.
TEST(NaturalPlanTest, CustomTables) {
  ModelTables step = DefaultModelTables();
  for (DisplayTimeRow& row : step.rows) {
    row.fits.head_movement_duration = {0, 0};
  }
  ModelTables narrow = DefaultModelTables();
  narrow.oculomotor_range_deg = 8;
  ModelTables no_head = DefaultModelTables();
  for (DisplayTimeRow& row : no_head.rows) {
    row.fits.head_movement_angle = {0, 0};
  }
  ModelTables all_head = DefaultModelTables();
  for (DisplayTimeRow& row : all_head.rows) {
    row.fits.eye_saccade_angle = {0, 0};
    row.fits.eye_vor_angle = {0, 0};
  }
  for (const ModelTables* tables : {&step, &narrow, &no_head, &all_head}) {
    for (double x : {-90.0, -30.0, 5.0, 60.0, 90.0}) {
      for (double t : {0.5, 1.0, 2.0}) {
        const GazeRequest r = Request(x, t, 120, SynthesisMode::kNatural);
        const GazePlan plan = PlanOf(r, *tables);
        const GazePlan locked =
            PlanOf(Request(x, t, 120, SynthesisMode::kGazeLocked), *tables);
        SCOPED_TRACE(Describe(r));
        const std::vector<Frame> frames = FramesOf(plan);
        for (const Frame& f : frames) {
          ASSERT_TRUE(std::isfinite(f.head_yaw_deg) &&
                      std::isfinite(f.eye_yaw_deg) &&
                      std::isfinite(f.gaze_yaw_deg));
          ASSERT_LE(std::fabs(f.eye_yaw_deg), tables->oculomotor_range_deg);
        }
        // The end: GAZE_LOCKED's where the head's table end already brings
        // the eye home, else the coordination's; on target where the eye
        // can reach it.
        const Frame gl = EvaluateFrame(locked, locked.frame_count - 1);
        const double home = 0.8 * tables->oculomotor_range_deg;
        if (std::fabs(x - gl.head_yaw_deg) <= home &&
            (std::fabs(x) >= 10 || gl.head_yaw_deg == 0)) {
          ASSERT_EQ(frames.back().head_yaw_deg, gl.head_yaw_deg);
          ASSERT_EQ(frames.back().gaze_yaw_deg, gl.gaze_yaw_deg);
        } else {
          ASSERT_LE(std::fabs(x - frames.back().head_yaw_deg), home + 1e-9);
        }
      }
    }
  }
}

// --- The checks can fail
// --------------------------------------------------------------

// The same measurements applied to GAZE_LOCKED, whose saccade starts as a
// near-step (b^E_2 = 0.07) and creeps: they reject it. So the properties
// above are not satisfied by any curve whatever.
TEST(NaturalChecksTest, RejectGazeLockedKinematics) {
  const GazePlan plan = Locked(20, 1.0, 1000);
  const double t_e2 = plan.eye_saccade.start_s;
  const Movement m =
      Measure(Dense(plan, kGaze, t_e2 - 0.01, t_e2 + 0.4, 1e-5), 1e-9);
  ASSERT_TRUE(m.found);
  // The paper's saccade lasts 189 ms, 2.9x D(20) = 65 ms.
  EXPECT_GT(m.end_s - m.start_s, 1.25 * nref::BahillDurationS(20));
  // Its acceleration at 1000 fps is far above the bound, and the peak eye
  // velocity depends on the frame rate.
  double acc = 0, peak500 = 0, peak1000 = 0;
  const std::vector<Frame> f1000 = FramesOf(plan);
  for (size_t i = 1; i + 1 < f1000.size(); ++i) {
    acc = std::max(
        acc, std::fabs(f1000[i + 1].eye_yaw_deg - 2 * f1000[i].eye_yaw_deg +
                       f1000[i - 1].eye_yaw_deg) *
                 1e6);
    peak1000 = std::max(
        peak1000,
        std::fabs(f1000[i].eye_yaw_deg - f1000[i - 1].eye_yaw_deg) * 1000);
  }
  const std::vector<Frame> f500 = FramesOf(Locked(20, 1.0, 500));
  for (size_t i = 1; i < f500.size(); ++i) {
    peak500 = std::max(
        peak500,
        std::fabs(f500[i].eye_yaw_deg - f500[i - 1].eye_yaw_deg) * 500);
  }
  EXPECT_GT(acc, kMaxAcceleration);
  EXPECT_GT(std::fabs(peak500 - peak1000), 0.05 * peak1000);
  // Its head ends with an overshoot (a^H_2 < 0): VelocityPeaks and the
  // no-overshoot check see the head move back.
  const Series h = Dense(plan, kHead, plan.head_movement.start_s,
                         plan.head_movement.end_s, 1e-4);
  double min_velocity = 0;
  for (size_t k = 0; k + 1 < h.v.size(); ++k) {
    min_velocity = std::min(min_velocity, h.Velocity(k));
  }
  EXPECT_LT(min_velocity, -1e-3);
  // The C1 check sees the saccade's velocity step at t_E2.
  const double hh = 1e-7;
  const double left = (EvaluateAt(plan, t_e2).gaze_yaw_deg -
                       EvaluateAt(plan, t_e2 - hh).gaze_yaw_deg) /
                      hh;
  const double right = (EvaluateAt(plan, t_e2 + hh).gaze_yaw_deg -
                        EvaluateAt(plan, t_e2).gaze_yaw_deg) /
                       hh;
  EXPECT_GT(std::fabs(left - right), 0.1);
}

}  // namespace
}  // namespace headeye
