// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/cord.h"
#include "absl/strings/str_cat.h"
#include "absl/time/clock.h"
#include "grpcpp/grpcpp.h"
#include "headeye/client/live.h"
#include "headeye/model/request.h"
#include "headeye/v1/headeye.grpc.pb.h"
#include "proto/live_wire.h"
#include "proto/wire.h"

namespace headeye::client {

void LiveSession::Add(uint32_t id, double start_s, const GazeScript& script,
                      const std::string& model) {
  pending_.add.push_back({.id = id, .start_s = start_s, .script = script});
  pending_models_.push_back(model);
}

void LiveSession::LookAt(uint32_t id, const GazeTarget& target) {
  pending_.events.push_back({.id = id, .target = target});
}

void LiveSession::StartTurn(uint32_t id, const LiveTurn& turn) {
  pending_.events.push_back({.id = id, .turn = turn});
}

void LiveSession::Send(const LiveBehaviourEvent& event) {
  pending_.events.push_back(event);
}

void LiveSession::Remove(uint32_t id) { pending_.remove.push_back(id); }

absl::Status LiveSession::Advance(double clock_s, const LiveFrameSink& sink) {
  if (!failed_.ok()) {
    return absl::FailedPreconditionError(
        absl::StrCat("the live session has ended: ", failed_.message()));
  }
  LiveBehaviourInput input = std::move(pending_);
  std::vector<std::string> models = std::move(pending_models_);
  pending_ = LiveBehaviourInput();
  pending_models_.clear();
  input.advance_to_s = clock_s;
  history_.push_back(input);
  history_models_.push_back(models);
  answered_all_ = false;
  absl::Status s = Exchange(history_.back(), history_models_.back(), sink);
  if (!s.ok()) {
    failed_ = s;
    return s;
  }
  answered_all_ = true;
  return absl::OkStatus();
}

absl::Status LiveSession::Rebuild(const LiveSession& old,
                                  const LiveFrameSink& sink) {
  if (!history_.empty()) {
    return absl::FailedPreconditionError(
        "Rebuild needs a new session (this one has advanced already)");
  }
  const size_t answered =
      old.answered_all_ ? old.history_.size() : old.history_.size() - 1;
  const LiveFrameSink drop = [](uint32_t, absl::Span<const Frame>) {};
  for (size_t i = 0; i < old.history_.size(); ++i) {
    if (i == answered) {
      const absl::StatusCode code = old.failed_.code();
      if (code == absl::StatusCode::kInvalidArgument ||
          code == absl::StatusCode::kResourceExhausted ||
          code == absl::StatusCode::kNotFound) {
        break;
      }
    }
    const LiveBehaviourInput& input = old.history_[i];
    for (size_t a = 0; a < input.add.size(); ++a) {
      Add(input.add[a].id, input.add[a].start_s, input.add[a].script,
          a < old.history_models_[i].size() ? old.history_models_[i][a] : "");
    }
    pending_.events = input.events;
    pending_.remove = input.remove;
    if (absl::Status s =
            Advance(input.advance_to_s, i < answered ? drop : sink);
        !s.ok()) {
      return s;
    }
  }
  return absl::OkStatus();
}

namespace {

// The model in this process.
class LocalLiveSession final : public LiveSession {
 public:
  explicit LocalLiveSession(const ModelTables& tables)
      : tables_(std::shared_ptr<const ModelTables>(), &tables) {}

  absl::Status Close() override { return absl::OkStatus(); }

 protected:
  absl::Status Exchange(const LiveBehaviourInput& input,
                        const std::vector<std::string>& models,
                        const LiveFrameSink& sink) override {
    LiveBehaviourInput with_tables = input;
    for (size_t i = 0; i < with_tables.add.size(); ++i) {
      // The server's registry, here its one model.
      const std::string& name = i < models.size() ? models[i] : "";
      if (!name.empty() && name != wire::kBuiltinModelName) {
        const std::string field = absl::StrCat("add[", i, "].script.model");
        absl::Status s = absl::NotFoundError(
            absl::StrCat(field, ": a local session has one model, \"",
                         wire::kBuiltinModelName, "\"; got \"", name, "\""));
        s.SetPayload(kFieldPayloadUrl, absl::Cord(field));
        return s;
      }
      with_tables.add[i].tables = tables_;
    }
    if (absl::Status s = session_.Apply(with_tables); !s.ok()) return s;
    session_.TakeDue(
        [&](uint32_t id, absl::Span<const Frame> frames) { sink(id, frames); });
    return absl::OkStatus();
  }

