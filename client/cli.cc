// Copyright 2026 The headeye Authors.

#include "client/cli.h"

#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <map>

#include "absl/strings/ascii.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "client/frame_writer.h"
#include "client/plot.h"
#include "headeye/model/numbers.h"

namespace headeye::client {
namespace {

// A validation error from the model or the server, re-worded to lead with
// the CLI flag for its field.
absl::Status WithFlag(const absl::Status& status) {
  const std::string field = InvalidField(status);
  if (field.empty()) return status;
  return absl::Status(
      status.code(), absl::StrCat(FlagForField(field), ": ", status.message()));
}

// Output that only appears under its final name once it is complete, so a
// failed or interrupted run never leaves a truncated file that looks whole.
class OutputFile {
 public:
  explicit OutputFile(std::string path)
      : path_(std::move(path)),
        temp_path_(absl::StrCat(path_, ".tmp.", getpid())) {}
  ~OutputFile() {
    if (!committed_) std::remove(temp_path_.c_str());
  }

  absl::StatusOr<std::ostream*> Open() {
    stream_.open(temp_path_, std::ios::binary | std::ios::trunc);
    if (!stream_) {
      return absl::PermissionDeniedError(
          absl::StrCat("--out: cannot write ", path_));
    }
    return &stream_;
  }

  absl::Status Commit() {
    stream_.close();
    if (!stream_ || std::rename(temp_path_.c_str(), path_.c_str()) != 0) {
      return absl::DataLossError(absl::StrCat("--out: cannot write ", path_));
    }
    committed_ = true;
    return absl::OkStatus();
  }

