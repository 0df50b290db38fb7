// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0

#include "client/cli/commands/script_command.h"

#include <utility>

namespace headeye::cli {

absl::StatusOr<ScriptOptions> ScriptOptionsFrom(const CliOptions& options,
                                                const ModelChoice& model) {
  absl::StatusOr<ScriptOverrides> overrides = ScriptOverridesFrom(options);
  if (!overrides.ok()) return overrides.status();
  ScriptOptions script;
  script.path = options.script_path;
  script.overrides = *overrides;
  script.model = model;
  absl::StatusOr<FrameOutput> output = FrameOutputFrom(options);
  if (!output.ok()) return output.status();
  script.output = *std::move(output);
  return script;
}

absl::Status RunScript(const ScriptOptions& options, Client& client,
                       const CommandEnv& env) {
  absl::StatusOr<ClipInput> clip =
      ReadScriptClip(options.path, *env.in, options.overrides, options.model);
  if (!clip.ok()) return clip.status();
  return WriteClip(options.output, client, *clip, *env.out);
}

}  // namespace headeye::cli
