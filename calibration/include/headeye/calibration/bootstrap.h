// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// The parametric bootstrap of a calibration: how far to trust each table
// entry. Recordings are simulated from the fitted model itself with the
// recordings' own protocol (subjects, sets, angles, display times), sample
// rates and the noise estimated from them, and calibrated again with the
// same options; the differences from the fitted model, over the replicates,
// are each entry's bias (their mean) and spread (their standard deviation).
// A bias the method shows on its own model is a bias it has on the
// recordings too, so far as the recordings follow the model.

#ifndef HEADEYE_CALIBRATION_BOOTSTRAP_H_
#define HEADEYE_CALIBRATION_BOOTSTRAP_H_

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "headeye/calibration/options.h"
#include "headeye/calibration/progress.h"
#include "headeye/calibration/recordings.h"
#include "headeye/calibration/simulate.h"
#include "headeye/model/tables.h"

namespace headeye::calibration {

struct CalibrationResult;

// One row's figures, per parameter in table units (frames, degrees): of the
// differences recalibrated - fitted at each |X| the row was measured at,
// `bias` is the mean over the replicates at the |X| where its magnitude is
// largest (signed), `spread` the largest standard deviation over the |X|.
struct RowBootstrap {
  double display_time_s = 0.0;
  ParameterSet<double> bias{};
  ParameterSet<double> spread{};
};

struct BootstrapSummary {
  int replicates = 0;  // Asked for (CalibrationOptions::bootstrap_replicates).
  // Replicates whose calibration gave a row at every display time of the
  // fitted model; only they count. The others are in `failures`, why.
  int completed = 0;
  uint64_t seed = 0;
  std::vector<std::string> failures;
  // What each replicate simulated (its seed aside): the recordings'
  // protocol, rates and estimated noise (EstimateSimulation).
  SimulationOptions simulation;
  std::vector<RowBootstrap> rows;  // The fitted model's rows, in order.
  // a^E_2, b^E_2, a^E_3, b^E_3, a^H_2, b^H_2: mean and standard deviation
  // of recalibrated - fitted.
  std::array<double, 6> shape_bias{};
  std::array<double, 6> shape_spread{};
};

// The simulation that stands in for `recordings`: subjects (distinct
// subject ids), sets (most distinct sets of one subject), the distinct
// target angles and the display times of the fitted rows; the median
// measured eye and head rates; the median lead-in before t = 0 and tail
// after the clip's end (model-spec D6, from the fitted parameters); the eye
// noise in pixels and the marker noise in metres from the spread of the
// samples before t = 0, where the model has no motion (the head's yaw noise
// through the simulator's marker layout); the blinks (the share of trials
// with an invalid eye sample, the shortest and longest run not cut by the
// recording's start or end); and the
// parameter variation, the median over the eight parameters of the used
// trials' RMS relative deviation from their row's line, in [0, 1].
SimulationOptions EstimateSimulation(const Recordings& recordings,
                                     const CalibrationResult& result);

// Runs options.bootstrap_replicates replicates: replicate r simulates
// EstimateSimulation(recordings, fitted) from fitted.tables with seed
// SplitMix64(options.bootstrap_seed + r) and calibrates it with `options`
// (no bootstrap inside). Reports Stage::kBootstrapping progress in
// replicates. When no replicate completes, `completed` is 0 and `rows`
// empty (the failures say why); an error only when the simulation itself
// cannot run (an invalid model).
absl::StatusOr<BootstrapSummary> Bootstrap(const Recordings& recordings,
                                           const CalibrationResult& fitted,
                                           const CalibrationOptions& options,
                                           const ProgressFn& progress = {});

}  // namespace headeye::calibration

#endif  // HEADEYE_CALIBRATION_BOOTSTRAP_H_
