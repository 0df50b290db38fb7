// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// A frame as one VMC protocol message bundle (OSC 1.0 over UDP), the way VMC
// performers send a model's bones and blend shapes to a marionette (a Unity
// or Unreal scene, VSeeFace, ...): pure functions, so tests can check the
// bytes without a socket.

#ifndef HEADEYE_CLIENT_CLI_COMMANDS_VMC_H_
#define HEADEYE_CLIENT_CLI_COMMANDS_VMC_H_

#include <array>
#include <string>

#include "headeye/model/frame.h"

namespace headeye::cli {

// The rotation D(yaw, pitch) = R_Y(yaw) R_X(-pitch) of headeye's frame
// (X the character's left, Y up, Z forward; + yaw left, + pitch up) as a
// unit quaternion (x, y, z, w); angles in degrees.
std::array<double, 4> HeadeyeQuaternion(double yaw_deg, double pitch_deg);

// The same rotation in Unity's left-handed frame (X the character's right,
// Y up, Z forward): (x, -y, -z, w).
std::array<double, 4> UnityQuaternion(double yaw_deg, double pitch_deg);

// One OSC bundle (time tag 1, "immediately") holding, in this order:
//   /VMC/Ext/OK (i 1)                       the model is loaded;
//   /VMC/Ext/T (f time_s)                   the frame's time;
//   /VMC/Ext/Bone/Pos (s name, f px py pz, f qx qy qz qw) for Neck, Head,
//     LeftEye, RightEye: positions 0, local rotations in Unity's axes;
//     Neck is the identity (the head's whole rotation is on Head), the
//     eyes are relative to the head, each by its own yaw and pitch;
//   /VMC/Ext/Blend/Val (s name, f value) for Blink_L and Blink_R, both
//     eyelid_closure in [0, 1];
//   /VMC/Ext/Blend/Apply.
// Numbers are big-endian float32 and int32 as OSC 1.0 has them.
std::string EncodeVmcBundle(const Frame& frame);

}  // namespace headeye::cli

#endif  // HEADEYE_CLIENT_CLI_COMMANDS_VMC_H_
