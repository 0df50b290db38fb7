// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// The `headeye` CLI against a real headeye-server: the same bytes as
// --local, `health`, errors on one line with the gRPC code, deadlines, and
// a stream that survives the server being killed and restarted.

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstring>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "gmock/gmock.h"
#include "google/protobuf/util/json_util.h"
#include "gtest/gtest.h"
#include "tests/server/server_test_util.h"
#include "tests/support/certificates.h"

namespace headeye::testing {
namespace {

using std::chrono::milliseconds;
using ::testing::HasSubstr;
using ::testing::StartsWith;

SubprocessResult RunCli(const std::vector<std::string>& args) {
  std::vector<std::string> argv = {HEADEYE_CLI_PATH};
  argv.insert(argv.end(), args.begin(), args.end());
  SubprocessOptions options;
  options.timeout = std::chrono::seconds(60);
  return RunSubprocess(argv, options);
}

std::vector<std::string> With(std::vector<std::string> args,
                              const std::vector<std::string>& more) {
  args.insert(args.end(), more.begin(), more.end());
  return args;
}

class CliRemoteTest : public SharedServerTest {
 protected:
  std::vector<std::string> Remote(const std::string& command) const {
    return {command, "--target", server_->target()};
  }
};

TEST_F(CliRemoteTest, SynthPrintsTheSameBytesAsLocal) {
  const std::vector<std::vector<std::string>> requests = {
      {"--angle", "55", "--display-time", "2.0", "--fps", "60"},
      {"--angle=-30", "--display-time=0.75", "--fps=29.97"},
      {"--angle", "0", "--display-time", "3", "--fps", "24"},
      {"--angle", "89.5", "--display-time", "1.2", "--fps", "1000",
       "--start-frame", "400"},
  };
  for (const std::string mode : {"gaze_locked", "paper"}) {
    for (const std::string format : {"csv", "jsonl"}) {
      for (const std::vector<std::string>& request : requests) {
        const std::vector<std::string> args =
            With(request, {"--mode", mode, "--format", format});
        SCOPED_TRACE(mode + " " + format + " " + request[1]);
        const SubprocessResult local = RunCli(With({"synth", "--local"}, args));
        const SubprocessResult remote = RunCli(With(Remote("synth"), args));
        ASSERT_TRUE(local.ok()) << local.Describe();
        ASSERT_TRUE(remote.ok()) << remote.Describe();
        EXPECT_FALSE(remote.stdout_text.empty());
        EXPECT_TRUE(remote.stdout_text == local.stdout_text)
            << FirstDifference(remote.stdout_text, local.stdout_text);
        EXPECT_EQ(remote.stderr_text, "");
      }
    }
  }
}

TEST_F(CliRemoteTest, SynthToAFileIsTheSameFileAsLocal) {
  TempDir dir;
  const std::vector<std::string> request = {
      "--angle", "55", "--display-time", "2.0",
      "--fps",   "60", "--mode",         "paper"};
  ASSERT_TRUE(RunCli(With({"synth", "--local", "--out", dir.File("local.csv")},
                          request))
                  .ok());
  const SubprocessResult remote = RunCli(
      With(With(Remote("synth"), {"--out", dir.File("remote.csv")}), request));
  ASSERT_TRUE(remote.ok()) << remote.Describe();
  const std::string local_file = ReadFile(dir.File("local.csv"));
  EXPECT_EQ(SplitLines(local_file).size(), 122u);  // Header + N = 121.
  EXPECT_TRUE(ReadFile(dir.File("remote.csv")) == local_file);
}

TEST_F(CliRemoteTest, PlanPrintsTheSameJsonAsLocal) {
  for (const std::vector<std::string>& request :
       std::vector<std::vector<std::string>>{
           {"--angle", "55", "--display-time", "2.0", "--fps", "60", "--mode",
            "paper"},
           {"--angle", "-12", "--display-time", "5", "--fps", "30"},
           {"--angle", "70", "--display-time", "0.25", "--fps", "120"}}) {
    const SubprocessResult local = RunCli(With({"plan", "--local"}, request));
    const SubprocessResult remote = RunCli(With(Remote("plan"), request));
    ASSERT_TRUE(local.ok()) << local.Describe();
    ASSERT_TRUE(remote.ok()) << remote.Describe();
    EXPECT_EQ(remote.stdout_text, local.stdout_text);
    // The proto3 JSON mapping of headeye.v1.GazePlan: protobuf's own parser
    // reads it back whole (unknown keys would fail), table_fps included.
    v1::GazePlan parsed;
    ASSERT_TRUE(
        google::protobuf::util::JsonStringToMessage(remote.stdout_text, &parsed)
            .ok())
        << remote.stdout_text;
    EXPECT_GT(parsed.frame_count(), 0u);
    EXPECT_EQ(parsed.table_fps(), 30.0);
    EXPECT_NE(parsed.mode(), v1::SYNTHESIS_MODE_UNSPECIFIED);
    EXPECT_THAT(remote.stdout_text, HasSubstr("\"frameCount\""));
  }
}

TEST_F(CliRemoteTest, HealthExitsZeroOnlyWhenServing) {
  const SubprocessResult up = RunCli(Remote("health"));
  EXPECT_TRUE(up.ok()) << up.Describe();
  EXPECT_EQ(up.stdout_text, "SERVING\n");

  ServerProcess stopped;
  ASSERT_TRUE(stopped.Start());
  const std::string target = stopped.target();
  ASSERT_TRUE(stopped.Stop(SIGTERM).ok());
  const SubprocessResult down =
      RunCli({"health", "--target", target, "--deadline", "5s"});
  EXPECT_EQ(down.exit_code, 1) << down.Describe();
  ASSERT_EQ(SplitLines(down.stderr_text).size(), 1u) << down.stderr_text;
  EXPECT_THAT(down.stderr_text, StartsWith("headeye: UNAVAILABLE: "));
  EXPECT_EQ(down.stdout_text, "");
}

TEST_F(CliRemoteTest, ServerErrorsAreOneLineWithTheCodeLikeLocal) {
  const std::vector<std::string> past_end = {
      "--angle", "55", "--display-time", "2.0",
      "--fps",   "60", "--start-frame",  "121"};
  const SubprocessResult local = RunCli(With({"synth", "--local"}, past_end));
  const SubprocessResult remote = RunCli(With(Remote("synth"), past_end));
  // Bad input (the request is fine, the start frame is past its end).
  EXPECT_EQ(remote.exit_code, 2) << remote.Describe();
  EXPECT_EQ(remote.exit_code, local.exit_code);
  EXPECT_EQ(remote.stderr_text, local.stderr_text);
  ASSERT_EQ(SplitLines(remote.stderr_text).size(), 1u);
  EXPECT_THAT(remote.stderr_text,
              StartsWith("headeye: OUT_OF_RANGE: --start-frame: "));
  EXPECT_THAT(remote.stderr_text, HasSubstr("N = 121"));
  EXPECT_EQ(remote.stdout_text, "");
}

// Nothing listens, and nothing comes: each attempt waits its --deadline
// for a connection (two attempts with --max-retries 1), then one stderr
// line says which target could not be reached within which deadline, and
// why.
TEST_F(CliRemoteTest, UnreachableServerIsOneUnavailableLine) {
  ServerProcess gone;
  ASSERT_TRUE(gone.Start());
  const std::string target = gone.target();
  ASSERT_TRUE(gone.Stop(SIGTERM).ok());
  for (const std::string command : {"synth", "plan"}) {
    const auto start = std::chrono::steady_clock::now();
    const SubprocessResult result =
        RunCli({command, "--target", target, "--max-retries", "1", "--deadline",
                "1s", "--angle", "10", "--display-time", "1", "--fps", "30"});
    const auto took = std::chrono::steady_clock::now() - start;
    EXPECT_EQ(result.exit_code, 1) << result.Describe();
    ASSERT_EQ(SplitLines(result.stderr_text).size(), 1u) << result.stderr_text;
    EXPECT_THAT(result.stderr_text,
                StartsWith("headeye: UNAVAILABLE: could not connect to " +
                           target + " within the deadline of 1s: "));
    EXPECT_THAT(result.stderr_text, HasSubstr("Connection refused"));
    EXPECT_EQ(result.stdout_text, "");
    // Two attempts of 1 s and a backoff of 100 ms (-20 %); not much more.
    EXPECT_GE(took, milliseconds(2080));
    EXPECT_LT(took, milliseconds(2120 + 3000));
  }
}

// A loopback HTTP/2 peer that takes connections and calls and never
// answers one: it sends its SETTINGS (empty) and acknowledges the client's,
// then only reads. A call there can only end at its deadline, however fast
// the machine (against the real server a call can finish inside gRPC's
// timer resolution, before a deadline of microseconds fires).
class SilentServer {
 public:
  SilentServer() {
    fd_ = socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in address = {};
    address.sin_family = AF_INET;
    address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    socklen_t length = sizeof(address);
    if (fd_ < 0 ||
        bind(fd_, reinterpret_cast<sockaddr*>(&address), length) != 0 ||
        listen(fd_, 16) != 0 ||
        getsockname(fd_, reinterpret_cast<sockaddr*>(&address), &length) != 0) {
      ADD_FAILURE() << "cannot listen on loopback: " << strerror(errno);
      return;
    }
    port_ = ntohs(address.sin_port);
    thread_ = std::thread([this] { Serve(); });
  }
  ~SilentServer() {
    stop_ = true;
    if (fd_ >= 0) shutdown(fd_, SHUT_RDWR);
    if (thread_.joinable()) thread_.join();
    if (fd_ >= 0) close(fd_);
  }
  std::string target() const { return "127.0.0.1:" + std::to_string(port_); }

