// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// The behaviour library's planning steps, shared by ExpandBehaviour (every
// turn known kTurnNoticeS ahead) and live sessions (turns arriving as
// events): the draws, the targets' sink and the conversation planner, one
// turn at a time from a state that can be kept and planned from again.
// Not installed.

#ifndef HEADEYE_BEHAVIOUR_INTERNAL_PLAN_H_
#define HEADEYE_BEHAVIOUR_INTERNAL_PLAN_H_

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/types/span.h"
#include "headeye/behaviour/behaviour.h"
#include "headeye/model/script.h"

namespace headeye::internal {

// --- Draws -------------------------------------------------------------------

// A span's stream of uniform draws: draw n (n = 1, 2, ...) is
// UnitIntervalOf(SplitMix64Output(span_seed, n)), span_seed =
// SplitMix64Output(seed ^ kBehaviourSalt, span index + 1). Draws are taken
// in the order the span's plan advances in time, so a choice never depends
// on one made later; `count` (the draws taken) is all the state there is.
uint64_t BehaviourSpanSeed(uint64_t seed, size_t span);

class Draws {
 public:
  Draws(uint64_t span_seed, uint64_t count) : seed_(span_seed), n_(count) {}

  double Uniform();
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  // A standard normal by Box and Muller (1958), from two draws.
  double Normal();
  // Log-normal with this median and log-spread, clamped to [lo, hi].
  double LogNormal(double median, double sigma, double lo, double hi);
  uint64_t count() const { return n_; }

 private:
  uint64_t seed_;
  uint64_t n_;
};

// --- Emitting targets --------------------------------------------------------

class Targets {
 public:
  explicit Targets(std::vector<GazeTarget>* out) : out_(out) {}

  // A target from `onset_s`, planned to be held for `planned_s` (its
  // display time, which the shift's parameters read: given explicitly, so
  // a shift never reads the next onset).
  void Point(double onset_s, const Vec3& p, double planned_s);
  void Angle(double onset_s, double yaw_deg, double pitch_deg,
             double planned_s);

 private:
  // Two choices at one instant: the later one is what the character does.
  void Push(GazeTarget t);
  std::vector<GazeTarget>* out_;
};

// --- Conversation ------------------------------------------------------------

// Before a turn's end the gaze is back on the face this long, seconds.
inline constexpr double kLookBackS = 1.0;

// What a conversation's plan derives from its fields and the eye midpoint.
struct ConversationShape {
  Vec3 eye;
  FaceTriangle face;
  double distance = 0.0;
  Vec3 toward;
  double aversion_chance = 0.0;
  double face_median[2] = {1.0, 1.0};  // Listening, speaking.
  double target_odds[2] = {1.0, 1.0};
};
ConversationShape MakeConversationShape(const Conversation& c,
                                        const Vec3& eye_midpoint);

// What a conversation's plan carries from one turn to the next: the time
// on the face and in all per role, the steering, where the gaze is, and
// the draws taken.
struct ConversationState {
  double face_s[2] = {0.0, 0.0};
  double total_s[2] = {0.0, 0.0};
  double log_steer[2] = {0.0, 0.0};
  bool on_face = false;
  int face_point = 0;
  uint64_t draws = 0;
};

// A turn's end as the plan learns it: from known_s on the turn ends at
// end_s and the gaze is to be back on the face by back_by_s.
struct TurnEnd {
  double known_s = 0.0;
  double end_s = 0.0;
  double back_by_s = 0.0;
};
// The end of a turn known kTurnNoticeS ahead, as in a request.
inline TurnEnd EndKnownAhead(double end_s) {
  return {end_s - kTurnNoticeS, end_s, end_s - kLookBackS};
}

// Plans the turn from `start_s` with `state` as it is at the start, the
// end learnt as `ends` says (in the order learnt, known_s increasing; the
// turn ends at ends.back().end_s; a decision at time x reads the last end
// with known_s <= x, none before the first), appending to `out` its
// targets with onsets before keep_before_s (onsets in [start_s, the end),
// increasing). Stops at the first target with onset >= horizon_s: returns
// false, and `state` is then no turn's. Otherwise returns true with
// `state` as it is at the turn's end. The targets before a horizon are
// those of any later horizon.
bool PlanConversationTurn(const ConversationShape& shape, uint64_t span_seed,
                          bool speaking, double start_s,
                          absl::Span<const TurnEnd> ends, double horizon_s,
                          double keep_before_s, ConversationState* state,
                          std::vector<GazeTarget>* out);

// A conversation's partner_eyes and tunable fields (not its turns), the
// paths `prefix` + ".partner_eyes" and so on, with a span's ranges.
absl::Status CheckConversationFields(const Conversation& c,
                                     const Vec3& eye_midpoint,
                                     const std::string& prefix);

}  // namespace headeye::internal

#endif  // HEADEYE_BEHAVIOUR_INTERNAL_PLAN_H_
