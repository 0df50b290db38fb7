// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// From trials to tables: bad options, left-out trials and display times,
// then the per-angle means, the lines and the shape constants recomputed
// from the per-trial results by other formulas, any set of display times,
// the units, the model file's provenance and progress.

#include "headeye/calibration/calibrate.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include "gtest/gtest.h"
#include "headeye/calibration/simulate.h"
#include "proto/model_file.h"
#include "tests/support/temp_dir.h"
#include "tests/support/tolerance.h"

namespace headeye::calibration {
namespace {

using ::headeye::testing::Near;

SimulationOptions Protocol(std::vector<double> times) {
  SimulationOptions o;
  o.subjects = 2;
  o.sets = 1;
  o.angles_deg = {-80, -50, -20, 0, 20, 50, 80};
  o.display_times_s = std::move(times);
  return o;
}

Recordings Simulated(const SimulationOptions& o) {
  absl::StatusOr<Recordings> r = Simulate(DefaultModelTables(), o);
  EXPECT_TRUE(r.ok()) << r.status();
  return r.ok() ? *std::move(r) : Recordings();
}

void ExpectBadOption(void (*edit)(CalibrationOptions&), const char* field) {
  CalibrationOptions o;
  edit(o);
  const absl::Status s = ValidateCalibrationOptions(o);
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument) << field;
  EXPECT_NE(s.message().find(field), std::string::npos) << s;
  EXPECT_EQ(CalibrateRecordings(Recordings(), o).status().code(),
            absl::StatusCode::kInvalidArgument);
}

TEST(CalibrationOptionsErrors, EachFieldOutOfRange) {
  ExpectBadOption([](CalibrationOptions& o) { o.image_width_px = 0; },
                  "image_width_px");
  ExpectBadOption([](CalibrationOptions& o) { o.angle_of_view_deg = 0; },
                  "angle_of_view_deg");
  ExpectBadOption([](CalibrationOptions& o) { o.angle_of_view_deg = 180; },
                  "angle_of_view_deg");
  ExpectBadOption([](CalibrationOptions& o) { o.saccade_min_change_deg = -1; },
                  "saccade_min_change_deg");
  ExpectBadOption(
      [](CalibrationOptions& o) { o.fixation_max_change_deg = NAN; },
      "fixation_max_change_deg");
  ExpectBadOption(
      [](CalibrationOptions& o) { o.head_min_change_deg = INFINITY; },
      "head_min_change_deg");
  ExpectBadOption([](CalibrationOptions& o) { o.saccade_min_run_samples = 0; },
                  "saccade_min_run_samples");
  ExpectBadOption([](CalibrationOptions& o) { o.vor_min_run_samples = -2; },
                  "vor_min_run_samples");
  ExpectBadOption([](CalibrationOptions& o) { o.fixation_min_run_samples = 0; },
                  "fixation_min_run_samples");
  ExpectBadOption([](CalibrationOptions& o) { o.head_min_run_samples = 0; },
                  "head_min_run_samples");
  ExpectBadOption(
      [](CalibrationOptions& o) { o.head_reverse_min_run_samples = 0; },
      "head_reverse_min_run_samples");
  ExpectBadOption([](CalibrationOptions& o) { o.fit_max_iterations = 0; },
                  "fit_max_iterations");
  ExpectBadOption([](CalibrationOptions& o) { o.table_fps = 0; }, "table_fps");
  ExpectBadOption(
      [](CalibrationOptions& o) { o.oculomotor_range_deg = INFINITY; },
      "oculomotor_range_deg");
}

TEST(CalibrateErrors, NothingUsableSaysWhy) {
  SimulationOptions o = Protocol({1.0});
  o.angles_deg = {0};
  absl::StatusOr<CalibrationResult> r =
      CalibrateRecordings(Simulated(o), CalibrationOptions());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_NE(r.status().message().find("2 x target angle is 0"),
            std::string::npos)
      << r.status();
}

TEST(CalibrateErrors, ReadErrorsNameTheFile) {
  const headeye::testing::TempDir tmp;
  ASSERT_TRUE(tmp.ok());
  const std::filesystem::path dir =
      std::filesystem::path(tmp.path()) / "calibrate-bad";
  ASSERT_TRUE(WriteRecordings(Simulated(Protocol({1.0})), dir.string()).ok());
  std::ofstream(dir / "eye.csv", std::ios::app) << "nobody,9,0,1\n";
  absl::StatusOr<CalibrationResult> r =
      Calibrate(dir.string(), CalibrationOptions());
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("eye.csv line"), std::string::npos);
  EXPECT_NE(r.status().message().find("unknown trial 'nobody'"),
            std::string::npos);
}

