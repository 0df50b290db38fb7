// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// Helpers for the server suites on top of tests/support/programs.h: a suite
// sharing one real server, reading whole streams, requests, the warn line of
// a failed call.

#ifndef HEADEYE_TESTS_SERVER_SERVER_TEST_UTIL_H_
#define HEADEYE_TESTS_SERVER_SERVER_TEST_UTIL_H_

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
#include "tests/support/programs.h"

namespace headeye::testing {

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
    // Reflection on: ServiceTest lists the methods as a generic tool does.
    ASSERT_TRUE(server_->Start({"--reflection"}));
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

#endif  // HEADEYE_TESTS_SERVER_SERVER_TEST_UTIL_H_
