// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// `headeye live FILE.jsonl|-`: a live session (docs/live.md) driven from a
// file, one headeye.v1.LiveInput in proto3 JSON a line (read strictly,
// proto/strict_json.h; blank lines skipped), in-process (--local) or on a
// headeye-server. Frames go out as they become due: with --format jsonl one
// JSON object a frame, the character's "id" first, then the frame's fields
// (proto names); with --format csv (the default) one CSV table, the "id"
// column first, or with --out DIR one CSV file a character
// (DIR/<id>.csv; an id added again writes DIR/<id>.<n>.csv).

#ifndef HEADEYE_CLIENT_CLI_COMMANDS_LIVE_COMMAND_H_
#define HEADEYE_CLIENT_CLI_COMMANDS_LIVE_COMMAND_H_

#include "client/cli/cli.h"

namespace headeye::cli {

int LiveCommand(const CliOptions& options, const CommandEnv& env);

}  // namespace headeye::cli

#endif  // HEADEYE_CLIENT_CLI_COMMANDS_LIVE_COMMAND_H_
