// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// Hostile load on the real binary: a client may hold at most its share of
// the call slots (--max_calls_per_client), refusals carry a retry hint, and
// a stream whose reader stopped is cancelled after --stream_stall_timeout,
// its slot freed. Two clients on one machine: the server listens on [::]
// and one client comes from 127.0.0.1, the other from ::1.

#include <atomic>
#include <chrono>
#include <memory>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "absl/strings/str_cat.h"
#include "gmock/gmock.h"
#include "grpcpp/grpcpp.h"
#include "gtest/gtest.h"
#include "proto/wire.h"
#include "server/server_options.h"
#include "tests/server/server_test_util.h"

namespace headeye::testing {
namespace {

using std::chrono::milliseconds;
using ::testing::HasSubstr;

// A channel of its own (its own connection) to `host` ("127.0.0.1" or
// "[::1]"); without BDP probing the client's window stays 64 KiB, so a
// stream that is not read holds the server after a few thousand frames.
std::unique_ptr<v1::HeadEyeService::Stub> StubFrom(const ServerProcess& server,
                                                   const std::string& host) {
  grpc::ChannelArguments args;
  args.SetInt(GRPC_ARG_USE_LOCAL_SUBCHANNEL_POOL, 1);
  args.SetInt(GRPC_ARG_HTTP2_BDP_PROBE, 0);
  return v1::HeadEyeService::NewStub(
      grpc::CreateCustomChannel(host + ":" + std::to_string(server.port()),
                                grpc::InsecureChannelCredentials(), args));
}

// A Synthesize call started and left unread.
struct Unread {
  std::unique_ptr<grpc::ClientContext> context;
  std::unique_ptr<grpc::ClientReader<v1::HeadEyeFrame>> reader;
};

Unread StartUnread(v1::HeadEyeService::Stub& stub) {
  Unread call;
  call.context = std::make_unique<grpc::ClientContext>();
  call.reader = stub.Synthesize(call.context.get(), MakeRequest(30, 60, 1000));
  return call;
}

size_t CountMatches(const std::string& text, const std::regex& pattern) {
  return static_cast<size_t>(
      std::distance(std::sregex_iterator(text.begin(), text.end(), pattern),
                    std::sregex_iterator()));
}

// Waits up to `timeout` for `pattern` to occur `count` times in the log.
size_t WaitForLines(ServerProcess& server, const std::regex& pattern,
                    size_t count, milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  size_t seen = 0;
  while ((seen = CountMatches(server.Log(), pattern)) < count &&
         std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(milliseconds(20));
  }
  return seen;
}

// A client that keeps within its share is never refused, however fast it
// starts its next call: a stream gives its slot back before its last
// operation, not when the server's side of the call is torn down after the
// client already has the status.
TEST(FairShareTest, BackToBackCallsWithinTheShareAreNeverRefused) {
  ServerProcess server;
  ASSERT_TRUE(
      server.Start({"--max_calls_total=8", "--max_calls_per_client=2"}));
  std::atomic<int> refused{0};
  std::atomic<int> served{0};
  std::vector<std::thread> loops;
  for (int t = 0; t < 2; ++t) {
    loops.emplace_back([&] {
      auto stub = StubFrom(server, "127.0.0.1");
      for (int i = 0; i < 150; ++i) {
        const StreamResult r = ReadStream(*stub, MakeRequest(55, 0.5, 60));
        (r.status.ok() ? served : refused).fetch_add(1);
      }
    });
  }
  for (std::thread& t : loops) t.join();
  EXPECT_EQ(refused.load(), 0);
  EXPECT_EQ(served.load(), 300);
}

TEST(FairShareTest, ClientPastItsShareIsRefusedWithARetryHintOthersServed) {
  ServerProcess server;
  ASSERT_TRUE(server.Start(
      {"--listen=[::]:0", "--max_calls_total=4", "--max_calls_per_client=2"}));
  // Two streams from 127.0.0.1, each holding after frame 0.
  std::vector<std::unique_ptr<v1::HeadEyeService::Stub>> stubs;
  std::vector<Unread> held;
  for (int i = 0; i < 2; ++i) {
    stubs.push_back(StubFrom(server, "127.0.0.1"));
    held.push_back(StartUnread(*stubs.back()));
    v1::HeadEyeFrame frame;
    ASSERT_TRUE(held.back().reader->Read(&frame));
  }
  // A third from it is refused: its share, with when to retry.
  auto local = StubFrom(server, "127.0.0.1");
  const StreamResult refused = ReadStream(*local, MakeRequest(55, 2, 60));
  EXPECT_EQ(refused.status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_THAT(refused.status.error_message(),
              HasSubstr("client ipv4:127.0.0.1 is at its share of the "
                        "server's calls: 2 in flight (--max_calls_per_client"));
  EXPECT_THAT(refused.status.error_message(),
              HasSubstr("--max_calls_total is 4); retry after 1000 ms"));
  EXPECT_TRUE(refused.frames.empty());
  auto pushback = refused.trailers.find("grpc-retry-pushback-ms");
  ASSERT_NE(pushback, refused.trailers.end());
  EXPECT_EQ(pushback->second, "1000");
  auto field = refused.trailers.find(wire::kFieldMetadataKey);
  ASSERT_NE(field, refused.trailers.end());
  EXPECT_EQ(field->second, "max_calls_per_client");
  {
    grpc::ClientContext context;
    v1::GazePlan plan;
    EXPECT_EQ(local->Plan(&context, MakeRequest(55, 2, 60), &plan).error_code(),
              grpc::StatusCode::RESOURCE_EXHAUSTED);
  }
  // Another client finds the slots left. (One stream and one plan: the
  // server frees a stream's slot once the call is done on its side, which
  // may come just after the client has read the status.)
  auto other = StubFrom(server, "[::1]");
  const StreamResult served = ReadStream(*other, MakeRequest(55, 2, 60));
  ASSERT_TRUE(served.status.ok()) << served.status.error_message();
  EXPECT_EQ(served.frames.size(), 121u);
  {
    grpc::ClientContext context;
    v1::GazePlan plan;
    const grpc::Status planned =
        other->Plan(&context, MakeRequest(55, 2, 60), &plan);
    EXPECT_TRUE(planned.ok()) << planned.error_message();
  }
  // Once one of its calls has ended, the first client is served again.
  held[0].context->TryCancel();
  held[0].reader->Finish();
  bool served_again = false;
  for (int i = 0; i < 100 && !served_again; ++i) {
    served_again = ReadStream(*local, MakeRequest(55, 2, 60)).status.ok();
    if (!served_again) std::this_thread::sleep_for(milliseconds(50));
  }
  EXPECT_TRUE(served_again);
  held[1].context->TryCancel();
  held[1].reader->Finish();
}

// 250 streams from one client, with no deadline, never read: at the
// default share (a quarter of --max_calls_total = 250) it holds 62 slots
// and is refused the rest; another client keeps being served; the held
// streams are cancelled once their writes have been pending for
// --stream_stall_timeout, and their slots come back. (With every slot the
// hog's, --max_calls_per_client=250, the other client is refused them all
// until the stall timeout.)
TEST(FairShareTest, NeverReadStreamsOfOneClientLeaveAnotherServed) {
  ServerProcess server;
  ASSERT_TRUE(server.Start({"--listen=[::]:0", "--stream_stall_timeout=8s",
                            "--invalid_call_logs_per_second=100000"}));
  constexpr int kUnread = 250;
  constexpr int kShare = 62;
  // 50 streams a connection (each allows 100).
  std::vector<std::unique_ptr<v1::HeadEyeService::Stub>> hog_stubs;
  for (int c = 0; c < 5; ++c)
    hog_stubs.push_back(StubFrom(server, "127.0.0.1"));
  std::vector<Unread> hog;
  for (int i = 0; i < kUnread; ++i)
    hog.push_back(StartUnread(*hog_stubs[i % 5]));
  const std::regex share_refusal(
      "failed: RESOURCE_EXHAUSTED: client ipv4:127\\.0\\.0\\.1 is at its share "
      "of the server's calls: 62 in flight");
  // Well within the stall timeout, so the other client below runs while
  // the hog's streams are held.
  EXPECT_EQ(
      WaitForLines(server, share_refusal, kUnread - kShare, milliseconds(4000)),
      static_cast<size_t>(kUnread - kShare));

  // The other client, while the 62 are held.
  auto other = StubFrom(server, "[::1]");
  constexpr int kCalls = 200;
  int ok = 0;
  for (int i = 0; i < kCalls; ++i) {
    ok += ReadStream(*other, MakeRequest(55, 2, 60), milliseconds(10000))
              .status.ok();
  }
  EXPECT_GE(ok, kCalls * 99 / 100) << ok << " of " << kCalls << " served";
  RecordProperty("served_of_200", ok);

  // The held streams are cut by the stall timeout, by the server.
  const std::regex stalled(
      "failed: DEADLINE_EXCEEDED: ended by the server: no write completed for "
      "--stream_stall_timeout \\(8s\\)");
  EXPECT_EQ(WaitForLines(server, stalled, kShare, milliseconds(20000)),
            static_cast<size_t>(kShare));
  // Their slots are free: the first client is served again.
  auto local = StubFrom(server, "127.0.0.1");
  const StreamResult again = ReadStream(*local, MakeRequest(55, 2, 60));
  EXPECT_TRUE(again.status.ok()) << again.status.error_message();
  for (Unread& call : hog) {
    call.context->TryCancel();
    call.reader->Finish();
  }
}

// Behind the pod's front every call's peer is the front; with
// --client_metadata_key the client is the address the front forwards, so
// the share is per client, not one share for the whole front.
TEST(FairShareTest, ClientBehindTheFrontIsTheForwardedAddress) {
  ServerProcess server;
  ASSERT_TRUE(server.Start({"--max_calls_total=4", "--max_calls_per_client=2",
                            "--client_metadata_key=x-headeye-client"}));
  auto stub = StubFrom(server, "127.0.0.1");
  auto start = [&](const char* client) {
    Unread call;
    call.context = std::make_unique<grpc::ClientContext>();
    call.context->AddMetadata("x-headeye-client", client);
    call.reader =
        stub->Synthesize(call.context.get(), MakeRequest(30, 60, 1000));
    return call;
  };
  std::vector<Unread> held;
  for (int i = 0; i < 2; ++i) {
    held.push_back(start("10.0.0.1"));
    v1::HeadEyeFrame frame;
    ASSERT_TRUE(held.back().reader->Read(&frame));
  }
  // The same forwarded client is past its share, though the peer is one.
  Unread third = start("10.0.0.1");
  v1::HeadEyeFrame frame;
  EXPECT_FALSE(third.reader->Read(&frame));
  const grpc::Status refused = third.reader->Finish();
  EXPECT_EQ(refused.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_THAT(refused.error_message(),
              HasSubstr("client forwarded:10.0.0.1 is at its share"));
  // Another client behind the same front is served in full.
  Unread other = start("10.0.0.2");
  int frames = 0;
  while (other.reader->Read(&frame)) ++frames;
  EXPECT_TRUE(other.reader->Finish().ok());
  EXPECT_EQ(frames, 60001);
  for (Unread& call : held) {
    call.context->TryCancel();
    call.reader->Finish();
  }
}

TEST(FairShareTest, ClientMetadataKeyMustBeAPlainLowercaseKey) {
  for (const char* bad :
       {"X-Client", "grpc-client", "client-bin", "a b", "k\n"}) {
    server::ServerOptions options;
    options.client_metadata_key = bad;
    EXPECT_THAT(std::string(server::ValidateServerOptions(options).message()),
                HasSubstr("--client_metadata_key: must be empty or"))
        << bad;
  }
  server::ServerOptions options;
  options.client_metadata_key = "x-headeye-client";
  EXPECT_TRUE(server::ValidateServerOptions(options).ok());
}

}  // namespace
}  // namespace headeye::testing
