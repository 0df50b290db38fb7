// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0

#include "headeye/model/request.h"

#include <string_view>
#include <utility>

#include "absl/strings/cord.h"
#include "headeye/model/limits.h"

namespace headeye {
namespace {

// The rows ValidateGazeRequest checks; a missing name does not compile.
constexpr const FieldLimit& RequestLimit(std::string_view name) {
  return *FindLimit(kGazeRequestLimits, name);
}
constexpr const FieldLimit& kAngleLimit = RequestLimit(kAngleField);
constexpr const FieldLimit& kDisplayTimeLimit = RequestLimit(kDisplayTimeField);
constexpr const FieldLimit& kFpsLimit = RequestLimit(kFpsField);
constexpr const FieldLimit& kModeLimit = RequestLimit(kModeField);

bool IsKnownMode(SynthesisMode mode) {
  // Deliberately without a default: a new mode fails to compile here until
  // validation says what it does.
  switch (mode) {
    case SynthesisMode::kGazeLocked:
    case SynthesisMode::kPaper:
    case SynthesisMode::kNatural:
      return true;
  }
  return false;
}

}  // namespace

absl::Status ValidateSynthesisMode(SynthesisMode mode) {
  if (IsKnownMode(mode)) return absl::OkStatus();
  return EnumFieldError(kModeLimit, kModeField, static_cast<int>(mode));
}

std::string_view SynthesisModeName(SynthesisMode mode) {
  switch (mode) {
    case SynthesisMode::kGazeLocked:
      return "GAZE_LOCKED";
    case SynthesisMode::kPaper:
      return "PAPER";
    case SynthesisMode::kNatural:
      return "NATURAL";
  }
  return "UNKNOWN";
}

absl::Status ValidateGazeRequest(const GazeRequest& request) {
  for (const auto& [limit, value] :
       {std::pair{&kAngleLimit, request.angle_deg},
        std::pair{&kDisplayTimeLimit, request.display_time_s},
        std::pair{&kFpsLimit, request.fps}}) {
    if (absl::Status s = CheckField(*limit, limit->wire_name, value); !s.ok()) {
      return s;
    }
  }
  return ValidateSynthesisMode(request.mode);
}

std::string InvalidField(const absl::Status& status) {
  absl::optional<absl::Cord> field = status.GetPayload(kFieldPayloadUrl);
  return field.has_value() ? std::string(*field) : std::string();
}

}  // namespace headeye
