// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// The outputs for real rigs: rig files and the writers' flags refused with
// their field path or flag (first), the per-eye, aim and upper-lid columns,
// the ARKit weights against their formulas on every frame of sweeps, the
// named rigs' glTF, GLB and BVH files read back by three.js as rest * delta
// with the rigs' bone names, and VRM Animation files checked by the Khronos
// validator and read back by @pixiv/three-vrm-animation. Frames are built
// here (per-eye angles apart, lids lifted, blinks) as well as taken from the
// model, so every channel the writers carry is exercised whatever the model
// produces today.

#include <cctype>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "absl/strings/numbers.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "client/cli/clip.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "headeye/export/bvh_writer.h"
#include "headeye/export/frame_writer.h"
#include "headeye/export/gltf_writer.h"
#include "headeye/export/named_rig.h"
#include "headeye/export/rig.h"
#include "nlohmann/json.hpp"
#include "tests/support/export_cases.h"
#include "tests/support/temp_dir.h"

namespace headeye::testing {
namespace {

using exporter::NamedRig;
using exporter::RigJointId;
using nlohmann::json;
using ::testing::HasSubstr;
using ::testing::StartsWith;

constexpr double kPi = 3.14159265358979323846;
constexpr double kRigDeg = 1e-3;  // The readback bound of the contract.

// ---------------------------------------------------------------------------
// Quaternions, written independently of the writers' closed forms: axis
// rotations multiplied.

struct Q {
  double x = 0, y = 0, z = 0, w = 1;
};
Q Mul(const Q& a, const Q& b) {
  return {a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
          a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x,
          a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w,
          a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z};
}
Q Inv(const Q& q) { return {-q.x, -q.y, -q.z, q.w}; }
Q Axis(double ax, double ay, double az, double deg) {
  const double h = deg * kPi / 360.0;
  return {ax * std::sin(h), ay * std::sin(h), az * std::sin(h), std::cos(h)};
}
// D(yaw, pitch) = R_Y(yaw) R_X(-pitch).
Q D(double yaw, double pitch) {
  return Mul(Axis(0, 1, 0, yaw), Axis(1, 0, 0, -pitch));
}
// The angle of the rotation from a to b, degrees: 2 atan2(|v|, |w|) of
// a^-1 b, well conditioned near 0 (acos of the dot product is not, for
// float32 quaternions whose norm is off 1 by 1e-7).
double AngleDeg(const Q& a, const Q& b) {
  const Q r = Mul(Inv(a), b);
  const double norm = std::sqrt(a.x * a.x + a.y * a.y + a.z * a.z + a.w * a.w);
  const double v = std::sqrt(r.x * r.x + r.y * r.y + r.z * r.z) / norm;
  return 2.0 * std::atan2(v, std::abs(r.w) / norm) * 180.0 / kPi;
}
Q Rest(const exporter::RigJoint& j) {
  return {j.rest[0], j.rest[1], j.rest[2], j.rest[3]};
}

// ---------------------------------------------------------------------------
// Frames built to exercise every channel: head and eyes sweeping yaw and
// pitch, the eyes apart (converging and diverging), blinks, lids lifted and
// lowered, a moving target at a distance.

std::vector<Frame> SweepFrames(int n = 61, double fps = 30.0) {
  std::vector<Frame> frames;
  for (int i = 0; i < n; ++i) {
    Frame f;
    f.index = static_cast<uint32_t>(i);
    f.time_s = i / fps;
    const double u = static_cast<double>(i) / (n - 1);
    f.head_yaw_deg = -70.0 + 140.0 * u;
    f.head_pitch_deg = 35.0 * std::sin(6.0 * u);
    f.left_eye_yaw_deg = 55.0 * std::sin(9.0 * u) + 4.0;
    f.right_eye_yaw_deg = f.left_eye_yaw_deg - 8.0 * std::cos(3.0 * u);
    f.left_eye_pitch_deg = 50.0 * std::cos(7.0 * u);
    f.right_eye_pitch_deg = f.left_eye_pitch_deg + 1.5 * std::sin(5.0 * u);
    f.eye_yaw_deg = 0.5 * (f.left_eye_yaw_deg + f.right_eye_yaw_deg);
    f.eye_pitch_deg = 0.5 * (f.left_eye_pitch_deg + f.right_eye_pitch_deg);
    f.gaze_yaw_deg = f.head_yaw_deg + f.eye_yaw_deg;
    f.gaze_pitch_deg = f.head_pitch_deg + f.eye_pitch_deg;
    f.eyelid_closure = (i % 10) / 9.0;
    f.upper_lid_deg = 40.0 * std::sin(4.0 * u);
    f.target_index = static_cast<uint32_t>(i / 20);
    f.target_yaw_deg = 60.0 * std::cos(2.0 * u);
    f.target_pitch_deg = -20.0 + 30.0 * u;
    f.fixation_distance_m = 0.4 + u;
    f.eye_phase = EyePhase::kFixation;
    f.head_phase = HeadPhase::kHold;
    frames.push_back(f);
  }
  return frames;
}

exporter::ClipInfo SweepInfo(ChannelSet channels = ChannelSet::All()) {
  exporter::ClipInfo info;
  info.fps = 30.0;
  info.channels = channels;
  info.mode = SynthesisMode::kNatural;
  return info;
}

std::string Write(exporter::FrameWriter& writer, const exporter::ClipInfo& info,
                  const std::vector<Frame>& frames, std::ostringstream& out) {
  EXPECT_TRUE(writer.Begin(info).ok());
  for (const Frame& f : frames) EXPECT_TRUE(writer.Write(f).ok());
  EXPECT_TRUE(writer.Finish().ok());
  return out.str();
}

std::string WriteFormat(const std::string& format,
                        const exporter::WriterOptions& options,
                        const exporter::ClipInfo& info,
                        const std::vector<Frame>& frames) {
  std::ostringstream out;
  auto writer = exporter::MakeFrameWriter(format, &out, options);
  EXPECT_TRUE(writer.ok()) << writer.status();
  if (!writer.ok()) return "";
  return Write(**writer, info, frames, out);
}

std::vector<std::vector<std::string>> CsvRows(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  for (absl::string_view line : absl::StrSplit(text, '\n', absl::SkipEmpty())) {
    rows.push_back(absl::StrSplit(line, ','));
  }
  return rows;
}

double Number(const std::string& text) {
  double value = 0;
  EXPECT_TRUE(absl::SimpleAtod(text, &value)) << text;
  return value;
}

// ---------------------------------------------------------------------------
// Invalid input first.

absl::Status RigError(const std::string& text) {
  return exporter::ParseRigFile(text).status();
}

TEST(RigFileTest, RefusesEachBadFieldNamingItsPath) {
  const std::string eyes =
      R"("leftEye": {"bone": "L"}, "rightEye": {"bone": "R"})";
  const struct {
    std::string text;
    std::string starts;
  } cases[] = {
      {"{", "(top level): not JSON"},
      {"[]", "(top level): must be an object"},
      {R"({"joints": {}, "joints": {}})", "joints: given twice"},
      {R"({"name": "a", "color": 1, "joints": {}})", "color: unknown field"},
      {R"({"name": 3, "joints": {}})", "name: must be a non-empty string"},
      {R"({"name": "a"})", "joints: required"},
      {R"({"joints": []})", "joints: must be an object"},
      {R"({"joints": {)" + eyes + "}}", "joints.head: required"},
      {R"({"joints": {"head": {"bone": "H"}, "leftEye": {"bone": "L"}}})",
       "joints.rightEye: required"},
      {R"({"joints": {"head": {"bone": "H"}, "nose": {}, )" + eyes + "}}",
       "joints.nose: unknown field"},
      {R"({"joints": {"head": {}, )" + eyes + "}}",
       "joints.head.bone: required"},
      {R"({"joints": {"head": {"bone": ""}, )" + eyes + "}}",
       "joints.head.bone: must be a non-empty string"},
      {R"({"joints": {"head": {"bone": "H", "scale": 2}, )" + eyes + "}}",
       "joints.head.scale: unknown field"},
      {R"({"joints": {"head": {"bone": "H", "rest": [0, 0, 1]}, )" + eyes +
           "}}",
       "joints.head.rest: must be an array of 4 numbers"},
      {R"({"joints": {"head": {"bone": "H", "rest": [0, 0, "1", 0]}, )" + eyes +
           "}}",
       "joints.head.rest[2]: must be a number"},
      {R"({"joints": {"head": {"bone": "H", "rest": [0, 0, 0, 2]}, )" + eyes +
           "}}",
       "joints.head.rest: must be a unit quaternion"},
      {R"({"joints": {"head": {"bone": "H", "offset_m": [0, 1]}, )" + eyes +
           "}}",
       "joints.head.offset_m: must be an array of 3 numbers"},
      {R"({"joints": {"head": {"bone": "H"}, "leftEye": {"bone": "L", "parent": "neck"}, "rightEye": {"bone": "R"}}})",
       "joints.leftEye.parent: must be \"head\""},
      {R"({"joints": {"head": {"bone": "H", "parent": "neck"}, )" + eyes + "}}",
       "joints.head.parent: must be null or \"\""},
      {R"({"neck_share": 1.5, "joints": {"head": {"bone": "H"}, )" + eyes +
           "}}",
       "neck_share: must be in [0, 1]"},
      {R"({"neck_share": "half", "joints": {"head": {"bone": "H"}, )" + eyes +
           "}}",
       "neck_share: must be a number"},
      {R"({"neck_share": 0.5, "joints": {"head": {"bone": "H"}, )" + eyes +
           "}}",
       "neck_share: must be 0 without a joints.neck"},
      {R"({"joints": {"head": {"bone": "L"}, )" + eyes + "}}",
       "joints.leftEye.bone: 'L' names another joint's bone too"},
  };
  for (const auto& c : cases) {
    const absl::Status s = RigError(c.text);
    EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument) << c.text;
    EXPECT_THAT(std::string(s.message()), StartsWith(c.starts)) << c.text;
  }
}

TEST(RigFileTest, ReadsAFullFileAndNormalizesTheRest) {
  absl::StatusOr<NamedRig> rig = exporter::ParseRigFile(R"({
    "name": "bip", "neck_share": 0.25,
    "joints": {
      "neck": {"bone": "Bip Neck", "rest": [0, 0, 0.7071068, 0.7071068]},
      "head": {"bone": "Bip Head", "parent": "neck", "offset_m": [0, 0.2, 0]},
      "leftEye": {"bone": "Bip LEye", "parent": "head"},
      "rightEye": {"bone": "Bip REye"},
      "leftUpperLid": {"bone": "Bip LLid"}
    }})");
  ASSERT_TRUE(rig.ok()) << rig.status();
  EXPECT_EQ(rig->name, "bip");
  EXPECT_EQ(rig->neck_share, 0.25);
  EXPECT_TRUE(rig->has_neck());
  EXPECT_EQ(rig->joint(RigJointId::kHead).bone, "Bip Head");
  EXPECT_EQ(rig->joint(RigJointId::kHead).offset_m[1], 0.2);
  EXPECT_EQ(rig->joint(RigJointId::kLeftEye).offset_m[0],
            exporter::kLeftEyeOffsetM[0]);
  EXPECT_TRUE(rig->joint(RigJointId::kLeftUpperLid).present);
  EXPECT_FALSE(rig->joint(RigJointId::kRightUpperLid).present);
  const auto& rest = rig->joint(RigJointId::kNeck).rest;
  EXPECT_NEAR(
      std::hypot(std::hypot(rest[0], rest[1]), std::hypot(rest[2], rest[3])),
      1.0, 1e-15);
}

