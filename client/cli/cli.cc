// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0

#include "client/cli/cli.h"

#include <iostream>
#include <map>
#include <optional>
#include <utility>
#include <vector>

#include "absl/strings/ascii.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "client/cli/script_command.h"
#include "common/atomic_file.h"
#include "google/protobuf/util/json_util.h"
#include "headeye/export/frame_writer.h"
#include "headeye/model/numbers.h"
#ifdef HEADEYE_HAVE_PLOT
#include "headeye/plot/plot.h"
#endif
#include "headeye/v1/headeye.pb.h"
#include "proto/model_file.h"
#include "proto/wire.h"
#ifdef HEADEYE_HAVE_CALIBRATION
#include "client/cli/calibration_commands.h"
#endif

namespace headeye::cli {
namespace {

// A validation error from the model or the server, re-worded to lead with
// the CLI flag for its field.
absl::Status WithFlag(const absl::Status& status) {
  const std::string field = InvalidField(status);
  if (field.empty()) return status;
  return absl::Status(
      status.code(), absl::StrCat(FlagForField(field), ": ", status.message()));
}

absl::Status Synth(const CliOptions& options, const GazeRequest& request,
                   Client& client, std::ostream& stdout_stream) {
  return WriteClip(
      options, exporter::ClipInfoFor(request, options.request.start_frame),
      [&](const client::FrameSink& sink) {
        absl::Status streamed =
            client.Synthesize(request, options.request.start_frame, sink);
        return streamed.ok() ? streamed : WithFlag(streamed);
      },
      stdout_stream);
}

#ifdef HEADEYE_HAVE_PLOT
// An error about the --out image, leading with the flag.
absl::Status OutError(const absl::Status& status) {
  return absl::Status(status.code(), absl::StrCat("--out: ", status.message()));
}

// The plan and frames [start_frame, N) of `request` from `client`, for a
// plot panel.
absl::StatusOr<plot::PlotCurves> FetchCurves(Client& client,
                                             const GazeRequest& request,
                                             uint32_t start_frame) {
  plot::PlotCurves curves;
  absl::StatusOr<GazePlan> plan = client.Plan(request);
  if (!plan.ok()) return plan.status();
  curves.plan = *std::move(plan);
  curves.frames.reserve(curves.plan->frame_count > start_frame
                            ? curves.plan->frame_count - start_frame
                            : 0);
  absl::Status streamed =
      client.Synthesize(request, start_frame, [&curves](const Frame& frame) {
        curves.frames.push_back(frame);
        return absl::OkStatus();
      });
  if (!streamed.ok()) return streamed;
  return curves;
}

// `headeye plot`: fetches the curves of the request (or of both modes)
// through the back end and draws them to --out, whose extension picks SVG
// or PNG.
absl::Status Plot(const CliOptions& options, const GazeRequest& request,
                  Client& client) {
  if (options.out.empty()) {
    return absl::InvalidArgumentError(
        "--out: required for plot (FILE.svg or FILE.png)");
  }
  absl::StatusOr<plot::PlotImageFormat> format =
      plot::PlotFormatForPath(options.out);
  if (!format.ok()) return OutError(format.status());
  std::vector<GazeRequest> requests = {request};
  if (options.compare_modes) {
    requests = {request, request, request};
    requests[0].mode = SynthesisMode::kGazeLocked;
    requests[1].mode = SynthesisMode::kPaper;
    requests[2].mode = SynthesisMode::kNatural;
  }
  std::vector<plot::PlotCurves> panels;
  for (const GazeRequest& r : requests) {
    absl::StatusOr<plot::PlotCurves> curves =
        FetchCurves(client, r, options.request.start_frame);
    if (!curves.ok()) return WithFlag(curves.status());
    panels.push_back(*std::move(curves));
  }
  plot::PlotOptions plot_options;
  plot_options.title = plot::PlotTitle(request, !options.compare_modes);
  plot_options.velocity = options.velocity;
  AtomicFile file(options.out);
  absl::StatusOr<std::ostream*> opened = file.Open();
  if (!opened.ok()) return OutError(opened.status());
  if (absl::Status s = plot::RenderPlot(panels, plot_options, *format, *opened);
      !s.ok()) {
    return OutError(s);
  }
  absl::Status committed = file.Commit();
  return committed.ok() ? committed : OutError(committed);
}
#else
absl::Status Plot(const CliOptions&, const GazeRequest&, Client&) {
  return absl::UnimplementedError(
      "plot: this headeye was built without the plot library "
      "(HEADEYE_BUILD_PLOT=OFF)");
}
#endif

// A local client that owns the tables it evaluates (those of a --model
// file), so they live exactly as long as the client.
class OwningLocalClient final : public Client {
 public:
  explicit OwningLocalClient(ModelTables tables)
      : tables_(std::make_unique<ModelTables>(std::move(tables))),
        local_(client::MakeLocalClient(*tables_)) {}

