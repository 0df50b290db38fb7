// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0

#include "client/cli/commands/vmc.h"

#include <cmath>
#include <cstdint>
#include <cstring>

#include "absl/strings/string_view.h"

namespace headeye::cli {
namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

void AppendInt32(std::string* out, uint32_t value) {
  for (int shift = 24; shift >= 0; shift -= 8) {
    out->push_back(static_cast<char>((value >> shift) & 0xff));
  }
}

void AppendFloat(std::string* out, double value) {
  const float f = static_cast<float>(value);
  uint32_t bits;
  std::memcpy(&bits, &f, sizeof(bits));
  AppendInt32(out, bits);
}

// An OSC string: the bytes, a NUL, then NULs to a multiple of 4.
void AppendString(std::string* out, absl::string_view text) {
  out->append(text.data(), text.size());
  out->push_back('\0');
  while (out->size() % 4 != 0) out->push_back('\0');
}

// A message is appended to a bundle as its int32 size, then itself.
class Bundle {
 public:
  Bundle() {
    AppendString(&bytes_, "#bundle");
    AppendInt32(&bytes_, 0);  // Time tag 1: "immediately".
    AppendInt32(&bytes_, 1);
  }
  void Add(const std::string& message) {
    AppendInt32(&bytes_, static_cast<uint32_t>(message.size()));
    bytes_ += message;
  }
  const std::string& bytes() const { return bytes_; }

 private:
  std::string bytes_;
};

std::string Message(absl::string_view address, absl::string_view tags) {
  std::string out;
  AppendString(&out, address);
  AppendString(&out, tags);
  return out;
}

std::string BonePos(absl::string_view bone, const std::array<double, 4>& q) {
  std::string out = Message("/VMC/Ext/Bone/Pos", ",sfffffff");
  AppendString(&out, bone);
  for (int i = 0; i < 3; ++i) AppendFloat(&out, 0.0);
  for (double c : q) AppendFloat(&out, c);
  return out;
}

std::string BlendVal(absl::string_view name, double value) {
  std::string out = Message("/VMC/Ext/Blend/Val", ",sf");
  AppendString(&out, name);
  AppendFloat(&out, value);
  return out;
}

}  // namespace

std::array<double, 4> HeadeyeQuaternion(double yaw_deg, double pitch_deg) {
  // R_Y(yaw) R_X(-pitch) as the product of the two half-angle quaternions.
  const double sy = std::sin(yaw_deg * kDegToRad / 2);
  const double cy = std::cos(yaw_deg * kDegToRad / 2);
  const double sx = std::sin(-pitch_deg * kDegToRad / 2);
  const double cx = std::cos(-pitch_deg * kDegToRad / 2);
  return {cy * sx, sy * cx, -sy * sx, cy * cx};
}

std::array<double, 4> UnityQuaternion(double yaw_deg, double pitch_deg) {
  // Mirroring X turns a right-handed rotation into Unity's left-handed one:
  // the axis's y and z flip with the handedness.
  const std::array<double, 4> q = HeadeyeQuaternion(yaw_deg, pitch_deg);
  return {q[0], -q[1], -q[2], q[3]};
}

std::string EncodeVmcBundle(const Frame& frame) {
  Bundle bundle;
  std::string ok = Message("/VMC/Ext/OK", ",i");
  AppendInt32(&ok, 1);
  bundle.Add(ok);
  std::string time = Message("/VMC/Ext/T", ",f");
  AppendFloat(&time, frame.time_s);
  bundle.Add(time);
  bundle.Add(BonePos("Neck", {0.0, 0.0, 0.0, 1.0}));
  bundle.Add(BonePos(
      "Head", UnityQuaternion(frame.head_yaw_deg, frame.head_pitch_deg)));
  bundle.Add(BonePos("LeftEye", UnityQuaternion(frame.left_eye_yaw_deg,
                                                frame.left_eye_pitch_deg)));
  bundle.Add(BonePos("RightEye", UnityQuaternion(frame.right_eye_yaw_deg,
                                                 frame.right_eye_pitch_deg)));
  bundle.Add(BlendVal("Blink_L", frame.eyelid_closure));
  bundle.Add(BlendVal("Blink_R", frame.eyelid_closure));
  bundle.Add(Message("/VMC/Ext/Blend/Apply", ","));
  return bundle.bytes();
}

}  // namespace headeye::cli
