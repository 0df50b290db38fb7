// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// The real binary under hostile conditions: a descriptor flood (the server
// accepts again once descriptors come back), the descriptor limit raised at
// start, the drain window after SIGTERM (health NOT_SERVING while calls are
// still served, then refused), and TLS certificates rotated without a
// restart.

#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <memory>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "gmock/gmock.h"
#include "grpc/health/v1/health.grpc.pb.h"
#include "gtest/gtest.h"
#include "tests/server/hardening_test_util.h"
#include "tests/server/server_test_util.h"

namespace headeye::testing {
namespace {

using grpc::health::v1::HealthCheckResponse;
using std::chrono::milliseconds;
using std::chrono::seconds;
using ::testing::HasSubstr;

int OpenDescriptors(pid_t pid) {
  int count = 0;
  std::error_code ignored;
  for (auto it = std::filesystem::directory_iterator(
           "/proc/" + std::to_string(pid) + "/fd", ignored);
       it != std::filesystem::directory_iterator(); it.increment(ignored)) {
    ++count;
  }
  return count;
}

// "Max open files" of /proc/PID/limits: {soft, hard}, -1 for unlimited.
std::pair<long, long> OpenFilesLimit(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/limits");
  std::string line;
  static const std::regex kLine(R"(Max open files\s+(\S+)\s+(\S+))");
  while (std::getline(in, line)) {
    std::smatch m;
    if (std::regex_search(line, m, kLine)) {
      const auto value = [](const std::string& v) {
        return v == "unlimited" ? -1L : std::stol(v);
      };
      return {value(m[1]), value(m[2])};
    }
  }
  return {0, 0};
}

grpc::Status PlanOnNewConnection(const ServerProcess& server,
                                 milliseconds deadline) {
  grpc::ChannelArguments args;
  args.SetInt(GRPC_ARG_USE_LOCAL_SUBCHANNEL_POOL, 1);
  auto stub = v1::HeadEyeService::NewStub(server.NewChannel(args));
  grpc::ClientContext context;
  context.set_deadline(In(deadline));
  v1::GazePlan plan;
  return stub->Plan(&context, MakeRequest(20, 1, 60), &plan);
}

// Every connection the server's accept loop hands to gRPC has Nagle off, as
// gRPC's own listener would have it: read from the server process's socket
// itself (pidfd_getfd), the one whose peer is this test's connection.
TEST(HostileServerTest, AcceptedConnectionsHaveNagleOff) {
  ServerProcess server;
  ASSERT_TRUE(server.Start());
  const int client = socket(AF_INET, SOCK_STREAM, 0);
  ASSERT_GE(client, 0);
  sockaddr_in to = {};
  to.sin_family = AF_INET;
  to.sin_port = htons(static_cast<uint16_t>(server.port()));
  to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(connect(client, reinterpret_cast<sockaddr*>(&to), sizeof(to)), 0);
  sockaddr_in mine = {};
  socklen_t length = sizeof(mine);
  ASSERT_EQ(getsockname(client, reinterpret_cast<sockaddr*>(&mine), &length),
            0);
  const pid_t pid = server.process().pid();
  const int pidfd = static_cast<int>(syscall(SYS_pidfd_open, pid, 0));
  if (pidfd < 0) {
    close(client);
    GTEST_SKIP() << "pidfd_open: " << strerror(errno);
  }
  int found = -1;
  const auto deadline = std::chrono::steady_clock::now() + seconds(5);
  while (found < 0 && std::chrono::steady_clock::now() < deadline) {
    for (const auto& entry : std::filesystem::directory_iterator(
             "/proc/" + std::to_string(pid) + "/fd")) {
      const int target = std::stoi(entry.path().filename().string());
      const int fd =
          static_cast<int>(syscall(SYS_pidfd_getfd, pidfd, target, 0));
      if (fd < 0) {
        if (errno == EPERM || errno == ENOSYS) {
          close(pidfd);
          close(client);
          GTEST_SKIP() << "pidfd_getfd: " << strerror(errno);
        }
        continue;
      }
      sockaddr_in peer = {};
      socklen_t peer_length = sizeof(peer);
      if (getpeername(fd, reinterpret_cast<sockaddr*>(&peer), &peer_length) ==
              0 &&
          peer.sin_family == AF_INET && peer.sin_port == mine.sin_port) {
        int nodelay = 0;
        socklen_t size = sizeof(nodelay);
        ASSERT_EQ(getsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &nodelay, &size), 0);
        found = nodelay;
      }
      close(fd);
    }
    if (found < 0) std::this_thread::sleep_for(milliseconds(20));
  }
  close(pidfd);
  close(client);
  EXPECT_EQ(found, 1) << "-1: the server's socket of this connection was "
                         "not found";
}

TEST(HostileServerTest, DescriptorLimitRaisedToTheHardLimitAtStart) {
  ServerProcess server;
  ASSERT_TRUE(server.Start());
  const auto [soft, hard] = OpenFilesLimit(server.process().pid());
  EXPECT_EQ(soft, hard);
  EXPECT_TRUE(
      server.process().WaitForStderr("open_files_limit=", milliseconds(5000)));
}

// More connections than the server has descriptors: accept() fails with
// EMFILE while they are held; once they close, a new connection is served
// within 2 s (gRPC 1.51's own listener never accepted again).
// The value of the sample `name` (no labels) at the /metrics address the
// start-up line in `log` names; -1 when absent.
double ScrapeSample(const std::string& log, const std::string& name) {
  std::smatch match;
  if (!std::regex_search(
          log, match,
          std::regex(R"(metrics: (http://127\.0\.0\.1:\d+/metrics))"))) {
    return -1;
  }
  const SubprocessResult result = RunSubprocess(
      {"/usr/bin/python3", "-c",
       "import sys, urllib.request; "
       "sys.stdout.write(urllib.request.urlopen(sys.argv[1]).read().decode())",
       match[1]});
  for (const std::string& line : SplitLines(result.stdout_text)) {
    if (line.rfind(name + " ", 0) == 0)
      return std::stod(line.substr(name.size()));
  }
  return -1;
}

TEST(HostileServerTest, AcceptsAgainWithinTwoSecondsOfDescriptorsReturning) {
  ServerProcess server;
  ASSERT_TRUE(server.Start({"--metrics_listen=127.0.0.1:0"}));
  ASSERT_TRUE(server.process().WaitForStderr("/metrics;", milliseconds(5000)));
  const pid_t pid = server.process().pid();
  ASSERT_TRUE(PlanOnNewConnection(server, milliseconds(5000)).ok());
  const int open = OpenDescriptors(pid);
  const int limit = open + 40;
  const SubprocessResult lowered = RunSubprocess(
      {"prlimit", "--pid", std::to_string(pid),
       "--nofile=" + std::to_string(limit) + ":" + std::to_string(limit)});
  ASSERT_TRUE(lowered.ok()) << lowered.Describe();

  std::vector<std::unique_ptr<RawHttp2Connection>> flood;
  for (int i = 0; i < 120; ++i) {
    flood.push_back(std::make_unique<RawHttp2Connection>(server.port()));
    ASSERT_TRUE(flood.back()->connected()) << i;
    flood.back()->SendPreface();
  }
  ASSERT_TRUE(server.process().WaitForStderr("accept: Too many open files",
                                             milliseconds(10000)))
      << server.Log();
  EXPECT_GE(OpenDescriptors(pid), limit - 2);
  // While exhausted, a new connection waits in the backlog.
  EXPECT_FALSE(PlanOnNewConnection(server, milliseconds(500)).ok());

  flood.clear();
  const auto back = std::chrono::steady_clock::now();
  grpc::Status status;
  while (std::chrono::steady_clock::now() - back < milliseconds(2000)) {
    status = PlanOnNewConnection(server, milliseconds(500));
    if (status.ok()) break;
  }
  const auto took = std::chrono::steady_clock::now() - back;
  EXPECT_TRUE(status.ok()) << status.error_message() << "\n" << server.Log();
  EXPECT_LT(took, milliseconds(2000));
  // And the listener stays up: many connections in a row.
  for (int i = 0; i < 20; ++i) {
    EXPECT_TRUE(PlanOnNewConnection(server, milliseconds(3000)).ok()) << i;
  }
  const std::string log = server.Log();
  EXPECT_GT(ScrapeSample(log, "headeye_accept_postponed_total"), 0);
  EXPECT_GE(ScrapeSample(log, "headeye_connections_accepted_total"), 20 + 1);
  const SubprocessResult exit = server.Stop(SIGTERM);
  EXPECT_TRUE(exit.ok()) << exit.Describe();
  EXPECT_THAT(exit.stderr_text,
              ::testing::ContainsRegex(
                  "[1-9][0-9]* accepts postponed for want of a descriptor"));
}

// A stream read slowly, so the server has a call in flight.
struct SlowStream {
  explicit SlowStream(const ServerProcess& server) {
    grpc::ChannelArguments args;
    args.SetInt(GRPC_ARG_HTTP2_BDP_PROBE, 0);
    args.SetInt(GRPC_ARG_USE_LOCAL_SUBCHANNEL_POOL, 1);
    stub = v1::HeadEyeService::NewStub(server.NewChannel(args));
    context.set_deadline(In(milliseconds(60000)));
    reader = stub->Synthesize(&context, MakeRequest(30, 60, 1000));
    v1::HeadEyeFrame frame;
    started = reader->Read(&frame);
  }
  ~SlowStream() { context.TryCancel(); }
  std::unique_ptr<v1::HeadEyeService::Stub> stub;
  grpc::ClientContext context;
  std::unique_ptr<grpc::ClientReader<v1::HeadEyeFrame>> reader;
  bool started = false;
};

TEST(HostileServerTest, DrainWindowSaysNotServingFirstAndStillServes) {
  ServerProcess server;
  ASSERT_TRUE(server.Start({"--drain_window=3s", "--shutdown_grace=1s"}));
  auto health = grpc::health::v1::Health::NewStub(server.NewChannel());
  grpc::ClientContext watch_context;
  watch_context.set_deadline(In(milliseconds(30000)));
  auto watch =
      health->Watch(&watch_context, grpc::health::v1::HealthCheckRequest());
  HealthCheckResponse update;
  ASSERT_TRUE(watch->Read(&update));
  ASSERT_EQ(update.status(), HealthCheckResponse::SERVING);
  SlowStream held(server);
  ASSERT_TRUE(held.started);

  const auto signal_time = std::chrono::steady_clock::now();
  server.process().Kill(SIGTERM);
  ASSERT_TRUE(watch->Read(&update));
  EXPECT_EQ(update.status(), HealthCheckResponse::NOT_SERVING);
  EXPECT_LT(std::chrono::steady_clock::now() - signal_time, milliseconds(1000));
  // A health check on a new connection says so too, and calls on new
  // connections are still served inside the window.
  {
    grpc::ChannelArguments args;
    args.SetInt(GRPC_ARG_USE_LOCAL_SUBCHANNEL_POOL, 1);
    auto probe = grpc::health::v1::Health::NewStub(server.NewChannel(args));
    grpc::ClientContext context;
    context.set_deadline(In(milliseconds(2000)));
    HealthCheckResponse response;
    ASSERT_TRUE(
        probe
            ->Check(&context, grpc::health::v1::HealthCheckRequest(), &response)
            .ok());
    EXPECT_EQ(response.status(), HealthCheckResponse::NOT_SERVING);
  }
  std::this_thread::sleep_for(milliseconds(500));
  EXPECT_TRUE(PlanOnNewConnection(server, milliseconds(1000)).ok());
  EXPECT_THAT(server.Log(), HasSubstr("draining: health NOT_SERVING"));
  // After the window: refused.
  ASSERT_TRUE(server.process().WaitForStderr("stopping:", milliseconds(5000)));
  EXPECT_GE(std::chrono::steady_clock::now() - signal_time, milliseconds(2900));
  std::this_thread::sleep_for(milliseconds(200));
  EXPECT_FALSE(PlanOnNewConnection(server, milliseconds(1000)).ok());
  const SubprocessResult exit = server.Stop(0, milliseconds(10000));
  EXPECT_TRUE(exit.ok()) << exit.Describe();
}

TEST(HostileServerTest, IdleServerEndsTheDrainWindowEarly) {
  ServerProcess server;
  ASSERT_TRUE(server.Start());  // --drain_window=5s by default.
  const auto start = std::chrono::steady_clock::now();
  const SubprocessResult exit = server.Stop(SIGTERM);
  EXPECT_TRUE(exit.ok()) << exit.Describe();
  EXPECT_LT(std::chrono::steady_clock::now() - start, milliseconds(2500));
  EXPECT_THAT(exit.stderr_text, HasSubstr("draining:"));
}

bool OpenSsl(const std::vector<std::string>& args) {
  std::vector<std::string> argv = {"openssl"};
  argv.insert(argv.end(), args.begin(), args.end());
  const SubprocessResult result = RunSubprocess(argv);
  EXPECT_TRUE(result.ok()) << result.Describe();
  return result.ok();
}

// A self-signed certificate for 127.0.0.1 as `name`.pem and `name`.key.
bool SelfSigned(const TempDir& dir, const std::string& name) {
  return OpenSsl({"req", "-x509", "-newkey", "rsa:2048", "-nodes", "-keyout",
                  dir.File(name + ".key"), "-out", dir.File(name + ".pem"),
                  "-days", "2", "-subj", "/CN=" + name, "-addext",
                  "subjectAltName=IP:127.0.0.1"});
}

bool TlsPlan(int port, const std::string& ca_pem) {
  grpc::SslCredentialsOptions ssl;
  ssl.pem_root_certs = ca_pem;
  grpc::ChannelArguments args;
  args.SetInt(GRPC_ARG_USE_LOCAL_SUBCHANNEL_POOL, 1);
  auto stub = v1::HeadEyeService::NewStub(grpc::CreateCustomChannel(
      "127.0.0.1:" + std::to_string(port), grpc::SslCredentials(ssl), args));
  grpc::ClientContext context;
  context.set_deadline(In(milliseconds(3000)));
  v1::GazePlan plan;
  return stub->Plan(&context, MakeRequest(20, 1, 60), &plan).ok();
}

TEST(HostileServerTest, RotatedCertificateIsServedWithoutARestart) {
  TempDir dir;
  ASSERT_TRUE(SelfSigned(dir, "old") && SelfSigned(dir, "new"));
  std::filesystem::copy_file(dir.File("old.pem"), dir.File("cert.pem"));
  std::filesystem::copy_file(dir.File("old.key"), dir.File("key.pem"));
  ServerProcess server;
  ASSERT_TRUE(server.Start({"--tls_cert=" + dir.File("cert.pem"),
                            "--tls_key=" + dir.File("key.pem"),
                            "--tls_reload_interval=1s"}));
  const std::string old_ca = ReadFile(dir.File("old.pem"));
  const std::string new_ca = ReadFile(dir.File("new.pem"));
  ASSERT_TRUE(TlsPlan(server.port(), old_ca));
  EXPECT_FALSE(TlsPlan(server.port(), new_ca));
  // Rotate both files by rename, as a secret mount or cert-manager does.
  std::filesystem::copy_file(dir.File("new.pem"), dir.File("cert.pem.tmp"));
  std::filesystem::copy_file(dir.File("new.key"), dir.File("key.pem.tmp"));
  std::filesystem::rename(dir.File("key.pem.tmp"), dir.File("key.pem"));
  std::filesystem::rename(dir.File("cert.pem.tmp"), dir.File("cert.pem"));
  bool rotated = false;
  for (int i = 0; i < 40 && !rotated; ++i) {
    std::this_thread::sleep_for(milliseconds(250));
    rotated = TlsPlan(server.port(), new_ca);
  }
  EXPECT_TRUE(rotated);
  EXPECT_FALSE(TlsPlan(server.port(), old_ca));
  EXPECT_TRUE(server.running());
  const SubprocessResult exit = server.Stop(SIGTERM);
  EXPECT_TRUE(exit.ok()) << exit.Describe();
}

}  // namespace
}  // namespace headeye::testing
