// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// Log lines under hostile input: a field holding a newline or a control
// character cannot start a line of its own (text and JSON), long fields are
// cut with a marker, the failed-call limiter has a byte budget as well as a
// line budget, and gRPC's own lines (one per plaintext connection to a TLS
// port) go through a limiter too.

#include <arpa/inet.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "nlohmann/json.hpp"
#include "server/log.h"
#include "tests/server/hardening_test_util.h"
#include "tests/server/server_test_util.h"

namespace headeye::testing {
namespace {

using server::kMaxLogFieldBytes;
using server::kMaxLogMessageBytes;
using server::LogRateLimiter;
using server::TextEscape;
using server::TruncateForLog;
using std::chrono::milliseconds;
using ::testing::HasSubstr;

TEST(TextEscapeTest, EveryControlByteAndInvalidUtf8IsEscaped) {
  struct Case {
    std::string in;
    std::string out;
  };
  const Case cases[] = {
      {"a\nb", "a\\nb"},
      {"a\rb", "a\\rb"},
      {"a\tb", "a\\tb"},
      {std::string("a\0b", 3), "a\\x00b"},
      {"a\x1b[31mb", "a\\x1b[31mb"},
      {"a\x7f", "a\\x7f"},
      {"back\\slash", "back\\\\slash"},
      {"bad \xff\xfe utf8", "bad \\xff\\xfe utf8"},
      {"cut \xc3", "cut \\xc3"},
      {"quotes \" and ' stay", "quotes \" and ' stay"},
      {"\xc3\xa9t\xc3\xa9 \xe2\x82\xac", "\xc3\xa9t\xc3\xa9 \xe2\x82\xac"},
      {"", ""},
  };
  for (const Case& c : cases) {
    const std::string escaped = TextEscape(c.in);
    EXPECT_EQ(escaped, c.out) << c.in;
    for (char ch : escaped) {
      EXPECT_GE(static_cast<unsigned char>(ch), 0x20) << c.in;
    }
  }
  // Every byte value: none below 0x20 survives.
  std::string all;
  for (int b = 0; b < 256; ++b) all += static_cast<char>(b);
  for (char ch : TextEscape(all)) {
    EXPECT_GE(static_cast<unsigned char>(ch), 0x20);
  }
}

TEST(TruncateForLogTest, CutsAtAUtf8BoundaryWithAMarker) {
  EXPECT_EQ(TruncateForLog("short", 5), "short");
  EXPECT_EQ(TruncateForLog("", 0), "");
  EXPECT_EQ(TruncateForLog("abcdefgh", 3), "abc...[+5 bytes]");
  EXPECT_EQ(TruncateForLog("abc", 0), "...[+3 bytes]");
  // "é" is two bytes: a cut inside it backs off before it.
  EXPECT_EQ(TruncateForLog("a\xc3\xa9z", 2), "a...[+3 bytes]");
  EXPECT_EQ(TruncateForLog(std::string(400000, 'x'), kMaxLogFieldBytes),
            std::string(kMaxLogFieldBytes, 'x') + "...[+" +
                std::to_string(400000 - kMaxLogFieldBytes) + " bytes]");
}

TEST(LogRateLimiterTest, ByteBudgetRefusesLinesAfterALongOne) {
  // Plenty of lines, 4 KiB a second.
  LogRateLimiter limiter(1000, 4096);
  uint64_t dropped = 0;
  EXPECT_TRUE(limiter.Allow(3000, &dropped));
  EXPECT_TRUE(limiter.Allow(3000, &dropped));  // 1096 left: allowed, in debt.
  EXPECT_FALSE(limiter.Allow(10, &dropped));
  EXPECT_FALSE(limiter.Allow(10, &dropped));
  // The debt (about 1.9 KB) is paid back within half a second.
  std::this_thread::sleep_for(milliseconds(700));
  EXPECT_TRUE(limiter.Allow(10, &dropped));
  EXPECT_EQ(dropped, 2u);
}

TEST(LogRateLimiterTest, LineBudgetStillHolds) {
  LogRateLimiter limiter(3, 1 << 20);
  uint64_t dropped = 0;
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(limiter.Allow(1, &dropped));
  EXPECT_FALSE(limiter.Allow(1, &dropped));
  EXPECT_EQ(limiter.TakeDropped(), 1u);
  EXPECT_EQ(limiter.TakeDropped(), 0u);
}

TEST(LogRateLimiterTest, ZeroLinesAllowsNone) {
  LogRateLimiter limiter(0);
  uint64_t dropped = 0;
  EXPECT_FALSE(limiter.Allow(&dropped));
}

// A Plan call asking for model `model` (unknown, so refused and logged).
void PlanWithModel(v1::HeadEyeService::Stub& stub, const std::string& model) {
  v1::GazeRequest request = MakeRequest(20, 1, 60);
  request.set_model(model);
  grpc::ClientContext context;
  context.set_deadline(In(milliseconds(10000)));
  v1::GazePlan plan;
  EXPECT_FALSE(stub.Plan(&context, request, &plan).ok());
}

constexpr char kForged[] =
    "2026-01-01T00:00:00.000+0000 I headeye-server listening on forged";

TEST(HostileLogsTest, TextLineCannotBeForgedWithANewlineInAField) {
  ServerProcess server;
  ASSERT_TRUE(server.Start({"--log_format=text"}));
  auto stub = server.NewStub();
  PlanWithModel(*stub, std::string("x\n") + kForged + "\r\x1b[2J");
  stub.reset();
  const SubprocessResult exit = server.Stop(SIGTERM);
  ASSERT_TRUE(exit.ok()) << exit.Describe();
  EXPECT_THAT(exit.stderr_text, HasSubstr("x\\n2026-01-01"));
  EXPECT_THAT(exit.stderr_text, HasSubstr("\\r\\x1b[2J"));
  // Every line is one of the server's: a timestamp and a level letter.
  static const std::regex kLine(
      R"(^\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d\.\d{3}[+-]\d\d:?\d\d [TDIWEC] [^\x00-\x1f]*$)");
  for (const std::string& line : SplitLines(exit.stderr_text)) {
    EXPECT_TRUE(std::regex_match(line, kLine)) << line;
    EXPECT_NE(line.rfind(kForged, 0), 0u) << line;
  }
}

TEST(HostileLogsTest, JsonLinesStayOneObjectWithQuotesAndNewlines) {
  ServerProcess server;
  ASSERT_TRUE(server.Start({"--log_format=json"}));
  auto stub = server.NewStub();
  PlanWithModel(*stub, "a\"b\\\n{\"level\":\"error\",\"msg\":\"forged\"}\n");
  // Invalid UTF-8 in a string field: protobuf's own error line, routed
  // through the same logger.
  PlanWithModel(*stub, "\xff\n{\"msg\":\"forged\"}");
  stub.reset();
  const SubprocessResult exit = server.Stop(SIGTERM);
  ASSERT_TRUE(exit.ok()) << exit.Describe();
  int forged_model_lines = 0, protobuf_lines = 0;
  for (const std::string& line : SplitLines(exit.stderr_text)) {
    const nlohmann::json object = nlohmann::json::parse(line, nullptr, false);
    ASSERT_TRUE(object.is_object()) << line;
    EXPECT_NE(object.value("msg", ""), "forged") << line;
    if (object.value("request", "").find("a\"b\\\n{\"level\"") !=
        std::string::npos) {
      ++forged_model_lines;
    }
    if (object.value("source", "") == "protobuf") ++protobuf_lines;
  }
  EXPECT_EQ(forged_model_lines, 1) << exit.stderr_text;
  EXPECT_EQ(protobuf_lines, 1) << exit.stderr_text;
}

// Calls with 400 KB model names: each line is cut near the caps, and the
// limiter's byte budget (20 lines a second at 1 KiB each by default) bounds
// the log's bytes, not only its lines.
TEST(HostileLogsTest, LongFieldsAreCutAndBytesBudgeted) {
  for (const char* format : {"text", "json"}) {
    SCOPED_TRACE(format);
    ServerProcess server;
    ASSERT_TRUE(server.Start({std::string("--log_format=") + format}));
    auto stub = server.NewStub();
    const std::string model(400000, 'm');
    const auto start = std::chrono::steady_clock::now();
    for (int i = 0; i < 60; ++i) PlanWithModel(*stub, model);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
            .count();
    stub.reset();
    const SubprocessResult exit = server.Stop(SIGTERM);
    ASSERT_TRUE(exit.ok()) << exit.Describe();
    size_t call_lines = 0, call_bytes = 0;
    for (const std::string& line : SplitLines(exit.stderr_text)) {
      // The sentence, plus in JSON each field, at most its cap and marker.
      EXPECT_LT(line.size(), 16 * 1024u);
      if (line.find("mmmmmmmm") == std::string::npos) continue;
      ++call_lines;
      call_bytes += line.size();
      EXPECT_THAT(line, HasSubstr(" bytes]"));
    }
    EXPECT_GE(call_lines, 1u);
    // Burst of 20 KiB, 20 KiB a second, and one line in debt past that.
    EXPECT_LT(call_bytes, (20 + 20 * seconds) * 1024 + 16 * 1024)
        << call_lines << " lines in " << seconds << " s";
  }
}

bool OpenSsl(const std::vector<std::string>& args) {
  std::vector<std::string> argv = {"openssl"};
  argv.insert(argv.end(), args.begin(), args.end());
  const SubprocessResult result = RunSubprocess(argv);
  EXPECT_TRUE(result.ok()) << result.Describe();
  return result.ok();
}

// Plaintext connections to a TLS port: gRPC logs a handshake error for each,
// and those lines go through their own limiter.
TEST(HostileLogsTest, GrpcsOwnLinesAreRateLimited) {
  TempDir dir;
  ASSERT_TRUE(
      OpenSsl({"req", "-x509", "-newkey", "rsa:2048", "-nodes", "-keyout",
               dir.File("key.pem"), "-out", dir.File("cert.pem"), "-days", "2",
               "-subj", "/CN=localhost"}));
  ServerProcess server;
  ASSERT_TRUE(server.Start({"--tls_cert=" + dir.File("cert.pem"),
                            "--tls_key=" + dir.File("key.pem")}));
  const auto start = std::chrono::steady_clock::now();
  constexpr int kConnections = 400;
  for (int i = 0; i < kConnections; ++i) {
    RawHttp2Connection connection(server.port());
    ASSERT_TRUE(connection.connected());
    connection.SendPreface();
    bool timed_out = false;
    connection.Read(milliseconds(2000), &timed_out);
  }
  // On a fast machine the whole flood fits in the limiter's first second;
  // the count of what it dropped rides on the next line let through, so
  // one more handshake error once the budget has refilled.
  std::this_thread::sleep_for(milliseconds(1100));
  {
    RawHttp2Connection connection(server.port());
    ASSERT_TRUE(connection.connected());
    connection.SendPreface();
    bool timed_out = false;
    connection.Read(milliseconds(2000), &timed_out);
  }
  std::this_thread::sleep_for(milliseconds(300));
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
          .count();
  const SubprocessResult exit = server.Stop(SIGTERM);
  ASSERT_TRUE(exit.ok()) << exit.Describe();
  int grpc_lines = 0;
  for (const std::string& line : SplitLines(exit.stderr_text)) {
    if (line.find(" grpc ") != std::string::npos) ++grpc_lines;
  }
  EXPECT_GE(grpc_lines, 1) << exit.stderr_text;
  EXPECT_LE(grpc_lines, server::kGrpcLogLinesPerSecond * (1 + seconds) + 1)
      << seconds << " s";
  EXPECT_THAT(exit.stderr_text, HasSubstr("library lines dropped before this"));
}

}  // namespace
}  // namespace headeye::testing