TEST(Calibrate, LeftOutTrialsAreReportedNotDropped) {
  Recordings recordings = Simulated(Protocol({0.5, 2.0}));
  // One more trial no analysis can use: every eye sample a blink.
  TrialRecording blind = recordings.trials[1];
  blind.info.id = "blind";
  for (EyeSample& s : blind.eye) s.valid = false;
  recordings.trials.push_back(blind);
  absl::StatusOr<CalibrationResult> r =
      CalibrateRecordings(recordings, CalibrationOptions());
  ASSERT_TRUE(r.ok()) << r.status();
  ASSERT_EQ(r->trials.size(), recordings.trials.size());
  int left_out = 0;
  for (size_t i = 0; i < r->trials.size(); ++i) {
    const TrialAnalysis& t = r->trials[i];
    EXPECT_EQ(t.info.id, recordings.trials[i].info.id);
    const bool expected_out = t.info.angle_deg == 0 || t.info.id == "blind";
    EXPECT_EQ(t.used, !expected_out) << t.info.id << ": " << t.reason;
    EXPECT_EQ(t.reason.empty(), t.used) << t.info.id;
    left_out += !t.used;
  }
  // 2 subjects x 2 display times at X = 0, and the blind trial.
  EXPECT_EQ(left_out, 5);
  EXPECT_EQ(r->trials_left_out, 5);
  EXPECT_EQ(r->trials_used, static_cast<int>(recordings.trials.size()) - 5);
  EXPECT_EQ(r->trials.back().reason, "no valid eye samples (all blinks)");
}

TEST(Calibrate, TrialThatCannotBeSegmentedIsReportedWithItsReason) {
  const headeye::testing::TempDir tmp;
  ASSERT_TRUE(tmp.ok());
  const std::filesystem::path dir =
      std::filesystem::path(tmp.path()) / "calibrate-unsegmentable";
  Recordings recordings = Simulated(Protocol({1.0}));
  // A trial toward +50 whose eye never moves: no saccade to find.
  TrialRecording still = recordings.trials[5];
  ASSERT_EQ(still.info.angle_deg, 50);
  still.info.id = "still";
  for (EyeSample& s : still.eye) s.x_px = 0.0;
  recordings.trials.push_back(still);
  ASSERT_TRUE(WriteRecordings(recordings, dir.string()).ok());
  absl::StatusOr<CalibrationResult> r =
      Calibrate(dir.string(), CalibrationOptions());
  ASSERT_TRUE(r.ok()) << r.status();
  const TrialAnalysis& t = r->trials.back();
  EXPECT_EQ(t.info.id, "still");
  EXPECT_FALSE(t.used);
  EXPECT_EQ(t.reason_kind, "no saccade found");
  EXPECT_EQ(t.reason,
            "no saccade found: no run of 3 eye samples from t = 0 on, each "
            "changing by at least 0.3 deg");
  // Left out, not dropped: counted, and the model is that of the others.
  EXPECT_EQ(r->trials_left_out, 2 + 1);
  absl::StatusOr<CalibrationResult> without =
      CalibrateRecordings(Simulated(Protocol({1.0})), CalibrationOptions());
  ASSERT_TRUE(without.ok());
  EXPECT_EQ(r->tables.rows[0].fits.eye_saccade_angle.intercept,
            without->tables.rows[0].fits.eye_saccade_angle.intercept);
}

TEST(Calibrate, AnySetOfDisplayTimes) {
  absl::StatusOr<CalibrationResult> r = CalibrateRecordings(
      Simulated(Protocol({3.0, 0.7, 1.3})), CalibrationOptions());
  ASSERT_TRUE(r.ok()) << r.status();
  ASSERT_EQ(r->tables.rows.size(), 3u);
  EXPECT_EQ(r->tables.rows[0].display_time_s, 0.7);
  EXPECT_EQ(r->tables.rows[1].display_time_s, 1.3);
  EXPECT_EQ(r->tables.rows[2].display_time_s, 3.0);
  EXPECT_TRUE(ValidateModelTables(r->tables).ok());
}

