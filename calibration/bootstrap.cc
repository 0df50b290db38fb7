// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// The parametric bootstrap (bootstrap.h).

#include "headeye/calibration/bootstrap.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <utility>

#include "absl/strings/str_cat.h"
#include "calibration/progress_ticker.h"
#include "headeye/calibration/analysis.h"
#include "headeye/calibration/calibrate.h"
#include "headeye/calibration/random.h"
#include "headeye/model/numbers.h"

namespace headeye::calibration {
namespace {

constexpr double kPi = 3.14159265358979323846;

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2.0;
}

// Pools the squared deviations of each group from its own mean.
class PooledSpread {
 public:
  void Add(const std::vector<double>& group) {
    if (group.size() < 2) return;
    double mean = 0.0;
    for (double v : group) mean += v;
    mean /= static_cast<double>(group.size());
    for (double v : group) squares_ += (v - mean) * (v - mean);
    degrees_of_freedom_ += group.size() - 1;
  }
  double Sd() const {
    return degrees_of_freedom_ > 0
               ? std::sqrt(squares_ / static_cast<double>(degrees_of_freedom_))
               : 0.0;
  }

 private:
  double squares_ = 0.0;
  size_t degrees_of_freedom_ = 0;
};

// Running mean and variance (Welford).
struct Moments {
  int n = 0;
  double mean = 0.0;
  double m2 = 0.0;
  void Add(double x) {
    ++n;
    const double d = x - mean;
    mean += d / n;
    m2 += d * (x - mean);
  }
  double Sd() const { return n > 1 ? std::sqrt(m2 / (n - 1)) : 0.0; }
};

std::array<double, 6> Shapes(const ModelTables& t) {
  return {t.eye_saccade_shape.a,   t.eye_saccade_shape.b,
          t.eye_vor_shape.a,       t.eye_vor_shape.b,
          t.head_movement_shape.a, t.head_movement_shape.b};
}

}  // namespace

