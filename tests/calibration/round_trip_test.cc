// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// The round trip: recordings simulated from the paper's model, calibrated,
// must give the paper's model back within the tolerances docs/calibration.md
// states (measured on this reduced protocol, 9 subjects x 1 set x the 19
// angles x the 4 display times; the full protocol's figures are in the doc
// too), and the clips synthesized from the recovered model must follow the
// paper's. Each case prints what it measured.
//
// The tolerances are not small for every parameter: the paper's
// segmentation rules, applied to the paper's own curves, are biased (the
// saccade's first sample already holds a third of its jump, the VOR and the
// head movement are cut where they slow down); docs/calibration.md explains
// each. boundary_before_run removes most of the saccade's bias.

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "gtest/gtest.h"
#include "headeye/calibration/calibrate.h"
#include "headeye/calibration/compare.h"
#include "headeye/calibration/simulate.h"
#include "tests/support/temp_dir.h"

namespace headeye::calibration {
namespace {

struct Tolerances {
  // Per parameter (ParameterSet order): max over rows of the largest
  // |recovered line - paper line| over A in [10, 90], in frames or degrees.
  std::array<double, kParameterCount> line;
  // |recovered - paper| of a^E_2, b^E_2, a^E_3, b^E_3, a^H_2, b^H_2.
  std::array<double, 6> shape;
  // PAPER-mode clips (X = -90..90 step 10, T = 0.5..2.0 step 0.25, 120 Hz):
  // max |difference| over all times, and at the clips' ends.
  double clip_head_deg;
  double clip_eye_deg;
  double clip_gaze_deg;
  double final_gaze_deg;
};

// The paper's rules: the figures the method gives on its own model.
CalibrationOptions PaperMethod() {
  CalibrationOptions o;
  o.method = CalibrationMethod::kPaper;
  return o;
}

SimulationOptions ReducedProtocol() {
  SimulationOptions o;
  o.subjects = 9;
  o.sets = 1;
  return o;
}

SimulationOptions Noisy() {
  SimulationOptions o = ReducedProtocol();
  o.eye_noise_px = 0.1;
  o.marker_noise_m = 1e-4;
  o.blink_probability = 0.2;
  o.parameter_variation = 0.05;
  return o;
}

void ExpectRoundTrip(const SimulationOptions& sim,
                     const CalibrationOptions& options, const Tolerances& tol,
                     int expected_used) {
  const ModelTables& paper = DefaultModelTables();
  absl::StatusOr<Recordings> recordings = Simulate(paper, sim);
  ASSERT_TRUE(recordings.ok()) << recordings.status();
  absl::StatusOr<CalibrationResult> result =
      CalibrateRecordings(*recordings, options);
  ASSERT_TRUE(result.ok()) << result.status();
  EXPECT_GE(result->trials_used, expected_used);
  absl::StatusOr<TableDifferences> diff = CompareTables(result->tables, paper);
  ASSERT_TRUE(diff.ok()) << diff.status();

  std::string measured = "measured line:";
  for (int k = 0; k < kParameterCount; ++k) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, " %.2f", diff->worst[k].max_abs);
    measured += buffer;
    EXPECT_LE(diff->worst[k].max_abs, tol.line[k]) << kParameterNames[k];
  }
  measured += "; shape:";
  for (int i = 0; i < 6; ++i) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, " %.3f", std::fabs(diff->shapes[i]));
    measured += buffer;
    EXPECT_LE(std::fabs(diff->shapes[i]), tol.shape[i]) << "shape " << i;
  }

  std::vector<double> angles, times;
  for (int x = -90; x <= 90; x += 10) angles.push_back(x);
  for (double t = 0.5; t <= 2.0; t += 0.25) times.push_back(t);
  absl::StatusOr<ClipDifference> clips = CompareClips(
      result->tables, paper, SynthesisMode::kPaper, angles, times, 120.0);
  ASSERT_TRUE(clips.ok()) << clips.status();
  char buffer[200];
  std::snprintf(buffer, sizeof buffer,
                "; clips head %.2f eye %.2f gaze %.2f final gaze %.2f; used %d "
                "of %zu",
                clips->head_deg, clips->eye_deg, clips->gaze_deg,
                clips->final_gaze_deg, result->trials_used,
                result->trials.size());
  measured += buffer;
  std::printf("%s\n", measured.c_str());
  EXPECT_LE(clips->head_deg, tol.clip_head_deg);
  EXPECT_LE(clips->eye_deg, tol.clip_eye_deg);
  EXPECT_LE(clips->gaze_deg, tol.clip_gaze_deg);
  EXPECT_LE(clips->final_gaze_deg, tol.final_gaze_deg);
}

// The X = 0 trials (9 subjects x 4 display times) are always left out.
constexpr int kAllButZero = 9 * 4 * 18;

