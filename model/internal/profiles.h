// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// Closed-form movement profiles, the building blocks of mode NATURAL
// (docs/model.md, "NATURAL"): minimum jerk, its skewed two-sided form for
// saccades, the saccadic main sequence, a C1 soft limit for the eye's range,
// and minimum jerk from a moving state. Each is a pure inline function, O(1),
// with its derivatives beside it, so code that starts a movement from
// wherever a previous one is (shifts from an arbitrary pose, retargeting
// mid-shift) can read positions and velocities off the same formulas the
// single-shift synthesis uses.
//
// Units: profiles on normalised time u (0 at the start, 1 at the end of the
// movement) return normalised position (0 to 1) and its derivatives with
// respect to u; multiply a u-derivative by amplitude / duration^k for
// degrees per second^k.

#ifndef HEADEYE_MODEL_INTERNAL_PROFILES_H_
#define HEADEYE_MODEL_INTERNAL_PROFILES_H_

#include <cmath>

namespace headeye {

// --- Minimum jerk (Flash and Hogan 1985) ----------------------------------

// The point-to-point movement that minimises the integrated squared jerk:
// p(u) = 10 u^3 - 15 u^4 + 6 u^5 on [0, 1]; 0 for u <= 0, 1 for u >= 1.
// Monotone, so it never overshoots; velocity and acceleration are 0 at both
// ends (continuous to the second derivative with the rest before and the
// hold after); single velocity peak 15/8 at u = 1/2; p(1 - u) = 1 - p(u).
// The second half is computed as 1 - p(1 - u), so that p never exceeds 1
// in floating point either (a movement never passes its end, not even by
// an ulp).
inline double MinimumJerk(double u) {
  if (u <= 0.0) return 0.0;
  if (u >= 1.0) return 1.0;
  if (u > 0.5) {
    const double v = 1.0 - u;
    return 1.0 - v * v * v * (10.0 + v * (-15.0 + 6.0 * v));
  }
  return u * u * u * (10.0 + u * (-15.0 + 6.0 * u));
}

// dp/du = 30 u^2 (1 - u)^2 on (0, 1), 0 outside.
inline double MinimumJerkVelocity(double u) {
  if (u <= 0.0 || u >= 1.0) return 0.0;
  const double v = u * (1.0 - u);
  return 30.0 * v * v;
}

// d^2p/du^2 = 60 u (1 - u) (1 - 2u) on (0, 1), 0 outside. Its largest
// magnitude is 10 / sqrt(3) (about 5.77) at u = 1/2 -+ sqrt(3)/6.
inline double MinimumJerkAcceleration(double u) {
  if (u <= 0.0 || u >= 1.0) return 0.0;
  return 60.0 * u * (1.0 - u) * (1.0 - 2.0 * u);
}

// --- Skewed minimum jerk: the saccade's shape -----------------------------

// A single-peaked movement that spends the fraction `skew` of its duration
// accelerating: the skewness of Van Opstal and Van Gisbergen (1987),
// acceleration time over total duration. Built from the two halves of the
// minimum-jerk curve, each stretched to its own part:
//   p(u) = 2 S mj(u / (2 S))                      for u < S,
//   p(u) = 1 - 2 (1 - S) mj((1 - u) / (2 (1 - S)))  for u >= S,
// with S = skew in (0, 1) and mj = MinimumJerk. Both halves meet at u = S
// with position S, velocity 15/8 and acceleration 0, so p is continuous to
// the second derivative everywhere, starts and ends at rest, rises to one
// velocity peak 15/8 at u = S (the same peak as minimum jerk, whatever the
// skew) and never overshoots. skew = 1/2 is minimum jerk itself.
// 0 for u <= 0, 1 for u >= 1.
inline double SkewedMinimumJerk(double u, double skew) {
  if (u <= 0.0) return 0.0;
  if (u >= 1.0) return 1.0;
  if (u < skew) {
    const double rise = 2.0 * skew;
    return rise * MinimumJerk(u / rise);
  }
  const double fall = 2.0 * (1.0 - skew);
  return 1.0 - fall * MinimumJerk((1.0 - u) / fall);
}

// dp/du of SkewedMinimumJerk: mj'(u / (2S)) before the peak,
// mj'((1 - u) / (2 (1 - S))) after it; 0 outside (0, 1).
inline double SkewedMinimumJerkVelocity(double u, double skew) {
  if (u <= 0.0 || u >= 1.0) return 0.0;
  if (u < skew) return MinimumJerkVelocity(u / (2.0 * skew));
  return MinimumJerkVelocity((1.0 - u) / (2.0 * (1.0 - skew)));
}

// d^2p/du^2 of SkewedMinimumJerk; 0 outside (0, 1).
inline double SkewedMinimumJerkAcceleration(double u, double skew) {
  if (u <= 0.0 || u >= 1.0) return 0.0;
  if (u < skew) {
    return MinimumJerkAcceleration(u / (2.0 * skew)) / (2.0 * skew);
  }
  const double fall = 2.0 * (1.0 - skew);
  return -MinimumJerkAcceleration((1.0 - u) / fall) / fall;
}

// --- The saccadic main sequence --------------------------------------------

// Saccade duration against amplitude, D(A) = 21 ms + 2.2 ms/deg * A (Bahill,
// Clark and Stark 1975), seconds, for amplitude_deg >= 0.
inline constexpr double kMainSequenceInterceptS = 0.021;
inline constexpr double kMainSequenceSlopeSPerDeg = 0.0022;
inline double MainSequenceDurationS(double amplitude_deg) {
  return kMainSequenceInterceptS + kMainSequenceSlopeSPerDeg * amplitude_deg;
}

// Peak saccade velocity against amplitude, V(A) = 700 * (1 - e^(-A / 14))
// deg/s (the exponential main sequence of Baloh et al. 1975), for
// amplitude_deg >= 0. NATURAL does not use it to build curves (its velocity
// follows from the duration and the profile); it is the yardstick the
// tests and docs/model.md measure NATURAL's saccades against.
inline constexpr double kMainSequencePeakVelocityDegS = 700.0;
inline constexpr double kMainSequenceVelocityScaleDeg = 14.0;
inline double MainSequencePeakVelocityDegS(double amplitude_deg) {
  return kMainSequencePeakVelocityDegS *
         (1.0 - std::exp(-amplitude_deg / kMainSequenceVelocityScaleDeg));
}

// NATURAL's saccade lasts this multiple of D(A). The profile's peak velocity
// is 15/8 * A / duration, above the human ratio of peak to mean velocity for
// small saccades (Baloh's V(5) * D(5) / 5 = 1.35); 1.15 puts the peak of a
// 5 deg saccade 21 % above V(5) while keeping the duration 15 % above D(A)
// and the velocity of 10-40 deg saccades within 10 % of V(A) (the table in
// docs/model.md).
inline constexpr double kNaturalSaccadeDurationScale = 1.15;

// Saccade skewness against duration. Van Opstal and Van Gisbergen (1987)
// found the shape of the velocity profile set by the duration: short
// saccades nearly symmetric, longer ones with ever shorter acceleration
// fractions, about a third for large saccades. NATURAL's smooth version of
// that trend: S(D) = 1/3 + (0.45 - 1/3) * e^(-(D - D0) / 40 ms), D0 the
// shortest NATURAL saccade (kNaturalSaccadeDurationScale * 21 ms), so S
// runs from 0.45 (a 0 deg saccade) through 0.42 (5 deg), 0.37 (20 deg),
// 0.34 (40 deg) towards 1/3, always in the first half.
inline constexpr double kSaccadeSkewLong = 1.0 / 3.0;
inline constexpr double kSaccadeSkewShort = 0.45;
inline constexpr double kSaccadeSkewTimeConstantS = 0.040;
inline double SaccadeSkew(double duration_s) {
  const double shortest =
      kNaturalSaccadeDurationScale * kMainSequenceInterceptS;
  const double excess = duration_s > shortest ? duration_s - shortest : 0.0;
  return kSaccadeSkewLong + (kSaccadeSkewShort - kSaccadeSkewLong) *
                                std::exp(-excess / kSaccadeSkewTimeConstantS);
}

// --- A C1 soft limit for the eye's range -----------------------------------

// The eye's angle for a demanded angle x within the range [-limit, limit]:
//   x                                      for |x| <= limit - width,
//   sign(x) * limit                        for |x| >= limit + width,
//   sign(x) * (|x| - (|x| - limit + width)^2 / (4 width))   between,
// the quadratic smooth minimum of |x| and limit over a band of half-width
// `width` around the limit. It is exactly the identity inside the band (so
// a gaze held by the eye there keeps a VOR gain of exactly 1), never exceeds
// the limit in magnitude, is continuous with a continuous first derivative
// in x and in width (the correction term and its gradient vanish at both
// edges of the band), and with width = 0 it is the hard clamp. Requires
// limit > 0 and 0 <= width <= limit.
inline double SoftLimit(double x, double limit, double width) {
  const double a = std::fabs(x);
  if (a <= limit - width) return x;
  if (a >= limit + width) return std::copysign(limit, x);
  const double d = a - limit + width;
  return std::copysign(a - d * d / (4.0 * width), x);
}

// dSoftLimit/dx: 1 inside, 0 beyond, 1 - (|x| - limit + width) / (2 width)
// in the band.
inline double SoftLimitSlope(double x, double limit, double width) {
  const double a = std::fabs(x);
  if (a <= limit - width) return 1.0;
  if (a >= limit + width) return 0.0;
  return 1.0 - (a - limit + width) / (2.0 * width);
}

// NATURAL narrows the band as the movement comes to rest, so that the eye
// ends exactly where GAZE_LOCKED's does (the target wherever head end + OMR
// reaches it, else at the limit) while a fast saccade still meets a wide,
// gentle band: width = w0 * R / (R + R0), R the travel the head and the
// desired gaze have still to go, in degrees, w0 = kSoftLimitWidthFraction *
// OMR, R0 = kSoftLimitReleaseFraction * OMR. The width is nearly w0 while
// either is far from its end and falls to 0 in proportion to R as both
// stop, where every velocity falls to 0 with it, which keeps every channel
// C1 and its acceleration bounded (docs/model.md).
inline constexpr double kSoftLimitWidthFraction = 0.1;
inline constexpr double kSoftLimitReleaseFraction = 0.05;
// remaining_deg >= 0, release_deg > 0. The result never exceeds
// full_width_deg, in floating point too (R / (R + R0) <= 1 rounds to at
// most 1), so a caller may skip the width where |x| <= limit - w0.
inline double SoftLimitWidth(double remaining_deg, double full_width_deg,
                             double release_deg) {
  return full_width_deg * (remaining_deg / (remaining_deg + release_deg));
}

// --- Minimum jerk from a moving state ---------------------------------------

// The minimum-jerk movement from position p0 with velocity v0 and
// acceleration a0 (units per second, per second^2) to rest at p1 after
// duration_s seconds: the quintic that meets those six boundary conditions
// (Flash and Hogan 1985), p(tau) = sum c[k] tau^k for tau in seconds from
// the start. It is what a movement that starts while another is still under
// way blends out of: position, velocity and acceleration continue exactly.
// duration_s > 0.
struct Quintic {
  double c[6] = {0, 0, 0, 0, 0, 0};

