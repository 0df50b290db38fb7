// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// Frames: what a clip (clip.h) produces, one per index i at i / fps
// seconds, and the deprecated functions that sample a GazePlan directly
// (one frame by index, in O(1), without state).
//
//   std::vector<headeye::Frame> frames(clip.frame_count());
//   clip.Evaluate(0, absl::MakeSpan(frames));
//   frames[10].gaze_yaw_deg;                         // degrees
//   headeye::EyePhaseName(frames[10].eye_phase);     // "SACCADE"

#ifndef HEADEYE_MODEL_FRAME_H_
#define HEADEYE_MODEL_FRAME_H_

#include <cstdint>
#include <string_view>

#include "absl/types/span.h"
#include "headeye/model/plan.h"

namespace headeye {

enum class EyePhase { kLatency, kSaccade, kVor, kFixation };
enum class HeadPhase { kLatency, kMovement, kHold };

// "LATENCY", "SACCADE", "VOR", "FIXATION" / "LATENCY", "MOVEMENT", "HOLD".
std::string_view EyePhaseName(EyePhase phase);
std::string_view HeadPhaseName(HeadPhase phase);

struct Frame {
  uint32_t index = 0;         // 0-based frame number, < the clip's N.
  double time_s = 0.0;        // index / fps, seconds from target onset
                              // (from the clip's start for a script).
  double head_yaw_deg = 0.0;  // Head relative to its initial facing.
  double eye_yaw_deg = 0.0;   // Eye relative to the head.
  double gaze_yaw_deg = 0.0;  // head_yaw_deg + eye_yaw_deg.
  EyePhase eye_phase = EyePhase::kLatency;
  HeadPhase head_phase = HeadPhase::kLatency;
  // Gaze scripts (script.h) fill the fields below; a single shift
  // (Clip::MakeShift) is horizontal, has no blinks and one target, so they
  // are all 0 there (and its outputs leave them out: ChannelSet).
  double head_pitch_deg = 0.0;  // + up, head relative to its initial facing.
  double eye_pitch_deg = 0.0;   // + up, eye relative to the head.
  double gaze_pitch_deg = 0.0;  // head_pitch_deg + eye_pitch_deg.
  double eyelid_closure = 0.0;  // Blink closure of the upper lids, [0, 1]:
                                // 0 open (at their resting place for the
                                // eye pitch), 1 closed.
  uint32_t target_index = 0;    // The script target whose shift this frame
                                // belongs to (0 before the first onset).
  // Each eye relative to the head, degrees, signed as eye_yaw_deg and
  // eye_pitch_deg, which are the means of the two. Equal to them for
  // targets at infinity; vergence is left_eye_yaw_deg - right_eye_yaw_deg
  // (negative: converged on a near point).
  double left_eye_yaw_deg = 0.0;
  double right_eye_yaw_deg = 0.0;
  double left_eye_pitch_deg = 0.0;
  double right_eye_pitch_deg = 0.0;
  // The current target's direction at this frame in the body frame, seen
  // from the eye midpoint, degrees; 0 before the first onset.
  double target_yaw_deg = 0.0;
  double target_pitch_deg = 0.0;
  // Eye midpoint to the current target, metres; 0 at infinity (an angle
  // target) and before the first onset.
  double fixation_distance_m = 0.0;
  // The upper lids' gaze-following rotation, degrees, + up: 0 unless the
  // script's life.lids_follow_gaze. eyelid_closure stays the blink.
  double upper_lid_deg = 0.0;
};

// The shape of model-spec D4, g(u) = e^(a (u - 1)) * sin(pi u / 2)^b, for u
// in [0, 1]: g(0) = 0 (b > 0), g(1) = 1.
double Shape(double u, const ShapeConstants& shape);

// Deprecated: Clip::EvaluateAt. The curves at time `time_s` (seconds, any
// finite value; t < 0 is before onset, LATENCY). Returns head, eye, gaze and
// phases; `index` is left 0.
Frame EvaluateAt(const GazePlan& plan, double time_s);

// Deprecated: Clip::EvaluateFrame. Frame `index` of the clip; index <
// plan.frame_count (checked: use CheckStartFrame for input from outside).
// Pure and O(1).
Frame EvaluateFrame(const GazePlan& plan, uint32_t index);

// Deprecated: Clip::Evaluate. Frames [first, first + out.size()) into
// `out`, each the same bits as EvaluateFrame's. The mode is chosen once per
// call, not per frame, which makes a frame about a third cheaper than a
// loop of EvaluateFrame calls (docs/performance.md). Checked: `out` does not
// overlap `plan` and first + out.size() <= plan.frame_count.
void EvaluateFrames(const GazePlan& plan, uint32_t first,
                    absl::Span<Frame> out);

}  // namespace headeye

#endif  // HEADEYE_MODEL_FRAME_H_
