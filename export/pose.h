// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// The rotation of each of a rig's joints at a frame, shared by the glTF,
// VRMA and BVH writers: the model's delta per joint (rig.h's conventions)
// and the rig's rest applied before it. An identity rest and a rig without
// a neck give the delta's own bits, so the default rig's files are those of
// the writers before rigs existed.

#ifndef HEADEYE_EXPORT_POSE_H_
#define HEADEYE_EXPORT_POSE_H_

#include <array>
#include <cmath>

#include "headeye/export/named_rig.h"
#include "headeye/export/rig.h"
#include "headeye/model/clip.h"
#include "headeye/model/frame.h"

namespace headeye::exporter::internal {

inline constexpr double kPi = 3.14159265358979323846;

struct Quat {
  double x = 0.0, y = 0.0, z = 0.0, w = 1.0;
};

inline Quat Multiply(const Quat& a, const Quat& b) {
  return {a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
          a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x,
          a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w,
          a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z};
}
inline Quat Conjugate(const Quat& q) { return {-q.x, -q.y, -q.z, q.w}; }

// D(yaw, pitch) = R_Y(yaw) R_X(-pitch) (docs/integration.md derives it).
// Pitch 0 gives the pure yaw (0, sin(y/2), 0, cos(y/2)) exactly.
inline Quat YawPitch(double yaw_deg, double pitch_deg) {
  const double hy = yaw_deg * kPi / 360.0;
  const double hp = pitch_deg * kPi / 360.0;
  const double cy = std::cos(hy), sy = std::sin(hy);
  const double cp = std::cos(hp), sp = std::sin(hp);
  return {pitch_deg == 0.0 ? 0.0 : -cy * sp, sy * cp,
          pitch_deg == 0.0 ? 0.0 : sy * sp, cy * cp};
}

// A rotation of `deg` about +X (+ turns +Z toward -Y: a lid closing).
inline Quat AboutX(double deg) {
  const double half = deg * kPi / 360.0;
  return {std::sin(half), 0.0, 0.0, std::cos(half)};
}

inline bool IsIdentity(const std::array<double, 4>& q) {
  return q[0] == 0.0 && q[1] == 0.0 && q[2] == 0.0 && q[3] == 1.0;
}

// The lid joint's angle about +X, degrees: the blink (eyelid_closure *
// kLidClosedDeg, down) less the gaze-following lift (upper_lid_deg, + up).
inline double LidAngleDeg(const Frame& f, const ChannelSet& channels) {
  return f.eyelid_closure * kLidClosedDeg -
         (channels.upper_lid ? f.upper_lid_deg : 0.0);
}

struct EyeAngles {
  double yaw_deg, pitch_deg;
};
// The left (0) or right (1) eye's angles: the per-eye fields when the
// clip carries them, else the eye's (equal for targets at infinity).
inline EyeAngles EyeOf(const Frame& f, const ChannelSet& channels, int eye) {
  if (!channels.eyes) return {f.eye_yaw_deg, f.eye_pitch_deg};
  return eye == 0 ? EyeAngles{f.left_eye_yaw_deg, f.left_eye_pitch_deg}
                  : EyeAngles{f.right_eye_yaw_deg, f.right_eye_pitch_deg};
}

// Every joint's delta at `f`, indexed by RigJointId.
inline std::array<Quat, kRigJointCount> Deltas(const Frame& f,
                                               const ChannelSet& channels,
                                               const NamedRig& rig) {
  std::array<Quat, kRigJointCount> d;
  const Quat head = YawPitch(f.head_yaw_deg, f.head_pitch_deg);
  if (rig.has_neck()) {
    const double s = rig.neck_share;
    const Quat neck = YawPitch(s * f.head_yaw_deg, s * f.head_pitch_deg);
    d[static_cast<int>(RigJointId::kNeck)] = neck;
    d[static_cast<int>(RigJointId::kHead)] = Multiply(Conjugate(neck), head);
  } else {
    d[static_cast<int>(RigJointId::kHead)] = head;
  }
  for (int eye = 0; eye < 2; ++eye) {
    const EyeAngles a = EyeOf(f, channels, eye);
    d[static_cast<int>(eye == 0 ? RigJointId::kLeftEye
                                : RigJointId::kRightEye)] =
        YawPitch(a.yaw_deg, a.pitch_deg);
  }
  const Quat lid = AboutX(LidAngleDeg(f, channels));
  d[static_cast<int>(RigJointId::kLeftUpperLid)] = lid;
  d[static_cast<int>(RigJointId::kRightUpperLid)] = lid;
  return d;
}

// rest * delta; the delta itself (same bits) for an identity rest.
inline Quat Local(const RigJoint& joint, const Quat& delta) {
  if (IsIdentity(joint.rest)) return delta;
  const Quat rest{joint.rest[0], joint.rest[1], joint.rest[2], joint.rest[3]};
  return Multiply(rest, delta);
}

// The BVH channels Yrotation, Xrotation, Zrotation (degrees) of `q`:
// R = R_Y(a) R_X(b) R_Z(c), the order BVH composes them in.
inline std::array<double, 3> EulerYxz(const Quat& q) {
  const double r02 = 2 * (q.x * q.z + q.w * q.y);
  const double r22 = 1 - 2 * (q.x * q.x + q.y * q.y);
  const double r12 = 2 * (q.y * q.z - q.w * q.x);
  const double r10 = 2 * (q.x * q.y + q.w * q.z);
  const double r11 = 1 - 2 * (q.x * q.x + q.z * q.z);
  const double deg = 180.0 / kPi;
  return {std::atan2(r02, r22) * deg,
          std::asin(std::fmax(-1.0, std::fmin(1.0, -r12))) * deg,
          std::atan2(r10, r11) * deg};
}

}  // namespace headeye::exporter::internal

#endif  // HEADEYE_EXPORT_POSE_H_
