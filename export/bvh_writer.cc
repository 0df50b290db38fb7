// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0

#include "headeye/export/bvh_writer.h"

#include <string>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "export/clip_buffer.h"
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
void AppendOffset(const std::string& indent, const double (&metres)[3],
                  std::string* out) {
  absl::StrAppend(out, indent, "OFFSET");
  for (double m : metres) {
    out->push_back(' ');
    AppendNumber(m * kCentimetresPerMetre, out);
  }
  out->push_back('\n');
}

// A child of the head with three rotation channels and an end site.
void AppendChildJoint(const char* name, const double (&offset_m)[3],
                      const double (&end_site_m)[3], std::string* out) {
  absl::StrAppend(out, "\tJOINT ", name, "\n\t{\n");
  AppendOffset("\t\t", offset_m, out);
  absl::StrAppend(out, "\t\tCHANNELS 3 Yrotation Xrotation Zrotation\n",
                  "\t\tEnd Site\n\t\t{\n");
  AppendOffset("\t\t\t", end_site_m, out);
  absl::StrAppend(out, "\t\t}\n\t}\n");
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

std::string BvhText(const ClipBuffer& clip) {
  std::string out = "HIERARCHY\n";
  // The root's OFFSET is zero and its position channels carry the head
  // position: readers differ in how they combine the two (three.js adds
  // them), and with a zero offset every reader puts the head in one place.
  constexpr double kZero[3] = {0.0, 0.0, 0.0};
  absl::StrAppend(&out, "ROOT ", kHeadJoint, "\n{\n");
  AppendOffset("\t", kZero, &out);
  out.append(
      "\tCHANNELS 6 Xposition Yposition Zposition Yrotation Xrotation "
      "Zrotation\n");
  AppendChildJoint(kLeftEyeJoint, kLeftEyeOffsetM, kEyeEndSiteM, &out);
  AppendChildJoint(kRightEyeJoint, kRightEyeOffsetM, kEyeEndSiteM, &out);
  const bool lids = clip.info().channels.eyelid;
  if (lids) {
    AppendChildJoint(kLeftUpperLidJoint, kLeftEyeOffsetM, kLidEndSiteM, &out);
    AppendChildJoint(kRightUpperLidJoint, kRightEyeOffsetM, kLidEndSiteM, &out);
  }
  out.append("}\nMOTION\n");
  absl::StrAppend(&out, "Frames: ", clip.frames().size(), "\n");
  out.append(absl::StrFormat("Frame Time: %.9f\n", 1.0 / clip.info().fps));

  std::string head_position;
  for (double m : kHeadPositionM) {
    AppendNumber(m * kCentimetresPerMetre, &head_position);
    head_position.push_back(' ');
  }
  for (const Frame& frame : clip.frames()) {
    // Per joint Y, X, Z rotation: the yaw, minus the pitch, no roll; the
    // lids' X is the blink (rig.h, kLidClosedDeg).
    out.append(head_position);
    AppendRotation(frame.head_yaw_deg, frame.head_pitch_deg, &out);
    for (int eye = 0; eye < 2; ++eye) {
      out.push_back(' ');
      AppendRotation(frame.eye_yaw_deg, frame.eye_pitch_deg, &out);
    }
    if (lids) {
      for (int lid = 0; lid < 2; ++lid) {
        out.append(" 0.000000 ");
        AppendNumber(frame.eyelid_closure * kLidClosedDeg, &out);
        out.append(" 0.000000");
      }
    }
    out.push_back('\n');
  }
  return out;
}

class BvhWriter final : public FrameWriter {
 public:
  explicit BvhWriter(std::ostream* out) : out_(out) {}

  absl::Status Begin(const ClipInfo& info) override {
    return clip_.Begin(info);
  }
  absl::Status Write(const Frame& frame) override { return clip_.Add(frame); }

  absl::Status Finish() override {
    if (absl::Status s = clip_.CheckComplete(); !s.ok()) return s;
    const std::string text = BvhText(clip_);
    out_->write(text.data(), static_cast<std::streamsize>(text.size()));
    out_->flush();
    if (!*out_) return absl::DataLossError("writing the BVH output failed");
    return absl::OkStatus();
  }

 private:
  std::ostream* out_;
  ClipBuffer clip_;
};

}  // namespace

std::unique_ptr<FrameWriter> MakeBvhWriter(std::ostream* out) {
  return std::make_unique<BvhWriter>(out);
}

}  // namespace headeye::exporter
