// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0

#include "headeye/export/frame_writer.h"

#include <cmath>
#include <initializer_list>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "headeye/export/bvh_writer.h"
#include "headeye/export/gltf_writer.h"
#include "headeye/model/numbers.h"

namespace headeye::exporter {
namespace {

// Lines are gathered in a string and handed to the stream in blocks, so a
// clip of 60 000 frames costs a few writes rather than one per field.
constexpr size_t kFlushBytes = 1 << 16;

class TextWriter : public FrameWriter {
 public:
  explicit TextWriter(std::ostream* out) : out_(out) {}

  absl::Status Finish() override {
    Flush();
    out_->flush();
    if (!*out_) return absl::DataLossError("writing the output failed");
    return absl::OkStatus();
  }

 protected:
  void MaybeFlush() {
    if (buffer_.size() >= kFlushBytes) Flush();
  }
  void Flush() {
    out_->write(buffer_.data(), static_cast<std::streamsize>(buffer_.size()));
    buffer_.clear();
  }

  // Checks `info` and that Begin comes once; keeps its channel choice.
  absl::Status StartClip(const ClipInfo& info) {
    if (begun_) return absl::FailedPreconditionError("Begin called twice");
    if (absl::Status s = ValidateClipInfo(info); !s.ok()) return s;
    begun_ = true;
    channels_ = info.channels;
    return absl::OkStatus();
  }

  std::ostream* out_;
  std::string buffer_;
  bool begun_ = false;
  ChannelSet channels_;
};

class CsvWriter final : public TextWriter {
 public:
  using TextWriter::TextWriter;

  absl::Status Begin(const ClipInfo& info) override {
    if (absl::Status s = StartClip(info); !s.ok()) return s;
    absl::StrAppend(&buffer_, CsvHeader(channels_), "\n");
    return absl::OkStatus();
  }
  absl::Status Write(const Frame& frame) override {
    AppendCsvRow(frame, &buffer_, channels_);
    buffer_.push_back('\n');
    MaybeFlush();
    return absl::OkStatus();
  }
};

class JsonlWriter final : public TextWriter {
 public:
  using TextWriter::TextWriter;

  void AppendKey(const char* key, double value) {
    absl::StrAppend(&buffer_, ",\"", key, "\":");
    AppendShortest(value, &buffer_);
  }

  absl::Status Begin(const ClipInfo& info) override { return StartClip(info); }
  absl::Status Write(const Frame& frame) override {
    // Shortest round-trip numbers are valid JSON numbers (always finite).
    absl::StrAppend(&buffer_, "{\"index\":", frame.index, ",\"time_s\":");
    AppendShortest(frame.time_s, &buffer_);
    buffer_.append(",\"head_yaw_deg\":");
    AppendShortest(frame.head_yaw_deg, &buffer_);
    buffer_.append(",\"eye_yaw_deg\":");
    AppendShortest(frame.eye_yaw_deg, &buffer_);
    buffer_.append(",\"gaze_yaw_deg\":");
    AppendShortest(frame.gaze_yaw_deg, &buffer_);
    absl::StrAppend(&buffer_, ",\"eye_phase\":\"",
                    std::string(EyePhaseName(frame.eye_phase)),
                    "\",\"head_phase\":\"",
                    std::string(HeadPhaseName(frame.head_phase)), "\"");
    if (channels_.pitch) {
      buffer_.append(",\"head_pitch_deg\":");
      AppendShortest(frame.head_pitch_deg, &buffer_);
      buffer_.append(",\"eye_pitch_deg\":");
      AppendShortest(frame.eye_pitch_deg, &buffer_);
      buffer_.append(",\"gaze_pitch_deg\":");
      AppendShortest(frame.gaze_pitch_deg, &buffer_);
    }
    if (channels_.eyelid) {
      buffer_.append(",\"eyelid_closure\":");
      AppendShortest(frame.eyelid_closure, &buffer_);
    }
    if (channels_.target) {
      absl::StrAppend(&buffer_, ",\"target_index\":", frame.target_index);
    }
    if (channels_.eyes) {
      AppendKey("left_eye_yaw_deg", frame.left_eye_yaw_deg);
      AppendKey("right_eye_yaw_deg", frame.right_eye_yaw_deg);
      AppendKey("left_eye_pitch_deg", frame.left_eye_pitch_deg);
      AppendKey("right_eye_pitch_deg", frame.right_eye_pitch_deg);
    }
    if (channels_.aim) {
      AppendKey("target_yaw_deg", frame.target_yaw_deg);
      AppendKey("target_pitch_deg", frame.target_pitch_deg);
      AppendKey("fixation_distance_m", frame.fixation_distance_m);
    }
    if (channels_.upper_lid) AppendKey("upper_lid_deg", frame.upper_lid_deg);
    buffer_.append("}\n");
    MaybeFlush();
    return absl::OkStatus();
  }
};

class ArkitCsvWriter final : public TextWriter {
 public:
  ArkitCsvWriter(std::ostream* out, const ArkitRanges& ranges)
      : TextWriter(out), ranges_(ranges) {}