TEST(RigFileTest, BuiltInRigsHaveTheirBoneNames) {
  const std::map<std::string, std::vector<std::string>> bones = {
      {"headeye",
       {"", "head", "leftEye", "rightEye", "leftUpperLid", "rightUpperLid"}},
      {"vrm", {"neck", "head", "leftEye", "rightEye", "", ""}},
      {"mixamo",
       {"mixamorig:Neck", "mixamorig:Head", "mixamorig:LeftEye",
        "mixamorig:RightEye", "", ""}},
      {"metahuman",
       {"neck_02", "head", "FACIAL_L_Eye", "FACIAL_R_Eye", "", ""}},
  };
  EXPECT_THAT(exporter::BuiltInRigNames(),
              ::testing::ElementsAre("headeye", "vrm", "mixamo", "metahuman"));
  for (const auto& [name, want] : bones) {
    absl::StatusOr<NamedRig> rig = exporter::BuiltInRig(name);
    ASSERT_TRUE(rig.ok()) << name;
    EXPECT_EQ(rig->neck_share, 0.0) << name;
    for (int j = 0; j < exporter::kRigJointCount; ++j) {
      EXPECT_EQ(rig->joints[j].present, !want[j].empty()) << name << j;
      EXPECT_EQ(rig->joints[j].bone, want[j]) << name << j;
    }
  }
  const absl::Status unknown = exporter::BuiltInRig("unreal").status();
  EXPECT_THAT(std::string(unknown.message()),
              HasSubstr("headeye, vrm, mixamo, metahuman"));
}

