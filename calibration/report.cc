// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// The calibration report's text files and the report directory
// (report.h); the figure is in figure.cc.

#include "headeye/calibration/report.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "calibration/csv.h"
#include "headeye/model/numbers.h"

namespace headeye::calibration {
namespace {

// Two decimals as the paper prints them, without a "-0.00".
std::string Fixed2(double v) {
  std::string s = absl::StrFormat("%.2f", v);
  if (s == "-0.00") s = "0.00";
  return s;
}

}  // namespace

std::string DisplayTimeLabel(double t) {
  const std::string one = absl::StrFormat("%.1f", t);
  double back = 0.0;
  if (std::sscanf(one.c_str(), "%lf", &back) == 1 && back == t) return one;
  return FormatShortest(t);
}

namespace {

void AppendCell(double v, std::string* out) {
  out->push_back(',');
  AppendShortest(v, out);
}

absl::Status WriteFile(const std::string& path, const std::string& bytes) {
  const std::string temporary = path + ".tmp";
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) {
      return absl::FailedPreconditionError(
          absl::StrCat(temporary, ": cannot create: ", std::strerror(errno)));
    }
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.flush();
    if (!out) {
      std::remove(temporary.c_str());
      return absl::DataLossError(absl::StrCat(temporary, ": write error"));
    }
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    const int err = errno;
    std::remove(temporary.c_str());
    return absl::FailedPreconditionError(
        absl::StrCat(path, ": cannot rename into place: ", std::strerror(err)));
  }
  return absl::OkStatus();
}

}  // namespace

std::string TrialsCsv(const CalibrationResult& result) {
  std::string out =
      "trial,subject,set,angle_deg,display_time_s,used,reason,eye_rate_hz,"
      "head_rate_hz,t_e2_s,t_e3_s,t_e4_s,t_h2_s,t_h3_s";
  for (const char* name : kParameterNames) absl::StrAppend(&out, ",", name);
  out.append(
      ",eye_saccade_a,eye_saccade_b,eye_vor_a,eye_vor_b,head_movement_a,"
      "head_movement_b\n");
  for (const TrialAnalysis& t : result.trials) {
    internal::AppendCsvField(t.info.id, &out);
    out.push_back(',');
    internal::AppendCsvField(t.info.subject, &out);
    absl::StrAppend(&out, ",", t.info.set);
    AppendCell(t.info.angle_deg, &out);
    AppendCell(t.info.display_time_s, &out);
    out.append(t.used ? ",1," : ",0,");
    internal::AppendCsvField(t.reason, &out);
    if (t.used) {
      for (double v : {t.eye_rate_hz, t.head_rate_hz, t.t_e2_s, t.t_e3_s,
                       t.t_e4_s, t.t_h2_s, t.t_h3_s}) {
        AppendCell(v, &out);
      }
      for (int k = 0; k < kParameterCount; ++k) {
        AppendCell(t.parameters.*kParameterMembers<double>[k], &out);
      }
      for (const ShapeFit* fit :
           {&t.eye_saccade_fit, &t.eye_vor_fit, &t.head_movement_fit}) {
        AppendCell(fit->shape.a, &out);
        AppendCell(fit->shape.b, &out);
      }
    } else {
      out.append(std::string(7 + kParameterCount + 6, ','));
    }
    out.push_back('\n');
  }
  return out;
}

