// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// `headeye health`: the server's grpc.health.v1 status, exit 0 only for
// SERVING (what a probe or a start-up script waits for).

#ifndef HEADEYE_CLIENT_CLI_COMMANDS_HEALTH_COMMAND_H_
#define HEADEYE_CLIENT_CLI_COMMANDS_HEALTH_COMMAND_H_

#include "absl/status/statusor.h"
#include "client/cli/cli.h"

namespace headeye::cli {

struct HealthOptions {
  RemoteOptions remote;  // --target, --deadline, --tls-*.
};

// INVALID_ARGUMENT for --local (health asks a server).
absl::StatusOr<HealthOptions> HealthOptionsFrom(const CliOptions& options);

// The status on env.out; kExitFailure with a line naming the target for
// any status but SERVING.
int RunHealth(const HealthOptions& options, const CommandEnv& env);

// The table's entry: HealthOptionsFrom, then RunHealth.
int HealthCommand(const CliOptions& options, const CommandEnv& env);

}  // namespace headeye::cli

#endif  // HEADEYE_CLIENT_CLI_COMMANDS_HEALTH_COMMAND_H_