cli::CliOptions OutputOptions(const std::string& format) {
  cli::CliOptions o;
  o.format = format;
  return o;
}

TEST(OutputFlagsTest, RefusesBadFlagsNamingThemAndTheirRange) {
  TempDir dir;
  ASSERT_TRUE(dir.ok());
  const std::string bad_rig = dir.File("bad.json");
  ASSERT_TRUE(WriteFile(bad_rig, R"({"joints": {"head": {"bone": 1}}})"));
  struct Case {
    std::string what;
    cli::CliOptions options;
    absl::StatusCode code;
    std::string starts;
  };
  std::vector<Case> cases;
  auto add = [&](std::string what, std::string format,
                 void (*set)(cli::CliOptions&, const std::string&),
                 std::string value, std::string starts,
                 absl::StatusCode code = absl::StatusCode::kInvalidArgument) {
    cli::CliOptions o = OutputOptions(format);
    set(o, value);
    cases.push_back({what, o, code, starts});
  };
  auto out_deg = [](cli::CliOptions& o, const std::string& v) {
    o.arkit_out_deg = v;
  };
  auto in_deg = [](cli::CliOptions& o, const std::string& v) {
    o.arkit_in_deg = v;
  };
  auto up_deg = [](cli::CliOptions& o, const std::string& v) {
    o.arkit_up_deg = v;
  };
  auto down_deg = [](cli::CliOptions& o, const std::string& v) {
    o.arkit_down_deg = v;
  };
  auto rig = [](cli::CliOptions& o, const std::string& v) { o.rig = v; };
  auto share = [](cli::CliOptions& o, const std::string& v) {
    o.neck_share = v;
  };
  auto rig_and_share = [](cli::CliOptions& o, const std::string& v) {
    o.rig = "mixamo";
    o.neck_share = v;
  };
  for (const char* v : {"0", "-5", "90.5", "nan", "inf", "ten"}) {
    add("out", "arkit-csv", out_deg, v,
        "--arkit-out-deg: must be a finite number of degrees in (0, 90]");
    add("in", "arkit-csv", in_deg, v,
        "--arkit-in-deg: must be a finite number of degrees in (0, 90]");
    add("up", "arkit-csv", up_deg, v,
        "--arkit-up-deg: must be a finite number of degrees in (0, 90]");
    add("down", "arkit-csv", down_deg, v,
        "--arkit-down-deg: must be a finite number of degrees in (0, 90]");
  }
  add("arkit flag on csv", "csv", out_deg, "30",
      "--arkit-out-deg: only with --format arkit-csv");
  add("rig on csv", "csv", rig, "mixamo",
      "--rig: only with --format gltf, glb, bvh or vrma");
  add("rig on arkit", "arkit-csv", rig, "vrm",
      "--rig: only with --format gltf, glb, bvh or vrma");
  add("share on jsonl", "jsonl", share, "0.5",
      "--neck-share: only with --format gltf, glb, bvh or vrma");
  add("unknown rig", "glb", rig, "unreal", "--rig: must be one of headeye");
  add("missing file", "bvh", rig, dir.File("none.json"), "--rig: cannot read",
      absl::StatusCode::kNotFound);
  add("bad file", "gltf", rig, bad_rig,
      "--rig: " + bad_rig + ": joints.head.bone: must be a non-empty string");
  for (const char* v : {"-0.1", "1.01", "nan", "half"}) {
    add("share range", "glb", rig_and_share, v,
        "--neck-share: must be a number in [0, 1]");
  }
  add("share without neck", "glb", share, "0.5",
      "--neck-share: the rig 'headeye' has no neck");
  for (const Case& c : cases) {
    absl::StatusOr<cli::FrameOutput> out = cli::FrameOutputFrom(c.options);
    ASSERT_FALSE(out.ok()) << c.what;
    EXPECT_EQ(out.status().code(), c.code) << c.what;
    EXPECT_THAT(std::string(out.status().message()), StartsWith(c.starts))
        << c.what;
  }
  // And the good ones.
  cli::CliOptions ok = OutputOptions("arkit-csv");
  ok.arkit_out_deg = "90";
  ok.arkit_down_deg = "0.5";
  absl::StatusOr<cli::FrameOutput> arkit = cli::FrameOutputFrom(ok);
  ASSERT_TRUE(arkit.ok()) << arkit.status();
  EXPECT_EQ(arkit->writer.arkit.out_deg, 90.0);
  EXPECT_EQ(arkit->writer.arkit.in_deg, 45.0);
  EXPECT_EQ(arkit->writer.arkit.down_deg, 0.5);
  cli::CliOptions vrma = OutputOptions("vrma");
  vrma.neck_share = "0.3";
  absl::StatusOr<cli::FrameOutput> v = cli::FrameOutputFrom(vrma);
  ASSERT_TRUE(v.ok()) << v.status();
  EXPECT_EQ(v->writer.rig->name, "vrm");
  EXPECT_EQ(v->writer.rig->neck_share, 0.3);
  // The writers refuse bad ranges too (behave and live reuse them).
  exporter::WriterOptions bad;
  bad.arkit.up_deg = 0.0;
  std::ostringstream sink;
  EXPECT_THAT(std::string(exporter::MakeFrameWriter("arkit-csv", &sink, bad)
                              .status()
                              .message()),
              StartsWith("--arkit-up-deg: "));
}

