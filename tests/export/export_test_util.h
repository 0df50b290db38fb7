// Copyright 2026 The headeye Authors.
//
// Helpers of the export suites: a scratch directory per test, running the
// real `headeye` binary and the consumer tools (node, blender) as child
// processes, and the reference frames the files must reproduce.

#ifndef HEADEYE_TESTS_EXPORT_EXPORT_TEST_UTIL_H_
#define HEADEYE_TESTS_EXPORT_EXPORT_TEST_UTIL_H_

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "gtest/gtest.h"
#include "headeye/model/frame.h"
#include "headeye/model/plan.h"
#include "headeye/model/request.h"

namespace headeye::testing {

// Paths fixed at configure time (tests/export/CMakeLists.txt).
inline constexpr char kHeadeyeBinary[] = HEADEYE_BIN;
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

struct CommandResult {
  int exit_code = -1;  // The child's exit status; -1 if it did not exit.
  std::string stdout_text;
  std::string stderr_text;
};

inline std::string ShellQuote(const std::string& arg) {
  std::string quoted = "'";
  for (char c : arg) {
    if (c == '\'') {
      quoted += "'\\''";
    } else {
      quoted += c;
    }
  }
  return quoted + "'";
}

inline std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// Runs `argv` (no shell expansion of the arguments; stdin is /dev/null) and
// collects its exit code, standard output and standard error.
inline CommandResult RunCommand(const std::vector<std::string>& argv,
                                const std::string& scratch_file_prefix) {
  std::string command;
  for (const std::string& arg : argv) command += ShellQuote(arg) + " ";
  const std::string err_path = scratch_file_prefix + ".stderr";
  command += "</dev/null 2>" + ShellQuote(err_path);
  CommandResult result;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return result;
  char buffer[1 << 14];
  size_t n;
  while ((n = fread(buffer, 1, sizeof(buffer), pipe)) > 0) {
    result.stdout_text.append(buffer, n);
  }
  const int status = pclose(pipe);
  if (status != -1 && WIFEXITED(status)) result.exit_code = WEXITSTATUS(status);
  result.stderr_text = ReadFile(err_path);
  std::remove(err_path.c_str());
  return result;
}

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
