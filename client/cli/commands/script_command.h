// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// `headeye script FILE.json|-`: a gaze script (several targets from any
// pose, yaw and pitch, blinks) in the proto3 JSON mapping of
// headeye.v1.GazeScript, read strictly (proto/strict_json.h), synthesized
// in-process (--local) or by a headeye-server, written in any frame format.

#ifndef HEADEYE_CLIENT_CLI_COMMANDS_SCRIPT_COMMAND_H_
#define HEADEYE_CLIENT_CLI_COMMANDS_SCRIPT_COMMAND_H_

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "client/cli/cli.h"
#include "client/cli/clip.h"

namespace headeye::cli {

struct ScriptOptions {
  std::string path;           // The script file, "-" for standard input.
  ScriptOverrides overrides;  // --mode, --blinks, --seed, --start-frame.
  ModelChoice model;          // What the script is validated against.
  FrameOutput output;         // --format, --out.
};

absl::StatusOr<ScriptOptions> ScriptOptionsFrom(const CliOptions& options,
                                                const ModelChoice& model);

// Reads and validates the script (ReadScriptClip's errors), then writes
// its frames.
absl::Status RunScript(const ScriptOptions& options, Client& client,
                       const CommandEnv& env);

}  // namespace headeye::cli

#endif  // HEADEYE_CLIENT_CLI_COMMANDS_SCRIPT_COMMAND_H_