// ---------------------------------------------------------------------------
// Text columns.

TEST(ChannelColumnsTest, EachNewChannelAddsItsColumnsWithTheFrameValues) {
  const std::vector<Frame> frames = SweepFrames(5);
  struct {
    ChannelSet channels;
    std::vector<std::string> columns;
    std::vector<double Frame::*> fields;
  } cases[] = {
      {{.eyes = true},
       {"left_eye_yaw_deg", "right_eye_yaw_deg", "left_eye_pitch_deg",
        "right_eye_pitch_deg"},
       {&Frame::left_eye_yaw_deg, &Frame::right_eye_yaw_deg,
        &Frame::left_eye_pitch_deg, &Frame::right_eye_pitch_deg}},
      {{.aim = true},
       {"target_yaw_deg", "target_pitch_deg", "fixation_distance_m"},
       {&Frame::target_yaw_deg, &Frame::target_pitch_deg,
        &Frame::fixation_distance_m}},
      {{.upper_lid = true}, {"upper_lid_deg"}, {&Frame::upper_lid_deg}},
  };
  for (const auto& c : cases) {
    const std::string csv =
        WriteFormat("csv", {}, SweepInfo(c.channels), frames);
    const auto rows = CsvRows(csv);
    ASSERT_EQ(rows.size(), frames.size() + 1);
    ASSERT_EQ(rows[0].size(), 7 + c.columns.size());
    for (size_t k = 0; k < c.columns.size(); ++k) {
      EXPECT_EQ(rows[0][7 + k], c.columns[k]);
      for (size_t i = 0; i < frames.size(); ++i) {
        EXPECT_EQ(Number(rows[i + 1][7 + k]), frames[i].*c.fields[k])
            << c.columns[k] << " frame " << i;
      }
    }
    const std::string jsonl =
        WriteFormat("jsonl", {}, SweepInfo(c.channels), frames);
    std::istringstream lines(jsonl);
    std::string line;
    for (size_t i = 0; std::getline(lines, line); ++i) {
      const json object = json::parse(line);
      EXPECT_EQ(object.size(), 7 + c.columns.size());
      for (size_t k = 0; k < c.columns.size(); ++k) {
        EXPECT_EQ(object.at(c.columns[k]).get<double>(),
                  frames[i].*c.fields[k]);
      }
    }
  }
  // All of them: the script's columns, then eyes, aim, upper lid.
  EXPECT_EQ(exporter::CsvHeader(ChannelSet::All()),
            std::string(exporter::kCsvHeader) + "," +
                exporter::kCsvScriptColumns + "," + exporter::kCsvEyeColumns +
                "," + exporter::kCsvAimColumns + ",upper_lid_deg");
}

TEST(ChannelColumnsTest, ScriptsCarryTheChannelsTheirTargetsAndLifeMake) {
  GazeScript script = ExportScript();
  EXPECT_EQ(ScriptChannels(script),
            (ChannelSet{.pitch = true, .eyelid = true, .target = true}));
  script.targets[1].position = Vec3{0.1, 0.0, 0.6};
  EXPECT_EQ(ScriptChannels(script), (ChannelSet{.pitch = true,
                                                .eyelid = true,
                                                .target = true,
                                                .eyes = true,
                                                .aim = true}));
  script.targets[1].position.reset();
  script.targets[2].path = {{0.0, 10.0, 0.0}, {1.0, 20.0, 0.0}};
  EXPECT_TRUE(ScriptChannels(script).eyes);
  script.targets[2].path.clear();
  script.life.lids_follow_gaze = true;
  EXPECT_EQ(
      ScriptChannels(script),
      (ChannelSet{
          .pitch = true, .eyelid = true, .target = true, .upper_lid = true}));
}

// ---------------------------------------------------------------------------
// ARKit.

double C(double x) { return std::min(1.0, std::max(0.0, x)); }

// The 17 values after time_s the contract gives for `f`.
std::vector<double> ArkitExpected(const Frame& f,
                                  const exporter::ArkitRanges& r) {
  return {f.eyelid_closure,
          C(-f.left_eye_pitch_deg / r.down_deg),
          C(-f.left_eye_yaw_deg / r.in_deg),
          C(f.left_eye_yaw_deg / r.out_deg),
          C(f.left_eye_pitch_deg / r.up_deg),
          0.0,
          C(f.upper_lid_deg / r.up_deg),
          f.eyelid_closure,
          C(-f.right_eye_pitch_deg / r.down_deg),
          C(f.right_eye_yaw_deg / r.in_deg),
          C(-f.right_eye_yaw_deg / r.out_deg),
          C(f.right_eye_pitch_deg / r.up_deg),
          0.0,
          C(f.upper_lid_deg / r.up_deg),
          f.head_yaw_deg,
          f.head_pitch_deg,
          0.0};
}

const char kArkitHeader[] =
    "time_s,eyeBlinkLeft,eyeLookDownLeft,eyeLookInLeft,eyeLookOutLeft,"
    "eyeLookUpLeft,eyeSquintLeft,eyeWideLeft,eyeBlinkRight,eyeLookDownRight,"
    "eyeLookInRight,eyeLookOutRight,eyeLookUpRight,eyeSquintRight,"
    "eyeWideRight,headYaw,headPitch,headRoll";

void ExpectArkitRows(const std::string& csv, const std::vector<Frame>& frames,
                     const exporter::ArkitRanges& ranges) {
  const auto rows = CsvRows(csv);
  ASSERT_EQ(rows.size(), frames.size() + 1);
  ASSERT_EQ(absl::StrJoin(rows[0], ","), kArkitHeader);
  for (size_t i = 0; i < frames.size(); ++i) {
    const auto& row = rows[i + 1];
    ASSERT_EQ(row.size(), 18u) << i;
    EXPECT_EQ(Number(row[0]), frames[i].time_s);
    const std::vector<double> want = ArkitExpected(frames[i], ranges);
    for (size_t k = 0; k < want.size(); ++k) {
      ASSERT_EQ(Number(row[k + 1]), want[k])
          << rows[0][k + 1] << " of frame " << i;
    }
  }
}