  double Position(double tau) const {
    return c[0] +
           tau *
               (c[1] + tau * (c[2] + tau * (c[3] + tau * (c[4] + tau * c[5]))));
  }
  double Velocity(double tau) const {
    return c[1] +
           tau * (2.0 * c[2] +
                  tau * (3.0 * c[3] + tau * (4.0 * c[4] + tau * 5.0 * c[5])));
  }
  double Acceleration(double tau) const {
    return 2.0 * c[2] +
           tau * (6.0 * c[3] + tau * (12.0 * c[4] + tau * 20.0 * c[5]));
  }
};

inline Quintic MinimumJerkFromState(double p0, double v0, double a0, double p1,
                                    double duration_s) {
  const double t = duration_s;
  const double t2 = t * t, t3 = t2 * t;
  // The quintic boundary problem's solution with end velocity and
  // acceleration 0, h = p1 - p0: c3 = (20 h - 12 v0 t - 3 a0 t^2) / (2 t^3),
  // c4 = (-30 h + 16 v0 t + 3 a0 t^2) / (2 t^4),
  // c5 = (12 h - 6 v0 t - a0 t^2) / (2 t^5).
  const double h = p1 - p0;
  Quintic q;
  q.c[0] = p0;
  q.c[1] = v0;
  q.c[2] = 0.5 * a0;
  q.c[3] = (20.0 * h - (12.0 * v0 + 3.0 * a0 * t) * t) / (2.0 * t3);
  q.c[4] = (-30.0 * h + (16.0 * v0 + 3.0 * a0 * t) * t) / (2.0 * t3 * t);
  q.c[5] = (12.0 * h - (6.0 * v0 + a0 * t) * t) / (2.0 * t3 * t2);
  return q;
}

}  // namespace headeye

#endif  // HEADEYE_MODEL_INTERNAL_PROFILES_H_