 private:
  std::shared_ptr<const ModelTables> tables_;
  LiveBehaviourSession session_;
};

// One Live stream.
class RemoteLiveSession final : public LiveSession {
 public:
  RemoteLiveSession(std::shared_ptr<grpc::Channel> channel,
                    const RemoteOptions& options)
      : channel_(std::move(channel)),
        options_(options),
        stub_(v1::HeadEyeService::NewStub(channel_)) {}

  ~RemoteLiveSession() override {
    if (stream_ != nullptr && !finished_) {
      context_.TryCancel();
      stream_->Finish().ok();
    }
  }

  absl::Status Close() override {
    if (stream_ == nullptr) return absl::OkStatus();
    if (finished_) return failure();
    closing_ = true;
    stream_->WritesDone();
    return FinishStream();
  }

 protected:
  absl::Status Exchange(const LiveBehaviourInput& input,
                        const std::vector<std::string>& models,
                        const LiveFrameSink& sink) override {
    if (stream_ == nullptr) {
      // Connect first, within the deadline, so that a server not up yet is
      // waited for and a missing one named.
      if (!channel_->WaitForConnected(
              absl::ToChronoTime(absl::Now() + options_.deadline))) {
        finished_ = true;
        return absl::UnavailableError(
            absl::StrCat("could not connect to ", options_.target,
                         " within the deadline of ",
                         absl::FormatDuration(options_.deadline)));
      }
      stream_ = stub_->Live(&context_);
    }
    const v1::LiveInput proto = wire::LiveBehaviourInputToProto(input, models);
    if (!stream_->Write(proto)) return FinishStream();
    v1::LiveOutput output;
    if (!stream_->Read(&output)) return FinishStream();
    for (const v1::CharacterFrames& c : output.characters()) {
      frames_.clear();
      frames_.reserve(c.frames_size());
      for (const v1::HeadEyeFrame& f : c.frames()) {
        absl::StatusOr<Frame> frame = wire::FrameFromProto(f);
        if (!frame.ok()) {
          context_.TryCancel();
          FinishStream().ok();
          return frame.status();
        }
        frames_.push_back(*frame);
      }
      sink(c.id(), frames_);
    }
    return absl::OkStatus();
  }

 private:
  absl::Status FinishStream() {
    finished_ = true;
    const grpc::Status status = stream_->Finish();
    absl::Status s =
        wire::FromGrpcStatus(status, context_.GetServerTrailingMetadata());
    // A stream the server ended while the client still wrote is lost.
    if (s.ok() && !closing_) {
      s = absl::UnavailableError("the live session's stream ended");
    }
    return s;
  }

  std::shared_ptr<grpc::Channel> channel_;
  const RemoteOptions options_;
  std::unique_ptr<v1::HeadEyeService::Stub> stub_;
  grpc::ClientContext context_;
  std::unique_ptr<grpc::ClientReaderWriter<v1::LiveInput, v1::LiveOutput>>
      stream_;
  bool finished_ = false;
  bool closing_ = false;
  std::vector<Frame> frames_;
};

}  // namespace

std::unique_ptr<LiveSession> MakeLocalLiveSession(const ModelTables& tables) {
  return std::make_unique<LocalLiveSession>(tables);
}

absl::StatusOr<std::unique_ptr<LiveSession>> MakeRemoteLiveSession(
    const RemoteOptions& options) {
  if (absl::Status s = ValidateRemoteOptions(options); !s.ok()) return s;
  return MakeRemoteLiveSession(MakeChannel(options), options);
}

std::unique_ptr<LiveSession> MakeRemoteLiveSession(
    std::shared_ptr<grpc::Channel> channel, const RemoteOptions& options) {
  return std::make_unique<RemoteLiveSession>(std::move(channel), options);
}

}  // namespace headeye::client
