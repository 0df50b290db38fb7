// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// Gaze scripts (behaviour-spec section 2): a start pose and a sequence of
// targets with onsets, in yaw and pitch, synthesized as one clip of chained
// gaze shifts, with optional blinks (blinks.h).
//
// Like a single shift (plan.h, frame.h), a script is planned once
// (MakeScriptPlan: O(K log K) time, O(K) memory for K targets, whatever the
// clip's length) and its frames are then pure functions of the plan and an
// index, O(log K) each, so a stream can start at any frame, in any chunking,
// and needs no buffer of the clip.

#ifndef HEADEYE_MODEL_SCRIPT_H_
#define HEADEYE_MODEL_SCRIPT_H_

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "headeye/model/blinks.h"
#include "headeye/model/frame.h"
#include "headeye/model/pitch.h"
#include "headeye/model/plan.h"
#include "headeye/model/profiles.h"
#include "headeye/model/request.h"
#include "headeye/model/tables.h"

namespace headeye {

// Bounds of a script's fields (api-contract.md, Additions); the yaw, fps and
// per-shift display time bounds are request.h's.
inline constexpr double kMaxAbsPitchDeg = 60.0;        // pitch in [-60, 60].
inline constexpr size_t kMaxScriptTargets = 10000;     // 1 .. 10000 targets.
inline constexpr double kMaxScriptEndTimeS = 3600.0;   // end_time_s <= 3600.
inline constexpr uint32_t kMaxScriptFrames = 3600000;  // N <= 3,600,000.
// The gaze amplitude at which the tables are evaluated at most (their
// angle range); larger shifts keep their full Delta (behaviour-spec 2.3).
inline constexpr double kMaxTableAmplitudeDeg = 90.0;
// The display time of the last target when its display_time_s is 0.
inline constexpr double kLastTargetDisplayTimeS = 2.0;

// One target of a script, in the body frame (like GazeRequest.angle_deg).
struct GazeTarget {
  // When the target appears, seconds from the clip's start: finite, >= 0,
  // and strictly greater than the previous target's.
  double onset_s = 0.0;
  // Direction, degrees: yaw in [-90, 90] (+ as angle_deg), pitch in
  // [-60, 60] (+ up).
  double yaw_deg = 0.0;
  double pitch_deg = 0.0;
  // The paper's T for this shift, seconds, in [0, 60]; 0 means until the
  // next target's onset, and for the last target kLastTargetDisplayTimeS.
  // The model clamps it to its rows for the parameters (model-spec D3).
  double display_time_s = 0.0;
};

// Head and eyes at the script's start, degrees. Head relative to its
// initial facing: yaw in [-90, 90], pitch in [-60, 60]; eye relative to the
// head, inside the oculomotor range (pitch.h: the ellipse with semi-axes
// OMR = tables.oculomotor_range_deg and kVerticalRangeRatio * OMR).
struct GazePose {
  double head_yaw_deg = 0.0;
  double head_pitch_deg = 0.0;
  double eye_yaw_deg = 0.0;
  double eye_pitch_deg = 0.0;
};

// A whole script. The contract's start_frame is checked against the plan
// (CheckScriptStartFrame), as for GazeRequest; frames_per_chunk and model
// are the server's (the model is the ModelTables passed to MakeScriptPlan).
struct GazeScript {
  std::vector<GazeTarget> targets;  // 1 .. kMaxScriptTargets.
  GazePose start;                   // All zero: at rest, straight ahead.
  double fps = 0.0;                 // (0, 1000] Hz; frame i at i / fps.
  SynthesisMode mode = SynthesisMode::kGazeLocked;
  // 0: the clip ends where the last shift does (behaviour-spec 2.6); else
  // the clip's end, seconds, in (0, 3600].
  double end_time_s = 0.0;
  bool blinks = false;  // Gaze-evoked and spontaneous blinks (blinks.h).
  uint64_t seed = 0;    // The blinks' only source of randomness.
};

// Field names and paths as the contract spells them; a status from
// ValidateGazeScript carries the path (e.g. "targets[3].pitch_deg",
// "start.eye_yaw_deg") as its kFieldPayloadUrl payload (InvalidField).
inline constexpr char kTargetsField[] = "targets";
inline constexpr char kOnsetField[] = "onset_s";
inline constexpr char kYawField[] = "yaw_deg";
inline constexpr char kPitchField[] = "pitch_deg";
inline constexpr char kStartHeadYawField[] = "start.head_yaw_deg";
inline constexpr char kStartHeadPitchField[] = "start.head_pitch_deg";
inline constexpr char kStartEyeYawField[] = "start.eye_yaw_deg";
inline constexpr char kStartEyePitchField[] = "start.eye_pitch_deg";
inline constexpr char kEndTimeField[] = "end_time_s";
inline constexpr char kFramesPerChunkField[] = "frames_per_chunk";
// "targets[k].<field>".
std::string TargetFieldPath(size_t k, const char* field);

// OK, or INVALID_ARGUMENT for the first offence in this order: the number
// of targets (`targets`); each target's onset_s (NaN, infinite, < 0, or not
// greater than the previous one), yaw_deg, pitch_deg, display_time_s, as
// `targets[k].<field>`; the start pose (`start.<field>`; an eye outside the
// oculomotor ellipse whose yaw and pitch are each inside their semi-axis is
// reported as `start.eye_yaw_deg`); fps; mode; end_time_s; and the frame
// count N over kMaxScriptFrames, which names `end_time_s` when it was set
// and `fps` when the targets imply the length. `tables` must be valid (its
// OMR bounds the start pose); ValidateModelTables errors are returned as is.
// Tables that validate but whose numbers are absurd (durations so long that
// a shift would last more than 2^32 frames at the script's fps, as
// MakeGazePlan refuses it, or angles so large that the pose overflows to
// infinity) give INVALID_ARGUMENT "targets[k]: the model's tables cannot
// plan this shift: ..." for the first such shift, with no field payload:
// the fault is the model's, not a field's.
absl::Status ValidateGazeScript(
    const GazeScript& script, const ModelTables& tables = DefaultModelTables());

// The single shift `request` as a one-target script: the target at onset 0
// with the request's angle and display time, from rest, at its fps and
// mode. Clip::Make of it gives Synthesize's frames to the bit (clip.h).
GazeScript SingleShift(const GazeRequest& request);

// NATURAL's continuation of the motion in flight at a shift's onset
// (behaviour-spec 2.4 and N3; docs/model.md, "Gaze scripts"). Head and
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

// GazeScript.frames_per_chunk, a transport setting the model does not use:
// 0 (the server's choice) or 1 .. kMaxFramesPerChunk.
inline constexpr uint32_t kMaxFramesPerChunk = 4096;

// OK, or INVALID_ARGUMENT naming `frames_per_chunk` and its range (payload
// as ValidateGazeScript's), for a front end to call beside it.
absl::Status ValidateFramesPerChunk(uint32_t frames_per_chunk);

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
};