SimulationOptions EstimateSimulation(const Recordings& recordings,
                                     const CalibrationResult& result) {
  SimulationOptions sim;
  std::set<std::string> subjects;
  std::map<std::string, std::set<int64_t>> sets;
  std::set<double> angles;
  for (const TrialRecording& t : recordings.trials) {
    subjects.insert(t.info.subject);
    sets[t.info.subject].insert(t.info.set);
    angles.insert(t.info.angle_deg);
  }
  sim.subjects = std::max<int>(1, static_cast<int>(subjects.size()));
  sim.sets = 1;
  for (const auto& [subject, s] : sets) {
    sim.sets = std::max(sim.sets, static_cast<int>(s.size()));
  }
  sim.angles_deg.assign(angles.begin(), angles.end());
  for (const DisplayTimeRow& row : result.tables.rows) {
    sim.display_times_s.push_back(row.display_time_s);
  }
  sim.image_width_px = result.options.image_width_px;
  sim.angle_of_view_deg = result.options.angle_of_view_deg;

  std::vector<double> eye_rates, head_rates, lead_in, tail;
  PooledSpread eye_px, head_deg;
  int with_blink = 0;
  double blink_min = -1.0, blink_max = 0.0;
  const double fps = result.options.table_fps;
  for (size_t i = 0; i < recordings.trials.size(); ++i) {
    const TrialRecording& rec = recordings.trials[i];
    const TrialAnalysis& a = result.trials[i];
    if (a.eye_rate_hz > 0) eye_rates.push_back(a.eye_rate_hz);
    if (a.head_rate_hz > 0) head_rates.push_back(a.head_rate_hz);
    if (!rec.eye.empty()) lead_in.push_back(std::max(0.0, -rec.eye[0].time_s));
    if (a.used && !rec.eye.empty()) {
      const double end = std::max(
          {a.info.display_time_s, a.t_e4_s, a.t_h3_s,
           (a.parameters.head_latency + a.parameters.head_movement_duration) /
               fps});
      tail.push_back(std::max(0.0, rec.eye.back().time_s - end));
    }
    // Before the onset nothing moves: what the samples vary there is noise.
    std::vector<double> still;
    for (const EyeSample& e : rec.eye) {
      if (e.time_s < 0.0 && e.valid) still.push_back(e.x_px);
    }
    eye_px.Add(still);
    still.clear();
    for (const HeadSample& h : rec.head) {
      if (h.time_s >= 0.0) break;
      const double yaw = MarkerYawDeg(h);
      if (std::isfinite(yaw)) still.push_back(yaw);
    }
    head_deg.Add(still);
    // Blinks: runs of invalid samples; their length from the runs inside
    // the recording.
    bool any = false;
    size_t run = 0;
    const double period = a.eye_rate_hz > 0 ? 1.0 / a.eye_rate_hz : 0.0;
    for (size_t k = 0; k <= rec.eye.size(); ++k) {
      if (k < rec.eye.size() && !rec.eye[k].valid) {
        ++run;
        continue;
      }
      if (run > 0) any = true;
      // A run cut by the recording's start or end does not say how long
      // the blink was.
      if (run > 0 && run < k && k < rec.eye.size()) {
        const double d = static_cast<double>(run) * period;
        blink_min = blink_min < 0 ? d : std::min(blink_min, d);
        blink_max = std::max(blink_max, d);
      }
      run = 0;
    }
    with_blink += any ? 1 : 0;
  }
  if (!eye_rates.empty()) sim.eye_rate_hz = Median(eye_rates);
  if (!head_rates.empty()) sim.head_rate_hz = Median(head_rates);
  if (!lead_in.empty()) sim.lead_in_s = Median(lead_in);
  if (!tail.empty()) sim.tail_s = Median(tail);
  sim.eye_noise_px = eye_px.Sd();
  // The yaw of the front-minus-back direction moves by the markers' noise
  // over their front-to-back distance (each mean of two markers has 1/sqrt 2
  // of it, their difference all of it).
  const std::array<Vec3, 4>& m = HeadMarkerLayout();
  const double front_to_back = (m[kFrontRight].z + m[kFrontLeft].z) / 2.0 -
                               (m[kBackRight].z + m[kBackLeft].z) / 2.0;
  sim.marker_noise_m = head_deg.Sd() * kPi / 180.0 * front_to_back;
  if (!recordings.trials.empty()) {
    sim.blink_probability =
        static_cast<double>(with_blink) / recordings.trials.size();
  }
  if (blink_min >= 0.0) {
    sim.blink_min_s = blink_min;
    sim.blink_max_s = blink_max;
  }

  // How much the trials scatter about their lines, relative to the line.
  std::map<double, const DisplayTimeRow*> rows;
  for (const DisplayTimeRow& row : result.tables.rows) {
    rows[row.display_time_s] = &row;
  }
  std::vector<double> variation;
  for (int k = 0; k < kParameterCount; ++k) {
    double squares = 0.0;
    int n = 0;
    for (const TrialAnalysis& t : result.trials) {
      const auto row = rows.find(t.info.display_time_s);
      if (!t.used || row == rows.end()) continue;
      const double line = (row->second->fits.*kParameterMembers<LinearFit>[k])
                              .At(std::fabs(t.info.angle_deg));
      if (!(line > 0.0)) continue;
      const double r = t.parameters.*kParameterMembers<double>[k] / line - 1.0;
      squares += r * r;
      ++n;
    }
    if (n > 0) variation.push_back(std::sqrt(squares / n));
  }
  sim.parameter_variation = std::clamp(Median(variation), 0.0, 1.0);
  return sim;
}

