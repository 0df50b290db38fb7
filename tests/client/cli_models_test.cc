// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// `headeye --model`: a model file in local mode, a model name in remote
// mode (the same bytes for the same model), `headeye models`, and the
// errors: a bad file names the flag and the JSON field (exit 2), a name the
// server has not loaded is NOT_FOUND naming it (exit 1).

#include <string>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "headeye/model/tables.h"
#include "proto/model_file.h"
#include "tests/support/programs.h"

namespace headeye::testing {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

// The paper's tables with a slower head: 4 more frames of head movement
// at every row.
ModelTables SlowHeadTables() {
  ModelTables tables = DefaultModelTables();
  for (DisplayTimeRow& row : tables.rows) {
    row.fits.head_movement_duration.intercept += 4.0;
  }
  return tables;
}

class CliModelsTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir;
    path_ = new std::string(dir_->File("slow.json"));
    ASSERT_TRUE(SaveModelFile(*path_, ModelTablesToFile(SlowHeadTables(),
                                                        "slow", "slow head"))
                    .ok());
    server_ = new ServerProcess;
    ASSERT_TRUE(server_->Start({"--model=slow=" + *path_}));
  }
  static void TearDownTestSuite() {
    delete server_;
    delete path_;
    delete dir_;
  }

  static std::vector<std::string> Synth(std::vector<std::string> more) {
    std::vector<std::string> args = {"synth", "--angle=40",
                                     "--display-time=1.5", "--fps=60"};
    args.insert(args.end(), more.begin(), more.end());
    return args;
  }

  inline static TempDir* dir_ = nullptr;
  inline static std::string* path_ = nullptr;
  inline static ServerProcess* server_ = nullptr;
};

TEST_F(CliModelsTest, LocalFileAndServedNameGiveTheSameBytes) {
  for (const std::string format : {"csv", "jsonl"}) {
    SubprocessResult local = RunHeadeye(
        Synth({"--local", "--model=" + *path_, "--format=" + format}));
    ASSERT_TRUE(local.ok()) << local.Describe();
    SubprocessResult remote =
        RunHeadeye(Synth({"--target=" + server_->target(), "--model=slow",
                          "--format=" + format}));
    ASSERT_TRUE(remote.ok()) << remote.Describe();
    EXPECT_EQ(local.stdout_text, remote.stdout_text) << format;
    SubprocessResult paper =
        RunHeadeye(Synth({"--local", "--format=" + format}));
    ASSERT_TRUE(paper.ok()) << paper.Describe();
    EXPECT_NE(local.stdout_text, paper.stdout_text) << format;
    SubprocessResult remote_paper =
        RunHeadeye(Synth({"--target=" + server_->target(), "--model=paper",
                          "--format=" + format}));
    EXPECT_EQ(remote_paper.stdout_text, paper.stdout_text) << format;
  }
}

// Scripts run on the model too: locally from the file, remotely by name,
// the same bytes, and not the paper's.
TEST_F(CliModelsTest, ScriptsRunOnTheModelLocallyAndRemotely) {
  const std::string script = dir_->File("script.json");
  ASSERT_TRUE(WriteFile(script, R"({"fps": 60, "targets": [
      {"onset_s": 0, "yaw_deg": 40, "pitch_deg": 10, "display_time_s": 1.5},
      {"onset_s": 1.2, "yaw_deg": -20}]})"));
  SubprocessResult local =
      RunHeadeye({"script", script, "--local", "--model=" + *path_});
  ASSERT_TRUE(local.ok()) << local.Describe();
  SubprocessResult remote = RunHeadeye(
      {"script", script, "--target=" + server_->target(), "--model=slow"});
  ASSERT_TRUE(remote.ok()) << remote.Describe();
  EXPECT_EQ(local.stdout_text, remote.stdout_text);
  SubprocessResult paper = RunHeadeye({"script", script, "--local"});
  ASSERT_TRUE(paper.ok()) << paper.Describe();
  EXPECT_NE(local.stdout_text, paper.stdout_text);
}

TEST_F(CliModelsTest, UnknownServedModelIsNotFoundNamingIt) {
  SubprocessResult run =
      RunHeadeye(Synth({"--target=" + server_->target(), "--model=studio"}));
  EXPECT_EQ(run.exit_code, 1) << run.Describe();
  EXPECT_THAT(run.stderr_text, StartsWith("headeye: NOT_FOUND: --model: "));
  EXPECT_THAT(run.stderr_text, HasSubstr("'studio'"));
  EXPECT_EQ(SplitLines(run.stderr_text).size(), 1u) << run.stderr_text;
  EXPECT_TRUE(run.stdout_text.empty() ||
              run.stdout_text.find("\n1,") == std::string::npos)
      << "no frame rows";

  SubprocessResult plan =
      RunHeadeye({"plan", "--angle=10", "--display-time=1", "--fps=30",
                  "--target=" + server_->target(), "--model=studio"});
  EXPECT_EQ(plan.exit_code, 1) << plan.Describe();
  EXPECT_THAT(plan.stderr_text, HasSubstr("'studio'"));
}

