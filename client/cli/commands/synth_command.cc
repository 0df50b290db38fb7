// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0

#include "client/cli/commands/synth_command.h"

#include <cmath>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_replace.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"
#include "headeye/model/request.h"
#include "headeye/model/script.h"

namespace headeye::cli {

namespace {

constexpr char kTargetPositionFlag[] = "--target-position";

absl::Status TargetPositionError(const std::string& message) {
  return absl::InvalidArgumentError(
      absl::StrCat(kTargetPositionFlag, ": ", message));
}

// "X,Y,Z": three finite numbers, metres.
absl::StatusOr<Vec3> ParseTargetPosition(const std::string& text) {
  const std::vector<std::string> parts = absl::StrSplit(text, ',');
  double v[3];
  bool ok = parts.size() == 3;
  for (size_t i = 0; ok && i < 3; ++i) {
    ok = absl::SimpleAtod(absl::StripAsciiWhitespace(parts[i]), &v[i]) &&
         std::isfinite(v[i]);
  }
  if (!ok) {
    return TargetPositionError(absl::StrCat(
        "must be three finite numbers X,Y,Z, metres in the body frame (+X "
        "the character's left, +Y up, +Z forward); got '",
        text, "'"));
  }
  return Vec3{v[0], v[1], v[2]};
}

// The one-target script of `request` looking at --target-position. Its
// point is checked here (ValidateGazeScript: the range does not depend on
// the model's tables) so that the error names the flag.
absl::StatusOr<GazeScript> PointScript(const GazeRequest& request,
                                       const CliOptions& options) {
  absl::StatusOr<Vec3> point = ParseTargetPosition(*options.target_position);
  if (!point.ok()) return point.status();
  GazeScript script =
      ScriptForRequest(request, options.seed.value_or(0),
                       options.blinks.value_or(false), options.life);
  script.targets[0].yaw_deg = 0.0;
  script.targets[0].position = *point;
  if (absl::Status s = ValidateGazeScript(script); !s.ok()) {
    const auto field = s.GetPayload(kFieldPayloadUrl);
    const std::string path = field ? std::string(*field) : "";
    if (absl::StartsWith(path, "targets[0].position")) {
      return TargetPositionError(
          absl::StrReplaceAll(s.message(), {{path, "the point"}}));
    }
    return WithFlag(s);
  }
  return script;
}

}  // namespace

absl::StatusOr<SynthOptions> SynthOptionsFrom(const CliOptions& options,
                                              const ModelChoice&) {
  RequestFlags flags = options.request;
  if (options.target_position.has_value()) {
    if (flags.angle_deg.has_value()) {
      return TargetPositionError(
          "give the target as --angle or as --target-position, not both");
    }
    flags.angle_deg = 0.0;  // The request carries the other flags.
  }
  // A single shift's fields do not depend on the model's tables.
  absl::StatusOr<GazeRequest> request = BuildRequest(flags);
  if (!request.ok()) return request.status();
  SynthOptions synth;
  // Blinks, life and points exist only for scripts: the shift becomes the
  // one-target script, which from rest is the same shift.
  const bool blinks = options.blinks.value_or(false);
  if (options.target_position.has_value()) {
    absl::StatusOr<GazeScript> script = PointScript(*request, options);
    if (!script.ok()) return script.status();
    synth.clip = ScriptClip(*script, options.request.start_frame);
  } else {
    synth.clip =
        blinks || options.life
            ? ScriptClip(ScriptForRequest(*request, options.seed.value_or(0),
                                          blinks, options.life),
                         options.request.start_frame)
            : ShiftClip(*request, options.request.start_frame);
  }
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
