// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// The calibration commands of the headeye CLI: flags -> CalibrationOptions
// or SimulationOptions, the calls, progress on stderr.

#include "client/cli/calibration_commands.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/ascii.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_replace.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"
#include "headeye/calibration/calibrate.h"
#include "headeye/calibration/options.h"
#include "headeye/calibration/progress.h"
#include "headeye/calibration/report.h"
#include "headeye/calibration/simulate.h"
#include "headeye/model/tables.h"
#include "proto/model_file.h"

namespace headeye::cli {
namespace {

using calibration::CalibrationOptions;
using calibration::Progress;
using calibration::SimulationOptions;

// One option of a command: its flag (dashes) and where its value goes.
template <typename Options>
struct Option {
  const char* flag;
  std::variant<double Options::*, int Options::*, bool Options::*,
               uint64_t Options::*, std::vector<double> Options::*>
      field;
};

const std::vector<Option<CalibrationOptions>>& CalibrateOptions() {
  using O = CalibrationOptions;
  static const auto* const kOptions = new std::vector<Option<O>>{
      {"image-width-px", &O::image_width_px},
      {"angle-of-view-deg", &O::angle_of_view_deg},
      {"saccade-min-change-deg", &O::saccade_min_change_deg},
      {"saccade-min-run-samples", &O::saccade_min_run_samples},
      {"vor-min-run-samples", &O::vor_min_run_samples},
      {"fixation-max-change-deg", &O::fixation_max_change_deg},
      {"fixation-min-run-samples", &O::fixation_min_run_samples},
      {"head-min-change-deg", &O::head_min_change_deg},
      {"head-min-run-samples", &O::head_min_run_samples},
      {"head-reverse-min-run-samples", &O::head_reverse_min_run_samples},
      {"boundary-before-run", &O::boundary_before_run},
      {"fit-max-iterations", &O::fit_max_iterations},
      {"bootstrap-replicates", &O::bootstrap_replicates},
      {"bootstrap-seed", &O::bootstrap_seed},
      {"table-fps", &O::table_fps},
      {"oculomotor-range-deg", &O::oculomotor_range_deg},
  };
  return *kOptions;
}

const std::vector<Option<SimulationOptions>>& SimulateOptions() {
  using O = SimulationOptions;
  static const auto* const kOptions = new std::vector<Option<O>>{
      {"seed", &O::seed},
      {"subjects", &O::subjects},
      {"sets", &O::sets},
      {"angles", &O::angles_deg},
      {"display-times", &O::display_times_s},
      {"eye-rate-hz", &O::eye_rate_hz},
      {"head-rate-hz", &O::head_rate_hz},
      {"lead-in-s", &O::lead_in_s},
      {"tail-s", &O::tail_s},
      {"image-width-px", &O::image_width_px},
      {"angle-of-view-deg", &O::angle_of_view_deg},
      {"eye-noise-px", &O::eye_noise_px},
      {"marker-noise-m", &O::marker_noise_m},
      {"blink-probability", &O::blink_probability},
      {"blink-min-s", &O::blink_min_s},
      {"blink-max-s", &O::blink_max_s},
      {"parameter-variation", &O::parameter_variation},
      {"time-resolution-s", &O::time_resolution_s},
      {"pixel-resolution-px", &O::pixel_resolution_px},
      {"marker-resolution-m", &O::marker_resolution_m},
  };
  return *kOptions;
}

absl::Status FlagError(const std::string& flag, absl::string_view what) {
  return absl::InvalidArgumentError(absl::StrCat("--", flag, ": ", what));
}

absl::Status ParseDouble(const std::string& flag, const std::string& text,
                         double* out) {
  if (!absl::SimpleAtod(text, out) || !std::isfinite(*out)) {
    return FlagError(flag,
                     absl::StrCat("must be a finite number; got '", text, "'"));
  }
  return absl::OkStatus();
}

// Sets the field of `option` in `options` from `text`.
template <typename Options>
absl::Status Apply(const Option<Options>& option, const std::string& text,
                   Options* options) {
  const std::string flag = option.flag;
  if (auto* d = std::get_if<double Options::*>(&option.field)) {
    return ParseDouble(flag, text, &(options->**d));
  }
  if (auto* i = std::get_if<int Options::*>(&option.field)) {
    if (!absl::SimpleAtoi(text, &(options->**i))) {
      return FlagError(
          flag, absl::StrCat("must be a whole number; got '", text, "'"));
    }
    return absl::OkStatus();
  }
  if (auto* u = std::get_if<uint64_t Options::*>(&option.field)) {
    if (!absl::SimpleAtoi(text, &(options->**u))) {
      return FlagError(
          flag, absl::StrCat("must be a whole number in [0, 2^64 - 1]; got '",
                             text, "'"));
    }
    return absl::OkStatus();
  }
  if (auto* b = std::get_if<bool Options::*>(&option.field)) {
    if (!absl::SimpleAtob(text, &(options->**b))) {
      return FlagError(flag,
                       absl::StrCat("must be true or false; got '", text, "'"));
    }
    return absl::OkStatus();
  }
  auto* list = std::get_if<std::vector<double> Options::*>(&option.field);
  std::vector<double>& values = options->**list;
  values.clear();
  for (absl::string_view part : absl::StrSplit(text, ',')) {
    double value = 0;
    const std::string item(absl::StripAsciiWhitespace(part));
    if (!absl::SimpleAtod(item, &value) || !std::isfinite(value)) {
      return FlagError(flag,
                       absl::StrCat("must be a comma-separated list of numbers "
                                    "(e.g. 10,20,30); got '",
                                    text, "'"));
    }
    values.push_back(value);
  }
  return absl::OkStatus();
}

// Applies every tuning flag given to `options`; a flag that is not one of
// `command`'s options is an error naming it.
template <typename Options>
absl::Status ApplyAll(const std::vector<Option<Options>>& table,
                      const std::map<std::string, std::string>& tuning,
                      const char* command, Options* options) {
  for (const auto& [flag, text] : tuning) {
    const Option<Options>* found = nullptr;
    for (const Option<Options>& option : table) {
      if (flag == option.flag) found = &option;
    }
    if (found == nullptr) {
      return FlagError(flag, absl::StrCat("is not an option of ", command,
                                          " (see headeye --help)"));
    }
    if (absl::Status s = Apply(*found, text, options); !s.ok()) return s;
  }
  return absl::OkStatus();
}

// A validation error of the library ("calibration option
// saccade_min_run_samples must be ...") led by the flag that sets the
// option ("--saccade-min-run-samples: ...").
absl::Status LedByFlag(const absl::Status& status) {
  for (absl::string_view prefix :
       {"calibration option ", "simulation option "}) {
    absl::string_view message = status.message();
    if (!absl::ConsumePrefix(&message, prefix)) continue;
    const size_t end = message.find(' ');
    std::string field(message.substr(0, end));
    // The simulator's lists are named by their fields; the flags are
    // shorter.
    if (field == "angles_deg") field = "angles";
    if (field == "display_times_s") field = "display_times";
    return absl::Status(
        status.code(),
        absl::StrCat("--", absl::StrReplaceAll(field, {{"_", "-"}}), ": ",
                     status.message()));
  }
  return status;
}

// Draws progress on `err`: a bar redrawn in place, or one line per stage
// as it ends.
class ProgressPrinter {
 public:
  ProgressPrinter(const char* command, bool bar, std::ostream& err)
      : command_(command), bar_(bar), err_(err) {}

