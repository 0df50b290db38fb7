// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// The glTF, GLB and BVH writers in-process: the file's structure (nodes,
// hierarchy, offsets, channels, sampler settings, header lines), every key
// against the model's frames, their errors, and the CLI's handling of the
// formats (binary needs --out, text goes to stdout, the back end is only
// reached through the Backend interface).

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "client/cli/cli.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "headeye/client/client.h"
#include "headeye/export/bvh_writer.h"
#include "headeye/export/frame_writer.h"
#include "headeye/export/gltf_writer.h"
#include "headeye/export/rig.h"
#include "headeye/model/clip.h"
#include "nlohmann/json.hpp"
#include "tests/support/export_cases.h"
#include "tests/support/tolerance.h"

// The same configuration as client/gltf_writer.cc, which compiles the
// implementation this test links against (the reader side of TinyGLTF).
#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_EXTERNAL_IMAGE
#include <tiny_gltf.h>

namespace headeye::testing {
namespace {

using exporter::FrameWriter;
using ::testing::HasSubstr;
using ::testing::StartsWith;

const ExportCase kPaper = {"paper", 55, 2.0, 30, SynthesisMode::kPaper, 0};
const ExportCase kLockedFrom7 = {
    "locked", -40, 1.25, 24, SynthesisMode::kGazeLocked, 7};

// Runs `writer` over the case's frames; returns what it wrote.
std::string WriteClip(FrameWriter& writer, const ExportCase& c,
                      std::ostringstream& out) {
  EXPECT_TRUE(writer.Begin(c.Request(), c.start_frame).ok());
  for (const Frame& f : ReferenceFrames(c)) EXPECT_TRUE(writer.Write(f).ok());
  EXPECT_TRUE(writer.Finish().ok());
  return out.str();
}

std::string WriteGltf(exporter::GltfContainer container, const ExportCase& c) {
  std::ostringstream out;
  auto writer = exporter::MakeGltfWriter(container, &out);
  return WriteClip(*writer, c, out);
}

std::string WriteBvh(const ExportCase& c) {
  std::ostringstream out;
  auto writer = exporter::MakeBvhWriter(&out);
  return WriteClip(*writer, c, out);
}

// The floats of `accessor` (tightly packed FLOAT data).
std::vector<float> AccessorFloats(const tinygltf::Model& m, int index) {
  const tinygltf::Accessor& a = m.accessors[index];
  const tinygltf::BufferView& v = m.bufferViews[a.bufferView];
  const std::vector<unsigned char>& data = m.buffers[v.buffer].data;
  const size_t components = a.type == TINYGLTF_TYPE_VEC4 ? 4 : 1;
  std::vector<float> out(a.count * components);
  std::memcpy(out.data(), data.data() + v.byteOffset + a.byteOffset,
              out.size() * sizeof(float));
  return out;
}

// Checks the model against the case's frames.
void ExpectGltfModel(const tinygltf::Model& m, const ExportCase& c) {
  const std::vector<Frame> frames = ReferenceFrames(c);
  EXPECT_EQ(m.asset.version, "2.0");
  ASSERT_EQ(m.nodes.size(), 3u);
  EXPECT_EQ(m.nodes[0].name, "head");
  EXPECT_EQ(m.nodes[1].name, "leftEye");
  EXPECT_EQ(m.nodes[2].name, "rightEye");
  EXPECT_EQ(m.nodes[0].children, (std::vector<int>{1, 2}));
  EXPECT_TRUE(m.nodes[0].translation.empty());  // At the origin.
  EXPECT_EQ(m.nodes[1].translation,
            std::vector<double>(std::begin(exporter::kLeftEyeOffsetM),
                                std::end(exporter::kLeftEyeOffsetM)));
  EXPECT_EQ(m.nodes[2].translation,
            std::vector<double>(std::begin(exporter::kRightEyeOffsetM),
                                std::end(exporter::kRightEyeOffsetM)));
  ASSERT_EQ(m.scenes.size(), 1u);
  EXPECT_EQ(m.scenes[0].nodes, std::vector<int>{0});

  ASSERT_EQ(m.animations.size(), 1u);
  const tinygltf::Animation& anim = m.animations[0];
  ASSERT_EQ(anim.channels.size(), 3u);
  for (int node = 0; node < 3; ++node) {
    SCOPED_TRACE(m.nodes[node].name);
    const tinygltf::AnimationChannel& ch = anim.channels[node];
    EXPECT_EQ(ch.target_node, node);
    EXPECT_EQ(ch.target_path, "rotation");
    const tinygltf::AnimationSampler& s = anim.samplers[ch.sampler];
    EXPECT_EQ(s.interpolation, "LINEAR");
    const std::vector<float> times = AccessorFloats(m, s.input);
    const std::vector<float> quats = AccessorFloats(m, s.output);
    ASSERT_EQ(times.size(), frames.size());
    ASSERT_EQ(quats.size(), 4 * frames.size());
    EXPECT_EQ(m.accessors[s.input].minValues,
              std::vector<double>{static_cast<double>(times.front())});
    EXPECT_EQ(m.accessors[s.input].maxValues,
              std::vector<double>{static_cast<double>(times.back())});
    for (size_t i = 0; i < frames.size(); ++i) {
      const Frame& f = frames[i];
      ASSERT_EQ(times[i], static_cast<float>(f.index / c.fps)) << i;
      const float* q = &quats[4 * i];
      EXPECT_EQ(q[0], 0.0f);
      EXPECT_EQ(q[2], 0.0f);
      const double norm = std::sqrt(double{q[1]} * q[1] + double{q[3]} * q[3]);
      ASSERT_TRUE(Near(norm, 1.0, 1e-6, "quaternion norm"));
      const double yaw = 2 * std::atan2(q[1], q[3]) * 180 / M_PI;
      const double expected = node == 0 ? f.head_yaw_deg : f.eye_yaw_deg;
      ASSERT_TRUE(Near(yaw, expected, kExportDeg,
                       "yaw of frame " + std::to_string(f.index)));
    }
  }
}

TEST(GltfWriterTest, JsonEmbedsTheBufferAndReadsBackTheFrames) {
  for (const ExportCase& c : {kPaper, kLockedFrom7}) {
    SCOPED_TRACE(c.name);
    const std::string text = WriteGltf(exporter::GltfContainer::kJson, c);
    EXPECT_THAT(text, StartsWith("{"));
    EXPECT_THAT(text, HasSubstr("\"uri\": \"data:application/octet-stream;"
                                "base64,"));
    tinygltf::TinyGLTF loader;
    tinygltf::Model model;
    std::string err, warn;
    ASSERT_TRUE(
        loader.LoadASCIIFromString(&model, &err, &warn, text.data(),
                                   static_cast<unsigned int>(text.size()), ""))
        << err;
    ExpectGltfModel(model, c);
  }
}

TEST(GltfWriterTest, GlbIsBinaryAndReadsBackTheFrames) {
  for (const ExportCase& c : {kPaper, kLockedFrom7}) {
    SCOPED_TRACE(c.name);
    const std::string bytes = WriteGltf(exporter::GltfContainer::kBinary, c);
    ASSERT_GE(bytes.size(), 12u);
    EXPECT_EQ(bytes.substr(0, 4), "glTF");
    uint32_t version = 0, length = 0;
    std::memcpy(&version, bytes.data() + 4, 4);
    std::memcpy(&length, bytes.data() + 8, 4);
    EXPECT_EQ(version, 2u);
    EXPECT_EQ(length, bytes.size());
    EXPECT_EQ(bytes.find("data:application"), std::string::npos);
    tinygltf::TinyGLTF loader;
    tinygltf::Model model;
    std::string err, warn;
    ASSERT_TRUE(loader.LoadBinaryFromMemory(
        &model, &err, &warn,
        reinterpret_cast<const unsigned char*>(bytes.data()),
        static_cast<unsigned int>(bytes.size()), ""))
        << err;
    ExpectGltfModel(model, c);
  }
}

TEST(GltfWriterTest, RecordsTheRequestInAssetExtras) {
  const std::string text =
      WriteGltf(exporter::GltfContainer::kJson, kLockedFrom7);
  EXPECT_THAT(text, HasSubstr("\"mode\": \"GAZE_LOCKED\""));
  EXPECT_THAT(text, HasSubstr("\"angle_deg\": -40.0"));
  EXPECT_THAT(text, HasSubstr("\"start_frame\": 7"));
}

TEST(BvhWriterTest, HierarchyHasTheDocumentedJointsChannelsAndOffsets) {
  const std::string text = WriteBvh(kPaper);
  const std::string hierarchy =
      "HIERARCHY\n"
      "ROOT head\n"
      "{\n"
      "\tOFFSET 0.000000 0.000000 0.000000\n"
      "\tCHANNELS 6 Xposition Yposition Zposition Yrotation Xrotation "
      "Zrotation\n"
      "\tJOINT leftEye\n"
      "\t{\n"
      "\t\tOFFSET 3.200000 7.500000 8.500000\n"
      "\t\tCHANNELS 3 Yrotation Xrotation Zrotation\n"
      "\t\tEnd Site\n"
      "\t\t{\n"
      "\t\t\tOFFSET 0.000000 0.000000 1.200000\n"
      "\t\t}\n"
      "\t}\n"
      "\tJOINT rightEye\n"
      "\t{\n"
      "\t\tOFFSET -3.200000 7.500000 8.500000\n"
      "\t\tCHANNELS 3 Yrotation Xrotation Zrotation\n"
      "\t\tEnd Site\n"
      "\t\t{\n"
      "\t\t\tOFFSET 0.000000 0.000000 1.200000\n"
      "\t\t}\n"
      "\t}\n"
      "}\n"
      "MOTION\n"
      "Frames: 61\n"
      "Frame Time: 0.033333333\n";
  EXPECT_THAT(text, StartsWith(hierarchy));
}

TEST(BvhWriterTest, OneMotionLinePerFrameWithTheYawInY) {
  for (const ExportCase& c : {kPaper, kLockedFrom7}) {
    SCOPED_TRACE(c.name);
    const std::vector<Frame> frames = ReferenceFrames(c);
    const std::string text = WriteBvh(c);
    const size_t motion = text.find("MOTION\n");
    ASSERT_NE(motion, std::string::npos);
    std::vector<std::string> lines = absl::StrSplit(text.substr(motion), '\n');
    ASSERT_EQ(lines.back(), "");  // Newline-terminated.
    lines.pop_back();
    ASSERT_EQ(lines.size(), 3 + frames.size());
    EXPECT_EQ(lines[1], "Frames: " + std::to_string(frames.size()));
    double frame_time = 0;
    ASSERT_TRUE(absl::SimpleAtod(lines[2].substr(12), &frame_time));
    EXPECT_TRUE(Near(frame_time, 1 / c.fps, 5e-10, "Frame Time"));
    for (size_t i = 0; i < frames.size(); ++i) {
      std::vector<std::string> fields = absl::StrSplit(lines[3 + i], ' ');
      ASSERT_EQ(fields.size(), 12u) << lines[3 + i];
      std::vector<double> v(12);
      for (int k = 0; k < 12; ++k) {
        ASSERT_TRUE(absl::SimpleAtod(fields[k], &v[k])) << fields[k];
        EXPECT_THAT(fields[k], ::testing::Not(StartsWith("-0.000000")));
      }
      // Position (cm), then Y, X, Z rotation per joint: head, leftEye,
      // rightEye.
      for (int k : {0, 1, 2, 4, 5, 7, 8, 10, 11}) EXPECT_EQ(v[k], 0.0) << k;
      const std::string at = "frame " + std::to_string(frames[i].index);
      ASSERT_TRUE(Near(v[3], frames[i].head_yaw_deg, 5e-7, at));
      ASSERT_TRUE(Near(v[6], frames[i].eye_yaw_deg, 5e-7, at));
      ASSERT_TRUE(Near(v[9], frames[i].eye_yaw_deg, 5e-7, at));
    }
  }
}

TEST(ExportWriterTest, RejectsMisuseAndReportsStreamFailure) {
  for (const std::string format : {"gltf", "glb", "bvh"}) {
    SCOPED_TRACE(format);
    std::ostringstream out;
    auto make = [&]() { return *exporter::MakeFrameWriter(format, &out); };
    const std::vector<Frame> frames = ReferenceFrames(kPaper);

    auto bad_fps = make();
    exporter::ClipInfo no_rate;
    const absl::Status rate = bad_fps->Begin(no_rate);
    EXPECT_EQ(rate.code(), absl::StatusCode::kInvalidArgument);
    EXPECT_THAT(std::string(rate.message()), HasSubstr("fps"));

    auto twice = make();
    ASSERT_TRUE(twice->Begin(kPaper.Request()).ok());
    EXPECT_EQ(twice->Begin(kPaper.Request()).code(),
              absl::StatusCode::kFailedPrecondition);

    auto wrong_start = make();
    ASSERT_TRUE(wrong_start->Begin(kPaper.Request(), 3).ok());
    EXPECT_EQ(wrong_start->Write(frames[0]).code(),
              absl::StatusCode::kInternal);

    auto empty = make();
    ASSERT_TRUE(empty->Begin(kPaper.Request()).ok());
    EXPECT_EQ(empty->Finish().code(), absl::StatusCode::kFailedPrecondition);
    EXPECT_EQ(out.str(), "");  // Nothing half-written.

    auto before_begin = make();
    EXPECT_EQ(before_begin->Write(frames[0]).code(),
              absl::StatusCode::kFailedPrecondition);

    auto gap = make();
    ASSERT_TRUE(gap->Begin(kPaper.Request()).ok());
    ASSERT_TRUE(gap->Write(frames[0]).ok());
    const absl::Status skipped = gap->Write(frames[2]);
    EXPECT_EQ(skipped.code(), absl::StatusCode::kInternal);
    EXPECT_THAT(std::string(skipped.message()), HasSubstr("out of order"));

    std::ostringstream broken;
    broken.setstate(std::ios::badbit);
    auto failing = *exporter::MakeFrameWriter(format, &broken);
    ASSERT_TRUE(failing->Begin(kPaper.Request()).ok());
    for (const Frame& f : frames) ASSERT_TRUE(failing->Write(f).ok());
    EXPECT_EQ(failing->Finish().code(), absl::StatusCode::kDataLoss);
  }
}

// --- Clips with script channels (pitch, eyelids, targets).

exporter::ClipInfo ScriptInfo() {
  exporter::ClipInfo info;
  info.fps = ExportScript().fps;
  info.mode = ExportScript().mode;
  info.channels = {.pitch = true, .eyelid = true, .target = true};
  return info;
}

std::string WriteScript(const std::string& format) {
  std::ostringstream out;
  auto writer = *exporter::MakeFrameWriter(format, &out);
  EXPECT_TRUE(writer->Begin(ScriptInfo()).ok());
  for (const Frame& f : ScriptFrames()) EXPECT_TRUE(writer->Write(f).ok());
  EXPECT_TRUE(writer->Finish().ok());
  return out.str();
}

// The script's frames must exercise every channel, or the tests below
// could pass on zeros.
TEST(ScriptClipTest, TheScriptHasPitchBlinksAndSeveralTargets) {
  const std::vector<Frame> frames = ScriptFrames();
  ASSERT_FALSE(frames.empty());
  double max_pitch = 0, max_eye_pitch = 0, max_lid = 0;
  uint32_t max_target = 0;
  for (const Frame& f : frames) {
    max_pitch = std::max(max_pitch, std::abs(f.head_pitch_deg));
    max_eye_pitch = std::max(max_eye_pitch, std::abs(f.eye_pitch_deg));
    max_lid = std::max(max_lid, f.eyelid_closure);
    max_target = std::max(max_target, f.target_index);
  }
  EXPECT_GT(max_pitch, 3.0);
  EXPECT_GT(max_eye_pitch, 3.0);
  EXPECT_GT(max_lid, 0.5);
  EXPECT_EQ(max_target, 2u);
}

TEST(ScriptClipTest, CsvAndJsonlAddTheScriptColumnsAfterTheSevenFields) {
  const std::vector<Frame> frames = ScriptFrames();
  const std::string csv = WriteScript("csv");
  std::vector<std::string> lines = absl::StrSplit(csv, '\n');
  ASSERT_EQ(lines.size(), frames.size() + 2);  // Header, rows, "".
  EXPECT_EQ(lines[0],
            "index,time_s,head_yaw_deg,eye_yaw_deg,gaze_yaw_deg,eye_phase,"
            "head_phase,head_pitch_deg,eye_pitch_deg,gaze_pitch_deg,"
            "eyelid_closure,target_index");
  const std::string jsonl = WriteScript("jsonl");
  std::vector<std::string> objects = absl::StrSplit(jsonl, '\n');
  ASSERT_EQ(objects.size(), frames.size() + 1);
  for (size_t i = 0; i < frames.size(); ++i) {
    const Frame& f = frames[i];
    std::vector<std::string> fields = absl::StrSplit(lines[i + 1], ',');
    ASSERT_EQ(fields.size(), 12u) << lines[i + 1];
    double v[4];
    for (int k = 0; k < 4; ++k) {
      ASSERT_TRUE(absl::SimpleAtod(fields[7 + k], &v[k])) << fields[7 + k];
    }
    // Shortest round-trip text: every double reads back exactly.
    EXPECT_EQ(v[0], f.head_pitch_deg);
    EXPECT_EQ(v[1], f.eye_pitch_deg);
    EXPECT_EQ(v[2], f.gaze_pitch_deg);
    EXPECT_EQ(v[3], f.eyelid_closure);
    EXPECT_EQ(fields[11], std::to_string(f.target_index));
    const nlohmann::json j = nlohmann::json::parse(objects[i]);
    EXPECT_EQ(j.size(), 12u);
    EXPECT_EQ(j["head_pitch_deg"].get<double>(), f.head_pitch_deg);
    EXPECT_EQ(j["eye_pitch_deg"].get<double>(), f.eye_pitch_deg);
    EXPECT_EQ(j["gaze_pitch_deg"].get<double>(), f.gaze_pitch_deg);
    EXPECT_EQ(j["eyelid_closure"].get<double>(), f.eyelid_closure);
    EXPECT_EQ(j["target_index"].get<uint32_t>(), f.target_index);
    EXPECT_EQ(j["gaze_yaw_deg"].get<double>(), f.gaze_yaw_deg);
  }
}

TEST(ScriptClipTest, SingleShiftTextIsUnchangedByTheScriptChannels) {
  // Without script channels the header and keys are the 7 of a shift.
  std::ostringstream out;
  auto writer = *exporter::MakeFrameWriter("jsonl", &out);
  ASSERT_TRUE(writer->Begin(kPaper.Request()).ok());
  const Frame first = ReferenceFrames(kPaper).front();
  ASSERT_TRUE(writer->Write(first).ok());
  ASSERT_TRUE(writer->Finish().ok());
  EXPECT_EQ(out.str(),
            "{\"index\":0,\"time_s\":0,\"head_yaw_deg\":0,\"eye_yaw_deg\":0,"
            "\"gaze_yaw_deg\":0,\"eye_phase\":\"LATENCY\",\"head_phase\":"
            "\"LATENCY\"}\n");
}

// Each channel of a clip's set adds its own columns and nothing else, in
// the order of the full set; the clips' own sets are the two the CLI uses.
TEST(ScriptClipTest, EachChannelAddsItsOwnColumns) {
  const absl::StatusOr<Clip> shift = Clip::MakeShift(kPaper.Request());
  const absl::StatusOr<Clip> script = Clip::Make(ExportScript());
  ASSERT_TRUE(shift.ok() && script.ok());
  EXPECT_EQ(shift->channels(), ChannelSet{});
  EXPECT_EQ(script->channels(),
            (ChannelSet{.pitch = true, .eyelid = true, .target = true}));
  EXPECT_EQ(
      exporter::CsvHeader(script->channels()),
      absl::StrCat(exporter::kCsvHeader, ",", exporter::kCsvScriptColumns));

  const Frame frame = ScriptFrames()[ScriptFrames().size() / 2];
  struct Case {
    ChannelSet channels;
    const char* columns;  // After the seven.
    size_t fields;
  };
  for (const Case& c : {Case{{.pitch = true},
                             ",head_pitch_deg,eye_pitch_deg,gaze_pitch_deg",
                             10},
                        Case{{.eyelid = true}, ",eyelid_closure", 8},
                        Case{{.target = true}, ",target_index", 8}}) {
    exporter::ClipInfo info = ScriptInfo();
    info.channels = c.channels;
    info.first_frame = frame.index;
    for (const std::string format : {"csv", "jsonl"}) {
      std::ostringstream out;
      auto writer = *exporter::MakeFrameWriter(format, &out);
      ASSERT_TRUE(writer->Begin(info).ok());
      ASSERT_TRUE(writer->Write(frame).ok());
      ASSERT_TRUE(writer->Finish().ok());
      const std::vector<std::string> lines = absl::StrSplit(out.str(), '\n');
      if (format == "csv") {
        EXPECT_EQ(lines[0], absl::StrCat(exporter::kCsvHeader, c.columns));
        EXPECT_EQ(
            std::vector<std::string>(absl::StrSplit(lines[1], ',')).size(),
            c.fields);
      } else {
        EXPECT_EQ(nlohmann::json::parse(lines[0]).size(), c.fields);
      }
    }
  }
}

// Yaw and pitch of D(y, p) from its quaternion, through the forward
// vector D (0, 0, 1) = (cos p sin y, sin p, cos p cos y), and the roll
// left over: the y component of the turned right axis D (1, 0, 0), which a
// yaw-then-pitch rotation keeps at 0.
struct YawPitch {
  double yaw_deg, pitch_deg, roll;
};
YawPitch FromQuaternion(const float* q) {
  const double x = q[0], y = q[1], z = q[2], w = q[3];
  const double fx = 2 * (x * z + w * y);
  const double fy = 2 * (y * z - w * x);
  const double fz = 1 - 2 * (x * x + y * y);
  const double ry = 2 * (x * y + w * z);
  return {std::atan2(fx, fz) * 180 / M_PI,
          std::asin(std::clamp(fy, -1.0, 1.0)) * 180 / M_PI, ry};
}

TEST(ScriptClipTest, GltfComposesYawThenPitchAndAnimatesTheLids) {
  const std::vector<Frame> frames = ScriptFrames();
  for (const std::string format : {"gltf", "glb"}) {
    SCOPED_TRACE(format);
    const std::string bytes = WriteScript(format);
    tinygltf::TinyGLTF loader;
    tinygltf::Model m;
    std::string err, warn;
    const bool loaded =
        format == "glb"
            ? loader.LoadBinaryFromMemory(
                  &m, &err, &warn,
                  reinterpret_cast<const unsigned char*>(bytes.data()),
                  static_cast<unsigned int>(bytes.size()), "")
            : loader.LoadASCIIFromString(
                  &m, &err, &warn, bytes.data(),
                  static_cast<unsigned int>(bytes.size()), "");
    ASSERT_TRUE(loaded) << err;
    ASSERT_EQ(m.nodes.size(), 5u);
    EXPECT_EQ(m.nodes[3].name, "leftUpperLid");
    EXPECT_EQ(m.nodes[4].name, "rightUpperLid");
    EXPECT_EQ(m.nodes[0].children, (std::vector<int>{1, 2, 3, 4}));
    EXPECT_EQ(m.nodes[3].translation,
              std::vector<double>(std::begin(exporter::kLeftEyeOffsetM),
                                  std::end(exporter::kLeftEyeOffsetM)));
    const tinygltf::Animation& anim = m.animations.at(0);
    ASSERT_EQ(anim.channels.size(), 5u);
    for (int node = 0; node < 5; ++node) {
      const tinygltf::AnimationChannel& ch = anim.channels[node];
      ASSERT_EQ(ch.target_node, node);
      EXPECT_EQ(ch.target_path, "rotation");
      const std::vector<float> q =
          AccessorFloats(m, anim.samplers[ch.sampler].output);
      ASSERT_EQ(q.size(), 4 * frames.size());
      for (size_t i = 0; i < frames.size(); ++i) {
        const Frame& f = frames[i];
        const std::string at =
            m.nodes[node].name + " frame " + std::to_string(f.index);
        if (node >= 3) {
          // Lid: kLidClosedDeg * closure about +X.
          EXPECT_EQ(q[4 * i + 1], 0.0f);
          EXPECT_EQ(q[4 * i + 2], 0.0f);
          const double angle =
              2 * std::atan2(q[4 * i], q[4 * i + 3]) * 180 / M_PI;
          ASSERT_TRUE(Near(angle / exporter::kLidClosedDeg, f.eyelid_closure,
                           1e-5, at));
          continue;
        }
        const YawPitch r = FromQuaternion(&q[4 * i]);
        const bool head = node == 0;
        ASSERT_TRUE(Near(r.yaw_deg, head ? f.head_yaw_deg : f.eye_yaw_deg,
                         kExportDeg, at + " yaw"));
        ASSERT_TRUE(Near(r.pitch_deg, head ? f.head_pitch_deg : f.eye_pitch_deg,
                         kExportDeg, at + " pitch"));
        ASSERT_TRUE(Near(r.roll, 0.0, 1e-6, at + " roll"));
      }
    }
    EXPECT_THAT(bytes, HasSubstr("headeye_clip"));
  }
}

// A hand-worked key: D(90, 90) turns forward (0, 0, 1) straight up, and
// the head's right axis (1, 0, 0) to R_Y(90) (1, 0, 0) = (0, 0, -1); its
// quaternion by docs/integration.md is (-1/2, 1/2, 1/2, 1/2).
TEST(ScriptClipTest, GltfQuaternionOfAHandWorkedPose) {
  Frame f;
  f.head_yaw_deg = 90;
  f.head_pitch_deg = 90;
  std::ostringstream out;
  auto writer = exporter::MakeGltfWriter(exporter::GltfContainer::kJson, &out);
  ASSERT_TRUE(writer->Begin(ScriptInfo()).ok());
  ASSERT_TRUE(writer->Write(f).ok());
  ASSERT_TRUE(writer->Finish().ok());
  tinygltf::TinyGLTF loader;
  tinygltf::Model m;
  std::string err, warn;
  const std::string text = out.str();
  ASSERT_TRUE(loader.LoadASCIIFromString(
      &m, &err, &warn, text.data(), static_cast<unsigned int>(text.size()), ""))
      << err;
  const std::vector<float> q =
      AccessorFloats(m, m.animations[0].samplers[0].output);
  ASSERT_EQ(q.size(), 4u);
  const float expected[4] = {-0.5f, 0.5f, 0.5f, 0.5f};
  for (int k = 0; k < 4; ++k) {
    EXPECT_TRUE(
        Near(q[k], expected[k], 1e-7, "component " + std::to_string(k)));
  }
}

TEST(ScriptClipTest, BvhCarriesPitchInXAndTheLidsAsJoints) {
  const std::vector<Frame> frames = ScriptFrames();
  const std::string text = WriteScript("bvh");
  EXPECT_THAT(text, HasSubstr("\tJOINT leftUpperLid\n\t{\n"
                              "\t\tOFFSET 3.200000 7.500000 8.500000\n"
                              "\t\tCHANNELS 3 Yrotation Xrotation Zrotation\n"
                              "\t\tEnd Site\n\t\t{\n"
                              "\t\t\tOFFSET 0.000000 0.000000 1.400000\n"));
  EXPECT_THAT(text, HasSubstr("\tJOINT rightUpperLid\n"));
  const size_t motion = text.find("MOTION\n");
  ASSERT_NE(motion, std::string::npos);
  std::vector<std::string> lines = absl::StrSplit(text.substr(motion), '\n');
  lines.pop_back();
  ASSERT_EQ(lines.size(), 3 + frames.size());
  for (size_t i = 0; i < frames.size(); ++i) {
    const Frame& f = frames[i];
    std::vector<std::string> fields = absl::StrSplit(lines[3 + i], ' ');
    ASSERT_EQ(fields.size(), 18u) << lines[3 + i];
    std::vector<double> v(18);
    for (int k = 0; k < 18; ++k) {
      ASSERT_TRUE(absl::SimpleAtod(fields[k], &v[k])) << fields[k];
    }
    const std::string at = "frame " + std::to_string(f.index);
    ASSERT_TRUE(Near(v[3], f.head_yaw_deg, 5e-7, at));
    ASSERT_TRUE(Near(v[4], -f.head_pitch_deg, 5e-7, at));
    for (int eye : {6, 9}) {
      ASSERT_TRUE(Near(v[eye], f.eye_yaw_deg, 5e-7, at));
      ASSERT_TRUE(Near(v[eye + 1], -f.eye_pitch_deg, 5e-7, at));
    }
    for (int lid : {12, 15}) {
      EXPECT_EQ(v[lid], 0.0);
      ASSERT_TRUE(Near(v[lid + 1], exporter::kLidClosedDeg * f.eyelid_closure,
                       5e-7, at));
      EXPECT_EQ(v[lid + 2], 0.0);
    }
    for (int k : {5, 8, 11}) EXPECT_EQ(v[k], 0.0);  // No roll.
  }
}

TEST(ExportFormatsTest, AreListedAndOnlyGlbAndVrmaAreBinary) {
  EXPECT_THAT(exporter::FrameFormats(),
              ::testing::ElementsAre("csv", "jsonl", "arkit-csv", "gltf", "glb",
                                     "bvh", "vrma"));
  EXPECT_TRUE(exporter::IsBinaryFormat("glb"));
  EXPECT_TRUE(exporter::IsBinaryFormat("vrma"));
  for (const char* text : {"csv", "jsonl", "arkit-csv", "gltf", "bvh"}) {
    EXPECT_FALSE(exporter::IsBinaryFormat(text)) << text;
  }
  std::ostringstream out;
  const auto unknown = exporter::MakeFrameWriter("fbx", &out);
  EXPECT_EQ(unknown.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(unknown.status().message()),
              HasSubstr("csv, jsonl, arkit-csv, gltf, glb, bvh, vrma"));
}

// A back end that forwards to the in-process model and counts the calls,
// standing in for any Backend (the remote one included): the CLI must reach
// frames only through the interface.
class CountingBackend : public client::Client {
 public:
  explicit CountingBackend(int* calls, absl::Status fail_with = {})
      : inner_(client::MakeLocalClient()), calls_(calls), fail_(fail_with) {}
  absl::Status SynthesizeClip(const client::ClipSource& source,
                              uint32_t start_frame,
                              const client::FrameSink& sink) override {
    ++*calls_;
    if (!fail_.ok()) {
      // Deliver a few frames, then break, like a dropped stream.
      int sent = 0;
      absl::Status s = inner_->SynthesizeClip(
          source, start_frame, [&](const Frame& f) -> absl::Status {
            if (sent++ == 3) return fail_;
            return sink(f);
          });
      return s;
    }
    return inner_->SynthesizeClip(source, start_frame, sink);
  }
  absl::StatusOr<GazePlan> Plan(const GazeRequest& request) override {
    ++*calls_;
    return inner_->Plan(request);
  }

