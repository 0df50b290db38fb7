// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0

#include "client/cli/clip.h"

#include <fstream>
#include <iterator>
#include <optional>
#include <utility>

#include "absl/strings/str_cat.h"
#include "common/atomic_file.h"
#include "google/protobuf/util/json_util.h"
#include "headeye/v1/headeye.pb.h"
#include "proto/strict_json.h"
#include "proto/wire.h"

namespace headeye::cli {
namespace {

absl::Status ScriptError(const absl::Status& status) {
  absl::Status out(status.code(), absl::StrCat("script: ", status.message()));
  status.ForEachPayload([&out](absl::string_view url, const absl::Cord& p) {
    out.SetPayload(url, p);
  });
  return out;
}

// `proto` as a script checked against `model`. A model the server serves
// by name has tables only the server knows: the fields that do not depend
// on them are checked here with the built-in tables, the start pose (the
// model's eye range bounds it) is left to the server.
absl::StatusOr<GazeScript> ScriptFor(const v1::GazeScript& proto,
                                     const ModelChoice& model) {
  if (model.tables.has_value()) {
    return wire::ScriptFromProto(proto, *model.tables);
  }
  v1::GazeScript without_start = proto;
  without_start.clear_start();
  absl::StatusOr<GazeScript> script =
      wire::ScriptFromProto(without_start, DefaultModelTables());
  if (!script.ok()) return script.status();
  script->start.head_yaw_deg = proto.start().head_yaw_deg();
  script->start.head_pitch_deg = proto.start().head_pitch_deg();
  script->start.eye_yaw_deg = proto.start().eye_yaw_deg();
  script->start.eye_pitch_deg = proto.start().eye_pitch_deg();
  return script;
}

}  // namespace

ClipInput ShiftClip(const GazeRequest& request, uint32_t start_frame) {
  ClipInput clip;
  clip.source = request;
  clip.start_frame = start_frame;
  clip.info = exporter::ClipInfoFor(request, start_frame);
  clip.info.channels = client::ChannelsOf(clip.source);
  return clip;
}

ClipInput ScriptClip(const GazeScript& script, uint32_t start_frame) {
  ClipInput clip;
  clip.source = script;
  clip.start_frame = start_frame;
  clip.info.fps = script.fps;
  clip.info.first_frame = start_frame;
  clip.info.mode = script.mode;
  clip.info.channels = client::ChannelsOf(clip.source);
  return clip;
}

absl::StatusOr<ScriptOverrides> ScriptOverridesFrom(const CliOptions& options) {
  ScriptOverrides overrides;
  if (options.mode_given) {
    absl::StatusOr<SynthesisMode> mode = ParseMode(options.request.mode);
    if (!mode.ok()) return mode.status();
    overrides.mode = *mode;
  }
  overrides.blinks = options.blinks;
  overrides.seed = options.seed;
  overrides.life = options.life;
  if (options.start_frame_given) {
    overrides.start_frame = options.request.start_frame;
  }
  return overrides;
}

absl::StatusOr<ClipInput> ParseScriptClip(const std::string& json,
                                          const ScriptOverrides& overrides,
                                          const ModelChoice& model) {
  v1::GazeScript proto;
  if (absl::Status s = wire::CheckStrictJson(json, *proto.GetDescriptor());
      !s.ok()) {
    return ScriptError(s);
  }
  const auto parsed = google::protobuf::util::JsonStringToMessage(json, &proto);
  if (!parsed.ok()) {
    return absl::InvalidArgumentError(
        absl::StrCat("script: not a headeye.v1.GazeScript in proto3 JSON: ",
                     std::string(parsed.message())));
  }
  if (overrides.mode.has_value()) {
    proto.set_mode(wire::ModeToProto(*overrides.mode));
  }
  if (overrides.blinks.has_value()) proto.set_blinks(*overrides.blinks);
  if (overrides.seed.has_value()) proto.set_seed(*overrides.seed);
  if (overrides.life) {
    v1::Life* life = proto.mutable_life();
    life->set_microsaccades(true);
    life->set_lids_follow_gaze(true);
    life->set_blink_eye_dip(true);
    life->set_corrective_saccades(true);
    life->set_variability(true);
  }
  absl::StatusOr<GazeScript> script = ScriptFor(proto, model);
  if (!script.ok()) return ScriptError(script.status());
  return ScriptClip(*script,
                    overrides.start_frame.value_or(proto.start_frame()));
}

absl::StatusOr<ClipInput> ReadScriptClip(const std::string& path,
                                         std::istream& in,
                                         const ScriptOverrides& overrides,
                                         const ModelChoice& model) {
  if (path.empty()) {
    return absl::InvalidArgumentError(
        "script: expected the script file (FILE.json, or - for standard "
        "input) after the command");
  }
  std::string json;
  if (path == "-") {
    json.assign(std::istreambuf_iterator<char>(in), {});
  } else {
    std::ifstream file(path, std::ios::binary);
    if (!file) {
      return absl::NotFoundError(absl::StrCat("script: cannot read ", path));
    }
    json.assign(std::istreambuf_iterator<char>(file), {});
  }
  return ParseScriptClip(json, overrides, model);
}

GazeScript ScriptForRequest(const GazeRequest& request, uint64_t seed,
                            bool blinks, bool life) {
  GazeScript script = SingleShift(request);
  script.blinks = blinks;
  script.seed = seed;
  if (life) {
    script.life = {.microsaccades = true,
                   .lids_follow_gaze = true,
                   .blink_eye_dip = true,
                   .corrective_saccades = true,
                   .variability = true};
  }
  return script;
}

absl::Status StreamClip(Client& client, const ClipInput& clip,
                        const client::FrameSink& sink) {
  absl::Status streamed =
      client.SynthesizeClip(clip.source, clip.start_frame, sink);
  if (streamed.ok() || InvalidField(streamed).empty()) return streamed;
  // A request's fields are the flags'; a script's are paths in its file.
  return std::holds_alternative<GazeRequest>(clip.source)
             ? WithFlag(streamed)
             : ScriptError(streamed);
}

absl::Status WriteClip(const FrameOutput& output, Client& client,
                       const ClipInput& clip, std::ostream& stdout_stream) {
  if (exporter::IsBinaryFormat(output.format) && output.out.empty()) {
    return absl::InvalidArgumentError(
        absl::StrCat("--out: required for the binary format ", output.format));
  }
  std::optional<AtomicFile> file;
  std::ostream* out = &stdout_stream;
  if (!output.out.empty()) {
    file.emplace(output.out);
    absl::StatusOr<std::ostream*> opened = file->Open();
    if (!opened.ok()) return OutError(opened.status());
    out = *opened;
  }
  absl::StatusOr<std::unique_ptr<exporter::FrameWriter>> writer =
      exporter::MakeFrameWriter(output.format, out);
  if (!writer.ok()) {
    return absl::InvalidArgumentError(
        absl::StrCat("--format: ", writer.status().message()));
  }
  if (absl::Status s = (*writer)->Begin(clip.info); !s.ok()) return s;
  if (absl::Status s = StreamClip(
          client, clip,
          [&writer](const Frame& frame) { return (*writer)->Write(frame); });
      !s.ok()) {
    return s;
  }
  if (absl::Status s = (*writer)->Finish(); !s.ok()) return s;
  if (!file.has_value()) return absl::OkStatus();
  absl::Status committed = file->Commit();
  return committed.ok() ? committed : OutError(committed);
}

}  // namespace headeye::cli
