// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// `headeye live` through the binaries: the same JSONL input gives the same
// CSV in-process and on a real server (a free loopback port), and the same
// frames as SynthesizeScript of the script each character amounts to (via
// `headeye script`); JSONL output carries the id; --out DIR writes one CSV
// a character; a bad line is refused naming its line and field, with the
// frames written before it kept.

#include <algorithm>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/support/programs.h"
#include "tests/support/temp_dir.h"

namespace headeye {
namespace {

using ::testing::HasSubstr;
using testing::RunHeadeye;
using testing::ServerProcess;
using testing::SubprocessOptions;
using testing::SubprocessResult;

constexpr char kSession[] =
    R"({"add": [{"id": 7, "start_s": 0, "script": {"fps": 30, "mode": "SYNTHESIS_MODE_NATURAL", "blinks": true, "seed": "3"}}], "events": [{"id": 7, "target": {"onset_s": 0.1, "yaw_deg": 30}}], "advance_to_s": 0.3}

{"add": [{"id": 8, "start_s": 0.35, "script": {"fps": 20, "mode": "SYNTHESIS_MODE_PAPER"}}], "events": [{"id": 8, "target": {"onset_s": 0.0, "yaw_deg": -20, "pitch_deg": 5}}], "advance_to_s": 0.5}
{"events": [{"id": 7, "target": {"onset_s": 0.8, "yaw_deg": -10, "pitch_deg": -5, "display_time_s": 1}}], "advance_to_s": 0.75}
{"advance_to_s": 2.5}
)";

SubprocessResult Live(const std::vector<std::string>& args,
                      const std::string& input) {
  SubprocessOptions options;
  options.stdin_data = input;
  std::vector<std::string> argv = {"live", "-"};
  argv.insert(argv.end(), args.begin(), args.end());
  return RunHeadeye(argv, options);
}

// The rows of `csv` (with its id column) for `id`, without the id.
std::string RowsOf(const std::string& csv, const std::string& id) {
  std::istringstream in(csv);
  std::string line, out;
  std::getline(in, line);  // Header.
  while (std::getline(in, line)) {
    if (line.rfind(id + ",", 0) == 0) out += line.substr(id.size() + 1) + "\n";
  }
  return out;
}

TEST(CliLiveTest, LocalEqualsRemoteEqualsTheScripts) {
  const SubprocessResult local = Live({"--local"}, kSession);
  ASSERT_EQ(local.exit_code, 0) << local.stderr_text;
  ServerProcess server;
  ASSERT_TRUE(server.Start());
  const SubprocessResult remote = Live({"--target", server.target()}, kSession);
  ASSERT_EQ(remote.exit_code, 0) << remote.stderr_text;
  EXPECT_EQ(local.stdout_text, remote.stdout_text)
      << testing::FirstDifference(local.stdout_text, remote.stdout_text);
  // Character 7: its script with both targets (display 0 as 2), an hour
  // long; 2.5 s at 30 fps is frames 0..75.
  const std::string script7 =
      R"({"fps": 30, "mode": "SYNTHESIS_MODE_NATURAL", "blinks": true, "seed": "3", "end_time_s": 3600, "targets": [{"onset_s": 0.1, "yaw_deg": 30, "display_time_s": 2}, {"onset_s": 0.8, "yaw_deg": -10, "pitch_deg": -5, "display_time_s": 1}]})";
  SubprocessOptions options;
  options.stdin_data = script7;
  const SubprocessResult frames7 =
      RunHeadeye({"script", "-", "--local"}, options);
  ASSERT_EQ(frames7.exit_code, 0) << frames7.stderr_text;
  std::istringstream in(frames7.stdout_text);
  std::string line, expected;
  std::getline(in, line);
  for (int i = 0; i <= 75 && std::getline(in, line); ++i)
    expected += line + "\n";
  EXPECT_EQ(RowsOf(local.stdout_text, "7"), expected)
      << testing::FirstDifference(RowsOf(local.stdout_text, "7"), expected);
}

TEST(CliLiveTest, JsonlCarriesTheIdAndOutWritesOneCsvACharacter) {
  const SubprocessResult jsonl =
      Live({"--local", "--format", "jsonl"}, kSession);
  ASSERT_EQ(jsonl.exit_code, 0) << jsonl.stderr_text;
  EXPECT_THAT(jsonl.stdout_text, HasSubstr("{\"id\":8,\"index\":0,"));
  testing::TempDir dir;
  const SubprocessResult files =
      Live({"--local", "--out", dir.path()}, kSession);
  ASSERT_EQ(files.exit_code, 0) << files.stderr_text;
  const SubprocessResult csv = Live({"--local"}, kSession);
  std::ifstream f7(dir.path() + "/7.csv");
  std::stringstream text;
  text << f7.rdbuf();
  std::string body = text.str();
  body = body.substr(body.find('\n') + 1);
  EXPECT_EQ(body, RowsOf(csv.stdout_text, "7"));
}

TEST(CliLiveTest, ABadLineIsRefusedNamingItAndTheFramesBeforeStay) {
  const std::string input =
      std::string(kSession).substr(0, std::string(kSession).find('\n') + 1) +
      R"({"advance_to_s": 0.2})" + "\n";
  const SubprocessResult r = Live({"--local"}, input);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.stderr_text, HasSubstr("line 2"));
  EXPECT_THAT(r.stderr_text, HasSubstr("advance_to_s"));
  EXPECT_THAT(r.stdout_text, HasSubstr("7,9,0.3,"));  // Frame 9 at 0.3 s.
  const SubprocessResult lax = Live({"--local"}, "{\"advance_to_s\": 1,}\n");
  EXPECT_EQ(lax.exit_code, 2);
  EXPECT_THAT(lax.stderr_text, HasSubstr("line 1"));
}

