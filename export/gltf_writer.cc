// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0

#include "headeye/export/gltf_writer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "export/clip_buffer.h"
#include "export/pose.h"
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

using internal::Quat;

void AppendFloats(const std::vector<float>& values,
                  std::vector<unsigned char>* bytes) {
  // memcpy from an empty vector's data() (null) is undefined even for 0
  // bytes.
  if (values.empty()) return;
  const size_t at = bytes->size();
  bytes->resize(at + values.size() * sizeof(float));
  // glTF buffers are little-endian, as are the hosts headeye builds for.
  std::memcpy(bytes->data() + at, values.data(), values.size() * sizeof(float));
}

void AppendQuat(const Quat& q, std::vector<float>* out) {
  out->insert(out->end(), {static_cast<float>(q.x), static_cast<float>(q.y),
                           static_cast<float>(q.z), static_cast<float>(q.w)});
}

tinygltf::Node MakeNode(const std::string& name,
                        const std::array<double, 3>& translation) {
  tinygltf::Node node;
  node.name = name;
  if (translation[0] != 0 || translation[1] != 0 || translation[2] != 0) {
    node.translation.assign(translation.begin(), translation.end());
  }
  return node;
}

// What the file animates, kept in asset.extras: the request of a single
// shift (headeye_request), or for a script the clip's fps, mode and first
// frame (headeye_clip); the rig's name unless it is the default.
tinygltf::Value ClipExtras(const ClipInfo& info, uint32_t first_frame,
                           const std::string& rig) {
  tinygltf::Value::Object object;
  if (info.request.has_value()) {
    object["angle_deg"] = tinygltf::Value(info.request->angle_deg);
    object["display_time_s"] = tinygltf::Value(info.request->display_time_s);
  }
  object["fps"] = tinygltf::Value(info.fps);
  object["mode"] = tinygltf::Value(std::string(SynthesisModeName(info.mode)));
  if (!rig.empty()) object["rig"] = tinygltf::Value(rig);
  object["start_frame"] = tinygltf::Value(static_cast<int>(first_frame));
  tinygltf::Value::Object extras;
  extras[info.request.has_value() ? "headeye_request" : "headeye_clip"] =
      tinygltf::Value(std::move(object));
  return tinygltf::Value(std::move(extras));
}

// One animated node: a rig joint with its rotation track, or (VRMA) the
// blink expression's node with its translation track.
struct Track {
  int node = 0;
  std::string path;  // "rotation" or "translation".
  std::vector<float> values;
};

// Whether the file is for VRM (VRMA) and its extras.
enum class Flavour { kGltf, kVrma };

// Node index of the VRMA's hips, the humanoid's root.
constexpr double kVrmaHipsM[3] = {0.0, 1.0, 0.0};
constexpr double kVrmaNeckOnHipsM[3] = {0.0, 0.45, 0.0};

