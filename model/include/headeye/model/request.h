// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// What a caller asks for: one horizontal gaze shift from straight ahead,
// made into a clip by Clip::MakeShift (clip.h). Bounds are limits.h's.
//
//   headeye::GazeRequest request;
//   request.angle_deg = -30;        // [-90, 90] degrees
//   request.display_time_s = 1.5;   // (0, 60] seconds
//   request.fps = 29.97;            // (0, 1000] Hz
//   request.mode = headeye::SynthesisMode::kNatural;
//   absl::Status valid = headeye::ValidateGazeRequest(request);
//   headeye::InvalidField(valid);   // "" when valid, else e.g. "fps"

#ifndef HEADEYE_MODEL_REQUEST_H_
#define HEADEYE_MODEL_REQUEST_H_

#include <string>
#include <string_view>

#include "absl/status/status.h"
#include "headeye/model/limits.h"

namespace headeye {

// How the curves are built from the model's parameters. The values are the
// wire's (headeye.v1.SynthesisMode), so a front end casts a known wire
// value; the wire's UNSPECIFIED (0) is served as kGazeLocked by the front
// end and is not a SynthesisMode. Validation refuses any other value.
enum class SynthesisMode : int {
  // The default: the paper's timing, head share and shapes, with the gaze
  // held exactly on the target once the saccade lands (model-spec section 5).
  kGazeLocked = 1,
  // The paper's equations literally, including their overshoot for small
  // targets (model-spec section 4).
  kPaper = 2,
  // GAZE_LOCKED's timing, head share and final gaze with human kinematics:
  // main-sequence saccades with skewed velocity profiles, minimum-jerk head
  // movement, the eye's range approached through a C1 soft limit
  // (behaviour-spec section 1; docs/model.md, "NATURAL").
  kNatural = 3,
};

// "GAZE_LOCKED", "PAPER" or "NATURAL"; "UNKNOWN" for any other value.
std::string_view SynthesisModeName(SynthesisMode mode);

// OK for the three modes; INVALID_ARGUMENT naming `mode` otherwise, e.g.
// "mode must be GAZE_LOCKED, PAPER or NATURAL; got 7".
absl::Status ValidateSynthesisMode(SynthesisMode mode);

struct GazeRequest {
  // Target yaw, degrees, in [-90, 90]; positive and negative are mirror
  // images (model-spec D2), 0 gives a clip with no motion.
  double angle_deg = 0.0;
  // How long the target is shown, seconds, in (0, 60]. The model clamps it
  // to its rows ([0.5, 2.0] for the paper's) for the parameters only; the
  // clip lasts at least this long (model-spec D3, D6).
  double display_time_s = 0.0;
  // Output frame rate, Hz, in (0, 1000]; non-integer rates such as 29.97 are
  // fine. Frame i is at i / fps seconds.
  double fps = 0.0;
  SynthesisMode mode = SynthesisMode::kGazeLocked;
};

// A status returned by ValidateGazeRequest (and the other validators)
// carries the offending field's path (limits.h: kAngleField, ...) as the
// payload under this URL, so a front end (the CLI) can name its own flag.
inline constexpr char kFieldPayloadUrl[] = "headeye.dev/field";

// OK, or INVALID_ARGUMENT for the first field that is NaN, infinite or out of
// range, with a message naming the field, its range and the value received,
// e.g. "angle_deg must be a finite number in [-90, 90] degrees; got nan".
absl::Status ValidateGazeRequest(const GazeRequest& request);

// The field payload of `status` (one of the k*Field names), or empty.
std::string InvalidField(const absl::Status& status);

}  // namespace headeye

#endif  // HEADEYE_MODEL_REQUEST_H_
