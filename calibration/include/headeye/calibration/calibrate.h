// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// Calibration: recordings in, a model out (the paper's sections 3-4). Every
// trial is analysed (analysis.h); per display time found in the recordings
// the used trials' parameters are averaged per absolute target angle and a
// straight line is fitted to those means against |X| (Tables 1 and 2); the
// shape constants are averaged over all used trials (Table 3).
//
// This is the offline half of the project: the runtime model (headeye::model)
// never depends on it; it produces ModelTables and model files the runtime
// loads.

#ifndef HEADEYE_CALIBRATION_CALIBRATE_H_
#define HEADEYE_CALIBRATION_CALIBRATE_H_

#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "headeye/calibration/analysis.h"
#include "headeye/calibration/bootstrap.h"
#include "headeye/calibration/options.h"
#include "headeye/calibration/progress.h"
#include "headeye/calibration/recordings.h"
#include "headeye/model/tables.h"
#include "headeye/v1/model_file.pb.h"

namespace headeye::calibration {

// The used trials' mean parameters at one absolute target angle.
struct AngleMean {
  double abs_angle_deg = 0.0;     // |X|, degrees, (0, 90].
  int trials = 0;                 // Used trials averaged, >= 1.
  ParameterSet<double> mean{};    // Table units (frames, degrees).
  ParameterSet<double> stddev{};  // Sample standard deviation (0 for 1).
};

// One display time found in trials.csv.
struct DisplayTimeSummary {
  double display_time_s = 0.0;
  int trials_used = 0;
  int trials_left_out = 0;
  std::vector<AngleMean> angles;  // Increasing abs_angle_deg.
  // The row's lines: least squares over the per-angle means, one point per
  // angle (unweighted), as the paper fitted its figure 6. Valid when
  // has_row; a display time with fewer than 2 angles gives no row.
  bool has_row = false;
  std::string no_row_reason;
  DisplayTimeRow row;
};

struct CalibrationResult {
  // The model: the rows of every display time that has one, in increasing
  // display time, shape constants averaged over all used trials, table_fps
  // and oculomotor_range_deg from the options. Passes ValidateModelTables.
  ModelTables tables;
  std::vector<TrialAnalysis> trials;  // Every trial, in trials.csv order.
  std::vector<DisplayTimeSummary> display_times;  // Increasing time.
  int trials_used = 0;
  int trials_left_out = 0;
  CalibrationOptions options;  // As used.
  // The recordings' digest; empty sha256 for CalibrateRecordings.
  RecordingsDigest digest;
  // The parametric bootstrap, when options.bootstrap_replicates > 0
  // (bootstrap.h); replicates == 0 otherwise.
  BootstrapSummary bootstrap;
};

// Analyses `recordings` and builds the model. INVALID_ARGUMENT for bad
// options (naming the option); FAILED_PRECONDITION when no display time
// yields a row (e.g. every trial left out: the message counts the reasons).
// Trials that cannot be used do not make the call fail: they are in
// result.trials with their reasons. Reports Stage::kAnalysing progress,
// then, with options.bootstrap_replicates > 0, runs Bootstrap into
// result.bootstrap (Stage::kBootstrapping), which takes about that many
// times as long again.
absl::StatusOr<CalibrationResult> CalibrateRecordings(
    const Recordings& recordings, const CalibrationOptions& options,
    const ProgressFn& progress = {});

// ReadRecordings(recordings_dir) then CalibrateRecordings, with the files'
// digest in result.digest. Read errors name file, line and column.
absl::StatusOr<CalibrationResult> Calibrate(const std::string& recordings_dir,
                                            const CalibrationOptions& options,
                                            const ProgressFn& progress = {});

// result.tables as a model file, with `name`, `description` and the
// provenance: source "calibration", generator, the recordings' digests,
// the options and the trial counts (overall and per row). Save it with
// SaveModelFile (proto/model_file.h).
v1::ModelFile CalibratedModelFile(const CalibrationResult& result,
                                  const std::string& name,
                                  const std::string& description);

}  // namespace headeye::calibration

#endif  // HEADEYE_CALIBRATION_CALIBRATE_H_