TEST(ArkitTest, WeightsEqualTheFormulasOnEveryFrameOfASweep) {
  // Yaw and pitch through and past every range, each eye its own, blinks,
  // lids lifted and lowered.
  const std::vector<Frame> frames = SweepFrames(241);
  bool saturated = false, apart = false;
  for (const Frame& f : frames) {
    saturated = saturated || std::abs(f.left_eye_yaw_deg) > 45.0;
    apart = apart || f.left_eye_yaw_deg != f.right_eye_yaw_deg;
  }
  ASSERT_TRUE(saturated && apart);
  for (const exporter::ArkitRanges& ranges :
       {exporter::ArkitRanges{}, exporter::ArkitRanges{20.0, 35.0, 10.0, 90.0},
        exporter::ArkitRanges{90.0, 0.25, 60.0, 5.0}}) {
    exporter::WriterOptions options;
    options.arkit = ranges;
    ExpectArkitRows(WriteFormat("arkit-csv", options, SweepInfo(), frames),
                    frames, ranges);
  }
  // A weight is in [0, 1] and a look weight is 0 on the other side.
  for (const Frame& f : frames) {
    const auto w = exporter::ArkitEyeWeights(f, {});
    for (double x : w) EXPECT_TRUE(x >= 0.0 && x <= 1.0);
    EXPECT_TRUE(w[2] == 0.0 || w[3] == 0.0);
    EXPECT_TRUE(w[9] == 0.0 || w[10] == 0.0);
  }
}

TEST(ArkitTest, TheCliWritesTheFormulasOfTheClipsFrames) {
  TempDir dir;
  ASSERT_TRUE(dir.ok());
  // Angles at infinity sweeping yaw and pitch with blinks, and near points
  // (a point at 0.35 m, a path passing at 2 m) whose eyes differ.
  const std::string angles = dir.File("angles.json");
  ASSERT_TRUE(WriteFile(angles, R"({"fps": 60, "mode": "SYNTHESIS_MODE_NATURAL",
    "blinks": true, "seed": 4, "targets": [
      {"onset_s": 0.1, "yaw_deg": 60, "pitch_deg": 25},
      {"onset_s": 1.0, "yaw_deg": -70, "pitch_deg": -35},
      {"onset_s": 2.0, "yaw_deg": 15, "pitch_deg": 40, "display_time_s": 1}]})"));
  const std::string points = dir.File("points.json");
  ASSERT_TRUE(WriteFile(points, R"({"fps": 60, "mode": "SYNTHESIS_MODE_NATURAL",
    "blinks": true, "seed": 2, "targets": [
      {"onset_s": 0.2, "position": {"x_m": 0.15, "y_m": 0.05, "z_m": 0.4},
       "display_time_s": 1.0},
      {"onset_s": 1.2, "display_time_s": 2.5, "path": [
        {"time_s": 0, "position": {"x_m": -1.5, "y_m": 0.1, "z_m": 2.0}},
        {"time_s": 2.0, "position": {"x_m": 1.5, "y_m": 0.1, "z_m": 2.0}}]}]})"));
  struct Case {
    std::string script;
    std::vector<std::string> extra;
  };
  const std::vector<Case> cases = {
      {angles, {}},
      {angles,
       {"--arkit-out-deg=20", "--arkit-in-deg=30", "--arkit-up-deg=15",
        "--arkit-down-deg=25"}},
      {points, {}},
  };
  for (const Case& c : cases) {
    const std::string& script = c.script;
    const std::vector<std::string>& extra = c.extra;
    std::vector<std::string> argv = {kHeadeyeBinary, "script", script,
                                     "--local", "--format=arkit-csv"};
    argv.insert(argv.end(), extra.begin(), extra.end());
    const SubprocessResult arkit = RunTool(argv);
    ASSERT_TRUE(arkit.ok()) << arkit.Describe();
    const SubprocessResult csv = RunTool(
        {kHeadeyeBinary, "script", script, "--local", "--all-channels"});
    ASSERT_TRUE(csv.ok()) << csv.Describe();
    const auto rows = CsvRows(csv.stdout_text);
    std::vector<Frame> frames;
    for (size_t i = 1; i < rows.size(); ++i) {
      Frame f;
      std::map<std::string, double> v;
      for (size_t k = 0; k < rows[0].size(); ++k) {
        if (rows[0][k] == "eye_phase" || rows[0][k] == "head_phase") continue;
        v[rows[0][k]] = Number(rows[i][k]);
      }
      f.time_s = v["time_s"];
      f.head_yaw_deg = v["head_yaw_deg"];
      f.head_pitch_deg = v["head_pitch_deg"];
      f.left_eye_yaw_deg = v["left_eye_yaw_deg"];
      f.right_eye_yaw_deg = v["right_eye_yaw_deg"];
      f.left_eye_pitch_deg = v["left_eye_pitch_deg"];
      f.right_eye_pitch_deg = v["right_eye_pitch_deg"];
      f.eyelid_closure = v["eyelid_closure"];
      f.upper_lid_deg = v["upper_lid_deg"];
      frames.push_back(f);
    }
    exporter::ArkitRanges ranges;
    if (!extra.empty()) ranges = {20.0, 30.0, 15.0, 25.0};
    bool blinked = false, apart = false;
    for (const Frame& f : frames) {
      blinked = blinked || f.eyelid_closure > 0.5;
      apart = apart || std::abs(f.left_eye_yaw_deg - f.right_eye_yaw_deg) > 1;
    }
    EXPECT_TRUE(blinked) << script;
    EXPECT_EQ(apart, script == points) << script;
    ExpectArkitRows(arkit.stdout_text, frames, ranges);
  }
}

// ---------------------------------------------------------------------------
// Rigs read back by three.js.

class ReadbackTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(dir_.ok());
    node_ = FindOnPath("node");
    ASSERT_FALSE(node_.empty()) << "node is not on PATH";
    ASSERT_FALSE(
        ReadFile(std::string(kToolsDir) +
                 "/node_modules/@pixiv/three-vrm-animation/package.json")
            .empty())
        << "tools/node_modules lacks three-vrm-animation; run npm ci in tools";
  }

  std::string Save(const std::string& name, const std::string& bytes) {
    const std::string path = dir_.File(name);
    EXPECT_TRUE(WriteFile(path, bytes));
    return path;
  }

  json Node(const std::string& script, const std::string& file) {
    const SubprocessResult r =
        RunTool({node_, std::string(kExportTestDir) + "/js/" + script, file},
                {{"HEADEYE_TOOLS_DIR", kToolsDir}});
    EXPECT_TRUE(r.ok()) << r.Describe();
    if (!r.ok()) return json();
    return json::parse(SplitLines(r.stdout_text).back());
  }

  TempDir dir_;
  std::string node_;
};

