// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// Gaze scripts (behaviour-spec section 2): a start pose and a sequence of
// targets with onsets, in yaw and pitch, synthesized as one clip of chained
// gaze shifts, with optional blinks. A single shift (request.h) is the
// one-target script SingleShift makes. Clip::Make (clip.h) validates and
// plans a script once; its frames are then pure functions of the index.
//
//   headeye::GazeScript script;
//   script.fps = 60;
//   script.mode = headeye::SynthesisMode::kNatural;
//   script.targets = {{.onset_s = 0.0, .yaw_deg = 30, .pitch_deg = 10},
//                     {.onset_s = 1.5, .yaw_deg = -20}};
//   script.blinks = true;
//   absl::StatusOr<headeye::Clip> clip = headeye::Clip::Make(script);
//   // !ok(): INVALID_ARGUMENT naming e.g. "targets[1].yaw_deg" and its range.

#ifndef HEADEYE_MODEL_SCRIPT_H_
#define HEADEYE_MODEL_SCRIPT_H_

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "headeye/model/frame.h"
#include "headeye/model/limits.h"
#include "headeye/model/plan.h"
#include "headeye/model/request.h"
#include "headeye/model/tables.h"

namespace headeye {

// A point in the character's body frame, metres from the head's pivot
// (the point the head turns about): +Y up, +Z the face's direction at
// rest, +X the character's left (right-handed: a yaw of +d turns +Z toward
// +X, as yaw_deg).
struct Vec3 {
  double x_m = 0.0;
  double y_m = 0.0;
  double z_m = 0.0;
};

// One key of a moving target's path.
struct TargetKey {
  // Seconds after the target's onset: the first key at 0, then strictly
  // increasing, at most 3600.
  double time_s = 0.0;
  // An angle key (a direction at infinity), as GazeTarget's, degrees.
  double yaw_deg = 0.0;
  double pitch_deg = 0.0;
  // Set: a point key (yaw_deg and pitch_deg 0). One kind a path.
  std::optional<Vec3> position = std::nullopt;
};

// The eyes' geometry that point targets and vergence need.
struct Rig {
  // Distance between the eyes' centres, metres: 0 = kDefaultInterocularM,
  // else [0.04, 0.08].
  double interocular_m = 0.0;
  // The point midway between the eyes at rest, from the head's pivot;
  // unset = kDefaultEyeMidpoint. Each eye sits at +-interocular_m / 2
  // along X from it (+ the left eye).
  std::optional<Vec3> eye_midpoint = std::nullopt;
};

inline constexpr double kDefaultInterocularM = 0.063;
inline constexpr Vec3 kDefaultEyeMidpoint = {0.0, 0.10, 0.09};

// NATURAL's life between and around shifts; all off is NATURAL alone. Any
// switch on in another mode is refused, naming `life`.
struct Life {
  bool microsaccades = false;        // And drift, during fixations.
  bool lids_follow_gaze = false;     // upper_lid_deg follows the eyes.
  bool blink_eye_dip = false;        // The eyes dip during a blink.
  bool corrective_saccades = false;  // Undershoot, then a correction.
  bool variability = false;          // Shift-to-shift latency, amplitude.
};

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
  // Set: the target is this point (yaw_deg and pitch_deg must be 0).
  std::optional<Vec3> position = std::nullopt;
  // Non-empty: the target moves along these keys, linearly between them,
  // and stays at the last (NATURAL only); yaw_deg, pitch_deg and position
  // must be unset.
  std::vector<TargetKey> path = {};
};

// Head and eyes at the script's start, degrees. Head relative to its
// initial facing: yaw in [-90, 90], pitch in [-60, 60]; eye relative to the
// head, inside the oculomotor range, the ellipse (yaw / OMR)^2 +
// (pitch / (kVerticalRangeRatio * OMR))^2 <= 1 with OMR the tables'
// oculomotor_range_deg (limits.h).
struct GazePose {
  double head_yaw_deg = 0.0;
  double head_pitch_deg = 0.0;
  double eye_yaw_deg = 0.0;
  double eye_pitch_deg = 0.0;
};

