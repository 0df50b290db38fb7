// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// The trajectory method (CalibrationMethod::kTrajectory): the model's own
// PAPER-mode curves fitted to every valid sample of each trial's eye and
// head trajectories by nonlinear least squares. Per trial the latencies,
// durations and angles (and a constant offset per signal, which absorbs
// where the recording puts zero) are free; the six shape constants are
// shared by all trials, as the model has one shape per moving part. The
// paper's segmentation only gives the starting point, so the fit does not
// inherit the segmentation's biases (a boundary on the first sample that
// has moved, a part cut where it slows down).

#ifndef HEADEYE_CALIBRATION_TRAJECTORY_H_
#define HEADEYE_CALIBRATION_TRAJECTORY_H_

#include <vector>

#include "absl/status/statusor.h"
#include "headeye/calibration/analysis.h"
#include "headeye/calibration/options.h"
#include "headeye/calibration/recordings.h"
#include "headeye/model/tables.h"

namespace headeye::calibration {

struct TrajectoryShapes {
  ShapeConstants eye_saccade;
  ShapeConstants eye_vor;
  ShapeConstants head_movement;
  // Root mean square of the fitted curves minus the samples over every
  // fitted sample of the used trials, degrees.
  double eye_rms_deg = 0.0;
  double head_rms_deg = 0.0;
};

// `trials[i]` is AnalyzeTrial of `recordings.trials[i]` with
// boundary_before_run set (the starting point). For every used trial, its
// boundaries (now continuous times, seconds), its eight parameters and its
// three ShapeFit entries are replaced by the fit's: the parameters from the
// joint fit with the shared shapes; the per-trial shape constants from a
// refit of that trial alone with its timing and angles held (for the
// report; the tables use the shared ones), with ShapeFit::samples the valid
// samples inside the part and rms_error in the part's normalised units.
// Samples with valid = 0 (blinks) are not fitted. Returns the shared
// shapes; FAILED_PRECONDITION when there is no used trial or the solver
// fails. `options` must be valid.
absl::StatusOr<TrajectoryShapes> FitTrajectories(
    const Recordings& recordings, const CalibrationOptions& options,
    std::vector<TrialAnalysis>* trials);

}  // namespace headeye::calibration

#endif  // HEADEYE_CALIBRATION_TRAJECTORY_H_
