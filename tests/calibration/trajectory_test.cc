// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// The trajectory method, the default: recordings simulated from the paper's
// model (3 subjects x 2 sets x every angle and display time) must give the
// model back, every parameter at every |X| = 10..90 and every display time
// within max(1 frame, 5 %) for durations and max(1 degree, 5 %) for angles
// without noise, and within max(1.5 frames, 10 %) and max(2 degrees, 10 %)
// with the simulator's noisy preset. The paper's method, still selectable,
// gives the figures it always gave on the same recordings.

#include "headeye/calibration/trajectory.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "gtest/gtest.h"
#include "headeye/calibration/calibrate.h"
#include "headeye/calibration/options.h"
#include "headeye/calibration/simulate.h"
#include "headeye/model/plan.h"
#include "model/internal/parameters.h"

namespace headeye::calibration {
namespace {

TEST(MethodErrors, UnknownNameIsRefusedNamingTheChoices) {
  for (const char* name : {"", "Paper", "trajectory ", "segmentation"}) {
    absl::StatusOr<CalibrationMethod> m = ParseMethod(name);
    ASSERT_FALSE(m.ok()) << name;
    EXPECT_EQ(m.status().code(), absl::StatusCode::kInvalidArgument);
    EXPECT_NE(m.status().message().find("method must be trajectory or paper"),
              std::string::npos)
        << m.status();
  }
}

TEST(MethodErrors, OutOfRangeOptionsNameTheField) {
  CalibrationOptions o;
  o.method = static_cast<CalibrationMethod>(7);
  absl::Status s = ValidateCalibrationOptions(o);
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("method"), std::string::npos) << s;
  for (int replicates : {-1, 1001}) {
    CalibrationOptions b;
    b.bootstrap_replicates = replicates;
    s = ValidateCalibrationOptions(b);
    EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
    EXPECT_NE(s.message().find("bootstrap_replicates must be an integer in "
                               "[0, 1000]"),
              std::string::npos)
        << s;
  }
}

TEST(MethodErrors, NamesRoundTrip) {
  for (CalibrationMethod m :
       {CalibrationMethod::kTrajectory, CalibrationMethod::kPaper}) {
    absl::StatusOr<CalibrationMethod> parsed = ParseMethod(MethodName(m));
    ASSERT_TRUE(parsed.ok());
    EXPECT_EQ(*parsed, m);
  }
  EXPECT_EQ(CalibrationOptions().method, CalibrationMethod::kTrajectory);
}

SimulationOptions Protocol(bool noisy) {
  SimulationOptions o;
  o.subjects = 3;
  o.sets = 2;
  if (noisy) {  // The simulator's noisy preset (headeye simulate --noise).
    o.eye_noise_px = 0.1;
    o.marker_noise_m = 1e-4;
    o.blink_probability = 0.2;
    o.parameter_variation = 0.05;
  }
  return o;
}

struct Worst {
  // Largest |recovered - true| / allowed over parameters, rows and angles.
  double ratio = 0.0;
  std::string where;
};

// Checks every parameter of `got` against the paper's at |X| = 10..90 and
// each row: durations within max(frames, fraction * |true|), angles within
// max(degrees, fraction * |true|).
Worst ExpectWithin(const ModelTables& got, double frames, double degrees,
                   double fraction) {
  const ModelTables& paper = DefaultModelTables();
  Worst worst;
  EXPECT_EQ(got.rows.size(), paper.rows.size());
  for (const DisplayTimeRow& row : paper.rows) {
    const double t = row.display_time_s;
    for (int a = 10; a <= 90; a += 10) {
      const ParameterSet<double> want = EvaluateParameters(paper, a, t);
      const ParameterSet<double> have = EvaluateParameters(got, a, t);
      for (int k = 0; k < kParameterCount; ++k) {
        const auto member = kParameterMembers<double>[k];
        const bool angle = k == 3 || k == 4 || k == 7;
        const double allowed = std::max(angle ? degrees : frames,
                                        fraction * std::fabs(want.*member));
        const double error = std::fabs(have.*member - want.*member);
        EXPECT_LE(error, allowed)
            << kParameterNames[k] << " at |X| = " << a << ", T = " << t << ": "
            << have.*member << " vs " << want.*member;
        if (error / allowed > worst.ratio) {
          worst.ratio = error / allowed;
          char buffer[160];
          std::snprintf(buffer, sizeof buffer,
                        "%s at |X| = %d, T = %g: %.3f vs %.3f",
                        kParameterNames[k], a, t, have.*member, want.*member);
          worst.where = buffer;
        }
      }
    }
  }
  return worst;
}

CalibrationResult CalibrateSimulated(bool noisy,
                                     const CalibrationOptions& options) {
  absl::StatusOr<Recordings> recordings =
      Simulate(DefaultModelTables(), Protocol(noisy));
  EXPECT_TRUE(recordings.ok()) << recordings.status();
  absl::StatusOr<CalibrationResult> result =
      CalibrateRecordings(*recordings, options);
  EXPECT_TRUE(result.ok()) << result.status();
  return result.ok() ? *std::move(result) : CalibrationResult();
}

TEST(Trajectory, NoiselessRecordingsGiveThePapersModelBack) {
  const CalibrationResult r = CalibrateSimulated(false, CalibrationOptions());
  // Every trial but X = 0 (3 subjects x 2 sets x 4 display times).
  EXPECT_EQ(r.trials_left_out, 3 * 2 * 4);
  const Worst w = ExpectWithin(r.tables, 1.0, 1.0, 0.05);
  std::printf("noiseless: worst %.3f of the tolerance (%s)\n", w.ratio,
              w.where.c_str());
  // The shapes come back too (measured within 0.001).
  const ModelTables& paper = DefaultModelTables();
  EXPECT_NEAR(r.tables.eye_saccade_shape.a, paper.eye_saccade_shape.a, 0.01);
  EXPECT_NEAR(r.tables.eye_saccade_shape.b, paper.eye_saccade_shape.b, 0.01);
  EXPECT_NEAR(r.tables.eye_vor_shape.a, paper.eye_vor_shape.a, 0.01);
  EXPECT_NEAR(r.tables.eye_vor_shape.b, paper.eye_vor_shape.b, 0.01);
  EXPECT_NEAR(r.tables.head_movement_shape.a, paper.head_movement_shape.a,
              0.01);
  EXPECT_NEAR(r.tables.head_movement_shape.b, paper.head_movement_shape.b,
              0.01);
}

TEST(Trajectory, NoisyRecordingsGiveThePapersModelBack) {
  const CalibrationResult r = CalibrateSimulated(true, CalibrationOptions());
  const Worst w = ExpectWithin(r.tables, 1.5, 2.0, 0.10);
  std::printf("noisy: worst %.3f of the tolerance (%s); %d trials used\n",
              w.ratio, w.where.c_str(), r.trials_used);
  const ModelTables& paper = DefaultModelTables();
  EXPECT_NEAR(r.tables.eye_saccade_shape.a, paper.eye_saccade_shape.a, 0.05);
  EXPECT_NEAR(r.tables.eye_saccade_shape.b, paper.eye_saccade_shape.b, 0.02);
  EXPECT_NEAR(r.tables.eye_vor_shape.a, paper.eye_vor_shape.a, 0.05);
  EXPECT_NEAR(r.tables.eye_vor_shape.b, paper.eye_vor_shape.b, 0.05);
  EXPECT_NEAR(r.tables.head_movement_shape.a, paper.head_movement_shape.a,
              0.05);
  EXPECT_NEAR(r.tables.head_movement_shape.b, paper.head_movement_shape.b,
              0.05);
}

// A recording that stops before the VOR has ended: the paper's fixation
// rule still fires (the VOR's last fifth is nearly still), but the fitted
// VOR ends after the last sample, so the trial is left out, saying why.
TEST(Trajectory, PartEndingAfterTheRecordingIsLeftOutWithTheReason) {
  SimulationOptions sim;
  sim.subjects = 1;
  sim.sets = 1;
  sim.angles_deg = {50};
  sim.display_times_s = {2.0};
  absl::StatusOr<Recordings> recordings = Simulate(DefaultModelTables(), sim);
  ASSERT_TRUE(recordings.ok());
  const ParameterSet<double> p =
      EvaluateParameters(DefaultModelTables(), 50, 2.0);
  const double fps = DefaultModelTables().table_fps;
  const double cut =
      (p.eye_latency + p.eye_saccade_duration + 0.9 * p.eye_vor_duration) / fps;
  std::vector<EyeSample>& eye = recordings->trials[0].eye;
  eye.erase(
      std::remove_if(eye.begin(), eye.end(),
                     [cut](const EyeSample& e) { return e.time_s > cut; }),
      eye.end());
  CalibrationOptions options;
  options.boundary_before_run = true;
  std::vector<TrialAnalysis> trials = {
      AnalyzeTrial(recordings->trials[0], options)};
  ASSERT_TRUE(trials[0].used) << trials[0].reason;
  absl::StatusOr<TrajectoryShapes> shapes =
      FitTrajectories(*recordings, options, &trials);
  ASSERT_TRUE(shapes.ok()) << shapes.status();
  EXPECT_FALSE(trials[0].used);
  EXPECT_EQ(trials[0].reason_kind, "VOR fit");
  EXPECT_NE(trials[0].reason.find("after the last valid eye sample"),
            std::string::npos)
      << trials[0].reason;

  // The whole recording is used, and its parameters are the model's.
  absl::StatusOr<Recordings> whole = Simulate(DefaultModelTables(), sim);
  ASSERT_TRUE(whole.ok());
  trials = {AnalyzeTrial(whole->trials[0], options)};
  ASSERT_TRUE(FitTrajectories(*whole, options, &trials).ok());
  ASSERT_TRUE(trials[0].used) << trials[0].reason;
  EXPECT_NEAR(trials[0].parameters.eye_vor_duration, p.eye_vor_duration, 0.3);
  EXPECT_NEAR(trials[0].parameters.eye_saccade_angle, p.eye_saccade_angle, 0.3);
}

TEST(Trajectory, PapersMethodIsSelectableAndKeepsItsFigures) {
  CalibrationOptions paper;
  paper.method = CalibrationMethod::kPaper;
  const CalibrationResult r = CalibrateSimulated(false, paper);
  // The paper's rules on the paper's curves: the saccade angle 18.4 degrees
  // low at 20 degrees and 0.5 s on these recordings (the first sample that
  // moved already holds a third of the jump; 29.52, what the paper's method
  // gave before the trajectory method existed, as its code is unchanged),
  // and the shapes averaged over the trials.
  const ParameterSet<double> got = EvaluateParameters(r.tables, 20, 0.5);
  const ParameterSet<double> want =
      EvaluateParameters(DefaultModelTables(), 20, 0.5);
  std::printf("paper rules at 20 deg, 0.5 s: theta^E_2 %.4f (true %.2f)\n",
              got.eye_saccade_angle, want.eye_saccade_angle);
  EXPECT_NEAR(got.eye_saccade_angle, 29.5228, 1e-4);
  EXPECT_NEAR(want.eye_saccade_angle, 47.9, 0.05);
  double b = 0.0;
  for (const TrialAnalysis& t : r.trials) {
    if (t.used) b += t.eye_saccade_fit.shape.b;
  }
  EXPECT_NEAR(r.tables.eye_saccade_shape.b, b / r.trials_used, 1e-12);

  paper.boundary_before_run = true;
  const CalibrationResult before = CalibrateSimulated(false, paper);
  const ParameterSet<double> b05 = EvaluateParameters(before.tables, 50, 0.5);
  const ParameterSet<double> t05 =
      EvaluateParameters(DefaultModelTables(), 50, 0.5);
  std::printf(
      "boundary_before_run at 50 deg, 0.5 s: theta^E_3 %.4f (true "
      "%.2f)\n",
      b05.eye_vor_angle, t05.eye_vor_angle);
  // The VOR is cut where it slows down: its angle 2.4 degrees low (15.9457,
  // as before the trajectory method).
  EXPECT_NEAR(b05.eye_vor_angle, 15.9457, 1e-4);
}

}  // namespace
}  // namespace headeye::calibration
