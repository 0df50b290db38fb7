// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// `headeye script` and `synth --blinks` end to end: the binary's CSV is the
// model's script frames exactly, in-process and through a real server (the
// same bytes); bad scripts exit 2 naming the JSON path; the NPC example's
// lids close with its large shifts.

#include <cmath>
#include <fstream>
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
using testing::SubprocessOptions;
using testing::SubprocessResult;

constexpr char kNpc[] =
    HEADEYE_SOURCE_DIR "/examples/scripts/npc-look-around.json";

constexpr char kScript[] = R"({
  "fps": 120, "mode": "SYNTHESIS_MODE_GAZE_LOCKED",
  "start": {"head_yaw_deg": -10, "eye_yaw_deg": 5, "eye_pitch_deg": -3},
  "targets": [
    {"onset_s": 0.1, "yaw_deg": 40, "pitch_deg": 12, "display_time_s": 1},
    {"onset_s": 0.6, "yaw_deg": -25, "pitch_deg": 0}
  ]
})";

// The model's frames for `json` (the same parse the CLI makes).
std::vector<Frame> ModelFrames(const std::string& json, bool blinks = false,
                               uint64_t seed = 0) {
  v1::GazeScript proto;
  EXPECT_TRUE(google::protobuf::util::JsonStringToMessage(json, &proto).ok());
  proto.set_blinks(proto.blinks() || blinks);
  if (seed != 0) proto.set_seed(seed);
  absl::StatusOr<GazeScript> script =
      wire::ScriptFromProto(proto, DefaultModelTables());
  EXPECT_TRUE(script.ok()) << script.status();
  absl::StatusOr<ScriptPlan> plan = MakeScriptPlan(*script);
  EXPECT_TRUE(plan.ok()) << plan.status();
  std::vector<Frame> frames;
  for (uint32_t i = 0; i < plan->frame_count; ++i) {
    frames.push_back(EvaluateScriptFrame(*plan, i));
  }
  return frames;
}

// The CSV's numeric columns by name.
struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  double At(size_t row, const std::string& column) const {
    for (size_t c = 0; c < header.size(); ++c) {
      if (header[c] == column) {
        double v = NAN;
        EXPECT_TRUE(absl::SimpleAtod(rows[row][c], &v)) << rows[row][c];
        return v;
      }
    }
    ADD_FAILURE() << "no column " << column;
    return NAN;
  }
};
Csv ParseCsv(const std::string& text) {
  Csv csv;
  const std::vector<std::string> lines = SplitLines(text);
  if (lines.empty()) return csv;
  csv.header = absl::StrSplit(lines[0], ',');
  for (size_t k = 1; k < lines.size(); ++k) {
    csv.rows.push_back(absl::StrSplit(lines[k], ','));
  }
  return csv;
}

void ExpectCsvIsFrames(const std::string& text,
                       const std::vector<Frame>& frames) {
  const Csv csv = ParseCsv(text);
  ASSERT_EQ(csv.rows.size(), frames.size());
  for (size_t k = 0; k < frames.size(); ++k) {
    const Frame& f = frames[k];
    ASSERT_EQ(csv.At(k, "head_yaw_deg"), f.head_yaw_deg) << k;
    ASSERT_EQ(csv.At(k, "eye_yaw_deg"), f.eye_yaw_deg) << k;
    ASSERT_EQ(csv.At(k, "gaze_yaw_deg"), f.gaze_yaw_deg) << k;
    ASSERT_EQ(csv.At(k, "head_pitch_deg"), f.head_pitch_deg) << k;
    ASSERT_EQ(csv.At(k, "eye_pitch_deg"), f.eye_pitch_deg) << k;
    ASSERT_EQ(csv.At(k, "gaze_pitch_deg"), f.gaze_pitch_deg) << k;
    ASSERT_EQ(csv.At(k, "eyelid_closure"), f.eyelid_closure) << k;
    ASSERT_EQ(csv.At(k, "target_index"), f.target_index) << k;
  }
}

// --- bad input first ------------------------------------------------------

TEST(CliScriptBadInputTest, OutOfRangeFieldsNameTheJsonPath) {
  testing::TempDir dir;
  const std::string path = dir.File("bad.json");
  ASSERT_TRUE(
      testing::WriteFile(path, R"({"fps": 60, "targets": [{"yaw_deg": 10},
               {"onset_s": 1, "yaw_deg": 5, "pitch_deg": 99}]})"));
  const SubprocessResult r = RunHeadeye({"script", path, "--local"});
  EXPECT_EQ(r.exit_code, 2) << r.Describe();
  ASSERT_EQ(SplitLines(r.stderr_text).size(), 1u) << r.stderr_text;
  EXPECT_THAT(r.stderr_text, HasSubstr("targets[1].pitch_deg"));
  EXPECT_THAT(r.stderr_text, HasSubstr("[-60, 60]"));
  EXPECT_EQ(r.stdout_text, "");
}

