// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// The vertical dimension the paper did not measure (behaviour-spec 2.5): the
// oculomotor range as a closed curve in (yaw, pitch) and the head's vertical
// share of a gaze shift. Both are the project's decisions; docs/scripts.md,
// "The vertical decisions", gives the human data they rest on.

#ifndef HEADEYE_MODEL_INTERNAL_PITCH_H_
#define HEADEYE_MODEL_INTERNAL_PITCH_H_

#include <algorithm>
#include <cmath>

#include "headeye/model/limits.h"
#include "headeye/model/tables.h"

namespace headeye {

// kVerticalRangeRatio, the ellipse's vertical semi-axis over its horizontal
// one, is a bound of the start pose and so in limits.h.

// The head's share of the vertical part of a shift as a fraction of its
// share of the horizontal part (the paper's r): 0.6. Freedman and Sparks
// (1997) found the head's contribution falling and the eye's rising as gaze
// shifts turn from horizontal to vertical; the paper has no vertical data, so
// the factor is the project's choice inside that finding.
inline constexpr double kVerticalHeadShareRatio = 0.6;

// The eye's range relative to the head: the ellipse
// (yaw / yaw_deg)^2 + (pitch / pitch_deg)^2 <= 1, semi-axes in degrees, > 0.
struct OculomotorRange {
  double yaw_deg = 50.0;
  double pitch_deg = 40.0;
};

// {tables.oculomotor_range_deg, kVerticalRangeRatio * that}.
OculomotorRange OculomotorRangeOf(const ModelTables& tables);

// sqrt((yaw / range.yaw_deg)^2 + (pitch / range.pitch_deg)^2): <= 1 inside
// the range, 1 on its edge. NaN for a NaN input.
double OculomotorRadius(const OculomotorRange& range, double yaw_deg,
                        double pitch_deg);

// Moves an eye direction outside the range onto its edge along the ray from
// straight ahead (a radial projection: continuous, and the direction of the
// eye's deviation is kept); one inside is returned unchanged. With pitch
// exactly 0 this is std::clamp(yaw, -yaw_deg, yaw_deg) to the bit, the
// single-shift model's clamp, and the pitch stays exactly 0. After the
// projection OculomotorRadius is 1 within a few ulp.
void ClampToOculomotorRange(const OculomotorRange& range, double* yaw_deg,
                            double* pitch_deg);

// NATURAL's soft limit (profiles.h, SoftLimit) on the ellipse: the eye
// direction's normalised radius rho = OculomotorRadius is mapped through
// SoftLimit(rho, 1, width_deg / range.yaw_deg) along its ray, so the band
// is width_deg wide horizontally and kVerticalRangeRatio * width_deg
// vertically; inside 1 - width_deg / range.yaw_deg the direction is
// unchanged. Continuous with a continuous first derivative in the direction
// and in the width, never outside the ellipse. With pitch exactly 0 it is
// SoftLimit(yaw, range.yaw_deg, width_deg) to the bit (the single shift's
// NATURAL eye) and the pitch stays 0. 0 <= width_deg <= range.yaw_deg.
void SoftLimitToOculomotorRange(const OculomotorRange& range, double width_deg,
                                double* yaw_deg, double* pitch_deg);

namespace pitch_internal {

// The expressions the two tests below stand for, evaluated as written.
bool InsideSoftLimitBandExact(const OculomotorRange& range, double width_deg,
                              double yaw_deg, double pitch_deg);
bool InsideWithMarginExact(const OculomotorRange& range, double yaw_deg,
                           double pitch_deg, double margin_deg,
                           double width_deg);

// The tests run on every frame near a point target. Scaled by
// yaw_deg * pitch_deg and squared they need no division and no square
// root; that form decides unless it is within kAmbiguity (relative to the
// radius's scale) of the boundary, far above its rounding and the
// expression's (a few ulp), where the expression as written decides. So
// the result is the written expression's, bit for bit. Returns -1 where the
// normalised radius is clearly below the boundary (`bound_scaled` is the
// boundary times Y P), +1 clearly above, 0 too close to tell.
inline constexpr double kAmbiguity = 1e-9;
inline int CompareScaled(const OculomotorRange& range, double yaw_deg,
                         double pitch_deg, double bound_scaled) {
  const double a = yaw_deg * range.pitch_deg;
  const double b = pitch_deg * range.yaw_deg;
  const double q = a * a + b * b;
  const double tolerance = kAmbiguity * range.yaw_deg * range.pitch_deg;
  const double lo = bound_scaled - tolerance;
  const double hi = bound_scaled + tolerance;
  if (lo > 0.0 && q < lo * lo) return -1;
  if (hi < 0.0 || q > hi * hi) return 1;
  return 0;
}

}  // namespace pitch_internal

// True where SoftLimitToOculomotorRange leaves the direction unchanged: the
// band's inside edge, |yaw| <= yaw_deg - width_deg for pitch 0 (as the
// single shift tests it), else OculomotorRadius <= 1 - width_deg / yaw_deg.
inline bool InsideSoftLimitBand(const OculomotorRange& range, double width_deg,
                                double yaw_deg, double pitch_deg) {
  if (pitch_deg == 0.0) {
    return std::fabs(yaw_deg) <= range.yaw_deg - width_deg;
  }
  const int c = pitch_internal::CompareScaled(
      range, yaw_deg, pitch_deg, (range.yaw_deg - width_deg) * range.pitch_deg);
  if (c != 0) return c < 0;
  return pitch_internal::InsideSoftLimitBandExact(range, width_deg, yaw_deg,
                                                  pitch_deg);
}

// OculomotorRadius(range, yaw, pitch) + margin_deg / min(yaw_deg, pitch_deg)
// < 1 - width_deg / range.yaw_deg, to the bit as written: whether an eye
// within margin_deg (|yaw| + |pitch|) of this direction stays inside the
// band's inner edge (width 0: inside the range).
inline bool InsideWithMargin(const OculomotorRange& range, double yaw_deg,
                             double pitch_deg, double margin_deg,
                             double width_deg) {
  const int c = pitch_internal::CompareScaled(
      range, yaw_deg, pitch_deg,
      (range.yaw_deg - width_deg) * range.pitch_deg -
          margin_deg * std::max(range.yaw_deg, range.pitch_deg));
  if (c != 0) return c < 0;
  return pitch_internal::InsideWithMarginExact(range, yaw_deg, pitch_deg,
                                               margin_deg, width_deg);
}

}  // namespace headeye

#endif  // HEADEYE_MODEL_INTERNAL_PITCH_H_
