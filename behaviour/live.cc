// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// Conversations in live sessions. Each character in a conversation keeps
// its turns from the one holding the last target handed over on: per turn
// the planner's state at its start, the turn's end as learnt (the clip's
// end until a next turn, or a target, brings it forward) and its plan so
// far. A turn S that arrives when everything up to c is decided (the last
// target handed over, the clock, the last frame sent) closes the open turn
// at S, learnt at max(S - kTurnNoticeS, c+): every decision at or before c
// reads only what was known then, so the new plan keeps every target
// handed over (checked), and a turn known kTurnNoticeS ahead is planned as
// ExpandBehaviour plans it.

#include "headeye/behaviour/live.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <deque>
#include <limits>
#include <memory>
#include <set>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "absl/strings/cord.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_replace.h"
#include "behaviour/internal/plan.h"
#include "headeye/model/numbers.h"
#include "headeye/model/request.h"

namespace headeye {

const FieldLimit kLiveTurnLimits[] = {
    {.wire_name = "events[i].turn.start_s",
     .kind = FieldKind::kReal,
     .unit = "seconds",
     .min = 0.0,
     .min_inclusive = true,
     .max = kMaxLiveClockS,
     .max_inclusive = false,
     .note = "on the character's clock: at or after the session clock, "
             "after the frames sent, the character's last target's onset "
             "and its conversation's last turn's start, before its clip's "
             "end"},
    {.wire_name = "events[i].turn.role",
     .kind = FieldKind::kEnum,
     .unit = "",
     .min = 0,
     .min_inclusive = true,
     .max = 0,
     .max_inclusive = true,
     .allowed = "LISTENING or SPEAKING"},
    {.wire_name = "events[i].turn.conversation.turns",
     .kind = FieldKind::kCount,
     .unit = "turns",
     .min = 0,
     .min_inclusive = true,
     .max = 0,
     .max_inclusive = true,
     .note = "a live conversation's turns are events"},
};
const size_t kLiveTurnLimitCount =
    sizeof(kLiveTurnLimits) / sizeof(kLiveTurnLimits[0]);

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
// How far past the clock an open turn is planned at least, seconds.
constexpr double kPlanAheadS = 4.0;

absl::Status WithField(absl::Status status, const std::string& path) {
  status.SetPayload(kFieldPayloadUrl, absl::Cord(path));
  return status;
}
absl::Status Invalid(const std::string& path, const std::string& message) {
  return WithField(absl::InvalidArgumentError(message), path);
}

// An error of the model session about its input's events[0] as about
// events[i].
absl::Status AsEvent(const absl::Status& status, size_t i) {
  const std::string from = "events[0]";
  const std::string to = absl::StrCat("events[", i, "]");
  const auto payload = status.GetPayload(kFieldPayloadUrl);
  std::string path = payload ? std::string(*payload) : "";
  if (path.rfind(from, 0) == 0) path = to + path.substr(from.size());
  return WithField(
      absl::Status(status.code(),
                   absl::StrReplaceAll(status.message(), {{from, to}})),
      path);
}

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
bool SameTarget(const GazeTarget& a, const GazeTarget& b) {
  if (!SameBits(a.onset_s, b.onset_s) ||
      !SameBits(a.display_time_s, b.display_time_s) ||
      a.position.has_value() != b.position.has_value()) {
    return false;
  }
  return !a.position.has_value() ||
         (SameBits(a.position->x_m, b.position->x_m) &&
          SameBits(a.position->y_m, b.position->y_m) &&
          SameBits(a.position->z_m, b.position->z_m));
}

struct PendingTurn {
  std::shared_ptr<const internal::ConversationShape> shape;
  uint64_t span_seed = 0;
  bool first = false;  // Its conversation's first turn.
  bool speaking = false;
  double start_s = 0.0;
  internal::ConversationState at_start;
  // The end as learnt; the last one the turn's (the clip's end until the
  // next turn or a target brings it forward).
  std::vector<internal::TurnEnd> ends;
  // The plan from start_s, every target before covered_s (infinite: all);
  // the first `handed` are in the character's clip.
  std::vector<GazeTarget> planned;
  size_t handed = 0;
  double covered_s = -kInfinity;
  // Its end is its own (a next turn or a target gave it), and at_end its
  // state there once `complete`.
  bool closed = false;
  bool complete = false;
  internal::ConversationState at_end;
};

struct Character {
  double start_s = 0.0;
  double fps = 0.0;
  double end_s = 0.0;  // The clip's end, on the character's clock.
  Vec3 eye;
  uint64_t seed = 0;
  double last_onset_s = -kInfinity;  // The clip's last target's.
  // From the turn holding the last target handed over on; the last is the
  // open turn while a conversation runs.
  std::deque<PendingTurn> turns;
  size_t conversations = 0;  // Begun (and not dropped): the next one's span.
};

// Plans `turn` anew from its start, keeping its targets before
// `covered_s` (and to its end when closed, for its state there); the
// targets handed over must come out the same.
absl::Status Replan(PendingTurn& turn, double covered_s) {
  internal::ConversationState state = turn.at_start;
  std::vector<GazeTarget> planned;
  const bool to_end = turn.closed && !turn.complete;
  const bool complete = internal::PlanConversationTurn(
      *turn.shape, turn.span_seed, turn.speaking, turn.start_s, turn.ends,
      to_end ? kInfinity : covered_s, covered_s, &state, &planned);
  bool same = planned.size() >= turn.handed;
  for (size_t k = 0; same && k < turn.handed; ++k) {
    same = SameTarget(planned[k], turn.planned[k]);
  }
  if (!same) {
    return absl::InternalError(
        "a conversation's new plan changed a target already handed over");
  }
  turn.planned = std::move(planned);
  turn.covered_s = covered_s >= turn.ends.back().end_s ? kInfinity : covered_s;
  if (complete && !turn.complete) {
    turn.complete = true;
    turn.at_end = state;
  }
  return absl::OkStatus();
}

// `turn` ends at end_s, learnt now, the character's last target handed
// over having onset c.
absl::Status Close(PendingTurn& turn, double end_s, double c) {
  turn.ends.erase(
      std::remove_if(turn.ends.begin(), turn.ends.end(),
                     [c](const internal::TurnEnd& e) { return e.known_s > c; }),
      turn.ends.end());
  const double known =
      std::max(end_s - kTurnNoticeS, std::nextafter(c, kInfinity));
  turn.ends.push_back(
      {.known_s = known,
       .end_s = end_s,
       .back_by_s = std::max(end_s - internal::kLookBackS, known)});
  turn.closed = true;
  turn.complete = false;
  return Replan(turn, turn.covered_s);
}

}  // namespace