// synth --target-position: each bad value is one line naming the flag and
// what it takes, exit 2, nothing on stdout.
TEST(CliScriptBadInputTest, TargetPositionRefusalsNameTheFlag) {
  struct Case {
    std::vector<std::string> flags;
    const char* says;
  };
  const Case cases[] = {
      {{"--target-position=0.1,0.2"}, "three finite numbers X,Y,Z"},
      {{"--target-position=a,b,c"}, "three finite numbers X,Y,Z"},
      {{"--target-position=0,nan,1"}, "three finite numbers X,Y,Z"},
      {{"--target-position=0,0.1,0.1"}, "at least 0.15 metres"},
      {{"--target-position=0,0,-1"}, "yaw [-90, 90]"},
      {{"--target-position=0,0,1", "--angle=5"}, "not both"},
  };
  for (const Case& c : cases) {
    std::vector<std::string> args = {"synth", "--local", "--display-time=1",
                                     "--fps=30"};
    args.insert(args.end(), c.flags.begin(), c.flags.end());
    const SubprocessResult r = RunHeadeye(args);
    EXPECT_EQ(r.exit_code, 2) << r.Describe();
    ASSERT_EQ(SplitLines(r.stderr_text).size(), 1u) << r.stderr_text;
    EXPECT_THAT(r.stderr_text, HasSubstr("--target-position: "));
    EXPECT_THAT(r.stderr_text, HasSubstr(c.says));
    EXPECT_EQ(r.stdout_text, "");
  }
}

TEST(CliScriptBadInputTest, MalformedJsonAndMissingFilesAreReported) {
  testing::TempDir dir;
  const std::string path = dir.File("broken.json");
  ASSERT_TRUE(testing::WriteFile(path, R"({"fps": 60, "targets": [)"));
  SubprocessResult r = RunHeadeye({"script", path, "--local"});
  EXPECT_EQ(r.exit_code, 2) << r.Describe();
  EXPECT_THAT(r.stderr_text,
              HasSubstr("script: 1:25: targets[0]: expected a value, got the "
                        "end of the text"));
  ASSERT_TRUE(testing::WriteFile(path, R"({"fps": 60, "targetz": []})"));
  r = RunHeadeye({"script", path, "--local"});
  EXPECT_EQ(r.exit_code, 2) << r.Describe();
  EXPECT_THAT(r.stderr_text, HasSubstr("not a headeye.v1.GazeScript"));
  EXPECT_THAT(r.stderr_text, HasSubstr("targetz"));
  r = RunHeadeye({"script", dir.File("none.json"), "--local"});
  EXPECT_EQ(r.exit_code, 1) << r.Describe();
  EXPECT_THAT(r.stderr_text, HasSubstr("cannot read"));
  r = RunHeadeye({"script", "--local"});
  EXPECT_EQ(r.exit_code, 2) << r.Describe();
  EXPECT_THAT(r.stderr_text, HasSubstr("script takes one file"));
  r = RunHeadeye({"synth", "--local", "--angle=10", "--display-time=1",
                  "--fps=30", "--seed=x"});
  EXPECT_EQ(r.exit_code, 2) << r.Describe();
  EXPECT_THAT(r.stderr_text, HasSubstr("--seed"));
}

// What protobuf's JSON parser would take silently, the CLI refuses with the
// place and the path (proto/strict_json.h), before anything is written.
TEST(CliScriptBadInputTest, TextThatSaysAFieldTwiceIsRefused) {
  testing::TempDir dir;
  const std::string path = dir.File("twice.json");
  struct Case {
    const char* json;
    const char* message;
  };
  for (const Case& c : {
           Case{R"({"fps":30,"fps":60,"targets":[{"yaw_deg":1}]})",
                "script: 1:11: fps: the key \"fps\" is given twice"},
           Case{"{\"fps\": 30, \"targets\": [\n {\"yaw_deg\": 1},\n"
                " {\"onset_s\": 1},\n {\"onset_s\": 2, \"yawDeg\": 30, "
                "\"yaw_deg\": -30}]}",
                "script: 4:31: targets[2].yaw_deg: the field is given twice"},
           Case{R"({"fps": 30, "targets": [{"yaw_deg": 1},]})",
                "script: 1:40: targets: trailing comma"},
           Case{R"({'fps': 30})",
                "script: 1:2: (top level): expected a "
                "double-quoted key, got a single quote"},
       }) {
    ASSERT_TRUE(testing::WriteFile(path, c.json));
    const SubprocessResult r = RunHeadeye({"script", path, "--local"});
    EXPECT_EQ(r.exit_code, 2) << r.Describe();
    ASSERT_EQ(SplitLines(r.stderr_text).size(), 1u) << r.stderr_text;
    EXPECT_THAT(r.stderr_text, HasSubstr(c.message)) << c.json;
    EXPECT_EQ(r.stdout_text, "");
  }
}

