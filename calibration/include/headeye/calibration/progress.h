// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// Progress reports from the long-running calibration and simulation calls,
// so a front end can draw a progress bar for large recording sets.

#ifndef HEADEYE_CALIBRATION_PROGRESS_H_
#define HEADEYE_CALIBRATION_PROGRESS_H_

#include <cstdint>
#include <functional>
#include <string_view>

namespace headeye::calibration {

enum class Stage {
  kReading,        // Reading and parsing the CSV files; units are bytes.
  kAnalysing,      // Segmenting and fitting trials; units are trials.
  kSimulating,     // Generating simulated trials; units are trials.
  kWriting,        // Writing CSV files; units are trials.
  kBootstrapping,  // The report's bootstrap; units are replicates.
};

// "reading", "analysing", "simulating", "writing", "bootstrapping".
std::string_view StageName(Stage stage);

struct Progress {
  Stage stage = Stage::kReading;
  uint64_t done = 0;   // Units finished so far in this stage, <= total.
  uint64_t total = 0;  // Units in this stage, > 0.
};

// Called on the calling thread, in order, each stage starting at done = 0 and
// ending with a call at done == total; at most about 200 calls per stage, so
// the callback may redraw a terminal line every time. May be empty.
using ProgressFn = std::function<void(const Progress&)>;

}  // namespace headeye::calibration

#endif  // HEADEYE_CALIBRATION_PROGRESS_H_
