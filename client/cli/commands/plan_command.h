// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// `headeye plan`: one gaze shift's plan (timeline, parameters, frame
// count) as the proto3 JSON of headeye.v1.GazePlan.

#ifndef HEADEYE_CLIENT_CLI_COMMANDS_PLAN_COMMAND_H_
#define HEADEYE_CLIENT_CLI_COMMANDS_PLAN_COMMAND_H_

#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "client/cli/cli.h"

namespace headeye::cli {

struct PlanOptions {
  GazeRequest request;  // --angle, --display-time, --fps, --mode.
  std::string model;    // GazePlan.model: ModelChoice::name.
};

absl::StatusOr<PlanOptions> PlanOptionsFrom(const CliOptions& options,
                                            const ModelChoice& model);

// PlanToJson of the client's plan on env.out.
absl::Status RunPlan(const PlanOptions& options, Client& client,
                     const CommandEnv& env);

}  // namespace headeye::cli

#endif  // HEADEYE_CLIENT_CLI_COMMANDS_PLAN_COMMAND_H_