// --- values ---------------------------------------------------------------

TEST(CliScriptTest, CsvIsTheModelsScriptFramesFromAFileOrStdin) {
  testing::TempDir dir;
  const std::string path = dir.File("s.json");
  ASSERT_TRUE(testing::WriteFile(path, kScript));
  const SubprocessResult from_file = RunHeadeye({"script", path, "--local"});
  ASSERT_TRUE(from_file.ok()) << from_file.Describe();
  ExpectCsvIsFrames(from_file.stdout_text, ModelFrames(kScript));
  SubprocessOptions stdin_options;
  stdin_options.stdin_data = kScript;
  const SubprocessResult from_stdin =
      RunHeadeye({"script", "-", "--local"}, stdin_options);
  ASSERT_TRUE(from_stdin.ok()) << from_stdin.Describe();
  EXPECT_EQ(from_stdin.stdout_text, from_file.stdout_text);
}

TEST(CliScriptTest, ServerGivesTheSameBytesAndResumesFromAStartFrame) {
  testing::ServerProcess server;
  ASSERT_TRUE(server.Start({"--log-level=warn"}));
  for (const std::string format : {"csv", "jsonl", "bvh"}) {
    SCOPED_TRACE(format);
    const SubprocessResult local =
        RunHeadeye({"script", kNpc, "--local", "--blinks", "--seed=7",
                    "--format=" + format});
    const SubprocessResult remote =
        RunHeadeye({"script", kNpc, "--target=" + server.target(), "--blinks",
                    "--seed=7", "--format=" + format});
    ASSERT_TRUE(local.ok()) << local.Describe();
    ASSERT_TRUE(remote.ok()) << remote.Describe() << server.Log();
    EXPECT_TRUE(local.stdout_text == remote.stdout_text);
  }
  const SubprocessResult suffix = RunHeadeye(
      {"script", kNpc, "--target=" + server.target(), "--start-frame=100"});
  ASSERT_TRUE(suffix.ok()) << suffix.Describe();
  const std::vector<Frame> all = ModelFrames(testing::ReadFile(kNpc));
  ExpectCsvIsFrames(suffix.stdout_text,
                    std::vector<Frame>(all.begin() + 100, all.end()));
}

TEST(CliScriptTest, SynthBlinksIsTheOneTargetScriptWithBlinks) {
  const SubprocessResult plain = RunHeadeye(
      {"synth", "--local", "--angle=60", "--display-time=2", "--fps=60"});
  ASSERT_TRUE(plain.ok()) << plain.Describe();
  EXPECT_EQ(SplitLines(plain.stdout_text)[0],
            "index,time_s,head_yaw_deg,eye_yaw_deg,gaze_yaw_deg,eye_phase,"
            "head_phase");
  const SubprocessResult blinks =
      RunHeadeye({"synth", "--local", "--angle=60", "--display-time=2",
                  "--fps=60", "--blinks", "--seed=7"});
  ASSERT_TRUE(blinks.ok()) << blinks.Describe();
  const std::string one_target = R"({"fps": 60, "targets": [{"yaw_deg": 60,
      "display_time_s": 2}], "mode": "SYNTHESIS_MODE_GAZE_LOCKED"})";
  ExpectCsvIsFrames(blinks.stdout_text, ModelFrames(one_target, true, 7));
}