tinygltf::Model BuildModel(const ClipBuffer& clip, const NamedRig& rig,
                           Flavour flavour) {
  const std::vector<Frame>& frames = clip.frames();
  const ChannelSet channels = clip.info().channels;
  const double fps = clip.info().fps;
  const bool vrma = flavour == Flavour::kVrma;

  // The joints the file carries, in node order after the VRMA's hips:
  // neck (with a share), head, the eyes, then the lids (with the eyelid
  // channel, where the rig has them; VRMA blinks by expression instead).
  std::vector<RigJointId> joints;
  if (rig.has_neck()) joints.push_back(RigJointId::kNeck);
  joints.insert(joints.end(), {RigJointId::kHead, RigJointId::kLeftEye,
                               RigJointId::kRightEye});
  if (channels.eyelid && !vrma) {
    for (RigJointId lid :
         {RigJointId::kLeftUpperLid, RigJointId::kRightUpperLid}) {
      if (rig.joint(lid).present) joints.push_back(lid);
    }
  }
  const int first_joint_node = vrma ? 1 : 0;
  std::array<int, kRigJointCount> node_of;
  node_of.fill(-1);
  for (size_t i = 0; i < joints.size(); ++i) {
    node_of[static_cast<int>(joints[i])] =
        first_joint_node + static_cast<int>(i);
  }

  std::vector<float> times;
  times.reserve(frames.size());
  std::vector<Track> tracks(joints.size());
  for (size_t i = 0; i < joints.size(); ++i) {
    tracks[i].node = node_of[static_cast<int>(joints[i])];
    tracks[i].path = "rotation";
    tracks[i].values.reserve(frames.size() * 4);
  }
  Track blink;
  for (const Frame& frame : frames) {
    times.push_back(static_cast<float>(frame.index / fps));
    const std::array<Quat, kRigJointCount> deltas =
        internal::Deltas(frame, channels, rig);
    for (size_t i = 0; i < joints.size(); ++i) {
      const int j = static_cast<int>(joints[i]);
      AppendQuat(internal::Local(rig.joints[j], deltas[j]), &tracks[i].values);
    }
    if (vrma) {
      blink.values.insert(
          blink.values.end(),
          {static_cast<float>(frame.eyelid_closure), 0.0f, 0.0f});
    }
  }

  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = "headeye";
  model.asset.extras = ClipExtras(clip.info(), frames.front().index,
                                  rig.name == "headeye" ? "" : rig.name);

  if (vrma) {
    tinygltf::Node hips =
        MakeNode("hips", {kVrmaHipsM[0], kVrmaHipsM[1], kVrmaHipsM[2]});
    model.nodes.push_back(std::move(hips));
  }
  for (RigJointId id : joints) {
    const RigJoint& joint = rig.joint(id);
    std::array<double, 3> offset = joint.offset_m;
    if (vrma && (id == RigJointId::kNeck ||
                 (id == RigJointId::kHead && !rig.has_neck()))) {
      offset = {kVrmaNeckOnHipsM[0], kVrmaNeckOnHipsM[1], kVrmaNeckOnHipsM[2]};
    }
    tinygltf::Node node = MakeNode(joint.bone, offset);
    if (!internal::IsIdentity(joint.rest)) {
      node.rotation.assign(joint.rest.begin(), joint.rest.end());
    }
    model.nodes.push_back(std::move(node));
  }
  auto node = [&](RigJointId id) -> tinygltf::Node& {
    return model.nodes[node_of[static_cast<int>(id)]];
  };
  const int head_node = node_of[static_cast<int>(RigJointId::kHead)];
  for (RigJointId id : joints) {
    if (id == RigJointId::kNeck) {
      node(id).children.push_back(head_node);
    } else if (id != RigJointId::kHead) {
      node(RigJointId::kHead).children.push_back(node_of[static_cast<int>(id)]);
    }
  }
  const int root_joint =
      rig.has_neck() ? node_of[static_cast<int>(RigJointId::kNeck)] : head_node;
  tinygltf::Scene scene;
  scene.name = "headeye";
  if (vrma) {
    model.nodes[0].children.push_back(root_joint);
    scene.nodes = {0};
    blink.node = static_cast<int>(model.nodes.size());
    blink.path = "translation";
    model.nodes.push_back(MakeNode("blink", {0.0, 0.0, 0.0}));
    scene.nodes.push_back(blink.node);
    tracks.push_back(std::move(blink));
  } else {
    scene.nodes = {root_joint};
  }
  model.scenes.push_back(std::move(scene));
  model.defaultScene = 0;

  // One buffer: the key times, then each distinct rotation track (the right
  // eye and lid share the left's when equal, as they are for targets at
  // infinity), then the VRMA's blink translations.
  tinygltf::Buffer buffer;
  AppendFloats(times, &buffer.data);
  std::vector<int> accessor_of(tracks.size(), -1);
  std::vector<int> distinct;  // Track indices written, in order.
  for (size_t i = 0; i < tracks.size(); ++i) {
    const bool right = tracks[i].path == "rotation" && i > 0 &&
                       (joints[i] == RigJointId::kRightEye ||
                        joints[i] == RigJointId::kRightUpperLid);
    if (right && tracks[i].values == tracks[i - 1].values) {
      accessor_of[i] = accessor_of[i - 1];
      continue;
    }
    accessor_of[i] = 1 + static_cast<int>(distinct.size());
    distinct.push_back(static_cast<int>(i));
  }
  const size_t time_bytes = times.size() * sizeof(float);
  tinygltf::BufferView time_view;
  time_view.buffer = 0;
  time_view.byteOffset = 0;
  time_view.byteLength = time_bytes;
  model.bufferViews = {time_view};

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
  model.accessors = {time_accessor};

  // Rotations share one view (VEC4 of floats), translations another.
  size_t rotation_start = buffer.data.size();
  for (int t : distinct) {
    if (tracks[t].path != "rotation") continue;
    tinygltf::Accessor a;
    a.bufferView = 1;
    a.byteOffset = buffer.data.size() - rotation_start;
    a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
    a.type = TINYGLTF_TYPE_VEC4;
    a.count = frames.size();
    model.accessors.push_back(a);
    AppendFloats(tracks[t].values, &buffer.data);
  }
  tinygltf::BufferView rotation_view;
  rotation_view.buffer = 0;
  rotation_view.byteOffset = rotation_start;
  rotation_view.byteLength = buffer.data.size() - rotation_start;
  model.bufferViews.push_back(rotation_view);
  for (int t : distinct) {
    if (tracks[t].path != "translation") continue;
    tinygltf::BufferView view;
    view.buffer = 0;
    view.byteOffset = buffer.data.size();
    view.byteLength = tracks[t].values.size() * sizeof(float);
    tinygltf::Accessor a;
    a.bufferView = static_cast<int>(model.bufferViews.size());
    a.byteOffset = 0;
    a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
    a.type = TINYGLTF_TYPE_VEC3;
    a.count = frames.size();
    // The expression's weight, in [0, 1], is its x; the validator wants
    // the bounds of translation outputs.
    float lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
    for (size_t k = 0; k < tracks[t].values.size(); ++k) {
      lo[k % 3] = std::min(lo[k % 3], tracks[t].values[k]);
      hi[k % 3] = std::max(hi[k % 3], tracks[t].values[k]);
    }
    a.minValues = {lo[0], lo[1], lo[2]};
    a.maxValues = {hi[0], hi[1], hi[2]};
    model.bufferViews.push_back(view);
    model.accessors.push_back(a);
    // Renumber: translations follow every rotation accessor.
    accessor_of[t] = static_cast<int>(model.accessors.size()) - 1;
    AppendFloats(tracks[t].values, &buffer.data);
  }
  model.buffers.push_back(std::move(buffer));

  tinygltf::Animation animation;
  animation.name = "gaze_shift";
  for (size_t i = 0; i < tracks.size(); ++i) {
    tinygltf::AnimationSampler sampler;
    sampler.input = 0;
    sampler.output = accessor_of[i];
    sampler.interpolation = "LINEAR";
    tinygltf::AnimationChannel channel;
    channel.sampler = static_cast<int>(animation.samplers.size());
    channel.target_node = tracks[i].node;
    channel.target_path = tracks[i].path;
    animation.samplers.push_back(std::move(sampler));
    animation.channels.push_back(std::move(channel));
  }
  model.animations.push_back(std::move(animation));

  if (vrma) {
    tinygltf::Value::Object bones;
    auto bone = [&](const char* name, int index) {
      tinygltf::Value::Object b;
      b["node"] = tinygltf::Value(index);
      bones[name] = tinygltf::Value(std::move(b));
    };
    bone("hips", 0);
    if (rig.has_neck())
      bone("neck", node_of[static_cast<int>(RigJointId::kNeck)]);
    bone("head", head_node);
    bone("leftEye", node_of[static_cast<int>(RigJointId::kLeftEye)]);
    bone("rightEye", node_of[static_cast<int>(RigJointId::kRightEye)]);
    tinygltf::Value::Object humanoid;
    humanoid["humanBones"] = tinygltf::Value(std::move(bones));
    tinygltf::Value::Object blink_node;
    blink_node["node"] = tinygltf::Value(tracks.back().node);
    tinygltf::Value::Object preset;
    preset["blink"] = tinygltf::Value(std::move(blink_node));
    tinygltf::Value::Object expressions;
    expressions["preset"] = tinygltf::Value(std::move(preset));
    tinygltf::Value::Object extension;
    extension["specVersion"] = tinygltf::Value(std::string("1.0"));
    extension["humanoid"] = tinygltf::Value(std::move(humanoid));
    extension["expressions"] = tinygltf::Value(std::move(expressions));
    model.extensions["VRMC_vrm_animation"] =
        tinygltf::Value(std::move(extension));
    model.extensionsUsed.push_back("VRMC_vrm_animation");
  }
  return model;
}

