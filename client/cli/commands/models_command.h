// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// `headeye models`: one line per model the server serves, "NAME<TAB>
// SHA256<TAB>DESCRIPTION" ("built-in" in place of the SHA-256 of the
// built-in model, which comes from no file).

#ifndef HEADEYE_CLIENT_CLI_COMMANDS_MODELS_COMMAND_H_
#define HEADEYE_CLIENT_CLI_COMMANDS_MODELS_COMMAND_H_

#include "absl/status/statusor.h"
#include "client/cli/cli.h"

namespace headeye::cli {

struct ModelsOptions {
  RemoteOptions remote;  // --target, --deadline, retries, --tls-*.
};

// INVALID_ARGUMENT for --local (models asks a server).
absl::StatusOr<ModelsOptions> ModelsOptionsFrom(const CliOptions& options);

int RunModels(const ModelsOptions& options, const CommandEnv& env);

// The table's entry: ModelsOptionsFrom, then RunModels.
int ModelsCommand(const CliOptions& options, const CommandEnv& env);

}  // namespace headeye::cli

#endif  // HEADEYE_CLIENT_CLI_COMMANDS_MODELS_COMMAND_H_
