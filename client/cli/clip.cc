// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0

#include "client/cli/clip.h"

#include <fstream>
#include <iterator>
#include <optional>
#include <utility>

#include "absl/strings/numbers.h"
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

absl::StatusOr<std::string> ReadCommandInput(const std::string& command,
                                             const std::string& what,
                                             const std::string& path,
                                             std::istream& in) {
  if (path.empty()) {
    return absl::InvalidArgumentError(absl::StrCat(
        command, ": expected the ", what,
        " (FILE.json, or - for standard input) after the command"));
  }
  std::string text;
  if (path == "-") {
    text.assign(std::istreambuf_iterator<char>(in), {});
  } else {
    std::ifstream file(path, std::ios::binary);
    if (!file) {
      return absl::NotFoundError(absl::StrCat(command, ": cannot read ", path));
    }
    text.assign(std::istreambuf_iterator<char>(file), {});
  }
  return text;
}

absl::StatusOr<ClipInput> ReadScriptClip(const std::string& path,
                                         std::istream& in,
                                         const ScriptOverrides& overrides,
                                         const ModelChoice& model) {
  absl::StatusOr<std::string> json =
      ReadCommandInput("script", "script file", path, in);
  if (!json.ok()) return json.status();
  return ParseScriptClip(*json, overrides, model);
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

absl::StatusOr<FrameOutput> FrameOutputFrom(const CliOptions& options) {
  FrameOutput output;
  output.format = options.format;
  output.out = options.out;
  output.all_channels = options.all_channels;
  const bool arkit = options.format == "arkit-csv";
  const struct {
    const char* flag;
    const std::optional<std::string>* text;
    double* value;
  } ranges[] = {
      {"--arkit-out-deg", &options.arkit_out_deg, &output.writer.arkit.out_deg},
      {"--arkit-in-deg", &options.arkit_in_deg, &output.writer.arkit.in_deg},
      {"--arkit-up-deg", &options.arkit_up_deg, &output.writer.arkit.up_deg},
      {"--arkit-down-deg", &options.arkit_down_deg,
       &output.writer.arkit.down_deg},
  };
  for (const auto& range : ranges) {
    if (!range.text->has_value()) continue;
    if (!arkit) {
      return absl::InvalidArgumentError(absl::StrCat(
          range.flag, ": only with --format arkit-csv; got --format ",
          options.format));
    }
    if (!absl::SimpleAtod(**range.text, range.value)) {
      return absl::InvalidArgumentError(absl::StrCat(
          range.flag, ": must be a finite number of degrees in (0, ",
          exporter::kMaxArkitRangeDeg, "]; got '", **range.text, "'"));
    }
  }
  if (absl::Status s = exporter::ValidateArkitRanges(output.writer.arkit);
      !s.ok()) {
    return s;
  }
  const bool rigged = exporter::TakesRig(options.format);
  if (!options.rig.empty() || options.neck_share.has_value()) {
    const char* flag = options.rig.empty() ? "--neck-share" : "--rig";
    if (!rigged) {
      return absl::InvalidArgumentError(
          absl::StrCat(flag,
                       ": only with --format gltf, glb, bvh or vrma; "
                       "got --format ",
                       options.format));
    }
  }
  if (!options.rig.empty()) {
    absl::StatusOr<exporter::NamedRig> rig = exporter::LoadRig(options.rig);
    if (!rig.ok()) return rig.status();
    if (options.format == "bvh") {
      if (absl::Status s = exporter::CheckBvhNames(*rig); !s.ok()) {
        return absl::InvalidArgumentError(
            absl::StrCat("--rig: ", options.rig, ": ", s.message()));
      }
    }
    output.writer.rig = *std::move(rig);
  }
  if (options.neck_share.has_value()) {
    double share = 0.0;
    if (!absl::SimpleAtod(*options.neck_share, &share) ||
        !(share >= 0.0 && share <= 1.0)) {
      return absl::InvalidArgumentError(
          absl::StrCat("--neck-share: must be a number in [0, 1]; got '",
                       *options.neck_share, "'"));
    }
    if (!output.writer.rig.has_value()) {
      absl::StatusOr<exporter::NamedRig> rig =
          exporter::BuiltInRig(options.format == "vrma" ? "vrm" : "headeye");
      if (!rig.ok()) return rig.status();
      output.writer.rig = *std::move(rig);
    }
    if (share > 0.0 &&
        !output.writer.rig->joint(exporter::RigJointId::kNeck).present) {
      return absl::InvalidArgumentError(absl::StrCat(
          "--neck-share: the rig '", output.writer.rig->name,
          "' has no neck to take a share; use --rig vrm, mixamo, metahuman "
          "or a rig file with joints.neck"));
    }
    output.writer.rig->neck_share = share;
  }
  return output;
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
      exporter::MakeFrameWriter(output.format, out, output.writer);
  if (!writer.ok()) {
    return absl::InvalidArgumentError(
        absl::StrCat("--format: ", writer.status().message()));
  }
  exporter::ClipInfo info = clip.info;
  if (output.all_channels) info.channels = ChannelSet::All();
  if (absl::Status s = (*writer)->Begin(info); !s.ok()) return s;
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
