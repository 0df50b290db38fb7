// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// examples/python/live_client.py (Debian's python3-grpcio) against the real
// server (a free loopback port): the same LiveInputs give, frame for frame
// and value for value, what `headeye live --local --format jsonl` prints;
// its own small game runs; a refused input exits 1 naming the field.

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "nlohmann/json.hpp"
#include "tests/support/programs.h"
#include "tests/support/temp_dir.h"

namespace headeye::testing {
namespace {

using ::testing::HasSubstr;

constexpr char kSession[] =
    R"({"add": [{"id": 7, "start_s": 0, "script": {"fps": 30, "mode": "SYNTHESIS_MODE_NATURAL", "blinks": true, "seed": "3"}}], "events": [{"id": 7, "target": {"onset_s": 0.1, "yaw_deg": 30}}], "advance_to_s": 0.3}
{"add": [{"id": 8, "start_s": 0.35, "script": {"fps": 20, "mode": "SYNTHESIS_MODE_PAPER", "blinks": true}}], "events": [{"id": 8, "target": {"onset_s": 0.0, "yaw_deg": -20, "pitch_deg": 5}}], "advance_to_s": 0.5}
{"events": [{"id": 7, "target": {"onset_s": 0.8, "yaw_deg": -10, "pitch_deg": -5, "display_time_s": 1}}], "advance_to_s": 0.75}
{"remove": [8], "advance_to_s": 3.0}
)";

SubprocessResult Python(const std::vector<std::string>& args) {
  std::vector<std::string> argv = {"/usr/bin/python3", HEADEYE_PYTHON_LIVE};
  argv.insert(argv.end(), args.begin(), args.end());
  SubprocessOptions options;
  options.env = {{"HEADEYE_PYTHON_STUBS", HEADEYE_PYTHON_STUBS}};
  return RunSubprocess(argv, options);
}

std::vector<nlohmann::json> Lines(const std::string& text) {
  std::vector<nlohmann::json> out;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty()) out.push_back(nlohmann::json::parse(line));
  }
  return out;
}

TEST(PythonLiveTest, SameFramesAsTheCli) {
  TempDir dir;
  const std::string input = dir.File("session.jsonl");
  std::ofstream(input) << kSession;
  ServerProcess server;
  ASSERT_TRUE(server.Start());
  const SubprocessResult python =
      Python({"--target", server.target(), "--input", input});
  ASSERT_TRUE(python.ok()) << python.Describe();
  SubprocessOptions options;
  options.stdin_data = kSession;
  const SubprocessResult cli =
      RunHeadeye({"live", "-", "--local", "--format", "jsonl"}, options);
  ASSERT_TRUE(cli.ok()) << cli.Describe();
  const std::vector<nlohmann::json> a = Lines(python.stdout_text);
  const std::vector<nlohmann::json> b = Lines(cli.stdout_text);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.size(), 100u);  // 7: frames 0..90; 8: 0.35 s to 0.75 s.
  for (size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i], b[i]) << "line " << i + 1;
  }
}

TEST(PythonLiveTest, ItsGameRunsAndARefusalNamesTheField) {
  ServerProcess server;
  ASSERT_TRUE(server.Start());
  const SubprocessResult game =
      Python({"--target", server.target(), "--npcs", "5", "--seconds", "1"});
  ASSERT_TRUE(game.ok()) << game.Describe();
  EXPECT_EQ(Lines(game.stdout_text).size(), 5u * 61);
  TempDir dir;
  const std::string input = dir.File("bad.jsonl");
  std::ofstream(input) << R"({"advance_to_s": 1})"
                       << "\n";
  const SubprocessResult bad =
      Python({"--target", server.target(), "--input", input});
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_THAT(bad.stderr_text, HasSubstr("INVALID_ARGUMENT"));
  EXPECT_THAT(bad.stderr_text, HasSubstr("[field add]"));
}

}  // namespace
}  // namespace headeye::testing
