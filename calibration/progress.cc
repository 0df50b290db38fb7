// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// Stage names (progress.h).

#include "headeye/calibration/progress.h"

namespace headeye::calibration {

std::string_view StageName(Stage stage) {
  switch (stage) {
    case Stage::kReading:
      return "reading";
    case Stage::kAnalysing:
      return "analysing";
    case Stage::kSimulating:
      return "simulating";
    case Stage::kWriting:
      return "writing";
    case Stage::kBootstrapping:
      return "bootstrapping";
  }
  return "unknown";
}

}  // namespace headeye::calibration