 private:
  std::unique_ptr<client::Client> inner_;
  int* calls_;
  absl::Status fail_;
};

cli::CliOptions SynthOptions(const std::string& format,
                             const std::string& out) {
  cli::CliOptions o;
  o.command = "synth";
  o.request.angle_deg = 55;
  o.request.display_time_s = 2.0;
  o.request.fps = 30;
  o.request.mode = "paper";
  o.format = format;
  o.out = out;
  return o;
}

TEST(ExportCliTest, GlbNeedsOutAndTextFormatsGoToStdout) {
  int calls = 0;
  auto factory = [&](const cli::CliOptions&, const cli::ModelChoice&)
      -> absl::StatusOr<std::unique_ptr<client::Client>> {
    return std::make_unique<CountingBackend>(&calls);
  };
  std::ostringstream out, err;
  EXPECT_EQ(cli::RunCli(SynthOptions("glb", ""), factory, out, err),
            cli::kExitUsage);
  EXPECT_EQ(err.str(), "headeye: --out: required for the binary format glb\n");
  EXPECT_EQ(out.str(), "");

  for (const char* format : {"gltf", "bvh"}) {
    std::ostringstream text, text_err;
    EXPECT_EQ(cli::RunCli(SynthOptions(format, ""), factory, text, text_err),
              cli::kExitOk)
        << text_err.str();
    EXPECT_THAT(
        text.str(),
        StartsWith(std::string(format) == "bvh" ? "HIERARCHY\n" : "{\n"));
  }
  EXPECT_EQ(calls, 2);  // One Synthesize per successful run, nothing else.
}

TEST(ExportCliTest, WritesGlbToOutAndLeavesNothingWhenTheStreamBreaks) {
  TempDir dir;
  ASSERT_TRUE(dir.ok());
  int calls = 0;
  auto good = [&](const cli::CliOptions&, const cli::ModelChoice&)
      -> absl::StatusOr<std::unique_ptr<client::Client>> {
    return std::make_unique<CountingBackend>(&calls);
  };
  std::ostringstream out, err;
  const std::string path = dir.File("clip.glb");
  ASSERT_EQ(cli::RunCli(SynthOptions("glb", path), good, out, err),
            cli::kExitOk)
      << err.str();
  EXPECT_EQ(ReadFile(path).substr(0, 4), "glTF");
  EXPECT_EQ(out.str(), "");

  auto broken = [&](const cli::CliOptions&, const cli::ModelChoice&)
      -> absl::StatusOr<std::unique_ptr<client::Client>> {
    return std::make_unique<CountingBackend>(
        &calls, absl::UnavailableError("connection reset"));
  };
  const std::string lost = dir.File("lost.gltf");
  std::ostringstream err2;
  EXPECT_EQ(cli::RunCli(SynthOptions("gltf", lost), broken, out, err2),
            cli::kExitFailure);
  EXPECT_THAT(err2.str(), HasSubstr("UNAVAILABLE: connection reset"));
  // No file at all (not a truncated one), and no temporary left behind.
  EXPECT_FALSE(std::filesystem::exists(lost));
  int entries = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.File(""))) {
    EXPECT_EQ(e.path().filename(), "clip.glb");
    ++entries;
  }
  EXPECT_EQ(entries, 1);
}

}  // namespace
}  // namespace headeye::testing