  void operator()(const Progress& p) {
    const std::string stage(calibration::StageName(p.stage));
    const char* unit = p.stage == calibration::Stage::kReading ? "bytes"
                       : p.stage == calibration::Stage::kBootstrapping
                           ? "replicates"
                           : "trials";
    if (bar_) {
      constexpr int kWidth = 30;
      const double fraction =
          p.total == 0 ? 1.0 : static_cast<double>(p.done) / p.total;
      const int filled = static_cast<int>(fraction * kWidth);
      err_ << "\r" << command_ << ": " << stage << " ["
           << std::string(filled, '#') << std::string(kWidth - filled, ' ')
           << "] " << p.done << "/" << p.total << " " << unit;
      if (p.done == p.total) err_ << "\n";
      err_.flush();
      return;
    }
    if (p.done == p.total) {
      err_ << command_ << ": " << stage << ": " << p.total << " " << unit
           << " done\n";
      err_.flush();
    }
  }

 private:
  const char* command_;
  const bool bar_;
  std::ostream& err_;
};

// The model file's default name: --out's file name without ".json".
std::string DefaultName(const std::string& out) {
  absl::string_view name(out);
  name = name.substr(name.find_last_of('/') + 1);
  absl::ConsumeSuffix(&name, ".json");
  return std::string(name);
}

absl::Status Calibrate(const CliOptions& cli, std::ostream& out,
                       std::ostream& err) {
  if (cli.recordings.empty()) {
    return absl::InvalidArgumentError(
        "--recordings: required (a directory holding trials.csv, eye.csv "
        "and head.csv; docs/calibration.md)");
  }
  if (cli.out.empty()) {
    return absl::InvalidArgumentError(
        "--out: required (the model file to write, e.g. MODEL.json)");
  }
  CalibrationOptions options;
  options.bootstrap_replicates = calibration::kReportBootstrapReplicates;
  // --method is the one option that is a name rather than a number.
  std::map<std::string, std::string> tuning = cli.tuning;
  if (const auto method = tuning.find("method"); method != tuning.end()) {
    absl::StatusOr<calibration::CalibrationMethod> parsed =
        calibration::ParseMethod(method->second);
    if (!parsed.ok()) return LedByFlag(parsed.status());
    options.method = *parsed;
    tuning.erase(method);
  }
  if (absl::Status s =
          ApplyAll(CalibrateOptions(), tuning, "calibrate", &options);
      !s.ok()) {
    return s;
  }
  if (absl::Status s = calibration::ValidateCalibrationOptions(options);
      !s.ok()) {
    return LedByFlag(s);
  }
  ProgressPrinter progress("calibrate", cli.progress_bar, err);
  absl::StatusOr<calibration::CalibrationResult> result =
      calibration::Calibrate(cli.recordings, options,
                             [&progress](const Progress& p) { progress(p); });
  if (!result.ok()) {
    // Malformed or missing recordings are bad input (exit 2); no usable
    // display time (FAILED_PRECONDITION) is a failure of the calibration.
    const absl::StatusCode code =
        result.status().code() == absl::StatusCode::kNotFound
            ? absl::StatusCode::kInvalidArgument
            : result.status().code();
    return absl::Status(
        code, absl::StrCat("--recordings: ", result.status().message()));
  }
  const std::string name = cli.name.empty() ? DefaultName(cli.out) : cli.name;
  const v1::ModelFile file =
      calibration::CalibratedModelFile(*result, name, cli.description);
  if (absl::Status s = SaveModelFile(cli.out, file); !s.ok()) {
    return absl::Status(s.code(), absl::StrCat("--out: ", s.message()));
  }
  if (!cli.report.empty()) {
    if (absl::Status s = calibration::WriteReport(*result, cli.report);
        !s.ok()) {
      return absl::Status(s.code(), absl::StrCat("--report: ", s.message()));
    }
  }
  absl::StatusOr<std::string> json = ModelFileToJson(file);
  out << "wrote " << cli.out << " (model '" << name << "', sha256 "
      << (json.ok() ? Sha256Hex(*json) : "?")
      << "): " << result->tables.rows.size() << " display-time rows from "
      << result->trials_used << " trials used, " << result->trials_left_out
      << " left out";
  if (!cli.report.empty()) out << "; report in " << cli.report;
  out << "\n";
  const calibration::BootstrapSummary& b = result->bootstrap;
  if (b.replicates > 0) {
    // The largest |bias| and spread over every row and parameter, by unit;
    // each entry's figures are in the report.
    double bias[2] = {0, 0}, spread[2] = {0, 0};
    for (const calibration::RowBootstrap& row : b.rows) {
      for (int k = 0; k < kParameterCount; ++k) {
        const int angle = (k == 3 || k == 4 || k == 7) ? 1 : 0;
        bias[angle] = std::max(
            bias[angle], std::fabs(row.bias.*kParameterMembers<double>[k]));
        spread[angle] =
            std::max(spread[angle], row.spread.*kParameterMembers<double>[k]);
      }
    }
    out << "bootstrap (" << calibration::MethodName(options.method)
        << " method, " << b.completed << " of " << b.replicates
        << " replicates, seed " << b.seed << "): largest |bias| "
        << absl::StrFormat("%.2f", bias[0]) << " frames, "
        << absl::StrFormat("%.2f", bias[1]) << " deg; largest spread "
        << absl::StrFormat("%.2f", spread[0]) << " frames, "
        << absl::StrFormat("%.2f", spread[1]) << " deg"
        << (cli.report.empty() ? " (--report lists every entry)"
                               : " (every entry in the report's tables.md)")
        << "\n";
  }
  out.flush();
  return absl::OkStatus();
}

absl::Status Simulate(const CliOptions& cli, std::ostream& out,
                      std::ostream& err) {
  if (cli.out.empty()) {
    return absl::InvalidArgumentError(
        "--out: required (the directory to write trials.csv, eye.csv and "
        "head.csv into)");
  }
  ModelTables tables = DefaultModelTables();
  if (!cli.model.empty() && cli.model != "paper") {
    absl::StatusOr<LoadedModel> loaded = LoadModelFile(cli.model);
    if (!loaded.ok()) {
      return absl::InvalidArgumentError(
          absl::StrCat("--model: ", loaded.status().message()));
    }
    tables = std::move(loaded->tables);
  }
  SimulationOptions options;
  if (cli.noise) {
    // docs/calibration.md's noisy protocol.
    options.eye_noise_px = 0.1;
    options.marker_noise_m = 0.0001;
    options.blink_probability = 0.2;
    options.parameter_variation = 0.05;
  }
  if (absl::Status s = ApplyAll(SimulateOptions(), cli.tuning,
                                "simulate-recordings", &options);
      !s.ok()) {
    return s;
  }
  if (absl::Status s = calibration::ValidateSimulationOptions(options);
      !s.ok()) {
    return LedByFlag(s);
  }
  ProgressPrinter progress("simulate-recordings", cli.progress_bar, err);
  absl::Status written = calibration::SimulateRecordings(
      tables, options, cli.out,
      [&progress](const Progress& p) { progress(p); });
  if (!written.ok()) {
    return absl::Status(written.code(),
                        absl::StrCat("--out: ", written.message()));
  }
  const size_t angles =
      options.angles_deg.empty() ? 19 : options.angles_deg.size();
  const size_t times = options.display_times_s.empty()
                           ? tables.rows.size()
                           : options.display_times_s.size();
  out << "wrote " << cli.out << ": "
      << static_cast<uint64_t>(options.subjects) * options.sets * times * angles
      << " trials (" << options.subjects << " subjects x " << options.sets
      << " sets x " << times << " display times x " << angles
      << " angles), seed " << options.seed << "\n";
  out.flush();
  return absl::OkStatus();
}

}  // namespace

int RunCalibrate(const CliOptions& options, std::ostream& out,
                 std::ostream& err) {
  absl::Status s = Calibrate(options, out, err);
  return s.ok() ? kExitOk : ReportError(s, err);
}

int RunSimulateRecordings(const CliOptions& options, std::ostream& out,
                          std::ostream& err) {
  absl::Status s = Simulate(options, out, err);
  return s.ok() ? kExitOk : ReportError(s, err);
}

}  // namespace headeye::cli
