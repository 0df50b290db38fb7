// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// headeye_calibration_round_trip: simulates recordings from the paper's
// model, calibrates them and prints how far the recovered model is from the
// paper's (per parameter, per shape constant, and in the synthesized
// clips), as the Markdown tables docs/calibration.md quotes. With
// --recordings the recordings go through files (written, then read back
// exactly as `headeye calibrate` reads them); --report writes the
// calibration report. Example, the paper's full protocol with noise:
//
//   headeye_calibration_round_trip --eye_noise_px=0.1
//       --marker_noise_m=0.0001 --blink_probability=0.2
//       --parameter_variation=0.05 --recordings=/tmp/rec --report=/tmp/rep

#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "absl/flags/flag.h"
#include "absl/flags/parse.h"
#include "absl/strings/str_format.h"
#include "headeye/calibration/calibrate.h"
#include "headeye/calibration/compare.h"
#include "headeye/calibration/report.h"
#include "headeye/calibration/simulate.h"

ABSL_FLAG(uint64_t, seed, 1, "simulation seed");
ABSL_FLAG(int, subjects, 9, "subjects");
ABSL_FLAG(int, sets, 10, "sets per subject");
ABSL_FLAG(double, eye_noise_px, 0.0, "eye tracker noise, pixels (SD)");
ABSL_FLAG(double, marker_noise_m, 0.0, "marker noise, metres (SD)");
ABSL_FLAG(double, blink_probability, 0.0, "probability of a blink per trial");
ABSL_FLAG(double, parameter_variation, 0.0,
          "relative SD of the eight parameters per trial");
ABSL_FLAG(int, head_reverse_min_run_samples, 1,
          "calibration option head_reverse_min_run_samples");
ABSL_FLAG(bool, boundary_before_run, false,
          "calibration option boundary_before_run");
ABSL_FLAG(std::string, method, "trajectory",
          "calibration option method: trajectory or paper");
ABSL_FLAG(std::string, recordings, "",
          "write the recordings here and calibrate from the files");
ABSL_FLAG(std::string, report, "", "write the calibration report here");

namespace {

using headeye::kParameterCount;
using headeye::kParameterNames;
namespace cal = headeye::calibration;

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since)
      .count();
}

