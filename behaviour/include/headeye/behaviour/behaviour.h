// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// Gaze behaviours: where a character looks, chosen for it. A behaviour
// request is a gaze script without targets (its fps, mode, rig, life,
// blinks, seed and end) and spans of behaviour over the clip: a
// conversation with a partner whose turns say when this character speaks
// or listens, or idle looking at points of interest (or about, without
// any). ExpandBehaviour turns it into an ordinary GazeScript, whose frames
// Clip::Make (headeye/model/clip.h) then synthesizes like any other.
//
//   headeye::BehaviourRequest request;
//   request.script.fps = 60;
//   request.script.mode = headeye::SynthesisMode::kNatural;
//   request.script.end_time_s = 120;
//   headeye::Conversation talk;
//   talk.partner_eyes = {0.0, 0.1, 1.5};
//   talk.turns = {{0.0, headeye::Role::kListening},
//                 {6.5, headeye::Role::kSpeaking}};
//   request.spans = {{.start_s = 0, .end_s = 120, .kind = talk}};
//   absl::StatusOr<headeye::GazeScript> script =
//       headeye::ExpandBehaviour(request);
//   // !ok(): INVALID_ARGUMENT naming e.g. "spans[0].conversation.turns[1]
//   // .start_s" and its range.
//
// Choices depend only on the request and GazeScript::seed, drawn from the
// generator the blinks use (SplitMix64, docs/scripts.md), so the same
// request gives the same script on any machine. A choice made at time t
// reads only what is known at t: the spans and turns that have started,
// and a turn's start kTurnNoticeS before it (the end of a line of dialogue
// a game knows as it plays it), never anything later.

#ifndef HEADEYE_BEHAVIOUR_BEHAVIOUR_H_
#define HEADEYE_BEHAVIOUR_BEHAVIOUR_H_

#include <cstddef>
#include <variant>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "headeye/model/frame.h"
#include "headeye/model/limits.h"
#include "headeye/model/script.h"
#include "headeye/model/tables.h"

