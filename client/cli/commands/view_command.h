// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// `headeye view`: a local web server (civetweb, loopback by default) and one
// page that plays clips in a browser: a 3-D head with two eyes, irises and
// upper lids, the curves beside it, a script editor with the examples, and
// the mode and model chosen from the back end's. The page asks the tool for
// frames; the tool makes them through the CLI's clip path (clip.h), in
// process (--local) or from a headeye-server (--target). Every file the
// page loads (its HTML and JS, three.js from the pinned npm package, the
// example scripts) is served from the assets directory: nothing is fetched
// from the network.

#ifndef HEADEYE_CLIENT_CLI_COMMANDS_VIEW_COMMAND_H_
#define HEADEYE_CLIENT_CLI_COMMANDS_VIEW_COMMAND_H_

#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "client/cli/cli.h"
#include "client/cli/clip.h"
#include "headeye/model/frame.h"

namespace headeye::cli {

struct ViewOptions {
  // --listen: host:port for civetweb ("127.0.0.1:8080"; port 0 picks a
  // free one, which the startup line reports).
  std::string listen = "127.0.0.1:8080";
  // --assets: the page's files (index.html, viewer.js, three.module.js,
  // three.core.js, examples/*.json); "" = DefaultViewAssetsDir().
  std::string assets;
  // The back end flags (--local, --model, --target, TLS, deadlines), from
  // which each request's client is made.
  CliOptions cli;
};

absl::StatusOr<ViewOptions> ViewOptionsFrom(const CliOptions& options);

// Where the installed page lives: the executable's directory, then the
// install layout's relative path to share/headeye/view (the build tree
// mirrors it beside the headeye binary). "" when /proc/self/exe cannot be
// read.
std::string DefaultViewAssetsDir();

// The frames' wire format of POST /api/script, column-major so that a
// 10-minute clip at 60 fps loads in one typed-array view per channel:
//   "HEF1", uint32 LE header length H, H bytes of JSON header padded with
//   spaces to a multiple of 8, then for each header field F, count float64
//   LE values (frame order). The header is
//   {"count": N, "fps": F, "first_frame": K, "fields": [names...],
//    "eye_phases": [...], "head_phases": [...]}
// with HeadEyeFrame's field names; phases are indices into the name lists
// (the model's enum order), integers exactly representable as doubles.
std::string EncodeFrames(const std::vector<Frame>& frames,
                         const ClipInput& clip);

// Serves the page until SIGINT or SIGTERM. Writes "headeye view: serving
// http://HOST:PORT/" on env.err once listening.
absl::Status RunView(const ViewOptions& options, const CommandEnv& env);

int ViewCommand(const CliOptions& options, const CommandEnv& env);

}  // namespace headeye::cli

#endif  // HEADEYE_CLIENT_CLI_COMMANDS_VIEW_COMMAND_H_
