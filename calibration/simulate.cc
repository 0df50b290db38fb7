// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// The recordings simulator (simulate.h).

#include "headeye/calibration/simulate.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "calibration/progress_ticker.h"
#include "headeye/calibration/analysis.h"
#include "headeye/calibration/random.h"
#include "headeye/model/frame.h"
#include "headeye/model/numbers.h"
#include "headeye/model/plan.h"
#include "model/internal/parameters.h"

namespace headeye::calibration {
namespace {

constexpr double kRadPerDeg = 3.14159265358979323846 / 180.0;

absl::Status Bad(const char* field, const char* range, double got) {
  return absl::InvalidArgumentError(absl::StrCat("simulation option ", field,
                                                 " must be ", range, "; got ",
                                                 FormatShortest(got)));
}

// `value` rounded to a multiple of `resolution`, computed as
// round(value * k) / k with k = 1 / resolution, so that for the decimal
// resolutions (1e-6, ...) the result is the double nearest the decimal
// and prints short.
double Quantize(double value, double resolution) {
  const double k = 1.0 / resolution;
  return std::round(value * k) / k;
}

std::vector<double> DefaultAngles() {
  std::vector<double> angles;
  for (int x = -90; x <= 90; x += 10) angles.push_back(x);
  return angles;
}

// The subject's head position: where the axis the head turns about meets
// the markers' base height.
Vec3 SubjectOrigin(uint64_t seed, int subject) {
  DeterministicRandom random(
      SplitMix64(~seed + static_cast<uint64_t>(subject)));
  Vec3 origin;
  origin.x = -0.05 + 0.1 * random.Uniform();
  origin.z = -0.05 + 0.1 * random.Uniform();
  origin.y = 1.55 + 0.2 * random.Uniform();
  return origin;
}

// The tables for one trial: the model itself, or (with variation) one row
// at the trial's display time holding the trial's varied parameters as
// constant lines, so MakeGazePlan evaluates exactly those values.
ModelTables TrialTables(const ModelTables& model, double abs_angle_deg,
                        double display_time_s,
                        const std::array<double, kParameterCount>& factors,
                        bool vary) {
  if (!vary) return model;
  const ParameterSet<double> base =
      EvaluateParameters(model, abs_angle_deg, display_time_s);
  ModelTables trial = model;
  DisplayTimeRow row;
  row.display_time_s = display_time_s;
  for (int k = 0; k < kParameterCount; ++k) {
    LinearFit& fit = row.fits.*kParameterMembers<LinearFit>[k];
    fit.slope = 0.0;
    fit.intercept =
        base.*kParameterMembers<double>[k] * std::max(0.0, factors[k]);
  }
  trial.rows = {row};
  return trial;
}

}  // namespace

absl::Status ValidateSimulationOptions(const SimulationOptions& o) {
  if (o.subjects < 1) return Bad("subjects", "an integer >= 1", o.subjects);
  if (o.sets < 1) return Bad("sets", "an integer >= 1", o.sets);
  for (size_t i = 0; i < o.angles_deg.size(); ++i) {
    const double a = o.angles_deg[i];
    if (!(a >= -90.0 && a <= 90.0)) {
      return Bad("angles_deg", "a list of angles in [-90, 90] degrees", a);
    }
    // Trial ids are made of the angle: a repeated angle would repeat ids.
    for (size_t j = 0; j < i; ++j) {
      if (o.angles_deg[j] == a) {
        return Bad("angles_deg", "a list of distinct angles", a);
      }
    }
  }
  for (size_t i = 0; i < o.display_times_s.size(); ++i) {
    const double t = o.display_times_s[i];
    if (!(t > 0.0 && t <= kMaxDisplayTimeS)) {
      return Bad("display_times_s", "a list of times in (0, 60] seconds", t);
    }
    for (size_t j = 0; j < i; ++j) {
      if (o.display_times_s[j] == t) {
        return Bad("display_times_s", "a list of distinct times", t);
      }
    }
  }
  if (!std::isfinite(o.eye_rate_hz) || !(o.eye_rate_hz > 0.0)) {
    return Bad("eye_rate_hz", "a finite number > 0 (Hz)", o.eye_rate_hz);
  }
  if (!std::isfinite(o.head_rate_hz) || !(o.head_rate_hz > 0.0)) {
    return Bad("head_rate_hz", "a finite number > 0 (Hz)", o.head_rate_hz);
  }
  if (!std::isfinite(o.lead_in_s) || !(o.lead_in_s >= 0.0)) {
    return Bad("lead_in_s", "a finite number >= 0 (seconds)", o.lead_in_s);
  }
  if (!std::isfinite(o.tail_s) || !(o.tail_s >= 0.0)) {
    return Bad("tail_s", "a finite number >= 0 (seconds)", o.tail_s);
  }
  if (!std::isfinite(o.image_width_px) || !(o.image_width_px > 0.0)) {
    return Bad("image_width_px", "a finite number > 0 (pixels)",
               o.image_width_px);
  }
  if (!(o.angle_of_view_deg > 0.0 && o.angle_of_view_deg < 180.0)) {
    return Bad("angle_of_view_deg", "in (0, 180) degrees", o.angle_of_view_deg);
  }
  if (!std::isfinite(o.eye_noise_px) || !(o.eye_noise_px >= 0.0)) {
    return Bad("eye_noise_px", "a finite number >= 0 (pixels)", o.eye_noise_px);
  }
  if (!std::isfinite(o.marker_noise_m) || !(o.marker_noise_m >= 0.0)) {
    return Bad("marker_noise_m", "a finite number >= 0 (metres)",
               o.marker_noise_m);
  }
  if (!(o.blink_probability >= 0.0 && o.blink_probability <= 1.0)) {
    return Bad("blink_probability", "in [0, 1]", o.blink_probability);
  }
  if (!std::isfinite(o.blink_min_s) || !(o.blink_min_s >= 0.0)) {
    return Bad("blink_min_s", "a finite number >= 0 (seconds)", o.blink_min_s);
  }
  if (!std::isfinite(o.blink_max_s) || !(o.blink_max_s >= o.blink_min_s)) {
    return Bad("blink_max_s", "a finite number >= blink_min_s (seconds)",
               o.blink_max_s);
  }
  if (!(o.parameter_variation >= 0.0 && o.parameter_variation <= 1.0)) {
    return Bad("parameter_variation", "in [0, 1]", o.parameter_variation);
  }
  // Rounded time stamps must still increase: the resolution must be well
  // below the shorter sample period.
  const double period = 1.0 / std::max(o.eye_rate_hz, o.head_rate_hz);
  if (!(o.time_resolution_s > 0.0 && o.time_resolution_s <= period / 4.0)) {
    return Bad("time_resolution_s",
               "> 0 and at most a quarter of the shorter sample period "
               "(seconds)",
               o.time_resolution_s);
  }
  if (!std::isfinite(o.pixel_resolution_px) || !(o.pixel_resolution_px > 0)) {
    return Bad("pixel_resolution_px", "a finite number > 0 (pixels)",
               o.pixel_resolution_px);
  }
  if (!std::isfinite(o.marker_resolution_m) || !(o.marker_resolution_m > 0)) {
    return Bad("marker_resolution_m", "a finite number > 0 (metres)",
               o.marker_resolution_m);
  }
  return absl::OkStatus();
}

const std::array<Vec3, 4>& HeadMarkerLayout() {
  // About a head's size: front markers on the forehead, back markers on the
  // back of the head, 18 cm apart front to back; +X is the left.
  static const std::array<Vec3, 4> kLayout = {{
      {-0.07, 0.10, 0.08},   // Front-right.
      {0.07, 0.10, 0.08},    // Front-left.
      {-0.06, 0.06, -0.10},  // Back-right.
      {0.06, 0.06, -0.10},   // Back-left.
  }};
  return kLayout;
}

absl::StatusOr<Recordings> Simulate(const ModelTables& tables,
                                    const SimulationOptions& options,
                                    const ProgressFn& progress) {
  if (absl::Status s = ValidateModelTables(tables); !s.ok()) return s;
  if (absl::Status s = ValidateSimulationOptions(options); !s.ok()) return s;
  const std::vector<double> angles =
      options.angles_deg.empty() ? DefaultAngles() : options.angles_deg;
  std::vector<double> times = options.display_times_s;
  if (times.empty()) {
    for (const DisplayTimeRow& row : tables.rows) {
      times.push_back(row.display_time_s);
    }
  }
  const uint64_t total = static_cast<uint64_t>(options.subjects) *
                         options.sets * times.size() * angles.size();
  internal::ProgressTicker ticker(progress, Stage::kSimulating, total);
  const bool vary = options.parameter_variation > 0.0;
  const std::array<Vec3, 4>& layout = HeadMarkerLayout();

  Recordings out;
  out.trials.reserve(total);
  uint64_t index = 0;
  for (int subject = 1; subject <= options.subjects; ++subject) {
    const Vec3 origin = SubjectOrigin(options.seed, subject);
    for (int set = 1; set <= options.sets; ++set) {
      for (double t_display : times) {
        for (double x : angles) {
          DeterministicRandom random(SplitMix64(options.seed + index));
          ++index;
          TrialRecording trial;
          trial.info.subject = absl::StrCat("s", subject);
          trial.info.set = set;
          trial.info.angle_deg = x;
          trial.info.display_time_s = t_display;
          trial.info.id =
              absl::StrCat("s", subject, "-set", set, "-T",
                           FormatShortest(t_display), "-X", FormatShortest(x));

          const double eye_phase = random.Uniform();
          const double head_phase = random.Uniform();
          std::array<double, kParameterCount> factors;
          for (double& f : factors) {
            f = 1.0 + options.parameter_variation * random.Normal();
          }
          const bool blink = random.Uniform() < options.blink_probability;
          const double blink_position = random.Uniform();
          const double blink_duration =
              options.blink_min_s +
              (options.blink_max_s - options.blink_min_s) * random.Uniform();

          const ModelTables trial_tables =
              TrialTables(tables, std::fabs(x), t_display, factors, vary);
          GazeRequest request;
          request.angle_deg = x;
          request.display_time_s = t_display;
          // Any valid rate: only the plan's curves are sampled, by time.
          request.fps = 60.0;
          request.mode = SynthesisMode::kPaper;
          absl::StatusOr<GazePlan> plan = MakeGazePlan(request, trial_tables);
          if (!plan.ok()) return plan.status();
          const double end_s = plan->end_time_s + options.tail_s;

          // Eye tracker.
          const double eye_first =
              -options.lead_in_s + eye_phase / options.eye_rate_hz;
          const double blink_start =
              eye_first + blink_position * (end_s - eye_first);
          for (int64_t k = 0;; ++k) {
            // The curve is sampled at the stored (rounded) time stamp, so a
            // file's samples are the model's values at its own times.
            const double t = Quantize(
                eye_first + static_cast<double>(k) / options.eye_rate_hz,
                options.time_resolution_s);
            if (t > end_s) break;
            EyeSample sample;
            sample.time_s = t;
            double px = PixelsFromEyeAngle(EvaluateAt(*plan, t).eye_yaw_deg,
                                           options.image_width_px,
                                           options.angle_of_view_deg);
            if (options.eye_noise_px > 0.0) {
              px += options.eye_noise_px * random.Normal();
            }
            sample.valid = !(blink && t >= blink_start &&
                             t < blink_start + blink_duration);
            sample.x_px =
                sample.valid ? Quantize(px, options.pixel_resolution_px) : 0.0;
            trial.eye.push_back(sample);
          }

          // Motion capture: the head's yaw turns the marker layout about the
          // vertical axis through the subject's origin.
          const double head_first =
              -options.lead_in_s + head_phase / options.head_rate_hz;
          for (int64_t k = 0;; ++k) {
            const double t = Quantize(
                head_first + static_cast<double>(k) / options.head_rate_hz,
                options.time_resolution_s);
            if (t > end_s) break;
            HeadSample sample;
            sample.time_s = t;
            const double yaw = EvaluateAt(*plan, t).head_yaw_deg * kRadPerDeg;
            const double c = std::cos(yaw);
            const double s = std::sin(yaw);
            for (int m = 0; m < 4; ++m) {
              const Vec3& p = layout[m];
              Vec3 world{origin.x + p.x * c + p.z * s, origin.y + p.y,
                         origin.z - p.x * s + p.z * c};
              if (options.marker_noise_m > 0.0) {
                world.x += options.marker_noise_m * random.Normal();
                world.y += options.marker_noise_m * random.Normal();
                world.z += options.marker_noise_m * random.Normal();
              }
              sample.markers[m] = {
                  Quantize(world.x, options.marker_resolution_m),
                  Quantize(world.y, options.marker_resolution_m),
                  Quantize(world.z, options.marker_resolution_m)};
            }
            trial.head.push_back(sample);
          }
          out.trials.push_back(std::move(trial));
          ticker.Update(index);
        }
      }
    }
  }
  ticker.Finish();
  return out;
}

absl::Status SimulateRecordings(const ModelTables& tables,
                                const SimulationOptions& options,
                                const std::string& out_dir,
                                const ProgressFn& progress) {
  absl::StatusOr<Recordings> recordings = Simulate(tables, options, progress);
  if (!recordings.ok()) return recordings.status();
  return WriteRecordings(*recordings, out_dir, progress);
}

}  // namespace headeye::calibration
