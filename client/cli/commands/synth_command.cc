// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0

#include "client/cli/commands/synth_command.h"

#include <utility>

namespace headeye::cli {

absl::StatusOr<SynthOptions> SynthOptionsFrom(const CliOptions& options,
                                              const ModelChoice&) {
  // A single shift's fields do not depend on the model's tables.
  absl::StatusOr<GazeRequest> request = BuildRequest(options.request);
  if (!request.ok()) return request.status();
  SynthOptions synth;
  synth.clip =
      options.blinks.value_or(false)
          ? ScriptClip(ScriptForRequest(*request, options.seed.value_or(0)),
                       options.request.start_frame)
          : ShiftClip(*request, options.request.start_frame);
  absl::StatusOr<FrameOutput> output = FrameOutputFrom(options);
  if (!output.ok()) return output.status();
  synth.output = *std::move(output);
  return synth;
}

absl::Status RunSynth(const SynthOptions& options, Client& client,
                      const CommandEnv& env) {
  return WriteClip(options.output, client, options.clip, *env.out);
}

}  // namespace headeye::cli
