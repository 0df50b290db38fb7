// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// Range checks of the calibration options (options.h).

#include "headeye/calibration/options.h"

#include <cmath>
#include <string>

#include "absl/strings/str_cat.h"
#include "headeye/model/numbers.h"

namespace headeye::calibration {
namespace {

absl::Status Bad(const char* field, const char* range, double got) {
  return absl::InvalidArgumentError(absl::StrCat("calibration option ", field,
                                                 " must be ", range, "; got ",
                                                 FormatShortest(got)));
}

}  // namespace

std::string_view MethodName(CalibrationMethod method) {
  return method == CalibrationMethod::kPaper ? "paper" : "trajectory";
}

absl::StatusOr<CalibrationMethod> ParseMethod(std::string_view name) {
  if (name == "trajectory") return CalibrationMethod::kTrajectory;
  if (name == "paper") return CalibrationMethod::kPaper;
  return absl::InvalidArgumentError(
      absl::StrCat("calibration option method must be trajectory or paper; "
                   "got '",
                   std::string(name), "'"));
}

absl::Status ValidateCalibrationOptions(const CalibrationOptions& o) {
  if (o.method != CalibrationMethod::kTrajectory &&
      o.method != CalibrationMethod::kPaper) {
    return Bad("method", "trajectory or paper (as an enum value)",
               static_cast<int>(o.method));
  }
  if (!std::isfinite(o.image_width_px) || !(o.image_width_px > 0)) {
    return Bad("image_width_px", "a finite number > 0 (pixels)",
               o.image_width_px);
  }
  if (!(o.angle_of_view_deg > 0 && o.angle_of_view_deg < 180)) {
    return Bad("angle_of_view_deg", "in (0, 180) degrees", o.angle_of_view_deg);
  }
  const struct {
    const char* field;
    double value;
  } changes[] = {
      {"saccade_min_change_deg", o.saccade_min_change_deg},
      {"fixation_max_change_deg", o.fixation_max_change_deg},
      {"head_min_change_deg", o.head_min_change_deg},
  };
  for (const auto& c : changes) {
    if (!std::isfinite(c.value) || !(c.value >= 0)) {
      return Bad(c.field, "a finite number >= 0 (degrees)", c.value);
    }
  }
  const struct {
    const char* field;
    int value;
  } runs[] = {
      {"saccade_min_run_samples", o.saccade_min_run_samples},
      {"vor_min_run_samples", o.vor_min_run_samples},
      {"fixation_min_run_samples", o.fixation_min_run_samples},
      {"head_min_run_samples", o.head_min_run_samples},
      {"head_reverse_min_run_samples", o.head_reverse_min_run_samples},
      {"fit_max_iterations", o.fit_max_iterations},
  };
  for (const auto& r : runs) {
    if (r.value < 1) return Bad(r.field, "an integer >= 1", r.value);
  }
  if (o.bootstrap_replicates < 0 || o.bootstrap_replicates > 1000) {
    return Bad("bootstrap_replicates", "an integer in [0, 1000]",
               o.bootstrap_replicates);
  }
  if (!std::isfinite(o.table_fps) || !(o.table_fps > 0)) {
    return Bad("table_fps", "a finite number > 0 (Hz)", o.table_fps);
  }
  if (!std::isfinite(o.oculomotor_range_deg) || !(o.oculomotor_range_deg > 0)) {
    return Bad("oculomotor_range_deg", "a finite number > 0 (degrees)",
               o.oculomotor_range_deg);
  }
  return absl::OkStatus();
}

}  // namespace headeye::calibration
