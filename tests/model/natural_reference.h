// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// A second implementation of NATURAL, written from the formulas in
// docs/model.md ("NATURAL") for the tests to compare the library against.
// Like reference_model.h (whose tables and timeline it uses) it shares no
// code with model/: its own minimum jerk, its own skewed profile (built from
// the half-areas of the velocity bump, not the library's mirrored halves),
// its own soft limit and its own landing time (the closed-form root of the
// band condition and a bisection on the head's profile, where the library
// bisects on time with the frames' arithmetic).

#ifndef HEADEYE_TESTS_MODEL_NATURAL_REFERENCE_H_
#define HEADEYE_TESTS_MODEL_NATURAL_REFERENCE_H_

#include <algorithm>
#include <cmath>

#include "tests/model/reference_model.h"

namespace headeye::testing::natural_reference {

namespace ref = ::headeye::testing::reference;

// docs/model.md, NATURAL's constants.
inline constexpr double kDurationScale = 1.15;
inline constexpr double kSkewLong = 1.0 / 3.0, kSkewShort = 0.45;
inline constexpr double kSkewTauS = 0.040;
inline constexpr double kBandDeg = 0.1 * ref::kOmrDeg;      // w0 = 5.
inline constexpr double kReleaseDeg = 0.05 * ref::kOmrDeg;  // R0 = 2.5.

// Bahill, Clark and Stark's D(A) and Baloh et al.'s V(A), written again.
inline double BahillDurationS(double a) { return 0.021 + 0.0022 * a; }
inline double BalohPeakVelocity(double a) {
  return 700.0 * (1.0 - std::exp(-a / 14.0));
}

inline double Mj(double u) {
  if (u <= 0) return 0;
  if (u >= 1) return 1;
  return 6 * std::pow(u, 5) - 15 * std::pow(u, 4) + 10 * std::pow(u, 3);
}

// The skewed profile from its velocity: the rising half of the bump
// 30 v^2 (1 - v)^2 stretched over [0, S], the falling half over [S, 1];
// position = the area so far.
inline double Skewed(double u, double s) {
  if (u <= 0) return 0;
  if (u >= 1) return 1;
  if (u < s) return 2 * s * Mj(u / (2 * s));
  const double v = 0.5 + (u - s) / (2 * (1 - s));
  return s + 2 * (1 - s) * (Mj(v) - 0.5);
}

inline double Soft(double x, double limit, double w) {
  const double a = std::fabs(x), sg = x < 0 ? -1.0 : 1.0;
  if (a <= limit - w) return x;
  if (a >= limit + w) return sg * limit;
  return sg * (a - (a - limit + w) * (a - limit + w) / (4 * w));
}

struct Shift {
  double a, s;       // |X|, sign(X).
  ref::Timeline tl;  // The paper's timeline (model-spec D6).
  double head_end;   // r A.
  double d, skew;    // The desired gaze's duration and skewness.
  double landing;    // t_land.
};

// The coordination (docs/model.md, "Coordination"), written again: the
// head's share 0 up to 5 degrees rising along minimum jerk to the paper's
// at 10, at least (A - 40) / A; beyond the eye's band (A > 45) the head
// starts up to 0.1 s before the eye (not before 0) where the eye alone
// would leave its band, and the desired gaze
// lasts `gaze_duration_s` (the library's, whose bound tests check
// separately; 0: the main sequence).
inline Shift ShiftOf(double angle_deg, double display_time_s,
                     double gaze_duration_s = 0.0) {
  Shift sh;
  sh.a = std::fabs(angle_deg);
  sh.s = ref::Sign(angle_deg);
  const ref::Params p = ref::ParamsAt(sh.a, display_time_s);
  sh.tl = ref::TimelineOf(p);
  double share = ref::HeadShare(p);
  if (sh.a < 10) share *= Mj((sh.a - 5) / 5);
  if (sh.a > 40) share = std::max(share, (sh.a - 40) / sh.a);
  sh.head_end = share * sh.a;
  sh.d = kDurationScale * BahillDurationS(sh.a);
  sh.skew =
      kSkewLong + (kSkewShort - kSkewLong) *
                      std::exp(-(sh.d - kDurationScale * 0.021) / kSkewTauS);
  // The head leads where the main-sequence saccade with the table's head
  // would take the demand past OMR - w0 - 0.1 (sampled densely here).
  double demand = 0;
  for (int k = 1; k <= 4000; ++k) {
    const double t = sh.tl.t_e2 + sh.d * k / 4000;
    demand =
        std::max(demand, sh.a * Skewed(k / 4000.0, sh.skew) -
                             sh.head_end * Mj((t - sh.tl.t_h2) / sh.tl.d_h2));
  }
  if (demand > ref::kOmrDeg - kBandDeg - 0.1) {
    sh.tl.t_h2 = std::min(sh.tl.t_h2, std::max(0.0, sh.tl.t_e2 - 0.1));
    sh.tl.t_h3 = sh.tl.t_h2 + sh.tl.d_h2;
  }
  if (gaze_duration_s > 0) sh.d = gaze_duration_s;
  // Landing: after G* has landed at t_g the eye is in its band once
  // d_f + R + w0 R / (R + R0) <= OMR (R the head's remaining travel, all
  // that is left once G* has landed; d_f = A - r A), i.e. R <= R*, the
  // positive root of
  // R^2 + (R0 + w0 + d_f - OMR) R + (d_f - OMR) R0 = 0.
  const double t_g = sh.tl.t_e2 + sh.d;
  const double d_f = sh.a - sh.head_end;
  const double c = ref::kOmrDeg;
  const double u_g = (t_g - sh.tl.t_h2) / sh.tl.d_h2;
  const double r_g = sh.head_end * (1 - Mj(u_g));
  if (d_f >= c) {
    sh.landing = std::max(t_g, sh.tl.t_h3);
  } else {
    const double b = kReleaseDeg + kBandDeg + d_f - c;
    const double q = (d_f - c) * kReleaseDeg;
    const double r_star = (-b + std::sqrt(b * b - 4 * q)) / 2;
    if (r_g <= r_star) {
      sh.landing = t_g;
    } else {
      // mj(u) = 1 - R* / (r A), by bisection on u.
      const double target = 1 - r_star / sh.head_end;
      double lo = 0, hi = 1;
      for (int k = 0; k < 200; ++k) {
        const double mid = (lo + hi) / 2;
        (Mj(mid) < target ? lo : hi) = mid;
      }
      sh.landing = std::max(t_g, sh.tl.t_h2 + hi * sh.tl.d_h2);
    }
  }
  return sh;
}

struct Sample {
  double head, eye, gaze;
};

inline Sample Evaluate(const Shift& sh, double t) {
  const double h = sh.head_end * Mj((t - sh.tl.t_h2) / sh.tl.d_h2);
  const double g = sh.a * Skewed((t - sh.tl.t_e2) / sh.d, sh.skew);
  const double rem = (sh.head_end - h) + (sh.a - g);
  const double w = kBandDeg * rem / (rem + kReleaseDeg);
  const double e = Soft(g - h, ref::kOmrDeg, w);
  return {sh.s * h, sh.s * e, sh.s * (h + e)};
}

}  // namespace headeye::testing::natural_reference

#endif  // HEADEYE_TESTS_MODEL_NATURAL_REFERENCE_H_
