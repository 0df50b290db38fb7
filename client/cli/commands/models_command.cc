// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0

#include "client/cli/commands/models_command.h"

#include <vector>

namespace headeye::cli {

absl::StatusOr<ModelsOptions> ModelsOptionsFrom(const CliOptions& options) {
  if (options.local) {
    return absl::InvalidArgumentError(
        "--local: models asks a server which models it serves; pass "
        "--target instead");
  }
  return ModelsOptions{options.remote};
}

int RunModels(const ModelsOptions& options, const CommandEnv& env) {
  absl::StatusOr<std::vector<client::ModelInfo>> models =
      client::ListModels(options.remote);
  if (!models.ok()) {
    return ReportError(
        WithTlsHint(WithFlag(models.status()), !options.remote.tls_ca.empty()),
        *env.err);
  }
  for (const client::ModelInfo& model : *models) {
    *env.out << model.name << "\t"
             << (model.content_sha256.empty() ? "built-in"
                                              : model.content_sha256)
             << "\t" << model.description << "\n";
  }
  env.out->flush();
  return kExitOk;
}

int ModelsCommand(const CliOptions& options, const CommandEnv& env) {
  absl::StatusOr<ModelsOptions> models = ModelsOptionsFrom(options);
  if (!models.ok()) return ReportError(models.status(), *env.err);
  return RunModels(*models, env);
}

}  // namespace headeye::cli