// --life: synth through the one-target script with every life switch on,
// and script with the file's own switches turned on; the CSV is the model's.
TEST(CliScriptTest, LifeTurnsEverySwitchOn) {
  const std::string life = R"({"fps": 60, "targets": [{"yaw_deg": 35,
      "display_time_s": 3}], "mode": "SYNTHESIS_MODE_NATURAL", "life":
      {"microsaccades": true, "lids_follow_gaze": true, "blink_eye_dip": true,
       "corrective_saccades": true, "variability": true}})";
  const SubprocessResult synth =
      RunHeadeye({"synth", "--local", "--angle=35", "--display-time=3",
                  "--fps=60", "--mode=natural", "--life", "--seed=4"});
  ASSERT_TRUE(synth.ok()) << synth.Describe();
  ExpectCsvIsFrames(synth.stdout_text, ModelFrames(life, false, 4));
  const SubprocessResult plain =
      RunHeadeye({"synth", "--local", "--angle=35", "--display-time=3",
                  "--fps=60", "--mode=natural", "--seed=4"});
  ASSERT_TRUE(plain.ok()) << plain.Describe();
  EXPECT_NE(plain.stdout_text, synth.stdout_text);
  testing::TempDir dir;
  const std::string file = dir.File("one.json");
  {
    std::ofstream out(file);
    out << R"({"fps": 60, "targets": [{"yaw_deg": 35, "display_time_s": 3}],
      "mode": "SYNTHESIS_MODE_NATURAL"})";
  }
  const SubprocessResult script =
      RunHeadeye({"script", file, "--local", "--life", "--seed=4"});
  ASSERT_TRUE(script.ok()) << script.Describe();
  ExpectCsvIsFrames(script.stdout_text, ModelFrames(life, false, 4));
  // Life is NATURAL's: in GAZE_LOCKED it is refused, naming the field.
  const SubprocessResult refused =
      RunHeadeye({"synth", "--local", "--angle=35", "--display-time=3",
                  "--fps=60", "--life"});
  EXPECT_FALSE(refused.ok());
  EXPECT_NE(refused.stderr_text.find("life"), std::string::npos)
      << refused.Describe();
}

// synth --target-position is the one-target script looking at the point:
// the same bytes as `script` of that JSON, with the eyes converging on it.
TEST(CliScriptTest, SynthTargetPositionIsTheOneTargetPointScript) {
  testing::TempDir dir;
  const std::string file = dir.File("point.json");
  ASSERT_TRUE(testing::WriteFile(file, R"({"fps": 60,
      "mode": "SYNTHESIS_MODE_NATURAL", "targets": [{"display_time_s": 2,
      "position": {"x_m": 0.12, "y_m": 0.05, "z_m": 0.4}}]})"));
  const SubprocessResult script = RunHeadeye({"script", file, "--local"});
  ASSERT_TRUE(script.ok()) << script.Describe();
  const SubprocessResult synth =
      RunHeadeye({"synth", "--local", "--target-position=0.12,0.05,0.4",
                  "--display-time=2", "--fps=60", "--mode=natural"});
  ASSERT_TRUE(synth.ok()) << synth.Describe();
  EXPECT_EQ(synth.stdout_text, script.stdout_text);
  const Csv csv = ParseCsv(synth.stdout_text);
  ASSERT_FALSE(csv.rows.empty());
  const size_t last = csv.rows.size() - 1;
  // At 0.4 m the eyes converge: the left eye (+X side) turns right of the
  // right eye's line, by several degrees.
  EXPECT_GT(
      csv.At(last, "right_eye_yaw_deg") - csv.At(last, "left_eye_yaw_deg"),
      5.0);
  EXPECT_NEAR(csv.At(last, "fixation_distance_m"), 0.33, 0.05);
}

TEST(CliScriptTest, NpcExampleLidsCloseWithItsLargeShifts) {
  testing::TempDir dir;
  const std::string glb = dir.File("npc.glb");
  SubprocessResult r = RunHeadeye({"script", kNpc, "--local", "--blinks",
                                   "--seed=7", "--format=glb", "--out=" + glb});
  ASSERT_TRUE(r.ok()) << r.Describe();
  const std::string bytes = testing::ReadFile(glb);
  ASSERT_GT(bytes.size(), 12u);
  EXPECT_EQ(bytes.substr(0, 4), "glTF");
  r = RunHeadeye({"script", kNpc, "--local", "--blinks", "--seed=7"});
  ASSERT_TRUE(r.ok()) << r.Describe();
  const Csv csv = ParseCsv(r.stdout_text);
  // The shifts at 0.25 s (55.6 deg) and 1.75 s (46.6 deg) are well over
  // 33 deg: the lids close (> 0.9) near the eye's onset, which the paper's
  // latency puts up to about 0.6 s after the target's.
  for (double onset : {0.25, 1.75}) {
    double peak = 0;
    for (size_t k = 0; k < csv.rows.size(); ++k) {
      const double t = csv.At(k, "time_s");
      if (t >= onset && t <= onset + 0.8) {
        peak = std::max(peak, csv.At(k, "eyelid_closure"));
      }
    }
    EXPECT_GT(peak, 0.9) << "no blink after the shift at " << onset << " s";
  }
}

}  // namespace
}  // namespace headeye
