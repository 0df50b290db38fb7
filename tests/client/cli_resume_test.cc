// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// The headeye CLI against a server that is not there yet, or that is killed
// (SIGKILL: no goodbye) and restarted on the same port: down when the CLI
// starts, down mid-stream, and killed many times at random points of long
// streams. Whatever happens, the output is byte for byte that of --local
// (no frame lost, none twice) and nothing is printed on stderr.
//
// The figures the tests print (how long the CLI took once the server was
// back) are the ones docs/reliability.md quotes.

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <ostream>
#include <random>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/support/programs.h"
#include "tests/support/temp_dir.h"

namespace headeye::testing {
namespace {

using std::chrono::milliseconds;
using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

std::vector<std::string> With(std::vector<std::string> args,
                              const std::vector<std::string>& more) {
  args.insert(args.end(), more.begin(), more.end());
  return args;
}

// A loopback port nothing listens on now, on which a server can start
// later: a server's free port, the server stopped.
int FreePort() {
  ServerProcess probe;
  if (!probe.Start()) return 0;
  const int port = probe.port();
  probe.Stop(SIGKILL);
  return port;
}

// `headeye ARGS... --local`'s output, which every remote run must equal.
std::string LocalOutput(const std::vector<std::string>& args) {
  const SubprocessResult local = RunHeadeye(With(args, {"--local"}));
  EXPECT_TRUE(local.ok()) << local.Describe();
  EXPECT_FALSE(local.stdout_text.empty());
  return local.stdout_text;
}

// A gaze script for `headeye script`: five targets spread over the clip,
// blinks on.
std::string ScriptJson(double fps, double end_time_s,
                       const std::string& mode = "NATURAL", int seed = 11) {
  auto at = [&](double fraction) {
    return std::to_string(end_time_s * fraction);
  };
  return "{\"fps\": " + std::to_string(fps) + ", \"mode\": \"SYNTHESIS_MODE_" +
         mode + "\", \"end_time_s\": " + std::to_string(end_time_s) +
         ", \"blinks\": true, \"seed\": " + std::to_string(seed) +
         ", \"targets\": ["
         "{\"onset_s\": 0.3, \"yaw_deg\": 35, \"pitch_deg\": 12},"
         "{\"onset_s\": 1.0, \"yaw_deg\": -50, \"pitch_deg\": -20},"
         "{\"onset_s\": " +
         at(0.3) +
         ", \"yaw_deg\": 10, \"pitch_deg\": 30},"
         "{\"onset_s\": " +
         at(0.6) +
         ", \"yaw_deg\": -20, \"pitch_deg\": 5},"
         "{\"onset_s\": " +
         at(0.9) + ", \"yaw_deg\": 45, \"pitch_deg\": -10}]}";
}

// The headeye CLI with its stdout going into a FIFO that the test reads at
// its own pace: while the test does not read, the CLI blocks on its write
// and HTTP/2 flow control holds the server's stream mid-clip, once the
// client's buffers are full (they can take a whole Synthesize clip; see
// ServerDownMidStreamTest).
class FifoCli {
 public:
  ~FifoCli() {
    if (fd_ >= 0) close(fd_);
  }

  // Starts `headeye ARGS...` and opens the FIFO; false (with a test
  // failure) if either fails.
  bool Start(const std::vector<std::string>& args) {
    const std::string fifo = dir_.File("stdout.fifo");
    if (mkfifo(fifo.c_str(), 0600) != 0) {
      ADD_FAILURE() << "mkfifo " << fifo;
      return false;
    }
    SubprocessOptions options;
    options.env["HEADEYE_FIFO"] = fifo;
    const std::vector<std::string> argv = With(
        {"/bin/sh", "-c", "exec \"$0\" \"$@\" > \"$HEADEYE_FIFO\"", kCliPath},
        args);
    if (!cli_.Start(argv, options)) {
      ADD_FAILURE() << cli_.spawn_error();
      return false;
    }
    // If the CLI never opens the FIFO, open its write end here so that the
    // blocking open below returns (and the test fails instead of hanging).
    std::atomic<bool> opened{false};
    std::thread watchdog([&] {
      for (int i = 0; i < 2000 && !opened; ++i) {
        std::this_thread::sleep_for(milliseconds(10));
      }
      if (!opened) close(open(fifo.c_str(), O_WRONLY | O_NONBLOCK));
    });
    fd_ = open(fifo.c_str(), O_RDONLY);
    opened = true;
    watchdog.join();
    if (fd_ < 0) ADD_FAILURE() << "cannot open " << fifo;
    return fd_ >= 0;
  }