int Run() {
  const headeye::ModelTables& paper = headeye::DefaultModelTables();
  cal::SimulationOptions sim;
  sim.seed = absl::GetFlag(FLAGS_seed);
  sim.subjects = absl::GetFlag(FLAGS_subjects);
  sim.sets = absl::GetFlag(FLAGS_sets);
  sim.eye_noise_px = absl::GetFlag(FLAGS_eye_noise_px);
  sim.marker_noise_m = absl::GetFlag(FLAGS_marker_noise_m);
  sim.blink_probability = absl::GetFlag(FLAGS_blink_probability);
  sim.parameter_variation = absl::GetFlag(FLAGS_parameter_variation);
  cal::CalibrationOptions options;
  options.head_reverse_min_run_samples =
      absl::GetFlag(FLAGS_head_reverse_min_run_samples);
  options.boundary_before_run = absl::GetFlag(FLAGS_boundary_before_run);
  options.bootstrap_replicates = 0;
  if (absl::StatusOr<cal::CalibrationMethod> method =
          cal::ParseMethod(absl::GetFlag(FLAGS_method));
      method.ok()) {
    options.method = *method;
  } else {
    std::fprintf(stderr, "--method: %s\n",
                 std::string(method.status().message()).c_str());
    return 2;
  }

  const auto start = std::chrono::steady_clock::now();
  absl::StatusOr<cal::CalibrationResult> result;
  const std::string dir = absl::GetFlag(FLAGS_recordings);
  if (dir.empty()) {
    absl::StatusOr<cal::Recordings> recordings = cal::Simulate(paper, sim);
    if (!recordings.ok()) {
      std::fprintf(stderr, "%s\n", recordings.status().ToString().c_str());
      return 1;
    }
    std::printf("simulated %zu trials in %.2f s\n", recordings->trials.size(),
                Seconds(start));
    const auto analyse = std::chrono::steady_clock::now();
    result = cal::CalibrateRecordings(*recordings, options);
    std::printf("calibrated in %.2f s\n", Seconds(analyse));
  } else {
    if (absl::Status s = cal::SimulateRecordings(paper, sim, dir); !s.ok()) {
      std::fprintf(stderr, "%s\n", s.ToString().c_str());
      return 1;
    }
    std::printf("simulated and wrote %s in %.2f s\n", dir.c_str(),
                Seconds(start));
    const auto analyse = std::chrono::steady_clock::now();
    result = cal::Calibrate(dir, options);
    std::printf("read and calibrated in %.2f s\n", Seconds(analyse));
  }
  if (!result.ok()) {
    std::fprintf(stderr, "%s\n", result.status().ToString().c_str());
    return 1;
  }
  std::printf("%zu trials, %d used, %d left out\n\n", result->trials.size(),
              result->trials_used, result->trials_left_out);
  if (const std::string report = absl::GetFlag(FLAGS_report); !report.empty()) {
    // The paper's lines dashed over the recovered ones.
    if (absl::Status s = cal::WriteReport(*result, report, &paper); !s.ok()) {
      std::fprintf(stderr, "%s\n", s.ToString().c_str());
      return 1;
    }
  }

  absl::StatusOr<cal::TableDifferences> diff =
      cal::CompareTables(result->tables, paper);
  if (!diff.ok()) {
    std::fprintf(stderr, "%s\n", diff.status().ToString().c_str());
    return 1;
  }
  std::printf(
      "| parameter | max |slope diff| | max |intercept diff| | max |line "
      "diff| over A in [10, 90] |\n|---|---|---|---|\n");
  for (int k = 0; k < kParameterCount; ++k) {
    const cal::LineDifference& w = diff->worst[k];
    std::printf("| %s | %.3f | %.2f | %.2f |\n", kParameterNames[k],
                std::abs(w.slope), std::abs(w.intercept), w.max_abs);
  }
  std::printf("\nper row, line diff at A = 10 and 90 ... max:\n");
  for (size_t i = 0; i < diff->rows.size(); ++i) {
    std::printf("T = %.1f:", paper.rows[i].display_time_s);
    for (int k = 0; k < kParameterCount; ++k) {
      std::printf(" %s %+.2f/%+.2f", kParameterNames[k], diff->rows[i][k].slope,
                  diff->rows[i][k].intercept);
    }
    std::printf("\n");
  }
  const char* shape_names[] = {"a^E_2", "b^E_2", "a^E_3",
                               "b^E_3", "a^H_2", "b^H_2"};
  const headeye::ModelTables& got = result->tables;
  const double recovered[] = {
      got.eye_saccade_shape.a,   got.eye_saccade_shape.b,
      got.eye_vor_shape.a,       got.eye_vor_shape.b,
      got.head_movement_shape.a, got.head_movement_shape.b};
  std::printf(
      "\n| shape constant | paper | recovered | diff |\n|---|---|---|---|\n");
  for (int i = 0; i < 6; ++i) {
    std::printf("| %s | %.2f | %.3f | %+.3f |\n", shape_names[i],
                recovered[i] - diff->shapes[i], recovered[i], diff->shapes[i]);
  }

  std::vector<double> angles;
  for (int x = -90; x <= 90; x += 5) angles.push_back(x);
  const std::vector<double> times = {0.5, 0.75, 1.0, 1.25, 1.5, 1.75, 2.0};
  for (headeye::SynthesisMode mode :
       {headeye::SynthesisMode::kPaper, headeye::SynthesisMode::kGazeLocked}) {
    absl::StatusOr<cal::ClipDifference> clips =
        cal::CompareClips(got, paper, mode, angles, times, 120.0);
    if (!clips.ok()) {
      std::fprintf(stderr, "%s\n", clips.status().ToString().c_str());
      return 1;
    }
    std::printf(
        "\nclips %s: max |diff| head %.2f, eye %.2f, gaze %.2f deg (gaze worst "
        "at X = %g, T = %g, t = %.3f s); at the end head %.2f, eye %.2f, "
        "gaze %.2f deg\n",
        std::string(headeye::SynthesisModeName(mode)).c_str(), clips->head_deg,
        clips->eye_deg, clips->gaze_deg, clips->worst_angle_deg,
        clips->worst_display_time_s, clips->worst_time_s, clips->final_head_deg,
        clips->final_eye_deg, clips->final_gaze_deg);
  }
  std::printf("\nrecovered tables:\n%s",
              cal::TablesMarkdown(result->tables).c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  absl::ParseCommandLine(argc, argv);
  return Run();
}