TEST(Calibrate, DisplayTimeWithOneAngleGivesNoRow) {
  Recordings recordings = Simulated(Protocol({1.0}));
  SimulationOptions lone = Protocol({0.9});
  lone.angles_deg = {30, -30};
  Recordings extra = Simulated(lone);
  for (TrialRecording& t : extra.trials) {
    t.info.id += "-lone";
    recordings.trials.push_back(std::move(t));
  }
  absl::StatusOr<CalibrationResult> r =
      CalibrateRecordings(recordings, CalibrationOptions());
  ASSERT_TRUE(r.ok()) << r.status();
  ASSERT_EQ(r->display_times.size(), 2u);
  const DisplayTimeSummary& lone_time = r->display_times[0];
  EXPECT_EQ(lone_time.display_time_s, 0.9);
  EXPECT_FALSE(lone_time.has_row);
  EXPECT_EQ(lone_time.angles.size(), 1u);
  EXPECT_NE(lone_time.no_row_reason.find("a line needs at least 2"),
            std::string::npos);
  ASSERT_EQ(r->tables.rows.size(), 1u);
  EXPECT_EQ(r->tables.rows[0].display_time_s, 1.0);
}

TEST(Calibrate, MeansLinesAndShapesFollowFromTheTrials) {
  SimulationOptions o = Protocol({0.5, 1.5});
  o.parameter_variation = 0.1;  // So that trials at one angle differ.
  o.sets = 2;
  // Table 3 as the trials' averages is the paper's method; the trajectory
  // method fits one shape for all trials (trajectory_test.cc).
  CalibrationOptions paper;
  paper.method = CalibrationMethod::kPaper;
  absl::StatusOr<CalibrationResult> r =
      CalibrateRecordings(Simulated(o), paper);
  ASSERT_TRUE(r.ok()) << r.status();
  ASSERT_EQ(r->display_times.size(), 2u);
  for (const DisplayTimeSummary& d : r->display_times) {
    // Means per |X| over the used trials, both sides together.
    std::map<double, std::vector<const TrialAnalysis*>> groups;
    for (const TrialAnalysis& t : r->trials) {
      if (t.used && t.info.display_time_s == d.display_time_s) {
        groups[std::fabs(t.info.angle_deg)].push_back(&t);
      }
    }
    ASSERT_EQ(d.angles.size(), groups.size());
    ASSERT_EQ(groups.size(), 3u);  // 20, 50, 80.
    for (int k = 0; k < kParameterCount; ++k) {
      const auto member = kParameterMembers<double>[k];
      double sx = 0, sy = 0, sxx = 0, sxy = 0;
      size_t i = 0;
      for (const auto& [angle, group] : groups) {
        double sum = 0;
        for (const TrialAnalysis* t : group) sum += t->parameters.*member;
        const double mean = sum / group.size();
        EXPECT_EQ(d.angles[i].abs_angle_deg, angle);
        EXPECT_EQ(d.angles[i].trials, static_cast<int>(group.size()));
        EXPECT_TRUE(Near(d.angles[i].mean.*member, mean, 1e-9));
        sx += angle;
        sy += mean;
        sxx += angle * angle;
        sxy += angle * mean;
        ++i;
      }
      // The normal equations' closed form.
      const double n = static_cast<double>(groups.size());
      const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
      const double intercept = (sy - slope * sx) / n;
      const LinearFit& fit = d.row.fits.*kParameterMembers<LinearFit>[k];
      EXPECT_TRUE(Near(fit.slope, slope, 1e-9, kParameterNames[k]));
      EXPECT_TRUE(Near(fit.intercept, intercept, 1e-7, kParameterNames[k]));
    }
  }
  // Table 3: averages over every used trial of every display time.
  double a = 0, b = 0;
  int n = 0;
  for (const TrialAnalysis& t : r->trials) {
    if (!t.used) continue;
    a += t.head_movement_fit.shape.a;
    b += t.head_movement_fit.shape.b;
    ++n;
  }
  EXPECT_TRUE(Near(r->tables.head_movement_shape.a, a / n, 1e-12));
  EXPECT_TRUE(Near(r->tables.head_movement_shape.b, b / n, 1e-12));
}

