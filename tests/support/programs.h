// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// The project's programs as the suites run them: headeye-server in a child
// process on a free loopback port (the one launcher every suite uses), and
// the headeye CLI run to completion. Their paths come from the build
// (tests/CMakeLists.txt defines HEADEYE_SERVER_PATH and HEADEYE_CLI_PATH for
// every test).

#ifndef HEADEYE_TESTS_SUPPORT_PROGRAMS_H_
#define HEADEYE_TESTS_SUPPORT_PROGRAMS_H_

#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "grpcpp/grpcpp.h"
#include "gtest/gtest.h"
#include "headeye/v1/headeye.grpc.pb.h"
#include "tests/support/subprocess.h"
#include "tests/support/temp_dir.h"

#ifndef HEADEYE_SERVER_PATH
#error "HEADEYE_SERVER_PATH must name the headeye-server binary under test"
#endif
#ifndef HEADEYE_CLI_PATH
#error "HEADEYE_CLI_PATH must name the headeye binary under test"
#endif

namespace headeye::testing {

// How much slower than a release build the binaries under test run: 1, or
// HEADEYE_TEST_TIME_SCALE (an integer >= 1) where the sanitizer test
// presets set it. Tests whose assertion is about a duration the server
// must keep to (a shutdown grace that streams finish within) scale that
// duration by it rather than fail on the sanitizers' slowdown.
inline int TestTimeScale() {
  const char* text = std::getenv("HEADEYE_TEST_TIME_SCALE");
  const int scale = text != nullptr ? std::atoi(text) : 1;
  return std::max(scale, 1);
}

// Whether the binaries under test allocate through a sanitizer, so that
// resident-memory bounds made for the release build do not hold: ASan
// keeps freed blocks in its quarantine (up to 256 MB) and TSan shadows
// every byte the process touches, gRPC's buffers included. Tests of a
// memory bound keep running there with a looser bound that still shows
// what they are about.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
inline constexpr bool kSanitizedAllocator = true;
#else
inline constexpr bool kSanitizedAllocator = false;
#endif

inline constexpr char kServerPath[] = HEADEYE_SERVER_PATH;
inline constexpr char kCliPath[] = HEADEYE_CLI_PATH;

// Runs `headeye ARGS...` to completion with stdin at /dev/null (or
// `options.stdin_data`), for at most options.timeout (60 s by default).
inline SubprocessResult RunHeadeye(const std::vector<std::string>& args,
                                   SubprocessOptions options = {}) {
  std::vector<std::string> argv = {kCliPath};
  argv.insert(argv.end(), args.begin(), args.end());
  return RunSubprocess(argv, options);
}

// Where two program outputs first differ ("line 12: 'a' vs 'b'", or the
// line counts), for a readable failure instead of megabytes of text.
inline std::string FirstDifference(const std::string& a, const std::string& b) {
  const std::vector<std::string> la = SplitLines(a), lb = SplitLines(b);
  for (size_t i = 0; i < std::min(la.size(), lb.size()); ++i) {
    if (la[i] != lb[i]) {
      return "line " + std::to_string(i + 1) + ": '" + la[i] + "' vs '" +
             lb[i] + "'";
    }
  }
  return "line counts " + std::to_string(la.size()) + " vs " +
         std::to_string(lb.size());
}

// headeye-server in a child process. Start() binds 127.0.0.1:0 (or a given
// port) and learns the port from --port-file, so suites running in parallel
// never collide. The destructor kills it (SIGKILL) if it still runs.
class ServerProcess {
 public:
  ServerProcess() = default;
  ~ServerProcess() { Stop(SIGKILL); }
  ServerProcess(const ServerProcess&) = delete;
  ServerProcess& operator=(const ServerProcess&) = delete;

  // Starts the server with `extra_flags` and waits until it serves (the
  // port file appears). Returns false, with a test failure, otherwise.
  bool Start(const std::vector<std::string>& extra_flags = {}, int port = 0) {
    const std::string port_file = dir_.File("port");
    std::remove(port_file.c_str());
    std::vector<std::string> argv = {
        kServerPath, "--listen=127.0.0.1:" + std::to_string(port),
        "--port-file=" + port_file};
    argv.insert(argv.end(), extra_flags.begin(), extra_flags.end());
    process_ = std::make_unique<Subprocess>();
    if (!process_->Start(argv)) {
      ADD_FAILURE() << "cannot start headeye-server: "
                    << process_->spawn_error();
      return false;
    }
    const auto deadline =
        std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (std::chrono::steady_clock::now() < deadline) {
      const std::string text = ReadFile(port_file);
      if (!text.empty() && text.back() == '\n') {
        port_ = std::stoi(text);
        return true;
      }
      if (!process_->running()) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    ADD_FAILURE() << "headeye-server did not start; stderr: "
                  << process_->StderrSoFar();
    return false;
  }

  bool running() const { return process_ && process_->running(); }
  int port() const { return port_; }
  // "127.0.0.1:PORT" once serving.
  std::string target() const { return "127.0.0.1:" + std::to_string(port_); }
  Subprocess& process() { return *process_; }
  std::string Log() { return process_ ? process_->StderrSoFar() : ""; }

  // Sends `signal` and waits for the exit; returns how it ended. A
  // sanitizer report in the server's stderr (a sanitized build stops the
  // server at the first) is a test failure here, with the report, rather
  // than only a call that fails somewhere else without saying why.
  SubprocessResult Stop(int signal, std::chrono::milliseconds timeout =
                                        std::chrono::milliseconds(30000)) {
    if (!process_) return {};
    process_->Kill(signal);
    SubprocessResult result = process_->Wait(timeout);
    process_.reset();
    for (const char* report :
         {"WARNING: ThreadSanitizer", "ERROR: AddressSanitizer",
          "ERROR: LeakSanitizer", ": runtime error: "}) {
      if (result.stderr_text.find(report) != std::string::npos) {
        ADD_FAILURE() << "headeye-server reported \"" << report
                      << "\"; its stderr:\n"
                      << result.stderr_text;
        break;
      }
    }
    return result;
  }

  // A new channel (its own connection) to the server.
  std::shared_ptr<grpc::Channel> NewChannel(
      const grpc::ChannelArguments& args = {}) const {
    return grpc::CreateCustomChannel(target(),
                                     grpc::InsecureChannelCredentials(), args);
  }
  std::unique_ptr<v1::HeadEyeService::Stub> NewStub() const {
    return v1::HeadEyeService::NewStub(NewChannel());
  }

 private:
  TempDir dir_;
  std::unique_ptr<Subprocess> process_;
  int port_ = 0;
};

}  // namespace headeye::testing

#endif  // HEADEYE_TESTS_SUPPORT_PROGRAMS_H_
