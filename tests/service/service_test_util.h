// Copyright 2026 The headeye Authors.
//
// Helpers for the service suites: a real headeye-server child process on a
// free loopback port, stubs and channels to it, temporary directories.

#ifndef HEADEYE_TESTS_SERVICE_SERVICE_TEST_UTIL_H_
#define HEADEYE_TESTS_SERVICE_SERVICE_TEST_UTIL_H_

#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "grpcpp/grpcpp.h"
#include "gtest/gtest.h"
#include "headeye/v1/headeye.grpc.pb.h"
#include "tests/support/subprocess.h"

namespace headeye::testing {

inline std::string ReadFileOrEmpty(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// A fresh directory under the test's temporary directory, removed (with
// its files) when the object goes.
class TempDir {
 public:
  TempDir() {
    std::string pattern = ::testing::TempDir() + "headeye_service_XXXXXX";
    if (mkdtemp(pattern.data()) != nullptr) path_ = pattern;
  }
  ~TempDir() {
    if (!path_.empty()) RunSubprocess({"rm", "-rf", path_});
  }
  const std::string& path() const { return path_; }
  std::string File(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

// headeye-server in a child process. Start() binds 127.0.0.1:0 (or a given
// port) and learns the port from --port_file, so suites running in
// parallel never collide.
class ServerProcess {
 public:
  ServerProcess() = default;
  ~ServerProcess() { Stop(SIGKILL); }

  // Starts the server with `extra_flags` and waits until it serves (the
  // port file appears). Returns false, with a test failure, otherwise.
  bool Start(const std::vector<std::string>& extra_flags = {}, int port = 0) {
    const std::string port_file = dir_.File("port");
    std::remove(port_file.c_str());
    std::vector<std::string> argv = {
        HEADEYE_SERVER_PATH, "--listen=127.0.0.1:" + std::to_string(port),
        "--port_file=" + port_file};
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
      const std::string text = ReadFileOrEmpty(port_file);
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

  int port() const { return port_; }
  std::string target() const { return "127.0.0.1:" + std::to_string(port_); }
  Subprocess& process() { return *process_; }
  std::string Log() { return process_ ? process_->StderrSoFar() : ""; }

  // Sends `signal` and waits for the exit; returns how it ended.
  SubprocessResult Stop(int signal, std::chrono::milliseconds timeout =
                                        std::chrono::milliseconds(30000)) {
    if (!process_) return {};
    process_->Kill(signal);
    SubprocessResult result = process_->Wait(timeout);
    process_.reset();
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

inline std::chrono::system_clock::time_point In(std::chrono::milliseconds d) {
  return std::chrono::system_clock::now() + d;
}

// A suite that shares one real server across its tests (the calls do not
// depend on each other or on the log): started once before the suite's
// first test, stopped after its last.
class SharedServerTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    server_ = new ServerProcess;
    ASSERT_TRUE(server_->Start());
  }
  static void TearDownTestSuite() {
    delete server_;
    server_ = nullptr;
  }
  inline static ServerProcess* server_ = nullptr;
};

// The frames of one call and how it ended.
struct StreamResult {
  std::vector<v1::HeadEyeFrame> frames;
  grpc::Status status;
  std::multimap<std::string, std::string> trailers;
};

inline StreamResult ReadStream(
    v1::HeadEyeService::Stub& stub, const v1::GazeRequest& request,
    std::chrono::milliseconds deadline = std::chrono::milliseconds(20000)) {
  StreamResult result;
  grpc::ClientContext context;
  context.set_deadline(In(deadline));
  auto reader = stub.Synthesize(&context, request);
  v1::HeadEyeFrame frame;
  while (reader->Read(&frame)) result.frames.push_back(frame);
  result.status = reader->Finish();
  for (const auto& [key, value] : context.GetServerTrailingMetadata()) {
    result.trailers.emplace(std::string(key.data(), key.size()),
                            std::string(value.data(), value.size()));
  }
  return result;
}

inline v1::GazeRequest MakeRequest(
    double angle, double display_time, double fps,
    v1::SynthesisMode mode = v1::SYNTHESIS_MODE_GAZE_LOCKED,
    uint32_t start_frame = 0) {
  v1::GazeRequest request;
  request.set_angle_deg(angle);
  request.set_display_time_s(display_time);
  request.set_fps(fps);
  request.set_mode(mode);
  request.set_start_frame(start_frame);
  return request;
}

// The server's warn line for a failed Synthesize, parsed: its code and how
// many frames it generated of how many. Waits up to `timeout` for it.
struct FailedStreamLine {
  std::string code;
  long generated = -1;
  long asked = -1;
};
inline std::optional<FailedStreamLine> WaitForFailedStream(
    ServerProcess& server, std::chrono::milliseconds timeout) {
  static const std::regex kLine(
      R"(Synthesize #\d+ .* failed: ([A-Z_]+): .*; (\d+) of (\d+) frames generated)");
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  do {
    const std::string log = server.Log();
    std::smatch match;
    if (std::regex_search(log, match, kLine)) {
      return FailedStreamLine{match[1], std::stol(match[2]),
                              std::stol(match[3])};
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  } while (std::chrono::steady_clock::now() < deadline);
  return std::nullopt;
}

}  // namespace headeye::testing

#endif  // HEADEYE_TESTS_SERVICE_SERVICE_TEST_UTIL_H_
