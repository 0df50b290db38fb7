// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// LiveBehaviourSession (headeye/behaviour/live.h): conversation turns as
// live events. The error rows first; then random sessions (characters with
// their own start, fps, mode, life and blinks, plain targets, conversations
// one after another, ended by the next, by a target or by the clip's end,
// every turn sent 1.5-10 s ahead, the inputs split at random) whose every
// character's frames must be, bit for bit, Clip::Make's on the script
// ExpandBehaviour chooses for the equivalent request (with the plain
// targets); then turns arriving late: every input accepted, frames due
// exactly, the same frames on a second run, and section 7.1's statistics
// over a long dialogue.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "gtest/gtest.h"
#include "headeye/behaviour/behaviour.h"
#include "headeye/behaviour/live.h"
#include "headeye/model/clip.h"
#include "headeye/model/frame.h"
#include "headeye/model/live.h"
#include "headeye/model/request.h"
#include "headeye/model/script.h"
#include "tests/behaviour/conversation_measure.h"
#include "tests/support/same_bits.h"

namespace headeye::behaviour_test {
namespace {

using ::headeye::testing::FramesIdentical;

std::string FieldOf(const absl::Status& s) {
  const auto field = s.GetPayload(kFieldPayloadUrl);
  return field ? std::string(*field) : "";
}

GazeScript NaturalScript() {
  GazeScript s;
  s.fps = 60;
  s.mode = SynthesisMode::kNatural;
  s.blinks = true;
  s.seed = 7;
  return s;
}

Conversation Talk() {
  Conversation c;
  c.partner_eyes = {0.2, 0.1, 1.4};
  return c;
}

LiveBehaviourEvent TurnEvent(uint32_t id, double start_s, Role role,
                             std::optional<Conversation> c = std::nullopt) {
  return {
      .id = id,
      .turn = LiveTurn{.start_s = start_s, .role = role, .conversation = c}};
}

// Collects what TakeDue gives, per id, in order.
struct Taken {
  std::map<uint32_t, std::vector<Frame>> frames;
  size_t Take(LiveBehaviourSession& session) {
    return session.TakeDue([&](uint32_t id, absl::Span<const Frame> f) {
      std::vector<Frame>& v = frames[id];
      v.insert(v.end(), f.begin(), f.end());
    });
  }
};

// --- The error rows ----------------------------------------------------------

struct ErrorRow {
  const char* name;
  GazeScript script;                      // Character 1's, added at 0.
  std::vector<LiveBehaviourInput> setup;  // Applied after the add.
  LiveBehaviourInput input;
  absl::StatusCode code;
  const char* field;
};

std::vector<ErrorRow> ErrorRows() {
  const GazeScript base = NaturalScript();
  GazeScript short_clip = base;
  short_clip.end_time_s = 30.0;
  GazeScript with_target = base;
  with_target.targets = {{.onset_s = 2.0, .yaw_deg = 10}};
  // One target short of a script's most.
  GazeScript crowded = base;
  for (size_t k = 0; k + 1 < kMaxScriptTargets; ++k) {
    crowded.targets.push_back(
        {.onset_s = 0.001 * static_cast<double>(k), .yaw_deg = 5.0});
  }
  Conversation bad_partner = Talk();
  bad_partner.partner_eyes = {0.0, 0.1, 0.2};
  Conversation with_turns = Talk();
  with_turns.turns = {{3.0, Role::kListening}};
  Conversation low_listening = Talk();
  low_listening.listening_face_share = 0.5;
  Conversation high_speaking = Talk();
  high_speaking.speaking_face_share = 0.9;
  Conversation low_aversion = Talk();
  low_aversion.turn_aversion_chance = 0.3;
  const LiveBehaviourInput to_1{.advance_to_s = 1.0};
  const auto one = [](LiveBehaviourEvent e, double to = 1.0) {
    return LiveBehaviourInput{.events = {std::move(e)}, .advance_to_s = to};
  };
  const auto talk_at = [&](double s) {
    return TurnEvent(1, s, Role::kListening, Talk());
  };
  const auto bad = absl::StatusCode::kInvalidArgument;
  return {
      {"neither target nor turn",
       base,
       {to_1},
       one({.id = 1}),
       bad,
       "events[0]"},
      {"both target and turn",
       base,
       {to_1},
       one({.id = 1,
            .target = GazeTarget{.onset_s = 3.0},
            .turn = LiveTurn{.start_s = 3.0,
                             .role = Role::kListening,
                             .conversation = Talk()}}),
       bad,
       "events[0]"},
      {"a turn for an unknown id",
       base,
       {to_1},
       one(TurnEvent(9, 3.0, Role::kListening, Talk())),
       bad,
       "events[0].id"},
      {"a turn before the clock",
       base,
       {to_1},
       one(talk_at(0.5)),
       bad,
       "events[0].turn.start_s"},
      {"a turn at a frame already sent",
       base,
       {to_1},
       one(talk_at(1.0)),
       bad,
       "events[0].turn.start_s"},
      {"a turn not finite",
       base,
       {to_1},
       one(talk_at(std::numeric_limits<double>::quiet_NaN())),
       bad,
       "events[0].turn.start_s"},
      {"a turn at the clip's end",
       short_clip,
       {to_1},
       one(talk_at(30.0)),
       bad,
       "events[0].turn.start_s"},
      {"a turn not after the last target",
       with_target,
       {to_1},
       one(talk_at(2.0)),
       bad,
       "events[0].turn.start_s"},
      {"a turn not after the last turn",
       base,
       {one(talk_at(3.0))},
       one(TurnEvent(1, 3.0, Role::kSpeaking)),
       bad,
       "events[0].turn.start_s"},
      {"an unspecified role",
       base,
       {to_1},
       one(TurnEvent(1, 3.0, Role::kUnspecified, Talk())),
       bad,
       "events[0].turn.role"},
      {"a role out of the enum",
       base,
       {to_1},
       one(TurnEvent(1, 3.0, static_cast<Role>(7), Talk())),
       bad,
       "events[0].turn.role"},
      {"a first turn without a conversation",
       base,
       {to_1},
       one(TurnEvent(1, 3.0, Role::kListening)),
       bad,
       "events[0].turn.conversation"},
      {"a turn after a target ended the conversation",
       base,
       {to_1},
       {.events = {talk_at(3.0),
                   {.id = 1, .target = GazeTarget{.onset_s = 5.0}},
                   TurnEvent(1, 6.0, Role::kSpeaking)},
        .advance_to_s = 1.5},
       bad,
       "events[2].turn.conversation"},
      {"a conversation with turns",
       base,
       {to_1},
       one(TurnEvent(1, 3.0, Role::kListening, with_turns)),
       bad,
       "events[0].turn.conversation.turns"},
      {"a partner too near",
       base,
       {to_1},
       one(TurnEvent(1, 3.0, Role::kListening, bad_partner)),
       bad,
       "events[0].turn.conversation.partner_eyes"},
      {"a listening share out of range",
       base,
       {to_1},
       one(TurnEvent(1, 3.0, Role::kListening, low_listening)),
       bad,
       "events[0].turn.conversation.listening_face_share"},
      {"a speaking share out of range",
       base,
       {to_1},
       one(TurnEvent(1, 3.0, Role::kListening, high_speaking)),
       bad,
       "events[0].turn.conversation.speaking_face_share"},
      {"an aversion chance out of range",
       base,
       {to_1},
       one(TurnEvent(1, 3.0, Role::kListening, low_aversion)),
       bad,
       "events[0].turn.conversation.turn_aversion_chance"},
      {"the second event refused is named so",
       base,
       {to_1},
       {.events = {talk_at(3.0), TurnEvent(1, 2.0, Role::kSpeaking)},
        .advance_to_s = 1.5},
       bad,
       "events[1].turn.start_s"},
      {"a bad target that ends a conversation",
       base,
       {one(talk_at(3.0))},
       one({.id = 1, .target = GazeTarget{.onset_s = 8.0, .yaw_deg = 120}}),
       bad,
       "events[0].target.yaw_deg"},
      {"a target in the past for a character in a conversation",
       base,
       {one(talk_at(3.0), 4.0)},
       one({.id = 1, .target = GazeTarget{.onset_s = 3.5}}, 4.0),
       bad,
       "events[0].target.onset_s"},
      {"the conversation's targets past a script's most, at the advance",
       crowded,
       {one(talk_at(11.0), 10.5)},
       {.advance_to_s = 20.0},
       bad,
       "advance_to_s"},
      {"the conversation's targets past a script's most, at a target",
       crowded,
       {one(talk_at(11.0), 10.5)},
       one({.id = 1, .target = GazeTarget{.onset_s = 19.0}}, 10.5),
       bad,
       "events[0]"},
  };
}

TEST(LiveBehaviourErrorTest, EveryRowNamesItsField) {
  for (const ErrorRow& row : ErrorRows()) {
    SCOPED_TRACE(row.name);
    LiveBehaviourSession session;
    ASSERT_TRUE(session
                    .Apply({.add = {{.id = 1, .script = row.script}},
                            .advance_to_s = 0.0})
                    .ok());
    Taken taken;
    for (const LiveBehaviourInput& in : row.setup) {
      ASSERT_TRUE(session.Apply(in).ok());
      taken.Take(session);
    }
    const absl::Status s = session.Apply(row.input);
    EXPECT_EQ(s.code(), row.code) << s;
    EXPECT_EQ(FieldOf(s), row.field) << s;
    EXPECT_NE(s.message().find(row.field), std::string::npos) << s;
  }
}

TEST(LiveBehaviourErrorTest, TheSessionsOwnRowsStayTheSame) {
  LiveBehaviourSession session;
  const absl::Status first = session.Apply({.advance_to_s = 1.0});
  EXPECT_EQ(first.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(FieldOf(first), "add");
  LiveBehaviourSession other;
  ASSERT_TRUE(
      other.Apply({.add = {{.id = 1, .script = NaturalScript()}}}).ok());
  const absl::Status past =
      other.Apply({.events = {TurnEvent(1, 3.0, Role::kListening, Talk()),
                              {.id = 1, .target = GazeTarget{.onset_s = 4.0}},
                              {.id = 2, .target = GazeTarget{.onset_s = 5.0}}},
                   .advance_to_s = 1.0});
  EXPECT_EQ(FieldOf(past), "events[2].id") << past;
  LiveBehaviourSession again;
  ASSERT_TRUE(
      again.Apply({.add = {{.id = 1, .script = NaturalScript()}}}).ok());
  const absl::Status back =
      again.Apply({.events = {TurnEvent(1, 3.0, Role::kListening, Talk())},
                   .remove = {4},
                   .advance_to_s = 1.0});
  EXPECT_EQ(FieldOf(back), "remove[0]") << back;
}

// --- Random sessions against ExpandBehaviour
// ----------------------------------

struct Sent {
  double arrival;  // Session time it may be sent from.
  LiveBehaviourEvent event;
};

struct CharacterPlan {
  uint32_t id = 0;
  double add_at = 0.0;
  LiveCharacter add;
  std::vector<Sent> events;
  // The equivalent: the request's spans and the plain targets.
  std::vector<BehaviourSpan> spans;
  std::vector<GazeTarget> plain;
};

Conversation RandomTalk(InputRandom& r) {
  Conversation c;
  const double yaw = r.Uniform(-50, 50) * kRad;
  const double pitch = r.Uniform(-25, 25) * kRad;
  const double d = r.Uniform(0.6, 4.0);
  const Vec3 m = kDefaultEyeMidpoint;
  c.partner_eyes = {m.x_m + d * std::sin(yaw) * std::cos(pitch),
                    m.y_m + d * std::sin(pitch),
                    m.z_m + d * std::cos(yaw) * std::cos(pitch)};
  if (r.Uniform(0, 1) < 0.5) c.listening_face_share = r.Uniform(0.65, 0.85);
  if (r.Uniform(0, 1) < 0.5) c.speaking_face_share = r.Uniform(0.35, 0.5);
  if (r.Uniform(0, 1) < 0.5) c.turn_aversion_chance = r.Uniform(0.6, 1.0);
  return c;
}

GazeTarget RandomTarget(InputRandom& r, double onset) {
  GazeTarget t{.onset_s = onset};
  if (r.Uniform(0, 1) < 0.5) {
    t.yaw_deg = r.Uniform(-40, 40);
    t.pitch_deg = r.Uniform(-20, 20);
  } else {
    t.position = Vec3{r.Uniform(-1, 1), r.Uniform(-0.5, 0.8), r.Uniform(1, 3)};
  }
  if (r.Uniform(0, 1) < 0.5) t.display_time_s = r.Uniform(0.5, 3);
  return t;
}

// A character's timeline, its clock: plain targets and conversations one
// after another; `min_lead` .. 10 s the notice of every turn and of every
// target that ends a conversation.
CharacterPlan RandomCharacter(InputRandom& r, uint32_t id, double length_s,
                              double min_lead) {
  CharacterPlan p;
  p.id = id;
  const double start = id == 0 ? 0.0 : r.Uniform(0, 3);
  p.add_at = id == 0 ? 0.0 : r.Uniform(0, start);
  GazeScript script;
  const double fps_choices[] = {30.0, 50.0, 60.0};
  script.fps = fps_choices[static_cast<int>(r.Uniform(0, 3))];
  const int mode = static_cast<int>(r.Uniform(0, 3));
  script.mode = mode == 0   ? SynthesisMode::kNatural
                : mode == 1 ? SynthesisMode::kPaper
                            : SynthesisMode::kGazeLocked;
  script.blinks = r.Uniform(0, 1) < 0.7;
  script.seed = static_cast<uint64_t>(r.Uniform(0, 1e9));
  if (script.mode == SynthesisMode::kNatural) {
    script.life = {.microsaccades = true,
                   .lids_follow_gaze = true,
                   .blink_eye_dip = true,
                   .corrective_saccades = true,
                   .variability = true};
  }
  // Some clips end while the session runs, a conversation with them; some
  // last the live default hour (slower to check: Clip::Make plans it all).
  const double u = r.Uniform(0, 1);
  const bool ends = u < 0.3;
  script.end_time_s = ends       ? r.Uniform(length_s * 0.5, length_s)
                      : u < 0.85 ? length_s + 20.0
                                 : 0.0;
  const double end =
      script.end_time_s == 0.0 ? kLiveEndTimeS : script.end_time_s;
  double t = r.Uniform(0.0, 1.0);
  if (r.Uniform(0, 1) < 0.5) {
    script.targets.push_back(RandomTarget(r, t));
    p.plain.push_back(script.targets.back());
  }
  p.add = {.id = id, .start_s = start, .script = script};
  double arrival = p.add_at;
  const auto send = [&](double lead, LiveBehaviourEvent e, double onset) {
    arrival = std::max(arrival, start + onset - lead);
    p.events.push_back({arrival, std::move(e)});
  };
  const double until = std::min(end - 0.2, length_s - start + 4.0);
  bool talking = false;
  BehaviourSpan span;
  Conversation talk;
  const auto finish = [&](double at) {
    span.end_s = at;
    std::get<Conversation>(span.kind).turns = talk.turns;
    p.spans.push_back(span);
    talking = false;
  };
  while (true) {
    const double u = r.Uniform(0, 1);
    if (talking && u < 0.55) {
      // The next turn.
      const double s = t + r.Uniform(0.6, 8.0);
      if (s >= until) break;
      const Role role =
          talk.turns.back().role == Role::kSpeaking && r.Uniform(0, 1) < 0.8
              ? Role::kListening
              : Role::kSpeaking;
      talk.turns.push_back({s, role});
      send(r.Uniform(min_lead, 10.0), TurnEvent(id, s, role), s);
      t = s;
    } else if (u < 0.8 || !talking) {
      // A conversation begins (ending the one running).
      const double s = t + r.Uniform(talking ? 0.6 : 1.6, 4.0);
      if (s >= until) break;
      if (talking) finish(s);
      talk = RandomTalk(r);
      const Role role =
          r.Uniform(0, 1) < 0.5 ? Role::kListening : Role::kSpeaking;
      talk.turns = {{s, role}};
      span = {.start_s = s, .kind = talk};
      Conversation sent = talk;
      sent.turns.clear();
      send(r.Uniform(min_lead, 10.0), TurnEvent(id, s, role, sent), s);
      talking = true;
      t = s;
    } else {
      // A target ends it.
      const double s = t + r.Uniform(0.3, 6.0);
      if (s >= until) break;
      finish(s);
      p.plain.push_back(RandomTarget(r, s));
      send(r.Uniform(min_lead, 10.0), {.id = id, .target = p.plain.back()}, s);
      t = s;
      // Perhaps a plain target later, sent shortly before.
      if (r.Uniform(0, 1) < 0.5) {
        const double q = t + r.Uniform(0.5, 3.0);
        if (q >= until) break;
        p.plain.push_back(RandomTarget(r, q));
        send(r.Uniform(0.0, 3.0), {.id = id, .target = p.plain.back()}, q);
        t = q;
      }
    }
  }
  if (talking) finish(end);
  return p;
}

// The script the character amounts to when every turn is known ahead.
GazeScript Equivalent(const CharacterPlan& p) {
  GazeScript script = p.add.script;
  script.targets.clear();
  if (script.end_time_s == 0.0) script.end_time_s = kLiveEndTimeS;
  std::vector<GazeTarget> targets = p.plain;
  if (!p.spans.empty()) {
    BehaviourRequest request{.script = script, .spans = p.spans};
    absl::StatusOr<GazeScript> expanded = ExpandBehaviour(request);
    EXPECT_TRUE(expanded.ok()) << expanded.status();
    if (expanded.ok()) {
      targets.insert(targets.end(), expanded->targets.begin(),
                     expanded->targets.end());
    }
  }
  std::stable_sort(targets.begin(), targets.end(),
                   [](const GazeTarget& a, const GazeTarget& b) {
                     return a.onset_s < b.onset_s;
                   });
  for (GazeTarget& t : targets) {
    if (t.display_time_s == 0.0) t.display_time_s = kLastTargetDisplayTimeS;
  }
  script.targets = std::move(targets);
  return script;
}

struct SessionRun {
  std::vector<CharacterPlan> plans;
  Taken taken;
  double clock = 0.0;
};

// Drives the characters' plans with random steps of the clock, each event
// sent in the first input whose advance reaches its arrival.
SessionRun RunSession(uint64_t seed, double length_s, double min_lead) {
  InputRandom r(seed);
  SessionRun run;
  const int n = 2 + static_cast<int>(r.Uniform(0, 4));
  for (int i = 0; i < n; ++i) {
    run.plans.push_back(
        RandomCharacter(r, static_cast<uint32_t>(i), length_s, min_lead));
  }
  LiveBehaviourSession session;
  std::vector<size_t> next(run.plans.size(), 0);
  std::vector<bool> added(run.plans.size(), false);
  while (run.clock < length_s) {
    const double u = r.Uniform(0, 1);
    const double to = std::min(
        length_s,
        run.clock + (u < 0.1 ? r.Uniform(0.5, 2.0) : r.Uniform(0.001, 0.1)));
    LiveBehaviourInput in;
    for (size_t c = 0; c < run.plans.size(); ++c) {
      if (!added[c] && run.plans[c].add_at <= to) {
        in.add.push_back(run.plans[c].add);
        added[c] = true;
      }
    }
    // Events in each character's order, the characters interleaved.
    bool any = true;
    while (any) {
      any = false;
      for (size_t c = 0; c < run.plans.size(); ++c) {
        const std::vector<Sent>& ev = run.plans[c].events;
        // Some sent a little early.
        const double early = r.Uniform(0, 1) < 0.3 ? r.Uniform(0, 0.5) : 0.0;
        if (added[c] && next[c] < ev.size() &&
            ev[next[c]].arrival <= to + early) {
          in.events.push_back(ev[next[c]++].event);
          any = true;
        }
      }
    }
    in.advance_to_s = to;
    const absl::Status s = session.Apply(in);
    EXPECT_TRUE(s.ok()) << s << " (seed " << seed << ", clock " << to << ")";
    if (!s.ok()) break;
    run.taken.Take(session);
    run.clock = to;
  }
  return run;
}

// Frame i is due once start_s + i / fps <= clock.
size_t DueCount(const LiveCharacter& c, uint32_t frame_count, double clock) {
  size_t n = 0;
  while (n < frame_count &&
         c.start_s + static_cast<double>(n) / c.script.fps <= clock) {
    ++n;
  }
  return n;
}

TEST(LiveBehaviourTest, TurnsKnownAheadGiveExpandBehavioursFramesBitForBit) {
  size_t conversations = 0;
  size_t ended_by_target = 0;
  for (uint64_t seed = 1; seed <= 12; ++seed) {
    SCOPED_TRACE(seed);
    const SessionRun run = RunSession(seed, 40.0, kTurnNoticeS);
    for (const CharacterPlan& p : run.plans) {
      SCOPED_TRACE(p.id);
      conversations += p.spans.size();
      for (const BehaviourSpan& s : p.spans) {
        for (const GazeTarget& t : p.plain)
          ended_by_target += t.onset_s == s.end_s;
      }
      const GazeScript script = Equivalent(p);
      absl::StatusOr<Clip> clip = Clip::Make(script);
      ASSERT_TRUE(clip.ok()) << clip.status();
      const auto it = run.taken.frames.find(p.id);
      const std::vector<Frame> none;
      const std::vector<Frame>& got =
          it == run.taken.frames.end() ? none : it->second;
      ASSERT_EQ(got.size(), DueCount(p.add, clip->frame_count(), run.clock));
      std::vector<Frame> expected(got.size());
      clip->Evaluate(0, absl::MakeSpan(expected));
      for (size_t i = 0; i < got.size(); ++i) {
        ASSERT_TRUE(FramesIdentical(expected[i], got[i])) << "frame " << i;
      }
    }
  }
  // The sessions hold what they are meant to test.
  EXPECT_GT(conversations, 40u);
  EXPECT_GT(ended_by_target, 5u);
}

// A turn sent 15 minutes ahead: the turn it closes is planned to its end
// for the state there, its targets kept only a little past the clock.
TEST(LiveBehaviourTest, ATurnFarAheadIsPlannedAsTheClockReachesIt) {
  CharacterPlan p;
  p.id = 1;
  p.add = {.id = 1, .script = NaturalScript()};
  p.add.script.end_time_s = 1000.0;
  Conversation talk = Talk();
  talk.turns = {{0.5, Role::kSpeaking}, {900.0, Role::kListening}};
  p.spans = {{.start_s = 0.5, .end_s = 1000.0, .kind = talk}};
  LiveBehaviourSession session;
  ASSERT_TRUE(session
                  .Apply({.add = {p.add},
                          .events = {TurnEvent(1, 0.5, Role::kSpeaking, Talk()),
                                     TurnEvent(1, 900.0, Role::kListening)}})
                  .ok());
  Taken taken;
  for (double clock = 0.1; clock <= 30.0; clock += 0.1) {
    ASSERT_TRUE(session.Apply({.advance_to_s = clock}).ok());
    taken.Take(session);
  }
  // The clip holds the targets up to the clock only.
  EXPECT_LT(session.target_count(), 80u);
  absl::StatusOr<Clip> clip = Clip::Make(Equivalent(p));
  ASSERT_TRUE(clip.ok()) << clip.status();
  const std::vector<Frame>& got = taken.frames[1];
  ASSERT_GT(got.size(), 1700u);
  for (size_t i = 0; i < got.size(); ++i) {
    ASSERT_TRUE(FramesIdentical(clip->EvaluateFrame(i), got[i])) << i;
  }
}

// A character removed mid-conversation and its id added again: the new one
// starts afresh (its first conversation span 0 again).
TEST(LiveBehaviourTest, AnIdAddedAgainStartsAfresh) {
  LiveBehaviourSession session;
  Taken first;
  ASSERT_TRUE(
      session
          .Apply({.add = {{.id = 1, .script = NaturalScript()}},
                  .events = {TurnEvent(1, 0.5, Role::kSpeaking, Talk())},
                  .advance_to_s = 2.0})
          .ok());
  first.Take(session);
  ASSERT_TRUE(session.Apply({.remove = {1}, .advance_to_s = 3.0}).ok());
  const absl::Status gone = session.Apply(
      {.events = {TurnEvent(1, 4.0, Role::kListening)}, .advance_to_s = 3.0});
  EXPECT_EQ(FieldOf(gone), "events[0].id") << gone;
  LiveBehaviourSession again;
  ASSERT_TRUE(
      again
          .Apply({.add = {{.id = 1, .script = NaturalScript()}},
                  .events = {TurnEvent(1, 0.5, Role::kSpeaking, Talk())},
                  .advance_to_s = 2.0})
          .ok());
  ASSERT_TRUE(again.Apply({.remove = {1}, .advance_to_s = 3.0}).ok());
  CharacterPlan p;
  p.add = {.id = 1, .start_s = 3.0, .script = NaturalScript()};
  Conversation talk = Talk();
  talk.turns = {{1.0, Role::kListening}, {4.0, Role::kSpeaking}};
  p.spans = {{.start_s = 1.0, .end_s = kLiveEndTimeS, .kind = talk}};
  Taken taken;
  ASSERT_TRUE(
      again
          .Apply({.add = {p.add},
                  .events = {TurnEvent(1, 1.0, Role::kListening, Talk()),
                             TurnEvent(1, 4.0, Role::kSpeaking)},
                  .advance_to_s = 3.0})
          .ok());
  for (double clock = 3.25; clock <= 12.0; clock += 0.25) {
    ASSERT_TRUE(again.Apply({.advance_to_s = clock}).ok());
    taken.Take(again);
  }
  absl::StatusOr<Clip> clip = Clip::Make(Equivalent(p));
  ASSERT_TRUE(clip.ok()) << clip.status();
  const std::vector<Frame>& got = taken.frames[1];
  ASSERT_EQ(got.size(), 9u * 60u + 1u);
  for (size_t i = 0; i < got.size(); ++i) {
    ASSERT_TRUE(FramesIdentical(clip->EvaluateFrame(i), got[i])) << i;
  }
}

TEST(LiveBehaviourTest, LateTurnsAreTakenAndTheFramesDependOnlyOnTheInputs) {
  for (uint64_t seed = 100; seed < 106; ++seed) {
    SCOPED_TRACE(seed);
    const SessionRun a = RunSession(seed, 30.0, 0.0);
    const SessionRun b = RunSession(seed, 30.0, 0.0);
    ASSERT_EQ(a.taken.frames.size(), b.taken.frames.size());
    for (const CharacterPlan& p : a.plans) {
      const std::vector<Frame>& fa = a.taken.frames.at(p.id);
      const std::vector<Frame>& fb = b.taken.frames.at(p.id);
      const uint32_t n =
          static_cast<uint32_t>(std::ceil((p.add.script.end_time_s == 0
                                               ? kLiveEndTimeS
                                               : p.add.script.end_time_s) *
                                              p.add.script.fps -
                                          1e-9)) +
          1;
      ASSERT_EQ(fa.size(), DueCount(p.add, n, a.clock));
      ASSERT_EQ(fa.size(), fb.size());
      for (size_t i = 0; i < fa.size(); ++i) {
        ASSERT_EQ(fa[i].index, i);
        ASSERT_TRUE(FramesIdentical(fa[i], fb[i])) << "frame " << i;
      }
    }
  }
}

// The long dialogue of the statistics suite with every turn sent late
// (0.2-1.5 s ahead), measured on the live frames.
TEST(LiveBehaviourTest, LateTurnsKeepSection71) {
  const Dialogue d = LongDialogue(2026);
  InputRandom r(99);
  LiveBehaviourSession session;
  GazeScript script = d.request.script;
  script.end_time_s = d.end_s;
  Conversation c = Talk();
  c.partner_eyes = kPartner;
  ASSERT_TRUE(session
                  .Apply({.add = {{.id = 1, .script = script}},
                          .events = {TurnEvent(1, 0.0, d.turns[0].role, c)}})
                  .ok());
  std::vector<double> arrival(d.turns.size());
  for (size_t j = 1; j < d.turns.size(); ++j) {
    arrival[j] = d.turns[j].start_s - r.Uniform(0.2, kTurnNoticeS);
  }
  Taken taken;
  size_t j = 1;
  double clock = 0.0;
  // Past the clip's end: its last frame's time is end_s or just after.
  while (clock < d.end_s + 0.1) {
    clock += 0.05;
    LiveBehaviourInput in{.advance_to_s = clock};
    while (j < d.turns.size() && arrival[j] <= clock) {
      in.events.push_back(TurnEvent(1, d.turns[j].start_s, d.turns[j].role));
      ++j;
    }
    const absl::Status s = session.Apply(in);
    ASSERT_TRUE(s.ok()) << s;
    taken.Take(session);
  }
  const std::vector<Frame>& frames = taken.frames[1];
  ASSERT_EQ(frames.size(),
            static_cast<size_t>(std::ceil(d.end_s * kFps - 1e-9)) + 1);
  const Vec3 m = kDefaultEyeMidpoint;
  std::vector<Sample> track(frames.size());
  for (size_t i = 0; i < frames.size(); ++i) {
    const Frame& f = frames[i];
    track[i] = {f.time_s, DirOf(f.gaze_yaw_deg, f.gaze_pitch_deg),
                MidpointAt(m, f.head_yaw_deg, f.head_pitch_deg)};
  }
  const ConversationStats st = MeasureConversation(d, track);
  EXPECT_GE(st.face_share[0], 0.60);
  EXPECT_LE(st.face_share[0], 0.90);
  EXPECT_GE(st.face_share[1], 0.30);
  EXPECT_LE(st.face_share[1], 0.55);
  ASSERT_GT(st.long_speaking_turns, 50u);
  EXPECT_GE(st.begin_with_aversion, 0.6 * st.long_speaking_turns);
  EXPECT_GE(st.end_on_face, 0.6 * st.long_speaking_turns);
  ASSERT_GT(st.aversion_s.size(), 100u);
  // A turn learnt less than a second ahead may cut an aversion short, or
  // join it to the next turn's first one: nearly all stay in 0.5-4 s.
  size_t outside = 0;
  for (double s : st.aversion_s) outside += s < 0.5 || s > 4.0;
  EXPECT_LE(outside, st.aversion_s.size() / 50);
  EXPECT_GE(Median(st.aversion_s), 0.7);
  EXPECT_LE(Median(st.aversion_s), 3.0);
  for (double a : st.aversion_deg) {
    EXPECT_GE(a, 8.0);
    EXPECT_LE(a, 25.0);
  }
  EXPECT_EQ(st.upward_aversions, 0u);
  ASSERT_GT(st.long_face_episodes, 50u);
  EXPECT_GE(st.scanned_episodes, 0.8 * st.long_face_episodes);
  std::printf("[ live, late turns ] aversions outside 0.5-4 s: %zu\n", outside);
  std::printf(
      "[ live, late turns ] face share listening %.3f speaking %.3f; "
      "speaking turns > 2 s: %zu, begin averted %.3f, end on face %.3f; "
      "aversions %zu, median %.2f s; face episodes > 2 s %zu, scanned %.3f\n",
      st.face_share[0], st.face_share[1], st.long_speaking_turns,
      double(st.begin_with_aversion) / st.long_speaking_turns,
      double(st.end_on_face) / st.long_speaking_turns, st.aversion_s.size(),
      Median(st.aversion_s), st.long_face_episodes,
      double(st.scanned_episodes) / st.long_face_episodes);
}

}  // namespace
}  // namespace headeye::behaviour_test
