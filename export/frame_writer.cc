// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0

#include "headeye/export/frame_writer.h"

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
    buffer_.append("}\n");
    MaybeFlush();
    return absl::OkStatus();
  }
};

}  // namespace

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
}

const std::vector<std::string>& FrameFormats() {
  static const std::vector<std::string>* const kFormats =
      new std::vector<std::string>{"csv", "jsonl", "gltf", "glb", "bvh"};
  return *kFormats;
}

bool IsBinaryFormat(std::string_view format) { return format == "glb"; }

absl::StatusOr<std::unique_ptr<FrameWriter>> MakeFrameWriter(
    std::string_view format, std::ostream* out) {
  if (format == "csv") return std::make_unique<CsvWriter>(out);
  if (format == "jsonl") return std::make_unique<JsonlWriter>(out);
  if (format == "gltf") return MakeGltfWriter(GltfContainer::kJson, out);
  if (format == "glb") return MakeGltfWriter(GltfContainer::kBinary, out);
  if (format == "bvh") return MakeBvhWriter(out);
  return absl::InvalidArgumentError(absl::StrCat(
      "format must be one of ", absl::StrJoin(FrameFormats(), ", "), "; got '",
      std::string(format), "'"));
}

}  // namespace headeye::exporter
