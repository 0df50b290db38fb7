// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// The guts of a planned gaze script, private to the model library and its
// tests: the shifts with everything frame evaluation needs, fixed at each
// onset, NATURAL's braking of the motion in flight, the blinks, and the
// planning and evaluation functions Clip (clip.h) and the deprecated
// ScriptPlan functions (script.h) call. Planning is O(K log K) time and O(K)
// memory for K targets, whatever the clip's length; a frame is a pure
// function of the plan and its index, O(log K).

#ifndef HEADEYE_MODEL_INTERNAL_SCRIPT_PLAN_H_
#define HEADEYE_MODEL_INTERNAL_SCRIPT_PLAN_H_

#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "headeye/model/frame.h"
#include "headeye/model/plan.h"
#include "headeye/model/script.h"
#include "headeye/model/tables.h"
#include "model/internal/blinks.h"
#include "model/internal/life.h"
#include "model/internal/pitch.h"
#include "model/internal/profiles.h"
#include "model/internal/pursuit.h"
#include "model/internal/space.h"

namespace headeye {

// The gaze amplitude at which the tables are evaluated at most (their
// angle range); larger shifts keep their full Delta (behaviour-spec 2.3).
inline constexpr double kMaxTableAmplitudeDeg = 90.0;

// NATURAL's continuation of the motion in flight at a shift's onset
// (behaviour-spec 2.4 and N3; docs/scripts.md, "Per mode"). Head and
// desired gaze are each the previous motion braked to rest plus the new
// movement from where the braking ends:
//   H(tau)  = Qh(tau) + head_change * MinimumJerk((tau - t_H2) / T^H_2),
//   G*(tau) = Qg(tau) + gaze_change * SkewedMinimumJerk((tau - t_E2) / D, S)
// per axis, with Q the minimum-jerk quintic from the previous motion's
// position, velocity and acceleration to rest at its free (jerk-optimal)
// end p0 + v0 T / 2 + a0 T^2 / 12 over T seconds (profiles.h,
// MinimumJerkFromState), so position, velocity and acceleration continue
// through the onset. The eye is the demand G* - H through the soft limit
// on the ellipse (pitch.h) with NATURAL's travel-based band width; where
// the eye is near its limit at the onset the width is blended from its
// previous value so the eye stays C1. From rest (no braking, eye well
// inside) this is exactly the single shift's NATURAL. Index 0 is yaw, 1
// pitch. All zero in the other modes.
struct NaturalShiftPlan {
  // Braking: false when the previous motion is at rest (then Q is constant
  // at the pose and the durations are 0).
  bool head_braking = false;
  bool gaze_braking = false;
  double head_brake_s = 0.0;  // T for the head, seconds.
  double gaze_brake_s = 0.0;  // T for the desired gaze, seconds.
  Quintic head_brake[2];
  Quintic gaze_brake[2];
  double head_brake_end_deg[2] = {0.0, 0.0};
  double gaze_brake_end_deg[2] = {0.0, 0.0};
  // |end - start| of each braking, degrees: its share of the travel left.
  double head_brake_travel_deg = 0.0;
  double gaze_brake_travel_deg = 0.0;
  // The new movements from the braking's ends: head to
  // h0 + r (target - h0) per axis, desired gaze to the target.
  double head_change_deg[2] = {0.0, 0.0};
  double gaze_change_deg[2] = {0.0, 0.0};
  double head_change_norm_deg = 0.0;
  double gaze_change_norm_deg = 0.0;
  // The desired gaze's main-sequence saccade [t_E2, t_E2 + D) and skew S.
  PartPlan desired_gaze;
  double saccade_skew = 0.0;
  // The band's half-width w0 and release R0 (plan.h, NaturalPlan).
  double width_full_deg = 0.0;
  double width_release_deg = 0.0;
  // Width blend over [0, width_blend_s): from the previous width
  // (width_start_deg, changing at width_rate_deg_s) to the travel-based one.
  bool width_blend = false;
  double width_blend_s = 0.0;  // The blend's length: kNaturalWidthBlendS,
                               // or from rest at most the first onset.
  double width_start_deg = 0.0;
  double width_rate_deg_s = 0.0;
  // When all motion has stopped: the desired gaze's (max(t_E2 + D, its
  // braking)) and the head's (max(t_H3, its braking)), seconds from onset.
  double gaze_motion_end_s = 0.0;
  double head_motion_end_s = 0.0;
};

// The longest and shortest braking of a NATURAL shift, seconds: the
// previous motion's remaining time clamped to these (the head, slower and
// heavier, brakes over 0.1-0.25 s; a saccade in flight over 20-100 ms, the
// length of the rest of a saccade).
inline constexpr double kNaturalHeadBrakeMinS = 0.1;
inline constexpr double kNaturalHeadBrakeMaxS = 0.25;
inline constexpr double kNaturalGazeBrakeMinS = 0.02;
inline constexpr double kNaturalGazeBrakeMaxS = 0.1;
// How long the soft limit's width takes to pass from its previous value to
// the new shift's, seconds (along MinimumJerk).
inline constexpr double kNaturalWidthBlendS = 0.05;

// NATURAL's life in one shift (model/internal/life.h, docs/model.md,
// "Life"); inert with the switches off.
struct ShiftLifePlan {
  // Microsaccades and drift from this clip time on (+infinity: none).
  double fixation_start_s = std::numeric_limits<double>::infinity();
  // The fixational velocity (yaw, pitch, deg/s) the previous shift had at
  // this onset, fading out as v tau e^(-tau / kLifeHandoverS).
  double handover_v[2] = {0.0, 0.0};
  // The fixation's microsaccade slots up to this shift's end (the next
  // onset or the clip's), drawn once at planning: O(fixation time / 0.8 s).
  std::vector<internal::MicroSlot> micro_slots;
  // A corrective saccade: correction_deg (per axis) added to the desired
  // gaze along the skewed minimum jerk over `correction` (times from the
  // onset).
  bool correcting = false;
  PartPlan correction;
  double correction_skew = 0.5;
  double correction_deg[2] = {0.0, 0.0};
  double correction_norm_deg = 0.0;
};

// One shift of a planned script: everything frame evaluation needs, fixed
// from the state at its onset (behaviour-spec 2.3).
struct ShiftPlan {
  double onset_s = 0.0;  // Clip time; times below are from it.
  // The target, resolved display time T_k and the pose at onset_s (the
  // previous shift evaluated there; the script's start for the first).
  GazeTarget target;
  double display_time_s = 0.0;
  GazePose start;
  // Delta = target - gaze at onset, its length A_k = |Delta| (degrees), the
  // amplitude the tables are evaluated at, min(A_k, 90), and the unit
  // direction of Delta ((0, 0) when A_k = 0).
  double delta_yaw_deg = 0.0;
  double delta_pitch_deg = 0.0;
  double amplitude_deg = 0.0;
  double table_amplitude_deg = 0.0;
  double direction_yaw = 0.0;
  double direction_pitch = 0.0;
  // The display time the tables used (model-spec D3) and GAZE_LOCKED's head
  // shares r (yaw) and kVerticalHeadShareRatio * r (pitch).
  double model_display_time_s = 0.0;
  double head_share = 0.0;
  double head_share_pitch = 0.0;
  // The single-shift timeline at (table_amplitude_deg, T_k) in the script's
  // mode, from onset_s (plan.h's parts; their amplitude_deg is that of the
  // single shift along +Delta and is not used: the per-axis amplitudes below
  // are).
  PartPlan eye_saccade;
  PartPlan eye_vor;
  PartPlan head_movement;
  // Per-axis changes over the parts, degrees.
  //  GAZE_LOCKED: eye_saccade_* is Delta (the desired gaze's change along
  //    the saccade), head_* = r * (target - head at onset) per axis (the
  //    pitch with the vertical share), eye_vor_* 0 (the eye is the desired
  //    gaze minus the head within the range).
  //  PAPER: the paper's theta^E_2, -theta^E_3 and theta^H_2 at A_k along the
  //    direction of Delta.
  double eye_saccade_yaw_deg = 0.0;
  double eye_saccade_pitch_deg = 0.0;
  double eye_vor_yaw_deg = 0.0;
  double eye_vor_pitch_deg = 0.0;
  double head_yaw_deg = 0.0;
  double head_pitch_deg = 0.0;
  // onset_s + this shift's t_end of model-spec D6 for T_k.
  double end_s = 0.0;
  // NATURAL only.
  NaturalShiftPlan natural;
  ShiftLifePlan life;
  // A path target's pursuit (pursuit.h), added to the desired gaze and the
  // head; null for a fixed target.
  std::shared_ptr<const internal::PursuitPlan> pursuit;
  // From settled_s (seconds from onset) on every part of the shift has
  // ended, so what EvaluateShift gives is the same at any later time: its
  // head, eye, gaze and phases in `settled`, the eye's demand before the
  // range's limit (yaw, pitch) and, in NATURAL, the soft limit's width
  // there. Frames past it copy them: most of a script's frames are
  // fixations. Infinity for a path target, which never settles.
  double settled_s = std::numeric_limits<double>::infinity();
  Frame settled;
  double settled_demand_deg[2] = {0.0, 0.0};
  double settled_width_deg = 0.0;
};

namespace internal {

struct ScriptPlanData {
  GazeScript script;  // As given (validated).
  OculomotorRange oculomotor_range;
  std::vector<double> onsets_s;   // targets[k].onset_s, for the search.
  std::vector<ShiftPlan> shifts;  // One per target, in onset order.
  BlinkPlan blinks;
  // Point targets' per-eye corrections (disabled without points).
  internal::SpacePlan space;
  // Behaviour-spec 2.6: t_end (end_time_s, or the latest shift end when it
  // is 0), seconds, and N = ceil(t_end * fps - 1e-9) + 1 <= kMaxScriptFrames.
  double end_time_s = 0.0;
  uint32_t frame_count = 0;
};

// ValidateModelTables, then every field of `script` but the frame count
// (which needs the plan): ValidateGazeScript's first checks, cheap, O(K).
absl::Status ValidateScriptFields(const GazeScript& script,
                                  const ModelTables& tables);

// The checks of script.targets[k] alone (ValidateFields' per-target
// rows: onset range and increase over target k - 1, yaw, pitch, display
// time), INVALID_ARGUMENT naming targets[k]'s field.
absl::Status ValidateScriptTarget(const GazeScript& script, size_t k);

// Plans shift k = plan->shifts.size() of plan->script.targets (k below
// their count, the target validated) from the state shift k - 1 has at
// onset_k, and extends the blinks: everything PlanScript does per target,
// without touching shifts 0..k-1 or anything before onset_k (behaviour-spec
// 2.9). end_time_s and frame_count are left to the caller. A shift whose
// display time is 0 reads the next target's onset, so a script extended
// this way gives PlanScript's frames only if its targets' display times
// are set (the last one's 0 is 2.0 either way).
absl::Status AppendScriptShift(const ModelTables& tables, ScriptPlanData* plan);

// Validates and plans `script` (ValidateGazeScript's errors).
absl::StatusOr<ScriptPlanData> PlanScript(const GazeScript& script,
                                          const ModelTables& tables);

// OUT_OF_RANGE naming the script's N = frame_count (payload start_frame)
// when start_frame >= N.
absl::Status CheckScriptStartFrame(uint32_t frame_count, uint32_t start_frame);

// The pose at clip time t (any finite value): every Frame field but index.
Frame EvaluateScriptAt(const ScriptPlanData& plan, double time_s);

// Frame `index`, index < plan.frame_count.
Frame EvaluateScriptFrame(const ScriptPlanData& plan, uint32_t index);

// Frames [first, first + out.size()), each EvaluateScriptFrame's bits;
// first + out.size() <= plan.frame_count.
void EvaluateScriptFrames(const ScriptPlanData& plan, uint32_t first,
                          absl::Span<Frame> out);

// Where the previous frame evaluated landed (hints only, checked before
// use: see sorted_lookup.h). Its blink slots cache values of the plan as it
// was: clear them (ResetCache) whenever the plan grows.
struct ScriptCursor {
  size_t shift = 0;
  BlinkCursor blinks;
  void ResetCache() { blinks.slots[0] = blinks.slots[1] = {}; }
};

// The same frames, for a caller that comes back for the next few frames
// again and again (a live session's tick): `cursor` carries the lookups
// over from one call to the next, so each costs O(1) instead of a search.
void EvaluateScriptFrames(const ScriptPlanData& plan, uint32_t first,
                          absl::Span<Frame> out, ScriptCursor* cursor);

}  // namespace internal
}  // namespace headeye

#endif  // HEADEYE_MODEL_INTERNAL_SCRIPT_PLAN_H_
