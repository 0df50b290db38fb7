// Copyright 2026 The headeye Authors.
//
// Running the built `headeye` binary (HEADEYE_CLI_PATH, set by CMake to
// $<TARGET_FILE:headeye>) from the CLI suites.

#ifndef HEADEYE_TESTS_CLI_RUN_HEADEYE_H_
#define HEADEYE_TESTS_CLI_RUN_HEADEYE_H_

#include <chrono>
#include <string>
#include <vector>

#include "tests/support/subprocess.h"

#ifndef HEADEYE_CLI_PATH
#error "HEADEYE_CLI_PATH must name the headeye binary under test"
#endif

namespace headeye::testing {

// The CSV header the issue specifies, written out here rather than taken
// from client/frame_writer.h.
inline constexpr char kHeader[] =
    "index,time_s,head_yaw_deg,eye_yaw_deg,gaze_yaw_deg,eye_phase,head_phase";

// Runs `headeye ARGS...` with stdin at /dev/null, for at most 60 s.
inline SubprocessResult RunHeadeye(const std::vector<std::string>& args) {
  std::vector<std::string> argv = {HEADEYE_CLI_PATH};
  argv.insert(argv.end(), args.begin(), args.end());
  SubprocessOptions options;
  options.timeout = std::chrono::seconds(60);
  return RunSubprocess(argv, options);
}

}  // namespace headeye::testing

#endif  // HEADEYE_TESTS_CLI_RUN_HEADEYE_H_