// A whole script. The contract's start_frame is checked against the clip
// (Clip::CheckStartFrame); frames_per_chunk (ValidateFramesPerChunk) and
// model are the server's (the model is the ModelTables given to Clip::Make).
struct GazeScript {
  std::vector<GazeTarget> targets;  // 1 .. kMaxScriptTargets.
  GazePose start;                   // All zero: at rest, straight ahead.
  double fps = 0.0;                 // (0, 1000] Hz; frame i at i / fps.
  SynthesisMode mode = SynthesisMode::kGazeLocked;
  // 0: the clip ends where the last shift does (behaviour-spec 2.6); else
  // the clip's end, seconds, in (0, 3600].
  double end_time_s = 0.0;
  // Gaze-evoked and spontaneous blinks (behaviour-spec section 3), in the
  // eyelid_closure channel; off, the lids stay open (closure 0).
  bool blinks = false;
  // The blinks' only source of randomness: the same script and seed give
  // the same blinks, whatever the chunking or starting frame.
  uint64_t seed = 0;
  Rig rig = {};    // Geometry for point targets and vergence.
  Life life = {};  // NATURAL only.
  // Spontaneous blinks a minute with blinks on: 0 = 15, else [1, 60].
  double blink_rate_per_min = 0.0;
};

// "targets[k].<field>", the path a target's field errors carry as their
// field payload (request.h, kFieldPayloadUrl).
std::string TargetFieldPath(size_t k, const char* field);

// OK, or INVALID_ARGUMENT for the first offence in this order: the number
// of targets (`targets`); each target's onset_s (NaN, infinite, < 0, or not
// greater than the previous one), yaw_deg, pitch_deg, display_time_s, as
// `targets[k].<field>`; the start pose (`start.<field>`; an eye outside the
// oculomotor ellipse whose yaw and pitch are each inside their semi-axis is
// reported as `start.eye_yaw_deg`); fps; mode (the message gives the
// value: "mode must be GAZE_LOCKED, PAPER or NATURAL; got 7"); end_time_s;
// and the frame count N over kMaxScriptFrames (an hour at 1000 fps, frames
// 0 .. 3,600,000), naming `fps`: only a length the targets imply can pass
// it, as end_time_s <= 3600 at fps <= 1000 is at most kMaxScriptFrames
// frames. Every bound and message comes from limits.h's kGazeScriptLimits.
// `tables` must be valid (its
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

// OK, or INVALID_ARGUMENT naming `frames_per_chunk` and its range (payload
// as ValidateGazeScript's), for a front end to call beside it: 0 (the
// server's choice) or 1 .. kMaxFramesPerChunk (limits.h).
absl::Status ValidateFramesPerChunk(uint32_t frames_per_chunk);

// --- Deprecated: Clip (clip.h) -----------------------------------------------
//
// The first script API, kept for code built against it: each function is
// a thin wrapper over a Clip and gives the same frames. New code makes a
// Clip (Clip::Make) and calls its members.

class Clip;

// A planned script: its fields are public for reading; `clip` holds the
// plan (null in a default-constructed ScriptPlan, which no function below
// accepts).
struct ScriptPlan {
  GazeScript script;  // As given (validated).
  // t_end, seconds (behaviour-spec 2.6), and N = ceil(t_end * fps - 1e-9) +
  // 1 <= kMaxScriptFrames.
  double end_time_s = 0.0;
  uint32_t frame_count = 0;
  std::shared_ptr<const Clip> clip;
};

// Deprecated: Clip::Make. Validates (ValidateGazeScript) and plans
// `script`.
absl::StatusOr<ScriptPlan> MakeScriptPlan(
    const GazeScript& script, const ModelTables& tables = DefaultModelTables());

// Deprecated: Clip::CheckStartFrame. OK when frames can be served from
// `start_frame` on, OUT_OF_RANGE naming N otherwise (payload start_frame).
absl::Status CheckScriptStartFrame(const ScriptPlan& plan,
                                   uint32_t start_frame);

// Deprecated: Clip::EvaluateAt. The pose at clip time t (seconds, any
// finite value; before the first onset the start pose): every Frame field
// but `index` (0).
Frame EvaluateScriptAt(const ScriptPlan& plan, double time_s);

// Deprecated: Clip::EvaluateFrame. Frame `index` at index / fps;
// index < plan.frame_count (checked).
Frame EvaluateScriptFrame(const ScriptPlan& plan, uint32_t index);

// Deprecated: Clip::Evaluate. Frames [first, first + out.size()) into
// `out`; first + out.size() <= plan.frame_count (checked).
void EvaluateScriptFrames(const ScriptPlan& plan, uint32_t first,
                          absl::Span<Frame> out);

}  // namespace headeye

#endif  // HEADEYE_MODEL_SCRIPT_H_
