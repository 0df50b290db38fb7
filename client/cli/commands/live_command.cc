// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0

#include "client/cli/commands/live_command.h"

#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "google/protobuf/util/json_util.h"
#include "headeye/client/live.h"
#include "headeye/export/frame_writer.h"
#include "headeye/v1/headeye.pb.h"
#include "proto/live_wire.h"
#include "proto/strict_json.h"
#include "proto/wire.h"

namespace headeye::cli {
namespace {

constexpr ChannelSet kAllChannels = {
    .pitch = true, .eyelid = true, .target = true};

// Where frames go.
class LiveOutput {
 public:
  LiveOutput(std::string format, std::string dir, std::ostream* out)
      : format_(std::move(format)), dir_(std::move(dir)), out_(out) {}

  absl::Status Check() const {
    if (format_ != "csv" && format_ != "jsonl") {
      return absl::InvalidArgumentError(absl::StrCat(
          "--format: live writes csv or jsonl; got '", format_, "'"));
    }
    if (!dir_.empty() && format_ != "csv") {
      return absl::InvalidArgumentError(
          "--out: live writes a directory of CSV files (--format csv)");
    }
    if (format_ == "csv" && dir_.empty()) {
      *out_ << "id," << exporter::CsvHeader(kAllChannels) << "\n";
    }
    return absl::OkStatus();
  }

  // Character `id` joined (again).
  absl::Status Added(uint32_t id) {
    const int n = adds_[id]++;
    if (dir_.empty()) return absl::OkStatus();
    const std::string path = n == 0
                                 ? absl::StrCat(dir_, "/", id, ".csv")
                                 : absl::StrCat(dir_, "/", id, ".", n, ".csv");
    auto file = std::make_unique<std::ofstream>(path);
    if (!*file) {
      return absl::NotFoundError(absl::StrCat("--out: cannot write ", path));
    }
    *file << exporter::CsvHeader(kAllChannels) << "\n";
    files_[id] = std::move(file);
    return absl::OkStatus();
  }

  void Frames(uint32_t id, absl::Span<const Frame> frames) {
    line_.clear();
    for (const Frame& f : frames) {
      if (format_ == "jsonl") {
        v1::HeadEyeFrame proto;
        wire::FrameToProto(f, &proto);
        google::protobuf::util::JsonPrintOptions print;
        print.preserve_proto_field_names = true;
        print.always_print_primitive_fields = true;
        std::string json;
        (void)google::protobuf::util::MessageToJsonString(proto, &json, print);
        absl::StrAppend(&line_, "{\"id\":", id, ",", json.substr(1), "\n");
      } else {
        if (dir_.empty()) absl::StrAppend(&line_, id, ",");
        exporter::AppendCsvRow(f, &line_, kAllChannels);
        line_.push_back('\n');
      }
    }
    const auto file = files_.find(id);
    std::ostream& to =
        dir_.empty() || file == files_.end() ? *out_ : *file->second;
    to << line_;
  }

  absl::Status Finish() {
    for (auto& [id, file] : files_) {
      file->flush();
      if (!*file) {
        return absl::DataLossError(
            absl::StrCat("--out: writing ", dir_, "/", id, " failed"));
      }
    }
    out_->flush();
    return absl::OkStatus();
  }

 private:
  const std::string format_;
  const std::string dir_;
  std::ostream* const out_;
  std::map<uint32_t, int> adds_;
  std::map<uint32_t, std::unique_ptr<std::ofstream>> files_;
  std::string line_;
};

absl::Status Run(const CliOptions& options, const CommandEnv& env) {
  absl::StatusOr<ModelChoice> model = ResolveModel(options);
  if (!model.ok()) return model.status();
  std::unique_ptr<client::LiveSession> session;
  if (options.local) {
    session = client::MakeLocalLiveSession(
        model->tables ? *model->tables : DefaultModelTables());
  } else {
    absl::StatusOr<std::unique_ptr<client::LiveSession>> remote =
        client::MakeRemoteLiveSession(options.remote);
    if (!remote.ok()) return remote.status();
    session = *std::move(remote);
  }
  std::ifstream file;
  std::istream* in = env.in;
  if (options.script_path != "-") {
    file.open(options.script_path);
    if (!file) {
      return absl::NotFoundError(
          absl::StrCat("live: cannot read ", options.script_path));
    }
    in = &file;
  }
  LiveOutput output(options.format, options.out, env.out);
  if (absl::Status s = output.Check(); !s.ok()) return s;
  const std::string model_name = options.local ? "" : options.remote.model;
  std::string line;
  for (int number = 1; std::getline(*in, line); ++number) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    v1::LiveInput proto;
    if (absl::Status s = wire::StrictJsonToMessage(line, &proto); !s.ok()) {
      return absl::InvalidArgumentError(
          absl::StrCat("live: line ", number, ": ", s.message()));
    }
    const LiveBehaviourInput input = wire::ToLiveBehaviourInput(proto);
    for (int i = 0; i < proto.add_size(); ++i) {
      const std::string& name = wire::LiveModelOf(proto, i);
      session->Add(input.add[i].id, input.add[i].start_s, input.add[i].script,
                   name.empty() ? model_name : name);
      if (absl::Status s = output.Added(input.add[i].id); !s.ok()) return s;
    }
    for (const LiveBehaviourEvent& e : input.events) session->Send(e);
    for (uint32_t id : input.remove) session->Remove(id);
    const absl::Status s = session->Advance(
        input.advance_to_s, [&](uint32_t id, absl::Span<const Frame> frames) {
          output.Frames(id, frames);
        });
    if (!s.ok()) {
      // The frames written so far stay valid.
      (void)output.Finish();
      absl::Status with_line(
          s.code(), absl::StrCat("live: line ", number, ": ", s.message()));
      if (const auto field = s.GetPayload(kFieldPayloadUrl)) {
        with_line.SetPayload(kFieldPayloadUrl, *field);
      }
      return with_line;
    }
  }
  if (absl::Status s = session->Close(); !s.ok()) return s;
  return output.Finish();
}

}  // namespace

int LiveCommand(const CliOptions& options, const CommandEnv& env) {
  const absl::Status status = Run(options, env);
  if (status.ok()) return kExitOk;
  return ReportError(status, *env.err);
}

}  // namespace headeye::cli
