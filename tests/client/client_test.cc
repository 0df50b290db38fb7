// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// headeye::client: the remote client against the server library running
// in-process gives the same frames and plans as the local one, keeps error
// codes and fields, waits for a server that comes up late, ends a
// never-coming one at the deadline, retries UNAVAILABLE within bounds with a
// jittered backoff; the invalid-option matrix; the local client with custom
// tables.

#include "headeye/client/client.h"

#include <atomic>
#include <chrono>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "client/retry_backoff.h"
#include "gmock/gmock.h"
#include "grpcpp/grpcpp.h"
#include "gtest/gtest.h"
#include "headeye/client/remote.h"
#include "headeye/model/clip.h"
#include "headeye/model/frame.h"
#include "headeye/model/plan.h"
#include "headeye/model/request.h"
#include "headeye/model/script.h"
#include "headeye/v1/headeye.grpc.pb.h"
#include "proto/wire.h"
#include "server/server.h"
#include "tests/support/tolerance.h"

namespace headeye {
namespace {

using std::chrono::milliseconds;
using ::testing::HasSubstr;

std::unique_ptr<server::HeadEyeServer> StartServer() {
  server::ServerOptions options;
  options.listen = "127.0.0.1:0";
  absl::StatusOr<std::unique_ptr<server::HeadEyeServer>> server =
      server::HeadEyeServer::Start(options);
  EXPECT_TRUE(server.ok()) << server.status();
  return server.ok() ? *std::move(server) : nullptr;
}

TEST(RemoteClientTest, SameFramesAndPlanAsTheLocalClient) {
  std::unique_ptr<server::HeadEyeServer> server = StartServer();
  ASSERT_NE(server, nullptr);
  client::RemoteOptions options;
  options.target = "127.0.0.1:" + std::to_string(server->port());
  absl::StatusOr<std::unique_ptr<client::Client>> remote =
      client::MakeRemoteClient(options);
  ASSERT_TRUE(remote.ok());
  std::unique_ptr<client::Client> local = client::MakeLocalClient();
  for (SynthesisMode mode : {SynthesisMode::kGazeLocked, SynthesisMode::kPaper,
                             SynthesisMode::kNatural}) {
    GazeRequest request;
    request.angle_deg = 62.5;
    request.display_time_s = 1.8;
    request.fps = 59.94;
    request.mode = mode;
    for (uint32_t start : {0u, 50u}) {
      std::vector<Frame> got, want;
      ASSERT_TRUE((*remote)
                      ->Synthesize(request, start,
                                   [&got](const Frame& f) {
                                     got.push_back(f);
                                     return absl::OkStatus();
                                   })
                      .ok());
      ASSERT_TRUE(local
                      ->Synthesize(request, start,
                                   [&want](const Frame& f) {
                                     want.push_back(f);
                                     return absl::OkStatus();
                                   })
                      .ok());
      ASSERT_EQ(got.size(), want.size());
      for (size_t k = 0; k < got.size(); ++k) {
        ASSERT_TRUE(testing::FramesNear(got[k], want[k], 0.0));
      }
    }
    absl::StatusOr<GazePlan> remote_plan = (*remote)->Plan(request);
    absl::StatusOr<GazePlan> local_plan = local->Plan(request);
    ASSERT_TRUE(remote_plan.ok());
    v1::GazePlan a, b;
    wire::PlanToProto(*remote_plan, &a);
    wire::PlanToProto(*local_plan, &b);
    EXPECT_EQ(a.SerializeAsString(), b.SerializeAsString());
  }
}

TEST(RemoteClientTest, ErrorsKeepTheirCodeAndField) {
  std::unique_ptr<server::HeadEyeServer> server = StartServer();
  ASSERT_NE(server, nullptr);
  client::RemoteOptions options;
  options.target = "127.0.0.1:" + std::to_string(server->port());
  auto remote = *client::MakeRemoteClient(options);
  GazeRequest request;
  request.angle_deg = 55;
  request.display_time_s = 2;
  request.fps = 60;
  const absl::Status past_end = remote->Synthesize(
      request, 121, [](const Frame&) { return absl::OkStatus(); });
  EXPECT_EQ(past_end.code(), absl::StatusCode::kOutOfRange);
  EXPECT_THAT(std::string(past_end.message()), HasSubstr("N = 121"));
  EXPECT_EQ(InvalidField(past_end), "start_frame");
  request.fps = 5000;  // The server validates too; the CLI checks first.
  const absl::Status bad = remote->Plan(request).status();
  EXPECT_EQ(bad.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(InvalidField(bad), "fps");
  // A sink error stops the stream and is returned as is.
  request.fps = 1000;
  request.display_time_s = 60;
  int seen = 0;
  const absl::Status stopped =
      remote->Synthesize(request, 0, [&seen](const Frame&) {
        return ++seen == 100 ? absl::DataLossError("disk full")
                             : absl::OkStatus();
      });
  EXPECT_EQ(stopped, absl::DataLossError("disk full"));
  EXPECT_EQ(seen, 100);
}

// A loopback port nothing listens on now: a server's, the server gone.
int FreePort() {
  std::unique_ptr<server::HeadEyeServer> gone = StartServer();
  if (gone == nullptr) return 0;
  const int port = gone->port();
  gone.reset();
  return port;
}

GazeRequest SmallRequest() {
  GazeRequest request;
  request.angle_deg = 1;
  request.display_time_s = 1;
  request.fps = 30;
  return request;
}

GazeScript SmallScript() {
  GazeScript script;
  script.targets = {{0.2, 30.0, 10.0, 0.0}, {0.9, -20.0, 0.0, 0.0}};
  script.fps = 60;
  script.mode = SynthesisMode::kNatural;
  return script;
}

// The four calls of the library: each one's status, against `options`.
struct Calls {
  absl::Status synthesize, script, plan, list_models;
};

Calls CallEverything(const client::RemoteOptions& options,
                     size_t* frames_out = nullptr) {
  auto count = [](size_t* n) {
    return [n](const Frame&) {
      ++*n;
      return absl::OkStatus();
    };
  };
  Calls calls;
  size_t synth_frames = 0, script_frames = 0;
  // Each on its own client (its own channel), all at once.
  std::vector<std::thread> threads;
  threads.emplace_back([&] {
    calls.synthesize =
        (*client::MakeRemoteClient(options))
            ->Synthesize(SmallRequest(), 0, count(&synth_frames));
  });
  threads.emplace_back([&] {
    calls.script =
        (*client::MakeRemoteClient(options))
            ->SynthesizeScript(SmallScript(), 0, count(&script_frames));
  });
  threads.emplace_back([&] {
    calls.plan =
        (*client::MakeRemoteClient(options))->Plan(SmallRequest()).status();
  });
  threads.emplace_back(
      [&] { calls.list_models = client::ListModels(options).status(); });
  for (std::thread& t : threads) t.join();
  if (frames_out != nullptr) *frames_out = synth_frames + script_frames;
  return calls;
}

// A Client may be shared by threads (client.h): 8 threads on one client,
// each streaming shifts and scripts of its own, get exactly the frames
// each gets alone, local and remote.
TEST(ClientThreadSafetyTest, EightThreadsShareOneClient) {
  std::unique_ptr<server::HeadEyeServer> server = StartServer();
  ASSERT_NE(server, nullptr);
  client::RemoteOptions options;
  options.target = "127.0.0.1:" + std::to_string(server->port());
  absl::StatusOr<std::unique_ptr<client::Client>> remote =
      client::MakeRemoteClient(options);
  ASSERT_TRUE(remote.ok());
  std::unique_ptr<client::Client> local = client::MakeLocalClient();
  constexpr int kThreads = 8;
  // Thread k's clip: a shift of its own angle, or (odd k) a script.
  auto source = [](int k) -> client::ClipSource {
    GazeRequest request = SmallRequest();
    request.angle_deg = 10.0 + 5.0 * k;
    if (k % 2 == 0) return request;
    GazeScript script = SmallScript();
    script.targets.front().yaw_deg = -request.angle_deg;
    return script;
  };
  auto frames_of = [&](client::Client& c, int k, std::vector<Frame>* out) {
    return c.SynthesizeClip(source(k), 0, [out](const Frame& f) {
      out->push_back(f);
      return absl::OkStatus();
    });
  };
  std::vector<std::vector<Frame>> alone(kThreads);
  for (int k = 0; k < kThreads; ++k) {
    ASSERT_TRUE(frames_of(*local, k, &alone[k]).ok());
    ASSERT_GT(alone[k].size(), 10u);
  }
  for (client::Client* shared : {local.get(), remote->get()}) {
    std::vector<std::vector<Frame>> got(kThreads);
    std::vector<absl::Status> status(kThreads);
    std::vector<std::thread> threads;
    for (int k = 0; k < kThreads; ++k) {
      threads.emplace_back([&, k] {
        // Several clips per thread, so the calls overlap.
        for (int round = 0; round < 5 && status[k].ok(); ++round) {
          got[k].clear();
          status[k] = frames_of(*shared, k, &got[k]);
        }
      });
    }
    for (std::thread& t : threads) t.join();
    for (int k = 0; k < kThreads; ++k) {
      ASSERT_TRUE(status[k].ok()) << k << ": " << status[k];
      ASSERT_EQ(got[k].size(), alone[k].size()) << k;
      for (size_t i = 0; i < got[k].size(); ++i) {
        ASSERT_TRUE(testing::FramesNear(got[k][i], alone[k][i], 0.0))
            << k << " " << i;
      }
    }
  }
}

// The channels the writers are told are the clip's own.
TEST(ClientChannelsTest, AreThoseOfTheClip) {
  absl::StatusOr<Clip> shift = Clip::MakeShift(SmallRequest());
  absl::StatusOr<Clip> script = Clip::Make(SmallScript());
  ASSERT_TRUE(shift.ok() && script.ok());
  EXPECT_EQ(client::ChannelsOf(SmallRequest()), shift->channels());
  EXPECT_EQ(client::ChannelsOf(SmallScript()), script->channels());
}

TEST(RemoteClientTest, FirstAttemptWaitsForAServerThatComesUpLate) {
  const int port = FreePort();
  ASSERT_NE(port, 0);
  client::RemoteOptions options;
  options.target = "127.0.0.1:" + std::to_string(port);
  options.max_retries = 0;  // Only waiting can succeed, not retrying.
  options.deadline = absl::Seconds(20);
  std::unique_ptr<server::HeadEyeServer> late;
  std::thread starter([&] {
    std::this_thread::sleep_for(milliseconds(1500));
    server::ServerOptions server_options;
    server_options.listen = options.target;
    absl::StatusOr<std::unique_ptr<server::HeadEyeServer>> started =
        server::HeadEyeServer::Start(server_options);
    ASSERT_TRUE(started.ok()) << started.status();
    late = *std::move(started);
  });
  const auto start = std::chrono::steady_clock::now();
  size_t frames = 0;
  const Calls calls = CallEverything(options, &frames);
  const auto took = std::chrono::steady_clock::now() - start;
  starter.join();
  EXPECT_TRUE(calls.synthesize.ok()) << calls.synthesize;
  EXPECT_TRUE(calls.script.ok()) << calls.script;
  EXPECT_TRUE(calls.plan.ok()) << calls.plan;
  EXPECT_TRUE(calls.list_models.ok()) << calls.list_models;
  // 31 frames of the request and 1.9 s at 60 fps of the script (its last
  // shift, at 0.9 s, lasts about a second).
  EXPECT_GT(frames, 31u + 60u);
  EXPECT_GE(took, milliseconds(1500));
  // Found within gRPC's reconnect backoff (at most 2 s + 20 %) of coming
  // up, on this loaded machine with some slack.
  EXPECT_LT(took, milliseconds(1500 + 2400 + 2000));
}

TEST(RemoteClientTest, ANeverComingServerEndsAtTheDeadlineNamingIt) {
  const int port = FreePort();
  ASSERT_NE(port, 0);
  client::RemoteOptions options;
  options.target = "127.0.0.1:" + std::to_string(port);
  options.max_retries = 0;
  options.deadline = absl::Seconds(1);
  const auto start = std::chrono::steady_clock::now();
  const Calls calls = CallEverything(options);
  const auto took = std::chrono::steady_clock::now() - start;
  for (const absl::Status* status :
       {&calls.synthesize, &calls.script, &calls.plan, &calls.list_models}) {
    EXPECT_EQ(status->code(), absl::StatusCode::kUnavailable) << *status;
    EXPECT_THAT(std::string(status->message()),
                HasSubstr("could not connect to " + options.target +
                          " within the deadline of 1s"));
    // Why: gRPC's own words for the last connection attempt.
    EXPECT_THAT(std::string(status->message()),
                HasSubstr("Connection refused"));
    EXPECT_EQ(std::string(status->message()).find('\n'), std::string::npos);
  }
  // Every call waited its deadline, then ended (the four ran side by side).
  EXPECT_GE(took, milliseconds(1000));
  EXPECT_LT(took, milliseconds(1000 + 1500));
}

TEST(RemoteClientTest, UnreachableServerIsUnavailableAfterBoundedRetries) {
  const int port = FreePort();
  ASSERT_NE(port, 0);
  client::RemoteOptions options;
  options.target = "127.0.0.1:" + std::to_string(port);
  options.max_retries = 2;
  options.initial_backoff = absl::Milliseconds(50);
  options.deadline = absl::Milliseconds(400);
  auto remote = *client::MakeRemoteClient(options);
  const auto start = std::chrono::steady_clock::now();
  const absl::Status status = remote->Synthesize(
      SmallRequest(), 0, [](const Frame&) { return absl::OkStatus(); });
  const auto took = std::chrono::steady_clock::now() - start;
  EXPECT_EQ(status.code(), absl::StatusCode::kUnavailable) << status;
  // Three attempts of 400 ms each, two backoffs of 50 and 100 ms (-20 %),
  // not more.
  EXPECT_GE(took, milliseconds(3 * 400 + 40 + 80));
  EXPECT_LT(took, milliseconds(3 * 400 + 60 + 120 + 2000));
  EXPECT_EQ(remote->Plan(SmallRequest()).status().code(),
            absl::StatusCode::kUnavailable);
}

// A server that cancels the first call (as one shutting down cancels the
// calls that were just arriving) and serves the second: the client retries
// the cancelled call; with no retries allowed it ends UNAVAILABLE saying
// who cancelled.
class CancelsFirstService final : public v1::HeadEyeService::CallbackService {
 public:
  grpc::ServerUnaryReactor* Plan(grpc::CallbackServerContext* context,
                                 const v1::GazeRequest* request,
                                 v1::GazePlan* reply) override {
    grpc::ServerUnaryReactor* reactor = context->DefaultReactor();
    if (calls_++ == 0) {
      reactor->Finish(grpc::Status(grpc::StatusCode::CANCELLED, "shutdown"));
      return reactor;
    }
    absl::StatusOr<GazeRequest> parsed = wire::RequestFromProto(*request);
    absl::StatusOr<GazePlan> plan = MakeGazePlan(*parsed);
    wire::PlanToProto(*plan, reply);
    reactor->Finish(grpc::Status::OK);
    return reactor;
  }
  std::atomic<int> calls_{0};
};

TEST(RemoteClientTest, ACancelledCallIsRetried) {
  for (int max_retries : {1, 0}) {
    CancelsFirstService service;
    int port = 0;
    grpc::ServerBuilder builder;
    builder.AddListeningPort("127.0.0.1:0", grpc::InsecureServerCredentials(),
                             &port);
    builder.RegisterService(&service);
    std::unique_ptr<grpc::Server> server = builder.BuildAndStart();
    ASSERT_NE(server, nullptr);
    client::RemoteOptions options;
    options.target = "127.0.0.1:" + std::to_string(port);
    options.max_retries = max_retries;
    options.initial_backoff = absl::Milliseconds(10);
    auto remote = *client::MakeRemoteClient(options);
    const absl::StatusOr<GazePlan> plan = remote->Plan(SmallRequest());
    if (max_retries == 1) {
      ASSERT_TRUE(plan.ok()) << plan.status();
      EXPECT_EQ(plan->frame_count, MakeGazePlan(SmallRequest())->frame_count);
      EXPECT_EQ(service.calls_, 2);
    } else {
      EXPECT_EQ(plan.status().code(), absl::StatusCode::kUnavailable);
      EXPECT_THAT(plan.status().message(),
                  HasSubstr("the server or the connection cancelled the call"));
      EXPECT_EQ(service.calls_, 1);
    }
    server->Shutdown();
  }
}

// The pause between attempts: base initial x 2^k up to the cap, each pause
// within +-20 % of its base, spread over that whole range, reset by
// progress.
TEST(RetryBackoffTest, DoublesToTheCapWithTwentyPercentJitter) {
  client::RetryBackoff backoff(absl::Milliseconds(100), 1);
  const std::vector<int64_t> bases_ms = {100, 200, 400, 800, 1600, 2000, 2000};
  for (int64_t base_ms : bases_ms) {
    ASSERT_EQ(backoff.base(), absl::Milliseconds(base_ms));
    const absl::Duration pause = backoff.Next();
    EXPECT_GE(pause, absl::Milliseconds(base_ms) * 0.8);
    EXPECT_LT(pause, absl::Milliseconds(base_ms) * 1.2);
  }
  backoff.Reset();
  EXPECT_EQ(backoff.base(), absl::Milliseconds(100));

  // At the cap: 2000 draws fill [1.6 s, 2.4 s), their mean is 2 s.
  for (int k = 0; k < 5; ++k) backoff.Next();
  absl::Duration low = absl::InfiniteDuration(), high, sum;
  for (int k = 0; k < 2000; ++k) {
    const absl::Duration pause = backoff.Next();
    low = std::min(low, pause);
    high = std::max(high, pause);
    sum += pause;
  }
  EXPECT_GE(low, absl::Milliseconds(1600));
  EXPECT_LT(low, absl::Milliseconds(1610));
  EXPECT_LT(high, absl::Milliseconds(2400));
  EXPECT_GT(high, absl::Milliseconds(2390));
  EXPECT_NEAR(absl::ToDoubleMilliseconds(sum / 2000), 2000.0, 20.0);

  // An initial backoff above the cap is its own cap.
  client::RetryBackoff slow(absl::Seconds(5), 2);
  slow.Next();
  EXPECT_EQ(slow.base(), absl::Seconds(5));
  // Different seeds, different pauses (clients spread out).
  client::RetryBackoff a(absl::Milliseconds(100), 3),
      b(absl::Milliseconds(100), 4);
  EXPECT_NE(a.Next(), b.Next());
}

// --- the invalid-option matrix: each names the option (never a CLI flag) in
// the message and as the field payload.
struct BadOption {
  const char* label;
  std::function<void(client::RemoteOptions*)> spoil;
  const char* option;
};

class BadRemoteOptionTest : public ::testing::TestWithParam<BadOption> {};

TEST_P(BadRemoteOptionTest, NamesTheOption) {
  client::RemoteOptions options;
  GetParam().spoil(&options);
  const absl::Status status = client::MakeRemoteClient(options).status();
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(status.message()),
              ::testing::StartsWith(GetParam().option));
  EXPECT_EQ(InvalidField(status), GetParam().option);
  EXPECT_THAT(std::string(status.message()), ::testing::Not(HasSubstr("--")));
  EXPECT_EQ(client::ValidateRemoteOptions(options), status);
}

INSTANTIATE_TEST_SUITE_P(
    Matrix, BadRemoteOptionTest,
    ::testing::Values(
        BadOption{"empty_target", [](auto* o) { o->target = ""; }, "target"},
        BadOption{"zero_deadline",
                  [](auto* o) { o->deadline = absl::ZeroDuration(); },
                  "deadline"},
        BadOption{"negative_deadline",
                  [](auto* o) { o->deadline = -absl::Seconds(1); }, "deadline"},
        BadOption{"infinite_deadline",
                  [](auto* o) { o->deadline = absl::InfiniteDuration(); },
                  "deadline"},
        BadOption{"negative_retries", [](auto* o) { o->max_retries = -1; },
                  "max_retries"},
        BadOption{"zero_backoff",
                  [](auto* o) { o->initial_backoff = absl::ZeroDuration(); },
                  "initial_backoff"}),
    [](const ::testing::TestParamInfo<BadOption>& info) {
      return std::string(info.param.label);
    });

TEST(RemoteClientTest, DefaultOptionsAreValid) {
  EXPECT_TRUE(client::ValidateRemoteOptions({}).ok());
}

TEST(LocalClientTest, UsesTheTablesItWasGiven) {
  // Custom tables with every duration doubled: the local client must plan
  // with them, not with the paper's.
  ModelTables tables = DefaultModelTables();
  tables.table_fps = 15.0;
  GazeRequest request;
  request.angle_deg = 55;
  request.display_time_s = 2.0;
  request.fps = 60;
  auto custom = client::MakeLocalClient(tables);
  auto paper = client::MakeLocalClient();
  absl::StatusOr<GazePlan> a = custom->Plan(request);
  absl::StatusOr<GazePlan> b = paper->Plan(request);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(a->table_fps, 15.0);
  EXPECT_DOUBLE_EQ(a->eye_saccade.start_s, 2 * b->eye_saccade.start_s);
  EXPECT_DOUBLE_EQ(a->head_movement.duration_s,
                   2 * b->head_movement.duration_s);
}

}  // namespace
}  // namespace headeye