class GltfWriter final : public FrameWriter {
 public:
  GltfWriter(GltfContainer container, std::ostream* out, NamedRig rig,
             Flavour flavour)
      : container_(container),
        out_(out),
        rig_(std::move(rig)),
        flavour_(flavour) {}

  absl::Status Begin(const ClipInfo& info) override {
    return clip_.Begin(info);
  }
  absl::Status Write(const Frame& frame) override { return clip_.Add(frame); }

  absl::Status Finish() override {
    if (absl::Status s = clip_.CheckComplete(); !s.ok()) return s;
    const tinygltf::Model model = BuildModel(clip_, rig_, flavour_);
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
  NamedRig rig_;
  Flavour flavour_;
  ClipBuffer clip_;
};

}  // namespace

std::unique_ptr<FrameWriter> MakeGltfWriter(GltfContainer container,
                                            std::ostream* out) {
  return MakeGltfWriter(container, out, *BuiltInRig("headeye"));
}

std::unique_ptr<FrameWriter> MakeGltfWriter(GltfContainer container,
                                            std::ostream* out,
                                            const NamedRig& rig) {
  return std::make_unique<GltfWriter>(container, out, rig, Flavour::kGltf);
}

std::unique_ptr<FrameWriter> MakeVrmaWriter(std::ostream* out,
                                            const NamedRig& rig) {
  return std::make_unique<GltfWriter>(GltfContainer::kBinary, out, rig,
                                      Flavour::kVrma);
}

}  // namespace headeye::exporter
