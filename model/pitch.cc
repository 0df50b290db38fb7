// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// The oculomotor range in (yaw, pitch) and its projection.

#include "model/internal/pitch.h"

#include <algorithm>
#include <cmath>

#include "model/internal/profiles.h"

namespace headeye {

OculomotorRange OculomotorRangeOf(const ModelTables& tables) {
  return {tables.oculomotor_range_deg,
          kVerticalRangeRatio * tables.oculomotor_range_deg};
}

double OculomotorRadius(const OculomotorRange& range, double yaw_deg,
                        double pitch_deg) {
  const double x = yaw_deg / range.yaw_deg;
  const double y = pitch_deg / range.pitch_deg;
  return std::sqrt(x * x + y * y);
}

void ClampToOculomotorRange(const OculomotorRange& range, double* yaw_deg,
                            double* pitch_deg) {
  if (*pitch_deg == 0.0) {
    // The horizontal model exactly (model-spec section 5), so that a
    // yaw-only script reproduces the single shift to the bit.
    *yaw_deg = std::clamp(*yaw_deg, -range.yaw_deg, range.yaw_deg);
    return;
  }
  const double x = *yaw_deg / range.yaw_deg;
  const double y = *pitch_deg / range.pitch_deg;
  const double radius_squared = x * x + y * y;
  if (radius_squared <= 1.0) return;
  const double scale = 1.0 / std::sqrt(radius_squared);
  *yaw_deg *= scale;
  *pitch_deg *= scale;
}

void SoftLimitToOculomotorRange(const OculomotorRange& range, double width_deg,
                                double* yaw_deg, double* pitch_deg) {
  if (*pitch_deg == 0.0) {
    *yaw_deg = SoftLimit(*yaw_deg, range.yaw_deg, width_deg);
    return;
  }
  const double band = width_deg / range.yaw_deg;
  const double radius = OculomotorRadius(range, *yaw_deg, *pitch_deg);
  if (radius <= 1.0 - band) return;
  const double scale = SoftLimit(radius, 1.0, band) / radius;
  *yaw_deg *= scale;
  *pitch_deg *= scale;
}

namespace pitch_internal {

bool InsideSoftLimitBandExact(const OculomotorRange& range, double width_deg,
                              double yaw_deg, double pitch_deg) {
  return OculomotorRadius(range, yaw_deg, pitch_deg) <=
         1.0 - width_deg / range.yaw_deg;
}

bool InsideWithMarginExact(const OculomotorRange& range, double yaw_deg,
                           double pitch_deg, double margin_deg,
                           double width_deg) {
  return OculomotorRadius(range, yaw_deg, pitch_deg) +
             margin_deg / std::min(range.yaw_deg, range.pitch_deg) <
         1.0 - width_deg / range.yaw_deg;
}

}  // namespace pitch_internal

}  // namespace headeye
