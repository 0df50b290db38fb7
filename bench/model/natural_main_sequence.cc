// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// headeye_natural_main_sequence: measures NATURAL's gaze saccades on the
// curves and prints them beside the human main sequence as the Markdown
// table of docs/model.md ("NATURAL", measured main sequence). Each shift is
// sampled every 10 us with EvaluateAt; nothing is read from the plan but
// the eye's onset (where the measurement window starts).
//
//   headeye_natural_main_sequence
//
// Columns: A; D(A) = 21 ms + 2.2 ms/deg * A (Bahill, Clark and Stark 1975);
// the gaze shift's duration from departure to arrival (gaze within 1e-9 deg
// of its start and of its end); the time its velocity exceeds a tenth of
// its peak; the peak gaze velocity beside V(A) = 700 (1 - e^(-A / 14))
// deg/s (Baloh et al. 1975); how long the eye moves towards the target
// (until its velocity first falls to 0: where it reaches its limit in large
// shifts); the peak eye-in-head velocity; when the gaze velocity peaks, as a
// fraction of the duration.

#include <cmath>
#include <cstdio>
#include <vector>

#include "headeye/model/frame.h"
#include "headeye/model/plan.h"
#include "headeye/model/request.h"
#include "model/internal/profiles.h"

namespace headeye {
namespace {

struct Measured {
  double duration_s, above_tenth_s, peak_gaze, peak_eye, peak_fraction;
  double eye_saccade_s;  // Departure until the eye stops moving outwards.
};

Measured MeasureShift(const GazePlan& plan) {
  const double dt = 1e-5;
  const double t0 = plan.eye_saccade.start_s - 0.01;
  const double t1 =
      std::max(plan.eye_saccade.end_s, plan.head_movement.end_s) + 0.01;
  std::vector<double> gaze, eye;
  for (double t = t0; t <= t1; t += dt) {
    const Frame f = EvaluateAt(plan, t);
    gaze.push_back(f.gaze_yaw_deg);
    eye.push_back(f.eye_yaw_deg);
  }
  size_t depart = 0, arrive = gaze.size() - 1;
  while (std::fabs(gaze[depart] - gaze.front()) <= 1e-9) ++depart;
  while (std::fabs(gaze[arrive - 1] - gaze.back()) <= 1e-9) --arrive;
  Measured m{};
  m.duration_s = dt * static_cast<double>(arrive - depart + 1);
  size_t peak = 0;
  for (size_t k = 0; k + 1 < gaze.size(); ++k) {
    const double v = (gaze[k + 1] - gaze[k]) / dt;
    if (v > m.peak_gaze) {
      m.peak_gaze = v;
      peak = k;
    }
    m.peak_eye = std::max(m.peak_eye, (eye[k + 1] - eye[k]) / dt);
  }
  double above = 0;
  for (size_t k = 0; k + 1 < gaze.size(); ++k) {
    if ((gaze[k + 1] - gaze[k]) / dt > 0.1 * m.peak_gaze) above += dt;
  }
  m.above_tenth_s = above;
  m.peak_fraction = static_cast<double>(peak - depart + 1) /
                    static_cast<double>(arrive - depart + 1);
  size_t stop = depart;
  double eye_peak = 0;
  while (stop + 1 < eye.size()) {
    const double v = (eye[stop + 1] - eye[stop]) / dt;
    if (eye_peak > 0 && v <= 1e-6 * eye_peak) break;
    eye_peak = std::max(eye_peak, v);
    ++stop;
  }
  m.eye_saccade_s = dt * static_cast<double>(stop - depart + 1);
  return m;
}

void Row(double angle, double display_time) {
  GazeRequest r;
  r.angle_deg = angle;
  r.display_time_s = display_time;
  r.fps = 1000;
  r.mode = SynthesisMode::kNatural;
  const GazePlan plan = *MakeGazePlan(r);
  const Measured m = MeasureShift(plan);
  const double d = MainSequenceDurationS(angle);
  const double v = MainSequencePeakVelocityDegS(angle);
  std::printf(
      "| %g | %g | %.0f | %.1f (%+.0f %%) | %.1f (%+.0f %%) | %.1f | %.0f | "
      "%.0f (%+.0f %%) | %.0f | %.2f |\n",
      angle, display_time, d * 1e3, m.duration_s * 1e3,
      100 * (m.duration_s / d - 1), m.above_tenth_s * 1e3,
      100 * (m.above_tenth_s / d - 1), m.eye_saccade_s * 1e3, v, m.peak_gaze,
      100 * (m.peak_gaze / v - 1), m.peak_eye, m.peak_fraction);
}

}  // namespace
}  // namespace headeye

int main() {
  std::printf(
      "| A (deg) | T (s) | D(A) (ms) | gaze shift (ms) | above 10 %% of peak "
      "(ms) | eye saccade (ms) | V(A) (deg/s) | peak gaze velocity (deg/s) | "
      "peak eye velocity (deg/s) | peak at |\n"
      "|---|---|---|---|---|---|---|---|---|---|\n");
  for (double a : {5.0, 10.0, 20.0, 30.0, 40.0}) headeye::Row(a, 1.0);
  for (double a : {60.0, 90.0}) {
    for (double t : {0.5, 1.0, 2.0}) headeye::Row(a, t);
  }
  return 0;
}
