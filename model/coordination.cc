// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0

#include "model/internal/coordination.h"

#include <algorithm>
#include <cmath>

#include "model/internal/profiles.h"

namespace headeye::internal {
namespace {

// Samples of the demand per trial duration. Between samples the demand's
// maximum can exceed the sampled one by at most about |acc| (dt / 2)^2 / 2,
// below kCoordinationMarginDeg for any saccade the tables give.
constexpr int kDemandSamples = 64;
// Bisection steps on the duration: to 1/4096 of the last growth step.
constexpr int kBisectionSteps = 12;
// Growth steps in search of a feasible duration (x kGrowth each). From
// rest the demand only falls as the saccade slows, so the first duration
// that fits bounds the shortest.
constexpr double kGrowth = 1.5;
constexpr int kGrowthSteps = 60;

}  // namespace

double NaturalHeadShare(double r, double amplitude_deg, double home_deg) {
  const double a = amplitude_deg;
  double share = r;
  if (a < kPaperShareFromDeg) {
    share = r * MinimumJerk((a - kSmallGlanceDeg) /
                            (kPaperShareFromDeg - kSmallGlanceDeg));
  }
  if (a > home_deg) share = std::max(share, (a - home_deg) / a);
  return std::clamp(share, 0.0, 1.0);
}

Coordination CoordinateShift(double amplitude_deg, double head_end_deg,
                             double eye_onset_s, double main_sequence_s,
                             double skew, double head_onset_s,
                             double head_duration_s, double limit_deg) {
  Coordination c{head_onset_s, main_sequence_s};
  const double a = amplitude_deg;
  const double bound = limit_deg - kCoordinationMarginDeg;
  if (!(a > bound)) return c;
  const auto head_at = [&](double t) {
    if (t < c.head_onset_s) return 0.0;
    if (!(head_duration_s > 0.0)) return head_end_deg;
    return head_end_deg * MinimumJerk((t - c.head_onset_s) / head_duration_s);
  };
  // True where the demand stays within the bound for a saccade of
  // duration d. After the saccade the demand A - H only falls.
  const auto fits = [&](double d) {
    for (int k = 1; k <= kDemandSamples; ++k) {
      const double t = eye_onset_s + d * k / kDemandSamples;
      const double g =
          a * SkewedMinimumJerk(static_cast<double>(k) / kDemandSamples, skew);
      if (g - head_at(t) > bound) return false;
    }
    return true;
  };
  if (fits(main_sequence_s)) return c;
  // Freedman and Sparks (1997): in gaze shifts larger than the eye's range
  // the head starts with or before the eye.
  c.head_onset_s =
      std::min(head_onset_s, std::max(0.0, eye_onset_s - kHeadLeadS));
  if (fits(main_sequence_s)) return c;
  double lo = main_sequence_s;
  double hi = main_sequence_s;
  int grow = 0;
  do {
    lo = hi;
    hi *= kGrowth;
  } while (!fits(hi) && ++grow < kGrowthSteps);
  for (int k = 0; k < kBisectionSteps; ++k) {
    const double mid = lo + (hi - lo) / 2;
    (fits(mid) ? hi : lo) = mid;
  }
  c.gaze_duration_s = hi;
  return c;
}

bool BringEyeHome(const OculomotorRange& range, const double target[2],
                  double head_end[2]) {
  const double home[2] = {kEyeHomeYawFraction * range.yaw_deg,
                          kEyeHomePitchFraction * range.pitch_deg};
  const double eye[2] = {target[0] - head_end[0], target[1] - head_end[1]};
  const double x = eye[0] / home[0];
  const double y = eye[1] / home[1];
  const double radius = std::sqrt(x * x + y * y);
  if (!(radius > 1.0 + 1e-9)) return false;
  for (int c = 0; c < 2; ++c) head_end[c] = target[c] - eye[c] / radius;
  return true;
}

}  // namespace headeye::internal
