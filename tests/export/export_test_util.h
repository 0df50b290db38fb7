// Copyright 2026 The headeye Authors.
//
// Helpers of the export suites: a scratch directory per test, running the
// real `headeye` binary, a headeye-server and the consumer tools (node,
// blender) as child processes (tests/support/subprocess.h), and the
// reference frames the files must reproduce.

#ifndef HEADEYE_TESTS_EXPORT_EXPORT_TEST_UTIL_H_
#define HEADEYE_TESTS_EXPORT_EXPORT_TEST_UTIL_H_

#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "gtest/gtest.h"
#include "headeye/model/frame.h"
#include "headeye/model/plan.h"
#include "headeye/model/request.h"
#include "tests/support/subprocess.h"

namespace headeye::testing {

// Paths fixed at configure time (tests/export/CMakeLists.txt).
inline constexpr char kHeadeyeBinary[] = HEADEYE_BIN;
inline constexpr char kServerBinary[] = HEADEYE_SERVER_BIN;
inline constexpr char kToolsDir[] = HEADEYE_TOOLS_DIR;
inline constexpr char kExportTestDir[] = HEADEYE_EXPORT_TEST_DIR;

// A fresh directory under the test's temporary directory, removed when the
// object goes out of scope.
class ScratchDir {
 public:
  ScratchDir() {
    std::string pattern = ::testing::TempDir() + "headeye_export_XXXXXX";
    if (mkdtemp(pattern.data()) != nullptr) path_ = pattern;
  }
  ~ScratchDir() {
    std::error_code ignored;
    if (!path_.empty()) std::filesystem::remove_all(path_, ignored);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  bool ok() const { return !path_.empty(); }
  std::string File(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

inline std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// Runs `argv` to completion (no shell; stdin is /dev/null; at most 120 s)
// with `env` added to the environment.
inline SubprocessResult RunTool(
    const std::vector<std::string>& argv,
    const std::map<std::string, std::string>& env = {}) {
  SubprocessOptions options;
  options.env = env;
  options.timeout = std::chrono::seconds(120);
  return RunSubprocess(argv, options);
}

// A headeye-server on a free loopback port (--listen 127.0.0.1:0, the port
// read from --port-file), stopped when the object goes out of scope.
class TestServer {
 public:
  explicit TestServer(const std::string& port_file) {
    if (!process_.Start({kServerBinary, "--listen=127.0.0.1:0",
                         "--port-file=" + port_file, "--log-level=warn"})) {
      return;
    }
    const auto deadline =
        std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (std::chrono::steady_clock::now() < deadline && process_.running()) {
      const std::string port = ReadFile(port_file);
      if (!port.empty() && port.back() == '\n') {
        target_ = "127.0.0.1:" + port.substr(0, port.size() - 1);
        return;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }

  // "127.0.0.1:PORT" once serving; empty if the server did not come up.
  const std::string& target() const { return target_; }
  std::string Log() { return process_.StderrSoFar(); }

 private:
  Subprocess process_;
  std::string target_;
};

// The first executable called `name` on PATH, or empty.
inline std::string FindOnPath(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path == nullptr ? "" : path);
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    const std::string candidate = (dir.empty() ? "." : dir) + "/" + name;
    if (access(candidate.c_str(), X_OK) == 0) return candidate;
  }
  return "";
}

// One request of the export suites, with the flags that ask for it.
struct ExportCase {
  const char* name;
  double angle_deg;
  double display_time_s;
  double fps;
  SynthesisMode mode;
  uint32_t start_frame;

  GazeRequest Request() const {
    GazeRequest r;
    r.angle_deg = angle_deg;
    r.display_time_s = display_time_s;
    r.fps = fps;
    r.mode = mode;
    return r;
  }
  std::vector<std::string> Flags() const {
    std::ostringstream angle, time, rate;
    angle.precision(17);
    time.precision(17);
    rate.precision(17);
    angle << angle_deg;
    time << display_time_s;
    rate << fps;
    return {"--local",
            "--angle=" + angle.str(),
            "--display-time=" + time.str(),
            "--fps=" + rate.str(),
            std::string("--mode=") +
                (mode == SynthesisMode::kPaper ? "paper" : "gaze_locked"),
            "--start-frame=" + std::to_string(start_frame)};
  }
};

// Names the case in test output (instead of its bytes).
inline void PrintTo(const ExportCase& c, std::ostream* os) { *os << c.name; }

// The frames [start_frame, N) of the case, from the model in-process: what
// every exported file must decode to.
inline std::vector<Frame> ReferenceFrames(const ExportCase& c) {
  std::vector<Frame> frames;
  absl::StatusOr<GazePlan> plan = MakeGazePlan(c.Request());
  EXPECT_TRUE(plan.ok()) << plan.status();
  if (!plan.ok()) return frames;
  for (uint32_t i = c.start_frame; i < plan->frame_count; ++i) {
    frames.push_back(EvaluateFrame(*plan, i));
  }
  return frames;
}

}  // namespace headeye::testing

#endif  // HEADEYE_TESTS_EXPORT_EXPORT_TEST_UTIL_H_