// The local rotation the rig's joint `id` must have at `f`: rest * delta.
Q Expected(const NamedRig& rig, RigJointId id, const Frame& f) {
  const Q head = D(f.head_yaw_deg, f.head_pitch_deg);
  const double s = rig.has_neck() ? rig.neck_share : 0.0;
  const Q neck = D(s * f.head_yaw_deg, s * f.head_pitch_deg);
  Q delta;
  switch (id) {
    case RigJointId::kNeck:
      delta = neck;
      break;
    case RigJointId::kHead:
      delta = Mul(Inv(neck), head);
      break;
    case RigJointId::kLeftEye:
      delta = D(f.left_eye_yaw_deg, f.left_eye_pitch_deg);
      break;
    case RigJointId::kRightEye:
      delta = D(f.right_eye_yaw_deg, f.right_eye_pitch_deg);
      break;
    default:
      delta =
          Axis(1, 0, 0,
               f.eyelid_closure * exporter::kLidClosedDeg - f.upper_lid_deg);
  }
  return Mul(Rest(rig.joint(id)), delta);
}

// The name three.js gives a glTF node (PropertyBinding.sanitizeNodeName):
// white space as '_', and the characters of its track-path syntax ([ ] . :
// /) dropped, so Mixamo's "mixamorig:Head" is "mixamorigHead" there. The
// file itself keeps the rig's names (checked on the JSON).
std::string ThreeName(const std::string& name) {
  std::string out;
  for (char c : name) {
    if (std::isspace(static_cast<unsigned char>(c))) {
      out.push_back('_');
    } else if (std::string_view("[].:/").find(c) == std::string_view::npos) {
      out.push_back(c);
    }
  }
  return out;
}

NamedRig AsThreeNames(NamedRig rig) {
  for (exporter::RigJoint& joint : rig.joints)
    joint.bone = ThreeName(joint.bone);
  return rig;
}

void ExpectTracks(const json& tracks, const NamedRig& rig,
                  const std::vector<Frame>& frames, const std::string& what,
                  bool with_lids) {
  size_t want_tracks = 0;
  for (int j = 0; j < exporter::kRigJointCount; ++j) {
    const RigJointId id = static_cast<RigJointId>(j);
    const exporter::RigJoint& joint = rig.joints[j];
    const bool lid =
        id == RigJointId::kLeftUpperLid || id == RigJointId::kRightUpperLid;
    const bool written = joint.present &&
                         (id != RigJointId::kNeck || rig.has_neck()) &&
                         (!lid || with_lids);
    ASSERT_EQ(tracks.contains(joint.bone) && !joint.bone.empty(), written)
        << what << " " << exporter::RigJointKey(id) << " '" << joint.bone
        << "'";
    if (!written) continue;
    ++want_tracks;
    const auto& values = tracks[joint.bone]["values"];
    ASSERT_EQ(values.size(), 4 * frames.size()) << what << joint.bone;
    double worst = 0;
    for (size_t i = 0; i < frames.size(); ++i) {
      const Q got{values[4 * i].get<double>(), values[4 * i + 1].get<double>(),
                  values[4 * i + 2].get<double>(),
                  values[4 * i + 3].get<double>()};
      worst = std::max(worst, AngleDeg(got, Expected(rig, id, frames[i])));
    }
    EXPECT_LT(worst, kRigDeg) << what << " " << joint.bone;
  }
  EXPECT_EQ(tracks.size(), want_tracks) << what << tracks.dump().substr(0, 200);
}

// Rigs: the four built-in ones (with a neck share where they have a neck)
// and a rig file with rests far from identity.
std::vector<NamedRig> TestRigs() {
  std::vector<NamedRig> rigs;
  for (const std::string& name : exporter::BuiltInRigNames()) {
    NamedRig rig = *exporter::BuiltInRig(name);
    if (rig.joint(RigJointId::kNeck).present) rig.neck_share = 0.4;
    rigs.push_back(rig);
  }
  absl::StatusOr<NamedRig> file = exporter::ParseRigFile(R"({
    "name": "tilted", "neck_share": 0.6,
    "joints": {
      "neck": {"bone": "Neck_J", "rest": [0.5, 0.5, 0.5, 0.5]},
      "head": {"bone": "Head_J", "parent": "neck",
               "rest": [0, 0, -0.7071067811865476, 0.7071067811865476]},
      "leftEye": {"bone": "Eye_L", "rest": [0.1, 0.2, 0.3, 0.9273618495495703]},
      "rightEye": {"bone": "Eye_R", "rest": [-0.1, 0.2, -0.3, 0.9273618495495703]},
      "leftUpperLid": {"bone": "Lid_L", "rest": [0, 0.7071067811865476, 0, 0.7071067811865476]},
      "rightUpperLid": {"bone": "Lid_R", "rest": [0, 0, 1, 0]}
    }})");
  EXPECT_TRUE(file.ok()) << file.status();
  if (file.ok()) rigs.push_back(*file);
  return rigs;
}

