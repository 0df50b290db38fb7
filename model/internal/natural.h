// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// NATURAL's closed form at one instant, private to the model library: the
// frame evaluation (frame.cc) and the planner's search for the landing time
// (plan.cc) both call it, so the plan's phase boundaries come from exactly
// the arithmetic the frames use.

#ifndef HEADEYE_MODEL_INTERNAL_NATURAL_H_
#define HEADEYE_MODEL_INTERNAL_NATURAL_H_

#include <cmath>

#include "headeye/model/plan.h"
#include "model/internal/profiles.h"

namespace headeye::internal {

// Magnitudes (the target's side taken as positive; multiply by plan.sign)
// at time t, and where t lies in the head's movement (0 before, 1 inside,
// 2 after).
struct NaturalState {
  double head;          // H = r A mj((t - t_H2) / T^H_2).
  double desired_gaze;  // G* = A p((t - t_E2) / D; S).
  double remaining;     // R = (r A - H) + (A - G*), the travel left.
  int head_where;
};

__attribute__((always_inline)) inline NaturalState NaturalStateAt(
    const GazePlan& plan, double t) {
  const NaturalPlan& n = plan.natural;
  const PartPlan& hm = plan.head_movement;
  // |s r A| = r A exactly: multiplying by s = +-1 only flips the sign.
  const double head_end = std::fabs(hm.amplitude_deg);
  NaturalState st;
  if (t < hm.start_s) {
    st.head = 0.0;
    st.head_where = 0;
  } else if (t < hm.end_s) {
    st.head = head_end * MinimumJerk((t - hm.start_s) / hm.duration_s);
    st.head_where = 1;
  } else {
    st.head = head_end;
    st.head_where = 2;
  }
  const PartPlan& g = n.desired_gaze;
  if (t < g.start_s) {
    st.desired_gaze = 0.0;
  } else if (t < g.end_s) {
    st.desired_gaze =
        plan.abs_angle_deg *
        SkewedMinimumJerk((t - g.start_s) / g.duration_s, n.saccade_skew);
  } else {
    st.desired_gaze = plan.abs_angle_deg;
  }
  st.remaining = (head_end - st.head) + (plan.abs_angle_deg - st.desired_gaze);
  return st;
}

// The eye's magnitude at that state: SoftLimit(G* - H, OMR, w) with
// w = SoftLimitWidth(R, w0, R0). w never exceeds w0 (SoftLimitWidth), so
// where |G* - H| <= OMR - w0 the eye is G* - H whatever w is: the width,
// and its division, are computed only near the limit. The result is the
// same to the bit as computing w always.
__attribute__((always_inline)) inline double NaturalEye(
    const GazePlan& plan, const NaturalState& st) {
  const NaturalPlan& n = plan.natural;
  const double x = st.desired_gaze - st.head;
  if (std::fabs(x) <= plan.oculomotor_range_deg - n.soft_limit_width_deg) {
    return x;
  }
  return SoftLimit(x, plan.oculomotor_range_deg,
                   SoftLimitWidth(st.remaining, n.soft_limit_width_deg,
                                  n.soft_limit_release_deg));
}

// True where the eye is in the soft limit's identity band, |G* - H| <=
// OMR - w: the eye is then exactly G* - H and the gaze exactly G*.
inline bool NaturalEyeInBand(const GazePlan& plan, const NaturalState& st) {
  const NaturalPlan& n = plan.natural;
  return std::fabs(st.desired_gaze - st.head) <=
         plan.oculomotor_range_deg - SoftLimitWidth(st.remaining,
                                                    n.soft_limit_width_deg,
                                                    n.soft_limit_release_deg);
}

}  // namespace headeye::internal

#endif  // HEADEYE_MODEL_INTERNAL_NATURAL_H_