  // Reads until `bytes` have been read in all: true; false at EOF or after
  // `timeout` first.
  bool ReadTo(size_t bytes, milliseconds timeout = milliseconds(60000)) {
    const auto deadline = Clock::now() + timeout;
    char buffer[65536];
    while (output_.size() < bytes && !eof_) {
      const auto left =
          std::chrono::duration_cast<milliseconds>(deadline - Clock::now());
      if (left.count() <= 0) return false;
      pollfd p = {fd_, POLLIN, 0};
      const int ready = poll(&p, 1, static_cast<int>(left.count()));
      if (ready < 0 && errno == EINTR) continue;
      if (ready <= 0) return false;
      const ssize_t got =
          read(fd_, buffer, std::min(sizeof buffer, bytes - output_.size()));
      if (got < 0 && errno == EINTR) continue;
      if (got <= 0) {
        eof_ = true;
        break;
      }
      output_.append(buffer, static_cast<size_t>(got));
    }
    return output_.size() >= bytes;
  }

  // Reads to EOF (for at most `timeout`); true if EOF came.
  bool ReadToEnd(milliseconds timeout = milliseconds(60000)) {
    ReadTo(std::string::npos, timeout);
    return eof_;
  }

  const std::string& output() const { return output_; }
  bool eof() const { return eof_; }
  std::string Stderr() { return cli_.StderrSoFar(); }
  SubprocessResult Wait() { return cli_.Wait(milliseconds(60000)); }

 private:
  TempDir dir_;
  Subprocess cli_;
  int fd_ = -1;
  bool eof_ = false;
  std::string output_;
};

// The start_frame of the call the server logged (at --log-level=debug, as
// the call ended), -1 if none within `wait`.
long ResumedAt(ServerProcess& server, milliseconds wait = milliseconds(5000)) {
  server.process().WaitForStderr("): OK", wait);
  static const std::regex kCall(R"(start_frame=(\d+)[ )].*: OK)");
  std::smatch match;
  const std::string log = server.Log();
  return std::regex_search(log, match, kCall) ? std::stol(match[1]) : -1;
}

// A headeye-server with its Prometheus endpoint, whose gauge
// headeye_streams_in_flight tells the test whether a stream is being served
// at the moment of a kill.
class MeteredServer {
 public:
  // On `port` (0: a free one); false, with a test failure, otherwise.
  bool Start(int port) {
    if (!server_.Start({"--log-level=debug", "--metrics_listen=127.0.0.1:0"},
                       port) ||
        !server_.process().WaitForStderr("/metrics;", milliseconds(5000))) {
      ADD_FAILURE() << "no metrics endpoint: " << server_.Log();
      return false;
    }
    static const std::regex kUrl(R"(metrics: http://127\.0\.0\.1:(\d+)/)");
    std::smatch match;
    const std::string log = server_.Log();
    if (!std::regex_search(log, match, kUrl)) return false;
    metrics_port_ = std::stoi(match[1]);
    return true;
  }

  // headeye_streams_in_flight, -1 if the endpoint does not answer.
  int StreamsInFlight() const {
    const int fd = socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (fd < 0) return -1;
    sockaddr_in address = {};
    address.sin_family = AF_INET;
    address.sin_port = htons(static_cast<uint16_t>(metrics_port_));
    address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    std::string response;
    if (connect(fd, reinterpret_cast<const sockaddr*>(&address),
                sizeof address) == 0) {
      const std::string request = "GET /metrics HTTP/1.0\r\n\r\n";
      if (write(fd, request.data(), request.size()) ==
          static_cast<ssize_t>(request.size())) {
        char buffer[4096];
        ssize_t got;
        while ((got = read(fd, buffer, sizeof buffer)) > 0) {
          response.append(buffer, static_cast<size_t>(got));
        }
      }
    }
    close(fd);
    static const std::regex kGauge(R"(\nheadeye_streams_in_flight (\d+))");
    std::smatch match;
    return std::regex_search(response, match, kGauge) ? std::stoi(match[1])
                                                      : -1;
  }

  ServerProcess& process() { return server_; }