TEST_F(ReadbackTest, EachRigsGltfGlbAndBvhReadBackAsRestTimesDelta) {
  const std::vector<Frame> frames = SweepFrames();
  for (const NamedRig& rig : TestRigs()) {
    for (const std::string format : {"gltf", "glb", "bvh"}) {
      exporter::WriterOptions options;
      options.rig = rig;
      const std::string what = rig.name + " " + format;
      const std::string path =
          Save(rig.name + "." + format,
               WriteFormat(format, options, SweepInfo(), frames));
      json read = Node("rig_readback.mjs", path);
      ASSERT_TRUE(read.is_object()) << what;
      const NamedRig seen = format == "bvh" ? rig : AsThreeNames(rig);
      ExpectTracks(read["tracks"], seen, frames, what, /*with_lids=*/true);
      if (format == "gltf") {
        // The file names the rig's own bones.
        std::set<std::string> names;
        const json file = json::parse(ReadFile(path));
        for (const json& node : file["nodes"]) {
          names.insert(node["name"].get<std::string>());
        }
        for (const exporter::RigJoint& joint : rig.joints) {
          if (joint.present && !joint.bone.empty() &&
              (&joint != &rig.joint(RigJointId::kNeck) || rig.has_neck())) {
            EXPECT_TRUE(names.count(joint.bone)) << what << " " << joint.bone;
          }
        }
      }
      // The hierarchy: eyes under the head, the head under the neck.
      const json& nodes = read["nodes"];
      const std::string head = seen.joint(RigJointId::kHead).bone;
      ASSERT_TRUE(nodes.contains(head)) << what;
      EXPECT_EQ(nodes[seen.joint(RigJointId::kLeftEye).bone]["parent"], head)
          << what;
      if (rig.has_neck()) {
        EXPECT_EQ(nodes[head]["parent"], seen.joint(RigJointId::kNeck).bone)
            << what;
      }
      if (format != "bvh") {
        // The rest pose is the nodes' own rotation in glTF.
        for (const exporter::RigJoint& joint : seen.joints) {
          if (!joint.present || !nodes.contains(joint.bone)) continue;
          const auto& r = nodes[joint.bone]["rest"];
          EXPECT_LT(AngleDeg({r[0].get<double>(), r[1].get<double>(),
                              r[2].get<double>(), r[3].get<double>()},
                             Rest(joint)),
                    kRigDeg)
              << what << " rest of " << joint.bone;
        }
      }
    }
  }
}

TEST_F(ReadbackTest, WithoutLidsInTheClipNoLidJointsAreWritten) {
  const std::vector<Frame> frames = SweepFrames(10);
  NamedRig rig = *exporter::BuiltInRig("headeye");
  exporter::WriterOptions options;
  options.rig = rig;
  const std::string path =
      Save("nolids.glb",
           WriteFormat("glb", options, SweepInfo({.pitch = true, .eyes = true}),
                       frames));
  const json read = Node("rig_readback.mjs", path);
  ExpectTracks(read["tracks"], rig, frames, "no lids", /*with_lids=*/false);
}

TEST_F(ReadbackTest, VrmaPassesTheValidatorAndThreeVrmAnimationReadsIt) {
  const std::vector<Frame> frames = SweepFrames();
  for (double share : {0.0, 0.5}) {
    NamedRig rig = *exporter::BuiltInRig("vrm");
    rig.neck_share = share;
    exporter::WriterOptions options;
    options.rig = rig;
    const std::string path =
        Save("clip" + std::to_string(share) + ".vrma",
             WriteFormat("vrma", options, SweepInfo(), frames));
    // The Khronos validator: no errors, no warnings (the extension itself
    // is reported as an info, being outside Khronos's list).
    const json report = Node("validate_gltf.mjs", path);
    EXPECT_EQ(report["errors"], 0) << report.dump();
    EXPECT_EQ(report["warnings"], 0) << report.dump();
    const json read = Node("rig_readback.mjs", path);
    ASSERT_EQ(read["loader"], "VRMAnimationLoaderPlugin");
    const json& tracks = read["tracks"];
    const std::vector<std::pair<std::string, RigJointId>> bones = {
        {"neck", RigJointId::kNeck},
        {"head", RigJointId::kHead},
        {"leftEye", RigJointId::kLeftEye},
        {"rightEye", RigJointId::kRightEye}};
    EXPECT_EQ(tracks.size(), share > 0 ? 4u : 3u)
        << tracks.dump().substr(0, 300);
    for (const auto& [bone, id] : bones) {
      if (bone == "neck" && share == 0.0) {
        EXPECT_FALSE(tracks.contains("neck"));
        continue;
      }
      ASSERT_TRUE(tracks.contains(bone)) << bone;
      const auto& values = tracks[bone]["values"];
      const auto& times = tracks[bone]["times"];
      ASSERT_EQ(values.size(), 4 * frames.size());
      double worst = 0;
      for (size_t i = 0; i < frames.size(); ++i) {
        EXPECT_NEAR(times[i].get<double>(), frames[i].index / 30.0, 1e-6);
        const Q got{
            values[4 * i].get<double>(), values[4 * i + 1].get<double>(),
            values[4 * i + 2].get<double>(), values[4 * i + 3].get<double>()};
        worst = std::max(worst, AngleDeg(got, Expected(rig, id, frames[i])));
      }
      EXPECT_LT(worst, kRigDeg) << bone << " share " << share;
    }
    const auto& blink = read["expressions"]["blink"]["values"];
    ASSERT_EQ(blink.size(), frames.size());
    for (size_t i = 0; i < frames.size(); ++i) {
      EXPECT_NEAR(blink[i].get<double>(), frames[i].eyelid_closure, 1e-7) << i;
    }
  }
}

TEST_F(ReadbackTest, TheCliWritesVrmaOnlyToAFile) {
  const SubprocessResult no_out =
      RunTool({kHeadeyeBinary, "synth", "--angle=30", "--display-time=1",
               "--fps=30", "--local", "--format=vrma"});
  EXPECT_EQ(no_out.exit_code, 2) << no_out.Describe();
  EXPECT_THAT(no_out.stderr_text, HasSubstr("--out: required"));
  const std::string path = dir_.File("cli.vrma");
  const SubprocessResult r = RunTool(
      {kHeadeyeBinary, "synth", "--angle=-35", "--display-time=1", "--fps=30",
       "--local", "--format=vrma", "--out=" + path, "--neck-share=0.3"});
  ASSERT_TRUE(r.ok()) << r.Describe();
  const json read = Node("rig_readback.mjs", path);
  EXPECT_TRUE(read["tracks"].contains("neck"));
  EXPECT_TRUE(read["expressions"].contains("blink"));
}

