// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// The default rig the glTF and BVH exports animate: a head and two eyes.
// docs/export.md explains the conventions; both writers and their tests use
// these constants so the two files describe the same skeleton.
//
// Axes (both formats): Y up, right-handed, the character facing +Z, so its
// left is +X. A yaw of +d degrees is a rotation of +d about +Y, which turns
// the face from +Z towards +X (the character's left). The model's yaw has
// the same sign convention as the request's angle_deg. A pitch of +p (up)
// is a rotation of -p about +X; a (yaw, pitch) pair is yaw first, about the
// parent's up axis, then pitch about the turned right axis:
// D(y, p) = R_Y(y) R_X(-p) (docs/integration.md section 1). The head's
// rotation is D(head_yaw, head_pitch) relative to the body, each eye's
// D(eye_yaw, eye_pitch) relative to the head.

#ifndef HEADEYE_EXPORT_RIG_H_
#define HEADEYE_EXPORT_RIG_H_

namespace headeye::exporter {

// Joint names, identical in glTF (node names) and BVH (joint names).
inline constexpr char kHeadJoint[] = "head";
inline constexpr char kLeftEyeJoint[] = "leftEye";
inline constexpr char kRightEyeJoint[] = "rightEye";
// Upper eyelids, present only in clips with the eyelid channel
// (ClipInfo::channels.eyelid): children of the head, pivoting at the eye
// centres (kLeftEyeOffsetM, kRightEyeOffsetM) so that they close over the
// eyeball, and not children of the eyes, because a lid does not turn with
// the eye's yaw.
inline constexpr char kLeftUpperLidJoint[] = "leftUpperLid";
inline constexpr char kRightUpperLidJoint[] = "rightUpperLid";

// A lid joint's rotation is eyelid_closure * kLidClosedDeg - upper_lid_deg
// degrees about +X: a rotation by +a about +X turns +Z towards -Y, so the
// lid swings down over the eye, 0 at rest (open, level) and kLidClosedDeg
// at closure 1; upper_lid_deg (+ up, the lids following the eyes' pitch,
// carried with the upper-lid channel) lifts it. Without that channel the
// closure reads back exactly as the angle / kLidClosedDeg.
inline constexpr double kLidClosedDeg = 60.0;
// BVH end site of a lid joint: the lid's edge, in front of the eyeball.
inline constexpr double kLidEndSiteM[3] = {0.0, 0.0, 0.014};

// The head's rotation centre is the rig's origin: the model says nothing
// about the body, so the exports place the pivot at 0 and a user's rig
// supplies its own neck position when retargeting.
inline constexpr double kHeadPositionM[3] = {0.0, 0.0, 0.0};

// Eye centres relative to the head pivot, metres, in the head's frame (so
// they turn with the head). Typical adult values, not from the paper: half
// an interpupillary distance of 64 mm to each side, 75 mm above and 85 mm
// in front of the head's rotation centre near the top of the neck.
inline constexpr double kLeftEyeOffsetM[3] = {0.032, 0.075, 0.085};
inline constexpr double kRightEyeOffsetM[3] = {-0.032, 0.075, 0.085};

// BVH end site of each eye: the front of the eyeball (radius 12 mm) along
// the eye's line of sight, +Z at rest, so the bone points where it looks.
inline constexpr double kEyeEndSiteM[3] = {0.0, 0.0, 0.012};

// BVH lengths are centimetres; the glTF file is in metres (its unit).
inline constexpr double kCentimetresPerMetre = 100.0;

}  // namespace headeye::exporter

#endif  // HEADEYE_EXPORT_RIG_H_
