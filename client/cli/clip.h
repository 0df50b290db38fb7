// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// The CLI's one clip pipeline: a single shift (synth's flags) and a gaze
// script (a JSON file) both become a ClipInput, validated against the
// resolved model, streamed through Client::SynthesizeClip and written by
// the exporter with the clip's channel set, or drawn by the plot library.
// `synth --blinks` is the one-target script with blinks.

#ifndef HEADEYE_CLIENT_CLI_CLIP_H_
#define HEADEYE_CLIENT_CLI_CLIP_H_

#include <cstdint>
#include <istream>
#include <optional>
#include <ostream>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "client/cli/cli.h"
#include "headeye/client/client.h"
#include "headeye/export/frame_writer.h"
#include "headeye/model/request.h"
#include "headeye/model/script.h"

namespace headeye::cli {

// One clip to make, validated.
struct ClipInput {
  client::ClipSource source;
  uint32_t start_frame = 0;  // < N (the client checks N).
  // What the writers are told: fps, first frame, the clip's channels,
  // mode, and a single shift's request.
  exporter::ClipInfo info;
};

// The clip of the single shift `request` from `start_frame`.
ClipInput ShiftClip(const GazeRequest& request, uint32_t start_frame);
// The clip of `script` from `start_frame`.
ClipInput ScriptClip(const GazeScript& script, uint32_t start_frame);

// How the command line changes a script: --mode, --blinks, --seed and
// --start-frame when given.
struct ScriptOverrides {
  std::optional<SynthesisMode> mode;
  std::optional<bool> blinks;
  std::optional<uint64_t> seed;
  std::optional<uint32_t> start_frame;
  bool life = false;  // --life: every life switch on.
};

// The overrides of `options` (INVALID_ARGUMENT for a bad --mode).
absl::StatusOr<ScriptOverrides> ScriptOverridesFrom(const CliOptions& options);

// The script file `path` ("-" = `in`) as a clip: its text through the
// strict JSON check (proto/strict_json.h) and protobuf, the overrides
// applied, validated against `model` (ModelChoice). Errors:
// INVALID_ARGUMENT "script: LINE:COLUMN: PATH: ..." for text that is not
// strict JSON, "script: not a headeye.v1.GazeScript ..." for protobuf's
// refusals, "script: PATH ..." for values out of range (the field path as
// payload); NOT_FOUND "script: cannot read PATH".
// The text of the file `path`, or all of `in` when path is "-".
// INVALID_ARGUMENT "<command>: expected the <what> ..." when path is empty,
// NOT_FOUND "<command>: cannot read <path>" when the file cannot be opened.
absl::StatusOr<std::string> ReadCommandInput(const std::string& command,
                                             const std::string& what,
                                             const std::string& path,
                                             std::istream& in);

absl::StatusOr<ClipInput> ReadScriptClip(const std::string& path,
                                         std::istream& in,
                                         const ScriptOverrides& overrides,
                                         const ModelChoice& model);

// The same from the script's JSON text.
absl::StatusOr<ClipInput> ParseScriptClip(const std::string& json,
                                          const ScriptOverrides& overrides,
                                          const ModelChoice& model);

// The one-target script of `request` (onset 0, from rest, pitch 0) with
// `blinks`, every life switch if `life`, and `seed`: what `synth --blinks`
// and `synth --life` synthesize.
GazeScript ScriptForRequest(const GazeRequest& request, uint64_t seed,
                            bool blinks = true, bool life = false);

// Frames [start_frame, N) of `clip` from `client` into `sink`; errors
// reworded for the user: a request's field leads with its flag
// ("--angle: ..."), a script's with "script: ".
absl::Status StreamClip(Client& client, const ClipInput& clip,
                        const client::FrameSink& sink);

// Where a clip's frames go.
struct FrameOutput {
  std::string format = "csv";      // exporter::FrameFormats().
  std::string out;                 // A file (written atomically); "" = stdout.
  exporter::WriterOptions writer;  // Rig, ARKit ranges.
  bool all_channels = false;       // Every Frame field (ChannelSet::All()).
};

// The FrameOutput of `options` (--format, --out, --rig, --neck-share,
// --arkit-*-deg, --all-channels). INVALID_ARGUMENT naming the flag for a
// value out of range, a rig file that does not parse (its field path), or
// a flag the format does not take; NOT_FOUND for a rig file not read.
absl::StatusOr<FrameOutput> FrameOutputFrom(const CliOptions& options);

// Streams `clip` into a writer for output.format, to output.out (renamed
// into place only when complete) or `stdout_stream`.
absl::Status WriteClip(const FrameOutput& output, Client& client,
                       const ClipInput& clip, std::ostream& stdout_stream);

}  // namespace headeye::cli

#endif  // HEADEYE_CLIENT_CLI_CLIP_H_
