// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// The server library in-process, where its counters can be read while a
// call is in flight: generation follows the reader (flow control), stops on
// cancel, and the orderly shutdown lets streams finish.

#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

#include "gmock/gmock.h"
#include "grpc/health/v1/health.grpc.pb.h"
#include "gtest/gtest.h"
#include "headeye/model/frame.h"
#include "headeye/model/plan.h"
#include "proto/wire.h"
#include "server/server.h"
#include "server/service.h"
#include "tests/server/server_test_util.h"
#include "tests/support/tolerance.h"

namespace headeye {
namespace {

using std::chrono::milliseconds;
using ::testing::HasSubstr;
using testing::In;
using testing::MakeRequest;

constexpr uint32_t kLongClipFrames = 60001;  // 60 s at 1000 fps.

std::unique_ptr<server::HeadEyeServer> StartServer() {
  server::ServerOptions options;
  options.listen = "127.0.0.1:0";
  absl::StatusOr<std::unique_ptr<server::HeadEyeServer>> server =
      server::HeadEyeServer::Start(options);
  EXPECT_TRUE(server.ok()) << server.status();
  return server.ok() ? *std::move(server) : nullptr;
}

std::shared_ptr<grpc::Channel> ChannelTo(const server::HeadEyeServer& server,
                                         bool bdp_probe = true) {
  grpc::ChannelArguments args;
  if (!bdp_probe) args.SetInt(GRPC_ARG_HTTP2_BDP_PROBE, 0);
  return grpc::CreateCustomChannel("127.0.0.1:" + std::to_string(server.port()),
                                   grpc::InsecureChannelCredentials(), args);
}

bool WaitFor(const std::function<bool()>& condition, milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!condition()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(milliseconds(5));
  }
  return true;
}

TEST(InProcessServerTest, GenerationFollowsTheReaderAndStopsOnCancel) {
  std::unique_ptr<server::HeadEyeServer> server = StartServer();
  ASSERT_NE(server, nullptr);
  auto stub = v1::HeadEyeService::NewStub(ChannelTo(*server, false));
  grpc::ClientContext context;
  auto reader = stub->Synthesize(&context, MakeRequest(55, 60, 1000));
  v1::HeadEyeFrame frame;
  for (int k = 0; k < 10; ++k) ASSERT_TRUE(reader->Read(&frame));
  // The reader stalls: the server fills the flow-control window and its
  // write buffer, then waits. It must not run ahead through the clip.
  std::this_thread::sleep_for(milliseconds(300));
  const uint64_t while_stalled = server->service().frames_generated();
  EXPECT_GE(while_stalled, 10u);
  EXPECT_LT(while_stalled, 10000u);
  std::this_thread::sleep_for(milliseconds(200));
  EXPECT_EQ(server->service().frames_generated(), while_stalled)
      << "the server kept generating while the reader stalled";

  context.TryCancel();
  EXPECT_EQ(reader->Finish().error_code(), grpc::StatusCode::CANCELLED);
  ASSERT_TRUE(
      WaitFor([&] { return server->service().streams_in_flight() == 0; },
              milliseconds(3000)));
  const uint64_t after_cancel = server->service().frames_generated();
  EXPECT_LE(after_cancel, while_stalled + 1);
  std::this_thread::sleep_for(milliseconds(200));
  EXPECT_EQ(server->service().frames_generated(), after_cancel);
  server->Shutdown(absl::Seconds(1));
}

TEST(InProcessServerTest, ASlowReaderStillGetsTheWholeClip) {
  std::unique_ptr<server::HeadEyeServer> server = StartServer();
  ASSERT_NE(server, nullptr);
  auto stub = v1::HeadEyeService::NewStub(ChannelTo(*server, false));
  grpc::ClientContext context;
  context.set_deadline(In(milliseconds(20000)));
  auto reader = stub->Synthesize(&context, MakeRequest(55, 60, 1000));
  v1::HeadEyeFrame frame;
  uint32_t count = 0;
  uint64_t max_ahead = 0;
  while (reader->Read(&frame)) {
    ASSERT_EQ(frame.index(), count);
    ++count;
    if (count % 5000 == 0) {
      std::this_thread::sleep_for(milliseconds(20));
      // How far the server is ahead of what this client has read.
      max_ahead = std::max<uint64_t>(
          max_ahead, server->service().frames_generated() - count);
    }
  }
  EXPECT_TRUE(reader->Finish().ok());
  EXPECT_EQ(count, kLongClipFrames);
  EXPECT_LT(max_ahead, 10000u);
  EXPECT_EQ(server->service().frames_generated(), kLongClipFrames);
}

TEST(InProcessServerTest, ShutdownLetsInFlightStreamsFinishAndRefusesNewCalls) {
  std::unique_ptr<server::HeadEyeServer> server = StartServer();
  ASSERT_NE(server, nullptr);
  auto channel = ChannelTo(*server, false);
  auto stub = v1::HeadEyeService::NewStub(channel);
  grpc::ClientContext context;
  context.set_deadline(In(milliseconds(20000)));
  auto reader = stub->Synthesize(&context, MakeRequest(-40, 60, 1000));
  v1::HeadEyeFrame frame;
  ASSERT_TRUE(reader->Read(&frame));
  std::atomic<bool> shut_down{false};
  std::thread stopper([&] {
    server->Shutdown(absl::Seconds(10));
    shut_down = true;
  });
  std::this_thread::sleep_for(milliseconds(200));
  EXPECT_FALSE(shut_down) << "Shutdown returned with a stream in flight";
  // A new call is refused while the old stream still runs.
  {
    auto fresh = v1::HeadEyeService::NewStub(ChannelTo(*server));
    grpc::ClientContext plan_context;
    plan_context.set_deadline(In(milliseconds(2000)));
    v1::GazePlan plan;
    EXPECT_FALSE(fresh->Plan(&plan_context, MakeRequest(1, 1, 1), &plan).ok());
  }
  uint32_t count = 1;
  while (reader->Read(&frame)) ++count;
  EXPECT_TRUE(reader->Finish().ok());
  EXPECT_EQ(count, kLongClipFrames);
  stopper.join();
  EXPECT_TRUE(shut_down);
}

TEST(InProcessServerTest, BadOptionsAndBusyPortsAreReported) {
  server::ServerOptions options;
  options.listen = "127.0.0.1:0";
  options.max_concurrent_streams = 0;
  EXPECT_EQ(server::HeadEyeServer::Start(options).status().code(),
            absl::StatusCode::kInvalidArgument);
  std::unique_ptr<server::HeadEyeServer> first = StartServer();
  ASSERT_NE(first, nullptr);
  options.max_concurrent_streams = 10;
  options.listen = "127.0.0.1:" + std::to_string(first->port());
  absl::StatusOr<std::unique_ptr<server::HeadEyeServer>> second =
      server::HeadEyeServer::Start(options);
  ASSERT_FALSE(second.ok());
  EXPECT_EQ(second.status().code(), absl::StatusCode::kUnavailable);
  EXPECT_THAT(std::string(second.status().message()), HasSubstr("--listen"));
}

// The CLI's remote back end gives exactly the local back end's frames and
// plan.
// Who a call counts against: the host, not the connection.
TEST(ClientOfPeerTest, DropsThePortOfAnAddressOnly) {
  EXPECT_EQ(server::ClientOfPeer("ipv4:127.0.0.1:5678"), "ipv4:127.0.0.1");
  EXPECT_EQ(server::ClientOfPeer("ipv4:10.1.2.3:1"), "ipv4:10.1.2.3");
  EXPECT_EQ(server::ClientOfPeer("ipv6:%5B::1%5D:34148"), "ipv6:%5B::1%5D");
  EXPECT_EQ(server::ClientOfPeer("ipv6:[2001:db8::7]:443"),
            "ipv6:[2001:db8::7]");
  // Nothing to drop: no port, or no address with a port.
  EXPECT_EQ(server::ClientOfPeer("ipv6:%5B::1%5D"), "ipv6:%5B::1%5D");
  EXPECT_EQ(server::ClientOfPeer("ipv4:127.0.0.1:"), "ipv4:127.0.0.1:");
  EXPECT_EQ(server::ClientOfPeer("unix:/run/headeye.sock"),
            "unix:/run/headeye.sock");
  EXPECT_EQ(server::ClientOfPeer(""), "");
}

TEST(CallsPerClientTest, DefaultIsAQuarterAtLeastOneAndNeverPastTheTotal) {
  server::ServiceOptions options;
  options.max_calls_total = 250;
  EXPECT_EQ(server::CallsPerClient(options), 62);
  options.max_calls_total = 3;
  EXPECT_EQ(server::CallsPerClient(options), 1);
  options.max_calls_per_client = 2;
  EXPECT_EQ(server::CallsPerClient(options), 2);
  options.max_calls_per_client = 1000;
  EXPECT_EQ(server::CallsPerClient(options), 3);
}

}  // namespace
}  // namespace headeye
