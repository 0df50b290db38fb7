// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0

#include "client/cli/commands/plan_command.h"

namespace headeye::cli {

absl::StatusOr<PlanOptions> PlanOptionsFrom(const CliOptions& options,
                                            const ModelChoice& model) {
  absl::StatusOr<GazeRequest> request = BuildRequest(options.request);
  if (!request.ok()) return request.status();
  return PlanOptions{*request, model.name};
}

absl::Status RunPlan(const PlanOptions& options, Client& client,
                     const CommandEnv& env) {
  absl::StatusOr<GazePlan> plan = client.Plan(options.request);
  if (!plan.ok()) return WithFlag(plan.status());
  *env.out << PlanToJson(*plan, options.model);
  env.out->flush();
  return absl::OkStatus();
}

}  // namespace headeye::cli
