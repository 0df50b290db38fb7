// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// The behaviour request's invalid-input matrix: every refusal's code, the
// field path it names (message and payload) and the range it states; then
// that a valid request expands to a script the model accepts.

#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "headeye/behaviour/behaviour.h"
#include "headeye/model/clip.h"
#include "headeye/model/request.h"
#include "headeye/model/script.h"

namespace headeye {
namespace {

using ::testing::HasSubstr;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

Conversation Talk() {
  Conversation c;
  c.partner_eyes = {0.2, 0.1, 1.5};
  c.turns = {{0.0, Role::kListening}, {5.0, Role::kSpeaking}};
  return c;
}

Idle Watch() {
  Idle idle;
  idle.points = {{{1.0, 0.2, 3.0}, 2.0}, {{-1.0, 0.0, 2.0}, 1.0}};
  return idle;
}

BehaviourRequest Valid() {
  BehaviourRequest r;
  r.script.fps = 60;
  r.script.mode = SynthesisMode::kNatural;
  r.script.end_time_s = 30;
  r.script.seed = 7;
  BehaviourSpan talk;
  talk.start_s = 0;
  talk.end_s = 20;
  talk.kind = Talk();
  BehaviourSpan idle;
  idle.start_s = 20;
  idle.end_s = 30;
  idle.kind = Watch();
  r.spans = {talk, idle};
  return r;
}

Conversation& TalkOf(BehaviourRequest& r) {
  return std::get<Conversation>(r.spans[0].kind);
}
Idle& IdleOf(BehaviourRequest& r) { return std::get<Idle>(r.spans[1].kind); }

struct Case {
  const char* name;
  std::function<void(BehaviourRequest&)> edit;
  const char* field;  // The path named, message and payload.
  const char* range;  // Part of the message that states the allowed values.
};

const Case kCases[] = {
    {"targets given",
     [](BehaviourRequest& r) { r.script.targets = {GazeTarget{}}; },
     "script.targets", "must be empty"},
    {"end_time_s zero", [](BehaviourRequest& r) { r.script.end_time_s = 0; },
     "script.end_time_s", "(0, 3600] seconds"},
    {"end_time_s negative",
     [](BehaviourRequest& r) { r.script.end_time_s = -1; }, "script.end_time_s",
     "(0, 3600] seconds"},
    {"end_time_s NaN", [](BehaviourRequest& r) { r.script.end_time_s = kNaN; },
     "script.end_time_s", "(0, 3600] seconds"},
    {"end_time_s over an hour",
     [](BehaviourRequest& r) { r.script.end_time_s = 3600.5; },
     "script.end_time_s", "(0, 3600] seconds"},
    {"no spans", [](BehaviourRequest& r) { r.spans.clear(); }, "spans",
     "1 to 1000 spans"},
    {"too many spans",
     [](BehaviourRequest& r) {
       r.script.end_time_s = 1001;
       r.spans.clear();
       for (int i = 0; i < 1001; ++i) {
         BehaviourSpan s;
         s.start_s = i;
         s.end_s = i + 1;
         s.kind = Idle{};
         r.spans.push_back(s);
       }
     },
     "spans", "1 to 1000 spans"},
    {"span start negative",
     [](BehaviourRequest& r) { r.spans[0].start_s = -1; }, "spans[0].start_s",
     "[0, 30) seconds"},
    {"span start NaN", [](BehaviourRequest& r) { r.spans[0].start_s = kNaN; },
     "spans[0].start_s", "[0, 30) seconds"},
    {"spans overlapping", [](BehaviourRequest& r) { r.spans[1].start_s = 19; },
     "spans[1].start_s", "[20, 30) seconds"},
    {"spans unsorted",
     [](BehaviourRequest& r) { std::swap(r.spans[0], r.spans[1]); },
     "spans[1].start_s", "[30, 30) seconds"},
    {"span end before start",
     [](BehaviourRequest& r) { r.spans[1].end_s = 20; }, "spans[1].end_s",
     "(20, 30] seconds"},
    {"span end past the clip",
     [](BehaviourRequest& r) { r.spans[1].end_s = 31; }, "spans[1].end_s",
     "(20, 30] seconds"},
    {"span end infinite", [](BehaviourRequest& r) { r.spans[1].end_s = kInf; },
     "spans[1].end_s", "(20, 30] seconds"},
    {"span without a kind",
     [](BehaviourRequest& r) { r.spans[1].kind = std::monostate{}; },
     "spans[1].kind", "idle or conversation"},
    {"partner NaN",
     [](BehaviourRequest& r) { TalkOf(r).partner_eyes.x_m = kNaN; },
     "spans[0].conversation.partner_eyes", "0.3 to 20 m"},
    {"partner too near",
     [](BehaviourRequest& r) {
       TalkOf(r).partner_eyes = {0.0, 0.1, 0.3};
     },
     "spans[0].conversation.partner_eyes", "0.3 to 20 m"},
    {"partner too far",
     [](BehaviourRequest& r) {
       TalkOf(r).partner_eyes = {0.0, 0.1, 25};
     },
     "spans[0].conversation.partner_eyes", "0.3 to 20 m"},
    {"partner too far aside",
     [](BehaviourRequest& r) {
       TalkOf(r).partner_eyes = {2.0, 0.1, 0.5};
     },
     "spans[0].conversation.partner_eyes", "[-60, 60] degrees of yaw"},
    {"partner too high",
     [](BehaviourRequest& r) {
       TalkOf(r).partner_eyes = {0.0, 1.5, 1.0};
     },
     "spans[0].conversation.partner_eyes", "[-40, 40] of pitch"},
    {"no turns", [](BehaviourRequest& r) { TalkOf(r).turns.clear(); },
     "spans[0].conversation.turns", "1 to 10000 turns"},
    {"too many turns",
     [](BehaviourRequest& r) {
       r.script.end_time_s = 3600;
       r.spans.resize(1);
       r.spans[0].end_s = 3600;
       auto& turns = TalkOf(r).turns;
       turns.clear();
       for (int i = 0; i < 10001; ++i) {
         turns.push_back({i * 0.3, Role::kListening});
       }
     },
     "spans[0].conversation.turns", "1 to 10000 turns"},
    {"first turn after the span's start",
     [](BehaviourRequest& r) { TalkOf(r).turns[0].start_s = 0.5; },
     "spans[0].conversation.turns[0].start_s", "equal the span's start_s (0"},
    {"turns not increasing",
     [](BehaviourRequest& r) { TalkOf(r).turns[1].start_s = 0; },
     "spans[0].conversation.turns[1].start_s", "(0, 20) seconds"},
    {"turn at the span's end",
     [](BehaviourRequest& r) { TalkOf(r).turns[1].start_s = 20; },
     "spans[0].conversation.turns[1].start_s", "(0, 20) seconds"},
    {"turn NaN", [](BehaviourRequest& r) { TalkOf(r).turns[1].start_s = kNaN; },
     "spans[0].conversation.turns[1].start_s", "(0, 20) seconds"},
    {"role unspecified",
     [](BehaviourRequest& r) { TalkOf(r).turns[1].role = Role::kUnspecified; },
     "spans[0].conversation.turns[1].role", "LISTENING or SPEAKING; got 0"},
    {"role unknown",
     [](BehaviourRequest& r) {
       TalkOf(r).turns[0].role = static_cast<Role>(9);
     },
     "spans[0].conversation.turns[0].role", "LISTENING or SPEAKING; got 9"},
    {"listening share low",
     [](BehaviourRequest& r) { TalkOf(r).listening_face_share = 0.5; },
     "spans[0].conversation.listening_face_share", "[0.65, 0.85]"},
    {"speaking share high",
     [](BehaviourRequest& r) { TalkOf(r).speaking_face_share = 0.6; },
     "spans[0].conversation.speaking_face_share", "[0.35, 0.5]"},
    {"aversion chance NaN",
     [](BehaviourRequest& r) { TalkOf(r).turn_aversion_chance = kNaN; },
     "spans[0].conversation.turn_aversion_chance", "[0.6, 1]"},
    {"aversion chance over 1",
     [](BehaviourRequest& r) { TalkOf(r).turn_aversion_chance = 1.5; },
     "spans[0].conversation.turn_aversion_chance", "[0.6, 1]"},
    {"too many points",
     [](BehaviourRequest& r) {
       IdleOf(r).points.assign(101, {{0.0, 0.1, 2.0}, 1.0});
     },
     "spans[1].idle.points", "0 to 100 points"},
    {"point too near",
     [](BehaviourRequest& r) {
       IdleOf(r).points[1].position = {0, 0.1, 0.2};
     },
     "spans[1].idle.points[1].position", "at least 0.15 m"},
    {"point behind",
     [](BehaviourRequest& r) {
       IdleOf(r).points[0].position = {0, 0.1, -2};
     },
     "spans[1].idle.points[0].position", "[-90, 90] degrees of yaw"},
    {"point infinite",
     [](BehaviourRequest& r) { IdleOf(r).points[0].position.y_m = kInf; },
     "spans[1].idle.points[0].position", "at least 0.15 m"},
    {"salience zero",
     [](BehaviourRequest& r) { IdleOf(r).points[1].salience = 0; },
     "spans[1].idle.points[1].salience", "> 0"},
    {"salience negative",
     [](BehaviourRequest& r) { IdleOf(r).points[0].salience = -1; },
     "spans[1].idle.points[0].salience", "> 0"},
    {"salience infinite",
     [](BehaviourRequest& r) { IdleOf(r).points[0].salience = kInf; },
     "spans[1].idle.points[0].salience", "> 0"},
    {"fixation median short",
     [](BehaviourRequest& r) { IdleOf(r).fixation_median_s = 0.5; },
     "spans[1].idle.fixation_median_s", "[1, 3] seconds"},
};

TEST(BehaviourValidationTest, EveryRowNamesItsFieldAndRange) {
  ASSERT_TRUE(ValidateBehaviourRequest(Valid()).ok());
  for (const Case& c : kCases) {
    SCOPED_TRACE(c.name);
    BehaviourRequest r = Valid();
    c.edit(r);
    for (const absl::Status& s :
         {ValidateBehaviourRequest(r), ExpandBehaviour(r).status()}) {
      EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument) << s;
      EXPECT_EQ(InvalidField(s), c.field) << s;
      EXPECT_THAT(std::string(s.message()), HasSubstr(c.field));
      EXPECT_THAT(std::string(s.message()), HasSubstr(c.range));
    }
  }
}

TEST(BehaviourValidationTest, ScriptFieldsTheModelRefusesAreNamedUnderScript) {
  BehaviourRequest r = Valid();
  r.script.fps = 0;
  absl::Status s = ExpandBehaviour(r).status();
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(InvalidField(s), "script.fps") << s;
  EXPECT_THAT(std::string(s.message()), HasSubstr("script.fps"));
  EXPECT_THAT(std::string(s.message()), HasSubstr("(0, 1000] Hz"));

  r = Valid();
  r.script.start.head_yaw_deg = 100;
  s = ExpandBehaviour(r).status();
  EXPECT_EQ(InvalidField(s), "script.start.head_yaw_deg") << s;
}

TEST(BehaviourValidationTest, ABehaviourNeedingTooManyTargetsIsRefused) {
  // 10000 turns of 0.35 s: at least a target a turn, and more.
  BehaviourRequest r = Valid();
  r.script.end_time_s = 3600;
  r.spans.resize(1);
  r.spans[0].end_s = 3600;
  auto& turns = TalkOf(r).turns;
  turns.clear();
  for (int i = 0; i < 10000; ++i) {
    turns.push_back({i * 0.35, i % 2 ? Role::kSpeaking : Role::kListening});
  }
  ASSERT_TRUE(ValidateBehaviourRequest(r).ok());
  const absl::Status s = ExpandBehaviour(r).status();
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(InvalidField(s), "script.end_time_s") << s;
  EXPECT_THAT(std::string(s.message()), HasSubstr("more than a script holds"));
}

TEST(BehaviourValidationTest, EdgesOfTheRangesAreAccepted) {
  BehaviourRequest r = Valid();
  r.script.end_time_s = 3600;
  r.spans[1].end_s = 3600;  // To the clip's end.
  TalkOf(r).listening_face_share = 0.85;
  TalkOf(r).speaking_face_share = 0.35;
  TalkOf(r).turn_aversion_chance = 1.0;
  IdleOf(r).fixation_median_s = 3.0;
  IdleOf(r).points.clear();  // Looking about.
  EXPECT_TRUE(ValidateBehaviourRequest(r).ok());
  // Spans may touch and leave gaps.
  r = Valid();
  r.spans[1].start_s = 25;
  EXPECT_TRUE(ValidateBehaviourRequest(r).ok());
}

TEST(BehaviourValidationTest, AValidRequestExpandsToAScriptTheModelPlays) {
  const BehaviourRequest r = Valid();
  absl::StatusOr<GazeScript> script = ExpandBehaviour(r);
  ASSERT_TRUE(script.ok()) << script.status();
  EXPECT_GT(script->targets.size(), 5u);
  EXPECT_EQ(script->end_time_s, 30);
  EXPECT_EQ(script->seed, 7u);
  for (size_t k = 0; k < script->targets.size(); ++k) {
    const GazeTarget& t = script->targets[k];
    EXPECT_GE(t.onset_s, 0.0);
    EXPECT_LT(t.onset_s, 30.0);
    EXPECT_GT(t.display_time_s, 0.0);
    if (k > 0) {
      EXPECT_GT(t.onset_s, script->targets[k - 1].onset_s);
    }
  }
  absl::StatusOr<Clip> clip = Clip::Make(*script);
  ASSERT_TRUE(clip.ok()) << clip.status();
  EXPECT_EQ(clip->frame_count(), 30u * 60u + 1u);
}

}  // namespace
}  // namespace headeye
