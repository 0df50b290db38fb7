// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// A reference evaluator of a headeye.v1 GazePlan, for game engines that call
// Plan once per gaze shift and then compute each tick's pose locally instead
// of streaming frames (docs/integration.md, "Evaluating a plan in the
// engine"). Plain C++17, no dependencies: copy the two files into an engine
// (the package installs them as share/headeye/engine/plan_evaluator.{h,cc};
// the .cc includes the header by its bare name).
//
// Scope: ONE horizontal (yaw) gaze shift from rest, in GAZE_LOCKED or PAPER
// mode, i.e. what the Plan RPC describes. It has no pitch, no blinks, no
// eyelids and no second target. NATURAL mode and gaze scripts (several
// targets, pitch, blinks) are not a function of this plan; stream those
// (Synthesize, SynthesizeScript).
//
// The curves are those of docs/model-spec.md sections 4 (PAPER) and 5
// (GAZE_LOCKED), written from the spec: the plan already holds every part's
// timing, signed amplitude and shape, so evaluation is a few comparisons and
// one shape function per moving part.
//
// Filling the structs: each field mirrors the GazePlan field of the same
// name (proto3 JSON spells it in lowerCamelCase: eyeSaccade.startS,
// headMovement.amplitudeDeg, oculomotorRangeDeg, ...). proto3 JSON leaves
// out fields whose value is 0, so a field missing from the JSON is 0; a
// latency part has no shape. Doubles in the JSON read back exactly, so the
// evaluated angles equal the server's frames to within a few units in the
// last place of the shape function (tested to 1e-9 degrees).

#ifndef HEADEYE_EXAMPLES_ENGINE_PLAN_EVALUATOR_H_
#define HEADEYE_EXAMPLES_ENGINE_PLAN_EVALUATOR_H_

#include <cstdint>
#include <string>
#include <string_view>

namespace headeye::engine {

// The two GazePlan modes this evaluator can evaluate: a type of its own
// (not the model library's SynthesisMode, not an int), so that a mode from
// elsewhere cannot be passed without a conversion the reader sees. Its
// values are the wire's SynthesisMode numbers, so a cast from a proto
// number that PlanModeFromNumber accepted means the same mode.
enum class PlanMode : int { kGazeLocked = 1, kPaper = 2 };

// The mode of a plan from its proto3 JSON name ("SYNTHESIS_MODE_PAPER") or
// its wire number (2). False, leaving *mode as it was, for every other
// value, including SYNTHESIS_MODE_NATURAL (3), whose curves are not a
// function of the plan; a plan never reports UNSPECIFIED (0).
bool PlanModeFromName(std::string_view name, PlanMode* mode);
bool PlanModeFromNumber(int number, PlanMode* mode);

// ShapeConstants: g(u) = e^(a (u - 1)) * sin(pi u / 2)^b for u in [0, 1]
// (model-spec D4); b > 0 so that g(0) = 0, and g(1) = 1.
struct Shape {
  double a = 0.0;  // Dimensionless, finite.
  double b = 1.0;  // Dimensionless, finite, > 0.
};

// PlanPart: covers the half-open interval [start_s, end_s) (model-spec D7)
// and moves by amplitude_deg along g((t - start_s) / duration_s); before
// start_s its progress is 0, from end_s on 1. A part with duration 0 is a
// step at start_s (D5).
struct Part {
  double start_s = 0.0;        // Seconds from the target's onset, >= 0.
  double duration_s = 0.0;     // Seconds, >= 0.
  double end_s = 0.0;          // The plan's start_s + duration_s, used as is.
  double amplitude_deg = 0.0;  // Signed change over the part, degrees.
  Shape shape;                 // Unused for the latency parts.
};

// The GazePlan fields the curves need.
struct Plan {
  PlanMode mode = PlanMode::kGazeLocked;
  // Frame rate, Hz, (0, 1000]: frame i is at i / fps seconds.
  double fps = 0.0;
  // N: frames 0 .. N-1 exist; the clip lasts end_time_s seconds.
  uint32_t frame_count = 0;
  double end_time_s = 0.0;
  Part eye_latency;    // [0, t_E2), no motion.
  Part eye_saccade;    // PAPER: the eye's saccade; GAZE_LOCKED: the desired
                       // gaze's, from 0 to the target.
  Part eye_vor;        // PAPER: the eye's return; GAZE_LOCKED: only its end
                       // is used, where the VOR phase ends.
  Part head_latency;   // [0, t_H2), no motion.
  Part head_movement;  // The head's movement.
  // GAZE_LOCKED's head share r in [0, 1]. Informational: head_movement's
  // amplitude already is s * r * A.
  double head_share = 0.0;
  // GAZE_LOCKED's oculomotor range, degrees, > 0: |eye| never exceeds it.
  double oculomotor_range_deg = 0.0;
};

// The wire's phase numbers (EyePhase, HeadPhase).
enum class EyePhase { kLatency = 1, kSaccade = 2, kVor = 3, kFixation = 4 };
enum class HeadPhase { kLatency = 1, kMovement = 2, kHold = 3 };

// One pose: what a HeadEyeFrame carries besides index and time. Angles in
// degrees, + turns the face to the character's left (docs/api-contract.md);
// eye relative to the head, gaze = head + eye.
struct Pose {
  double head_yaw_deg = 0.0;
  double eye_yaw_deg = 0.0;
  double gaze_yaw_deg = 0.0;
  EyePhase eye_phase = EyePhase::kLatency;
  HeadPhase head_phase = HeadPhase::kLatency;
};

// "" when `plan` can be evaluated; otherwise why not, naming the GazePlan
// field by its .proto name and the allowed range, e.g. "eye_saccade.shape.b
// must be a finite number > 0; got 0". Evaluating a plan that fails this
// check gives unspecified (but never undefined) results.
std::string CheckPlan(const Plan& plan);

// The pose at `time_s` seconds from the target's onset, any finite value
// (before 0 the pose is the rest pose, after the clip's end the final one).
Pose Evaluate(const Plan& plan, double time_s);

// The pose of frame `index`, at index / fps: equal to the server's
// HeadEyeFrame `index` for the same request. Any index; frames at or past
// frame_count hold the final pose.
Pose EvaluateFrame(const Plan& plan, uint32_t index);

}  // namespace headeye::engine

#endif  // HEADEYE_EXAMPLES_ENGINE_PLAN_EVALUATOR_H_