struct LiveBehaviourSession::Impl {
  LiveSession session;
  std::unordered_map<uint32_t, Character> characters;
  // The ids that may be in a conversation (in id order, the order their
  // targets are handed over in); the others are dropped as found.
  std::set<uint32_t> talking;
  bool started = false;
  std::vector<LiveEvent> handing;

  // Appends to `handing` the targets of `turn` with onsets at or before
  // session time `until_s`, planning it further as needed; `more` false if
  // a later turn has none.
  absl::Status Collect(uint32_t id, const Character& ch, PendingTurn& turn,
                       double until_s, bool* more) {
    for (;;) {
      if (turn.handed == turn.planned.size()) {
        if (turn.covered_s == kInfinity) return absl::OkStatus();
        // Everything before covered_s is planned.
        if (ch.start_s + turn.covered_s > until_s) {
          *more = false;
          return absl::OkStatus();
        }
        double cover = kInfinity;
        if (std::isfinite(until_s)) {
          cover = std::max(until_s - ch.start_s + kPlanAheadS,
                           std::isfinite(turn.covered_s)
                               ? 2.0 * turn.covered_s - turn.start_s
                               : -kInfinity);
        }
        if (absl::Status s = Replan(turn, cover); !s.ok()) return s;
        continue;
      }
      const GazeTarget& next = turn.planned[turn.handed];
      if (!(ch.start_s + next.onset_s <= until_s)) {
        *more = false;
        return absl::OkStatus();
      }
      handing.push_back({.id = id, .target = next});
      ++turn.handed;
    }
  }

