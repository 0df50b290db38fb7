// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0

#include "client/cli/commands/health_command.h"

namespace headeye::cli {

absl::StatusOr<HealthOptions> HealthOptionsFrom(const CliOptions& options) {
  if (options.local) {
    return absl::InvalidArgumentError(
        "--local: health asks a server; pass --target instead");
  }
  return HealthOptions{options.remote};
}

int RunHealth(const HealthOptions& options, const CommandEnv& env) {
  if (!env.check_health) {
    return ReportError(
        absl::UnimplementedError("health: no remote back end in this build"),
        *env.err);
  }
  absl::StatusOr<std::string> status = env.check_health(options.remote);
  if (!status.ok()) {
    return ReportError(
        WithTlsHint(WithFlag(status.status()), !options.remote.tls_ca.empty()),
        *env.err);
  }
  *env.out << *status << "\n";
  env.out->flush();
  if (*status == "SERVING") return kExitOk;
  *env.err << "headeye: " << options.remote.target << " is " << *status << "\n";
  return kExitFailure;
}

int HealthCommand(const CliOptions& options, const CommandEnv& env) {
  absl::StatusOr<HealthOptions> health = HealthOptionsFrom(options);
  if (!health.ok()) return ReportError(health.status(), *env.err);
  return RunHealth(*health, env);
}

}  // namespace headeye::cli