 private:
  std::string path_;
  std::string temp_path_;
  std::ofstream stream_;
  bool committed_ = false;
};

absl::Status Synth(const CliOptions& options, const GazeRequest& request,
                   Backend& backend, std::ostream& stdout_stream) {
  if (IsBinaryFormat(options.format) && options.out.empty()) {
    return absl::InvalidArgumentError(
        absl::StrCat("--out: required for the binary format ", options.format));
  }
  std::optional<OutputFile> file;
  std::ostream* out = &stdout_stream;
  if (!options.out.empty()) {
    file.emplace(options.out);
    absl::StatusOr<std::ostream*> opened = file->Open();
    if (!opened.ok()) return opened.status();
    out = *opened;
  }
  absl::StatusOr<std::unique_ptr<FrameWriter>> writer =
      MakeFrameWriter(options.format, out);
  if (!writer.ok()) {
    return absl::InvalidArgumentError(
        absl::StrCat("--format: ", writer.status().message()));
  }
  if (absl::Status s = (*writer)->Begin(request); !s.ok()) return s;
  absl::Status streamed = backend.Synthesize(
      request, options.request.start_frame,
      [&writer](const Frame& frame) { return (*writer)->Write(frame); });
  if (!streamed.ok()) return WithFlag(streamed);
  if (absl::Status s = (*writer)->Finish(); !s.ok()) return s;
  return file.has_value() ? file->Commit() : absl::OkStatus();
}

// `headeye plot`: fetches the curves of the request (or of both modes)
// through the back end and draws them to --out, whose extension picks SVG
// or PNG.
absl::Status Plot(const CliOptions& options, const GazeRequest& request,
                  Backend& backend) {
  if (options.out.empty()) {
    return absl::InvalidArgumentError(
        "--out: required for plot (FILE.svg or FILE.png)");
  }
  absl::StatusOr<PlotImageFormat> format = PlotFormatForPath(options.out);
  if (!format.ok()) return format.status();
  std::vector<GazeRequest> requests = {request};
  if (options.compare_modes) {
    requests = {request, request};
    requests[0].mode = SynthesisMode::kGazeLocked;
    requests[1].mode = SynthesisMode::kPaper;
  }
  std::vector<PlotCurves> panels;
  for (const GazeRequest& r : requests) {
    absl::StatusOr<PlotCurves> curves =
        FetchCurves(backend, r, options.request.start_frame);
    if (!curves.ok()) return WithFlag(curves.status());
    panels.push_back(*std::move(curves));
  }
  PlotOptions plot_options;
  plot_options.title = PlotTitle(request, !options.compare_modes);
  OutputFile file(options.out);
  absl::StatusOr<std::ostream*> opened = file.Open();
  if (!opened.ok()) return opened.status();
  if (absl::Status s = RenderPlot(panels, plot_options, *format, *opened);
      !s.ok()) {
    return s;
  }
  return file.Commit();
}

void AppendJsonNumber(std::string* out, double value) {
  AppendShortest(value, out);
}

void AppendPart(std::string* out, const char* name, const PartPlan& part,
                bool with_shape, bool last) {
  absl::StrAppend(out, "  \"", name, "\": {\"start_s\": ");
  AppendJsonNumber(out, part.start_s);
  out->append(", \"duration_s\": ");
  AppendJsonNumber(out, part.duration_s);
  out->append(", \"end_s\": ");
  AppendJsonNumber(out, part.end_s);
  out->append(", \"amplitude_deg\": ");
  AppendJsonNumber(out, part.amplitude_deg);
  if (with_shape) {
    out->append(", \"shape_a\": ");
    AppendJsonNumber(out, part.shape.a);
    out->append(", \"shape_b\": ");
    AppendJsonNumber(out, part.shape.b);
  }
  out->append(last ? "}\n" : "},\n");
}

// `headeye health`: the server's status on `out`, kExitOk only for
// SERVING (what a probe or a start-up script waits for).
int Health(const CliOptions& options, const HealthChecker& check_health,
           std::ostream& out, std::ostream& err) {
  if (options.local) {
    return ReportError(absl::InvalidArgumentError(
                           "--local: health asks a server; pass --target "
                           "instead"),
                       err);
  }
  if (!check_health) {
    return ReportError(
        absl::UnimplementedError("health: no remote back end in this build"),
        err);
  }
  absl::StatusOr<std::string> status = check_health(options.remote);
  if (!status.ok()) return ReportError(status.status(), err);
  out << *status << "\n";
  out.flush();
  if (*status == "SERVING") return kExitOk;
  err << "headeye: " << options.remote.target << " is " << *status << "\n";
  return kExitFailure;
}

}  // namespace

int ReportError(const absl::Status& status, std::ostream& err) {
  // "headeye: CODE: message"; for bad input the flag at fault leads
  // ("headeye: --angle: ...") and the code is left out.
  err << "headeye: ";
  if (status.code() != absl::StatusCode::kInvalidArgument ||
      status.message().substr(0, 2) != "--") {
    err << absl::StatusCodeToString(status.code()) << ": ";
  }
  err << status.message() << "\n";
  const bool bad_input = status.code() == absl::StatusCode::kInvalidArgument ||
                         status.code() == absl::StatusCode::kOutOfRange;
  return bad_input ? kExitUsage : kExitFailure;
}

absl::StatusOr<RequestFlags> ParseRequestFlags(const RequestFlagText& text) {
  RequestFlags flags;
  flags.mode = text.mode;
  struct Number {
    const std::optional<std::string>& text;
    std::optional<double>* value;
    const char* flag;
    const char* range;
  };
  for (const Number& n :
       {Number{text.angle, &flags.angle_deg, "--angle", "degrees, [-90, 90]"},
        Number{text.display_time, &flags.display_time_s, "--display-time",
               "seconds, (0, 60]"},
        Number{text.fps, &flags.fps, "--fps", "Hz, (0, 1000]"}}) {
    if (!n.text.has_value()) continue;
    double value = 0;
    if (!absl::SimpleAtod(*n.text, &value)) {
      return absl::InvalidArgumentError(absl::StrCat(
          n.flag, ": must be a number (", n.range, "); got '", *n.text, "'"));
    }
    *n.value = value;
  }
  if (text.start_frame.has_value() &&
      !absl::SimpleAtoi(*text.start_frame, &flags.start_frame)) {
    return absl::InvalidArgumentError(absl::StrCat(
        "--start-frame: must be a whole number in [0, N) (N = the clip's "
        "frame count); got '",
        *text.start_frame, "'"));
  }
  return flags;
}

std::string FlagForField(const std::string& field) {
  static const auto* const kFlags = new std::map<std::string, std::string>{
      {kAngleField, "--angle"},
      {kDisplayTimeField, "--display-time"},
      {kFpsField, "--fps"},
      {kModeField, "--mode"},
      {kStartFrameField, "--start-frame"},
  };
  auto it = kFlags->find(field);
  return it == kFlags->end() ? field : it->second;
}

absl::StatusOr<SynthesisMode> ParseMode(const std::string& text) {
  const std::string mode = absl::AsciiStrToLower(text);
  if (mode == "gaze_locked") return SynthesisMode::kGazeLocked;
  if (mode == "paper") return SynthesisMode::kPaper;
  return absl::InvalidArgumentError(absl::StrCat(
      "--mode: mode must be gaze_locked or paper; got '", text, "'"));
}

absl::StatusOr<GazeRequest> BuildRequest(const RequestFlags& flags) {
  struct Required {
    const std::optional<double>& value;
    const char* flag;
    const char* what;
  };
  for (const Required& r :
       {Required{flags.angle_deg, "--angle",
                 "target yaw in degrees, [-90, 90]"},
        Required{flags.display_time_s, "--display-time",
                 "display time in seconds, (0, 60]"},
        Required{flags.fps, "--fps", "frame rate in Hz, (0, 1000]"}}) {
    if (!r.value.has_value()) {
      return absl::InvalidArgumentError(
          absl::StrCat(r.flag, ": required (", r.what, ")"));
    }
  }
  absl::StatusOr<SynthesisMode> mode = ParseMode(flags.mode);
  if (!mode.ok()) return mode.status();
  GazeRequest request;
  request.angle_deg = *flags.angle_deg;
  request.display_time_s = *flags.display_time_s;
  request.fps = *flags.fps;
  request.mode = *mode;
  if (absl::Status s = ValidateGazeRequest(request); !s.ok())
    return WithFlag(s);
  return request;
}

std::string PlanToJson(const GazePlan& plan) {
  std::string out = "{\n";
  absl::StrAppend(&out, "  \"mode\": \"",
                  std::string(SynthesisModeName(plan.request.mode)), "\",\n");
  const std::pair<const char*, double> numbers[] = {
      {"angle_deg", plan.request.angle_deg},
      {"display_time_s", plan.request.display_time_s},
      {"fps", plan.request.fps},
      {"model_display_time_s", plan.model_display_time_s},
      {"end_time_s", plan.end_time_s},
      {"head_share", plan.head_share},
      {"oculomotor_range_deg", plan.oculomotor_range_deg},
      {"eye_paper_end_s", plan.eye_paper_end_s},
  };
  for (const auto& [name, value] : numbers) {
    absl::StrAppend(&out, "  \"", name, "\": ");
    AppendJsonNumber(&out, value);
    out.append(",\n");
  }
  absl::StrAppend(&out, "  \"display_time_clamped\": ",
                  plan.model_display_time_s != plan.request.display_time_s
                      ? "true"
                      : "false",
                  ",\n");
  absl::StrAppend(&out, "  \"frame_count\": ", plan.frame_count, ",\n");
  out.append("  \"parameters\": {");
  for (int p = 0; p < kParameterCount; ++p) {
    absl::StrAppend(&out, p == 0 ? "" : ", ", "\"", kParameterNames[p], "\": ");
    AppendJsonNumber(&out, plan.parameters.*kParameterMembers<double>[p]);
  }
  out.append("},\n");
  AppendPart(&out, "eye_latency", plan.eye_latency, false, false);
  AppendPart(&out, "eye_saccade", plan.eye_saccade, true, false);
  AppendPart(&out, "eye_vor", plan.eye_vor, true, false);
  AppendPart(&out, "head_latency", plan.head_latency, false, false);
  AppendPart(&out, "head_movement", plan.head_movement, true, true);
  out.append("}\n");
  return out;
}

int RunCli(const CliOptions& options, const BackendFactory& make_backend,
           std::ostream& out, std::ostream& err,
           const HealthChecker& check_health) {
  if (options.command == "health") {
    return Health(options, check_health, out, err);
  }
  if (options.command != "synth" && options.command != "plan" &&
      options.command != "plot") {
    return ReportError(
        absl::InvalidArgumentError(absl::StrCat(
            "unknown command '", options.command,
            "'; expected synth, plan, plot or health (see headeye --help)")),
        err);
  }
  absl::StatusOr<GazeRequest> request = BuildRequest(options.request);
  if (!request.ok()) return ReportError(request.status(), err);
  absl::StatusOr<std::unique_ptr<Backend>> backend = make_backend(options);
  if (!backend.ok()) return ReportError(backend.status(), err);

  if (options.command == "plan") {
    absl::StatusOr<GazePlan> plan = (*backend)->Plan(*request);
    if (!plan.ok()) return ReportError(WithFlag(plan.status()), err);
    out << PlanToJson(*plan);
    out.flush();
    return kExitOk;
  }
  if (options.command == "plot") {
    absl::Status s = Plot(options, *request, **backend);
    return s.ok() ? kExitOk : ReportError(s, err);
  }
  absl::Status s = Synth(options, *request, **backend, out);
  return s.ok() ? kExitOk : ReportError(s, err);
}

}  // namespace headeye::client