  // Hands over the targets of `id`'s conversation with onsets at or before
  // session time `until_s` (all if infinite) to its clip; errors named
  // `path`.
  absl::Status HandOver(uint32_t id, Character& ch, double until_s,
                        const std::string& path) {
    handing.clear();
    for (PendingTurn& turn : ch.turns) {
      bool more = true;
      if (absl::Status s = Collect(id, ch, turn, until_s, &more); !s.ok()) {
        return s;
      }
      if (!more) break;
    }
    if (!handing.empty()) {
      if (absl::Status s = session.Apply(
              {.events = handing, .advance_to_s = session.clock_s()});
          !s.ok()) {
        // Its limits; anything else is the model's word on a target.
        const std::string field = std::string(InvalidField(s));
        std::string why;
        if (field == "events") {
          why = absl::StrCat("would pass the session's limit of ",
                             kMaxLiveSessionTargets, " targets");
        } else if (field.size() > 7 &&
                   field.compare(field.size() - 7, 7, ".target") == 0) {
          why = absl::StrCat("would pass the character's limit of ",
                             kMaxScriptTargets, " targets");
        } else {
          why = absl::StrCat("are refused: ", s.message());
        }
        return WithField(
            absl::Status(s.code(),
                         absl::StrCat(path,
                                      ": the targets the conversation "
                                      "of character ",
                                      id, " chose ", why)),
            path);
      }
      ch.last_onset_s = handing.back().target.onset_s;
    }
    // A turn before the one holding the last target handed over is done.
    while (ch.turns.size() > 1 && ch.turns[1].handed > 0) {
      ch.turns.pop_front();
    }
    return absl::OkStatus();
  }

  // The time on the clock of `ch` (`taken` frames sent) up to which
  // everything is decided: the last target handed over, the clock, the
  // last frame sent.
  double Decided(const Character& ch, uint32_t taken) const {
    double c = std::max(ch.last_onset_s, session.clock_s() - ch.start_s);
    if (taken > 0) c = std::max(c, static_cast<double>(taken - 1) / ch.fps);
    return c;
  }

  // Whether a target or turn at `onset_s` on the clock of `ch` (`taken`
  // frames sent) is in time.
  bool InTime(const Character& ch, uint32_t taken, double onset_s) const {
    return std::isfinite(onset_s) && onset_s >= 0.0 &&
           ch.start_s + onset_s >= session.clock_s() &&
           (taken == 0 || onset_s > static_cast<double>(taken - 1) / ch.fps) &&
           onset_s > ch.last_onset_s;
  }

  // A target at `onset_s` (in time) ends the conversation of `ch`: what it
  // chose before is handed over, the rest dropped.
  absl::Status EndConversation(uint32_t id, Character& ch, uint32_t taken,
                               double onset_s, const std::string& path) {
    while (!ch.turns.empty() && ch.turns.back().start_s >= onset_s) {
      if (ch.turns.back().first) --ch.conversations;
      ch.turns.pop_back();
    }
    if (!ch.turns.empty()) {
      PendingTurn& last = ch.turns.back();
      absl::Status s = onset_s < last.ends.back().end_s
                           ? Close(last, onset_s, Decided(ch, taken))
                           : Replan(last, kInfinity);
      if (!s.ok()) return s;
    }
    if (absl::Status s = HandOver(id, ch, kInfinity, path); !s.ok()) return s;
    ch.turns.clear();
    return absl::OkStatus();
  }

