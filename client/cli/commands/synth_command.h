// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// `headeye synth`: one gaze shift's frames in any frame format; with
// --blinks the one-target script with blinks.

#ifndef HEADEYE_CLIENT_CLI_COMMANDS_SYNTH_COMMAND_H_
#define HEADEYE_CLIENT_CLI_COMMANDS_SYNTH_COMMAND_H_

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "client/cli/cli.h"
#include "client/cli/clip.h"

namespace headeye::cli {

struct SynthOptions {
  // The shift of --angle, --display-time, --fps, --mode from
  // --start-frame; with --blinks or --life (and --seed) ScriptForRequest's
  // script.
  ClipInput clip;
  FrameOutput output;  // --format, --out.
};

// INVALID_ARGUMENT leading with the flag at fault (BuildRequest).
absl::StatusOr<SynthOptions> SynthOptionsFrom(const CliOptions& options,
                                              const ModelChoice& model);

absl::Status RunSynth(const SynthOptions& options, Client& client,
                      const CommandEnv& env);

}  // namespace headeye::cli

#endif  // HEADEYE_CLIENT_CLI_COMMANDS_SYNTH_COMMAND_H_