 private:
  ServerProcess server_;
  int metrics_port_ = 0;
};

// The seed of a randomised test: $HEADEYE_RESUME_SEED when set (to replay
// a failure), else a fresh one. Printed either way.
uint64_t TestSeed() {
  const char* given = std::getenv("HEADEYE_RESUME_SEED");
  const uint64_t seed = given != nullptr ? std::strtoull(given, nullptr, 10)
                                         : std::random_device()();
  std::printf("HEADEYE_RESUME_SEED=%llu\n",
              static_cast<unsigned long long>(seed));
  return seed;
}

// --- The server is down when the CLI starts and comes up `delay` later.
// Every command that calls the server waits for it: synth and script
// (streams), plan and models (unary calls).
class ServerDownAtStartTest : public ::testing::TestWithParam<int> {};

TEST_P(ServerDownAtStartTest, EveryCommandWaitsAndPrintsWhatLocalPrints) {
  const milliseconds delay(GetParam());
  const int port = FreePort();
  ASSERT_NE(port, 0);
  const std::string target = "127.0.0.1:" + std::to_string(port);
  TempDir dir;
  const std::string script = dir.File("script.json");
  ASSERT_TRUE(WriteFile(script, ScriptJson(1000, 5)));

  struct Command {
    std::string name;
    std::vector<std::string> args;
    std::string want;  // "" = compared otherwise (models).
  };
  std::vector<Command> commands = {
      {"synth",
       {"synth", "--angle", "55", "--display-time", "5", "--fps", "1000",
        "--mode", "paper"},
       ""},
      {"script", {"script", script}, ""},
      {"plan",
       {"plan", "--angle", "-30", "--display-time", "1.5", "--fps", "60"},
       ""},
      {"models", {"models"}, ""},
  };
  for (Command& c : commands) {
    if (c.name != "models") c.want = LocalOutput(c.args);
  }
  std::vector<std::unique_ptr<Subprocess>> clis;
  for (const Command& c : commands) {
    clis.push_back(std::make_unique<Subprocess>());
    ASSERT_TRUE(clis.back()->Start(
        With(With({kCliPath}, c.args), {"--target", target})))
        << clis.back()->spawn_error();
  }
  std::this_thread::sleep_for(delay);
  ServerProcess server;
  ASSERT_TRUE(server.Start({}, port));
  const Clock::time_point up = Clock::now();

  std::vector<SubprocessResult> results(clis.size());
  std::vector<double> took(clis.size());
  std::vector<std::thread> waiters;
  for (size_t i = 0; i < clis.size(); ++i) {
    waiters.emplace_back([&, i] {
      results[i] = clis[i]->Wait(milliseconds(60000));
      took[i] = SecondsSince(up);
    });
  }
  for (std::thread& t : waiters) t.join();
  for (size_t i = 0; i < commands.size(); ++i) {
    SCOPED_TRACE(commands[i].name);
    const SubprocessResult& r = results[i];
    ASSERT_TRUE(r.ok()) << r.Describe();
    EXPECT_EQ(r.stderr_text, "");
    if (commands[i].name == "models") {
      EXPECT_THAT(r.stdout_text, ::testing::StartsWith("paper\tbuilt-in\t"));
    } else {
      EXPECT_TRUE(r.stdout_text == commands[i].want)
          << FirstDifference(r.stdout_text, commands[i].want);
    }
    std::printf(
        "server down %.1f s at the start: %s done %.3f s after the "
        "server was up\n",
        delay.count() / 1e3, commands[i].name.c_str(), took[i]);
  }
}

INSTANTIATE_TEST_SUITE_P(Delays, ServerDownAtStartTest,
                         ::testing::Values(100, 1000, 3000),
                         [](const ::testing::TestParamInfo<int>& info) {
                           return std::to_string(info.param) + "ms";
                         });

// --- The server is killed mid-stream and a new one starts on its port
// `delay` later. The test keeps reading meanwhile, so the CLI drains what
// it had and meets the broken stream while nothing listens.
//
// The client takes in what HTTP/2 flow control lets the server send while
// the test does not read: a whole 60-s Synthesize clip at 1000 fps within
// about 0.2 s of a call's start, some 60000 frames of a
// script's. So the synth stream is killed as soon as the test has read
// 100 kB (the gauge checks that the server is still sending), and the script
// is 120 s long.
struct MidStreamCase {
  const char* command;
  int delay_ms;
};

// How ctest names the case.
void PrintTo(const MidStreamCase& c, std::ostream* os) {
  *os << c.command << " " << c.delay_ms << " ms";
}

class ServerDownMidStreamTest : public ::testing::TestWithParam<MidStreamCase> {
};

TEST_P(ServerDownMidStreamTest, ResumesAndPrintsWhatLocalPrints) {
  const milliseconds delay(GetParam().delay_ms);
  TempDir dir;
  std::vector<std::string> request = {"synth",          "--angle", "55",
                                      "--display-time", "60",      "--fps",
                                      "1000",           "--mode",  "paper"};
  if (std::string(GetParam().command) == "script") {
    request = {"script", dir.File("script.json")};
    ASSERT_TRUE(WriteFile(request[1], ScriptJson(1000, 120)));
  }
  const std::string want = LocalOutput(request);
  const long frames = static_cast<long>(SplitLines(want).size()) - 1;
  auto first = std::make_unique<MeteredServer>();
  ASSERT_TRUE(first->Start(0));
  const int port = first->process().port();
  FifoCli cli;
  ASSERT_TRUE(
      cli.Start(With(request, {"--target", first->process().target()})));
  ASSERT_TRUE(cli.ReadTo(100000)) << cli.Stderr();
  const long read_before_kill =
      static_cast<long>(
          std::count(cli.output().begin(), cli.output().end(), '\n')) -
      1;
  ASSERT_EQ(first->StreamsInFlight(), 1) << "not mid-stream";
  first->process().Stop(SIGKILL);
  first.reset();

  std::thread reader([&] { cli.ReadToEnd(); });
  std::this_thread::sleep_for(delay);
  MeteredServer second;
  const bool started = second.Start(port);
  const Clock::time_point up = Clock::now();
  reader.join();
  const double took = SecondsSince(up);
  ASSERT_TRUE(started);
  EXPECT_TRUE(cli.eof());
  const SubprocessResult result = cli.Wait();
  ASSERT_TRUE(result.ok()) << result.Describe();
  EXPECT_EQ(result.stderr_text, "");
  EXPECT_EQ(static_cast<long>(SplitLines(cli.output()).size()), frames + 1);
  EXPECT_TRUE(cli.output() == want) << FirstDifference(cli.output(), want);

  // The second server served the rest from where the first one's frames
  // stopped: a resumed call.
  const long resumed_at = ResumedAt(second.process());
  EXPECT_GE(resumed_at, read_before_kill);
  EXPECT_LT(resumed_at, frames);
  std::printf(
      "%s, server down %.1f s mid-stream: %ld frames read at the kill, "
      "resumed at frame %ld, EOF %.3f s after the server was up\n",
      GetParam().command, delay.count() / 1e3, read_before_kill, resumed_at,
      took);
}

INSTANTIATE_TEST_SUITE_P(
    Delays, ServerDownMidStreamTest,
    ::testing::Values(MidStreamCase{"synth", 100}, MidStreamCase{"synth", 1000},
                      MidStreamCase{"synth", 3000},
                      MidStreamCase{"script", 100},
                      MidStreamCase{"script", 1000},
                      MidStreamCase{"script", 3000}),
    [](const ::testing::TestParamInfo<MidStreamCase>& info) {
      return std::string(info.param.command) + "_" +
             std::to_string(info.param.delay_ms) + "ms";
    });

// --- Many kills of one long script stream, each at a random point of a
// call in progress: once the (new) server serves the CLI's stream, the test
// reads a random 0-1 MB more, stalls 0-100 ms, checks that the stream is
// still being served (the gauge) and kills the server; the next one starts
// after a random 0-1 s while the test keeps reading, so the CLI meets the
// broken stream while nothing listens. Each kill costs the stream what the
// client had buffered (about 60000 frames, see above), so the scripts are
// 500 s at 1000 fps (58 MB of CSV) for 5 kills each; 4 scripts, 20 kills.
struct KillCase {
  const char* mode;
  int seed;
};

void PrintTo(const KillCase& c, std::ostream* os) {
  *os << c.mode << " seed " << c.seed;
}

class RandomKillsTest : public ::testing::TestWithParam<KillCase> {};

TEST_P(RandomKillsTest, EveryFrameOnceAndTheSameBytesAsLocal) {
  constexpr int kKills = 5;
  const uint64_t seed = TestSeed();
  SCOPED_TRACE("HEADEYE_RESUME_SEED=" + std::to_string(seed));
  std::mt19937_64 random(seed);
  TempDir dir;
  const std::vector<std::string> args = {"script", dir.File("long.json")};
  ASSERT_TRUE(WriteFile(
      args[1], ScriptJson(1000, 500, GetParam().mode, GetParam().seed)));
  const std::string want = LocalOutput(args);
  const size_t frames = SplitLines(want).size() - 1;
  std::uniform_int_distribution<size_t> extra_bytes(0, 1000000);
  std::uniform_int_distribution<int> stall_ms(0, 100), down_ms(0, 1000);

  auto server = std::make_unique<MeteredServer>();
  ASSERT_TRUE(server->Start(0));
  const int port = server->process().port();
  FifoCli cli;
  ASSERT_TRUE(cli.Start(With(args, {"--target", server->process().target()})));
  const Clock::time_point start = Clock::now();
  std::vector<double> served_again_s;
  Clock::time_point restarted = start;
  for (int k = 0; k < kKills; ++k) {
    // Read on, 64 kB at a time, until the server serves the CLI's stream.
    const Clock::time_point give_up = Clock::now() + std::chrono::seconds(30);
    while (server->StreamsInFlight() < 1) {
      ASSERT_LT(Clock::now(), give_up) << "no stream; " << cli.Stderr();
      cli.ReadTo(cli.output().size() + 65536, milliseconds(5));
      ASSERT_FALSE(cli.eof())
          << "the CLI ended before kill " << k << ": " << cli.Stderr();
    }
    if (k > 0) served_again_s.push_back(SecondsSince(restarted));
    const size_t extra = extra_bytes(random);
    const int stall = stall_ms(random), down = down_ms(random);
    SCOPED_TRACE("kill " + std::to_string(k) + ": " + std::to_string(extra) +
                 " bytes after the call began, stall " + std::to_string(stall) +
                 " ms, down " + std::to_string(down) + " ms");
    ASSERT_TRUE(cli.ReadTo(cli.output().size() + extra)) << cli.Stderr();
    std::this_thread::sleep_for(milliseconds(stall));
    // Mid-stream: the server is still serving it as it dies.
    ASSERT_EQ(server->StreamsInFlight(), 1) << "kill " << k;
    server->process().Stop(SIGKILL);
    server.reset();
    // Reading on while nothing listens: the CLI drains what it holds and
    // meets the broken stream.
    cli.ReadTo(std::string::npos, milliseconds(down));
    server = std::make_unique<MeteredServer>();
    ASSERT_TRUE(server->Start(port));
    restarted = Clock::now();
  }
  ASSERT_TRUE(cli.ReadToEnd()) << cli.Stderr();
  const SubprocessResult result = cli.Wait();
  ASSERT_TRUE(result.ok()) << result.Describe();
  EXPECT_EQ(result.stderr_text, "");
  EXPECT_EQ(SplitLines(cli.output()).size(), frames + 1);
  EXPECT_TRUE(cli.output() == want) << FirstDifference(cli.output(), want);
  const long resumed_at = ResumedAt(server->process());
  EXPECT_GT(resumed_at, 0);
  EXPECT_LT(resumed_at, static_cast<long>(frames));
  std::string served_again;
  for (double s : served_again_s) {
    served_again += " " + std::to_string(s).substr(0, 5);
  }
  std::printf(
      "%s script: %d kills mid-stream, %zu frames, last call resumed at "
      "frame %ld, %.1f s in all; the stream was served again (s after each "
      "restart):%s\n",
      GetParam().mode, kKills, frames, resumed_at, SecondsSince(start),
      served_again.c_str());
}

INSTANTIATE_TEST_SUITE_P(Scripts, RandomKillsTest,
                         ::testing::Values(KillCase{"NATURAL", 11},
                                           KillCase{"NATURAL", 12},
                                           KillCase{"GAZE_LOCKED", 13},
                                           KillCase{"PAPER", 14}),
                         [](const ::testing::TestParamInfo<KillCase>& info) {
                           return std::string(info.param.mode) + "_" +
                                  std::to_string(info.param.seed);
                         });

}  // namespace
}  // namespace headeye::testing
