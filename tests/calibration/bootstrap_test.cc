// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// The parametric bootstrap: what it simulates is estimated from the
// recordings, the same seed gives the same figures, and its figures say
// what the method does on its own model (small without noise, a spread
// with it).

#include "headeye/calibration/bootstrap.h"

#include <cmath>
#include <cstdio>
#include <string>

#include "gtest/gtest.h"
#include "headeye/calibration/calibrate.h"
#include "headeye/calibration/report.h"
#include "headeye/calibration/simulate.h"

namespace headeye::calibration {
namespace {

SimulationOptions Small(bool noisy) {
  SimulationOptions o;
  o.subjects = 1;
  o.sets = 1;
  o.angles_deg = {-80, -50, -20, 0, 20, 50, 80};
  o.display_times_s = {0.5, 2.0};
  if (noisy) {
    o.eye_noise_px = 0.1;
    o.marker_noise_m = 1e-4;
    o.blink_probability = 0.2;
    o.parameter_variation = 0.05;
  }
  return o;
}

CalibrationResult Calibrated(const SimulationOptions& sim, int replicates,
                             uint64_t seed = 1) {
  absl::StatusOr<Recordings> recordings = Simulate(DefaultModelTables(), sim);
  EXPECT_TRUE(recordings.ok()) << recordings.status();
  CalibrationOptions options;
  options.bootstrap_replicates = replicates;
  options.bootstrap_seed = seed;
  absl::StatusOr<CalibrationResult> r =
      CalibrateRecordings(*recordings, options);
  EXPECT_TRUE(r.ok()) << r.status();
  return r.ok() ? *std::move(r) : CalibrationResult();
}

TEST(Bootstrap, OffByDefault) {
  const CalibrationResult r = Calibrated(Small(false), 0);
  EXPECT_EQ(r.bootstrap.replicates, 0);
  EXPECT_TRUE(r.bootstrap.rows.empty());
  EXPECT_EQ(ReportMarkdown(r).find("parametric bootstrap"), std::string::npos);
}

TEST(Bootstrap, EstimatesTheRecordingsProtocolAndNoise) {
  SimulationOptions sim = Small(true);
  sim.subjects = 2;
  sim.sets = 3;
  sim.blink_probability = 0.5;
  absl::StatusOr<Recordings> recordings = Simulate(DefaultModelTables(), sim);
  ASSERT_TRUE(recordings.ok());
  absl::StatusOr<CalibrationResult> r =
      CalibrateRecordings(*recordings, CalibrationOptions());
  ASSERT_TRUE(r.ok()) << r.status();
  const SimulationOptions got = EstimateSimulation(*recordings, *r);
  std::printf(
      "estimated: eye %.4f px, markers %.3g m, blinks %.2f (%.3f-%.3f s), "
      "variation %.4f, lead-in %.4f s, tail %.4f s\n",
      got.eye_noise_px, got.marker_noise_m, got.blink_probability,
      got.blink_min_s, got.blink_max_s, got.parameter_variation, got.lead_in_s,
      got.tail_s);
  EXPECT_EQ(got.subjects, 2);
  EXPECT_EQ(got.sets, 3);
  EXPECT_EQ(got.angles_deg, sim.angles_deg);
  EXPECT_EQ(got.display_times_s, sim.display_times_s);
  EXPECT_NEAR(got.eye_rate_hz, 60.0, 0.5);
  EXPECT_NEAR(got.head_rate_hz, 120.0, 1.0);
  EXPECT_NEAR(got.lead_in_s, 0.25, 1.0 / 60);
  EXPECT_NEAR(got.tail_s, 0.3, 0.05);
  // Measured: 0.1036 px, 0.102 mm, blinks in 0.54 of the trials lasting
  // 0.100-0.200 s, variation 0.0529.
  EXPECT_NEAR(got.eye_noise_px, 0.1, 0.01);
  EXPECT_NEAR(got.marker_noise_m, 1e-4, 1e-5);
  EXPECT_NEAR(got.blink_probability, 0.5, 0.15);
  EXPECT_GE(got.blink_min_s, 0.1 - 1.0 / 60);
  EXPECT_LE(got.blink_max_s, 0.2 + 1.0 / 60);
  EXPECT_NEAR(got.parameter_variation, 0.05, 0.025);
}

TEST(Bootstrap, NoiselessModelHasNoBiasToSpeakOf) {
  const CalibrationResult r = Calibrated(Small(false), 2);
  const BootstrapSummary& b = r.bootstrap;
  EXPECT_EQ(b.replicates, 2);
  EXPECT_EQ(b.completed, 2);
  ASSERT_EQ(b.rows.size(), 2u);
  EXPECT_EQ(b.simulation.eye_noise_px, 0.0);
  for (const RowBootstrap& row : b.rows) {
    for (int k = 0; k < kParameterCount; ++k) {
      // Frames or degrees.
      EXPECT_LE(std::fabs(row.bias.*kParameterMembers<double>[k]), 0.1)
          << kParameterNames[k] << " at " << row.display_time_s;
    }
  }
}

TEST(Bootstrap, NoisyRecordingsShowASpreadAndTheSameSeedTheSameFigures) {
  const CalibrationResult a = Calibrated(Small(true), 3, 7);
  const CalibrationResult again = Calibrated(Small(true), 3, 7);
  const CalibrationResult other = Calibrated(Small(true), 3, 8);
  ASSERT_EQ(a.bootstrap.completed, 3);
  ASSERT_EQ(a.bootstrap.rows.size(), 2u);
  ASSERT_EQ(other.bootstrap.rows.size(), 2u);
  bool differs = false;
  for (size_t i = 0; i < 2; ++i) {
    for (int k = 0; k < kParameterCount; ++k) {
      const auto m = kParameterMembers<double>[k];
      EXPECT_EQ(a.bootstrap.rows[i].bias.*m, again.bootstrap.rows[i].bias.*m);
      EXPECT_EQ(a.bootstrap.rows[i].spread.*m,
                again.bootstrap.rows[i].spread.*m);
      EXPECT_GT(a.bootstrap.rows[i].spread.*m, 0.0) << kParameterNames[k];
      differs |= a.bootstrap.rows[i].bias.*m != other.bootstrap.rows[i].bias.*m;
    }
  }
  EXPECT_TRUE(differs);
  const std::string report = ReportMarkdown(a);
  EXPECT_NE(report.find("3 of 3 replicates (seed 7)"), std::string::npos)
      << report;
  EXPECT_NE(report.find(" ± "), std::string::npos);
}

}  // namespace
}  // namespace headeye::calibration
