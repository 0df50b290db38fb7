// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// The bounds of every field a caller sends, as the wire contract states
// them: one table per request message (kGazeRequestLimits for GazeRequest,
// kGazeScriptLimits for GazeScript, its targets and start pose), one row per
// field with its wire name, unit, bounds and CLI flag. ValidateGazeRequest
// and ValidateGazeScript check each field against its row and write their
// messages from it, so a new bounded option is a row and the line that
// checks it; a front end can quote the same range in its help.
//
//   const FieldLimit* fps = FindLimit(kGazeRequestLimits, kFpsField);
//   RangeText(*fps);                      // "(0, 1000] Hz"
//   CheckField(*fps, kFpsField, 1200.0);  // INVALID_ARGUMENT "fps must be a
//                                         // finite number in (0, 1000] Hz;
//                                         // got 1200", payload "fps"

#ifndef HEADEYE_MODEL_LIMITS_H_
#define HEADEYE_MODEL_LIMITS_H_

#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"

namespace headeye {

// --- The bounds --------------------------------------------------------------

inline constexpr double kMaxAbsAngleDeg = 90.0;   // Yaw in [-90, 90] degrees.
inline constexpr double kMaxDisplayTimeS = 60.0;  // Display time <= 60 s.
inline constexpr double kMaxFps = 1000.0;         // fps in (0, 1000] Hz.
inline constexpr double kMaxAbsPitchDeg = 60.0;   // Pitch in [-60, 60] degrees.
inline constexpr size_t kMaxScriptTargets = 10000;    // 1 .. 10000 targets.
inline constexpr double kMaxScriptEndTimeS = 3600.0;  // end_time_s <= 3600 s.
// The most frames a script may have: an hour at the highest rate, frames
// 0 .. 3600 * 1000 inclusive (N = ceil(t_end * fps - 1e-9) + 1).
inline constexpr uint32_t kMaxScriptFrames = 3600001;
// The display time of a script's last target when its display_time_s is 0,
// seconds.
inline constexpr double kLastTargetDisplayTimeS = 2.0;
// GazeScript.frames_per_chunk, a transport setting: 0 (the server's choice)
// or 1 .. kMaxFramesPerChunk.
inline constexpr uint32_t kMaxFramesPerChunk = 4096;
// Point targets and paths: a point nearer than this to the eye midpoint at
// rest is refused (metres); a path holds at most kMaxPathKeys keys, a script
// at most kMaxScriptPathKeys over all its targets; a key's time_s is at most
// kMaxPathTimeS seconds after the target's onset.
inline constexpr double kMinPointDistanceM = 0.15;
inline constexpr size_t kMaxPathKeys = 10000;
inline constexpr size_t kMaxScriptPathKeys = 100000;
inline constexpr double kMaxPathTimeS = 3600.0;
// A point's coordinates, metres: finite and at most this far from the pivot
// along each axis (a kilometre is infinity for the eyes already).
inline constexpr double kMaxPointCoordinateM = 1.0e6;
// The rig: interocular distance 0 (kDefaultInterocularM, script.h) or in
// [kMinInterocularM, kMaxInterocularM] metres (human adults span about
// 0.05-0.075 m: Dodgson 2004); the eye midpoint within kMaxEyeMidpointM of
// the pivot along each axis (a human's is about 0.1 m from it).
inline constexpr double kMinInterocularM = 0.04;
inline constexpr double kMaxInterocularM = 0.08;
inline constexpr double kMaxEyeMidpointM = 0.5;
// The eye's range is an ellipse: horizontal semi-axis the tables'
// oculomotor_range_deg (OMR, 50 degrees for the paper's), vertical this
// fraction of it (40 degrees). Human horizontal range is about +-55 degrees
// (Guitton and Volle 1987), vertical about 43 up and 47 down in young adults
// (Huaman and Sharpe 1993): about 0.8 of the horizontal, taken symmetric.
inline constexpr double kVerticalRangeRatio = 0.8;

// --- Field names as the contract spells them ---------------------------------
//
// A field error's status carries the field's path (e.g. "angle_deg",
// "targets[3].pitch_deg", "start.eye_yaw_deg") as its payload under
// kFieldPayloadUrl (request.h, InvalidField), so a front end can name its
// own flag or file path for it.
inline constexpr char kAngleField[] = "angle_deg";
inline constexpr char kDisplayTimeField[] = "display_time_s";
inline constexpr char kFpsField[] = "fps";
inline constexpr char kModeField[] = "mode";
inline constexpr char kStartFrameField[] = "start_frame";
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
inline constexpr char kPositionField[] = "position";
inline constexpr char kPathField[] = "path";
inline constexpr char kTimeField[] = "time_s";
inline constexpr char kRigInterocularField[] = "rig.interocular_m";
inline constexpr char kRigEyeMidpointXField[] = "rig.eye_midpoint.x_m";
inline constexpr char kRigEyeMidpointYField[] = "rig.eye_midpoint.y_m";
inline constexpr char kRigEyeMidpointZField[] = "rig.eye_midpoint.z_m";

// --- The tables --------------------------------------------------------------

// How a field is bounded and how its range reads.
enum class FieldKind {
  kReal,     // A finite double in [min, max] (each end open or closed).
  kInteger,  // A whole number in [min, max], closed.
  kCount,    // The number of elements of a repeated field, [min, max].
  kEnum,     // One of the values `allowed` names (the bounds are unused).
  kIndex,    // A frame index below the clip's N (bounds fixed by the plan).
};

inline constexpr double kUnbounded = std::numeric_limits<double>::infinity();

struct FieldLimit {
  // The field's path as the contract spells it; a target's field as
  // "targets[k].<name>".
  const char* wire_name;
  FieldKind kind;
  // "degrees", "seconds", "Hz", or what a count counts ("targets").
  const char* unit;
  double min;  // -kUnbounded for none.
  bool min_inclusive;
  double max;  // kUnbounded for none.
  bool max_inclusive;
  // Non-null: 0 is accepted beside [min, max] and means this (end_time_s'
  // "the end the targets imply").
  const char* zero_means = nullptr;
  // Non-null: appended to the range in parentheses ("the oculomotor
  // range", "0 = until the next onset").
  const char* note = nullptr;
  // > 0: min and max are multiples of the model tables' oculomotor range,
  // times this (the start pose's eye: 1 for yaw, kVerticalRangeRatio for
  // pitch), so the bounds are known only with the tables.
  double range_scale = 0.0;
  // The headeye CLI's flag for it ("--angle"), or nullptr where the CLI
  // takes it from a file (a script's fields).
  const char* cli_flag = nullptr;
  // kEnum: the allowed values as the message lists them.
  const char* allowed = nullptr;
};

// GazeRequest (request.h): one horizontal shift.
inline constexpr FieldLimit kGazeRequestLimits[] = {
    {.wire_name = kAngleField,
     .kind = FieldKind::kReal,
     .unit = "degrees",
     .min = -kMaxAbsAngleDeg,
     .min_inclusive = true,
     .max = kMaxAbsAngleDeg,
     .max_inclusive = true,
     .cli_flag = "--angle"},
    {.wire_name = kDisplayTimeField,
     .kind = FieldKind::kReal,
     .unit = "seconds",
     .min = 0.0,
     .min_inclusive = false,
     .max = kMaxDisplayTimeS,
     .max_inclusive = true,
     .cli_flag = "--display-time"},
    {.wire_name = kFpsField,
     .kind = FieldKind::kReal,
     .unit = "Hz",
     .min = 0.0,
     .min_inclusive = false,
     .max = kMaxFps,
     .max_inclusive = true,
     .cli_flag = "--fps"},
    {.wire_name = kModeField,
     .kind = FieldKind::kEnum,
     .unit = "",
     .min = 0,
     .min_inclusive = true,
     .max = 0,
     .max_inclusive = true,
     .cli_flag = "--mode",
     .allowed = "GAZE_LOCKED, PAPER or NATURAL"},
    {.wire_name = kStartFrameField,
     .kind = FieldKind::kIndex,
     .unit = "",
     .min = 0,
     .min_inclusive = true,
     .max = kUnbounded,
     .max_inclusive = false,
     .cli_flag = "--start-frame"},
};

// GazeScript (script.h), its targets and its start pose. The CLI reads a
// script from a file, so only start_frame has a flag.
inline constexpr FieldLimit kGazeScriptLimits[] = {
    {.wire_name = kTargetsField,
     .kind = FieldKind::kCount,
     .unit = "targets",
     .min = 1,
     .min_inclusive = true,
     .max = static_cast<double>(kMaxScriptTargets),
     .max_inclusive = true},
    {.wire_name = "targets[k].onset_s",
     .kind = FieldKind::kReal,
     .unit = "seconds",
     .min = 0.0,
     .min_inclusive = true,
     .max = kUnbounded,
     .max_inclusive = false},
    {.wire_name = "targets[k].yaw_deg",
     .kind = FieldKind::kReal,
     .unit = "degrees",
     .min = -kMaxAbsAngleDeg,
     .min_inclusive = true,
     .max = kMaxAbsAngleDeg,
     .max_inclusive = true},
    {.wire_name = "targets[k].pitch_deg",
     .kind = FieldKind::kReal,
     .unit = "degrees",
     .min = -kMaxAbsPitchDeg,
     .min_inclusive = true,
     .max = kMaxAbsPitchDeg,
     .max_inclusive = true},
    {.wire_name = "targets[k].display_time_s",
     .kind = FieldKind::kReal,
     .unit = "seconds",
     .min = 0.0,
     .min_inclusive = true,
     .max = kMaxDisplayTimeS,
     .max_inclusive = true,
     .note = "0 = until the next onset"},
    {.wire_name = "targets[k].position.x_m",
     .kind = FieldKind::kReal,
     .unit = "metres",
     .min = -kMaxPointCoordinateM,
     .min_inclusive = true,
     .max = kMaxPointCoordinateM,
     .max_inclusive = true},
    {.wire_name = "targets[k].path",
     .kind = FieldKind::kCount,
     .unit = "keys",
     .min = 0,
     .min_inclusive = true,
     .max = static_cast<double>(kMaxPathKeys),
     .max_inclusive = true},
    {.wire_name = "targets[k].path[j].time_s",
     .kind = FieldKind::kReal,
     .unit = "seconds",
     .min = 0.0,
     .min_inclusive = true,
     .max = kMaxPathTimeS,
     .max_inclusive = true},
    {.wire_name = kStartHeadYawField,
     .kind = FieldKind::kReal,
     .unit = "degrees",
     .min = -kMaxAbsAngleDeg,
     .min_inclusive = true,
     .max = kMaxAbsAngleDeg,
     .max_inclusive = true},
    {.wire_name = kStartHeadPitchField,
     .kind = FieldKind::kReal,
     .unit = "degrees",
     .min = -kMaxAbsPitchDeg,
     .min_inclusive = true,
     .max = kMaxAbsPitchDeg,
     .max_inclusive = true},
    {.wire_name = kStartEyeYawField,
     .kind = FieldKind::kReal,
     .unit = "degrees",
     .min = -1.0,
     .min_inclusive = true,
     .max = 1.0,
     .max_inclusive = true,
     .note = "the oculomotor range",
     .range_scale = 1.0},
    {.wire_name = kStartEyePitchField,
     .kind = FieldKind::kReal,
     .unit = "degrees",
     .min = -1.0,
     .min_inclusive = true,
     .max = 1.0,
     .max_inclusive = true,
     .note = "the oculomotor range",
     .range_scale = kVerticalRangeRatio},
    {.wire_name = kFpsField,
     .kind = FieldKind::kReal,
     .unit = "Hz",
     .min = 0.0,
     .min_inclusive = false,
     .max = kMaxFps,
     .max_inclusive = true},
    {.wire_name = kModeField,
     .kind = FieldKind::kEnum,
     .unit = "",
     .min = 0,
     .min_inclusive = true,
     .max = 0,
     .max_inclusive = true,
     .allowed = "GAZE_LOCKED, PAPER or NATURAL"},
    {.wire_name = kEndTimeField,
     .kind = FieldKind::kReal,
     .unit = "seconds",
     .min = 0.0,
     .min_inclusive = false,
     .max = kMaxScriptEndTimeS,
     .max_inclusive = true,
     .zero_means = "the end the targets imply"},
    {.wire_name = kRigInterocularField,
     .kind = FieldKind::kReal,
     .unit = "metres",
     .min = kMinInterocularM,
     .min_inclusive = true,
     .max = kMaxInterocularM,
     .max_inclusive = true,
     .zero_means = "0.063"},
    {.wire_name = kRigEyeMidpointXField,
     .kind = FieldKind::kReal,
     .unit = "metres",
     .min = -kMaxEyeMidpointM,
     .min_inclusive = true,
     .max = kMaxEyeMidpointM,
     .max_inclusive = true},
    {.wire_name = kFramesPerChunkField,
     .kind = FieldKind::kInteger,
     .unit = "",
     .min = 1,
     .min_inclusive = true,
     .max = static_cast<double>(kMaxFramesPerChunk),
     .max_inclusive = true,
     .zero_means = "the server's choice"},
    {.wire_name = kStartFrameField,
     .kind = FieldKind::kIndex,
     .unit = "",
     .min = 0,
     .min_inclusive = true,
     .max = kUnbounded,
     .max_inclusive = false,
     .cli_flag = "--start-frame"},
};

// The row of `table` named `wire_name`, or nullptr if it has none.
template <size_t kN>
constexpr const FieldLimit* FindLimit(const FieldLimit (&table)[kN],
                                      std::string_view wire_name) {
  for (size_t i = 0; i < kN; ++i) {
    if (std::string_view(table[i].wire_name) == wire_name) return &table[i];
  }
  return nullptr;
}

// The range as messages write it: "[-90, 90] degrees", "(0, 1000] Hz",
// ">= 0 seconds", "[0, 60] seconds (0 = until the next onset)"; for a
// kInteger field "1 .. 4096", for kCount "1 to 10000 targets", for kEnum the
// allowed values. `oculomotor_range_deg` (> 0) scales a row with
// range_scale > 0 and is ignored otherwise.
std::string RangeText(const FieldLimit& limit,
                      double oculomotor_range_deg = 0.0);

// Whether `value` is allowed by a kReal, kInteger or kCount row (NaN and
// infinities never are; 0 is where zero_means is set).
bool WithinLimit(const FieldLimit& limit, double value,
                 double oculomotor_range_deg = 0.0);

// OK, or INVALID_ARGUMENT with the message of that field and `path` (the
// field's path, e.g. "targets[3].yaw_deg") as its field payload:
//   kReal:    "<path> must be a finite number in <range>; got <value>", or
//             with zero_means "<path> must be 0 (<zero_means>) or a finite
//             number in <range>; got <value>";
//   kInteger: "<path> must be 0 (<zero_means>) or in <min> .. <max>; got N";
//   kCount:   "<path> must hold <min> to <max> <unit>; got N".
// Values are written by FormatShortest (numbers.h). kEnum and kIndex rows
// are checked by CheckEnumField and the plans' CheckStartFrame.
absl::Status CheckField(const FieldLimit& limit, absl::string_view path,
                        double value, double oculomotor_range_deg = 0.0);

// INVALID_ARGUMENT "<path> must be <allowed>; got <value>" with the field
// payload, for a kEnum row.
absl::Status EnumFieldError(const FieldLimit& limit, absl::string_view path,
                            int value);

}  // namespace headeye

#endif  // HEADEYE_MODEL_LIMITS_H_