TEST_F(CliModelsTest, ModelsListsNamesDigestsAndDescriptions) {
  SubprocessResult sum = RunSubprocess({"sha256sum", *path_});
  ASSERT_TRUE(sum.ok()) << sum.Describe();
  SubprocessResult run =
      RunHeadeye({"models", "--target=" + server_->target()});
  ASSERT_TRUE(run.ok()) << run.Describe();
  const std::vector<std::string> lines = SplitLines(run.stdout_text);
  ASSERT_EQ(lines.size(), 2u) << run.stdout_text;
  EXPECT_THAT(lines[0], StartsWith("paper\tbuilt-in\tTables 1-3"));
  EXPECT_EQ(lines[1], "slow\t" + sum.stdout_text.substr(0, 64) + "\tslow head");

  SubprocessResult local = RunHeadeye({"models", "--local"});
  EXPECT_EQ(local.exit_code, 2) << local.Describe();
  EXPECT_THAT(local.stderr_text, StartsWith("headeye: --local: "));
}

TEST_F(CliModelsTest, BadLocalModelFileNamesTheFlagAndTheField) {
  std::string json = *ModelFileToJson(PaperModelFile());
  const std::string key = "\"eye_vor_shape\": {\n  \"a\": 0.01,\n  \"b\": ";
  const size_t at = json.find(key);
  ASSERT_NE(at, std::string::npos) << json;
  json.insert(at + key.size(), "-");  // b = -0.39: must be > 0.
  const std::string bad = dir_->File("bad.json");
  ASSERT_TRUE(WriteFile(bad, json));
  SubprocessResult run = RunHeadeye(Synth({"--local", "--model=" + bad}));
  EXPECT_EQ(run.exit_code, 2) << run.Describe();
  EXPECT_THAT(run.stderr_text, StartsWith("headeye: --model: " + bad));
  EXPECT_THAT(run.stderr_text, HasSubstr("eye_vor_shape.b"));
  EXPECT_TRUE(run.stdout_text.empty());

  SubprocessResult missing =
      RunHeadeye(Synth({"--local", "--model=" + dir_->File("none.json")}));
  EXPECT_EQ(missing.exit_code, 2) << missing.Describe();
  EXPECT_THAT(missing.stderr_text, StartsWith("headeye: --model: "));
  EXPECT_THAT(missing.stderr_text, HasSubstr("none.json"));
}

// --model is resolved before the script is validated, and the script is
// validated against it: an eye 60 degrees to the side is outside the
// paper's 50-degree range but inside a model's 70-degree one.
TEST(CliModelValidationTest, AStartPoseIsCheckedAgainstTheChosenModel) {
  TempDir dir;
  ModelTables wide = DefaultModelTables();
  wide.oculomotor_range_deg = 70.0;
  const std::string model = dir.File("wide.json");
  ASSERT_TRUE(
      SaveModelFile(model, ModelTablesToFile(wide, "wide", "wide eyes")).ok());
  const std::string script = dir.File("script.json");
  ASSERT_TRUE(WriteFile(script, R"({"fps": 30,
      "start": {"eye_yaw_deg": 60},
      "targets": [{"onset_s": 0.5, "yaw_deg": 10}]})"));

  const SubprocessResult paper = RunHeadeye({"script", script, "--local"});
  EXPECT_EQ(paper.exit_code, 2) << paper.Describe();
  EXPECT_THAT(paper.stderr_text, HasSubstr("start.eye_yaw_deg"));

  const SubprocessResult custom =
      RunHeadeye({"script", script, "--local", "--model=" + model});
  ASSERT_TRUE(custom.ok()) << custom.Describe();
  const std::vector<std::string> lines = SplitLines(custom.stdout_text);
  ASSERT_GT(lines.size(), 2u);
  // Frame 0 holds the start pose: the eye at 60 degrees.
  EXPECT_THAT(lines[1], StartsWith("0,0,0,60,60,"));

  // Remotely the server's model decides: served as "wide" the script runs
  // there as it does locally; the built-in "paper" refuses it here.
  ServerProcess server;
  ASSERT_TRUE(server.Start({"--model=wide=" + model}));
  const SubprocessResult served = RunHeadeye(
      {"script", script, "--target=" + server.target(), "--model=wide"});
  ASSERT_TRUE(served.ok()) << served.Describe();
  EXPECT_EQ(served.stdout_text, custom.stdout_text);
  const SubprocessResult served_paper = RunHeadeye(
      {"script", script, "--target=" + server.target(), "--model=paper"});
  EXPECT_EQ(served_paper.exit_code, 2) << served_paper.Describe();
  EXPECT_THAT(served_paper.stderr_text, HasSubstr("start.eye_yaw_deg"));

  // A missing model file is reported before the script is read.
  const SubprocessResult missing = RunHeadeye(
      {"script", dir.File("none.json"), "--local", "--model=" + model + "x"});
  EXPECT_EQ(missing.exit_code, 2) << missing.Describe();
  EXPECT_THAT(missing.stderr_text, StartsWith("headeye: --model: "));
}

}  // namespace
}  // namespace headeye::testing