std::string TablesMarkdown(const ModelTables& tables) {
  const std::string fps = FormatShortest(tables.table_fps);
  std::string out = absl::StrCat(
      "### Table 1: eye parameters\n\n"
      "Each cell is (slope per degree of |X|, intercept); durations T in "
      "frames at ",
      fps, " fps, angles theta in degrees.\n\n",
      "| T (s) | T^E_1 | T^E_2 | T^E_3 | theta^E_2 | theta^E_3 |\n"
      "|---|---|---|---|---|---|\n");
  const auto cells = [&tables](int first, int last, std::string* out) {
    for (const DisplayTimeRow& row : tables.rows) {
      absl::StrAppend(out, "| ", DisplayTimeLabel(row.display_time_s), " |");
      for (int k = first; k < last; ++k) {
        const LinearFit& fit = row.fits.*kParameterMembers<LinearFit>[k];
        absl::StrAppend(out, " ", Fixed2(fit.slope), ", ",
                        Fixed2(fit.intercept), " |");
      }
      out->push_back('\n');
    }
  };
  cells(0, 5, &out);
  absl::StrAppend(&out,
                  "\n### Table 2: head parameters\n\n"
                  "| T (s) | T^H_1 | T^H_2 | theta^H_2 |\n"
                  "|---|---|---|---|\n");
  cells(5, 8, &out);
  absl::StrAppend(&out,
                  "\n### Table 3: shape constants (averages over all data)\n\n"
                  "| a^E_2 | b^E_2 | a^E_3 | b^E_3 | a^H_2 | b^H_2 |\n"
                  "|---|---|---|---|---|---|\n",
                  "| ", Fixed2(tables.eye_saccade_shape.a), " | ",
                  Fixed2(tables.eye_saccade_shape.b), " | ",
                  Fixed2(tables.eye_vor_shape.a), " | ",
                  Fixed2(tables.eye_vor_shape.b), " | ",
                  Fixed2(tables.head_movement_shape.a), " | ",
                  Fixed2(tables.head_movement_shape.b), " |\n");
  return out;
}

namespace {

std::string BiasCell(double bias, double spread) {
  return absl::StrFormat("%+.2f ± %.2f", bias, spread);
}

// The bootstrap's section of the report (BootstrapSummary).
std::string BootstrapMarkdown(const BootstrapSummary& b) {
  const SimulationOptions& sim = b.simulation;
  std::string out = absl::StrCat(
      "\n### How far to trust each entry: the parametric bootstrap\n\n",
      b.completed, " of ", b.replicates, " replicates (seed ", b.seed,
      "): each simulated from this model with the recordings' protocol (",
      sim.subjects, " subjects x ", sim.sets, " sets x ", sim.angles_deg.size(),
      " angles x ", sim.display_times_s.size(), " display times), rates (eye ",
      absl::StrFormat("%.1f", sim.eye_rate_hz), " Hz, head ",
      absl::StrFormat("%.1f", sim.head_rate_hz),
      " Hz) and noise as estimated from them (eye ",
      absl::StrFormat("%.3g", sim.eye_noise_px), " px, markers ",
      absl::StrFormat("%.3g", sim.marker_noise_m), " m, blinks in ",
      absl::StrFormat("%.0f", 100.0 * sim.blink_probability),
      " % of the trials, parameter variation ",
      absl::StrFormat("%.3g", sim.parameter_variation),
      "), then calibrated again the same way. Each cell is bias ± spread of "
      "the recalibrated value minus this model's, frames or degrees: the "
      "bias is the mean over the replicates at the |X| where it is largest, "
      "the spread the largest standard deviation over the |X| measured. A "
      "bias is what the method gets wrong even on its own model; the spread "
      "is what the recordings' size and noise leave open.\n\n");
  if (b.completed == 0) {
    absl::StrAppend(&out, "No replicate completed");
    if (!b.failures.empty()) absl::StrAppend(&out, ": ", b.failures[0]);
    absl::StrAppend(&out, ".\n");
    return out;
  }
  const auto table = [&b, &out](const char* header, int first, int last) {
    absl::StrAppend(&out, header);
    for (const RowBootstrap& row : b.rows) {
      absl::StrAppend(&out, "| ", DisplayTimeLabel(row.display_time_s), " |");
      for (int k = first; k < last; ++k) {
        absl::StrAppend(&out, " ",
                        BiasCell(row.bias.*kParameterMembers<double>[k],
                                 row.spread.*kParameterMembers<double>[k]),
                        " |");
      }
      out.push_back('\n');
    }
  };
  table(
      "| T (s) | T^E_1 | T^E_2 | T^E_3 | theta^E_2 | theta^E_3 |\n"
      "|---|---|---|---|---|---|\n",
      0, 5);
  table("\n| T (s) | T^H_1 | T^H_2 | theta^H_2 |\n|---|---|---|---|\n", 5, 8);
  absl::StrAppend(&out,
                  "\n| a^E_2 | b^E_2 | a^E_3 | b^E_3 | a^H_2 | b^H_2 |\n"
                  "|---|---|---|---|---|---|\n|");
  for (int i = 0; i < 6; ++i) {
    absl::StrAppend(&out, " ", BiasCell(b.shape_bias[i], b.shape_spread[i]),
                    " |");
  }
  out.push_back('\n');
  for (const std::string& f : b.failures) {
    absl::StrAppend(&out, "\nLeft out: ", f, "\n");
  }
  return out;
}

}  // namespace

