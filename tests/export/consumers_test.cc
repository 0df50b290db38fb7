// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// The exported files opened by the tools they are for: the real `headeye`
// binary writes glTF, GLB and BVH; the Khronos glTF validator must find no
// error in them; three.js (GLTFLoader, BVHLoader, in Node) and Blender (its
// own importers, headless; skipped where Blender is not installed) must
// decode head and eye yaw equal to the model's frames at every key. A gaze
// script's files (pitch, blinks; written in-process, as the script command
// does) must pass the validator too, and three.js must decode yaw and pitch
// of head and eyes and the lids' closure.

#include <cmath>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "gtest/gtest.h"
#include "headeye/export/frame_writer.h"
#include "headeye/export/rig.h"
#include "nlohmann/json.hpp"
#include "tests/support/export_cases.h"
#include "tests/support/tolerance.h"

namespace headeye::testing {
namespace {

using exporter::kCentimetresPerMetre;
using exporter::kLeftEyeOffsetM;
using exporter::kRightEyeOffsetM;
using nlohmann::json;

// Quaternions are stored as float32: about 1e-7 from unit length and from
// pure yaw; three.js and Blender read them back as float32 too.
constexpr double kFloatQuaternion = 1e-6;
// Key times are float32 seconds (glTF) or i * Frame Time (BVH, 9 decimals).
constexpr double kKeyTimeS = 1e-5;

const ExportCase kCases[] = {
    {"paper_55deg_2s_30fps", 55, 2.0, 30, SynthesisMode::kPaper, 0},
    {"locked_minus30deg_0p75s_60fps", -30, 0.75, 60, SynthesisMode::kGazeLocked,
     0},
    {"locked_10deg_0p5s_29p97fps_from5", 10, 0.5, 29.97,
     SynthesisMode::kGazeLocked, 5},
};

// Checks a three.js track against `expected`: one key per frame, at the
// frame's time (BVH keys count from the first frame written), yaw equal to
// `yaw` and pitch to `pitch` (0 when null), no roll.
void ExpectThreeTrack(const json& track, const std::string& what,
                      const std::vector<Frame>& expected, double fps,
                      bool times_from_first, double Frame::*yaw,
                      double Frame::*pitch) {
  ASSERT_TRUE(track.is_object()) << what << " has no quaternion track";
  const auto& times = track["times"];
  const auto& yaws = track["yaw_deg"];
  const auto& pitches = track["pitch_deg"];
  ASSERT_EQ(times.size(), expected.size()) << what;
  ASSERT_EQ(yaws.size(), expected.size()) << what;
  ASSERT_EQ(pitches.size(), expected.size()) << what;
  for (size_t i = 0; i < expected.size(); ++i) {
    const Frame& f = expected[i];
    const double time =
        (times_from_first ? f.index - expected.front().index : f.index) / fps;
    const std::string at = " of frame " + std::to_string(f.index);
    ASSERT_TRUE(Near(times[i].get<double>(), time, kKeyTimeS,
                     what + " time of key " + std::to_string(i)));
    ASSERT_TRUE(
        Near(yaws[i].get<double>(), f.*yaw, kExportDeg, what + " yaw" + at));
    ASSERT_TRUE(Near(pitches[i].get<double>(),
                     pitch == nullptr ? 0.0 : f.*pitch, kExportDeg,
                     what + " pitch" + at));
  }
  EXPECT_LT(track["max_roll"].get<double>(), kFloatQuaternion) << what;
  EXPECT_LT(track["max_norm_error"].get<double>(), kFloatQuaternion) << what;
}

class ConsumersTest : public ::testing::TestWithParam<ExportCase> {
 protected:
  void SetUp() override {
    ASSERT_TRUE(scratch_.ok());
    node_ = FindOnPath("node");
    ASSERT_FALSE(node_.empty())
        << "node is not on PATH; scripts/setup.sh installs it";
    ASSERT_FALSE(
        ReadFile(std::string(kToolsDir) + "/node_modules/three/package.json")
            .empty())
        << "tools/node_modules is missing; run scripts/setup.sh (npm ci)";
    expected_ = ReferenceFrames(GetParam());
    ASSERT_FALSE(expected_.empty());
  }

  // Writes the case in `format` with the real binary; returns the path.
  std::string Export(const std::string& format) {
    const std::string path = scratch_.File(std::string("clip.") + format);
    std::vector<std::string> argv = {kHeadeyeBinary, "synth"};
    for (const std::string& flag : GetParam().Flags()) argv.push_back(flag);
    argv.push_back("--format=" + format);
    argv.push_back("--out=" + path);
    const SubprocessResult r = RunTool(argv);
    EXPECT_TRUE(r.ok()) << r.Describe();
    return path;
  }

