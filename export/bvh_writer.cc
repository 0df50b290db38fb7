// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0

#include "headeye/export/bvh_writer.h"

#include <array>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "export/clip_buffer.h"
#include "export/pose.h"
#include "headeye/export/rig.h"

namespace headeye::exporter {
namespace {

// Fixed-point text for a BVH number. Values that round to zero are written
// without a sign, so an unmoving channel reads "0.000000", not "-0.000000".
void AppendNumber(double value, std::string* out) {
  std::string text = absl::StrFormat("%.*f", kBvhDecimals, value);
  if (text.front() == '-' &&
      text.find_first_not_of("-0.") == std::string::npos) {
    text.erase(0, 1);
  }
  out->append(text);
}

// "OFFSET x y z" for a position in metres, written in centimetres.
void AppendOffset(const std::string& indent,
                  const std::array<double, 3>& metres, std::string* out) {
  absl::StrAppend(out, indent, "OFFSET");
  for (double m : metres) {
    out->push_back(' ');
    AppendNumber(m * kCentimetresPerMetre, out);
  }
  out->push_back('\n');
}

std::array<double, 3> Array(const double (&m)[3]) { return {m[0], m[1], m[2]}; }

// A leaf joint with three rotation channels and an end site.
void AppendLeafJoint(const std::string& indent, const std::string& name,
                     const std::array<double, 3>& offset_m,
                     const double (&end_site_m)[3], std::string* out) {
  absl::StrAppend(out, indent, "JOINT ", name, "\n", indent, "{\n");
  AppendOffset(indent + "\t", offset_m, out);
  absl::StrAppend(out, indent, "\tCHANNELS 3 Yrotation Xrotation Zrotation\n",
                  indent, "\tEnd Site\n", indent, "\t{\n");
  AppendOffset(indent + "\t\t", Array(end_site_m), out);
  absl::StrAppend(out, indent, "\t}\n", indent, "}\n");
}

// One joint's "Y X Z" rotation values for D(yaw, pitch) = R_Y(yaw)
// R_X(-pitch): BVH composes a joint's rotation channels in the order they
// are listed (R_Y R_X R_Z), and a BVH Xrotation of +a is R_X(a), which
// turns the face down, so the X channel is -pitch.
void AppendRotation(double yaw_deg, double pitch_deg, std::string* out) {
  AppendNumber(yaw_deg, out);
  out->push_back(' ');
  AppendNumber(-pitch_deg, out);
  out->append(" 0.000000");
}

void AppendEuler(const internal::Quat& q, std::string* out) {
  const std::array<double, 3> e = internal::EulerYxz(q);
  AppendNumber(e[0], out);
  out->push_back(' ');
  AppendNumber(e[1], out);
  out->push_back(' ');
  AppendNumber(e[2], out);
}

std::string BvhText(const ClipBuffer& clip, const NamedRig& rig) {
  const ChannelSet channels = clip.info().channels;
  const bool neck = rig.has_neck();
  const RigJoint& head = rig.joint(RigJointId::kHead);
  std::vector<RigJointId> children = {RigJointId::kLeftEye,
                                      RigJointId::kRightEye};
  if (channels.eyelid) {
    for (RigJointId lid :
         {RigJointId::kLeftUpperLid, RigJointId::kRightUpperLid}) {
      if (rig.joint(lid).present) children.push_back(lid);
    }
  }
  std::string out = "HIERARCHY\n";
  // The root's OFFSET is zero and its position channels carry the root's
  // position: readers differ in how they combine the two (three.js adds
  // them), and with a zero offset every reader puts the root in one place.
  const std::array<double, 3> zero = {0.0, 0.0, 0.0};
  const RigJoint& root = neck ? rig.joint(RigJointId::kNeck) : head;
  absl::StrAppend(&out, "ROOT ", root.bone, "\n{\n");
  AppendOffset("\t", zero, &out);
  out.append(
      "\tCHANNELS 6 Xposition Yposition Zposition Yrotation Xrotation "
      "Zrotation\n");
  std::string indent = "\t";
  if (neck) {
    absl::StrAppend(&out, "\tJOINT ", head.bone, "\n\t{\n");
    AppendOffset("\t\t", head.offset_m, &out);
    out.append("\t\tCHANNELS 3 Yrotation Xrotation Zrotation\n");
    indent = "\t\t";
  }
  for (RigJointId id : children) {
    const bool lid =
        id == RigJointId::kLeftUpperLid || id == RigJointId::kRightUpperLid;
    AppendLeafJoint(indent, rig.joint(id).bone, rig.joint(id).offset_m,
                    lid ? kLidEndSiteM : kEyeEndSiteM, &out);
  }
  if (neck) out.append("\t}\n");
  out.append("}\nMOTION\n");
  absl::StrAppend(&out, "Frames: ", clip.frames().size(), "\n");
  out.append(absl::StrFormat("Frame Time: %.9f\n", 1.0 / clip.info().fps));

  std::string root_position;
  for (double m : neck ? root.offset_m : Array(kHeadPositionM)) {
    AppendNumber(m * kCentimetresPerMetre, &root_position);
    root_position.push_back(' ');
  }
  std::vector<RigJointId> rotated;
  if (neck) rotated.push_back(RigJointId::kNeck);
  rotated.push_back(RigJointId::kHead);
  rotated.insert(rotated.end(), children.begin(), children.end());
  for (const Frame& frame : clip.frames()) {
    out.append(root_position);
    const std::array<internal::Quat, kRigJointCount> deltas =
        internal::Deltas(frame, channels, rig);
    bool first = true;
    for (RigJointId id : rotated) {
      if (!first) out.push_back(' ');
      first = false;
      const RigJoint& joint = rig.joint(id);
      const bool identity = internal::IsIdentity(joint.rest);
      // Per joint Y, X, Z rotation: the yaw, minus the pitch, no roll; the
      // lids' X is their angle (rig.h, kLidClosedDeg). A rest, or the head
      // under a neck, makes a general rotation, written as its Euler angles.
      if (id == RigJointId::kLeftUpperLid || id == RigJointId::kRightUpperLid) {
        if (identity) {
          out.append("0.000000 ");
          AppendNumber(internal::LidAngleDeg(frame, channels), &out);
          out.append(" 0.000000");
          continue;
        }
      } else if (identity && id != RigJointId::kNeck &&
                 !(id == RigJointId::kHead && neck)) {
        if (id == RigJointId::kHead) {
          AppendRotation(frame.head_yaw_deg, frame.head_pitch_deg, &out);
        } else {
          const internal::EyeAngles a = internal::EyeOf(
              frame, channels, id == RigJointId::kLeftEye ? 0 : 1);
          AppendRotation(a.yaw_deg, a.pitch_deg, &out);
        }
        continue;
      }
      AppendEuler(internal::Local(joint, deltas[static_cast<int>(id)]), &out);
    }
    out.push_back('\n');
  }
  return out;
}

class BvhWriter final : public FrameWriter {
 public:
  BvhWriter(std::ostream* out, NamedRig rig)
      : out_(out), rig_(std::move(rig)) {}

  absl::Status Begin(const ClipInfo& info) override {
    if (absl::Status s = CheckBvhNames(rig_); !s.ok()) return s;
    return clip_.Begin(info);
  }
  absl::Status Write(const Frame& frame) override { return clip_.Add(frame); }

  absl::Status Finish() override {
    if (absl::Status s = clip_.CheckComplete(); !s.ok()) return s;
    const std::string text = BvhText(clip_, rig_);
    out_->write(text.data(), static_cast<std::streamsize>(text.size()));
    out_->flush();
    if (!*out_) return absl::DataLossError("writing the BVH output failed");
    return absl::OkStatus();
  }

 private:
  std::ostream* out_;
  NamedRig rig_;
  ClipBuffer clip_;
};

}  // namespace

std::unique_ptr<FrameWriter> MakeBvhWriter(std::ostream* out) {
  return MakeBvhWriter(out, *BuiltInRig("headeye"));
}

std::unique_ptr<FrameWriter> MakeBvhWriter(std::ostream* out,
                                           const NamedRig& rig) {
  return std::make_unique<BvhWriter>(out, rig);
}

}  // namespace headeye::exporter