std::string ReportMarkdown(const CalibrationResult& result) {
  std::string out = absl::StrCat(
      "# Calibration report\n\n", result.trials.size(), " trials, ",
      result.trials_used, " used, ", result.trials_left_out,
      " left out (each with its reason in ", kReportTrialsFile, ").",
      result.digest.sha256.empty()
          ? std::string()
          : absl::StrCat(" Recordings SHA-256: ", result.digest.sha256, "."),
      " Method: ", std::string(MethodName(result.options.method)),
      result.options.method == CalibrationMethod::kTrajectory
          ? " (the model's curves fitted to every valid sample, one shape "
            "per part shared by all trials; Table 3 is that fit)"
          : " (the paper's segmentation rules; Table 3 averages the "
            "trials' fits)",
      ".\n\n", TablesMarkdown(result.tables),
      "\n### Trials per display time\n\n"
      "| T (s) | used | left out | angles | in the model |\n"
      "|---|---|---|---|---|\n");
  for (const DisplayTimeSummary& d : result.display_times) {
    absl::StrAppend(
        &out, "| ", DisplayTimeLabel(d.display_time_s), " | ", d.trials_used,
        " | ", d.trials_left_out, " | ", d.angles.size(), " | ",
        d.has_row ? "yes" : absl::StrCat("no: ", d.no_row_reason), " |\n");
  }
  std::map<std::string, int> reasons;
  for (const TrialAnalysis& t : result.trials) {
    if (!t.used) reasons[t.reason_kind]++;
  }
  if (!reasons.empty()) {
    absl::StrAppend(&out,
                    "\n### Trials left out, by reason\n\n"
                    "| reason | trials |\n|---|---|\n");
    for (const auto& [reason, n] : reasons) {
      absl::StrAppend(&out, "| ", reason, " | ", n, " |\n");
    }
  }
  if (result.bootstrap.replicates > 0) {
    absl::StrAppend(&out, BootstrapMarkdown(result.bootstrap));
  }
  return out;
}

absl::Status WriteReport(const CalibrationResult& result,
                         const std::string& dir, const ModelTables* reference) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) {
    return absl::FailedPreconditionError(
        absl::StrCat(dir, ": cannot create directory: ", ec.message()));
  }
  const auto path = [&dir](const char* name) {
    return (std::filesystem::path(dir) / name).string();
  };
  if (absl::Status s = WriteFile(path(kReportTrialsFile), TrialsCsv(result));
      !s.ok()) {
    return s;
  }
  if (absl::Status s =
          WriteFile(path(kReportTablesFile), ReportMarkdown(result));
      !s.ok()) {
    return s;
  }
  for (const auto& [format, name] :
       {std::pair{FigureFormat::kPng, kReportFigurePng},
        std::pair{FigureFormat::kSvg, kReportFigureSvg}}) {
    absl::StatusOr<std::string> image =
        RenderFigure6(result, format, reference);
    if (!image.ok()) return image.status();
    if (absl::Status s = WriteFile(path(name), *image); !s.ok()) return s;
  }
  return absl::OkStatus();
}

}  // namespace headeye::calibration