  absl::Status Synthesize(const GazeRequest& request, uint32_t start_frame,
                          const client::FrameSink& sink) override {
    return local_->Synthesize(request, start_frame, sink);
  }
  absl::StatusOr<GazePlan> Plan(const GazeRequest& request) override {
    return local_->Plan(request);
  }
  absl::Status SynthesizeScript(const GazeScript& script, uint32_t start_frame,
                                const client::FrameSink& sink) override {
    return local_->SynthesizeScript(script, start_frame, sink);
  }

 private:
  std::unique_ptr<const ModelTables> tables_;
  std::unique_ptr<Client> local_;
};

// `headeye models`: one line per model the server serves, "NAME<TAB>
// SHA256<TAB>DESCRIPTION" ("built-in" in place of the SHA-256 of the
// built-in model, which comes from no file).
int Models(const CliOptions& options, std::ostream& out, std::ostream& err) {
  if (options.local) {
    return ReportError(absl::InvalidArgumentError(
                           "--local: models asks a server which models it "
                           "serves; pass --target instead"),
                       err);
  }
  absl::StatusOr<std::vector<client::ModelInfo>> models =
      client::ListModels(options.remote);
  if (!models.ok()) return ReportError(WithFlag(models.status()), err);
  for (const client::ModelInfo& model : *models) {
    out << model.name << "\t"
        << (model.content_sha256.empty() ? "built-in" : model.content_sha256)
        << "\t" << model.description << "\n";
  }
  out.flush();
  return kExitOk;
}

#ifndef HEADEYE_HAVE_CALIBRATION
int RunCalibrate(const CliOptions&, std::ostream&, std::ostream& err) {
  return ReportError(
      absl::UnimplementedError(
          "calibrate: this headeye was built without the calibration "
          "library (HEADEYE_BUILD_CALIBRATION=OFF)"),
      err);
}
int RunSimulateRecordings(const CliOptions&, std::ostream&, std::ostream& err) {
  return ReportError(
      absl::UnimplementedError(
          "simulate-recordings: this headeye was built without the "
          "calibration library (HEADEYE_BUILD_CALIBRATION=OFF)"),
      err);
}
#endif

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
  if (!status.ok()) return ReportError(WithFlag(status.status()), err);
  out << *status << "\n";
  out.flush();
  if (*status == "SERVING") return kExitOk;
  err << "headeye: " << options.remote.target << " is " << *status << "\n";
  return kExitFailure;
}

}  // namespace

absl::StatusOr<std::unique_ptr<Client>> MakeClient(const CliOptions& options) {
  if (!options.local) {
    RemoteOptions remote = options.remote;
    remote.model = options.model;
    return client::MakeRemoteClient(remote);
  }
  if (options.model.empty()) return client::MakeLocalClient();
  absl::StatusOr<LoadedModel> loaded = LoadModelFile(options.model);
  if (!loaded.ok()) {
    // A file that is missing or unreadable is bad input too (exit 2).
    return absl::InvalidArgumentError(
        absl::StrCat("--model: ", loaded.status().message()));
  }
  return std::make_unique<OwningLocalClient>(std::move(loaded->tables));
}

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
      {client::kTargetOption, "--target"},
      {client::kDeadlineOption, "--deadline"},
      {client::kMaxRetriesOption, "--max-retries"},
      {client::kInitialBackoffOption, "--initial-backoff"},
      {client::kTlsCaOption, "--tls-ca"},
      {client::kTlsCertOption, "--tls-cert"},
      {client::kTlsKeyOption, "--tls-key"},
      {client::kModelOption, "--model"},
  };
  auto it = kFlags->find(field);
  return it == kFlags->end() ? field : it->second;
}