  SubprocessResult Node(const std::string& script,
                        const std::vector<std::string>& args) {
    std::vector<std::string> argv = {
        node_, std::string(kExportTestDir) + "/js/" + script};
    argv.insert(argv.end(), args.begin(), args.end());
    return RunTool(argv, {{"HEADEYE_TOOLS_DIR", kToolsDir}});
  }

  void ExpectTrack(const json& track, const std::string& what,
                   bool times_from_first, double Frame::*yaw) {
    ExpectThreeTrack(track, what, expected_, GetParam().fps, times_from_first,
                     yaw, nullptr);
  }

  void ExpectThreeReadback(const std::string& file, double unit_per_metre,
                           bool times_from_first) {
    const SubprocessResult r = Node("three_readback.mjs", {file});
    ASSERT_TRUE(r.ok()) << r.Describe();
    const json out = json::parse(r.stdout_text, nullptr, false);
    ASSERT_FALSE(out.is_discarded()) << r.stdout_text;
    const json& nodes = out["nodes"];
    ASSERT_TRUE(nodes.contains("head")) << r.stdout_text;
    EXPECT_TRUE(nodes["head"]["parent"].is_null());
    for (const auto& [name, offset] :
         {std::pair{"leftEye", kLeftEyeOffsetM},
          std::pair{"rightEye", kRightEyeOffsetM}}) {
      ASSERT_TRUE(nodes.contains(name)) << name;
      EXPECT_EQ(nodes[name]["parent"], "head") << name;
      for (int k = 0; k < 3; ++k) {
        EXPECT_TRUE(Near(nodes[name]["position"][k].get<double>(),
                         offset[k] * unit_per_metre, 1e-6 * unit_per_metre,
                         std::string(name) + " position"));
      }
    }
    const json& tracks = out["tracks"];
    ExpectTrack(tracks["head"], file + " head", times_from_first,
                &Frame::head_yaw_deg);
    ExpectTrack(tracks["leftEye"], file + " leftEye", times_from_first,
                &Frame::eye_yaw_deg);
    ExpectTrack(tracks["rightEye"], file + " rightEye", times_from_first,
                &Frame::eye_yaw_deg);
  }

