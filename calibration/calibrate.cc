// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// From analysed trials to the tables (calibrate.h).

#include "headeye/calibration/calibrate.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include "absl/strings/str_cat.h"
#include "calibration/progress_ticker.h"
#include "headeye/calibration/trajectory.h"
#include "headeye/model/numbers.h"
#include "proto/model_file.h"

namespace headeye::calibration {
namespace {

// Least squares y = slope * x + intercept over the points, which must hold
// at least two distinct x.
LinearFit FitLine(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = static_cast<double>(x.size());
  double mx = 0.0, my = 0.0;
  for (size_t i = 0; i < x.size(); ++i) {
    mx += x[i];
    my += y[i];
  }
  mx /= n;
  my /= n;
  double sxy = 0.0, sxx = 0.0;
  for (size_t i = 0; i < x.size(); ++i) {
    sxy += (x[i] - mx) * (y[i] - my);
    sxx += (x[i] - mx) * (x[i] - mx);
  }
  LinearFit fit;
  fit.slope = sxy / sxx;
  fit.intercept = my - fit.slope * mx;
  return fit;
}

// Means and standard deviations of the eight parameters over `trials`.
AngleMean MeanOf(double abs_angle_deg,
                 const std::vector<const TrialAnalysis*>& trials) {
  AngleMean m;
  m.abs_angle_deg = abs_angle_deg;
  m.trials = static_cast<int>(trials.size());
  for (int k = 0; k < kParameterCount; ++k) {
    const auto member = kParameterMembers<double>[k];
    double sum = 0.0;
    for (const TrialAnalysis* t : trials) sum += t->parameters.*member;
    const double mean = sum / m.trials;
    double squares = 0.0;
    for (const TrialAnalysis* t : trials) {
      const double d = t->parameters.*member - mean;
      squares += d * d;
    }
    m.mean.*member = mean;
    m.stddev.*member = m.trials > 1 ? std::sqrt(squares / (m.trials - 1)) : 0.0;
  }
  return m;
}

void SummarizeDisplayTime(const std::vector<const TrialAnalysis*>& trials,
                          DisplayTimeSummary* out) {
  std::map<double, std::vector<const TrialAnalysis*>> by_angle;
  for (const TrialAnalysis* t : trials) {
    if (t->used) {
      ++out->trials_used;
      by_angle[std::fabs(t->info.angle_deg)].push_back(t);
    } else {
      ++out->trials_left_out;
    }
  }
  for (const auto& [angle, group] : by_angle) {
    out->angles.push_back(MeanOf(angle, group));
  }
  if (out->angles.size() < 2) {
    out->no_row_reason =
        absl::StrCat("display time ", FormatShortest(out->display_time_s),
                     " s has used ", "trials at ", out->angles.size(),
                     " absolute target angle(s); a line needs at least 2");
    return;
  }
  out->has_row = true;
  out->row.display_time_s = out->display_time_s;
  std::vector<double> x;
  for (const AngleMean& a : out->angles) x.push_back(a.abs_angle_deg);
  for (int k = 0; k < kParameterCount; ++k) {
    std::vector<double> y;
    for (const AngleMean& a : out->angles) {
      y.push_back(a.mean.*kParameterMembers<double>[k]);
    }
    out->row.fits.*kParameterMembers<LinearFit>[k] = FitLine(x, y);
  }
}

ShapeConstants MeanShape(const std::vector<const TrialAnalysis*>& used,
                         ShapeFit TrialAnalysis::*fit) {
  ShapeConstants mean{0.0, 0.0};
  for (const TrialAnalysis* t : used) {
    mean.a += (t->*fit).shape.a;
    mean.b += (t->*fit).shape.b;
  }
  mean.a /= static_cast<double>(used.size());
  mean.b /= static_cast<double>(used.size());
  return mean;
}

// "12 x no saccade found, 3 x ..." for the error when nothing is usable.
std::string ReasonCounts(const std::vector<TrialAnalysis>& trials) {
  std::map<std::string, int> counts;
  for (const TrialAnalysis& t : trials) {
    if (t.used) continue;
    counts[t.reason_kind]++;
  }
  std::string out;
  for (const auto& [reason, n] : counts) {
    absl::StrAppend(&out, out.empty() ? "" : "; ", n, " x ", reason);
  }
  return out;
}

}  // namespace

absl::StatusOr<CalibrationResult> CalibrateRecordings(
    const Recordings& recordings, const CalibrationOptions& options,
    const ProgressFn& progress) {
  if (absl::Status s = ValidateCalibrationOptions(options); !s.ok()) return s;
  CalibrationResult result;
  result.options = options;
  const bool trajectory = options.method == CalibrationMethod::kTrajectory;
  result.trials.reserve(recordings.trials.size());
  {
    // The trajectory method starts from the boundaries at the last sample
    // of each part, the ones closest to the true boundaries.
    CalibrationOptions segmentation = options;
    if (trajectory) segmentation.boundary_before_run = true;
    internal::ProgressTicker ticker(progress, Stage::kAnalysing,
                                    recordings.trials.size());
    for (const TrialRecording& trial : recordings.trials) {
      result.trials.push_back(AnalyzeTrial(trial, segmentation));
      ticker.Update(result.trials.size());
    }
    ticker.Finish();
  }
  TrajectoryShapes shapes;
  if (trajectory &&
      std::any_of(result.trials.begin(), result.trials.end(),
                  [](const TrialAnalysis& t) { return t.used; })) {
    absl::StatusOr<TrajectoryShapes> fitted =
        FitTrajectories(recordings, options, &result.trials);
    if (!fitted.ok()) return fitted.status();
    shapes = *fitted;
  }

  std::map<double, std::vector<const TrialAnalysis*>> by_time;
  std::vector<const TrialAnalysis*> used;
  for (const TrialAnalysis& t : result.trials) {
    by_time[t.info.display_time_s].push_back(&t);
    if (t.used) used.push_back(&t);
  }
  result.trials_used = static_cast<int>(used.size());
  result.trials_left_out =
      static_cast<int>(result.trials.size()) - result.trials_used;

  for (const auto& [time, group] : by_time) {
    DisplayTimeSummary& summary = result.display_times.emplace_back();
    summary.display_time_s = time;
    SummarizeDisplayTime(group, &summary);
    if (summary.has_row) result.tables.rows.push_back(summary.row);
  }
  if (result.tables.rows.empty()) {
    return absl::FailedPreconditionError(absl::StrCat(
        "calibration: no display time has used trials at 2 or more target "
        "angles, so no table row can be fitted (",
        result.trials.size(), " trials, ", result.trials_used, " used",
        result.trials_left_out > 0
            ? absl::StrCat("; left out: ", ReasonCounts(result.trials))
            : std::string(),
        ")"));
  }
  if (trajectory) {
    result.tables.eye_saccade_shape = shapes.eye_saccade;
    result.tables.eye_vor_shape = shapes.eye_vor;
    result.tables.head_movement_shape = shapes.head_movement;
  } else {
    result.tables.eye_saccade_shape =
        MeanShape(used, &TrialAnalysis::eye_saccade_fit);
    result.tables.eye_vor_shape = MeanShape(used, &TrialAnalysis::eye_vor_fit);
    result.tables.head_movement_shape =
        MeanShape(used, &TrialAnalysis::head_movement_fit);
  }
  result.tables.table_fps = options.table_fps;
  result.tables.oculomotor_range_deg = options.oculomotor_range_deg;
  if (absl::Status s = ValidateModelTables(result.tables); !s.ok()) {
    return absl::InternalError(absl::StrCat(
        "calibration produced tables the model rejects: ", s.message()));
  }
  if (options.bootstrap_replicates > 0) {
    absl::StatusOr<BootstrapSummary> bootstrap =
        Bootstrap(recordings, result, options, progress);
    if (!bootstrap.ok()) return bootstrap.status();
    result.bootstrap = *std::move(bootstrap);
  }
  return result;
}

absl::StatusOr<CalibrationResult> Calibrate(const std::string& recordings_dir,
                                            const CalibrationOptions& options,
                                            const ProgressFn& progress) {
  if (absl::Status s = ValidateCalibrationOptions(options); !s.ok()) return s;
  RecordingsDigest digest;
  absl::StatusOr<Recordings> recordings =
      ReadRecordings(recordings_dir, progress, &digest);
  if (!recordings.ok()) return recordings.status();
  absl::StatusOr<CalibrationResult> result =
      CalibrateRecordings(*recordings, options, progress);
  if (result.ok()) result->digest = std::move(digest);
  return result;
}

v1::ModelFile CalibratedModelFile(const CalibrationResult& result,
                                  const std::string& name,
                                  const std::string& description) {
  v1::ModelFile file = ModelTablesToFile(result.tables, name, description);
  v1::ModelFileProvenance* p = file.mutable_provenance();
  p->set_source("calibration");
  p->set_generator(
      absl::StrCat("headeye calibration, method ",
                   std::string(MethodName(result.options.method))));
  p->set_recordings_sha256(result.digest.sha256);
  for (const FileDigest& d : result.digest.files) {
    v1::ModelFileDigest* out = p->add_recording_files();
    out->set_file(d.file);
    out->set_sha256(d.sha256);
    out->set_size_bytes(d.size_bytes);
  }
  const CalibrationOptions& o = result.options;
  v1::ModelFileCalibrationOptions* po = p->mutable_options();
  po->set_image_width_px(o.image_width_px);
  po->set_angle_of_view_deg(o.angle_of_view_deg);
  po->set_saccade_min_change_deg(o.saccade_min_change_deg);
  po->set_saccade_min_run_samples(o.saccade_min_run_samples);
  po->set_vor_min_run_samples(o.vor_min_run_samples);
  po->set_fixation_max_change_deg(o.fixation_max_change_deg);
  po->set_fixation_min_run_samples(o.fixation_min_run_samples);
  po->set_head_min_change_deg(o.head_min_change_deg);
  po->set_head_min_run_samples(o.head_min_run_samples);
  po->set_head_reverse_min_run_samples(o.head_reverse_min_run_samples);
  po->set_fit_max_iterations(o.fit_max_iterations);
  po->set_boundary_before_run(o.boundary_before_run);
  v1::ModelFileTrialCounts* counts = p->mutable_trials();
  counts->set_total(result.trials.size());
  counts->set_used(result.trials_used);
  counts->set_left_out(result.trials_left_out);
  for (const DisplayTimeSummary& d : result.display_times) {
    if (!d.has_row) continue;
    v1::ModelFileRowTrials* row = p->add_row_trials();
    row->set_display_time_s(d.display_time_s);
    row->set_used(d.trials_used);
    row->set_left_out(d.trials_left_out);
    row->set_angles(d.angles.size());
  }
  return file;
}

}  // namespace headeye::calibration
