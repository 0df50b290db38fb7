// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// `headeye behave FILE.json|-`: a behaviour request (proto3 JSON of
// headeye.v1.BehaviourRequest, read strictly) expanded into its gaze
// script by the behaviour library, the same expansion the server's
// ExpandBehaviour makes, then: its frames through the shared clip path
// (in-process with --local, or by a headeye-server as SynthesizeScript,
// which gives SynthesizeBehaviour's frames) in any frame format; with
// --expand the script itself as proto3 JSON; with --plot an SVG or PNG of
// the curves with the conversation's turns marked and the time the gaze
// is on the partner's face shaded.

#ifndef HEADEYE_CLIENT_CLI_COMMANDS_BEHAVE_COMMAND_H_
#define HEADEYE_CLIENT_CLI_COMMANDS_BEHAVE_COMMAND_H_

#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "client/cli/cli.h"
#include "client/cli/clip.h"

namespace headeye::cli {

struct BehaveOptions {
  std::string path;           // The request file, "-" for standard input.
  ScriptOverrides overrides;  // --mode, --blinks, --seed, --start-frame.
  ModelChoice model;          // What the script is validated against.
  FrameOutput output;         // --format, --out.
  bool expand = false;        // --expand: write the script, not frames.
  bool plot = false;          // --plot: draw to --out (.svg or .png).
};

absl::StatusOr<BehaveOptions> BehaveOptionsFrom(const CliOptions& options,
                                                const ModelChoice& model);

// Reads, validates and expands the request (INVALID_ARGUMENT "behave:
// LINE:COLUMN: PATH: ..." for text that is not strict JSON, "behave: PATH
// must ..." for a value out of range, with the field path as payload;
// NOT_FOUND "behave: cannot read PATH"), then writes what was asked.
absl::Status RunBehave(const BehaveOptions& options, Client& client,
                       const CommandEnv& env);

}  // namespace headeye::cli

#endif  // HEADEYE_CLIENT_CLI_COMMANDS_BEHAVE_COMMAND_H_