absl::StatusOr<BootstrapSummary> Bootstrap(const Recordings& recordings,
                                           const CalibrationResult& fitted,
                                           const CalibrationOptions& options,
                                           const ProgressFn& progress) {
  BootstrapSummary out;
  out.replicates = options.bootstrap_replicates;
  out.seed = options.bootstrap_seed;
  out.simulation = EstimateSimulation(recordings, fitted);
  CalibrationOptions inner = options;
  inner.bootstrap_replicates = 0;

  const std::vector<DisplayTimeRow>& rows = fitted.tables.rows;
  // The |X| each row was measured at.
  std::vector<std::vector<double>> row_angles(rows.size());
  for (size_t i = 0; i < rows.size(); ++i) {
    for (const DisplayTimeSummary& d : fitted.display_times) {
      if (d.display_time_s != rows[i].display_time_s) continue;
      for (const AngleMean& a : d.angles) {
        row_angles[i].push_back(a.abs_angle_deg);
      }
    }
  }
  // [row][parameter][angle].
  std::vector<std::array<std::vector<Moments>, kParameterCount>> diffs(
      rows.size());
  for (size_t i = 0; i < rows.size(); ++i) {
    for (auto& per_angle : diffs[i]) per_angle.resize(row_angles[i].size());
  }
  std::array<Moments, 6> shapes;
  const std::array<double, 6> fitted_shapes = Shapes(fitted.tables);

  internal::ProgressTicker ticker(progress, Stage::kBootstrapping,
                                  static_cast<uint64_t>(out.replicates));
  for (int r = 0; r < out.replicates; ++r) {
    SimulationOptions sim = out.simulation;
    sim.seed = SplitMix64(options.bootstrap_seed + static_cast<uint64_t>(r));
    absl::StatusOr<Recordings> replica = Simulate(fitted.tables, sim);
    if (!replica.ok()) return replica.status();
    absl::StatusOr<CalibrationResult> again =
        CalibrateRecordings(*replica, inner);
    ticker.Update(static_cast<uint64_t>(r + 1));
    if (!again.ok()) {
      out.failures.push_back(
          absl::StrCat("replicate ", r, ": ", again.status().message()));
      continue;
    }
    std::vector<const DisplayTimeRow*> matched(rows.size(), nullptr);
    for (size_t i = 0; i < rows.size(); ++i) {
      for (const DisplayTimeRow& row : again->tables.rows) {
        if (row.display_time_s == rows[i].display_time_s) matched[i] = &row;
      }
    }
    const auto missing = std::find(matched.begin(), matched.end(), nullptr);
    if (missing != matched.end()) {
      out.failures.push_back(absl::StrCat(
          "replicate ", r, ": no row at display time ",
          FormatShortest(rows[missing - matched.begin()].display_time_s),
          " s"));
      continue;
    }
    ++out.completed;
    for (size_t i = 0; i < rows.size(); ++i) {
      for (int k = 0; k < kParameterCount; ++k) {
        const auto member = kParameterMembers<LinearFit>[k];
        for (size_t j = 0; j < row_angles[i].size(); ++j) {
          const double a = row_angles[i][j];
          diffs[i][k][j].Add((matched[i]->fits.*member).At(a) -
                             (rows[i].fits.*member).At(a));
        }
      }
    }
    const std::array<double, 6> got = Shapes(again->tables);
    for (int s = 0; s < 6; ++s) shapes[s].Add(got[s] - fitted_shapes[s]);
  }
  ticker.Finish();
  if (out.completed == 0) return out;
  for (size_t i = 0; i < rows.size(); ++i) {
    RowBootstrap& row = out.rows.emplace_back();
    row.display_time_s = rows[i].display_time_s;
    for (int k = 0; k < kParameterCount; ++k) {
      double bias = 0.0, spread = 0.0;
      for (const Moments& m : diffs[i][k]) {
        if (std::fabs(m.mean) > std::fabs(bias)) bias = m.mean;
        spread = std::max(spread, m.Sd());
      }
      row.bias.*kParameterMembers<double>[k] = bias;
      row.spread.*kParameterMembers<double>[k] = spread;
    }
  }
  for (int s = 0; s < 6; ++s) {
    out.shape_bias[s] = shapes[s].mean;
    out.shape_spread[s] = shapes[s].Sd();
  }
  return out;
}

}  // namespace headeye::calibration