struct ScriptPlan {
  GazeScript script;  // As given (validated).
  OculomotorRange oculomotor_range;
  std::vector<double> onsets_s;   // targets[k].onset_s, for the search.
  std::vector<ShiftPlan> shifts;  // One per target, in onset order.
  BlinkPlan blinks;
  // Behaviour-spec 2.6: t_end (end_time_s, or the latest shift end when it
  // is 0), seconds, and N = ceil(t_end * fps - 1e-9) + 1 <= 3,600,000.
  double end_time_s = 0.0;
  uint32_t frame_count = 0;
};

// Validates (ValidateGazeScript) and plans `script`. INVALID_ARGUMENT as
// ValidateGazeScript says.
absl::StatusOr<ScriptPlan> MakeScriptPlan(
    const GazeScript& script, const ModelTables& tables = DefaultModelTables());

// OK when frames can be served from `start_frame` on, OUT_OF_RANGE naming N
// otherwise (payload start_frame).
absl::Status CheckScriptStartFrame(const ScriptPlan& plan,
                                   uint32_t start_frame);

// The script's pose at clip time t (seconds, any finite value; t before the
// first onset holds the start pose): every Frame field but `index` (0).
Frame EvaluateScriptAt(const ScriptPlan& plan, double time_s);

// Frame `index` at index / fps. Precondition: index < plan.frame_count.
// Pure, O(log K).
Frame EvaluateScriptFrame(const ScriptPlan& plan, uint32_t index);

// Frames [first, first + out.size()) into `out`, equal to EvaluateScriptFrame
// of each index. Precondition: first + out.size() <= plan.frame_count.
void EvaluateScriptFrames(const ScriptPlan& plan, uint32_t first,
                          absl::Span<Frame> out);

}  // namespace headeye

#endif  // HEADEYE_MODEL_SCRIPT_H_