absl::StatusOr<SynthesisMode> ParseMode(const std::string& text) {
  const std::string mode = absl::AsciiStrToLower(text);
  if (mode == "gaze_locked") return SynthesisMode::kGazeLocked;
  if (mode == "paper") return SynthesisMode::kPaper;
  if (mode == "natural") return SynthesisMode::kNatural;
  return absl::InvalidArgumentError(absl::StrCat(
      "--mode: mode must be gaze_locked, paper or natural; got '", text, "'"));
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

std::string PlanToJson(const GazePlan& plan, const std::string& model) {
  v1::GazePlan proto;
  wire::PlanToProto(plan, &proto);
  proto.set_model(model);
  google::protobuf::util::JsonPrintOptions print;
  print.add_whitespace = true;
  // Every field, zeros and false included, so the object always has the
  // same keys (a script or a test can rely on them).
  print.always_print_primitive_fields = true;
  std::string json;
  // GazePlan has no Any or map fields, so printing cannot fail.
  (void)google::protobuf::util::MessageToJsonString(proto, &json, print);
  if (json.empty() || json.back() != '\n') json.push_back('\n');
  return json;
}

int RunCli(const CliOptions& options, const ClientFactory& make_client,
           std::ostream& out, std::ostream& err,
           const HealthChecker& check_health) {
  if (options.command == "health") {
    return Health(options, check_health, out, err);
  }
  if (options.command == "models") return Models(options, out, err);
  if (options.command == "calibrate") return RunCalibrate(options, out, err);
  if (options.command == "simulate-recordings") {
    return RunSimulateRecordings(options, out, err);
  }
  if (options.command != "synth" && options.command != "plan" &&
      options.command != "plot" && options.command != "script") {
    return ReportError(
        absl::InvalidArgumentError(absl::StrCat(
            "unknown command '", options.command,
            "'; expected synth, script, plan, plot, health, models, "
            "calibrate or simulate-recordings (see headeye --help)")),
        err);
  }
  if (options.command == "script" ||
      (options.command == "plot" && !options.script_path.empty())) {
    absl::StatusOr<std::unique_ptr<Client>> client = make_client(options);
    if (!client.ok()) return ReportError(WithFlag(client.status()), err);
    absl::Status s = RunScript(options, **client, std::cin, out);
    return s.ok() ? kExitOk : ReportError(s, err);
  }
  absl::StatusOr<GazeRequest> request = BuildRequest(options.request);
  if (!request.ok()) return ReportError(request.status(), err);
  absl::StatusOr<std::unique_ptr<Client>> client = make_client(options);
  if (!client.ok()) return ReportError(WithFlag(client.status()), err);

  if (options.command == "plan") {
    absl::StatusOr<GazePlan> plan = (*client)->Plan(*request);
    if (!plan.ok()) return ReportError(WithFlag(plan.status()), err);
    out << PlanToJson(
        *plan, options.model.empty() ? wire::kBuiltinModelName : options.model);
    out.flush();
    return kExitOk;
  }
  if (options.command == "plot") {
    absl::Status s = Plot(options, *request, **client);
    return s.ok() ? kExitOk : ReportError(s, err);
  }
  absl::Status s = options.blinks.value_or(false)
                       ? SynthWithBlinks(options, *request, **client, out)
                       : Synth(options, *request, **client, out);
  return s.ok() ? kExitOk : ReportError(s, err);
}

}  // namespace headeye::cli