TEST(Calibrate, DurationsAreInFramesAtTableFps) {
  const Recordings recordings = Simulated(Protocol({1.0}));
  CalibrationOptions at60;
  at60.table_fps = 60;
  absl::StatusOr<CalibrationResult> r30 =
      CalibrateRecordings(recordings, CalibrationOptions());
  absl::StatusOr<CalibrationResult> r60 = CalibrateRecordings(recordings, at60);
  ASSERT_TRUE(r30.ok() && r60.ok());
  const ParameterSet<LinearFit>& f30 = r30->tables.rows[0].fits;
  const ParameterSet<LinearFit>& f60 = r60->tables.rows[0].fits;
  // Doubling is exact in binary, so twice the frame rate is exactly twice
  // the frames; angles do not change.
  EXPECT_EQ(f60.eye_latency.intercept, 2 * f30.eye_latency.intercept);
  EXPECT_EQ(f60.head_movement_duration.slope,
            2 * f30.head_movement_duration.slope);
  EXPECT_EQ(f60.eye_saccade_angle.intercept, f30.eye_saccade_angle.intercept);
  EXPECT_EQ(r60->tables.table_fps, 60.0);
}

TEST(Calibrate, ModelFileCarriesTheProvenance) {
  const headeye::testing::TempDir tmp;
  ASSERT_TRUE(tmp.ok());
  const std::filesystem::path dir =
      std::filesystem::path(tmp.path()) / "calibrate-provenance";
  ASSERT_TRUE(
      WriteRecordings(Simulated(Protocol({0.5, 1.0})), dir.string()).ok());
  CalibrationOptions options;
  options.head_min_run_samples = 20;
  absl::StatusOr<CalibrationResult> r = Calibrate(dir.string(), options);
  ASSERT_TRUE(r.ok()) << r.status();
  ASSERT_EQ(r->digest.sha256.size(), 64u);
  const v1::ModelFile file = CalibratedModelFile(*r, "lab", "two subjects");
  absl::StatusOr<ModelTables> tables = ModelTablesFromFile(file);
  ASSERT_TRUE(tables.ok()) << tables.status();
  EXPECT_EQ(tables->rows[1].fits.eye_vor_angle.intercept,
            r->tables.rows[1].fits.eye_vor_angle.intercept);
  EXPECT_EQ(file.name(), "lab");
  const v1::ModelFileProvenance& p = file.provenance();
  EXPECT_EQ(p.source(), "calibration");
  EXPECT_EQ(p.recordings_sha256(), r->digest.sha256);
  ASSERT_EQ(p.recording_files_size(), 3);
  EXPECT_EQ(p.recording_files(0).file(), "eye.csv");
  EXPECT_EQ(p.recording_files(0).size_bytes(),
            std::filesystem::file_size(dir / "eye.csv"));
  EXPECT_EQ(p.options().head_min_run_samples(), 20u);
  EXPECT_EQ(p.options().angle_of_view_deg(), 121.0);
  EXPECT_EQ(p.trials().total(), 2u * 2 * 7);
  EXPECT_EQ(p.trials().left_out(), 4u);
  ASSERT_EQ(p.row_trials_size(), 2);
  EXPECT_EQ(p.row_trials(1).display_time_s(), 1.0);
  EXPECT_EQ(p.row_trials(1).used(), 12u);
  EXPECT_EQ(p.row_trials(1).angles(), 3u);
  // And it saves and loads like any model file.
  const std::string path = (dir / "model.json").string();
  ASSERT_TRUE(SaveModelFile(path, file).ok());
  absl::StatusOr<LoadedModel> loaded = LoadModelFile(path);
  ASSERT_TRUE(loaded.ok()) << loaded.status();
  EXPECT_EQ(loaded->file.provenance().recordings_sha256(), r->digest.sha256);
}

TEST(Calibrate, ProgressGoesThroughReadingThenAnalysing) {
  const headeye::testing::TempDir tmp;
  ASSERT_TRUE(tmp.ok());
  const std::filesystem::path dir =
      std::filesystem::path(tmp.path()) / "calibrate-progress";
  const Recordings recordings = Simulated(Protocol({1.0}));
  ASSERT_TRUE(WriteRecordings(recordings, dir.string()).ok());
  std::vector<Progress> calls;
  absl::StatusOr<CalibrationResult> r =
      Calibrate(dir.string(), CalibrationOptions(),
                [&calls](const Progress& p) { calls.push_back(p); });
  ASSERT_TRUE(r.ok());
  ASSERT_GE(calls.size(), 4u);
  EXPECT_EQ(calls.front().stage, Stage::kReading);
  EXPECT_EQ(calls.back().stage, Stage::kAnalysing);
  EXPECT_EQ(calls.back().done, recordings.trials.size());
  EXPECT_EQ(StageName(Stage::kAnalysing), "analysing");
}

}  // namespace
}  // namespace headeye::calibration
