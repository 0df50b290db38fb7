// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// headeye-server's orderly stop, on the real binary: SIGTERM (or SIGINT)
// with streams in flight. Health turns NOT_SERVING, new calls are refused,
// the streams complete, the process exits 0; what cannot finish within the
// grace is cancelled and the exit is still 0.

#include <signal.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

#include "gmock/gmock.h"
#include "grpc/health/v1/health.grpc.pb.h"
#include "gtest/gtest.h"
#include "tests/server/server_test_util.h"

namespace headeye::testing {
namespace {

using std::chrono::milliseconds;
using ::testing::HasSubstr;
using HealthResponse = grpc::health::v1::HealthCheckResponse;

constexpr int kStreams = 3;
constexpr uint32_t kFrames = 60001;  // 60 s at 1000 fps.

TEST(ShutdownTest, SigtermLetsInFlightStreamsCompleteAndExitsZero) {
  // 3 s in a release build: enough for the streams' remaining frames.
  const int scale = TestTimeScale();
  const milliseconds grace(3000 * scale);
  ServerProcess server;
  ASSERT_TRUE(
      server.Start({"--shutdown_grace=" + std::to_string(grace.count()) + "ms",
                    "--drain_window=0"}));

  // A Watch stream sees the health change as it happens. It never ends on
  // its own, so it also stands for a call that outlives the grace.
  auto health = grpc::health::v1::Health::NewStub(server.NewChannel());
  grpc::ClientContext watch_context;
  watch_context.set_deadline(In(grace + milliseconds(27000)));
  grpc::health::v1::HealthCheckRequest watch_request;
  auto watch = health->Watch(&watch_context, watch_request);
  HealthResponse update;
  ASSERT_TRUE(watch->Read(&update));
  EXPECT_EQ(update.status(), HealthResponse::SERVING);

  // Streams that have started and are read slowly, so they are mid-clip
  // when the signal comes.
  std::atomic<int> started{0};
  std::atomic<bool> signalled{false};
  std::vector<uint32_t> received(kStreams, 0);
  std::vector<grpc::Status> statuses(kStreams);
  std::vector<std::thread> clients;
  for (int c = 0; c < kStreams; ++c) {
    clients.emplace_back([&, c] {
      grpc::ChannelArguments args;
      args.SetInt(GRPC_ARG_HTTP2_BDP_PROBE, 0);
      auto stub = v1::HeadEyeService::NewStub(server.NewChannel(args));
      grpc::ClientContext context;
      context.set_deadline(In(grace + milliseconds(27000)));
      auto reader = stub->Synthesize(&context, MakeRequest(20.0 * c, 60, 1000));
      v1::HeadEyeFrame frame;
      while (reader->Read(&frame)) {
        if (frame.index() != received[c]) break;
        ++received[c];
        if (received[c] == 100) ++started;
        // Slow until the signal, so the stream is in flight across it.
        while (received[c] >= 100 && !signalled) {
          std::this_thread::sleep_for(milliseconds(5));
        }
      }
      statuses[c] = reader->Finish();
    });
  }
  ASSERT_TRUE([&] {
    for (int i = 0; i < 1000 && started < kStreams; ++i) {
      std::this_thread::sleep_for(milliseconds(10));
    }
    return started == kStreams;
  }());

  const auto signal_time = std::chrono::steady_clock::now();
  server.process().Kill(SIGTERM);
  ASSERT_TRUE(server.process().WaitForStderr("stopping:", milliseconds(5000)));
  EXPECT_THAT(server.Log(), HasSubstr("3 streams in flight"));

  // Health: the watcher is told NOT_SERVING.
  ASSERT_TRUE(watch->Read(&update));
  EXPECT_EQ(update.status(), HealthResponse::NOT_SERVING);

  // New calls are refused: on a new connection (the listener is closed)
  // with UNAVAILABLE; on the watcher's existing connection too (a call that
  // races the server's GOAWAY is cancelled instead).
  std::this_thread::sleep_for(milliseconds(300));
  {
    grpc::ChannelArguments own_connection;
    own_connection.SetInt(GRPC_ARG_USE_LOCAL_SUBCHANNEL_POOL, 1);
    auto stub = v1::HeadEyeService::NewStub(server.NewChannel(own_connection));
    grpc::ClientContext context;
    context.set_deadline(In(milliseconds(2000)));
    v1::GazePlan plan;
    const grpc::Status refused =
        stub->Plan(&context, MakeRequest(55, 2, 60), &plan);
    EXPECT_EQ(refused.error_code(), grpc::StatusCode::UNAVAILABLE)
        << refused.error_message();
  }
  {
    auto stub = v1::HeadEyeService::NewStub(server.NewChannel());
    grpc::ClientContext context;
    context.set_deadline(In(milliseconds(2000)));
    v1::GazePlan plan;
    const grpc::Status refused =
        stub->Plan(&context, MakeRequest(55, 2, 60), &plan);
    EXPECT_FALSE(refused.ok());
    EXPECT_TRUE(refused.error_code() == grpc::StatusCode::UNAVAILABLE ||
                refused.error_code() == grpc::StatusCode::CANCELLED)
        << refused.error_code() << " " << refused.error_message();
  }

  // The in-flight streams complete, every frame once.
  signalled = true;
  for (std::thread& t : clients) t.join();
  for (int c = 0; c < kStreams; ++c) {
    EXPECT_TRUE(statuses[c].ok()) << c << ": " << statuses[c].error_message();
    EXPECT_EQ(received[c], kFrames) << c;
  }

  // The watch outlives the grace: cancelled then; the exit is still 0.
  while (watch->Read(&update)) {
  }
  EXPECT_FALSE(watch->Finish().ok());
  const SubprocessResult exit = server.Stop(0, grace + milliseconds(7000));
  EXPECT_TRUE(exit.ok()) << exit.Describe();
  const auto took = std::chrono::steady_clock::now() - signal_time;
  EXPECT_GE(took, grace - milliseconds(500)) << "the grace was not honoured";
  EXPECT_LT(took, grace + milliseconds(5000)) << "the grace was exceeded";
  EXPECT_THAT(exit.stderr_text, HasSubstr("stopped in"));
}

TEST(ShutdownTest, SigintWithNothingInFlightExitsZeroAtOnce) {
  ServerProcess server;
  ASSERT_TRUE(server.Start({"--shutdown-grace=10s"}));
  auto stub = server.NewStub();
  const StreamResult stream = ReadStream(*stub, MakeRequest(55, 2.0, 60));
  ASSERT_TRUE(stream.status.ok());
  // An idle client channel acknowledges the server's GOAWAY only when its
  // backup poller runs (every 5 s in gRPC's C++ client); drop it so the
  // connection closes and only the server's own stop is timed.
  stub.reset();
  const auto start = std::chrono::steady_clock::now();
  const SubprocessResult exit = server.Stop(SIGINT, milliseconds(10000));
  EXPECT_TRUE(exit.ok()) << exit.Describe();
  EXPECT_LT(std::chrono::steady_clock::now() - start, milliseconds(3000));
}

TEST(ServerStartupTest, OneStartupLineWithAddressAndModel) {
  ServerProcess server;
  ASSERT_TRUE(server.Start({"--log-level=debug", "--max-concurrent-streams=7",
                            "--max-connection-age=0"}));
  auto stub = server.NewStub();
  ASSERT_TRUE(ReadStream(*stub, MakeRequest(55, 2.0, 60)).status.ok());
  ASSERT_FALSE(ReadStream(*stub, MakeRequest(155, 2.0, 60)).status.ok());
  stub.reset();  // Closes the connection (see above).
  const SubprocessResult exit = server.Stop(SIGTERM);
  ASSERT_TRUE(exit.ok()) << exit.Describe();
  const std::vector<std::string> lines = SplitLines(exit.stderr_text);
  int startup = 0, warn = 0, debug = 0;
  for (const std::string& line : lines) {
    if (line.find("listening on 127.0.0.1:" + std::to_string(server.port())) !=
        std::string::npos) {
      ++startup;
      EXPECT_THAT(line, HasSubstr("models: paper (built-in: "));
      EXPECT_THAT(line, HasSubstr("30 fps"));
      EXPECT_THAT(line, HasSubstr("max_concurrent_streams=7"));
      EXPECT_THAT(line, HasSubstr("max_connection_age=unlimited"));
    }
    if (line.find(" W Synthesize") != std::string::npos) {
      ++warn;
      EXPECT_THAT(line, HasSubstr("INVALID_ARGUMENT: angle_deg"));
    }
    if (line.find(" D Synthesize") != std::string::npos) {
      ++debug;
      EXPECT_THAT(line, HasSubstr("OK, 121 frames generated"));
    }
  }
  EXPECT_EQ(startup, 1) << exit.stderr_text;
  EXPECT_EQ(warn, 1) << exit.stderr_text;
  EXPECT_EQ(debug, 1) << exit.stderr_text;
}

TEST(ServerStartupTest, BadFlagsNameTheFlagAndExitTwo) {
  for (const std::vector<std::string>& flags :
       std::vector<std::vector<std::string>>{{"--max_concurrent_streams=0"},
                                             {"--log-level=loud"},
                                             {"--shutdown-grace=-1s"},
                                             {"--listen=nonsense"}}) {
    SubprocessOptions options;
    options.timeout = std::chrono::seconds(20);
    std::vector<std::string> argv = {HEADEYE_SERVER_PATH};
    argv.insert(argv.end(), flags.begin(), flags.end());
    const SubprocessResult result = RunSubprocess(argv, options);
    EXPECT_EQ(result.exit_code, 2) << flags[0] << ": " << result.Describe();
    const std::string flag = flags[0].substr(0, flags[0].find('='));
    std::string underscored = flag;
    std::replace(underscored.begin() + 2, underscored.end(), '-', '_');
    EXPECT_THAT(result.stderr_text, HasSubstr(underscored + ":")) << flags[0];
  }
}

TEST(ServerStartupTest, HelpListsEveryFlagWithDashesAndExitsZero) {
  SubprocessOptions options;
  options.timeout = std::chrono::seconds(20);
  const SubprocessResult help =
      RunSubprocess({HEADEYE_SERVER_PATH, "--help"}, options);
  EXPECT_EQ(help.exit_code, 0) << help.Describe();
  for (const char* flag :
       {"--listen (default 127.0.0.1:50051)",
        "--max-concurrent-streams (default 100)",
        "--shutdown-grace (default 10s)", "--max-connection-age (default 5m)",
        "--log-level (default info)", "--port-file"}) {
    EXPECT_THAT(help.stdout_text, HasSubstr(flag));
  }
}

TEST(ServerStartupTest, BusyPortFailsWithExitOne) {
  ServerProcess first;
  ASSERT_TRUE(first.Start());
  SubprocessOptions options;
  options.timeout = std::chrono::seconds(20);
  const SubprocessResult second =
      RunSubprocess({HEADEYE_SERVER_PATH,
                     "--listen=127.0.0.1:" + std::to_string(first.port())},
                    options);
  EXPECT_EQ(second.exit_code, 1) << second.Describe();
  EXPECT_THAT(second.stderr_text, HasSubstr("--listen: cannot listen on"));
}

}  // namespace
}  // namespace headeye::testing
