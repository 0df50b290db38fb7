// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// The Live RPC on the real binary (a free loopback port): random sessions
// through headeye::client's remote LiveSession give the local session's
// frames bit for bit, and those of SynthesizeScript on the script each
// character amounts to; frames are never ahead of the clock; every error
// row over the wire (code, the field trailer) with the frames already sent
// still valid; a client that stops reading keeps the server's memory
// bounded; ten thousand characters in one session; SIGTERM ends a session
// with UNAVAILABLE after answering, and a session lost with its server is
// rebuilt from its history on another one, its frames continuing exactly.

#include <signal.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <map>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "gtest/gtest.h"
#include "headeye/behaviour/behaviour.h"
#include "headeye/behaviour/live.h"
#include "headeye/client/live.h"
#include "headeye/client/remote.h"
#include "headeye/model/live.h"
#include "headeye/model/request.h"
#include "headeye/model/script.h"
#include "proto/live_wire.h"
#include "proto/wire.h"
#include "tests/model/script_test_util.h"
#include "tests/server/server_test_util.h"
#include "tests/support/programs.h"
#include "tests/support/same_bits.h"

namespace headeye::testing {
namespace {

using client::LiveSession;

// Frames per character id, in order (ids are not reused in these tests
// unless said).
struct Collected {
  std::map<uint32_t, std::vector<Frame>> frames;
  client::LiveFrameSink Sink() {
    return [this](uint32_t id, absl::Span<const Frame> f) {
      std::vector<Frame>& v = frames[id];
      v.insert(v.end(), f.begin(), f.end());
    };
  }
};

void ExpectSameFrames(const Collected& a, const Collected& b) {
  ASSERT_EQ(a.frames.size(), b.frames.size());
  for (const auto& [id, frames] : a.frames) {
    const auto it = b.frames.find(id);
    ASSERT_NE(it, b.frames.end()) << id;
    ASSERT_EQ(frames.size(), it->second.size()) << id;
    for (size_t i = 0; i < frames.size(); ++i) {
      ASSERT_TRUE(FramesIdentical(frames[i], it->second[i])) << "id " << id;
    }
  }
}

client::RemoteOptions Options(const ServerProcess& server) {
  client::RemoteOptions o;
  o.target = server.target();
  o.deadline = absl::Seconds(20);
  return o;
}

std::unique_ptr<LiveSession> Remote(const ServerProcess& server) {
  absl::StatusOr<std::unique_ptr<LiveSession>> s =
      client::MakeRemoteLiveSession(Options(server));
  EXPECT_TRUE(s.ok()) << s.status();
  return s.ok() ? *std::move(s) : nullptr;
}

GazeScript Script(SynthesisMode mode, bool blinks, double fps, uint64_t seed) {
  GazeScript s;
  s.fps = fps;
  s.mode = mode;
  s.blinks = blinks;
  s.seed = seed;
  return s;
}

// A game: `count` characters, each added at a random tick with its own
// mode, fps and blinks, given random targets a little ahead of the clock
// (sometimes several in one input), some removed mid-way; ticks of random
// length. The same calls go to every session in `sessions`.
void PlayRandomGame(uint64_t seed, int count, double seconds,
                    const std::vector<LiveSession*>& sessions,
                    const std::vector<Collected*>& collected,
                    std::map<uint32_t, GazeScript>* amounts_to,
                    std::map<uint32_t, double>* starts) {
  TestRandom r(seed);
  const SynthesisMode modes[] = {SynthesisMode::kNatural, SynthesisMode::kPaper,
                                 SynthesisMode::kGazeLocked};
  const double fpss[] = {30.0, 60.0, 50.0};
  std::map<uint32_t, double> last_onset;  // On the character's clock.
  std::map<uint32_t, double> added_at;
  double clock = 0.0;
  uint32_t next_id = 1;
  bool first = true;
  while (clock < seconds) {
    const double to = clock + r.Uniform(0.005, 0.1);
    if (first ||
        (next_id <= static_cast<uint32_t>(count) && r.Uniform(0, 1) < 0.3)) {
      const uint32_t id = next_id++;
      GazeScript s = Script(modes[static_cast<int>(r.Uniform(0, 3))],
                            r.Uniform(0, 1) < 0.7,
                            fpss[static_cast<int>(r.Uniform(0, 3))], seed + id);
      const double start = clock + (r.Uniform(0, 1) < 0.5 ? 0 : 0.2);
      for (LiveSession* session : sessions) session->Add(id, start, s);
      s.end_time_s = 3600.0;
      (*amounts_to)[id] = s;
      (*starts)[id] = start;
      last_onset[id] = -1.0;
      first = false;
    }
    for (auto& [id, last] : last_onset) {
      if (r.Uniform(0, 1) < 0.15) {
        const double earliest =
            std::max(last + 0.02, std::max(0.0, clock - (*starts)[id]) + 0.001);
        GazeTarget t{earliest + r.Uniform(0, 0.3), r.Uniform(-80, 80),
                     r.Uniform(0, 1) < 0.5 ? 0.0 : r.Uniform(-40, 40),
                     r.Uniform(0, 1) < 0.5 ? 0.0 : r.Uniform(0.5, 2.0)};
        for (LiveSession* session : sessions) session->LookAt(id, t);
        last = t.onset_s;
        if (t.display_time_s == 0.0) t.display_time_s = 2.0;
        (*amounts_to)[id].targets.push_back(t);
      }
    }
    if (r.Uniform(0, 1) < 0.02 && last_onset.size() > 2) {
      const uint32_t id = last_onset.begin()->first;
      for (LiveSession* session : sessions) session->Remove(id);
      last_onset.erase(id);
    }
    for (size_t i = 0; i < sessions.size(); ++i) {
      const absl::Status s = sessions[i]->Advance(to, collected[i]->Sink());
      ASSERT_TRUE(s.ok()) << s;
    }
    clock = to;
    // Never ahead of the clock, and everything due delivered.
    for (const auto& [id, frames] : collected[0]->frames) {
      if (frames.empty()) continue;
      ASSERT_LE((*starts)[id] + frames.back().time_s, clock);
    }
  }
}

class LiveServiceTest : public SharedServerTest {};

TEST_F(LiveServiceTest, RemoteEqualsLocalEqualsSynthesizeScript) {
  for (uint64_t seed = 1; seed <= 3; ++seed) {
    SCOPED_TRACE(seed);
    std::unique_ptr<LiveSession> remote = Remote(*server_);
    ASSERT_NE(remote, nullptr);
    std::unique_ptr<LiveSession> local = client::MakeLocalLiveSession();
    Collected from_remote, from_local;
    std::map<uint32_t, GazeScript> scripts;
    std::map<uint32_t, double> starts;
    PlayRandomGame(seed, 12, 6.0, {remote.get(), local.get()},
                   {&from_remote, &from_local}, &scripts, &starts);
    if (HasFatalFailure()) return;
    EXPECT_TRUE(remote->Close().ok());
    ExpectSameFrames(from_remote, from_local);
    if (HasFatalFailure()) return;
    // Against SynthesizeScript on the server, character by character.
    auto stub = server_->NewStub();
    int compared = 0;
    for (const auto& [id, frames] : from_remote.frames) {
      const GazeScript& script = scripts[id];
      if (script.targets.empty() || frames.empty()) continue;
      grpc::ClientContext context;
      auto reader =
          stub->SynthesizeScript(&context, wire::ScriptToProto(script, 0, 256));
      v1::FrameChunk chunk;
      size_t i = 0;
      while (i < frames.size() && reader->Read(&chunk)) {
        for (const v1::HeadEyeFrame& f : chunk.frames()) {
          if (i == frames.size()) break;
          absl::StatusOr<Frame> frame = wire::FrameFromProto(f);
          ASSERT_TRUE(frame.ok());
          ASSERT_TRUE(FramesIdentical(*frame, frames[i])) << "id " << id;
          ++i;
        }
      }
      context.TryCancel();
      reader->Finish();
      EXPECT_EQ(i, frames.size());
      ++compared;
    }
    EXPECT_GT(compared, 5);
  }
}

// A raw stream, for the error rows and flow control.
struct RawSession {
  explicit RawSession(
      v1::HeadEyeService::Stub& stub,
      std::chrono::milliseconds deadline = std::chrono::milliseconds(0))
      : stream(stub.Live(WithDeadline(&context, deadline))) {}
  static grpc::ClientContext* WithDeadline(grpc::ClientContext* c,
                                           std::chrono::milliseconds d) {
    if (d.count() > 0) c->set_deadline(In(d));
    return c;
  }
  grpc::ClientContext context;
  std::unique_ptr<grpc::ClientReaderWriter<v1::LiveInput, v1::LiveOutput>>
      stream;
};

std::string TrailerField(const grpc::ClientContext& context) {
  for (const auto& [key, value] : context.GetServerTrailingMetadata()) {
    if (key == wire::kFieldMetadataKey)
      return std::string(value.data(), value.size());
  }
  return "";
}

TEST_F(LiveServiceTest, EveryErrorRowOverTheWireWithTheFramesSentValid) {
  GazeScript base = Script(SynthesisMode::kNatural, true, 60.0, 3);
  base.targets = {{0.5, 20.0, 5.0, 0.0}};
  GazeScript bad_model = base;
  struct Row {
    const char* name;
    LiveInput input;
    std::string model;  // add[0]'s.
    grpc::StatusCode code;
    const char* field;
  };
  LiveCharacter fresh{.id = 2, .start_s = 1.0, .script = base};
  std::vector<Row> rows = {
      {"event in the past",
       {.events = {{.id = 1, .target = {0.9, 10.0, 0.0, 0.0}}},
        .advance_to_s = 1.0},
       "",
       grpc::INVALID_ARGUMENT,
       "events[0].target.onset_s"},
      {"unknown id",
       {.events = {{.id = 4, .target = {2.0, 10.0, 0.0, 0.0}}},
        .advance_to_s = 1.0},
       "",
       grpc::INVALID_ARGUMENT,
       "events[0].id"},
      {"duplicate id",
       {.add = {{.id = 1, .start_s = 1.0, .script = base}},
        .advance_to_s = 1.0},
       "",
       grpc::INVALID_ARGUMENT,
       "add[0].id"},
      {"unknown removal",
       {.remove = {9}, .advance_to_s = 1.0},
       "",
       grpc::INVALID_ARGUMENT,
       "remove[0]"},
      {"clock going back",
       {.advance_to_s = 0.5},
       "",
       grpc::INVALID_ARGUMENT,
       "advance_to_s"},
      {"clock past an hour",
       {.advance_to_s = 4000.0},
       "",
       grpc::RESOURCE_EXHAUSTED,
       "advance_to_s"},
      {"unknown model",
       {.add = {fresh}, .advance_to_s = 1.0},
       "nope",
       grpc::NOT_FOUND,
       "add[0].script.model"},
  };
  auto stub = server_->NewStub();
  for (const Row& row : rows) {
    SCOPED_TRACE(row.name);
    RawSession s(*stub);
    LiveInput first{.add = {{.id = 1, .start_s = 0.0, .script = base}},
                    .advance_to_s = 1.0};
    ASSERT_TRUE(s.stream->Write(wire::LiveInputToProto(first)));
    v1::LiveOutput out;
    ASSERT_TRUE(s.stream->Read(&out));
    EXPECT_EQ(out.advanced_to_s(), 1.0);
    ASSERT_EQ(out.characters_size(), 1);
    ASSERT_EQ(out.characters(0).frames_size(), 61);
    s.stream->Write(wire::LiveInputToProto(row.input, {row.model}));
    EXPECT_FALSE(s.stream->Read(&out));
    const grpc::Status status = s.stream->Finish();
    EXPECT_EQ(status.error_code(), row.code) << status.error_message();
    EXPECT_EQ(TrailerField(s.context), row.field) << status.error_message();
  }
  // First message without add.
  RawSession s(*stub);
  ASSERT_TRUE(s.stream->Write(wire::LiveInputToProto({.advance_to_s = 1.0})));
  v1::LiveOutput out;
  EXPECT_FALSE(s.stream->Read(&out));
  const grpc::Status status = s.stream->Finish();
  EXPECT_EQ(status.error_code(), grpc::INVALID_ARGUMENT);
  EXPECT_EQ(TrailerField(s.context), "add");
}

// The frames sent before an error are the script's (the client library
// keeps them; the session is over after the error).
TEST_F(LiveServiceTest, FramesBeforeAnErrorAreTheScripts) {
  std::unique_ptr<LiveSession> remote = Remote(*server_);
  ASSERT_NE(remote, nullptr);
  Collected got;
  GazeScript s = Script(SynthesisMode::kNatural, true, 60.0, 11);
  remote->Add(1, 0.0, s);
  remote->LookAt(1, {0.2, 30.0, 0.0, 0.0});
  ASSERT_TRUE(remote->Advance(0.5, got.Sink()).ok());
  remote->LookAt(1, {0.7, -30.0, 0.0, 0.0});
  ASSERT_TRUE(remote->Advance(1.0, got.Sink()).ok());
  remote->LookAt(1, {0.9, 10.0, 0.0, 0.0});  // In the past.
  const absl::Status error = remote->Advance(1.5, got.Sink());
  EXPECT_EQ(error.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(InvalidField(error), "events[0].target.onset_s");
  EXPECT_EQ(remote->Advance(2.0, got.Sink()).code(),
            absl::StatusCode::kFailedPrecondition);
  s.targets = {{0.2, 30.0, 0.0, 2.0}, {0.7, -30.0, 0.0, 2.0}};
  s.end_time_s = 3600.0;
  absl::StatusOr<Clip> clip = Clip::Make(s);
  ASSERT_TRUE(clip.ok());
  ASSERT_EQ(got.frames[1].size(), 61u);
  for (size_t i = 0; i < 61; ++i) {
    ASSERT_TRUE(FramesIdentical(clip->EvaluateFrame(i), got.frames[1][i]));
  }
}

// The call's deadline and a cancel end a session like a stream; the server
// serves the next session as before.
TEST_F(LiveServiceTest, DeadlineAndCancelEndTheSession) {
  auto stub = server_->NewStub();
  LiveInput first{
      .add = {{.id = 1,
               .start_s = 0.0,
               .script = Script(SynthesisMode::kPaper, false, 30.0, 1)}},
      .advance_to_s = 0.1};
  {
    RawSession s(*stub, std::chrono::milliseconds(300));
    ASSERT_TRUE(s.stream->Write(wire::LiveInputToProto(first)));
    v1::LiveOutput out;
    ASSERT_TRUE(s.stream->Read(&out));
    std::this_thread::sleep_for(std::chrono::milliseconds(600));
    s.stream->Write(wire::LiveInputToProto({.advance_to_s = 0.2}));
    EXPECT_FALSE(s.stream->Read(&out));
    EXPECT_EQ(s.stream->Finish().error_code(), grpc::DEADLINE_EXCEEDED);
  }
  {
    RawSession s(*stub);
    ASSERT_TRUE(s.stream->Write(wire::LiveInputToProto(first)));
    v1::LiveOutput out;
    ASSERT_TRUE(s.stream->Read(&out));
    s.context.TryCancel();
    EXPECT_FALSE(s.stream->Read(&out));
    EXPECT_EQ(s.stream->Finish().error_code(), grpc::CANCELLED);
  }
  std::unique_ptr<LiveSession> after = Remote(*server_);
  ASSERT_NE(after, nullptr);
  Collected got;
  after->Add(1, 0.0, Script(SynthesisMode::kPaper, false, 30.0, 1));
  EXPECT_TRUE(after->Advance(1.0, got.Sink()).ok());
  EXPECT_EQ(got.frames[1].size(), 31u);
}

long RssKb(pid_t pid) {
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  }
  return -1;
}

// A client that writes inputs and never reads: the server answers one,
// waits for the write to complete, and reads no further input, so its
// memory stays put while the client's writes back up.
TEST(LiveFlowControlTest, AClientThatStopsReadingKeepsServerMemoryBounded) {
  ServerProcess server;
  ASSERT_TRUE(server.Start({"--stream_stall_timeout=0s"}));
  const pid_t pid = server.process().pid();
  auto stub = server.NewStub();
  RawSession s(*stub);
  LiveInput add;
  for (uint32_t id = 1; id <= 2000; ++id) {
    add.add.push_back(
        {.id = id,
         .start_s = 0.0,
         .script = Script(SynthesisMode::kGazeLocked, false, 60.0, id)});
  }
  ASSERT_TRUE(s.stream->Write(wire::LiveInputToProto(add)));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const long before = RssKb(pid);
  std::atomic<int> written{0};
  std::atomic<bool> stop{false};
  std::thread writer([&] {
    // Each input gives 50 characters a new target (about 2 kB), each
    // answer is 2000 frames (about 150 kB): the client's writes back up
    // within a few windows once the server stops reading.
    for (int tick = 1; tick < 3600 * 60 && !stop.load(); ++tick) {
      LiveInput in{.advance_to_s = tick / 60.0};
      for (int k = 0; k < 50; ++k) {
        const uint32_t id = 1 + (tick * 50 + k) % 2000;
        in.events.push_back(
            {.id = id, .target = {tick / 60.0 + 0.5, 10.0, 0.0, 0.0}});
      }
      if (!s.stream->Write(wire::LiveInputToProto(in))) break;
      written.fetch_add(1);
    }
  });
  long peak = before;
  for (int i = 0; i < 30; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    peak = std::max(peak, RssKb(pid));
  }
  const int stuck_at = written.load();
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  // The client's writes stopped: the server reads no more.
  EXPECT_EQ(written.load(), stuck_at);
  // What the transport's windows hold (a few MB of inputs), far from the
  // hour's 216,000.
  EXPECT_LT(stuck_at, 20000) << "inputs written without reading";
  constexpr long kBoundKb = kSanitizedAllocator ? 96 * 1024 : 24 * 1024;
  EXPECT_LT(peak - before, kBoundKb) << "before " << before << " kB";
  stop.store(true);
  s.context.TryCancel();
  writer.join();
  s.stream->Finish();
}

TEST_F(LiveServiceTest, TenThousandCharactersInOneSession) {
  std::unique_ptr<LiveSession> remote = Remote(*server_);
  ASSERT_NE(remote, nullptr);
  for (uint32_t id = 0; id < 10000; ++id) {
    GazeScript s = Script(SynthesisMode::kNatural, id % 3 == 0, 60.0, id);
    remote->Add(id, 0.0, s);
    remote->LookAt(id, {0.05 + 0.00001 * id, -30.0 + 0.006 * id, 0.0, 0.0});
  }
  uint64_t frames = 0;
  size_t characters_last = 0;
  for (int tick = 0; tick <= 30; ++tick) {
    characters_last = 0;
    const absl::Status s =
        remote->Advance(tick / 60.0, [&](uint32_t, absl::Span<const Frame> f) {
          frames += f.size();
          ++characters_last;
        });
    ASSERT_TRUE(s.ok()) << s;
  }
  EXPECT_EQ(frames, 31u * 10000);
  EXPECT_EQ(characters_last, 10000u);
  // One more is refused.
  remote->Add(10000, 1.0, Script(SynthesisMode::kPaper, false, 60.0, 1));
  const absl::Status s = remote->Advance(1.0, [](uint32_t, auto) {});
  EXPECT_EQ(s.code(), absl::StatusCode::kResourceExhausted);
  EXPECT_EQ(InvalidField(s), "add");
}

// SIGTERM: the session's next input is answered, then the stream ends
// UNAVAILABLE; the session is rebuilt from its history on a new server and
// its frames continue exactly as a session that never broke.
TEST(LiveShutdownTest, SigtermEndsTheSessionAndItIsRebuiltElsewhere) {
  ServerProcess first;
  ASSERT_TRUE(first.Start({"--shutdown_grace=5s", "--drain_window=1s"}));
  std::unique_ptr<LiveSession> session = Remote(first);
  ASSERT_NE(session, nullptr);
  std::unique_ptr<LiveSession> reference = client::MakeLocalLiveSession();
  Collected got, expected;
  for (LiveSession* s : {session.get(), reference.get()}) {
    s->Add(1, 0.0, Script(SynthesisMode::kNatural, true, 60.0, 5));
    s->Add(2, 0.1, Script(SynthesisMode::kPaper, true, 30.0, 6));
    s->LookAt(1, {0.3, 30.0, 10.0, 0.0});
  }
  ASSERT_TRUE(session->Advance(0.5, got.Sink()).ok());
  ASSERT_TRUE(reference->Advance(0.5, expected.Sink()).ok());
  first.process().Kill(SIGTERM);
  // Served through the drain window, then ended once the server stops.
  absl::Status s;
  double clock = 0.5;
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(8);
  while (s.ok() && std::chrono::steady_clock::now() < until) {
    clock += 0.05;
    for (LiveSession* x : {session.get(), reference.get()}) {
      x->LookAt(1 + static_cast<uint32_t>(clock * 20) % 2,
                {clock + 0.2, clock * 10 - 40.0, 0.0, 0.0});
    }
    ASSERT_TRUE(reference->Advance(clock, expected.Sink()).ok());
    s = session->Advance(clock, got.Sink());
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  EXPECT_EQ(s.code(), absl::StatusCode::kUnavailable) << s;
  EXPECT_FALSE(session->answered_all());
  // Rebuilt on another server from the history.
  ServerProcess second;
  ASSERT_TRUE(second.Start());
  std::unique_ptr<LiveSession> rebuilt = Remote(second);
  ASSERT_NE(rebuilt, nullptr);
  ASSERT_TRUE(rebuilt->Rebuild(*session, got.Sink()).ok());
  const double end = clock + 1.0;
  for (LiveSession* x : {rebuilt.get(), reference.get()}) {
    x->LookAt(2, {end - 0.5, 25.0, 0.0, 0.0});
  }
  ASSERT_TRUE(reference->Advance(end, expected.Sink()).ok());
  ASSERT_TRUE(rebuilt->Advance(end, got.Sink()).ok());
  ExpectSameFrames(got, expected);
  EXPECT_EQ(got.frames[1].size(),
            static_cast<size_t>(std::floor(end * 60 + 1e-9)) + 1);
}

// A server killed outright: the same rebuild, here into a local session.
TEST(LiveShutdownTest, ASessionLostWithItsServerIsRebuiltLocally) {
  ServerProcess server;
  ASSERT_TRUE(server.Start());
  std::unique_ptr<LiveSession> session = Remote(server);
  std::unique_ptr<LiveSession> reference = client::MakeLocalLiveSession();
  Collected got, expected;
  for (LiveSession* s : {session.get(), reference.get()}) {
    s->Add(3, 0.0, Script(SynthesisMode::kGazeLocked, true, 60.0, 8));
    s->LookAt(3, {0.1, 40.0, 0.0, 0.0});
  }
  ASSERT_TRUE(session->Advance(0.4, got.Sink()).ok());
  ASSERT_TRUE(reference->Advance(0.4, expected.Sink()).ok());
  server.Stop(SIGKILL);
  session->LookAt(3, {0.6, -10.0, 0.0, 0.0});
  reference->LookAt(3, {0.6, -10.0, 0.0, 0.0});
  EXPECT_EQ(session->Advance(0.8, got.Sink()).code(),
            absl::StatusCode::kUnavailable);
  ASSERT_TRUE(reference->Advance(0.8, expected.Sink()).ok());
  std::unique_ptr<LiveSession> local = client::MakeLocalLiveSession();
  ASSERT_TRUE(local->Rebuild(*session, got.Sink()).ok());
  ExpectSameFrames(got, expected);
  EXPECT_EQ(got.frames[3].size(), 49u);
}

// --- Conversation turns ------------------------------------------------------

// Turns alternating from 0.5 s, 1-8 s long, until `until_s`.
std::vector<Turn> RandomTurns(uint64_t seed, double until_s) {
  TestRandom r(seed);
  std::vector<Turn> turns;
  Role role = Role::kListening;
  for (double t = 0.5; t < until_s; t += r.Uniform(1.0, 8.0)) {
    turns.push_back({t, role});
    role = role == Role::kSpeaking ? Role::kListening : Role::kSpeaking;
  }
  return turns;
}

// Three characters in conversations over the real binary: the remote
// session's frames equal the local one's, and for the two whose turns
// arrive 2-6 s ahead, SynthesizeBehaviour's on the equivalent request
// (the third hears every turn 0.3 s before it starts).
TEST_F(LiveServiceTest, ConversationTurnsRemoteEqualsLocalEqualsBehaviour) {
  std::unique_ptr<LiveSession> remote = Remote(*server_);
  ASSERT_NE(remote, nullptr);
  std::unique_ptr<LiveSession> local = client::MakeLocalLiveSession();
  const std::vector<LiveSession*> both = {remote.get(), local.get()};
  Collected from_remote, from_local;
  struct Talker {
    uint32_t id;
    double lead_s;
    GazeScript script;
    Conversation talk = {};
    size_t sent = 0;
  };
  std::vector<Talker> talkers;
  const SynthesisMode modes[] = {SynthesisMode::kNatural, SynthesisMode::kPaper,
                                 SynthesisMode::kNatural};
  for (uint32_t id = 1; id <= 3; ++id) {
    Talker t{.id = id,
             .lead_s = id == 3 ? 0.3 : 2.0 + id,
             .script = Script(modes[id - 1], true, 60.0, 40 + id)};
    t.talk.partner_eyes = {0.1 * id, 0.08, 1.2};
    t.talk.turns = RandomTurns(id, 30.0);
    for (LiveSession* s : both) s->Add(id, 0.0, t.script);
    talkers.push_back(t);
  }
  for (int tick = 1; tick <= 12 * 60; ++tick) {
    const double clock = tick / 60.0;
    for (Talker& t : talkers) {
      while (t.sent < t.talk.turns.size() &&
             t.talk.turns[t.sent].start_s - t.lead_s <= clock) {
        LiveTurn turn{.start_s = t.talk.turns[t.sent].start_s,
                      .role = t.talk.turns[t.sent].role};
        if (t.sent == 0) {
          turn.conversation = t.talk;
          turn.conversation->turns.clear();
        }
        for (LiveSession* s : both) s->StartTurn(t.id, turn);
        ++t.sent;
      }
    }
    ASSERT_TRUE(remote->Advance(clock, from_remote.Sink()).ok());
    ASSERT_TRUE(local->Advance(clock, from_local.Sink()).ok());
  }
  EXPECT_TRUE(remote->Close().ok());
  ExpectSameFrames(from_remote, from_local);
  if (HasFatalFailure()) return;
  auto stub = server_->NewStub();
  for (const Talker& t : talkers) {
    if (t.lead_s < kTurnNoticeS) continue;
    SCOPED_TRACE(t.id);
    GazeScript script = t.script;
    script.end_time_s = kLiveEndTimeS;
    v1::BehaviourRequest request;
    *request.mutable_script() = wire::ScriptToProto(script, 0, 256);
    v1::BehaviourSpan* span = request.add_spans();
    span->set_start_s(t.talk.turns[0].start_s);
    span->set_end_s(kLiveEndTimeS);
    v1::Conversation* c = span->mutable_conversation();
    c->mutable_partner_eyes()->set_x_m(t.talk.partner_eyes.x_m);
    c->mutable_partner_eyes()->set_y_m(t.talk.partner_eyes.y_m);
    c->mutable_partner_eyes()->set_z_m(t.talk.partner_eyes.z_m);
    for (const Turn& turn : t.talk.turns) {
      v1::Turn* u = c->add_turns();
      u->set_start_s(turn.start_s);
      u->set_role(static_cast<v1::Role>(turn.role));
    }
    const std::vector<Frame>& frames = from_remote.frames[t.id];
    ASSERT_EQ(frames.size(), 12u * 60u + 1u);
    grpc::ClientContext context;
    auto reader = stub->SynthesizeBehaviour(&context, request);
    v1::FrameChunk chunk;
    size_t i = 0;
    while (i < frames.size() && reader->Read(&chunk)) {
      for (const v1::HeadEyeFrame& f : chunk.frames()) {
        if (i == frames.size()) break;
        absl::StatusOr<Frame> frame = wire::FrameFromProto(f);
        ASSERT_TRUE(frame.ok());
        ASSERT_TRUE(FramesIdentical(*frame, frames[i])) << "frame " << i;
        ++i;
      }
    }
    context.TryCancel();
    reader->Finish();
    EXPECT_EQ(i, frames.size());
  }
}

// The turns' error rows over the wire: code and field trailer.
TEST_F(LiveServiceTest, TurnErrorRowsOverTheWire) {
  const GazeScript base = Script(SynthesisMode::kNatural, true, 60.0, 3);
  Conversation talk;
  talk.partner_eyes = {0.0, 0.1, 1.5};
  Conversation with_turns = talk;
  with_turns.turns = {{2.0, Role::kListening}};
  Conversation too_near = talk;
  too_near.partner_eyes = {0.0, 0.1, 0.2};
  const auto turn = [](double start, Role role, std::optional<Conversation> c) {
    return LiveBehaviourEvent{
        .id = 1,
        .turn = LiveTurn{.start_s = start, .role = role, .conversation = c}};
  };
  struct Row {
    const char* name;
    std::vector<LiveBehaviourEvent> events;
    const char* field;
  };
  const std::vector<Row> rows = {
      {"neither target nor turn", {{.id = 1}}, "events[0]"},
      {"both",
       {{.id = 1,
         .target = GazeTarget{.onset_s = 2.0},
         .turn = LiveTurn{.start_s = 2.0, .role = Role::kListening}}},
       "events[0]"},
      {"a turn in the past",
       {turn(0.5, Role::kListening, talk)},
       "events[0].turn.start_s"},
      {"no role", {turn(2.0, Role::kUnspecified, talk)}, "events[0].turn.role"},
      {"no conversation running",
       {turn(2.0, Role::kListening, std::nullopt)},
       "events[0].turn.conversation"},
      {"a conversation with turns",
       {turn(2.0, Role::kListening, with_turns)},
       "events[0].turn.conversation.turns"},
      {"a partner too near",
       {turn(2.0, Role::kListening, too_near)},
       "events[0].turn.conversation.partner_eyes"},
      {"the second turn not after the first",
       {turn(2.0, Role::kListening, talk),
        turn(2.0, Role::kSpeaking, std::nullopt)},
       "events[1].turn.start_s"},
  };
  auto stub = server_->NewStub();
  for (const Row& row : rows) {
    SCOPED_TRACE(row.name);
    RawSession s(*stub);
    LiveInput first{.add = {{.id = 1, .start_s = 0.0, .script = base}},
                    .advance_to_s = 1.0};
    ASSERT_TRUE(s.stream->Write(wire::LiveInputToProto(first)));
    v1::LiveOutput out;
    ASSERT_TRUE(s.stream->Read(&out));
    ASSERT_EQ(out.characters_size(), 1);
    s.stream->Write(wire::LiveBehaviourInputToProto(
        {.events = row.events, .advance_to_s = 1.5}));
    EXPECT_FALSE(s.stream->Read(&out));
    const grpc::Status status = s.stream->Finish();
    EXPECT_EQ(status.error_code(), grpc::INVALID_ARGUMENT)
        << status.error_message();
    EXPECT_EQ(TrailerField(s.context), row.field) << status.error_message();
  }
}

}  // namespace
}  // namespace headeye::testing
