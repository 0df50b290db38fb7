// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// `headeye play FILE.json|- --vmc HOST:PORT`: a gaze script played in real
// time as VMC protocol bundles over UDP (vmc.h), one a frame, frame i sent
// i / (fps * --speed) seconds after the first; the frames come through the
// CLI's clip path, in process (--local) or from a headeye-server.

#ifndef HEADEYE_CLIENT_CLI_COMMANDS_PLAY_COMMAND_H_
#define HEADEYE_CLIENT_CLI_COMMANDS_PLAY_COMMAND_H_

#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "client/cli/cli.h"
#include "client/cli/clip.h"

namespace headeye::cli {

struct PlayOptions {
  std::string path;           // The script file, "-" for standard input.
  ScriptOverrides overrides;  // --mode, --blinks, --seed, --start-frame.
  ModelChoice model;
  // --vmc: where the bundles go, HOST:PORT (a name or an IPv4/IPv6
  // address; "[::1]:39539"); the VMC marionettes' usual port by default.
  std::string vmc = "127.0.0.1:39539";
  // --speed: playback rate, finite, in (0, 100]; 2 plays twice as fast.
  double speed = 1.0;
};

absl::StatusOr<PlayOptions> PlayOptionsFrom(const CliOptions& options,
                                            const ModelChoice& model);

// Reads and validates the script, then sends its frames as they fall due.
absl::Status RunPlay(const PlayOptions& options, Client& client,
                     const CommandEnv& env);

}  // namespace headeye::cli

#endif  // HEADEYE_CLIENT_CLI_COMMANDS_PLAY_COMMAND_H_