  absl::Status Turn(size_t i, uint32_t id, Character& ch, uint32_t taken,
                    const LiveTurn& turn) {
    const std::string at = absl::StrCat("events[", i, "].turn");
    const double s = turn.start_s;
    const bool talking = !ch.turns.empty();
    const double previous = talking ? ch.turns.back().start_s : -kInfinity;
    if (!(InTime(ch, taken, s) && s > previous && s < ch.end_s)) {
      const double clock = session.clock_s() - ch.start_s;
      std::string after = absl::StrCat("at or after the session clock (",
                                       FormatShortest(clock), " s on it)");
      if (taken > 0) {
        absl::StrAppend(&after, ", after the last frame sent (",
                        FormatShortest(static_cast<double>(taken - 1) / ch.fps),
                        ")");
      }
      if (std::isfinite(ch.last_onset_s)) {
        absl::StrAppend(&after, ", after the last target's onset (",
                        FormatShortest(ch.last_onset_s), ")");
      }
      if (talking) {
        absl::StrAppend(&after, ", after the last turn's start (",
                        FormatShortest(previous), ")");
      }
      return Invalid(
          at + ".start_s",
          absl::StrCat(at,
                       ".start_s must be a finite number of seconds on the "
                       "character's clock in [0, ",
                       FormatShortest(ch.end_s), "): ", after,
                       ", before the clip's end; got ", FormatShortest(s),
                       " (character ", id, ")"));
    }
    if (turn.role != Role::kListening && turn.role != Role::kSpeaking) {
      return Invalid(
          at + ".role",
          absl::StrCat(at,
                       ".role must be LISTENING or SPEAKING; "
                       "got ",
                       static_cast<int>(turn.role), " (character ", id, ")"));
    }
    if (turn.conversation.has_value()) {
      const Conversation& c = *turn.conversation;
      const std::string path = at + ".conversation";
      if (!c.turns.empty()) {
        return Invalid(
            path + ".turns",
            absl::StrCat(path,
                         ".turns must be empty: a live conversation's turns "
                         "are events; got ",
                         c.turns.size(), " turns (character ", id, ")"));
      }
      if (absl::Status st = internal::CheckConversationFields(c, ch.eye, path);
          !st.ok()) {
        return WithField(
            absl::Status(st.code(),
                         absl::StrCat(st.message(), " (character ", id, ")")),
            std::string(InvalidField(st)));
      }
    } else if (!talking) {
      return Invalid(
          at + ".conversation",
          absl::StrCat(at, ".conversation is required: character ", id,
                       " has no conversation running (a turn with one "
                       "starts it, a target ends it)"));
    }
    PendingTurn next;
    if (talking) {
      PendingTurn& open = ch.turns.back();
      if (absl::Status st = Close(open, s, Decided(ch, taken)); !st.ok()) {
        return st;
      }
      next.shape = open.shape;
      next.span_seed = open.span_seed;
      next.at_start = open.at_end;
    }
    if (turn.conversation.has_value()) {
      next.shape = std::make_shared<const internal::ConversationShape>(
          internal::MakeConversationShape(*turn.conversation, ch.eye));
      next.span_seed = internal::BehaviourSpanSeed(ch.seed, ch.conversations);
      next.first = true;
      next.at_start = internal::ConversationState();
      ++ch.conversations;
    }
    next.speaking = turn.role == Role::kSpeaking;
    next.start_s = s;
    next.ends = {internal::EndKnownAhead(ch.end_s)};
    ch.turns.push_back(std::move(next));
    return absl::OkStatus();
  }
};

LiveBehaviourSession::LiveBehaviourSession()
    : impl_(std::make_unique<Impl>()) {}
LiveBehaviourSession::LiveBehaviourSession(LiveBehaviourSession&&) noexcept =
    default;
LiveBehaviourSession& LiveBehaviourSession::operator=(
    LiveBehaviourSession&&) noexcept = default;
LiveBehaviourSession::~LiveBehaviourSession() = default;