// The tolerances are the values these cases measure (printed above each
// run's result) rounded up by about a quarter, so that a change in the
// analysis that makes the round trip worse fails here.
TEST(RoundTrip, NoiseFreePaperRules) {
  // Measured: line 0.27 0.16 4.74 18.66 6.10 0.24 2.00 0.27; shape 0.917
  // 1.329 0.063 0.181 0.132 0.046; clips 0.53 19.46 19.81, final 13.15.
  ExpectRoundTrip(ReducedProtocol(), PaperMethod(),
                  {{0.35, 0.2, 6.0, 23.0, 7.5, 0.3, 2.5, 0.35},
                   {1.15, 1.65, 0.08, 0.23, 0.17, 0.06},
                   0.7,
                   24.0,
                   24.0,
                   16.5},
                  kAllButZero);
}

TEST(RoundTrip, NoiseFreeBoundaryBeforeRun) {
  // Measured: line 0.27 0.16 4.74 2.28 2.55 0.09 2.00 0.36; shape 0.032
  // 0.040 0.062 0.098 0.154 0.023; clips 0.36 11.08 11.08, final 0.86.
  CalibrationOptions options = PaperMethod();
  options.boundary_before_run = true;
  ExpectRoundTrip(ReducedProtocol(), options,
                  {{0.35, 0.2, 6.0, 2.9, 3.2, 0.12, 2.5, 0.45},
                   {0.04, 0.05, 0.08, 0.125, 0.2, 0.03},
                   0.45,
                   14.0,
                   14.0,
                   1.1},
                  kAllButZero);
}

TEST(RoundTrip, NoisyPaperRules) {
  // Measured: line 0.39 0.35 4.68 19.04 6.29 0.28 2.89 1.05; shape 0.916
  // 1.326 0.052 0.191 0.215 0.065; clips 2.15 19.78 20.04, final 13.59;
  // 623 trials used.
  ExpectRoundTrip(Noisy(), PaperMethod(),
                  {{0.5, 0.45, 5.9, 23.8, 7.9, 0.35, 3.6, 1.35},
                   {1.15, 1.66, 0.065, 0.24, 0.27, 0.085},
                   2.7,
                   24.8,
                   25.0,
                   17.0},
                  600);
}

TEST(RoundTrip, NoisyBoundaryBeforeRun) {
  // Measured: line 0.45 0.35 4.68 2.72 2.67 0.39 2.89 0.59; shape 0.038
  // 0.057 0.061 0.102 0.246 0.044; clips 1.84 10.67 10.67, final 0.94.
  CalibrationOptions options = PaperMethod();
  options.boundary_before_run = true;
  ExpectRoundTrip(Noisy(), options,
                  {{0.57, 0.45, 5.9, 3.4, 3.35, 0.5, 3.6, 0.75},
                   {0.05, 0.072, 0.077, 0.13, 0.31, 0.055},
                   2.3,
                   13.4,
                   13.4,
                   1.2},
                  600);
}

TEST(RoundTrip, ThroughFilesGivesTheSameModel) {
  const headeye::testing::TempDir tmp;
  ASSERT_TRUE(tmp.ok());
  SimulationOptions sim = Noisy();
  sim.subjects = 1;
  absl::StatusOr<Recordings> recordings = Simulate(DefaultModelTables(), sim);
  ASSERT_TRUE(recordings.ok());
  const std::string dir =
      (std::filesystem::path(tmp.path()) / "round-trip").string();
  ASSERT_TRUE(SimulateRecordings(DefaultModelTables(), sim, dir).ok());
  absl::StatusOr<CalibrationResult> from_files =
      Calibrate(dir, CalibrationOptions());
  absl::StatusOr<CalibrationResult> in_memory =
      CalibrateRecordings(*recordings, CalibrationOptions());
  ASSERT_TRUE(from_files.ok()) << from_files.status();
  ASSERT_TRUE(in_memory.ok()) << in_memory.status();
  // The files hold the simulated numbers exactly, so the two agree bit for
  // bit.
  const ModelTables& a = from_files->tables;
  const ModelTables& b = in_memory->tables;
  ASSERT_EQ(a.rows.size(), b.rows.size());
  for (size_t i = 0; i < a.rows.size(); ++i) {
    for (int k = 0; k < kParameterCount; ++k) {
      EXPECT_EQ((a.rows[i].fits.*kParameterMembers<LinearFit>[k]).slope,
                (b.rows[i].fits.*kParameterMembers<LinearFit>[k]).slope);
      EXPECT_EQ((a.rows[i].fits.*kParameterMembers<LinearFit>[k]).intercept,
                (b.rows[i].fits.*kParameterMembers<LinearFit>[k]).intercept);
    }
  }
  EXPECT_EQ(a.eye_saccade_shape.a, b.eye_saccade_shape.a);
  EXPECT_EQ(a.head_movement_shape.b, b.head_movement_shape.b);
}

}  // namespace
}  // namespace headeye::calibration
