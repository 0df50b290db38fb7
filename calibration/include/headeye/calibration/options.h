// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// The calibration's options: equation (1)'s camera, the segmentation rules
// of docs/model-spec.md section 7 with every threshold at the paper's value
// by default, and the units of the tables produced.

#ifndef HEADEYE_CALIBRATION_OPTIONS_H_
#define HEADEYE_CALIBRATION_OPTIONS_H_

#include <cstdint>
#include <string_view>

#include "absl/status/status.h"
#include "absl/status/statusor.h"

namespace headeye::calibration {

// How a trial's parameters are measured.
enum class CalibrationMethod {
  // The default: the paper's segmentation (with boundary_before_run) only
  // starts a least-squares fit of the model's own curves to every valid
  // sample of the trial's eye and head trajectories: per trial the
  // latencies, durations and angles, and shared by all trials the six shape
  // constants. Unbiased for recordings that follow the model's shapes
  // (docs/calibration.md measures it).
  kTrajectory,
  // The paper's section 4 literally: each parameter read off the boundary
  // samples the segmentation rules find, each part's shape fitted on its
  // own, shapes averaged over the trials.
  kPaper,
};

// "trajectory" or "paper".
std::string_view MethodName(CalibrationMethod method);
// The method named `name` ("trajectory" or "paper"); INVALID_ARGUMENT
// naming the allowed values otherwise.
absl::StatusOr<CalibrationMethod> ParseMethod(std::string_view name);

// The bootstrap replicates `headeye calibrate` runs by default: enough for
// a first spread, about ten calibrations' time.
inline constexpr int kReportBootstrapReplicates = 10;

// Run lengths count the recording's own samples (the eye tracker's for the
// eye rules, the motion capture's for the head rules); a sample's change is
// its angle minus the previous sample's, degrees.
struct CalibrationOptions {
  CalibrationMethod method = CalibrationMethod::kTrajectory;

  // Equation (1): theta = atan(p * tan(phi / 2) / (w / 2)).
  double image_width_px = 640.0;     // w, pixels, finite, > 0.
  double angle_of_view_deg = 121.0;  // phi, degrees, in (0, 180).

  // t_E2: the first sample of a run of >= saccade_min_run_samples samples
  // whose |change| >= saccade_min_change_deg.
  double saccade_min_change_deg = 0.3;  // Degrees, finite, >= 0.
  int saccade_min_run_samples = 3;      // Samples, >= 1.
  // t_E3: the first sample of a run of >= vor_min_run_samples samples that
  // move against the saccade (change of the opposite sign, strictly).
  int vor_min_run_samples = 5;  // Samples, >= 1.
  // t_E4: the first sample of a run of >= fixation_min_run_samples samples
  // whose |change| <= fixation_max_change_deg.
  double fixation_max_change_deg = 0.1;  // Degrees, finite, >= 0.
  int fixation_min_run_samples = 2;      // Samples, >= 1.
  // t_H2: the first sample of a run of >= head_min_run_samples samples
  // whose |change| >= head_min_change_deg.
  double head_min_change_deg = 0.1;  // Degrees, finite, >= 0.
  int head_min_run_samples = 27;     // Samples, >= 1.
  // t_H3: the first sample of a run of >= head_reverse_min_run_samples
  // samples that move against the head movement. The paper's rule is one
  // sample; a longer run makes the rule robust to marker noise.
  int head_reverse_min_run_samples = 1;  // Samples, >= 1.

  // Which sample a boundary is. false, the paper's rule: the first sample
  // of the run that defines it (t_E2 is the first sample that has moved).
  // true: the sample before that run, i.e. the last sample of the part
  // before (t_E2 is the last still sample, t_E3 and t_H3 the turning
  // points). The paper's rule loses whatever a part moves before its first
  // sample that shows the move, which for a curve that starts with a jump,
  // like the paper's own saccade shape (b^E_2 = 0.07), is a third of the
  // saccade; docs/calibration.md measures both on the paper's model.
  bool boundary_before_run = false;

  // The paper's method reads the boundaries as above; the trajectory method
  // always starts from the sample-before-run boundaries and ignores this.
  //
  // Equation (4)'s fit (paper) or the trajectory fit: Ceres'
  // Levenberg-Marquardt iteration limit per problem.
  int fit_max_iterations = 200;  // >= 1.

  // The parametric bootstrap of the report: this many sets of recordings
  // simulated from the fitted model itself (the recordings' protocol, rates
  // and estimated noise) and calibrated again with the same options, to
  // measure each table entry's bias and spread. 0 turns it off. In
  // [0, 1000]. Off here, so that a program pays for it only when asked;
  // `headeye calibrate` asks for kReportBootstrapReplicates unless told
  // otherwise.
  int bootstrap_replicates = 0;
  // Seed of the bootstrap's simulations; the same seed gives the same
  // figures.
  uint64_t bootstrap_seed = 1;

  // The tables' duration unit: durations are written in frames at this
  // rate, Hz (the paper's 30 fps), finite, > 0.
  double table_fps = 30.0;
  // GAZE_LOCKED's oculomotor range written into the model, degrees, finite,
  // > 0. Recordings do not measure it; 50 is the project's default.
  double oculomotor_range_deg = 50.0;
};

// OK, or INVALID_ARGUMENT naming the first option out of its range (by the
// field name above) and the range.
absl::Status ValidateCalibrationOptions(const CalibrationOptions& options);

}  // namespace headeye::calibration

#endif  // HEADEYE_CALIBRATION_OPTIONS_H_
