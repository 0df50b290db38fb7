// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// The rig a glTF, GLB, BVH or VRMA file is written for: which bone each of
// headeye's joints is in the user's skeleton, the bone's rest rotation and
// parent, and the share of the head's rotation its neck bone takes. Every
// written rotation is rest * delta (delta the model's rotation of the joint,
// rig.h's conventions), so the clip plays on the rig's own rest pose.
// docs/export.md describes the built-in rigs and the rig-file format.

#ifndef HEADEYE_EXPORT_NAMED_RIG_H_
#define HEADEYE_EXPORT_NAMED_RIG_H_

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/statusor.h"

namespace headeye::exporter {

// headeye's joints, in the order files list them.
enum class RigJointId {
  kNeck,
  kHead,
  kLeftEye,
  kRightEye,
  kLeftUpperLid,
  kRightUpperLid,
};
inline constexpr int kRigJointCount = 6;

// The rig file's key of `joint`: "neck", "head", "leftEye", "rightEye",
// "leftUpperLid", "rightUpperLid".
std::string_view RigJointKey(RigJointId joint);

struct RigJoint {
  // False: the rig has no such bone and files leave the joint out (a lid
  // on a rig whose lids are blendshapes; the neck with neck_share 0).
  bool present = false;
  std::string bone;  // The bone's name in the rig; unique in the rig.
  // Rest rotation relative to the parent, unit quaternion x, y, z, w.
  std::array<double, 4> rest = {0.0, 0.0, 0.0, 1.0};
  // Where the joint sits in its parent's frame, metres.
  std::array<double, 3> offset_m = {0.0, 0.0, 0.0};
};

struct NamedRig {
  std::string name;  // "headeye", "vrm", ... or the rig file's "name".
  // Indexed by RigJointId. head, leftEye and rightEye are always present.
  std::array<RigJoint, kRigJointCount> joints;
  // The part of the head's rotation the neck takes, [0, 1]: the neck's
  // delta is D(s * head_yaw, s * head_pitch) and the head's the rest of
  // D(head_yaw, head_pitch), so neck then head turn the head exactly as
  // the model does. 0 leaves the neck out of the files.
  double neck_share = 0.0;

  const RigJoint& joint(RigJointId id) const {
    return joints[static_cast<int>(id)];
  }
  RigJoint& joint(RigJointId id) { return joints[static_cast<int>(id)]; }
  // Whether files carry the neck: present and neck_share > 0.
  bool has_neck() const {
    return joint(RigJointId::kNeck).present && neck_share > 0.0;
  }
};

// The built-in rig names, in the order --help lists them: headeye, vrm,
// mixamo, metahuman.
const std::vector<std::string>& BuiltInRigNames();

// The built-in rig `name`; INVALID_ARGUMENT naming the known ones.
absl::StatusOr<NamedRig> BuiltInRig(std::string_view name);

// A rig file's text (docs/export.md): strict JSON (no duplicate keys, no
// unknown keys), every error INVALID_ARGUMENT naming the field path
// ("joints.leftEye.rest[3]: ...") and the allowed values.
absl::StatusOr<NamedRig> ParseRigFile(std::string_view json);

// OK unless a bone of `rig` has white space (or is otherwise unfit for a
// BVH name, which readers split at white space): INVALID_ARGUMENT
// "joints.KEY.bone: ...".
absl::Status CheckBvhNames(const NamedRig& rig);

// `name_or_path`: a built-in name, else a file ending in ".json" read and
// parsed (NOT_FOUND if it cannot be read). Error messages lead with
// "--rig: ".
absl::StatusOr<NamedRig> LoadRig(std::string_view name_or_path);

}  // namespace headeye::exporter

#endif  // HEADEYE_EXPORT_NAMED_RIG_H_
