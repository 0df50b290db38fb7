// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// A GazePlan is the plan view of a single-shift clip: everything a request
// fixes before any frame is sampled, the parameters at (A, T), the timeline
// of every part, the head share and the clip's length. It is what the Plan
// RPC returns and what an engine reads to evaluate frames itself; the clip
// that synthesizes the frames is a Clip (clip.h).
//
//   absl::StatusOr<headeye::Clip> clip = headeye::Clip::MakeShift(
//       {.angle_deg = 55, .display_time_s = 2, .fps = 60});
//   const headeye::GazePlan& plan = *clip->plan();
//   plan.head_movement.start_s;   // t_H2, seconds from the onset.
//   plan.head_share;              // r in [0, 1].

#ifndef HEADEYE_MODEL_PLAN_H_
#define HEADEYE_MODEL_PLAN_H_

#include <cstdint>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "headeye/model/request.h"
#include "headeye/model/tables.h"

namespace headeye {

// One part of a curve on the timeline: it covers the half-open interval
// [start_s, end_s) (model-spec D7), moving by amplitude_deg along the shape
// g(u; shape.a, shape.b), u = (t - start_s) / duration_s. A part of zero
// duration is a step at start_s (model-spec D5).
struct PartPlan {
  double start_s = 0.0;        // Seconds from target onset, >= 0.
  double duration_s = 0.0;     // Seconds, >= 0.
  double end_s = 0.0;          // start_s + duration_s, computed once so that
                               // consecutive parts share the exact boundary.
  double amplitude_deg = 0.0;  // Signed change over the part, degrees.
  ShapeConstants shape;        // Ignored for latency parts.
};

// NATURAL's own numbers (behaviour-spec section 1; docs/model.md,
// "NATURAL"), the parts and constants its closed form is evaluated from.
// All zero in the other modes. Signed amplitudes and velocities carry the
// sign of the target like the GazePlan's parts.
struct NaturalPlan {
  // The desired gaze G*: the main-sequence saccade that drives the eye,
  // [t_E2, t_E2 + D) with D = 1.15 * (21 ms + 2.2 ms/deg * A) seconds, or
  // longer where the eye alone cannot carry the shift (docs/model.md,
  // "Coordination": the shortest D keeping G* - H inside the eye's band),
  // moving s*A along the skewed minimum-jerk profile: minimum jerk's two
  // halves stretched so that the fraction saccade_skew of D accelerates.
  // The shape field is unused. Where the eye can follow G* (|G* - H| within
  // OMR - soft_limit_width_deg), the gaze is G* exactly.
  PartPlan desired_gaze;
  // Van Opstal and Van Gisbergen's skewness of that saccade: the fraction
  // of D spent accelerating, in [1/3, 0.45]: 0.45 for the shortest saccade
  // falling towards 1/3 with D (docs/model.md, "NATURAL").
  double saccade_skew = 0.0;
  // G*'s peak velocity, s * (15/8) * A / D, deg/s, reached at
  // t_E2 + saccade_skew * D.
  double desired_gaze_peak_velocity_deg_s = 0.0;
  // The head's peak velocity, s * (15/8) * r * A / T^H_2, deg/s, at the
  // middle of head_movement (minimum jerk over it); 0 for a zero-length
  // head movement, which is a step.
  double head_peak_velocity_deg_s = 0.0;
  // The eye's soft limit: the demand x = |G* - H| is the eye's angle
  // where x <= OMR - w, OMR beyond OMR + w, and x - (x - OMR + w)^2 / (4 w)
  // between (C1 throughout), times s, with the band's half-width
  // w = soft_limit_width_deg * R / (R + soft_limit_release_deg),
  // R = |head end - H| + |s A - G*| the travel left, degrees.
  double soft_limit_width_deg = 0.0;    // w0 = 0.1 * OMR, degrees.
  double soft_limit_release_deg = 0.0;  // R0 = 0.05 * OMR, degrees.
  // Where the gaze comes to rest, s * min(A, r * A + OMR) degrees: the
  // target wherever the head's end + OMR reaches it (as GAZE_LOCKED).
  double final_gaze_deg = 0.0;
};

struct GazePlan {
  GazeRequest request;  // As given (validated).