  absl::Status Begin(const ClipInfo& info) override {
    if (absl::Status s = ValidateArkitRanges(ranges_); !s.ok()) return s;
    if (absl::Status s = StartClip(info); !s.ok()) return s;
    absl::StrAppend(&buffer_, ArkitCsvHeader(), "\n");
    return absl::OkStatus();
  }
  absl::Status Write(const Frame& frame) override {
    AppendArkitRow(frame, ranges_, &buffer_);
    buffer_.push_back('\n');
    MaybeFlush();
    return absl::OkStatus();
  }

 private:
  ArkitRanges ranges_;
};

// c(x) of the ARKit mapping: x clamped to [0, 1].
double Clamp01(double x) { return std::fmin(1.0, std::fmax(0.0, x)); }

constexpr const char* kArkitEyeNames[14] = {
    "eyeBlinkLeft",     "eyeLookDownLeft", "eyeLookInLeft",   "eyeLookOutLeft",
    "eyeLookUpLeft",    "eyeSquintLeft",   "eyeWideLeft",     "eyeBlinkRight",
    "eyeLookDownRight", "eyeLookInRight",  "eyeLookOutRight", "eyeLookUpRight",
    "eyeSquintRight",   "eyeWideRight",
};

}  // namespace

absl::Status ValidateArkitRanges(const ArkitRanges& ranges) {
  const struct {
    const char* flag;
    double value;
  } fields[] = {{"--arkit-out-deg", ranges.out_deg},
                {"--arkit-in-deg", ranges.in_deg},
                {"--arkit-up-deg", ranges.up_deg},
                {"--arkit-down-deg", ranges.down_deg}};
  for (const auto& f : fields) {
    if (!(f.value > 0.0 && f.value <= kMaxArkitRangeDeg)) {
      return absl::InvalidArgumentError(
          absl::StrCat(f.flag, ": must be a finite number of degrees in (0, ",
                       kMaxArkitRangeDeg, "]; got ", FormatShortest(f.value)));
    }
  }
  return absl::OkStatus();
}

std::string ArkitCsvHeader() {
  return absl::StrCat("time_s,", absl::StrJoin(kArkitEyeNames, ","),
                      ",headYaw,headPitch,headRoll");
}

std::array<double, 14> ArkitEyeWeights(const Frame& f, const ArkitRanges& r) {
  const double blink = f.eyelid_closure;
  const double wide = Clamp01(f.upper_lid_deg / r.up_deg);
  // The left eye looks out (away from the nose) to the character's left,
  // +yaw; the right eye looks out to its right, -yaw.
  return {blink,
          Clamp01(-f.left_eye_pitch_deg / r.down_deg),
          Clamp01(-f.left_eye_yaw_deg / r.in_deg),
          Clamp01(f.left_eye_yaw_deg / r.out_deg),
          Clamp01(f.left_eye_pitch_deg / r.up_deg),
          0.0,
          wide,
          blink,
          Clamp01(-f.right_eye_pitch_deg / r.down_deg),
          Clamp01(f.right_eye_yaw_deg / r.in_deg),
          Clamp01(-f.right_eye_yaw_deg / r.out_deg),
          Clamp01(f.right_eye_pitch_deg / r.up_deg),
          0.0,
          wide};
}

void AppendArkitRow(const Frame& frame, const ArkitRanges& ranges,
                    std::string* out) {
  AppendShortest(frame.time_s, out);
  for (double w : ArkitEyeWeights(frame, ranges)) {
    out->push_back(',');
    AppendShortest(w, out);
  }
  out->push_back(',');
  AppendShortest(frame.head_yaw_deg, out);
  out->push_back(',');
  AppendShortest(frame.head_pitch_deg, out);
  out->append(",0");
}

ClipInfo ClipInfoFor(const GazeRequest& request, uint32_t first_frame) {
  ClipInfo info;
  info.fps = request.fps;
  info.first_frame = first_frame;
  info.mode = request.mode;
  info.request = request;
  return info;
}

absl::Status ValidateClipInfo(const ClipInfo& info) {
  if (!(info.fps > 0.0 && info.fps <= kMaxFps)) {
    return absl::InvalidArgumentError(
        absl::StrCat("fps must be a finite number in (0, ", kMaxFps,
                     "] Hz; got ", FormatShortest(info.fps)));
  }
  return absl::OkStatus();
}

std::string CsvHeader(ChannelSet channels) {
  std::string header = kCsvHeader;
  if (channels.pitch) header += ",head_pitch_deg,eye_pitch_deg,gaze_pitch_deg";
  if (channels.eyelid) header += ",eyelid_closure";
  if (channels.target) header += ",target_index";
  if (channels.eyes) absl::StrAppend(&header, ",", kCsvEyeColumns);
  if (channels.aim) absl::StrAppend(&header, ",", kCsvAimColumns);
  if (channels.upper_lid) absl::StrAppend(&header, ",", kCsvUpperLidColumn);
  return header;
}

void AppendCsvRow(const Frame& frame, std::string* out, ChannelSet channels) {
  absl::StrAppend(out, frame.index, ",");
  AppendShortest(frame.time_s, out);
  out->push_back(',');
  AppendShortest(frame.head_yaw_deg, out);
  out->push_back(',');
  AppendShortest(frame.eye_yaw_deg, out);
  out->push_back(',');
  AppendShortest(frame.gaze_yaw_deg, out);
  absl::StrAppend(out, ",", std::string(EyePhaseName(frame.eye_phase)), ",",
                  std::string(HeadPhaseName(frame.head_phase)));
  if (channels.pitch) {
    for (double value :
         {frame.head_pitch_deg, frame.eye_pitch_deg, frame.gaze_pitch_deg}) {
      out->push_back(',');
      AppendShortest(value, out);
    }
  }
  if (channels.eyelid) {
    out->push_back(',');
    AppendShortest(frame.eyelid_closure, out);
  }
  if (channels.target) absl::StrAppend(out, ",", frame.target_index);
  auto append = [out](std::initializer_list<double> values) {
    for (double value : values) {
      out->push_back(',');
      AppendShortest(value, out);
    }
  };
  if (channels.eyes) {
    append({frame.left_eye_yaw_deg, frame.right_eye_yaw_deg,
            frame.left_eye_pitch_deg, frame.right_eye_pitch_deg});
  }
  if (channels.aim) {
    append({frame.target_yaw_deg, frame.target_pitch_deg,
            frame.fixation_distance_m});
  }
  if (channels.upper_lid) append({frame.upper_lid_deg});
}

const std::vector<std::string>& FrameFormats() {
  static const std::vector<std::string>* const kFormats =
      new std::vector<std::string>{"csv", "jsonl", "arkit-csv", "gltf",
                                   "glb", "bvh",   "vrma"};
  return *kFormats;
}

bool IsBinaryFormat(std::string_view format) {
  return format == "glb" || format == "vrma";
}

bool TakesRig(std::string_view format) {
  return format == "gltf" || format == "glb" || format == "bvh" ||
         format == "vrma";
}

absl::StatusOr<std::unique_ptr<FrameWriter>> MakeFrameWriter(
    std::string_view format, std::ostream* out, const WriterOptions& options) {
  if (format == "csv") return std::make_unique<CsvWriter>(out);
  if (format == "jsonl") return std::make_unique<JsonlWriter>(out);
  if (format == "arkit-csv") {
    if (absl::Status s = ValidateArkitRanges(options.arkit); !s.ok()) return s;
    return std::make_unique<ArkitCsvWriter>(out, options.arkit);
  }
  if (format == "gltf" || format == "glb" || format == "bvh") {
    NamedRig rig =
        options.rig.has_value() ? *options.rig : *BuiltInRig("headeye");
    if (format == "bvh") return MakeBvhWriter(out, rig);
    return MakeGltfWriter(
        format == "glb" ? GltfContainer::kBinary : GltfContainer::kJson, out,
        rig);
  }
  if (format == "vrma") {
    return MakeVrmaWriter(
        out, options.rig.has_value() ? *options.rig : *BuiltInRig("vrm"));
  }
  return absl::InvalidArgumentError(absl::StrCat(
      "format must be one of ", absl::StrJoin(FrameFormats(), ", "), "; got '",
      std::string(format), "'"));
}

}  // namespace headeye::exporter