namespace headeye {

enum class Role {
  kUnspecified = 0,  // Refused: every turn says who speaks.
  kListening = 1,
  kSpeaking = 2,
};

// A place worth looking at during an idle span.
struct PointOfInterest {
  // Body frame, metres (script.h's Vec3): at least kMinPointDistanceM from
  // the eye midpoint at rest, its direction inside the targets' ranges
  // (yaw [-90, 90], pitch [-60, 60] degrees).
  Vec3 position;
  // > 0, finite: the point's share of the span's looking time is
  // salience / (the sum over the span's points).
  double salience = 0.0;
};

struct Idle {
  // 0 .. kMaxPointsOfInterest. None: looking about within +-40 degrees of
  // yaw and +-20 of pitch, mostly near straight ahead.
  std::vector<PointOfInterest> points;
  // The median time a fixation lasts, seconds: 0 = kDefaultIdleFixationS,
  // else [1, 3].
  double fixation_median_s = 0.0;
};

struct Turn {
  // Seconds on the clip's clock; a conversation's first turn starts at its
  // span's start, each later one strictly after the previous one.
  double start_s = 0.0;
  // This character's role from start_s to the next turn (or the span's
  // end).
  Role role = Role::kUnspecified;
};

struct Conversation {
  // The midpoint of the partner's eyes, body frame, metres: [0.3, 20] m from
  // the eye midpoint at rest, its direction within +-60 degrees of yaw and
  // +-40 of pitch. The partner's face is their two eyes (6.3 cm apart,
  // level with this point, across the line of sight) and their mouth 7 cm
  // below it.
  Vec3 partner_eyes;
  std::vector<Turn> turns;  // 1 .. kMaxTurns.
  // The share of listening time the gaze spends on the partner's face:
  // 0 = kDefaultListeningFaceShare, else [0.65, 0.85].
  double listening_face_share = 0.0;
  // The same while speaking: 0 = kDefaultSpeakingFaceShare, else
  // [0.35, 0.5].
  double speaking_face_share = 0.0;
  // The chance a speaking turn begins with a gaze aversion (when it is long
  // enough for one): 0 = kDefaultTurnAversionChance, else [0.6, 1].
  double turn_aversion_chance = 0.0;
};

struct BehaviourSpan {
  // Seconds on the clip's clock: 0 <= start_s < end_s <= the script's
  // end_time_s; spans sorted and not overlapping (one may start where the
  // previous ends). Outside every span the gaze stays where it was.
  double start_s = 0.0;
  double end_s = 0.0;
  // Exactly one kind; std::monostate (none) is refused.
  std::variant<std::monostate, Idle, Conversation> kind;
};

struct BehaviourRequest {
  // Every field but targets, which must be empty; end_time_s is required
  // (> 0).
  GazeScript script;
  std::vector<BehaviourSpan> spans;  // 1 .. kMaxSpans.
};

inline constexpr size_t kMaxSpans = 1000;
inline constexpr size_t kMaxTurns = 10000;
inline constexpr size_t kMaxPointsOfInterest = 100;
// How long before a turn starts the conversation may know of it, seconds.
inline constexpr double kTurnNoticeS = 1.5;
inline constexpr double kDefaultIdleFixationS = 2.0;
inline constexpr double kDefaultListeningFaceShare = 0.75;
inline constexpr double kDefaultSpeakingFaceShare = 0.42;
inline constexpr double kDefaultTurnAversionChance = 0.85;

// The partner's face points for `conversation` seen from the eye midpoint
// at rest `eye_midpoint`: index 0 the partner's eye on this character's
// left (+X), 1 the other eye, 2 the mouth.
struct FaceTriangle {
  Vec3 points[3];
};
FaceTriangle PartnerFace(const Vec3& partner_eyes, const Vec3& eye_midpoint);

// The angle, degrees in [0, 180], between frame `f`'s gaze (direction
// d(gaze_yaw_deg, gaze_pitch_deg)) and the direction to `point` from the
// frame's eye midpoint (`eye_midpoint` at rest, turned with the head by
// R = Ry(head_yaw) Rx(-head_pitch)).
double GazeAngleToDeg(const Frame& f, const Vec3& point,
                      const Vec3& eye_midpoint);
// The gaze is on the partner's face within this angle of partner_eyes.
inline constexpr double kOnFaceDeg = 4.0;

// The behaviour fields' bounds (limits.h's table format); a span's field as
// "spans[k].<name>", a turn's as "spans[k].conversation.turns[j].<name>",
// a point's as "spans[k].idle.points[j].<name>".
extern const FieldLimit kBehaviourRequestLimits[];
extern const size_t kBehaviourRequestLimitCount;

// OK, or INVALID_ARGUMENT naming the first offending field (its path as
// the field payload, request.h's kFieldPayloadUrl) and its range, in this
// order: script.targets (must be empty), script.end_time_s (in (0, 3600]),
// spans (1 .. kMaxSpans), then each span in order: start_s (finite, >= the
// previous span's end_s, < end_s), end_s (<= script.end_time_s), its kind,
// and the kind's fields as listed above (a Conversation's partner_eyes
// reported as "spans[k].conversation.partner_eyes", turns' start_s and
// role, the shares; an Idle's points' position and salience,
// fixation_median_s). The script's other fields are the model's to check
// (ExpandBehaviour).
absl::Status ValidateBehaviourRequest(const BehaviourRequest& request);

// Validates `request` (as above), chooses its targets and returns the
// script: request.script with the targets. A script field the model
// refuses (ValidateGazeScript against `tables`) is reported with its path
// under "script." ("script.fps"). The targets' onsets lie inside the
// spans, strictly increasing, each with display_time_s 0 (until the next
// onset). Every span chooses a target at or shortly after its start. A
// request whose behaviour would need more than kMaxScriptTargets targets
// is refused naming script.end_time_s.
absl::StatusOr<GazeScript> ExpandBehaviour(
    const BehaviourRequest& request,
    const ModelTables& tables = DefaultModelTables());

}  // namespace headeye

#endif  // HEADEYE_BEHAVIOUR_BEHAVIOUR_H_