 private:
  void Serve() {
    std::vector<std::thread> connections;
    while (!stop_) {
      const int c = accept(fd_, nullptr, nullptr);
      if (c < 0) break;
      connections.emplace_back([c] {
        // SETTINGS (no parameters), then SETTINGS with the ACK flag.
        static const char kFrames[] = {0, 0, 0, 4, 0, 0, 0, 0, 0,
                                       0, 0, 0, 4, 1, 0, 0, 0, 0};
        if (write(c, kFrames, sizeof(kFrames)) != sizeof(kFrames)) {
          close(c);
          return;
        }
        char buffer[4096];
        while (read(c, buffer, sizeof(buffer)) > 0) {
        }
        close(c);
      });
    }
    for (std::thread& t : connections) t.join();
  }

  int fd_ = -1;
  int port_ = 0;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

TEST_F(CliRemoteTest, EveryCallHasTheDeadlineFlag) {
  // An attempt that delivers no frame within its deadline ends the call
  // (one that delivers some resumes: CliDeadlineTest); a unary call ends
  // at its deadline.
  const SilentServer silent;
  for (const std::string command : {"synth", "plan"}) {
    const SubprocessResult late =
        RunCli({command, "--target", silent.target(), "--deadline", "300ms",
                "--max-retries", "0", "--angle", "55", "--display-time", "2",
                "--fps", "60"});
    EXPECT_EQ(late.exit_code, 1) << late.Describe();
    ASSERT_EQ(SplitLines(late.stderr_text).size(), 1u) << late.stderr_text;
    EXPECT_THAT(late.stderr_text, StartsWith("headeye: DEADLINE_EXCEEDED: "));
  }

  for (const std::string bad : {"0s", "-1s"}) {
    const SubprocessResult result =
        RunCli(With(Remote("synth"), {"--deadline", bad, "--angle", "55",
                                      "--display-time", "2", "--fps", "60"}));
    EXPECT_EQ(result.exit_code, 2) << result.Describe();
    EXPECT_THAT(result.stderr_text, StartsWith("headeye: --deadline: "));
  }
  const SubprocessResult retries =
      RunCli(With(Remote("synth"), {"--max-retries", "-2", "--angle", "55",
                                    "--display-time", "2", "--fps", "60"}));
  EXPECT_EQ(retries.exit_code, 2) << retries.Describe();
  EXPECT_THAT(retries.stderr_text, StartsWith("headeye: --max-retries: "));
  const SubprocessResult backoff =
      RunCli(With(Remote("synth"), {"--initial-backoff", "0s", "--angle", "55",
                                    "--display-time", "2", "--fps", "60"}));
  EXPECT_EQ(backoff.exit_code, 2) << backoff.Describe();
  EXPECT_THAT(backoff.stderr_text, StartsWith("headeye: --initial-backoff: "));
}

// The server is killed (SIGKILL: no goodbye) while the CLI is mid-stream
// and a new one starts on the same port. The CLI reconnects, resumes at the
// next frame with start_frame, and its output is exactly --local's: no
// frame lost, none twice.
//
// The CLI writes into a FIFO that this test reads slowly, so the stream is
// held mid-clip by flow control at the moment of the kill.
TEST(CliResumeTest, ResumesAfterTheServerIsKilledAndRestarted) {
  ServerProcess first;
  ASSERT_TRUE(first.Start());
  const int port = first.port();
  TempDir dir;
  const std::string fifo = dir.File("frames.fifo");
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  const std::vector<std::string> request = {
      "--angle", "55",   "--display-time", "60",
      "--fps",   "1000", "--mode",         "paper"};

  Subprocess cli;
  SubprocessOptions options;
  options.env["HEADEYE_FIFO"] = fifo;
  std::vector<std::string> argv = {"/bin/sh",
                                   "-c",
                                   "exec \"$0\" \"$@\" > \"$HEADEYE_FIFO\"",
                                   HEADEYE_CLI_PATH,
                                   "synth",
                                   "--target",
                                   first.target(),
                                   "--max-retries",
                                   "10"};
  argv.insert(argv.end(), request.begin(), request.end());
  ASSERT_TRUE(cli.Start(argv, options)) << cli.spawn_error();
  // If the CLI never opens the FIFO, open its write end ourselves so the
  // blocking open below returns (and the test fails instead of hanging).
  std::atomic<bool> opened{false};
  std::thread watchdog([&] {
    for (int i = 0; i < 2000 && !opened; ++i) {
      std::this_thread::sleep_for(milliseconds(10));
    }
    if (!opened) close(open(fifo.c_str(), O_WRONLY | O_NONBLOCK));
  });
  const int fd = open(fifo.c_str(), O_RDONLY);
  opened = true;
  watchdog.join();
  ASSERT_GE(fd, 0);

  std::string output;
  char buffer[8192];
  auto read_some = [&](size_t at_least) {
    while (output.size() < at_least) {
      const ssize_t got = read(fd, buffer, sizeof buffer);
      if (got <= 0) return false;
      output.append(buffer, static_cast<size_t>(got));
    }
    return true;
  };
  ASSERT_TRUE(read_some(100000)) << cli.StderrSoFar();
  // Let the stream settle against the stalled reader, then kill it.
  std::this_thread::sleep_for(milliseconds(200));
  first.Stop(SIGKILL);

  ServerProcess second;
  ASSERT_TRUE(second.Start({"--log-level=debug"}, port));
  ASSERT_FALSE(read_some(std::string::npos));  // Reads to EOF.
  close(fd);
  const SubprocessResult result = cli.Wait(std::chrono::seconds(60));
  EXPECT_TRUE(result.ok()) << result.Describe();

  const SubprocessResult local = RunCli(With({"synth", "--local"}, request));
  ASSERT_TRUE(local.ok());
  EXPECT_EQ(SplitLines(output).size(), 60002u);
  EXPECT_TRUE(output == local.stdout_text)
      << FirstDifference(output, local.stdout_text);

  // The second server served the rest of the clip from where the first
  // one's frames stopped: a resumed call, not a fresh one.
  static const std::regex kResumed(R"(start_frame=(\d+)\): OK)");
  std::smatch match;
  const std::string log = second.Log();
  ASSERT_TRUE(std::regex_search(log, match, kResumed)) << log;
  const long resumed_at = std::stol(match[1]);
  EXPECT_GT(resumed_at, 1000);  // After what was read before the kill.
  EXPECT_LT(resumed_at, 60001);
}

// A plaintext CLI against a TLS server, and a TLS CLI against a plaintext
// one: one line each (gRPC's own log lines are not printed), pointing at
// the flag to pass or drop.
TEST(CliTlsTest, AMismatchIsOneLineWithAHint) {
  TestCertificates certs;
  ASSERT_TRUE(certs.ok());
  ServerProcess tls;
  ASSERT_TRUE(tls.Start({"--tls_cert=" + certs.Path("server.pem"),
                         "--tls_key=" + certs.Path("server.key")}));
  ServerProcess plain;
  ASSERT_TRUE(plain.Start());
  const std::vector<std::string> request = {"--angle=30", "--display-time=1",
                                            "--fps=30", "--deadline=2s",
                                            "--max-retries=0"};
  struct Case {
    std::vector<std::string> args;
    const char* hint;
  };
  for (const Case& c : {
           Case{{"synth", "--target=" + tls.target()},
                "the server may require TLS: pass --tls-ca"},
           Case{{"models", "--target=" + tls.target()},
                "the server may require TLS: pass --tls-ca"},
           Case{{"synth", "--target=" + plain.target(),
                 "--tls-ca=" + certs.Path("ca.pem")},
                "the server may not use TLS (drop --tls-ca"},
       }) {
    const SubprocessResult run = RunCli(With(c.args, request));
    EXPECT_EQ(run.exit_code, 1) << run.Describe();
    const std::vector<std::string> lines = SplitLines(run.stderr_text);
    ASSERT_EQ(lines.size(), 1u) << run.stderr_text;
    EXPECT_THAT(lines[0],
                StartsWith("headeye: UNAVAILABLE: could not connect"));
    EXPECT_THAT(lines[0], HasSubstr(c.hint));
    EXPECT_EQ(run.stdout_text, "");
  }
  // The right flags work, so the hints above are about the mismatch alone.
  const SubprocessResult ok = RunCli(With(
      {"synth", "--target=" + tls.target(), "--tls-ca=" + certs.Path("ca.pem")},
      request));
  EXPECT_TRUE(ok.ok()) << ok.Describe();
}

// --deadline is per attempt: a consumer that reads slowly holds the stream
// back (flow control) past the deadline again and again, and every cut
// resumes at the next frame, so it still gets the whole clip, exit 0.
TEST(CliDeadlineTest, ASlowConsumerGetsEveryFrameAcrossDeadlineCuts) {
  ServerProcess server;
  ASSERT_TRUE(server.Start({"--log-level=debug"}));
  TempDir dir;
  const std::string fifo = dir.File("frames.fifo");
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  const std::vector<std::string> request = {
      "--angle", "55", "--display-time", "60", "--fps", "1000"};
  Subprocess cli;
  SubprocessOptions options;
  options.env["HEADEYE_FIFO"] = fifo;
  std::vector<std::string> argv = {
      "/bin/sh",        "-c",         "exec \"$0\" \"$@\" > \"$HEADEYE_FIFO\"",
      HEADEYE_CLI_PATH, "synth",      "--target",
      server.target(),  "--deadline", "500ms",
      "--max-retries",  "0"};
  argv.insert(argv.end(), request.begin(), request.end());
  ASSERT_TRUE(cli.Start(argv, options)) << cli.spawn_error();
  std::atomic<bool> opened{false};
  std::thread watchdog([&] {
    for (int i = 0; i < 2000 && !opened; ++i) {
      std::this_thread::sleep_for(milliseconds(10));
    }
    if (!opened) close(open(fifo.c_str(), O_WRONLY | O_NONBLOCK));
  });
  const int fd = open(fifo.c_str(), O_RDONLY);
  opened = true;
  watchdog.join();
  ASSERT_GE(fd, 0);
  // 16 KB every 10 ms: the 3.5 MB clip takes over 2 s to read, four
  // deadlines and more.
  std::string output;
  char buffer[16384];
  const auto start = std::chrono::steady_clock::now();
  for (;;) {
    const ssize_t got = read(fd, buffer, sizeof buffer);
    if (got <= 0) break;
    output.append(buffer, static_cast<size_t>(got));
    std::this_thread::sleep_for(milliseconds(10));
  }
  close(fd);
  const auto took = std::chrono::steady_clock::now() - start;
  const SubprocessResult result = cli.Wait(std::chrono::seconds(60));
  EXPECT_TRUE(result.ok()) << result.Describe();
  EXPECT_GT(took, milliseconds(1000));

  const SubprocessResult local = RunCli(With({"synth", "--local"}, request));
  ASSERT_TRUE(local.ok());
  EXPECT_EQ(SplitLines(output).size(), 60002u);
  EXPECT_TRUE(output == local.stdout_text)
      << FirstDifference(output, local.stdout_text);
  // The stream was cut and resumed: the server finished a call that
  // started past frame 0.
  static const std::regex kResumed(R"(start_frame=([1-9]\d*)\): OK)");
  EXPECT_TRUE(std::regex_search(server.Log(), kResumed)) << server.Log();
}

}  // namespace
}  // namespace headeye::testing
