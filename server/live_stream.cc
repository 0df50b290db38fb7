// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0

#include "server/live_stream.h"

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/cord.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/time/clock.h"
#include "headeye/model/request.h"
#include "proto/wire.h"
#include "server/log.h"
#include "server/metrics.h"
#include "server/reactor_annotations.h"
#include "spdlog/spdlog.h"

namespace headeye::server {
namespace {

constexpr char kMalformedLiveInputMessage[] =
    "message is not a valid headeye.v1.LiveInput";

}  // namespace

LiveStream::LiveStream(HeadEyeServiceImpl* service,
                       grpc::CallbackServerContext* context)
    : service_(service),
      context_(context),
      id_(service->next_call_id_.fetch_add(1, std::memory_order_relaxed)),
      peer_(context->peer()),
      start_time_(absl::Now()),
      connection_first_seen_(service->ConnectionFirstSeen(peer_)) {
  service_->metrics_.CallStarted(Method::kLive);
}

void LiveStream::Start() {
  client_ = ClientOf(*context_, service_->options_.client_metadata_key);
  if (absl::Status admitted = service_->AdmitCall(client_, context_);
      !admitted.ok()) {
    service_->CountRefusal(admitted);
    return FinishWith(admitted);
  }
  admitted_ = true;
  HEADEYE_OPERATION_START(this);
  StartSendInitialMetadata();
}

void LiveStream::OnSendInitialMetadataDone(bool ok) {
  HEADEYE_REACTION_BEGIN(this);
  if (!ok) return EndEarly();
  Read();
}

void LiveStream::Read() {
  HEADEYE_OPERATION_START(this);
  StartRead(&in_);
}

void LiveStream::OnReadDone(bool ok) {
  HEADEYE_REACTION_BEGIN(this);
  if (!ok) {
    // The client closed its side (the session is over) or the call was
    // cut.
    if (context_->IsCancelled()) return EndEarly();
    return FinishWith(absl::OkStatus());
  }
  Answer();
}

void LiveStream::Answer() {
  ++inputs_;
  v1::LiveInput proto;
  if (!grpc::SerializationTraits<v1::LiveInput>::Deserialize(&in_, &proto)
           .ok()) {
    absl::Status status =
        absl::InvalidArgumentError(absl::StrCat(kMalformedLiveInputMessage));
    status.SetPayload(kFieldPayloadUrl, absl::Cord("request"));
    service_->CountRefusal(status);
    return FinishWith(status);
  }
  LiveBehaviourInput input = wire::ToLiveBehaviourInput(proto);
  for (size_t i = 0; i < input.add.size(); ++i) {
    const std::string& name = wire::LiveModelOf(proto, static_cast<int>(i));
    absl::StatusOr<const ModelTables*> tables = service_->models_->Find(name);
    if (!tables.ok()) {
      const std::string field = absl::StrCat("add[", i, "].script.model");
      absl::Status status(tables.status().code(),
                          absl::StrCat(field, ": ", tables.status().message()));
      status.SetPayload(kFieldPayloadUrl, absl::Cord(field));
      service_->CountRefusal(status);
      return FinishWith(status);
    }
    // The registry outlives every call: shared without owning.
    input.add[i].tables = std::shared_ptr<const ModelTables>(
        std::shared_ptr<const ModelTables>(), *tables);
  }
  const absl::Status applied = session_.Apply(input);
  const int64_t characters = static_cast<int64_t>(session_.character_count());
  if (!applied.ok()) {
    service_->CountRefusal(applied);
    return FinishWith(applied);
  }
  events_ += input.events.size();
  service_->metrics_.LiveEvents(input.events.size());
  encoder_.Clear();
  writing_frames_ = static_cast<uint32_t>(
      session_.TakeDue([&](uint32_t id, absl::Span<const Frame> frames) {
        encoder_.Add(id, frames);
      }));
  // Characters that ended at their clip's end have left.
  const int64_t now = static_cast<int64_t>(session_.character_count());
  service_->metrics_.LiveCharacters(now - characters_);
  characters_ = now;
  (void)characters;
  const std::string& bytes = encoder_.Finish(input.advance_to_s);
  frames_ += writing_frames_;
  service_->frames_generated_.fetch_add(writing_frames_,
                                        std::memory_order_relaxed);
  service_->metrics_.LiveFramesSent(writing_frames_, bytes.size());
  grpc::Slice slice(bytes.data(), bytes.size());
  out_ = grpc::ByteBuffer(&slice, 1);
  service_->Watch(&watch_);
  watched_ = true;
  HEADEYE_OPERATION_START(this);
  StartWrite(&out_);
}

void LiveStream::OnWriteDone(bool ok) {
  HEADEYE_REACTION_BEGIN(this);
  watch_.completions.fetch_add(1, std::memory_order_relaxed);
  if (watched_) {
    service_->Unwatch(&watch_);
    watched_ = false;
  }
  if (!ok) return EndEarly();
  service_->metrics_.FramesDelivered(writing_frames_);
  if (!first_delivered_) {
    first_delivered_ = true;
    service_->metrics_.FirstFrameDelivered(
        Method::kLive, absl::ToDoubleSeconds(absl::Now() - start_time_));
  }
  writing_frames_ = 0;
  if (service_->shutting_down_.load()) {
    return FinishWith(absl::UnavailableError(
        "ended by the server: it is shutting down; the frames sent are "
        "valid, rebuild the session on another server from its history"));
  }
  Read();
}

void LiveStream::FinishWith(const absl::Status& status) {
  outcome_ = status;
  service_->AttachField(context_, status);
  ReleaseSlot();
  HEADEYE_OPERATION_START(this);
  Finish(wire::ToGrpcStatus(status));
}

void LiveStream::EndEarly() {
  if (watch_.stalled.load(std::memory_order_relaxed)) {
    outcome_ = absl::DeadlineExceededError(absl::StrCat(
        "ended by the server: no write completed for "
        "--stream_stall_timeout (",
        absl::FormatDuration(service_->options_.stream_stall_timeout),
        "); the client stopped reading"));
  } else {
    outcome_ = service_->WhyCut(context_, connection_first_seen_);
    ended_by_ =
        outcome_.code() == absl::StatusCode::kCancelled ? "client" : "server";
  }
  ReleaseSlot();
  HEADEYE_OPERATION_START(this);
  Finish(wire::ToGrpcStatus(outcome_));
}

void LiveStream::ReleaseSlot() {
  if (!admitted_) return;
  admitted_ = false;
  service_->ReleaseCall(client_);
}

void LiveStream::OnDone() {
  HEADEYE_REACTION_BEGIN(this);
  if (watched_) service_->Unwatch(&watch_);
  service_->metrics_.LiveCharacters(-characters_);
  const double seconds = absl::ToDoubleSeconds(absl::Now() - start_time_);
  const std::string code(absl::StatusCodeToString(outcome_.code()));
  const std::string description = absl::StrCat(
      "inputs=", inputs_, " events=", events_, " clock_s=", session_.clock_s());
  if (outcome_.ok() && spdlog::should_log(spdlog::level::debug)) {
    std::vector<LogField> fields = {
        {"event", "call"},   {"method", "Live"},       {"id", id_},
        {"peer", peer_},     {"request", description}, {"code", code},
        {"frames", frames_}, {"ms", seconds * 1e3}};
    LogFields(spdlog::level::debug,
              absl::StrCat("Live #", id_, " from ", peer_, " (", description,
                           "): OK, ", frames_, " frames in ",
                           absl::StrFormat("%.3f", seconds * 1e3), " ms"),
              fields.data(), fields.size());
  } else if (!outcome_.ok()) {
    service_->LogFailedCall(
        absl::StrCat("Live #", id_, " from ", peer_, " (", description,
                     ") failed: ", code, ": ", outcome_.message(), "; ",
                     frames_, " frames sent after ",
                     absl::StrFormat("%.3f", seconds * 1e3), " ms"),
        {{"event", "call"},
         {"method", "Live"},
         {"id", id_},
         {"peer", peer_},
         {"request", description},
         {"code", code},
         {"error", outcome_.message()},
         {"ended_by", ended_by_},
         {"frames", frames_},
         {"ms", seconds * 1e3}});
  }
  service_->metrics_.CallEnded(Method::kLive, outcome_.code(), seconds);
  if (admitted_) service_->ReleaseCall(client_);
  delete this;
}

}  // namespace headeye::server
