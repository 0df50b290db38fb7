// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0

#include "server/service.h"

#include <chrono>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/cord.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/time/clock.h"
#include "absl/time/time.h"
#include "headeye/model/clip.h"
#include "headeye/model/numbers.h"
#include "headeye/model/plan.h"
#include "headeye/model/script.h"
#include "proto/wire.h"
#include "server/clip_stream.h"
#include "spdlog/spdlog.h"

namespace headeye::server {
namespace {

// The field a refusal names in the metrics for a body that does not parse.
constexpr char kRequestBodyField[] = "request";
// The limit a script longer than --max_frames_per_call names.
constexpr char kFrameCapLimit[] = "max_frames_per_call";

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

// The script as logged: its shape, not its targets (up to 10000 of them);
// numbers in shortest round-trip form.
std::string DescribeScript(const v1::GazeScript& script) {
  const std::string mode = v1::SynthesisMode_IsValid(script.mode())
                               ? v1::SynthesisMode_Name(script.mode())
                               : absl::StrCat(static_cast<int>(script.mode()));
  return absl::StrCat(
      "targets=", script.targets_size(), " fps=", FormatShortest(script.fps()),
      " mode=", mode, " end_time_s=", FormatShortest(script.end_time_s()),
      " blinks=", script.blinks() ? "true" : "false", " seed=", script.seed(),
      " model=\"", script.model(), "\" start_frame=", script.start_frame(),
      " frames_per_chunk=", script.frames_per_chunk());
}

// Parses the raw request into `message`; INVALID_ARGUMENT naming the body
// (`malformed`, and its size) otherwise.
template <typename Message>
absl::Status ParseBody(const grpc::ByteBuffer& raw, const char* malformed,
                       Message* message) {
  // No message at all: the call ended before its request arrived (the
  // client cancelled, or gRPC's memory quota reset the stream).
  if (!raw.Valid()) {
    return absl::CancelledError(
        "the request never arrived (the client cancelled, or the server "
        "reset the stream under --memory_quota_mib)");
  }
  grpc::ByteBuffer copy(raw);  // Deserialize consumes its buffer.
  const size_t bytes = raw.Length();
  if (!grpc::SerializationTraits<Message>::Deserialize(&copy, message).ok()) {
    absl::Status status = absl::InvalidArgumentError(
        absl::StrCat(malformed, " (", bytes, " bytes)"));
    status.SetPayload(kFieldPayloadUrl, absl::Cord(kRequestBodyField));
    return status;
  }
  return absl::OkStatus();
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

absl::Status HeadEyeServiceImpl::CallLimitError() const {
  return absl::ResourceExhaustedError(absl::StrCat(
      "the server is at its limit of ", options_.max_calls_total,
      " calls in flight (--max_calls_total); retry later, with backoff"));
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

void HeadEyeServiceImpl::AttachField(grpc::CallbackServerContext* context,
                                     const absl::Status& status) {
  const std::string field = InvalidField(status);
  if (!field.empty())
    context->AddTrailingMetadata(wire::kFieldMetadataKey, field);
}

absl::StatusOr<Clip> HeadEyeServiceImpl::ShiftClip(
    const v1::GazeRequest& request) const {
  absl::StatusOr<const ModelTables*> tables = models_->Find(request.model());
  if (!tables.ok()) return tables.status();
  absl::StatusOr<Clip> clip = Clip::MakeShift(wire::ToModel(request), **tables);
  if (!clip.ok()) return wire::InWireTerms(clip.status(), request.mode());
  return clip;
}

absl::StatusOr<Clip> HeadEyeServiceImpl::ScriptClip(
    const v1::GazeScript& script) const {
  absl::StatusOr<const ModelTables*> tables = models_->Find(script.model());
  if (!tables.ok()) return tables.status();
  absl::StatusOr<Clip> clip = Clip::Make(wire::ToModel(script), **tables);
  if (!clip.ok()) return wire::InWireTerms(clip.status(), script.mode());
  return clip;
}

grpc::ServerWriteReactor<grpc::ByteBuffer>* HeadEyeServiceImpl::Synthesize(
    grpc::CallbackServerContext* context, const grpc::ByteBuffer* raw) {
  auto* stream = new ClipStream<FramePerMessage>(this, context);
  v1::GazeRequest request;
  if (absl::Status parsed = ParseBody(*raw, kMalformedRequestMessage, &request);
      !parsed.ok()) {
    stream->Fail(parsed);
    return stream;
  }
  stream->set_description(DescribeRequest(request));
  if (!AdmitCall()) {
    stream->Fail(CallLimitError());
    return stream;
  }
  stream->set_admitted();
  absl::StatusOr<Clip> clip = ShiftClip(request);
  const absl::Status status =
      clip.ok() ? clip->CheckStartFrame(request.start_frame()) : clip.status();
  if (!status.ok()) {
    stream->Fail(status);
    return stream;
  }
  stream->Begin(*std::move(clip), request.start_frame(), 1);
  return stream;
}

grpc::ServerWriteReactor<grpc::ByteBuffer>*
HeadEyeServiceImpl::SynthesizeScript(grpc::CallbackServerContext* context,
                                     const grpc::ByteBuffer* raw) {
  auto* stream = new ClipStream<FrameChunks>(this, context);
  v1::GazeScript request;
  if (absl::Status parsed = ParseBody(*raw, kMalformedScriptMessage, &request);
      !parsed.ok()) {
    stream->Fail(parsed);
    return stream;
  }
  stream->set_description(DescribeScript(request));
  if (!AdmitCall()) {
    stream->Fail(CallLimitError());
    return stream;
  }
  stream->set_admitted();
  // The script's fields, then frames_per_chunk, start_frame and the frame
  // cap: the order the contract's error table is checked in.
  absl::StatusOr<Clip> clip = ScriptClip(request);
  absl::Status status = clip.status();
  if (status.ok()) {
    status = wire::CheckFramesPerChunk(request.frames_per_chunk());
  }
  if (status.ok()) status = clip->CheckStartFrame(request.start_frame());
  if (status.ok() && clip->frame_count() - request.start_frame() >
                         options_.max_frames_per_call) {
    status = absl::ResourceExhaustedError(absl::StrCat(
        "the script asks for ", clip->frame_count() - request.start_frame(),
        " frames from start_frame ", request.start_frame(),
        "; this server serves at most ", options_.max_frames_per_call,
        " per call (--max_frames_per_call)"));
    status.SetPayload(kFieldPayloadUrl, absl::Cord(kFrameCapLimit));
  }
  if (!status.ok()) {
    stream->Fail(status);
    return stream;
  }
  const uint32_t frames_per_chunk = request.frames_per_chunk() == 0
                                        ? kDefaultFramesPerChunk
                                        : request.frames_per_chunk();
  stream->Begin(*std::move(clip), request.start_frame(), frames_per_chunk);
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
  const absl::Status parsed =
      ParseBody(*raw, kMalformedRequestMessage, &request);
  const std::string description =
      parsed.ok() ? DescribeRequest(request) : "unparsed";
  const bool admitted = parsed.ok() && AdmitCall();
  const absl::StatusOr<Clip> clip = !parsed.ok() ? parsed
                                    : admitted   ? ShiftClip(request)
                                                 : CallLimitError();
  const absl::Status status = clip.status();
  const std::string code(absl::StatusCodeToString(status.code()));
  if (clip.ok()) {
    const GazePlan& plan = *clip->plan();
    v1::GazePlan proto;
    wire::PlanToProto(plan, &proto);
    proto.set_model(wire::ModelFromProto(request));
    bool own_buffer = false;
    grpc::SerializationTraits<v1::GazePlan>::Serialize(proto, response,
                                                       &own_buffer);
    metrics_.ResponseSent(response->Length());
    Log(spdlog::level::debug,
        absl::StrCat("Plan #", id, " from ", context->peer(), " (", description,
                     "): OK, N = ", plan.frame_count, " in ",
                     absl::StrFormat("%.3f", SecondsSince(start) * 1e3), " ms"),
        {{"event", "call"},
         {"method", "Plan"},
         {"id", id},
         {"peer", context->peer()},
         {"request", description},
         {"code", code},
         {"frames", plan.frame_count},
         {"ms", SecondsSince(start) * 1e3}});
  } else {
    CountRefusal(status);
    LogFailedCall(
        absl::StrCat("Plan #", id, " from ", context->peer(), " (", description,
                     ") failed: ", code, ": ", status.message()),
        {{"event", "call"},
         {"method", "Plan"},
         {"id", id},
         {"peer", context->peer()},
         {"request", description},
         {"code", code},
         {"error", status.message()},
         {"ended_by", "server"},
         {"ms", SecondsSince(start) * 1e3}});
    AttachField(context, status);
  }
  if (admitted) ReleaseCall();
  metrics_.CallEnded(Method::kPlan, status.code(), SecondsSince(start));
  grpc::ServerUnaryReactor* reactor = context->DefaultReactor();
  reactor->Finish(wire::ToGrpcStatus(status));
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
