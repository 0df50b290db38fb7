// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// `headeye script` with points and paths: the two examples' CSV is the
// model's frames for the same JSON (positions and paths parse through the
// proto3 JSON mapping), and a point too near the eyes exits 2 naming its
// path.

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "absl/strings/numbers.h"
#include "absl/strings/str_split.h"
#include "gmock/gmock.h"
#include "google/protobuf/util/json_util.h"
#include "gtest/gtest.h"
#include "headeye/model/script.h"
#include "proto/wire.h"
#include "tests/support/programs.h"
#include "tests/support/temp_dir.h"

namespace headeye {
namespace {

using ::testing::HasSubstr;
using testing::RunHeadeye;
using testing::SplitLines;
using testing::SubprocessResult;

std::string Read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(CliSpaceBadInputTest, PointTooNearNamesItsPath) {
  testing::TempDir dir;
  const std::string path = dir.File("near.json");
  ASSERT_TRUE(testing::WriteFile(
      path, R"({"fps": 60, "targets": [{"position": {"zM": 0.2}}]})"));
  const SubprocessResult r = RunHeadeye({"script", path, "--local"});
  EXPECT_EQ(r.exit_code, 2) << r.Describe();
  EXPECT_THAT(r.stderr_text, HasSubstr("targets[0].position"));
  EXPECT_THAT(r.stderr_text, HasSubstr("at least 0.15 metres"));
  EXPECT_EQ(r.stdout_text, "");
}

TEST(CliSpaceTest, ExamplesAreTheModelsFrames) {
  for (const char* name : {"watch-walker.json", "read-sign.json"}) {
    const std::string file =
        std::string(HEADEYE_SOURCE_DIR "/examples/scripts/") + name;
    v1::GazeScript proto;
    ASSERT_TRUE(
        google::protobuf::util::JsonStringToMessage(Read(file), &proto).ok());
    const absl::StatusOr<GazeScript> script =
        wire::ScriptFromProto(proto, DefaultModelTables());
    ASSERT_TRUE(script.ok()) << script.status();
    const absl::StatusOr<ScriptPlan> plan = MakeScriptPlan(*script);
    ASSERT_TRUE(plan.ok()) << plan.status();
    const SubprocessResult r = RunHeadeye({"script", file, "--local"});
    ASSERT_TRUE(r.ok()) << r.Describe();
    const std::vector<std::string> lines = SplitLines(r.stdout_text);
    ASSERT_EQ(lines.size(), plan->frame_count + 1u) << name;
    const std::vector<std::string> header = absl::StrSplit(lines[0], ',');
    const auto column = [&](const char* n) {
      for (size_t c = 0; c < header.size(); ++c) {
        if (header[c] == n) return c;
      }
      ADD_FAILURE() << "no column " << n;
      return size_t{0};
    };
    const size_t eye = column("eye_yaw_deg"), gaze = column("gaze_yaw_deg");
    const size_t pitch = column("eye_pitch_deg");
    for (uint32_t i = 0; i < plan->frame_count; ++i) {
      const std::vector<std::string> row = absl::StrSplit(lines[i + 1], ',');
      const Frame f = EvaluateScriptFrame(*plan, i);
      double v = NAN;
      ASSERT_TRUE(absl::SimpleAtod(row[eye], &v));
      ASSERT_EQ(v, f.eye_yaw_deg) << name << " frame " << i;
      ASSERT_TRUE(absl::SimpleAtod(row[gaze], &v));
      ASSERT_EQ(v, f.gaze_yaw_deg) << name << " frame " << i;
      ASSERT_TRUE(absl::SimpleAtod(row[pitch], &v));
      ASSERT_EQ(v, f.eye_pitch_deg) << name << " frame " << i;
    }
  }
}

}  // namespace
}  // namespace headeye
