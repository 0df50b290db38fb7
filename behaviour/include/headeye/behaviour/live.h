// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// Live sessions whose characters can hold conversations (docs/live.md): a
// headeye::LiveSession (headeye/model/live.h) whose events are targets, as
// there, or conversation turns that arrive as the game learns them. A
// character's conversation chooses its targets as ExpandBehaviour does for
// a conversation span (headeye/behaviour/behaviour.h), and hands each to
// the character's clip once the clock reaches its onset, so that a turn
// arriving later can still change what comes after it.
//
//   headeye::LiveBehaviourSession session;
//   headeye::LiveBehaviourInput in;
//   in.add = {{.id = 7, .start_s = 0.0, .script = npc}};
//   headeye::Conversation talk;
//   talk.partner_eyes = {0.0, 0.05, 1.2};
//   in.events = {{.id = 7, .turn = headeye::LiveTurn{
//       .start_s = 0.5, .role = headeye::Role::kListening,
//       .conversation = talk}}};
//   in.advance_to_s = 1.0 / 60;
//   absl::Status s = session.Apply(in);
//   session.TakeDue([](uint32_t id, absl::Span<const headeye::Frame> f) {});
//
// The frames equal Clip::Make of the script the character amounts to: its
// script's and target events' targets, and its conversations' targets as
// ExpandBehaviour chooses them for the equivalent request (each
// conversation a span from its first turn's start to where it ends, the
// k-th conversation the character holds the request's span k), whenever
// every turn, and every target that ends a conversation, arrives at least
// kTurnNoticeS before it starts (behaviour-spec 6.1 and 7.1). A turn that
// arrives later is planned from its arrival: the frames already due never
// change, and the plan's statistics stay those of 7.1.
//
// Not thread-safe; movable, not copyable.

#ifndef HEADEYE_BEHAVIOUR_LIVE_H_
#define HEADEYE_BEHAVIOUR_LIVE_H_

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "absl/functional/function_ref.h"
#include "absl/status/status.h"
#include "absl/types/span.h"
#include "headeye/behaviour/behaviour.h"
#include "headeye/model/frame.h"
#include "headeye/model/live.h"
#include "headeye/model/script.h"

namespace headeye {

// A conversation turn of a live character.
struct LiveTurn {
  // Seconds on the character's clock, as a target's onset: no earlier than
  // the session clock and after every frame already taken, after the
  // character's last target's onset (its targets so far, the turns' chosen
  // ones included) and its conversation's last turn's start, before its
  // clip's end.
  double start_s = 0.0;
  // This character's role from start_s to the next turn; kUnspecified is
  // refused.
  Role role = Role::kUnspecified;
  // Starts a new conversation at start_s (ending the one running, if any):
  // partner_eyes and the tunable fields as in a span, `turns` empty (the
  // turns are the events). Absent: the turn continues the conversation
  // running, which there must be.
  std::optional<Conversation> conversation = std::nullopt;
};

// Exactly one of target and turn.
struct LiveBehaviourEvent {
  uint32_t id = 0;  // A character present.
  // As LiveEvent's target. For a character in a conversation it ends the
  // conversation at its onset: what the conversation had chosen from then
  // on, turns after it included, is dropped.
  std::optional<GazeTarget> target = std::nullopt;
  std::optional<LiveTurn> turn = std::nullopt;
};

struct LiveBehaviourInput {
  std::vector<LiveCharacter> add = {};
  std::vector<LiveBehaviourEvent> events = {};  // Additions included.
  std::vector<uint32_t> remove = {};
  double advance_to_s = 0.0;  // As LiveInput's.
};

// The turns' fields' bounds (limits.h's table format), named as
// "events[i].turn.<name>".
extern const FieldLimit kLiveTurnLimits[];
extern const size_t kLiveTurnLimitCount;

class LiveBehaviourSession {
 public:
  LiveBehaviourSession();
  LiveBehaviourSession(LiveBehaviourSession&&) noexcept;
  LiveBehaviourSession& operator=(LiveBehaviourSession&&) noexcept;
  ~LiveBehaviourSession();

  // Applies `input` as LiveSession::Apply does (its errors, with the same
  // fields), and the turns. INVALID_ARGUMENT naming "events[i]" for an
  // event with neither or both of target and turn;
  // "events[i].turn.start_s" for a turn not in time (its range in the
  // message), "events[i].turn.role" for an unspecified role,
  // "events[i].turn.conversation" for a turn that continues a conversation
  // where none runs, "events[i].turn.conversation.turns" for a
  // conversation with turns, and its fields as a span's
  // ("events[i].turn.conversation.partner_eyes", "...listening_face_share"
  // and so on). The targets a conversation chooses count toward the
  // session's and the character's limits when they are handed over: at the
  // advance that reaches them (errors naming "advance_to_s") or at the
  // target event that ends the conversation (naming "events[i]"). After an
  // error the session is to be ended.
  absl::Status Apply(const LiveBehaviourInput& input);

  // As LiveSession::TakeDue.
  size_t TakeDue(
      absl::FunctionRef<void(uint32_t id, absl::Span<const Frame> frames)>
          visit);

  double clock_s() const;
  size_t character_count() const;
  // Targets handed to the characters' clips.
  size_t target_count() const;
  size_t frames_due() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace headeye

#endif  // HEADEYE_BEHAVIOUR_LIVE_H_
