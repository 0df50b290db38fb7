// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// headeye-server's limits on the real binary: each is hit, the call at
// fault gets a clear status, and the server keeps serving everyone else.
// The defaults and the measurements behind them are in docs/reliability.md.

#include <signal.h>

#include <atomic>
#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "gmock/gmock.h"
#include "grpc/health/v1/health.grpc.pb.h"
#include "gtest/gtest.h"
#include "server/server_options.h"
#include "tests/server/hardening_test_util.h"
#include "tests/server/server_test_util.h"

namespace headeye::testing {
namespace {

using std::chrono::milliseconds;
using ::testing::HasSubstr;

// A good call on a channel of its own: the server still serves.
void ExpectStillServes(const ServerProcess& server) {
  grpc::ChannelArguments own;
  own.SetInt(GRPC_ARG_USE_LOCAL_SUBCHANNEL_POOL, 1);
  auto stub = v1::HeadEyeService::NewStub(server.NewChannel(own));
  const StreamResult result = ReadStream(*stub, MakeRequest(55, 2, 60));
  EXPECT_TRUE(result.status.ok()) << result.status.error_message();
  EXPECT_EQ(result.frames.size(), 121u);
}

TEST(LimitsTest, RequestOverTheMessageLimitIsRefusedBeforeParsing) {
  ServerProcess server;
  ASSERT_TRUE(server.Start());
  // Just over the default limit: refused by gRPC with the sizes named.
  const RawResult over =
      RawUnaryCall(server.NewChannel(), kPlanMethod,
                   OversizedRequest(server::kDefaultMaxReceiveMessageBytes));
  EXPECT_EQ(over.status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_THAT(over.status.error_message(),
              HasSubstr("vs. " + std::to_string(
                                     server::kDefaultMaxReceiveMessageBytes)));
  ExpectStillServes(server);

  // A raised limit lets the same request through (to the parse, which
  // accepts unknown fields and then rejects the zero fps).
  ServerProcess raised;
  ASSERT_TRUE(raised.Start(
      {"--max_receive_message_bytes=" +
       std::to_string(2 * server::kDefaultMaxReceiveMessageBytes)}));
  const RawResult through =
      RawUnaryCall(raised.NewChannel(), kPlanMethod,
                   OversizedRequest(server::kDefaultMaxReceiveMessageBytes));
  EXPECT_EQ(through.status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
}

TEST(LimitsTest, A100MiBRequestCostsLessThan12MBOfServerMemory) {
  ServerProcess server;
  ASSERT_TRUE(server.Start());
  // Warm up: a call on the same kind of connection, so the baseline holds
  // the per-connection and per-call allocations already.
  ExpectStillServes(server);
  const long before = PeakRssKib(server.process().pid());
  ASSERT_GT(before, 0);
  grpc::ChannelArguments args;
  args.SetMaxSendMessageSize(-1);
  args.SetInt(GRPC_ARG_USE_LOCAL_SUBCHANNEL_POOL, 1);
  const RawResult big = RawUnaryCall(server.NewChannel(args), kPlanMethod,
                                     OversizedRequest(100 << 20));
  EXPECT_EQ(big.status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED)
      << big.status.error_message();
  const long after = PeakRssKib(server.process().pid());
  // The production bound is for the production build; the sanitizers'
  // allocators (ASan's quarantine and padding, TSan's shadow of every byte
  // the quota lets in) get more. Without the quota the growth would be the
  // message's 100 MB and more, past either bound.
  // Measured growth, eight runs each: 1.7-4.4 MB with glibc's heap defaults,
  // 2.1-5.2 MB with the server's default --heap_retain_mib=64 (the freed
  // read buffers stay in the heap); without the memory quota it would be
  // about the message, 100 MB. At the default --memory_quota_mib=8 the
  // growth was 8.3-9.1 MB in three runs.
  // Under TSan one run in about seven grew by 82 MB (the shadow of what the
  // quota let in, and of the freed buffers the heap keeps), so its bound is
  // 200 MB: without the quota the message alone, shadowed, is several
  // hundred.
#if defined(__SANITIZE_THREAD__)
  constexpr long kBoundKib = 200 * 1000;
#else
  constexpr long kBoundKib = kSanitizedAllocator ? 48 * 1000 : 12 * 1000;
#endif
  EXPECT_LT(after - before, kBoundKib)
      << "peak RSS " << before << " KiB -> " << after << " KiB";
  ExpectStillServes(server);
}

TEST(LimitsTest, CallsPastMaxCallsTotalAreRefusedWhileOthersRun) {
  ServerProcess server;
  // One client (this test, on 127.0.0.1) may hold every slot here; the
  // share per client is the fair-share suite's.
  ASSERT_TRUE(
      server.Start({"--max_calls_total=3", "--max_calls_per_client=3"}));
  // Three long streams on three connections, each holding after frame 0.
  struct Held {
    std::unique_ptr<v1::HeadEyeService::Stub> stub;
    std::unique_ptr<grpc::ClientContext> context;
    std::unique_ptr<grpc::ClientReader<v1::HeadEyeFrame>> reader;
  };
  std::vector<Held> held(3);
  for (Held& h : held) {
    grpc::ChannelArguments own;
    own.SetInt(GRPC_ARG_USE_LOCAL_SUBCHANNEL_POOL, 1);
    // No window growth: the client's 64 KiB window holds the server to a
    // few thousand frames, so the stream stays in flight on the server.
    own.SetInt(GRPC_ARG_HTTP2_BDP_PROBE, 0);
    h.stub = v1::HeadEyeService::NewStub(server.NewChannel(own));
    h.context = std::make_unique<grpc::ClientContext>();
    h.context->set_deadline(In(milliseconds(30000)));
    h.reader = h.stub->Synthesize(h.context.get(), MakeRequest(30, 60, 1000));
    v1::HeadEyeFrame frame;
    ASSERT_TRUE(h.reader->Read(&frame));
  }
  // A fourth call, on a fourth connection: RESOURCE_EXHAUSTED naming the
  // limit; Plan likewise; health still answers SERVING.
  grpc::ChannelArguments own;
  own.SetInt(GRPC_ARG_USE_LOCAL_SUBCHANNEL_POOL, 1);
  auto channel = server.NewChannel(own);
  auto stub = v1::HeadEyeService::NewStub(channel);
  const StreamResult refused = ReadStream(*stub, MakeRequest(55, 2, 60));
  EXPECT_EQ(refused.status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_THAT(refused.status.error_message(),
              HasSubstr("limit of 3 calls in flight (--max_calls_total)"));
  EXPECT_THAT(refused.status.error_message(), HasSubstr("retry after 1000 ms"));
  {
    auto pushback = refused.trailers.find("grpc-retry-pushback-ms");
    ASSERT_NE(pushback, refused.trailers.end());
    EXPECT_EQ(pushback->second, "1000");
  }
  EXPECT_TRUE(refused.frames.empty());
  {
    grpc::ClientContext context;
    v1::GazePlan plan;
    EXPECT_EQ(stub->Plan(&context, MakeRequest(55, 2, 60), &plan).error_code(),
              grpc::StatusCode::RESOURCE_EXHAUSTED);
  }
  {
    auto health = grpc::health::v1::Health::NewStub(channel);
    grpc::ClientContext context;
    grpc::health::v1::HealthCheckResponse response;
    ASSERT_TRUE(health->Check(&context, {}, &response).ok());
    EXPECT_EQ(response.status(),
              grpc::health::v1::HealthCheckResponse::SERVING);
  }
  // One stream ends: the next call is served, in full.
  held[0].context->TryCancel();
  held[0].reader->Finish();
  bool served = false;
  for (int i = 0; i < 100 && !served; ++i) {
    const StreamResult next = ReadStream(*stub, MakeRequest(55, 2, 60));
    served = next.status.ok() && next.frames.size() == 121;
    if (!served) std::this_thread::sleep_for(milliseconds(20));
  }
  EXPECT_TRUE(served);
  // The held streams were not disturbed: they read on to the end.
  for (size_t i = 1; i < held.size(); ++i) {
    v1::HeadEyeFrame frame;
    uint32_t frames = 1;
    while (held[i].reader->Read(&frame)) ++frames;
    EXPECT_TRUE(held[i].reader->Finish().ok());
    EXPECT_EQ(frames, 60001u);
  }
}

// The first GOAWAY the server sends on a fresh connection within `wait`,
// with its debug text ("" when none came).
std::optional<std::string> GoawayWithin(int port, milliseconds wait) {
  RawHttp2Connection connection(port);
  if (!connection.connected() || !connection.SendPreface()) return "";
  const auto start = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - start < wait) {
    bool timed_out = false;
    const RawHttp2Connection::Http2Frame frame =
        connection.Read(milliseconds(100), &timed_out);
    if (timed_out) continue;
    if (frame.type == -1) return std::nullopt;
    if (frame.type == 4 && (frame.flags & 1) == 0) connection.SendSettingsAck();
    if (frame.type == 7) return frame.payload.substr(8);
  }
  return std::nullopt;
}

TEST(LimitsTest, IdleConnectionsAreClosedAfterMaxConnectionIdle) {
  ServerProcess server;
  ASSERT_TRUE(server.Start({"--max_connection_idle=500ms"}));
  ServerProcess lasting;
  ASSERT_TRUE(lasting.Start());  // The default, 120 s.
  // (A gRPC client channel notices the GOAWAY only when it next polls, so
  // the connection is driven by hand.)
  const auto start = std::chrono::steady_clock::now();
  const std::optional<std::string> idle =
      GoawayWithin(server.port(), milliseconds(5000));
  ASSERT_TRUE(idle.has_value());
  EXPECT_THAT(*idle, HasSubstr("idle"));  // gRPC 1.51: "enter idle".
  EXPECT_GE(std::chrono::steady_clock::now() - start, milliseconds(400));
  EXPECT_FALSE(GoawayWithin(lasting.port(), milliseconds(1500)).has_value());
  ExpectStillServes(server);
}

TEST(LimitsTest, KeepalivePingsCloseAConnectionWhosePeerStopsAnswering) {
  ServerProcess server;
  ASSERT_TRUE(server.Start({"--keepalive_time=1s", "--keepalive_timeout=1s",
                            "--keepalive_permit_without_calls",
                            "--max_connection_idle=0"}));
  RawHttp2Connection connection(server.port());
  ASSERT_TRUE(connection.connected());
  ASSERT_TRUE(connection.SendPreface());
  // Acknowledge the server's SETTINGS, never its PINGs.
  const auto start = std::chrono::steady_clock::now();
  bool pinged = false;
  bool closed = false;
  while (std::chrono::steady_clock::now() - start < milliseconds(10000)) {
    bool timed_out = false;
    const RawHttp2Connection::Http2Frame frame =
        connection.Read(milliseconds(500), &timed_out);
    if (timed_out) continue;
    if (frame.type == -1) {
      closed = true;
      break;
    }
    if (frame.type == 4 && (frame.flags & 1) == 0) connection.SendSettingsAck();
    if (frame.type == 6 && (frame.flags & 1) == 0) pinged = true;
  }
  const auto elapsed = std::chrono::steady_clock::now() - start;
  EXPECT_TRUE(pinged);
  EXPECT_TRUE(closed);
  // keepalive_time + keepalive_timeout, with slack for a loaded machine.
  EXPECT_GE(elapsed, milliseconds(1500));
  EXPECT_LT(elapsed, milliseconds(8000));
  ExpectStillServes(server);
}

TEST(LimitsTest, ClientPingFloodWithoutCallsGetsGoawayTooManyPings) {
  ServerProcess server;
  ASSERT_TRUE(server.Start());  // permit_without_calls off by default.
  RawHttp2Connection connection(server.port());
  ASSERT_TRUE(connection.connected());
  ASSERT_TRUE(connection.SendPreface());
  bool goaway = false;
  std::string goaway_payload;
  for (int i = 0; i < 50 && !goaway; ++i) {
    connection.SendPing();
    bool timed_out = false;
    for (;;) {
      const RawHttp2Connection::Http2Frame frame =
          connection.Read(milliseconds(100), &timed_out);
      if (timed_out || frame.type == -1) break;
      if (frame.type == 4 && (frame.flags & 1) == 0) {
        connection.SendSettingsAck();
      }
      if (frame.type == 7) {
        goaway = true;
        goaway_payload = frame.payload;
        break;
      }
    }
  }
  ASSERT_TRUE(goaway);
  ASSERT_GE(goaway_payload.size(), 8u);
  // Error code ENHANCE_YOUR_CALM (0xb), debug data "too_many_pings".
  EXPECT_EQ(static_cast<uint8_t>(goaway_payload[7]), 0x0b);
  EXPECT_THAT(goaway_payload.substr(8), HasSubstr("too_many_pings"));
  ExpectStillServes(server);
}

TEST(LimitsTest, MaxConnectionAgeGivesCallsItsOwnGraceNotTheShutdownGrace) {
  ServerProcess server;
  ASSERT_TRUE(
      server.Start({"--max_connection_age=500ms",
                    "--max_connection_age_grace=4s", "--shutdown_grace=0s"}));
  auto stub = server.NewStub();
  // A stream read slowly for about 2 s: past the age, within its grace.
  grpc::ClientContext context;
  context.set_deadline(In(milliseconds(20000)));
  auto reader = stub->Synthesize(&context, MakeRequest(30, 2, 60));
  v1::HeadEyeFrame frame;
  uint32_t frames = 0;
  while (reader->Read(&frame)) {
    EXPECT_EQ(frame.index(), frames);
    ++frames;
    std::this_thread::sleep_for(milliseconds(16));
  }
  const grpc::Status status = reader->Finish();
  EXPECT_TRUE(status.ok()) << status.error_message();
  EXPECT_EQ(frames, 121u);
}

TEST(LimitsTest, FrameCapIsAFlagWithTheContractsCeiling) {
  server::ServerOptions options;
  EXPECT_EQ(options.max_frames_per_call, 3'600'001u);
  options.max_frames_per_call = 0;
  EXPECT_THAT(
      std::string(server::ValidateServerOptions(options).message()),
      HasSubstr("--max_frames_per_call: must be in [1, 3600001]; got 0"));
  ServerProcess server;
  ASSERT_TRUE(server.Start({"--max_frames_per_call=1000"}));
  ExpectStillServes(server);
}

TEST(LimitsTest, HeapRetentionIsAFlagAndTheStartLineSaysWhatWasApplied) {
  server::ServerOptions options;
  EXPECT_EQ(options.heap_retain_mib, 64);
  for (int bad : {-1, 2048}) {
    options.heap_retain_mib = bad;
    EXPECT_THAT(std::string(server::ValidateServerOptions(options).message()),
                HasSubstr("--heap_retain_mib: must be in [0, 2047]; got " +
                          std::to_string(bad)));
  }
  for (const char* flag : {"--heap_retain_mib=0", "--heap_retain_mib=64"}) {
    ServerProcess server;
    ASSERT_TRUE(server.Start({flag}));
    ExpectStillServes(server);
    const SubprocessResult exit = server.Stop(SIGTERM);
    ASSERT_TRUE(exit.ok()) << exit.Describe();
    // The sanitizers' allocators may refuse the setting (ASan's does), which
    // the line then says.
    const std::string applied = std::string(flag) == "--heap_retain_mib=0"
                                    ? "heap_retain_mib=0 (glibc's defaults)"
                                : kSanitizedAllocator
                                    ? "heap_retain_mib=64"
                                    : "heap_retain_mib=64 max_connection_idle";
    EXPECT_THAT(exit.stderr_text, HasSubstr(applied)) << flag;
  }
}

}  // namespace
}  // namespace headeye::testing