  TempDir scratch_;
  std::string node_;
  std::vector<Frame> expected_;
};

TEST_P(ConsumersTest, KhronosValidatorReportsNoErrors) {
  const std::string gltf = Export("gltf");
  const std::string glb = Export("glb");
  const SubprocessResult r = Node("validate_gltf.mjs", {gltf, glb});
  EXPECT_TRUE(r.ok()) << r.stdout_text << r.Describe();
  std::istringstream lines(r.stdout_text);
  std::string line;
  int reports = 0;
  while (std::getline(lines, line)) {
    const json report = json::parse(line, nullptr, false);
    ASSERT_FALSE(report.is_discarded()) << line;
    EXPECT_EQ(report["errors"], 0) << line;
    // The nodes carry no mesh, which the validator notes as information
    // (NODE_EMPTY); anything it warns about is a defect of the export.
    EXPECT_EQ(report["warnings"], 0) << line;
    ++reports;
  }
  EXPECT_EQ(reports, 2) << r.stdout_text;
}

TEST_P(ConsumersTest, ThreeGltfLoaderReadsTheFrames) {
  ExpectThreeReadback(Export("gltf"), 1.0, /*times_from_first=*/false);
}

TEST_P(ConsumersTest, ThreeGltfLoaderReadsTheGlbFrames) {
  ExpectThreeReadback(Export("glb"), 1.0, /*times_from_first=*/false);
}

TEST_P(ConsumersTest, ThreeBvhLoaderReadsTheFrames) {
  ExpectThreeReadback(Export("bvh"), kCentimetresPerMetre,
                      /*times_from_first=*/true);
}

INSTANTIATE_TEST_SUITE_P(Cases, ConsumersTest, ::testing::ValuesIn(kCases),
                         [](const auto& info) { return info.param.name; });

// A gaze script with pitch and blinks, written by the library as the
// script command writes it, read by the validator and by three.js.
TEST(ScriptConsumersTest, ValidatorAndThreeReadYawPitchAndLids) {
  const std::string node = FindOnPath("node");
  ASSERT_FALSE(node.empty()) << "node is not on PATH";
  TempDir scratch;
  ASSERT_TRUE(scratch.ok());
  const std::vector<Frame> frames = ScriptFrames();
  ASSERT_FALSE(frames.empty());
  exporter::ClipInfo info;
  info.fps = ExportScript().fps;
  info.mode = ExportScript().mode;
  info.channels = {.pitch = true, .eyelid = true, .target = true};
  std::vector<std::string> files;
  for (const char* format : {"gltf", "glb", "bvh"}) {
    const std::string file = scratch.File(std::string("script.") + format);
    std::ofstream out(file, std::ios::binary);
    auto writer = *exporter::MakeFrameWriter(format, &out);
    ASSERT_TRUE(writer->Begin(info).ok());
    for (const Frame& f : frames) ASSERT_TRUE(writer->Write(f).ok());
    ASSERT_TRUE(writer->Finish().ok());
    files.push_back(file);
  }
  auto run = [&](const char* script, const std::vector<std::string>& args) {
    std::vector<std::string> argv = {
        node, std::string(kExportTestDir) + "/js/" + script};
    argv.insert(argv.end(), args.begin(), args.end());
    return RunTool(argv, {{"HEADEYE_TOOLS_DIR", kToolsDir}});
  };
  const SubprocessResult v = run("validate_gltf.mjs", {files[0], files[1]});
  EXPECT_TRUE(v.ok()) << v.stdout_text << v.Describe();
  std::istringstream lines(v.stdout_text);
  std::string line;
  int reports = 0;
  while (std::getline(lines, line)) {
    const json report = json::parse(line, nullptr, false);
    ASSERT_FALSE(report.is_discarded()) << line;
    EXPECT_EQ(report["errors"], 0) << line;
    EXPECT_EQ(report["warnings"], 0) << line;
    ++reports;
  }
  EXPECT_EQ(reports, 2);

  for (size_t k = 0; k < files.size(); ++k) {
    SCOPED_TRACE(files[k]);
    const bool bvh = k == 2;
    const SubprocessResult r = run("three_readback.mjs", {files[k]});
    ASSERT_TRUE(r.ok()) << r.Describe();
    const json out = json::parse(r.stdout_text, nullptr, false);
    ASSERT_FALSE(out.is_discarded()) << r.stdout_text;
    for (const char* lid : {"leftUpperLid", "rightUpperLid"}) {
      ASSERT_TRUE(out["nodes"].contains(lid)) << lid;
      EXPECT_EQ(out["nodes"][lid]["parent"], "head") << lid;
    }
    const json& tracks = out["tracks"];
    ExpectThreeTrack(tracks["head"], "head", frames, info.fps, bvh,
                     &Frame::head_yaw_deg, &Frame::head_pitch_deg);
    for (const char* eye : {"leftEye", "rightEye"}) {
      ExpectThreeTrack(tracks[eye], eye, frames, info.fps, bvh,
                       &Frame::eye_yaw_deg, &Frame::eye_pitch_deg);
    }
    for (const char* lid : {"leftUpperLid", "rightUpperLid"}) {
      const json& pitch = tracks[lid]["pitch_deg"];
      ASSERT_EQ(pitch.size(), frames.size()) << lid;
      for (size_t i = 0; i < frames.size(); ++i) {
        // The lid turns down by closure x kLidClosedDeg: pitch -60 c.
        ASSERT_TRUE(Near(-pitch[i].get<double>(),
                         exporter::kLidClosedDeg * frames[i].eyelid_closure,
                         kExportDeg,
                         std::string(lid) + " frame " + std::to_string(i)));
      }
    }
  }
}

// Blender's importers, one Blender run for every file of every case (its
// start-up dominates). Skipped with a message where Blender is absent.
TEST(BlenderImportTest, ImportsEveryFormatWithTheFrames) {
  std::string blender = FindOnPath("blender");
  if (const char* env = std::getenv("HEADEYE_BLENDER"); env && *env) {
    blender = env;
  }
  if (blender.empty()) {
    GTEST_SKIP() << "blender is not installed (apt-get install blender "
                    "python3-numpy to run this test)";
  }
  TempDir scratch;
  ASSERT_TRUE(scratch.ok());
  struct Exported {
    const ExportCase* c;
    std::string file;
    bool bvh;
  };
  std::vector<Exported> exported;
  for (const ExportCase& c : kCases) {
    for (const char* format : {"gltf", "glb", "bvh"}) {
      const std::string file = scratch.File(std::string(c.name) + "." + format);
      std::vector<std::string> argv = {kHeadeyeBinary, "synth"};
      for (const std::string& flag : c.Flags()) argv.push_back(flag);
      argv.push_back(std::string("--format=") + format);
      argv.push_back("--out=" + file);
      const SubprocessResult r = RunTool(argv);
      ASSERT_TRUE(r.ok()) << r.Describe();
      exported.push_back({&c, file, std::string(format) == "bvh"});
    }
  }
  const std::string report_path = scratch.File("blender.json");
  std::vector<std::string> argv = {
      blender,
      "-b",
      "--factory-startup",
      "--python-exit-code",
      "1",
      "--python",
      std::string(kExportTestDir) + "/blender_readback.py",
      "--",
      report_path};
  for (const Exported& e : exported) argv.push_back(e.file);
  const SubprocessResult r = RunTool(argv);
  ASSERT_TRUE(r.ok()) << r.stdout_text << r.Describe();
  const json report = json::parse(ReadFile(report_path), nullptr, false);
  ASSERT_FALSE(report.is_discarded()) << r.stdout_text;
  std::cout << "[ BLENDER  ] " << report["blender"].get<std::string>()
            << " imported " << exported.size() << " files\n";

  for (const Exported& e : exported) {
    const std::string name = e.file.substr(e.file.rfind('/') + 1);
    SCOPED_TRACE(name);
    const json& f = report["files"][name];
    ASSERT_TRUE(f.is_object()) << "no report for " << name;
    const std::vector<Frame> expected = ReferenceFrames(*e.c);
    ASSERT_EQ(f["key_frames"].size(), expected.size());
    ASSERT_EQ(f["head_yaw_deg"].size(), expected.size());
    EXPECT_TRUE(f["nodes"]["head"]["parent"].is_null());
    // Blender is Z up: a file offset (x, y, z) lands at (x, -z, y).
    const double unit = e.bvh ? kCentimetresPerMetre : 1.0;
    for (const auto& [eye, offset] :
         {std::pair{"leftEye", kLeftEyeOffsetM},
          std::pair{"rightEye", kRightEyeOffsetM}}) {
      EXPECT_EQ(f["nodes"][eye]["parent"], "head") << eye;
      const json& at = f["nodes"][eye]["offset_from_head"];
      EXPECT_TRUE(Near(at[0].get<double>(), offset[0] * unit, 1e-5 * unit));
      EXPECT_TRUE(Near(at[1].get<double>(), -offset[2] * unit, 1e-5 * unit));
      EXPECT_TRUE(Near(at[2].get<double>(), offset[1] * unit, 1e-5 * unit));
      ASSERT_EQ(f["eye_yaw_deg"][eye].size(), expected.size());
    }
    const double scene_fps = f["scene_fps"].get<double>();
    for (size_t i = 0; i < expected.size(); ++i) {
      const Frame& x = expected[i];
      const std::string at = "frame " + std::to_string(x.index);
      // glTF keys land at time * scene fps; BVH frames at 1, 2, 3, ...
      const double key =
          e.bvh ? 1.0 + static_cast<double>(i) : x.index / e.c->fps * scene_fps;
      ASSERT_TRUE(Near(f["key_frames"][i].get<double>(), key, 1e-3, at));
      ASSERT_TRUE(Near(f["head_yaw_deg"][i].get<double>(), x.head_yaw_deg,
                       kExportDeg, at + " head"));
      for (const char* eye : {"leftEye", "rightEye"}) {
        ASSERT_TRUE(Near(f["eye_yaw_deg"][eye][i].get<double>(), x.eye_yaw_deg,
                         kExportDeg, at + " " + eye));
      }
    }
    EXPECT_LT(f["max_off_axis"].get<double>(), 1e-5);
  }
}

// The formats and the plot through the remote back end: a real
// headeye-server on a free loopback port gives byte-for-byte the files and
// images the in-process model gives.
TEST(RemoteExportTest, FilesAndPlotsFromAServerEqualTheLocalOnes) {
  TempDir scratch;
  ASSERT_TRUE(scratch.ok());
  ServerProcess server;
  ASSERT_TRUE(server.Start({"--log-level=warn"}));
  struct Output {
    std::string command;
    std::string extension;
    std::vector<std::string> extra;
  };
  const Output outputs[] = {
      {"synth", "gltf", {"--format=gltf"}}, {"synth", "glb", {"--format=glb"}},
      {"synth", "bvh", {"--format=bvh"}},   {"plot", "png", {}},
      {"plot", "svg", {"--compare-modes"}},
  };
  for (const ExportCase& c : kCases) {
    for (const Output& o : outputs) {
      SCOPED_TRACE(std::string(c.name) + " " + o.command + " " + o.extension);
      std::string files[2];
      for (int remote = 0; remote < 2; ++remote) {
        files[remote] =
            scratch.File(std::string(c.name) +
                         (remote ? ".remote." : ".local.") + o.extension);
        std::vector<std::string> argv = {kHeadeyeBinary, o.command};
        for (const std::string& flag : c.Flags()) {
          argv.push_back(remote && flag == "--local"
                             ? "--target=" + server.target()
                             : flag);
        }
        argv.insert(argv.end(), o.extra.begin(), o.extra.end());
        argv.push_back("--out=" + files[remote]);
        const SubprocessResult r = RunTool(argv);
        ASSERT_TRUE(r.ok()) << r.Describe() << server.Log();
      }
      const std::string local = ReadFile(files[0]);
      EXPECT_FALSE(local.empty());
      EXPECT_TRUE(local == ReadFile(files[1]))
          << files[0] << " and " << files[1] << " differ";
    }
  }
}

}  // namespace
}  // namespace headeye::testing