  // Model-spec D2: A = |X| and s = sign(X) (0 for X = 0).
  double abs_angle_deg = 0.0;
  double sign = 0.0;
  // Model-spec D3: the display time the parameters were evaluated at, that
  // is request.display_time_s clamped to the tables' rows, seconds.
  double model_display_time_s = 0.0;
  // The eight parameters at (A, model_display_time_s), in table units
  // (frames at tables.table_fps, degrees), after clamping negatives to 0.
  ParameterSet<double> parameters;

  // The timeline in seconds (model-spec D6) with the amplitudes of the mode
  // served, signed like the target:
  //  - eye_latency: [0, t_E2), amplitude 0.
  //  - eye_saccade: PAPER and GAZE_LOCKED: [t_E2, t_E3). PAPER: the eye
  //    moves s*theta^E_2. GAZE_LOCKED: the desired gaze G* moves s*A (the
  //    eye follows it minus the head, within the oculomotor range).
  //    NATURAL: the gaze saccade [t_E2, t_land), from the eye's onset until
  //    the gaze lands: t_land is the first time after G* has landed
  //    (natural.desired_gaze) at which the eye is inside its soft limit's
  //    identity band, so that the gaze is on the target from then on, or
  //    max(t_E2 + D, t_H3) if it never is (head end + OMR short of the
  //    target). Amplitude: the gaze's change over it, read off the curve
  //    (s*A wherever the target is reached); shape unused.
  //  - eye_vor: PAPER: [t_E3, t_E4), the eye moves -s*theta^E_3.
  //    GAZE_LOCKED: [t_E3, max(t_E3, t_H3)), the eye's counter-rotation
  //    against the head, amplitude E(end) - E(start) (0 if empty); shape is
  //    the table's a^E_3, b^E_3 though this mode does not use it.
  //    NATURAL: [t_land, max(t_land, t_H3)), the counter-rotation after the
  //    gaze has landed while the head still turns, amplitude read off the
  //    curve like GAZE_LOCKED's; shape unused.
  //  - head_latency: [0, t_H2), amplitude 0.
  //  - head_movement: [t_H2, t_H3). PAPER: s*theta^H_2. GAZE_LOCKED and
  //    NATURAL: s*r*A with r = head_share. NATURAL moves along MinimumJerk
  //    and does not use the shape; where the eye alone cannot carry the
  //    shift its head starts up to 0.1 s before the eye (head_latency ends
  //    there too), the clip's length staying the table's.
  PartPlan eye_latency;
  PartPlan eye_saccade;
  PartPlan eye_vor;
  PartPlan head_latency;
  PartPlan head_movement;
  // t_E4 = t_E3 + T^E_3 in seconds: the end of the paper's VOR part, which
  // fixes the clip length in every mode.
  double eye_paper_end_s = 0.0;

  // The head share r in [0, 1] of GAZE_LOCKED (model-spec section 5);
  // computed in every mode, unused in PAPER. NATURAL's is 0 up to 5 degrees,
  // rising to GAZE_LOCKED's at 10, and at least (A - 0.8 OMR) / A so that
  // the eye ends within 0.8 OMR of the head (docs/model.md, "Coordination").
  double head_share = 0.0;
  // The eye limit of GAZE_LOCKED and NATURAL, degrees (> 0).
  double oculomotor_range_deg = 0.0;
  // The frame rate `parameters`' durations are counted in, Hz (the tables'
  // table_fps: 30 for the paper's, model-spec D1).
  double table_fps = 0.0;

  // NATURAL only (zero otherwise).
  NaturalPlan natural;

  // Model-spec D6: t_end = max(T_requested, t_E4, t_H3), seconds, and the
  // frame count N = ceil(t_end * fps - 1e-9) + 1: >= 2 for any fps above
  // 1e-9 / t_end, and 1 (frame 0 only) below that (e.g. fps = 1e-12).
  double end_time_s = 0.0;
  uint32_t frame_count = 0;
};

// Deprecated: Clip::MakeShift, whose plan() is this plan. Validates
// `request` (ValidateGazeRequest) and `tables` (ValidateModelTables) and
// computes the plan. Errors are INVALID_ARGUMENT.
absl::StatusOr<GazePlan> MakeGazePlan(
    const GazeRequest& request,
    const ModelTables& tables = DefaultModelTables());

// Deprecated: Clip::CheckStartFrame. OK when frames can be served from
// `start_frame` on, OUT_OF_RANGE naming N otherwise (api-contract.md:
// start_frame >= N).
absl::Status CheckStartFrame(const GazePlan& plan, uint32_t start_frame);

}  // namespace headeye

#endif  // HEADEYE_MODEL_PLAN_H_
