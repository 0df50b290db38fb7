// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0

#include "server/service.h"

#include <chrono>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/time/clock.h"
#include "absl/time/time.h"
#include "headeye/model/frame.h"
#include "headeye/model/numbers.h"
#include "headeye/model/plan.h"
#include "proto/wire.h"
#include "server/reactor_annotations.h"
#include "spdlog/spdlog.h"

namespace headeye::server {
namespace {

// The field a refusal names in the metrics for a body that does not parse.
constexpr char kRequestBodyField[] = "request";

// The request as logged: every field, numbers in shortest round-trip form
// so a logged request can be replayed exactly.
std::string DescribeRequest(const v1::GazeRequest& request) {
  const std::string mode = v1::SynthesisMode_IsValid(request.mode())
                               ? v1::SynthesisMode_Name(request.mode())
                               : absl::StrCat(static_cast<int>(request.mode()));
  return absl::StrCat(
      "angle_deg=", FormatShortest(request.angle_deg()),
      " display_time_s=", FormatShortest(request.display_time_s()),
      " fps=", FormatShortest(request.fps()), " mode=", mode,
      " model=", wire::ModelFromProto(request),
      " start_frame=", request.start_frame());
}

// Parses the raw request; INVALID_ARGUMENT naming the body otherwise.
absl::Status ParseRequest(const grpc::ByteBuffer& raw,
                          v1::GazeRequest* request) {
  // No message at all: the call ended before its request arrived (the
  // client cancelled, or gRPC's memory quota reset the stream).
  if (!raw.Valid()) {
    return absl::CancelledError(
        "the request never arrived (the client cancelled, or the server "
        "reset the stream under --memory_quota_mib)");
  }
  grpc::ByteBuffer copy(raw);  // Deserialize consumes its buffer.
  const size_t bytes = raw.Length();
  if (!grpc::SerializationTraits<v1::GazeRequest>::Deserialize(&copy, request)
           .ok()) {
    absl::Status status = absl::InvalidArgumentError(
        absl::StrCat(kMalformedRequestMessage, " (", bytes, " bytes)"));
    status.SetPayload(kFieldPayloadUrl, absl::Cord(kRequestBodyField));
    return status;
  }
  return absl::OkStatus();
}

// Names the field a failed status is about in the trailing metadata, where
// the client finds it (wire::kFieldMetadataKey).
void AttachField(grpc::CallbackServerContext* context,
                 const absl::Status& status) {
  const std::string field = InvalidField(status);
  if (!field.empty())
    context->AddTrailingMetadata(wire::kFieldMetadataKey, field);
}

double SecondsSince(absl::Time start) {
  return absl::ToDoubleSeconds(absl::Now() - start);
}

std::string DroppedNote(uint64_t dropped) {
  if (dropped == 0) return "";
  return absl::StrCat(" [", dropped,
                      " earlier lines about failed calls dropped by "
                      "--invalid_call_logs_per_second]");
}

}  // namespace

// One Synthesize call. Exactly one operation (initial metadata or a write)
// is outstanding from Begin until Finish, so the reactions that touch the
// members run one after another, never concurrently, and every path ends in
// Finish (a cancel fails the outstanding operation).
class HeadEyeServiceImpl::FrameStream final
    : public grpc::ServerWriteReactor<grpc::ByteBuffer> {
 public:
  FrameStream(HeadEyeServiceImpl* service, grpc::CallbackServerContext* context)
      : service_(service),
        context_(context),
        id_(service->next_call_id_.fetch_add(1, std::memory_order_relaxed)),
        peer_(context->peer()),
        start_time_(absl::Now()),
        connection_first_seen_(service->ConnectionFirstSeen(peer_)) {
    service_->metrics_.CallStarted(Method::kSynthesize);
  }

  void set_description(std::string description) {
    description_ = std::move(description);
  }
  void set_admitted() { admitted_ = true; }

  // Ends the call with `status` before any frame.
  void Fail(const absl::Status& status) {
    outcome_ = status;
    refused_ = true;
    service_->CountRefusal(status);
    AttachField(context_, status);
    HEADEYE_OPERATION_START(this);
    Finish(wire::ToGrpcStatus(status));
  }

  // Streams frames [start_frame, plan.frame_count); start_frame must be
  // valid (CheckStartFrame).
  void Begin(GazePlan plan, uint32_t start_frame) {
    plan_ = std::move(plan);
    first_ = start_frame;
    next_ = start_frame;
    // Initial metadata goes out alone and first: a buffer_hint write before
    // it has been sent would leave the headers buffered with the frames and
    // the stream hanging.
    HEADEYE_OPERATION_START(this);
    StartSendInitialMetadata();
  }

  void OnSendInitialMetadataDone(bool ok) override {
    HEADEYE_REACTION_BEGIN(this);
    if (!ok) return EndEarly();
    WriteNext();
  }

  void OnWriteDone(bool ok) override {
    HEADEYE_REACTION_BEGIN(this);
    if (!ok) return EndEarly();
    WriteNext();
  }

  void OnDone() override {
    HEADEYE_REACTION_BEGIN(this);
    const uint32_t generated = next_ - first_;
    const double seconds = SecondsSince(start_time_);
    const std::string code(absl::StatusCodeToString(outcome_.code()));
    if (outcome_.ok()) {
      Log(spdlog::level::debug,
          absl::StrCat("Synthesize #", id_, " from ", peer_, " (", description_,
                       "): OK, ", generated, " frames generated [", first_,
                       ", ", next_, ") in ",
                       absl::StrFormat("%.3f", seconds * 1e3), " ms"),
          {{"event", "call"},
           {"method", "Synthesize"},
           {"id", id_},
           {"peer", peer_},
           {"request", description_},
           {"code", code},
           {"frames", generated},
           {"ms", seconds * 1e3}});
    } else {
      // Frames generated of those asked for: how early generation stopped.
      const uint32_t asked = refused_ ? 0 : plan_.frame_count - first_;
      service_->LogFailedCall(
          absl::StrCat("Synthesize #", id_, " from ", peer_, " (", description_,
                       ") failed: ", code, ": ", outcome_.message(), "; ",
                       generated, " of ", asked, " frames generated after ",
                       absl::StrFormat("%.3f", seconds * 1e3), " ms"),
          {{"event", "call"},
           {"method", "Synthesize"},
           {"id", id_},
           {"peer", peer_},
           {"request", description_},
           {"code", code},
           {"error", outcome_.message()},
           {"ended_by", ended_by_},
           {"frames", generated},
           {"frames_asked", asked},
           {"ms", seconds * 1e3}});
    }
    service_->metrics_.CallEnded(Method::kSynthesize, outcome_.code(), seconds);
    if (admitted_) service_->ReleaseCall();
    delete this;
  }

 private:
  // Evaluates frame next_ and writes it; the last frame goes with the OK
  // status in one operation.
  void WriteNext() {
    wire::FrameToProto(EvaluateFrame(plan_, next_), &frame_);
    ++next_;
    service_->frames_generated_.fetch_add(1, std::memory_order_relaxed);
    bool own_buffer = false;
    buffer_.Clear();
    grpc::SerializationTraits<v1::HeadEyeFrame>::Serialize(frame_, &buffer_,
                                                           &own_buffer);
    service_->metrics_.FrameSent(buffer_.Length());
    // Nothing of the stream is touched once the write has started: its
    // completion may run on another thread at once.
    const bool last = next_ == plan_.frame_count;
    HEADEYE_OPERATION_START(this);
    if (last) {
      StartWriteAndFinish(&buffer_, grpc::WriteOptions(), grpc::Status::OK);
    } else {
      StartWrite(&buffer_, grpc::WriteOptions().set_buffer_hint());
    }
  }

  void EndEarly() {
    outcome_ = service_->WhyCut(context_, connection_first_seen_);
    ended_by_ =
        outcome_.code() == absl::StatusCode::kCancelled ? "client" : "server";
    const grpc::Status status = wire::ToGrpcStatus(outcome_);
    HEADEYE_OPERATION_START(this);
    Finish(status);
  }

  HeadEyeServiceImpl* const service_;
  grpc::CallbackServerContext* const context_;
  const uint64_t id_;
  const std::string peer_;
  const absl::Time start_time_;
  const absl::Time connection_first_seen_;
  std::string description_ = "unparsed";
  bool admitted_ = false;
  bool refused_ = false;
  std::string ended_by_ = "server";
  GazePlan plan_;
  uint32_t first_ = 0;
  uint32_t next_ = 0;
  // The frame being written and its serialized form; gRPC reads the buffer
  // until the write has completed, and both are reused only after that.
  v1::HeadEyeFrame frame_;
  grpc::ByteBuffer buffer_;
  absl::Status outcome_;
};

HeadEyeServiceImpl::HeadEyeServiceImpl(const ModelTables& tables,
                                       const ServiceOptions& options)
    : owned_models_(std::make_unique<ModelRegistry>(tables)),
      models_(owned_models_.get()),
      options_(options),
      failed_call_logs_(options.invalid_call_logs_per_second) {}

HeadEyeServiceImpl::HeadEyeServiceImpl(const ModelRegistry* models,
                                       const ServiceOptions& options)
    : models_(models),
      options_(options),
      failed_call_logs_(options.invalid_call_logs_per_second) {}

HeadEyeServiceImpl::~HeadEyeServiceImpl() {
  if (const uint64_t dropped = failed_call_logs_.TakeDropped(); dropped > 0) {
    Log(spdlog::level::warn,
        absl::StrCat(dropped,
                     " lines about failed calls were dropped by "
                     "--invalid_call_logs_per_second since the last one"),
        {{"event", "log_lines_dropped"}, {"dropped_lines", dropped}});
  }
}

bool HeadEyeServiceImpl::AdmitCall() {
  if (calls_in_flight_.fetch_add(1, std::memory_order_relaxed) >=
      options_.max_calls_total) {
    calls_in_flight_.fetch_sub(1, std::memory_order_relaxed);
    return false;
  }
  return true;
}

void HeadEyeServiceImpl::ReleaseCall() {
  calls_in_flight_.fetch_sub(1, std::memory_order_relaxed);
}

absl::Time HeadEyeServiceImpl::ConnectionFirstSeen(const std::string& peer) {
  const absl::Time now = absl::Now();
  std::lock_guard<std::mutex> lock(connections_mutex_);
  auto [it, inserted] = connection_first_seen_.emplace(peer, now);
  if (inserted && ++connection_inserts_ % 1024 == 0) {
    // A connection lives at most its jittered age plus the grace; entries
    // older than that belong to closed connections.
    const absl::Duration longest =
        options_.max_connection_age == absl::ZeroDuration()
            ? absl::Hours(24)
            : options_.max_connection_age * 1.1 +
                  options_.max_connection_age_grace + absl::Seconds(1);
    for (auto e = connection_first_seen_.begin();
         e != connection_first_seen_.end();) {
      e = now - e->second > longest ? connection_first_seen_.erase(e)
                                    : std::next(e);
    }
  }
  return it->second;
}

absl::Status HeadEyeServiceImpl::WhyCut(
    const grpc::CallbackServerContext* context,
    absl::Time connection_first_seen) const {
  // The server's copy of the deadline is the client's shifted later by the
  // request's transit (it travels as a relative timeout), so the client's
  // own timer can fire, and its cancel arrive, just before the server's
  // copy has passed: a cut within kDeadlineSlack of the deadline is the
  // deadline.
  constexpr std::chrono::milliseconds kDeadlineSlack(250);
  if (context->deadline() <=
      std::chrono::system_clock::now() + kDeadlineSlack) {
    return absl::DeadlineExceededError(
        "ended by the server: the call's deadline passed");
  }
  if (shutting_down_.load()) {
    return absl::UnavailableError(absl::StrCat(
        "ended by the server: it is shutting down and the call outlived "
        "--shutdown_grace (",
        absl::FormatDuration(options_.shutdown_grace), ")"));
  }
  // gRPC cuts the calls of a connection past its (jittered, at least 0.9 x)
  // age once the age grace has run out. The connection is at least as old
  // as the first call seen on it.
  if (options_.max_connection_age > absl::ZeroDuration() &&
      absl::Now() - connection_first_seen >=
          options_.max_connection_age * 0.9 +
              options_.max_connection_age_grace - absl::Milliseconds(50)) {
    return absl::UnavailableError(absl::StrCat(
        "ended by the server: its connection reached --max_connection_age (",
        absl::FormatDuration(options_.max_connection_age),
        ") and the call outlived --max_connection_age_grace (",
        absl::FormatDuration(options_.max_connection_age_grace), ")"));
  }
  return absl::CancelledError("the client cancelled or went away");
}

void HeadEyeServiceImpl::LogFailedCall(absl::string_view text,
                                       std::initializer_list<LogField> fields) {
  if (!spdlog::should_log(spdlog::level::warn)) return;
  uint64_t dropped = 0;
  if (!failed_call_logs_.Allow(&dropped)) {
    metrics_.LogLinesDropped(1);
    return;
  }
  if (log_format() == LogFormat::kText) {
    Log(spdlog::level::warn, absl::StrCat(text, DroppedNote(dropped)));
    return;
  }
  // JSON: the event's fields and the count of lines dropped before it.
  std::vector<LogField> all(fields);
  all.emplace_back("dropped_lines", dropped);
  LogFields(spdlog::level::warn, text, all.data(), all.size());
}

void HeadEyeServiceImpl::CountRefusal(const absl::Status& status) {
  if (status.code() == absl::StatusCode::kResourceExhausted) {
    // The frame cap names itself as the status's field; the call cap not.
    const std::string limit = InvalidField(status);
    metrics_.LimitRejected(limit.empty() ? "max_calls_total" : limit);
    return;
  }
  if (status.code() == absl::StatusCode::kCancelled) return;
  const std::string field = InvalidField(status);
  metrics_.RequestRejected(field.empty() ? "unknown" : field);
}

grpc::ServerWriteReactor<grpc::ByteBuffer>* HeadEyeServiceImpl::Synthesize(
    grpc::CallbackServerContext* context, const grpc::ByteBuffer* raw) {
  auto* stream = new FrameStream(this, context);
  v1::GazeRequest request;
  if (absl::Status parsed = ParseRequest(*raw, &request); !parsed.ok()) {
    stream->Fail(parsed);
    return stream;
  }
  stream->set_description(DescribeRequest(request));
  if (!AdmitCall()) {
    stream->Fail(absl::ResourceExhaustedError(absl::StrCat(
        "the server is at its limit of ", options_.max_calls_total,
        " calls in flight (--max_calls_total); retry later, with backoff")));
    return stream;
  }
  stream->set_admitted();
  absl::StatusOr<GazeRequest> model_request = wire::RequestFromProto(request);
  absl::StatusOr<const ModelTables*> tables = models_->Find(request.model());
  absl::StatusOr<GazePlan> plan = !model_request.ok() ? model_request.status()
                                  : !tables.ok()
                                      ? tables.status()
                                      : MakeGazePlan(*model_request, **tables);
  const absl::Status status =
      plan.ok() ? CheckStartFrame(*plan, request.start_frame()) : plan.status();
  if (status.ok()) {
    stream->Begin(*std::move(plan), request.start_frame());
  } else {
    stream->Fail(status);
  }
  return stream;
}

grpc::ServerUnaryReactor* HeadEyeServiceImpl::Plan(
    grpc::CallbackServerContext* context, const grpc::ByteBuffer* raw,
    grpc::ByteBuffer* response) {
  const uint64_t id = next_call_id_.fetch_add(1, std::memory_order_relaxed);
  const absl::Time start = absl::Now();
  metrics_.CallStarted(Method::kPlan);
  ConnectionFirstSeen(context->peer());
  v1::GazeRequest request;
  absl::Status status = ParseRequest(*raw, &request);
  const std::string description =
      status.ok() ? DescribeRequest(request) : "unparsed";
  bool admitted = false;
  absl::StatusOr<GazePlan> plan = absl::UnknownError("not planned");
  if (!status.ok()) {
    plan = status;
  } else if (admitted = AdmitCall(); !admitted) {
    plan = absl::ResourceExhaustedError(absl::StrCat(
        "the server is at its limit of ", options_.max_calls_total,
        " calls in flight (--max_calls_total); retry later, with backoff"));
  } else {
    absl::StatusOr<GazeRequest> model_request = wire::RequestFromProto(request);
    absl::StatusOr<const ModelTables*> tables = models_->Find(request.model());
    plan = !model_request.ok() ? model_request.status()
           : !tables.ok()      ? tables.status()
                               : MakeGazePlan(*model_request, **tables);
  }
  const std::string code(absl::StatusCodeToString(plan.status().code()));
  if (plan.ok()) {
    v1::GazePlan proto;
    wire::PlanToProto(*plan, &proto);
    proto.set_model(wire::ModelFromProto(request));
    bool own_buffer = false;
    grpc::SerializationTraits<v1::GazePlan>::Serialize(proto, response,
                                                       &own_buffer);
    metrics_.ResponseSent(response->Length());
    Log(spdlog::level::debug,
        absl::StrCat("Plan #", id, " from ", context->peer(), " (", description,
                     "): OK, N = ", plan->frame_count, " in ",
                     absl::StrFormat("%.3f", SecondsSince(start) * 1e3), " ms"),
        {{"event", "call"},
         {"method", "Plan"},
         {"id", id},
         {"peer", context->peer()},
         {"request", description},
         {"code", code},
         {"frames", plan->frame_count},
         {"ms", SecondsSince(start) * 1e3}});
  } else {
    CountRefusal(plan.status());
    LogFailedCall(
        absl::StrCat("Plan #", id, " from ", context->peer(), " (", description,
                     ") failed: ", code, ": ", plan.status().message()),
        {{"event", "call"},
         {"method", "Plan"},
         {"id", id},
         {"peer", context->peer()},
         {"request", description},
         {"code", code},
         {"error", plan.status().message()},
         {"ended_by", "server"},
         {"ms", SecondsSince(start) * 1e3}});
    AttachField(context, plan.status());
  }
  if (admitted) ReleaseCall();
  metrics_.CallEnded(Method::kPlan, plan.status().code(), SecondsSince(start));
  grpc::ServerUnaryReactor* reactor = context->DefaultReactor();
  reactor->Finish(wire::ToGrpcStatus(plan.status()));
  return reactor;
}

grpc::ServerUnaryReactor* HeadEyeServiceImpl::ListModels(
    grpc::CallbackServerContext* context,
    const v1::ListModelsRequest* /*request*/,
    v1::ListModelsResponse* response) {
  for (const auto& model : models_->models()) {
    v1::ModelInfo* info = response->add_models();
    info->set_name(model->name);
    info->set_content_sha256(model->content_sha256);
    info->set_description(model->description);
  }
  Log(spdlog::level::debug,
      absl::StrCat("ListModels from ", context->peer(), ": ",
                   response->models_size(), " models"),
      {{"event", "call"},
       {"method", "ListModels"},
       {"peer", context->peer()},
       {"code", "OK"}});
  grpc::ServerUnaryReactor* reactor = context->DefaultReactor();
  reactor->Finish(grpc::Status::OK);
  return reactor;
}

}  // namespace headeye::server
