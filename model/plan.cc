// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0

#include "headeye/model/plan.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "absl/strings/cord.h"
#include "absl/strings/str_cat.h"
#include "headeye/model/frame.h"
#include "headeye/model/numbers.h"
#include "model/internal/coordination.h"
#include "model/internal/natural.h"
#include "model/internal/parameters.h"
#include "model/internal/profiles.h"

namespace headeye {
namespace {

// A part that starts at `start_s` and lasts `frames` table frames.
PartPlan MakePart(double start_s, double frames, double table_fps,
                  double amplitude_deg, const ShapeConstants& shape) {
  PartPlan part;
  part.start_s = start_s;
  part.duration_s = frames / table_fps;  // Model-spec D1.
  part.end_s = part.start_s + part.duration_s;
  part.amplitude_deg = amplitude_deg;
  part.shape = shape;
  return part;
}

// NATURAL's own numbers (NaturalPlan) and its eye parts, once the common
// timeline, head share and head movement are in `plan`.
void PlanNatural(const ModelTables& tables, GazePlan* plan) {
  const double s = plan->sign;
  const double a = plan->abs_angle_deg;
  const double omr = plan->oculomotor_range_deg;
  NaturalPlan& n = plan->natural;

  // The desired gaze's main-sequence saccade from the eye's onset t_E2,
  // and the coordination (docs/model.md, "Coordination"): where the eye
  // alone cannot carry the shift, the head starts with the eye and the
  // saccade is stretched until the eye stays inside its identity band.
  const double main_sequence =
      kNaturalSaccadeDurationScale * MainSequenceDurationS(a);
  n.saccade_skew = SaccadeSkew(main_sequence);
  PartPlan& head = plan->head_movement;
  const internal::Coordination c = internal::CoordinateShift(
      a, std::fabs(head.amplitude_deg), plan->eye_latency.end_s, main_sequence,
      n.saccade_skew, head.start_s, head.duration_s,
      omr * (1.0 - kSoftLimitWidthFraction));
  if (c.head_onset_s != head.start_s) {
    head.start_s = c.head_onset_s;
    head.end_s = head.start_s + head.duration_s;
    plan->head_latency.duration_s = head.start_s;
    plan->head_latency.end_s = head.start_s;
  }
  const double duration = c.gaze_duration_s;
  n.desired_gaze.start_s = plan->eye_latency.end_s;
  n.desired_gaze.duration_s = duration;
  n.desired_gaze.end_s = n.desired_gaze.start_s + duration;
  n.desired_gaze.amplitude_deg = s * a;
  n.desired_gaze_peak_velocity_deg_s = s * (15.0 / 8.0) * a / duration;
  n.head_peak_velocity_deg_s =
      head.duration_s > 0
          ? (15.0 / 8.0) * head.amplitude_deg / head.duration_s + 0.0
          : 0.0;
  n.soft_limit_width_deg = kSoftLimitWidthFraction * omr;
  n.soft_limit_release_deg = kSoftLimitReleaseFraction * omr;
  const double head_end = std::fabs(head.amplitude_deg);
  n.final_gaze_deg = s * std::min(a, head_end + omr) + 0.0;

  // t_land: the first time from G*'s end on at which the eye is inside its
  // identity band. After G* has landed, |G* - H| = A - H only shrinks and
  // the band's edge OMR - w only grows (the head moves on towards its end,
  // so R = r A - H and w fall), so the band, once reached, is never left:
  // bisect on t between the end of G* (or the head's onset, R being
  // constant before it) and the head's end, with the frames' own
  // arithmetic. (A zero-length head part, a step, is in the band from its
  // onset on; the bisection then ends at once on it.)
  auto in_band = [plan](double t) {
    return internal::NaturalEyeInBand(*plan,
                                      internal::NaturalStateAt(*plan, t));
  };
  const double gaze_end = n.desired_gaze.end_s;
  double landing;
  if (in_band(gaze_end)) {
    landing = gaze_end;
  } else if (const double head_stop = std::max(gaze_end, head.end_s);
             !in_band(head_stop)) {
    // Head end + OMR short of the target: the eye stays at the edge of its
    // range and the gaze moves with the head until the head stops.
    landing = head_stop;
  } else {
    double lo = std::max(gaze_end, head.start_s);
    double hi = head_stop;
    while (true) {
      const double mid = lo + (hi - lo) / 2;
      if (!(mid > lo && mid < hi)) break;
      (in_band(mid) ? hi : lo) = mid;
    }
    landing = hi;
  }

  // The plan's eye parts as the phases see them: the gaze saccade
  // [t_E2, t_land), the VOR [t_land, max(t_land, t_H3)); amplitudes read off
  // the curve so the plan and the frames agree.
  plan->eye_saccade.start_s = n.desired_gaze.start_s;
  plan->eye_saccade.end_s = landing;
  plan->eye_saccade.duration_s = landing - n.desired_gaze.start_s;
  plan->eye_saccade.shape = tables.eye_saccade_shape;
  plan->eye_vor.start_s = landing;
  plan->eye_vor.end_s = std::max(landing, head.end_s);
  plan->eye_vor.duration_s = plan->eye_vor.end_s - landing;
  plan->eye_vor.shape = tables.eye_vor_shape;
  plan->eye_saccade.amplitude_deg =
      EvaluateAt(*plan, landing).gaze_yaw_deg -
      EvaluateAt(*plan, plan->eye_saccade.start_s).gaze_yaw_deg + 0.0;
  plan->eye_vor.amplitude_deg =
      plan->eye_vor.duration_s > 0
          ? EvaluateAt(*plan, plan->eye_vor.end_s).eye_yaw_deg -
                EvaluateAt(*plan, landing).eye_yaw_deg + 0.0
          : 0.0;
}

}  // namespace

ParameterSet<double> EvaluateParameters(const ModelTables& tables,
                                        double abs_angle_deg,
                                        double display_time_s) {
  const std::vector<DisplayTimeRow>& rows = tables.rows;
  // Model-spec D3: the row below T (k) and the weight of the row above.
  size_t k = 0;
  double w = 0.0;
  if (display_time_s >= rows.back().display_time_s) {
    k = rows.size() - 1;
  } else if (display_time_s > rows.front().display_time_s) {
    while (rows[k + 1].display_time_s <= display_time_s) ++k;
    w = (display_time_s - rows[k].display_time_s) /
        (rows[k + 1].display_time_s - rows[k].display_time_s);
  }
  ParameterSet<double> values;
  for (int p = 0; p < kParameterCount; ++p) {
    const LinearFit& low = rows[k].fits.*kParameterMembers<LinearFit>[p];
    double value = low.At(abs_angle_deg);
    if (w > 0.0) {
      const LinearFit& high = rows[k + 1].fits.*kParameterMembers<LinearFit>[p];
      value = (1.0 - w) * value + w * high.At(abs_angle_deg);
    }
    // Model-spec D5: only custom tables can go negative.
    values.*kParameterMembers<double>[p] = std::max(0.0, value);
  }
  return values;
}

absl::StatusOr<GazePlan> MakeGazePlan(const GazeRequest& request,
                                      const ModelTables& tables) {
  if (absl::Status s = ValidateGazeRequest(request); !s.ok()) return s;
  if (absl::Status s = ValidateModelTables(tables); !s.ok()) return s;

  GazePlan plan;
  plan.request = request;
  // Model-spec D2. +0.0 folds a requested -0 into 0.
  plan.abs_angle_deg = std::fabs(request.angle_deg) + 0.0;
  plan.sign =
      request.angle_deg > 0 ? 1.0 : (request.angle_deg < 0 ? -1.0 : 0.0);
  plan.model_display_time_s =
      std::clamp(request.display_time_s, tables.rows.front().display_time_s,
                 tables.rows.back().display_time_s);
  plan.parameters =
      EvaluateParameters(tables, plan.abs_angle_deg, plan.model_display_time_s);
  const ParameterSet<double>& p = plan.parameters;
  const double s = plan.sign;
  const double a = plan.abs_angle_deg;
  const double fps30 = tables.table_fps;

  // Head share (model-spec section 5): the head's part of the paper's final
  // gaze, theta^H_2 / (theta^E_2 - theta^E_3 + theta^H_2), in [0, 1].
  const double denominator =
      p.eye_saccade_angle - p.eye_vor_angle + p.head_movement_angle;
  plan.head_share =
      denominator > 0
          ? std::clamp(p.head_movement_angle / denominator, 0.0, 1.0)
          : 0.0;
  plan.oculomotor_range_deg = tables.oculomotor_range_deg;
  plan.table_fps = tables.table_fps;
  // NATURAL's share: small glances stay in the eyes, and the head turns far
  // enough to bring the eye home (docs/model.md, "Coordination").
  if (request.mode == SynthesisMode::kNatural) {
    plan.head_share = internal::NaturalHeadShare(
        plan.head_share, a,
        internal::kEyeHomeYawFraction * tables.oculomotor_range_deg);
  }

  const bool paper = request.mode == SynthesisMode::kPaper;
  // Timeline (model-spec D6): t_E2 = T^E_1, t_E3 = t_E2 + T^E_2,
  // t_E4 = t_E3 + T^E_3, t_H2 = T^H_1, t_H3 = t_H2 + T^H_2.
  plan.eye_latency = MakePart(0.0, p.eye_latency, fps30, 0.0, {});
  plan.eye_saccade = MakePart(plan.eye_latency.end_s, p.eye_saccade_duration,
                              fps30, paper ? s * p.eye_saccade_angle : s * a,
                              tables.eye_saccade_shape);
  const PartPlan paper_vor =
      MakePart(plan.eye_saccade.end_s, p.eye_vor_duration, fps30,
               -s * p.eye_vor_angle, tables.eye_vor_shape);
  plan.eye_paper_end_s = paper_vor.end_s;
  plan.head_latency = MakePart(0.0, p.head_latency, fps30, 0.0, {});
  plan.head_movement =
      MakePart(plan.head_latency.end_s, p.head_movement_duration, fps30,
               paper ? s * p.head_movement_angle : s * plan.head_share * a,
               tables.head_movement_shape);

  // The clip's length is D6's, with the table's head timing, in every mode
  // (NATURAL may start the head earlier).
  const double table_head_end_s = plan.head_movement.end_s;
  if (paper) {
    plan.eye_vor = paper_vor;
  } else if (request.mode == SynthesisMode::kNatural) {
    PlanNatural(tables, &plan);
  } else {
    // GAZE_LOCKED's VOR is the eye countering the head after the saccade:
    // [t_E3, max(t_E3, t_H3)). Its amplitude is read off the curve, so the
    // plan stays consistent with the frames, OMR clamp included.
    plan.eye_vor = paper_vor;
    plan.eye_vor.end_s =
        std::max(plan.eye_saccade.end_s, plan.head_movement.end_s);
    plan.eye_vor.duration_s = plan.eye_vor.end_s - plan.eye_vor.start_s;
    plan.eye_vor.amplitude_deg =
        plan.eye_vor.duration_s > 0
            ? EvaluateAt(plan, plan.eye_vor.end_s).eye_yaw_deg -
                  EvaluateAt(plan, plan.eye_vor.start_s).eye_yaw_deg + 0.0
            : 0.0;
  }

  plan.end_time_s = std::max(
      {request.display_time_s, plan.eye_paper_end_s, table_head_end_s});
  // Valid requests with the built-in tables give N <= 60,001-odd; tables
  // that ValidateModelTables accepts can still be extreme enough (finite
  // but huge durations, a tiny table_fps) for N to leave uint32, and the
  // cast would then be undefined behaviour (found by fuzz/tables_fuzzer).
  const double frames = std::ceil(plan.end_time_s * request.fps - 1e-9) + 1.0;
  if (!(frames <= static_cast<double>(std::numeric_limits<uint32_t>::max()))) {
    return absl::InvalidArgumentError(absl::StrCat(
        "model tables: the clip would be ", FormatShortest(plan.end_time_s),
        " s long at ", FormatShortest(request.fps),
        " fps, more than 4294967295 frames; the tables' durations are out of "
        "any usable range"));
  }
  plan.frame_count = static_cast<uint32_t>(frames);
  return plan;
}

absl::Status CheckStartFrame(const GazePlan& plan, uint32_t start_frame) {
  if (start_frame < plan.frame_count) return absl::OkStatus();
  absl::Status status = absl::OutOfRangeError(
      absl::StrCat("start_frame must be less than the clip's frame count N = ",
                   plan.frame_count, " (frames 0..", plan.frame_count - 1,
                   "); got ", start_frame));
  status.SetPayload(kFieldPayloadUrl, absl::Cord(kStartFrameField));
  return status;
}

}  // namespace headeye
