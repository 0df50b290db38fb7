// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0

#include "headeye/export/gltf_writer.h"

#include <cmath>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "export/clip_buffer.h"
#include "headeye/export/rig.h"

// TinyGLTF is header-only; this is the one translation unit that compiles
// its implementation. The exports hold no images, so its image codecs (stb)
// and external image files are left out; JSON comes from nlohmann-json.
#define TINYGLTF_IMPLEMENTATION
#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_EXTERNAL_IMAGE
#include <tiny_gltf.h>

namespace headeye::exporter {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Node indices in the written file.
constexpr int kHeadNode = 0;
constexpr int kLeftEyeNode = 1;
constexpr int kRightEyeNode = 2;
constexpr int kLeftLidNode = 3;  // With script channels only.
constexpr int kRightLidNode = 4;

void AppendFloats(const std::vector<float>& values,
                  std::vector<unsigned char>* bytes) {
  // memcpy from an empty vector's data() (null) is undefined even for 0
  // bytes; a channel with no keys (a clip without lids) has none.
  if (values.empty()) return;
  const size_t at = bytes->size();
  bytes->resize(at + values.size() * sizeof(float));
  // glTF buffers are little-endian, as are the hosts headeye builds for.
  std::memcpy(bytes->data() + at, values.data(), values.size() * sizeof(float));
}

// The unit quaternion (x, y, z, w) of D(yaw, pitch) = R_Y(yaw) R_X(-pitch):
// yaw about the parent's up axis, then pitch (+ up) about the turned right
// axis (docs/integration.md section 3 derives it). Pitch 0 gives the pure
// yaw (0, sin(y/2), 0, cos(y/2)) exactly.
void AppendRotationQuaternion(double yaw_deg, double pitch_deg,
                              std::vector<float>* out) {
  const double hy = yaw_deg * kPi / 360.0;
  const double hp = pitch_deg * kPi / 360.0;
  const double cy = std::cos(hy), sy = std::sin(hy);
  const double cp = std::cos(hp), sp = std::sin(hp);
  out->insert(out->end(),
              {static_cast<float>(pitch_deg == 0.0 ? 0.0 : -cy * sp),
               static_cast<float>(sy * cp),
               static_cast<float>(pitch_deg == 0.0 ? 0.0 : sy * sp),
               static_cast<float>(cy * cp)});
}

// The lid joint's rotation for `closure`: kLidClosedDeg * closure about +X.
void AppendLidQuaternion(double closure, std::vector<float>* out) {
  const double half = closure * kLidClosedDeg * kPi / 360.0;
  out->insert(out->end(), {static_cast<float>(std::sin(half)), 0.0f, 0.0f,
                           static_cast<float>(std::cos(half))});
}

tinygltf::Node MakeNode(const char* name, const double (&translation)[3]) {
  tinygltf::Node node;
  node.name = name;
  if (translation[0] != 0 || translation[1] != 0 || translation[2] != 0) {
    node.translation.assign(std::begin(translation), std::end(translation));
  }
  return node;
}

// What the file animates, kept in asset.extras: the request of a single
// shift (headeye_request), or for a script the clip's fps, mode and first
// frame (headeye_clip).
tinygltf::Value ClipExtras(const ClipInfo& info, uint32_t first_frame) {
  tinygltf::Value::Object object;
  if (info.request.has_value()) {
    object["angle_deg"] = tinygltf::Value(info.request->angle_deg);
    object["display_time_s"] = tinygltf::Value(info.request->display_time_s);
  }
  object["fps"] = tinygltf::Value(info.fps);
  object["mode"] = tinygltf::Value(std::string(SynthesisModeName(info.mode)));
  object["start_frame"] = tinygltf::Value(static_cast<int>(first_frame));
  tinygltf::Value::Object extras;
  extras[info.request.has_value() ? "headeye_request" : "headeye_clip"] =
      tinygltf::Value(std::move(object));
  return tinygltf::Value(std::move(extras));
}

tinygltf::Model BuildModel(const ClipBuffer& clip) {
  const std::vector<Frame>& frames = clip.frames();
  const double fps = clip.info().fps;
  const bool lids = clip.info().channels.eyelid;

  std::vector<float> times;
  std::vector<float> head_rotations;
  std::vector<float> eye_rotations;
  std::vector<float> lid_rotations;
  times.reserve(frames.size());
  head_rotations.reserve(frames.size() * 4);
  eye_rotations.reserve(frames.size() * 4);
  if (lids) lid_rotations.reserve(frames.size() * 4);
  for (const Frame& frame : frames) {
    times.push_back(static_cast<float>(frame.index / fps));
    AppendRotationQuaternion(frame.head_yaw_deg, frame.head_pitch_deg,
                             &head_rotations);
    AppendRotationQuaternion(frame.eye_yaw_deg, frame.eye_pitch_deg,
                             &eye_rotations);
    if (lids) AppendLidQuaternion(frame.eyelid_closure, &lid_rotations);
  }

  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = "headeye";
  model.asset.extras = ClipExtras(clip.info(), frames.front().index);

  tinygltf::Node head = MakeNode(kHeadJoint, kHeadPositionM);
  head.children = {kLeftEyeNode, kRightEyeNode};
  if (lids) {
    head.children.push_back(kLeftLidNode);
    head.children.push_back(kRightLidNode);
  }
  model.nodes = {std::move(head), MakeNode(kLeftEyeJoint, kLeftEyeOffsetM),
                 MakeNode(kRightEyeJoint, kRightEyeOffsetM)};
  if (lids) {
    model.nodes.push_back(MakeNode(kLeftUpperLidJoint, kLeftEyeOffsetM));
    model.nodes.push_back(MakeNode(kRightUpperLidJoint, kRightEyeOffsetM));
  }
  tinygltf::Scene scene;
  scene.name = "headeye";
  scene.nodes = {kHeadNode};
  model.scenes.push_back(std::move(scene));
  model.defaultScene = 0;

  // One buffer: the key times, then the head's and the eyes' rotations
  // (both eyes turn together: the model has one eye yaw, no vergence), then
  // the lids' (both lids blink together).
  tinygltf::Buffer buffer;
  AppendFloats(times, &buffer.data);
  AppendFloats(head_rotations, &buffer.data);
  AppendFloats(eye_rotations, &buffer.data);
  AppendFloats(lid_rotations, &buffer.data);
  model.buffers.push_back(std::move(buffer));

  const size_t time_bytes = times.size() * sizeof(float);
  const size_t rotation_bytes = head_rotations.size() * sizeof(float);
  tinygltf::BufferView time_view;
  time_view.buffer = 0;
  time_view.byteOffset = 0;
  time_view.byteLength = time_bytes;
  tinygltf::BufferView rotation_view;
  rotation_view.buffer = 0;
  rotation_view.byteOffset = time_bytes;
  rotation_view.byteLength = (lids ? 3 : 2) * rotation_bytes;
  model.bufferViews = {time_view, rotation_view};

  tinygltf::Accessor time_accessor;
  time_accessor.bufferView = 0;
  time_accessor.byteOffset = 0;
  time_accessor.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
  time_accessor.type = TINYGLTF_TYPE_SCALAR;
  time_accessor.count = times.size();
  // The spec requires min and max on animation inputs; they must equal the
  // stored float values exactly, so they are taken from them.
  time_accessor.minValues = {static_cast<double>(times.front())};
  time_accessor.maxValues = {static_cast<double>(times.back())};
  tinygltf::Accessor head_accessor;
  head_accessor.bufferView = 1;
  head_accessor.byteOffset = 0;
  head_accessor.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
  head_accessor.type = TINYGLTF_TYPE_VEC4;
  head_accessor.count = frames.size();
  tinygltf::Accessor eye_accessor = head_accessor;
  eye_accessor.byteOffset = rotation_bytes;
  model.accessors = {time_accessor, head_accessor, eye_accessor};
  if (lids) {
    tinygltf::Accessor lid_accessor = head_accessor;
    lid_accessor.byteOffset = 2 * rotation_bytes;
    model.accessors.push_back(lid_accessor);
  }

  tinygltf::Animation animation;
  animation.name = "gaze_shift";
  std::vector<std::pair<int, int>> node_and_output = {
      {kHeadNode, 1}, {kLeftEyeNode, 2}, {kRightEyeNode, 2}};
  if (lids) {
    node_and_output.push_back({kLeftLidNode, 3});
    node_and_output.push_back({kRightLidNode, 3});
  }
  for (const auto& [node, output] : node_and_output) {
    tinygltf::AnimationSampler sampler;
    sampler.input = 0;
    sampler.output = output;
    sampler.interpolation = "LINEAR";
    tinygltf::AnimationChannel channel;
    channel.sampler = static_cast<int>(animation.samplers.size());
    channel.target_node = node;
    channel.target_path = "rotation";
    animation.samplers.push_back(std::move(sampler));
    animation.channels.push_back(std::move(channel));
  }
  model.animations.push_back(std::move(animation));
  return model;
}

class GltfWriter final : public FrameWriter {
 public:
  GltfWriter(GltfContainer container, std::ostream* out)
      : container_(container), out_(out) {}

  absl::Status Begin(const ClipInfo& info) override {
    return clip_.Begin(info);
  }
  absl::Status Write(const Frame& frame) override { return clip_.Add(frame); }

  absl::Status Finish() override {
    if (absl::Status s = clip_.CheckComplete(); !s.ok()) return s;
    const tinygltf::Model model = BuildModel(clip_);
    tinygltf::TinyGLTF gltf;
    const bool binary = container_ == GltfContainer::kBinary;
    const bool written = gltf.WriteGltfSceneToStream(
        &model, *out_, /*prettyPrint=*/true, /*writeBinary=*/binary);
    out_->flush();
    if (!written || !*out_) {
      return absl::DataLossError("writing the glTF output failed");
    }
    return absl::OkStatus();
  }

 private:
  GltfContainer container_;
  std::ostream* out_;
  ClipBuffer clip_;
};

}  // namespace

std::unique_ptr<FrameWriter> MakeGltfWriter(GltfContainer container,
                                            std::ostream* out) {
  return std::make_unique<GltfWriter>(container, out);
}

}  // namespace headeye::exporter
