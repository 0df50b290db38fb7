// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// `headeye behave` end to end: --expand writes the behaviour library's
// script, which `headeye script` reads back to the same frames behave
// writes; in-process and through a real server the same bytes in every
// frame format; bad requests exit 2 naming the JSON path; --plot draws an
// SVG with the turns marked and a PNG.

#include <string>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "headeye/behaviour/behaviour.h"
#include "proto/behaviour_wire.h"
#include "proto/strict_json.h"
#include "proto/wire.h"
#include "tests/support/programs.h"
#include "tests/support/temp_dir.h"

namespace headeye {
namespace {

using ::testing::HasSubstr;
using testing::ReadFile;
using testing::RunHeadeye;
using testing::SubprocessOptions;
using testing::SubprocessResult;

constexpr char kDialogue[] =
    HEADEYE_SOURCE_DIR "/examples/behaviours/dialogue.json";
constexpr char kGuard[] =
    HEADEYE_SOURCE_DIR "/examples/behaviours/idle-guard.json";

TEST(CliBehaveTest, ExpandWritesTheLibrarysScript) {
  const SubprocessResult expand =
      RunHeadeye({"behave", kDialogue, "--local", "--expand"});
  ASSERT_EQ(expand.exit_code, 0) << expand.stderr_text;
  v1::GazeScript printed;
  ASSERT_TRUE(wire::StrictJsonToMessage(expand.stdout_text, &printed).ok());
  v1::BehaviourRequest request;
  ASSERT_TRUE(wire::StrictJsonToMessage(ReadFile(kDialogue), &request).ok());
  absl::StatusOr<GazeScript> script =
      wire::ExpandBehaviourRequest(request, DefaultModelTables());
  ASSERT_TRUE(script.ok()) << script.status();
  EXPECT_EQ(printed.SerializeAsString(),
            wire::ScriptToProto(*script, 0).SerializeAsString());
  EXPECT_GT(printed.targets_size(), 100);
  // --seed changes the choice.
  const SubprocessResult other =
      RunHeadeye({"behave", kDialogue, "--local", "--expand", "--seed=9"});
  ASSERT_EQ(other.exit_code, 0) << other.stderr_text;
  EXPECT_NE(other.stdout_text, expand.stdout_text);
}

TEST(CliBehaveTest, FramesAreThoseOfTheExpandedScript) {
  testing::TempDir dir;
  const std::string script = dir.File("script.json");
  const SubprocessResult expand =
      RunHeadeye({"behave", kGuard, "--local", "--expand", "--out=" + script});
  ASSERT_EQ(expand.exit_code, 0) << expand.stderr_text;
  for (const char* format : {"csv", "jsonl", "gltf", "bvh"}) {
    SCOPED_TRACE(format);
    const std::string f = std::string("--format=") + format;
    const SubprocessResult behave =
        RunHeadeye({"behave", kGuard, "--local", f});
    const SubprocessResult scripted =
        RunHeadeye({"script", script, "--local", f});
    ASSERT_EQ(behave.exit_code, 0) << behave.stderr_text;
    ASSERT_EQ(scripted.exit_code, 0) << scripted.stderr_text;
    EXPECT_EQ(behave.stdout_text, scripted.stdout_text)
        << testing::FirstDifference(behave.stdout_text, scripted.stdout_text);
  }
}

TEST(CliBehaveTest, ThroughAServerTheSameBytes) {
  testing::ServerProcess server;
  ASSERT_TRUE(server.Start({"--log-level=warn"}));
  for (const char* format : {"csv", "jsonl"}) {
    SCOPED_TRACE(format);
    const std::string f = std::string("--format=") + format;
    const SubprocessResult local =
        RunHeadeye({"behave", kDialogue, "--local", f, "--start-frame=100"});
    const SubprocessResult remote =
        RunHeadeye({"behave", kDialogue, "--target=" + server.target(), f,
                    "--start-frame=100"});
    ASSERT_EQ(local.exit_code, 0) << local.stderr_text;
    ASSERT_EQ(remote.exit_code, 0) << remote.stderr_text;
    EXPECT_EQ(local.stdout_text, remote.stdout_text)
        << testing::FirstDifference(local.stdout_text, remote.stdout_text);
  }
}

TEST(CliBehaveTest, BadRequestsNameTheirPath) {
  struct Case {
    const char* json;
    const char* says;
  };
  const Case cases[] = {
      {R"({"script": {"fps": 60, "end_time_s": 10}, "spans": [{"start_s": 0,
          "end_s": 10, "conversation": {"partner_eyes": {"z_m": 1.5},
          "turns": [{"start_s": 0}]}}]})",
       "behave: spans[0].conversation.turns[0].role must be LISTENING or "
       "SPEAKING; got 0"},
      {R"({"script": {"fps": 60, "end_time_s": 10}, "spans": [{"start_s": 0,
          "end_s": 11, "idle": {}}]})",
       "behave: spans[0].end_s must be a finite number in (0, 10]"},
      {R"({"script": {"fps": 60}, "spans": []})",
       "behave: script.end_time_s must be a finite number in (0, 3600]"},
      {R"({"script": {"fps": 60, "end_time_s": 5, "targets": [{}]},
          "spans": []})",
       "behave: script.targets must be empty"},
      {R"({"script": {"fps": 60, "end_time_s": 5},})", "behave: 1:"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.json);
    SubprocessOptions options;
    options.stdin_data = c.json;
    const SubprocessResult r = RunHeadeye({"behave", "-", "--local"}, options);
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_THAT(r.stderr_text, HasSubstr(c.says));
    EXPECT_TRUE(r.stdout_text.empty());
  }
  const SubprocessResult missing =
      RunHeadeye({"behave", "/nonexistent/x.json", "--local"});
  EXPECT_NE(missing.exit_code, 0);
  EXPECT_THAT(missing.stderr_text, HasSubstr("behave: cannot read"));
  const SubprocessResult both =
      RunHeadeye({"behave", kGuard, "--local", "--expand", "--plot"});
  EXPECT_EQ(both.exit_code, 2);
  EXPECT_THAT(both.stderr_text, HasSubstr("--expand, --plot"));
}

TEST(CliBehaveTest, PlotMarksTheTurns) {
  testing::TempDir dir;
  const std::string svg = dir.File("dialogue.svg");
  const SubprocessResult r =
      RunHeadeye({"behave", kDialogue, "--local", "--plot", "--out=" + svg});
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const std::string text = ReadFile(svg);
  EXPECT_THAT(text, HasSubstr("<svg"));
  // One near-black mark a turn (21 turns), in the yaw and pitch rows.
  size_t marks = 0;
  for (size_t at = text.find("rgb(11.764706%,11.764706%,11.764706%)");
       at != std::string::npos;
       at = text.find("rgb(11.764706%,11.764706%,11.764706%)", at + 1)) {
    ++marks;
  }
  EXPECT_GE(marks, 21u);
  const std::string png = dir.File("dialogue.png");
  const SubprocessResult p =
      RunHeadeye({"behave", kDialogue, "--local", "--plot", "--out=" + png});
  ASSERT_EQ(p.exit_code, 0) << p.stderr_text;
  EXPECT_EQ(ReadFile(png).substr(1, 3), "PNG");
}

}  // namespace
}  // namespace headeye