TEST_F(ReadbackTest, TheCliTakesRigsRigFilesAndAllChannels) {
  const std::vector<std::string> shift = {kHeadeyeBinary, "synth",
                                          "--angle=40",   "--display-time=1",
                                          "--fps=30",     "--local"};
  auto run = [&](std::vector<std::string> extra) {
    std::vector<std::string> argv = shift;
    argv.insert(argv.end(), extra.begin(), extra.end());
    return RunTool(argv);
  };
  const SubprocessResult bvh =
      run({"--format=bvh", "--rig=metahuman", "--neck-share=0.5"});
  ASSERT_TRUE(bvh.ok()) << bvh.Describe();
  EXPECT_THAT(bvh.stdout_text, HasSubstr("ROOT neck_02\n"));
  EXPECT_THAT(bvh.stdout_text, HasSubstr("\tJOINT head\n"));
  EXPECT_THAT(bvh.stdout_text, HasSubstr("JOINT FACIAL_L_Eye\n"));
  EXPECT_THAT(bvh.stdout_text, HasSubstr("JOINT FACIAL_R_Eye\n"));
  const std::string rig = Save("rig.json", R"({"name": "r", "joints": {
      "head": {"bone": "Kopf"}, "leftEye": {"bone": "Auge L"},
      "rightEye": {"bone": "Auge R"}}})");
  const std::string glb = dir_.File("r.glb");
  const SubprocessResult made =
      run({"--format=glb", "--rig=" + rig, "--out=" + glb});
  ASSERT_TRUE(made.ok()) << made.Describe();
  const json read = Node("rig_readback.mjs", glb);
  EXPECT_TRUE(read["tracks"].contains("Kopf"));
  EXPECT_TRUE(read["tracks"].contains("Auge_L"));  // three.js: ' ' -> '_'.
  // A bad rig file is a usage error naming the field; nothing is written.
  const std::string bad = Save(
      "bad.json",
      R"({"joints": {"head": {"bone": "H", "rest": [0, 0, 0, 3]}, "leftEye": {"bone": "L"}, "rightEye": {"bone": "R"}}})");
  const SubprocessResult refused =
      run({"--format=glb", "--rig=" + bad, "--out=" + dir_.File("x.glb")});
  EXPECT_EQ(refused.exit_code, 2) << refused.Describe();
  EXPECT_THAT(
      refused.stderr_text,
      HasSubstr("--rig: " + bad + ": joints.head.rest: must be a unit"));
  EXPECT_TRUE(ReadFile(dir_.File("x.glb")).empty());
  // BVH splits names at white space: the rig with "Auge L" is refused there.
  const SubprocessResult spaced = run({"--format=bvh", "--rig=" + rig});
  EXPECT_EQ(spaced.exit_code, 2) << spaced.Describe();
  EXPECT_THAT(spaced.stderr_text,
              HasSubstr("--rig: " + rig +
                        ": joints.leftEye.bone: 'Auge L' has white space"));
  std::ostringstream sink;
  auto bvh_writer =
      exporter::MakeBvhWriter(&sink, *exporter::ParseRigFile(ReadFile(rig)));
  EXPECT_THAT(std::string(bvh_writer->Begin(SweepInfo()).message()),
              StartsWith("joints.leftEye.bone: "));
  // --all-channels: every frame field, for a single shift too.
  const SubprocessResult all = run({"--all-channels"});
  ASSERT_TRUE(all.ok()) << all.Describe();
  EXPECT_EQ(SplitLines(all.stdout_text).front(),
            exporter::CsvHeader(ChannelSet::All()));
  const SubprocessResult plain = run({});
  EXPECT_EQ(SplitLines(plain.stdout_text).front(), exporter::kCsvHeader);
}

TEST_F(ReadbackTest, APointScriptsEyesTurnApartInTheFile) {
  const std::string script = Save("near.json", R"({"fps": 30,
    "mode": "SYNTHESIS_MODE_NATURAL", "targets": [
      {"onset_s": 0.1, "position": {"x_m": -0.1, "y_m": 0.2, "z_m": 0.35}}]})");
  const SubprocessResult csv =
      RunTool({kHeadeyeBinary, "script", script, "--local", "--all-channels"});
  ASSERT_TRUE(csv.ok()) << csv.Describe();
  const auto rows = CsvRows(csv.stdout_text);
  std::map<std::string, size_t> column;
  for (size_t k = 0; k < rows[0].size(); ++k) column[rows[0][k]] = k;
  const std::string glb = dir_.File("near.glb");
  const SubprocessResult made =
      RunTool({kHeadeyeBinary, "script", script, "--local", "--format=glb",
               "--out=" + glb});
  ASSERT_TRUE(made.ok()) << made.Describe();
  const json read = Node("rig_readback.mjs", glb);
  std::vector<Frame> frames;
  double vergence = 0;
  for (size_t i = 1; i < rows.size(); ++i) {
    Frame f;
    auto at = [&](const char* name) { return Number(rows[i][column[name]]); };
    f.head_yaw_deg = at("head_yaw_deg");
    f.head_pitch_deg = at("head_pitch_deg");
    f.left_eye_yaw_deg = at("left_eye_yaw_deg");
    f.right_eye_yaw_deg = at("right_eye_yaw_deg");
    f.left_eye_pitch_deg = at("left_eye_pitch_deg");
    f.right_eye_pitch_deg = at("right_eye_pitch_deg");
    vergence =
        std::max(vergence, std::abs(f.left_eye_yaw_deg - f.right_eye_yaw_deg));
    frames.push_back(f);
  }
  EXPECT_GT(vergence, 5.0);  // 0.35 m away: the eyes converge by ~10 deg.
  const NamedRig rig = *exporter::BuiltInRig("headeye");
  for (RigJointId id :
       {RigJointId::kHead, RigJointId::kLeftEye, RigJointId::kRightEye}) {
    const auto& values = read["tracks"][rig.joint(id).bone]["values"];
    ASSERT_EQ(values.size(), 4 * frames.size());
    double worst = 0;
    for (size_t i = 0; i < frames.size(); ++i) {
      const Q got{values[4 * i].get<double>(), values[4 * i + 1].get<double>(),
                  values[4 * i + 2].get<double>(),
                  values[4 * i + 3].get<double>()};
      worst = std::max(worst, AngleDeg(got, Expected(rig, id, frames[i])));
    }
    EXPECT_LT(worst, kRigDeg) << rig.joint(id).bone;
  }
}

}  // namespace
}  // namespace headeye::testing
