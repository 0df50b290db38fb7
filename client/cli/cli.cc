// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0

#include "client/cli/cli.h"

#include <iostream>
#include <map>
#include <optional>
#include <utility>
#include <vector>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "client/cli/commands.h"
#include "google/protobuf/util/json_util.h"
#include "headeye/model/numbers.h"
#include "headeye/v1/headeye.pb.h"
#include "proto/model_file.h"
#include "proto/wire.h"

namespace headeye::cli {
namespace {

// A local client that owns the tables it evaluates (those of a --model
// file), so they live exactly as long as the client.
class OwningLocalClient final : public Client {
 public:
  explicit OwningLocalClient(ModelTables tables)
      : tables_(std::make_unique<ModelTables>(std::move(tables))),
        local_(client::MakeLocalClient(*tables_)) {}

  absl::Status SynthesizeClip(const client::ClipSource& source,
                              uint32_t start_frame,
                              const client::FrameSink& sink) override {
    return local_->SynthesizeClip(source, start_frame, sink);
  }
  absl::StatusOr<GazePlan> Plan(const GazeRequest& request) override {
    return local_->Plan(request);
  }

 private:
  std::unique_ptr<const ModelTables> tables_;
  std::unique_ptr<Client> local_;
};

}  // namespace

absl::StatusOr<ModelChoice> ResolveModel(const CliOptions& options) {
  ModelChoice model;
  if (!options.local) {
    model.name =
        options.model.empty() ? wire::kBuiltinModelName : options.model;
    if (model.name == wire::kBuiltinModelName) {
      model.tables = DefaultModelTables();
    }
    return model;
  }
  if (options.model.empty()) {
    model.name = wire::kBuiltinModelName;
    model.tables = DefaultModelTables();
    return model;
  }
  absl::StatusOr<LoadedModel> loaded = LoadModelFile(options.model);
  if (!loaded.ok()) {
    // A file that is missing or unreadable is bad input too (exit 2).
    return absl::InvalidArgumentError(
        absl::StrCat("--model: ", loaded.status().message()));
  }
  model.name = options.model;
  model.tables = std::move(loaded->tables);
  return model;
}

absl::StatusOr<std::unique_ptr<Client>> MakeClient(const CliOptions& options,
                                                   const ModelChoice& model) {
  if (!options.local) {
    RemoteOptions remote = options.remote;
    remote.model = options.model;
    return client::MakeRemoteClient(remote);
  }
  return std::make_unique<OwningLocalClient>(
      model.tables.value_or(DefaultModelTables()));
}

absl::Status WithFlag(const absl::Status& status) {
  const std::string field = InvalidField(status);
  if (field.empty()) return status;
  return absl::Status(
      status.code(), absl::StrCat(FlagForField(field), ": ", status.message()));
}

absl::Status OutError(const absl::Status& status) {
  return absl::Status(status.code(), absl::StrCat("--out: ", status.message()));
}

absl::Status WithTlsHint(const absl::Status& status, bool tls) {
  if (status.code() != absl::StatusCode::kUnavailable) return status;
  const absl::string_view message = status.message();
  // What gRPC reports for each mismatch: a TLS server closes a plaintext
  // client's connection at its first bytes; a TLS client's handshake with
  // a plaintext server fails on the reply, which is no TLS record.
  const bool closed = absl::StrContains(message, "Socket closed") ||
                      absl::StrContains(message, "Connection reset");
  const bool handshake = absl::StrContains(message, "andshake failed") ||
                         absl::StrContains(message, "SSL_ERROR") ||
                         absl::StrContains(message, "wrong version number");
  const char* hint = nullptr;
  if (!tls && closed) {
    hint =
        "the server may require TLS: pass --tls-ca CA.pem (and --tls-cert "
        "with --tls-key if it asks for a client certificate)";
  } else if (tls && handshake) {
    hint =
        "the TLS handshake failed: the server may not use TLS (drop "
        "--tls-ca, --tls-cert and --tls-key), or its certificate is not "
        "signed by --tls-ca";
  }
  if (hint == nullptr) return status;
  absl::Status hinted(status.code(), absl::StrCat(message, " (", hint, ")"));
  status.ForEachPayload([&hinted](absl::string_view url, const absl::Cord& p) {
    hinted.SetPayload(url, p);
  });
  return hinted;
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
  const Command* command = FindCommand(options.command);
  if (command == nullptr) {
    return ReportError(absl::InvalidArgumentError(absl::StrCat(
                           "unknown command '", options.command, "'; expected ",
                           CommandNames(), " (see headeye --help)")),
                       err);
  }
  CommandEnv env;
  env.make_client = make_client;
  env.check_health = check_health;
  env.in = &std::cin;
  env.out = &out;
  env.err = &err;
  return command->run(options, env);
}

}  // namespace headeye::cli
