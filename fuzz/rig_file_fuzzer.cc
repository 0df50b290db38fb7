// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// What `headeye synth|script --rig FILE.json` does with a rig file's bytes:
// exporter::ParseRigFile, then a short clip written with the rig in glTF,
// GLB, BVH and VRMA. Besides the sanitizers' checks, it traps when:
//  - a refusal is not INVALID_ARGUMENT or its message does not start with
//    a field path ("joints.", "name", "neck_share", "(top level)") or a key
//    named twice;
//  - an accepted rig breaks what named_rig.h promises: head and both eyes
//    present with non-empty, distinct bone names, rests unit quaternions
//    (within 1e-12 after normalization), the neck share in [0, 1] and 0
//    without a neck;
//  - a writer refuses the accepted rig (BVH: unless a bone name has white
//    space or a brace, CheckBvhNames), or writes nothing.

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <set>
#include <sstream>
#include <string>
#include <string_view>

#include "absl/status/status.h"
#include "headeye/export/frame_writer.h"
#include "headeye/export/named_rig.h"

namespace {

using headeye::exporter::NamedRig;
using headeye::exporter::RigJointId;

void Check(bool ok) {
  if (!ok) __builtin_trap();
}

bool StartsWithPath(std::string_view message) {
  for (std::string_view prefix :
       {"joints", "name", "neck_share", "(top level)"}) {
    if (message.substr(0, prefix.size()) == prefix) return true;
  }
  // A duplicate or unknown key is named by itself: "KEY: given twice",
  // "KEY: unknown field".
  return message.find(": given twice") != std::string_view::npos ||
         message.find(": unknown field") != std::string_view::npos;
}

void CheckRig(const NamedRig& rig) {
  std::set<std::string> bones;
  for (RigJointId id :
       {RigJointId::kHead, RigJointId::kLeftEye, RigJointId::kRightEye}) {
    Check(rig.joint(id).present);
  }
  for (const auto& joint : rig.joints) {
    if (!joint.present) continue;
    Check(!joint.bone.empty());
    Check(bones.insert(joint.bone).second);
    double norm = 0;
    for (double c : joint.rest) {
      Check(std::isfinite(c));
      norm += c * c;
    }
    Check(std::abs(std::sqrt(norm) - 1.0) < 1e-12);
    for (double m : joint.offset_m) Check(std::isfinite(m));
  }
  Check(rig.neck_share >= 0.0 && rig.neck_share <= 1.0);
  if (!rig.joint(RigJointId::kNeck).present) Check(rig.neck_share == 0.0);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  absl::StatusOr<NamedRig> rig = headeye::exporter::ParseRigFile(text);
  if (!rig.ok()) {
    Check(rig.status().code() == absl::StatusCode::kInvalidArgument);
    Check(StartsWithPath(std::string(rig.status().message())));
    return 0;
  }
  CheckRig(*rig);
  headeye::exporter::ClipInfo info;
  info.fps = 30.0;
  info.channels = headeye::ChannelSet::All();
  headeye::exporter::WriterOptions options;
  options.rig = *rig;
  for (const char* format : {"gltf", "glb", "bvh", "vrma"}) {
    std::ostringstream out;
    auto writer = headeye::exporter::MakeFrameWriter(format, &out, options);
    Check(writer.ok());
    const absl::Status begun = (*writer)->Begin(info);
    // BVH alone refuses names it cannot hold (white space, braces).
    if (std::string_view(format) == "bvh" &&
        !headeye::exporter::CheckBvhNames(*rig).ok()) {
      Check(begun.code() == absl::StatusCode::kInvalidArgument);
      continue;
    }
    Check(begun.ok());
    for (uint32_t i = 0; i < 3; ++i) {
      headeye::Frame f;
      f.index = i;
      f.time_s = i / 30.0;
      f.head_yaw_deg = 30.0 * i;
      f.head_pitch_deg = -10.0 * i;
      f.left_eye_yaw_deg = 5.0 * i;
      f.right_eye_yaw_deg = -5.0 * i;
      f.eyelid_closure = 0.5 * i / 2.0;
      Check((*writer)->Write(f).ok());
    }
    Check((*writer)->Finish().ok());
    Check(!out.str().empty());
  }
  return 0;
}
