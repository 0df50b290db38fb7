// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// LiveSession (live.h, behaviour-spec section 6): the error rows first,
// each after frames were taken, which must stay the script's; then random
// sessions (characters with their own start, fps, mode and blinks, NATURAL
// ones with every life switch, targets at infinity, points and paths,
// added and removed mid-way, an id used again, targets split at random over
// the inputs) whose every character's frames must be, bit for bit, the frames
// of Clip::Make on the script it amounts to, each frame taken exactly when
// the clock reached it, never ahead; and ten thousand characters at once.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "gtest/gtest.h"
#include "headeye/model/clip.h"
#include "headeye/model/frame.h"
#include "headeye/model/live.h"
#include "headeye/model/request.h"
#include "headeye/model/script.h"
#include "tests/model/script_test_util.h"
#include "tests/support/same_bits.h"

namespace headeye {
namespace {

using ::headeye::testing::FramesIdentical;
using ::headeye::testing::TestRandom;

std::string FieldOf(const absl::Status& s) {
  const auto field = s.GetPayload(kFieldPayloadUrl);
  return field ? std::string(*field) : "";
}

GazeScript Script(SynthesisMode mode, bool blinks, double fps) {
  GazeScript s;
  s.fps = fps;
  s.mode = mode;
  s.blinks = blinks;
  s.seed = 42;
  return s;
}

// The script a character amounts to: its script, display times of 0 as
// 2 s, end_time_s 0 as 3600, its events' targets appended.
GazeScript AmountsTo(GazeScript script, const std::vector<GazeTarget>& events) {
  for (const GazeTarget& t : events) script.targets.push_back(t);
  for (GazeTarget& t : script.targets) {
    if (t.display_time_s == 0.0) t.display_time_s = 2.0;
  }
  if (script.end_time_s == 0.0) script.end_time_s = 3600.0;
  return script;
}

// Collects what TakeDue gives, per id, in order.
struct Taken {
  std::map<uint32_t, std::vector<Frame>> frames;
  size_t Take(LiveSession& session) {
    return session.TakeDue([&](uint32_t id, absl::Span<const Frame> f) {
      std::vector<Frame>& v = frames[id];
      v.insert(v.end(), f.begin(), f.end());
    });
  }
};

void ExpectScriptFrames(const GazeScript& script,
                        const std::vector<Frame>& got) {
  absl::StatusOr<Clip> clip = Clip::Make(script);
  ASSERT_TRUE(clip.ok()) << clip.status();
  ASSERT_LE(got.size(), clip->frame_count());
  std::vector<Frame> expected(got.size());
  clip->Evaluate(0, absl::MakeSpan(expected));
  for (size_t i = 0; i < got.size(); ++i) {
    ASSERT_TRUE(FramesIdentical(expected[i], got[i]));
  }
}

// --- The error rows ----------------------------------------------------------

struct ErrorRow {
  const char* name;
  LiveInput input;  // Applied after the set-up inputs.
  absl::StatusCode code;
  const char* field;
};

TEST(LiveSessionErrorTest, FirstInputWithoutAdd) {
  LiveSession session;
  LiveInput in;
  in.advance_to_s = 1.0;
  const absl::Status s = session.Apply(in);
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(FieldOf(s), "add");
}

TEST(LiveSessionErrorTest, EachRowNamesItsFieldAndTheFramesTakenStayValid) {
  const GazeScript base = Script(SynthesisMode::kNatural, true, 60.0);
  const GazeTarget first = {0.5, 20.0, 5.0, 0.0};
  LiveEvent event{.id = 1, .target = {2.0, -10.0, 0.0, 0.0}};
  LiveEvent past{.id = 1, .target = {0.9, -10.0, 0.0, 0.0}};
  LiveEvent unknown{.id = 9, .target = {2.0, -10.0, 0.0, 0.0}};
  LiveEvent bad_yaw{.id = 1, .target = {2.0, 95.0, 0.0, 0.0}};
  LiveEvent not_after{.id = 1, .target = {0.5, 10.0, 0.0, 0.0}};
  LiveCharacter dup{.id = 1, .start_s = 1.0, .script = base};
  LiveCharacter early{.id = 2, .start_s = 0.5, .script = base};
  GazeScript bad_fps = base;
  bad_fps.fps = 2000.0;
  LiveCharacter bad_script{.id = 3, .start_s = 1.0, .script = bad_fps};
  const std::vector<ErrorRow> rows = {
      {"event in the past",
       {.events = {event, past}, .advance_to_s = 1.0},
       absl::StatusCode::kInvalidArgument,
       "events[1].target.onset_s"},
      {"event before the last target",
       {.events = {not_after}, .advance_to_s = 1.0},
       absl::StatusCode::kInvalidArgument,
       "events[0].target.onset_s"},
      {"unknown id",
       {.events = {unknown}, .advance_to_s = 1.0},
       absl::StatusCode::kInvalidArgument,
       "events[0].id"},
      {"bad target",
       {.events = {bad_yaw}, .advance_to_s = 1.0},
       absl::StatusCode::kInvalidArgument,
       "events[0].target.yaw_deg"},
      {"duplicate id",
       {.add = {dup}, .advance_to_s = 1.0},
       absl::StatusCode::kInvalidArgument,
       "add[0].id"},
      {"start before the clock",
       {.add = {early}, .advance_to_s = 1.0},
       absl::StatusCode::kInvalidArgument,
       "add[0].start_s"},
      {"bad script",
       {.add = {bad_script}, .advance_to_s = 1.0},
       absl::StatusCode::kInvalidArgument,
       "add[0].script.fps"},
      {"unknown removal",
       {.remove = {1, 5}, .advance_to_s = 1.0},
       absl::StatusCode::kInvalidArgument,
       "remove[1]"},
      {"clock going back",
       {.advance_to_s = 0.99},
       absl::StatusCode::kInvalidArgument,
       "advance_to_s"},
      {"clock not a number",
       {.advance_to_s = std::nan("")},
       absl::StatusCode::kInvalidArgument,
       "advance_to_s"},
      {"clock past an hour",
       {.advance_to_s = 3600.5},
       absl::StatusCode::kResourceExhausted,
       "advance_to_s"},
      {"too many frames at once",
       {.advance_to_s = 3000.0},
       absl::StatusCode::kResourceExhausted,
       "advance_to_s"},
  };
  for (const ErrorRow& row : rows) {
    SCOPED_TRACE(row.name);
    LiveSession session;
    Taken taken;
    GazeScript script = base;
    script.targets = {first};
    ASSERT_TRUE(
        session
            .Apply({.add = {{.id = 1, .start_s = 0.0, .script = script}},
                    .advance_to_s = 1.0})
            .ok());
    EXPECT_EQ(taken.Take(session), 61u);  // Frames 0..60: up to 1.0 s.
    const absl::Status s = session.Apply(row.input);
    EXPECT_EQ(s.code(), row.code) << s;
    EXPECT_EQ(FieldOf(s), row.field) << s;
    // What was taken is the script's.
    ExpectScriptFrames(AmountsTo(script, {}), taken.frames[1]);
  }
}

TEST(LiveSessionErrorTest, MoreThanTenThousandCharacters) {
  LiveSession session;
  LiveInput in;
  for (uint32_t id = 0; id <= kMaxLiveCharacters; ++id) {
    in.add.push_back(
        {.id = id,
         .start_s = 0.0,
         .script = Script(SynthesisMode::kGazeLocked, false, 30.0)});
  }
  const absl::Status s = session.Apply(in);
  EXPECT_EQ(s.code(), absl::StatusCode::kResourceExhausted);
  EXPECT_EQ(FieldOf(s), "add");
}

// An event exactly at the clock is in time unless the frame at its onset
// was taken.
TEST(LiveSessionErrorTest, EventAtTheClockAfterItsFrameWasTaken) {
  LiveSession session;
  Taken taken;
  ASSERT_TRUE(session
                  .Apply({.add = {{.id = 1,
                                   .start_s = 0.0,
                                   .script = Script(SynthesisMode::kPaper,
                                                    false, 10.0)}},
                          .advance_to_s = 1.0})
                  .ok());
  taken.Take(session);  // Frames 0..10; frame 10 at 1.0 s.
  absl::Status s =
      session.Apply({.events = {{.id = 1, .target = {1.0, 10.0, 0.0, 0.0}}},
                     .advance_to_s = 1.0});
  EXPECT_EQ(FieldOf(s), "events[0].target.onset_s") << s;
  LiveSession other;
  ASSERT_TRUE(other
                  .Apply({.add = {{.id = 1,
                                   .start_s = 0.0,
                                   .script = Script(SynthesisMode::kPaper,
                                                    false, 10.0)}},
                          .advance_to_s = 0.95})
                  .ok());
  other.TakeDue([](uint32_t, absl::Span<const Frame>) {});
  s = other.Apply({.events = {{.id = 1, .target = {0.95, 10.0, 0.0, 0.0}}},
                   .advance_to_s = 0.95});
  EXPECT_TRUE(s.ok()) << s;  // No frame at 0.95 s at 10 fps.
}

// --- Random sessions ---------------------------------------------------------

struct Planned {
  uint32_t id;
  double add_at_s;  // Clock at which the add is sent.
  double start_s;
  GazeScript script;               // With 0-2 targets of its own.
  std::vector<GazeTarget> events;  // Onsets on the character's clock.
  double remove_at_s;              // +inf: never.
};

void RunRandomSession(uint64_t seed) {
  TestRandom r(seed);
  const SynthesisMode modes[] = {SynthesisMode::kNatural, SynthesisMode::kPaper,
                                 SynthesisMode::kGazeLocked};
  const double fpss[] = {30.0, 60.0, 24.0, 90.0};
  std::vector<Planned> planned;
  const int count = 6 + static_cast<int>(r.Uniform(0, 6));
  for (int c = 0; c < count; ++c) {
    Planned p;
    // Ids 0..3 are used again by later characters once removed.
    p.id = static_cast<uint32_t>(c % 4 + (c >= 8 ? 0 : 4 * (c / 4)));
    p.add_at_s = r.Uniform(0, 3);
    p.start_s = p.add_at_s + (r.Uniform(0, 1) < 0.5 ? 0.0 : r.Uniform(0, 1));
    p.script =
        Script(modes[static_cast<int>(r.Uniform(0, 3))], r.Uniform(0, 1) < 0.7,
               fpss[static_cast<int>(r.Uniform(0, 4))]);
    p.script.seed = seed * 100 + c;
    p.script.start.head_yaw_deg = r.Uniform(-30, 30);
    const bool natural = p.script.mode == SynthesisMode::kNatural;
    // NATURAL with every life switch and its own blink rate, half the time.
    if (natural && r.Uniform(0, 1) < 0.5) {
      p.script.life = {.microsaccades = true,
                       .lids_follow_gaze = true,
                       .blink_eye_dip = true,
                       .corrective_saccades = true,
                       .variability = true};
      p.script.blink_rate_per_min = r.Uniform(5, 40);
    }
    double onset = r.Uniform(0, 0.5);
    const int own = static_cast<int>(r.Uniform(0, 3));
    const int events = 3 + static_cast<int>(r.Uniform(0, 12));
    for (int k = 0; k < own + events; ++k) {
      GazeTarget t{onset, r.Uniform(-80, 80),
                   r.Uniform(0, 1) < 0.5 ? 0.0 : r.Uniform(-40, 40),
                   r.Uniform(0, 1) < 0.5 ? 0.0 : r.Uniform(0.5, 2.0)};
      // Some targets are points in space, and in NATURAL some walk.
      const double kind = r.Uniform(0, 1);
      if (kind < 0.25) {
        const double yaw = t.yaw_deg * 0.01;
        const double distance = r.Uniform(0.3, 4.0);
        t.position = Vec3{distance * std::sin(yaw), r.Uniform(-0.3, 0.5),
                          0.09 + distance * std::cos(yaw)};
        t.yaw_deg = t.pitch_deg = 0.0;
      } else if (natural && kind < 0.35) {
        const double depth = r.Uniform(1.0, 3.0);
        t.path = {{.time_s = 0.0, .position = Vec3{-depth, 0.1, depth}},
                  {.time_s = r.Uniform(0.5, 2.0),
                   .position = Vec3{depth, 0.1, depth}}};
        t.yaw_deg = t.pitch_deg = 0.0;
      }
      (k < own ? p.script.targets : p.events).push_back(t);
      onset += r.Uniform(0.02, 1.5);
    }
    p.remove_at_s =
        r.Uniform(0, 1) < 0.3 ? p.start_s + r.Uniform(0.5, 6.0) : INFINITY;
    planned.push_back(p);
  }
  // One id is present once at a time: a later character with the same id
  // is added after the earlier one is removed, else gets its own id.
  std::map<uint32_t, double> free_at;
  for (size_t c = 0; c < planned.size(); ++c) {
    Planned& p = planned[c];
    auto it = free_at.find(p.id);
    if (it != free_at.end() && !(it->second < p.add_at_s)) {
      p.id = 100 + static_cast<uint32_t>(c);
    }
    free_at[p.id] = p.remove_at_s;
  }

  LiveSession session;
  double clock = 0.0;
  std::vector<size_t> next_event(planned.size(), 0);
  std::vector<int> state(planned.size(), 0);    // 0 not yet, 1 in, 2 out.
  std::map<size_t, std::vector<Frame>> frames;  // By planned index.
  std::map<uint32_t, size_t> present;           // id -> planned index.
  bool first = true;
  while (clock < 12.0) {
    const double to = clock + r.Uniform(0, 0.25);
    LiveInput in;
    in.advance_to_s = to;
    for (size_t c = 0; c < planned.size(); ++c) {
      Planned& p = planned[c];
      if (state[c] == 0 && (p.add_at_s <= clock || first)) {
        if (!(p.start_s >= clock)) p.start_s = clock;
        in.add.push_back(
            {.id = p.id, .start_s = p.start_s, .script = p.script});
        state[c] = 1;
        present[p.id] = c;
        first = false;
      }
      if (state[c] != 1) continue;
      // Events go out at random, each before the clock reaches its onset.
      while (next_event[c] < p.events.size()) {
        const double at = p.start_s + p.events[next_event[c]].onset_s;
        if (at > to + 0.3 && r.Uniform(0, 1) < 0.7) break;
        if (!(at >= clock)) break;  // Too late: not sent (never happens).
        in.events.push_back({.id = p.id, .target = p.events[next_event[c]]});
        ++next_event[c];
      }
      if (p.remove_at_s <= clock) {
        in.remove.push_back(p.id);
        state[c] = 2;
        present.erase(p.id);
      }
    }
    if (first) break;
    ASSERT_TRUE(session.Apply(in).ok()) << session.Apply(in);
    clock = to;
    session.TakeDue([&](uint32_t id, absl::Span<const Frame> f) {
      const size_t c = present.at(id);
      std::vector<Frame>& v = frames[c];
      // Never ahead of the clock, and every due frame at once.
      for (const Frame& frame : f) {
        ASSERT_LE(planned[c].start_s + frame.time_s, clock);
      }
      v.insert(v.end(), f.begin(), f.end());
    });
    // Everything due has been taken: the next frame of each is ahead.
    for (const auto& [id, c] : present) {
      const size_t n = frames[c].size();
      const double fps = planned[c].script.fps;
      EXPECT_GT(planned[c].start_s + static_cast<double>(n) / fps, clock);
    }
    EXPECT_EQ(session.frames_due(), 0u);
  }
  int compared = 0;
  for (size_t c = 0; c < planned.size(); ++c) {
    if (state[c] == 0) continue;
    const Planned& p = planned[c];
    std::vector<GazeTarget> sent(p.events.begin(),
                                 p.events.begin() + next_event[c]);
    if (p.script.targets.empty() && sent.empty()) continue;
    ExpectScriptFrames(AmountsTo(p.script, sent), frames[c]);
    if (::testing::Test::HasFatalFailure()) return;
    compared += !frames[c].empty();
  }
  EXPECT_GT(compared, 3);
}

TEST(LiveSessionTest, RandomSessionsGiveEachScriptsFramesBitForBit) {
  for (uint64_t seed = 1; seed <= 40; ++seed) {
    SCOPED_TRACE(seed);
    RunRandomSession(seed);
    if (HasFatalFailure()) return;
  }
}

// The same inputs split differently: the same frames.
TEST(LiveSessionTest, SplittingTheInputChangesNothing) {
  GazeScript script = Script(SynthesisMode::kNatural, true, 60.0);
  std::vector<GazeTarget> events;
  for (int k = 0; k < 20; ++k) {
    events.push_back(
        {0.3 + 0.45 * k, (k % 2 ? 30.0 : -25.0) + k, 3.0 * k, 0.0});
  }
  std::vector<Frame> reference;
  for (int split : {1, 2, 5, 20}) {
    LiveSession session;
    Taken taken;
    LiveInput in{.add = {{.id = 7, .start_s = 0.25, .script = script}}};
    for (int k = 0; k < 20; ++k) {
      in.events.push_back({.id = 7, .target = events[k]});
      if ((k + 1) % split == 0) {
        ASSERT_TRUE(session.Apply(in).ok());
        taken.Take(session);
        in = LiveInput{.advance_to_s = 0.25 + events[k].onset_s - 0.01};
      }
    }
    ASSERT_TRUE(session.Apply({.advance_to_s = 15.0}).ok());
    taken.Take(session);
    const std::vector<Frame>& got = taken.frames[7];
    ASSERT_EQ(got.size(), 886u);  // 0.25 + 885 / 60 = 15: frames 0..885.
    if (reference.empty()) {
      reference = got;
      ExpectScriptFrames(AmountsTo(script, events), got);
    } else {
      for (size_t i = 0; i < got.size(); ++i) {
        ASSERT_TRUE(FramesIdentical(reference[i], got[i]));
      }
    }
  }
}

TEST(LiveSessionTest, AnEmptyAdvanceTakesNothingAndRemovalEndsACharacter) {
  LiveSession session;
  Taken taken;
  ASSERT_TRUE(session
                  .Apply({.add = {{.id = 1,
                                   .start_s = 0.5,
                                   .script = Script(SynthesisMode::kPaper,
                                                    false, 10.0)}},
                          .advance_to_s = 0.4})
                  .ok());
  EXPECT_EQ(taken.Take(session), 0u);
  ASSERT_TRUE(session.Apply({.advance_to_s = 0.5}).ok());
  EXPECT_EQ(taken.Take(session), 1u);  // Frame 0 at its start.
  ASSERT_TRUE(session.Apply({.remove = {1}, .advance_to_s = 2.0}).ok());
  EXPECT_EQ(taken.Take(session), 0u);
  EXPECT_EQ(session.character_count(), 0u);
  // The id may come back.
  ASSERT_TRUE(session
                  .Apply({.add = {{.id = 1,
                                   .start_s = 2.0,
                                   .script = Script(SynthesisMode::kPaper,
                                                    false, 10.0)}},
                          .advance_to_s = 2.0})
                  .ok());
  EXPECT_EQ(session.character_count(), 1u);
}

TEST(LiveSessionTest, TenThousandCharacters) {
  LiveSession session;
  LiveInput in;
  for (uint32_t id = 0; id < kMaxLiveCharacters; ++id) {
    GazeScript s = Script(SynthesisMode::kNatural, id % 2 == 0, 60.0);
    s.seed = id;
    s.targets = {{0.1 + 0.0001 * id, -40.0 + 0.008 * id, 0.0, 0.0}};
    in.add.push_back({.id = id, .start_s = 0.0, .script = s});
  }
  ASSERT_TRUE(session.Apply(in).ok());
  size_t total = 0;
  for (int tick = 0; tick <= 60; ++tick) {
    ASSERT_TRUE(session.Apply({.advance_to_s = tick / 60.0}).ok());
    total += session.TakeDue([](uint32_t, absl::Span<const Frame>) {});
  }
  EXPECT_EQ(total, 61u * kMaxLiveCharacters);
  EXPECT_EQ(session.character_count(), kMaxLiveCharacters);
}

}  // namespace
}  // namespace headeye