absl::Status LiveBehaviourSession::Apply(const LiveBehaviourInput& input) {
  Impl& s = *impl_;
  const double clock = s.session.clock_s();
  if (!s.started || !input.add.empty()) {
    if (absl::Status st =
            s.session.Apply({.add = input.add, .advance_to_s = clock});
        !st.ok()) {
      return st;
    }
    s.started = true;
    for (const LiveCharacter& a : input.add) {
      Character ch;
      ch.start_s = a.start_s;
      ch.fps = a.script.fps;
      ch.end_s =
          a.script.end_time_s == 0.0 ? kLiveEndTimeS : a.script.end_time_s;
      ch.eye = a.script.rig.eye_midpoint.value_or(kDefaultEyeMidpoint);
      ch.seed = a.script.seed;
      if (!a.script.targets.empty()) {
        ch.last_onset_s = a.script.targets.back().onset_s;
      }
      s.characters[a.id] = std::move(ch);
    }
  }
  for (size_t i = 0; i < input.events.size(); ++i) {
    const LiveBehaviourEvent& e = input.events[i];
    const std::optional<uint32_t> taken = s.session.frames_taken(e.id);
    if (!taken.has_value()) {
      const std::string at = absl::StrCat("events[", i, "].id");
      return Invalid(at, absl::StrCat(at, " ", e.id,
                                      " is not a character of the session"));
    }
    if (e.target.has_value() == e.turn.has_value()) {
      const std::string at = absl::StrCat("events[", i, "]");
      return Invalid(
          at, absl::StrCat(at, " must set exactly one of target and turn; got ",
                           e.target.has_value() ? "both" : "neither",
                           " (character ", e.id, ")"));
    }
    Character& ch = s.characters.at(e.id);
    if (e.turn.has_value()) {
      if (absl::Status st = s.Turn(i, e.id, ch, *taken, *e.turn); !st.ok()) {
        return st;
      }
      s.talking.insert(e.id);
      continue;
    }
    const double onset = e.target->onset_s;
    if (!ch.turns.empty() && s.InTime(ch, *taken, onset)) {
      if (absl::Status st = s.EndConversation(e.id, ch, *taken, onset,
                                              absl::StrCat("events[", i, "]"));
          !st.ok()) {
        return st;
      }
    }
    if (absl::Status st =
            s.session.Apply({.events = {{.id = e.id, .target = *e.target}},
                             .advance_to_s = clock});
        !st.ok()) {
      return AsEvent(st, i);
    }
    ch.last_onset_s = onset;
  }
  if (!input.remove.empty()) {
    if (absl::Status st =
            s.session.Apply({.remove = input.remove, .advance_to_s = clock});
        !st.ok()) {
      return st;
    }
    for (uint32_t id : input.remove) s.characters.erase(id);
  }
  const double to = input.advance_to_s;
  if (to >= clock && to <= kMaxLiveClockS) {
    for (auto it = s.talking.begin(); it != s.talking.end();) {
      const uint32_t id = *it;
      const auto c = s.characters.find(id);
      if (c == s.characters.end() || c->second.turns.empty()) {
        it = s.talking.erase(it);
        continue;
      }
      if (!s.session.frames_taken(id).has_value()) {
        // Ended at its clip's end.
        s.characters.erase(c);
        it = s.talking.erase(it);
        continue;
      }
      if (absl::Status st = s.HandOver(id, c->second, to, "advance_to_s");
          !st.ok()) {
        return st;
      }
      ++it;
    }
  }
  return s.session.Apply({.advance_to_s = to});
}

size_t LiveBehaviourSession::TakeDue(
    absl::FunctionRef<void(uint32_t id, absl::Span<const Frame> frames)>
        visit) {
  Impl& s = *impl_;
  const size_t n = s.session.TakeDue(visit);
  if (s.session.character_count() < s.characters.size()) {
    // Some ended at their clips' ends.
    for (auto it = s.characters.begin(); it != s.characters.end();) {
      if (s.session.frames_taken(it->first).has_value()) {
        ++it;
      } else {
        it = s.characters.erase(it);
      }
    }
  }
  return n;
}

double LiveBehaviourSession::clock_s() const {
  return impl_->session.clock_s();
}
size_t LiveBehaviourSession::character_count() const {
  return impl_->session.character_count();
}
size_t LiveBehaviourSession::target_count() const {
  return impl_->session.target_count();
}
size_t LiveBehaviourSession::frames_due() const {
  return impl_->session.frames_due();
}

}  // namespace headeye
