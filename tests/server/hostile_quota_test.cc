// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// gRPC's memory quota must not refuse valid traffic: 32 valid gaze scripts
// of about 290 KB each, sent at once on their own connections, all succeed
// on a server with the default --memory_quota_mib. With
// HEADEYE_QUOTA_SWEEP set, the test also prints how many fail at each quota
// in 2..64 MiB (the measurement behind the default).

#include <signal.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include "gtest/gtest.h"
#include "server/server_options.h"
#include "tests/server/server_test_util.h"

namespace headeye::testing {
namespace {

using std::chrono::milliseconds;

// A valid script of `targets` targets with every field set (38 bytes each
// on the wire), one every 0.5 s, read at 1 fps.
v1::GazeScript BigScript(int targets) {
  v1::GazeScript script;
  for (int i = 0; i < targets; ++i) {
    v1::GazeTarget* t = script.add_targets();
    t->set_onset_s(0.125 + 0.5 * i);
    t->set_yaw_deg(i % 2 == 0 ? 20.125 : -20.125);
    t->set_pitch_deg(i % 3 == 0 ? 5.125 : -5.125);
    t->set_display_time_s(1.125);
  }
  script.set_fps(1);
  return script;
}

struct Outcome {
  int failed = 0;
  std::string first_error;
};

// `scripts` concurrent SynthesizeScript calls, each on its own connection,
// each read to its end.
Outcome SendAtOnce(const ServerProcess& server, const v1::GazeScript& script,
                   int scripts) {
  std::vector<std::thread> threads;
  std::vector<grpc::Status> statuses(scripts);
  std::atomic<int> ready{0};
  for (int i = 0; i < scripts; ++i) {
    threads.emplace_back([&, i] {
      grpc::ChannelArguments args;
      args.SetInt(GRPC_ARG_USE_LOCAL_SUBCHANNEL_POOL, 1);
      args.SetMaxSendMessageSize(-1);
      auto channel = server.NewChannel(args);
      channel->WaitForConnected(In(milliseconds(10000)));
      auto stub = v1::HeadEyeService::NewStub(channel);
      ++ready;
      while (ready < scripts) std::this_thread::yield();
      grpc::ClientContext context;
      context.set_deadline(In(milliseconds(60000)));
      auto reader = stub->SynthesizeScript(&context, script);
      v1::FrameChunk chunk;
      while (reader->Read(&chunk)) {
      }
      statuses[i] = reader->Finish();
    });
  }
  for (std::thread& t : threads) t.join();
  Outcome outcome;
  for (const grpc::Status& s : statuses) {
    if (s.ok()) continue;
    if (outcome.failed++ == 0) {
      outcome.first_error =
          std::to_string(s.error_code()) + " " + s.error_message();
    }
  }
  return outcome;
}

constexpr int kScripts = 32;
constexpr int kTargets = 7600;  // 288.8 KB on the wire.

TEST(HostileQuotaTest, ThirtyTwoConcurrentValidScriptsAllSucceedByDefault) {
  const v1::GazeScript script = BigScript(kTargets);
  ASSERT_GT(script.ByteSizeLong(), 285000u);
  ASSERT_LT(script.ByteSizeLong(),
            static_cast<size_t>(server::kDefaultMaxReceiveMessageBytes));
  ServerProcess server;
  ASSERT_TRUE(server.Start());
  for (int round = 0; round < 3; ++round) {
    const Outcome outcome = SendAtOnce(server, script, kScripts);
    EXPECT_EQ(outcome.failed, 0)
        << "round " << round << ": " << outcome.first_error;
  }
  const SubprocessResult exit = server.Stop(SIGTERM);
  EXPECT_TRUE(exit.ok()) << exit.Describe();
}

TEST(HostileQuotaTest, Sweep) {
  if (std::getenv("HEADEYE_QUOTA_SWEEP") == nullptr) {
    GTEST_SKIP() << "set HEADEYE_QUOTA_SWEEP=1 to measure";
  }
  const v1::GazeScript script = BigScript(kTargets);
  for (int mib : {2, 4, 8, 16, 32, 64}) {
    ServerProcess server;
    ASSERT_TRUE(server.Start({"--memory_quota_mib=" + std::to_string(mib)}));
    int failed = 0;
    std::string error;
    for (int round = 0; round < 5; ++round) {
      const Outcome outcome = SendAtOnce(server, script, kScripts);
      failed += outcome.failed;
      if (error.empty()) error = outcome.first_error;
    }
    std::printf("memory_quota_mib=%d: %d of %d scripts failed; %s\n", mib,
                failed, 5 * kScripts, error.c_str());
    server.Stop(SIGKILL);
  }
}

}  // namespace
}  // namespace headeye::testing
