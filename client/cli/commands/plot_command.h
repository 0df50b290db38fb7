// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// `headeye plot`: a clip's head, eye and gaze against time as SVG or PNG:
// one gaze shift (or the three modes side by side, --compare-modes) or a
// gaze script (--script FILE) with its targets and eyelids. Both come
// through the same clip pipeline as synth and script.

#ifndef HEADEYE_CLIENT_CLI_COMMANDS_PLOT_COMMAND_H_
#define HEADEYE_CLIENT_CLI_COMMANDS_PLOT_COMMAND_H_

#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "client/cli/cli.h"
#include "client/cli/clip.h"

namespace headeye::cli {

struct PlotCommandOptions {
  // The shift's flags (one clip, or one per mode with --compare-modes);
  // empty when script_path is given.
  std::vector<GazeRequest> requests;
  bool compare_modes = false;
  uint32_t start_frame = 0;
  // --script FILE ("-" = standard input), its overrides and model.
  std::string script_path;
  ScriptOverrides overrides;
  ModelChoice model;
  std::string out;  // FILE.svg or FILE.png; required.
  bool velocity = false;
};

absl::StatusOr<PlotCommandOptions> PlotOptionsFrom(const CliOptions& options,
                                                   const ModelChoice& model);

// Fetches the clips' frames (and a shift's plan) through `client` and
// draws them to options.out, written atomically.
absl::Status RunPlot(const PlotCommandOptions& options, Client& client,
                     const CommandEnv& env);

}  // namespace headeye::cli

#endif  // HEADEYE_CLIENT_CLI_COMMANDS_PLOT_COMMAND_H_