// The first `n` comma-separated fields of each line of `csv` after its
// header.
std::string Columns(const std::string& csv, int n) {
  std::istringstream in(csv);
  std::string line, out;
  std::getline(in, line);
  while (std::getline(in, line)) {
    size_t end = 0;
    for (int i = 0; i < n && end != std::string::npos; ++i) {
      end = line.find(',', end == 0 ? 0 : end + 1);
    }
    out += line.substr(0, end) + "\n";
  }
  return out;
}

// The example's conversation, its turns sent 1.5 s ahead or more: local =
// remote = `headeye behave` of the request it amounts to (the live CSV's
// columns are the first twelve of behave's).
TEST(CliLiveTest, TheConversationExampleIsItsBehaviour) {
  const std::string example =
      HEADEYE_SOURCE_DIR "/examples/behaviours/live-conversation.jsonl";
  const SubprocessResult local = RunHeadeye({"live", example, "--local"});
  ASSERT_EQ(local.exit_code, 0) << local.stderr_text;
  ServerProcess server;
  ASSERT_TRUE(server.Start());
  const SubprocessResult remote =
      RunHeadeye({"live", example, "--target", server.target()});
  ASSERT_EQ(remote.exit_code, 0) << remote.stderr_text;
  EXPECT_EQ(local.stdout_text, remote.stdout_text);
  SubprocessOptions options;
  options.stdin_data =
      R"({"script": {"fps": 60, "mode": "SYNTHESIS_MODE_NATURAL", "blinks": true, "seed": "2026", "end_time_s": 12}, "spans": [{"start_s": 0.5, "end_s": 12, "conversation": {"partner_eyes": {"x_m": 0.15, "y_m": 0.12, "z_m": 1.3}, "turns": [{"start_s": 0.5, "role": "ROLE_LISTENING"}, {"start_s": 3.0, "role": "ROLE_SPEAKING"}, {"start_s": 6.5, "role": "ROLE_LISTENING"}, {"start_s": 9.0, "role": "ROLE_SPEAKING"}]}}]})";
  const SubprocessResult behave =
      RunHeadeye({"behave", "-", "--local"}, options);
  ASSERT_EQ(behave.exit_code, 0) << behave.stderr_text;
  const std::string expected = Columns(behave.stdout_text, 12);
  ASSERT_EQ(std::count(expected.begin(), expected.end(), '\n'), 721);
  EXPECT_EQ(RowsOf(local.stdout_text, "7"), expected)
      << testing::FirstDifference(RowsOf(local.stdout_text, "7"), expected);
}

}  // namespace
}  // namespace headeye
