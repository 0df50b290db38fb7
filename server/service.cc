// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0

#include "server/service.h"

#include <algorithm>
#include <chrono>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/cord.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/time/clock.h"
#include "absl/time/time.h"
#include "headeye/model/clip.h"
#include "headeye/model/numbers.h"
#include "headeye/model/plan.h"
#include "headeye/model/script.h"
#include "proto/behaviour_wire.h"
#include "proto/wire.h"
#include "server/clip_stream.h"
#include "server/live_stream.h"
#include "spdlog/spdlog.h"

namespace headeye::server {
namespace {

// The field a refusal names in the metrics for a body that does not parse.
constexpr char kRequestBodyField[] = "request";
// The limit a script longer than --max_frames_per_call names.
constexpr char kFrameCapLimit[] = "max_frames_per_call";
// The limit a client past its share of the call slots names.
constexpr char kCallShareLimit[] = "max_calls_per_client";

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

// A behaviour request as logged: its script's shape and its spans' count.
std::string DescribeBehaviour(const v1::BehaviourRequest& request) {
  return absl::StrCat("spans=", request.spans_size(), " ",
                      DescribeScript(request.script()));
}

// A status about one of a script's own fields (frames_per_chunk,
// start_frame) named as a behaviour request's: under "script.".
absl::Status UnderScript(absl::Status status) {
  const std::string field = InvalidField(status);
  if (field.empty() || absl::StartsWith(field, "script.")) return status;
  const std::string message(status.message());
  absl::Status named(status.code(), absl::StartsWith(message, field)
                                        ? absl::StrCat("script.", message)
                                        : message);
  named.SetPayload(kFieldPayloadUrl,
                   absl::Cord(absl::StrCat("script.", field)));
  return named;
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

// Set on the stall watchdog's thread: a stream whose last reaction runs
// inline in the watchdog's TryCancel unregisters without the lock the
// watchdog holds.
thread_local bool tl_on_watchdog = false;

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

int CallsPerClient(const ServiceOptions& options) {
  if (options.max_calls_per_client > 0) {
    return std::min(options.max_calls_per_client, options.max_calls_total);
  }
  return std::max(1, options.max_calls_total / kDefaultCallShareDivisor);
}

std::string ClientOf(const grpc::ServerContextBase& context,
                     const std::string& client_metadata_key) {
  if (!client_metadata_key.empty()) {
    const auto& metadata = context.client_metadata();
    const auto it = metadata.find(client_metadata_key);
    if (it != metadata.end() && !it->second.empty()) {
      // Bounded: the value names a metrics label and log fields.
      constexpr size_t kMaxForwardedClientBytes = 64;
      return absl::StrCat(
          "forwarded:", absl::string_view(it->second.data(),
                                          std::min(it->second.size(),
                                                   kMaxForwardedClientBytes)));
    }
  }
  const std::shared_ptr<const grpc::AuthContext> auth = context.auth_context();
  if (auth != nullptr && auth->IsPeerAuthenticated()) {
    const std::vector<grpc::string_ref> identity = auth->GetPeerIdentity();
    if (!identity.empty()) {
      return absl::StrCat(
          "x509:", absl::string_view(identity[0].data(), identity[0].size()));
    }
  }
  return ClientOfPeer(context.peer());
}

std::string ClientOfPeer(std::string peer) {
  // "ipv4:10.1.2.3:5678", "ipv6:%5B::1%5D:5678": the port is what follows
  // the last colon; each connection of one host has its own.
  if (absl::StartsWith(peer, "ipv4:") || absl::StartsWith(peer, "ipv6:")) {
    const size_t colon = peer.rfind(':');
    if (colon > 5 && colon + 1 < peer.size() &&
        peer.find_first_not_of("0123456789", colon + 1) == std::string::npos) {
      peer.resize(colon);
    }
  }
  return peer;
}

HeadEyeServiceImpl::HeadEyeServiceImpl(const ModelTables& tables,
                                       const ServiceOptions& options)
    : owned_models_(std::make_unique<ModelRegistry>(tables)),
      models_(owned_models_.get()),
      options_(options),
      failed_call_logs_(options.invalid_call_logs_per_second),
      calls_per_client_(CallsPerClient(options)) {
  StartWatchdog();
}

HeadEyeServiceImpl::HeadEyeServiceImpl(const ModelRegistry* models,
                                       const ServiceOptions& options)
    : models_(models),
      options_(options),
      failed_call_logs_(options.invalid_call_logs_per_second),
      calls_per_client_(CallsPerClient(options)) {
  StartWatchdog();
}

void HeadEyeServiceImpl::StartWatchdog() {
  if (options_.stream_stall_timeout <= absl::ZeroDuration()) return;
  watchdog_ = std::thread([this] { RunStallWatchdog(); });
}

void HeadEyeServiceImpl::RunStallWatchdog() {
  tl_on_watchdog = true;
  const absl::Duration timeout = options_.stream_stall_timeout;
  // A stall is seen between one and 1.125 timeouts after the last
  // completion.
  const absl::Duration period =
      std::clamp(timeout / 8, absl::Milliseconds(10), absl::Seconds(1));
  std::unique_lock<std::mutex> lock(watch_mutex_);
  std::vector<StreamWatch*> stalled;
  while (!watch_stop_) {
    watch_wake_.wait_for(lock, absl::ToChronoNanoseconds(period));
    if (watch_stop_) break;
    const absl::Time now = absl::Now();
    stalled.clear();
    for (StreamWatch* watch : watches_) {
      const uint64_t done = watch->completions.load(std::memory_order_relaxed);
      if (done != watch->seen) {
        watch->seen = done;
        watch->seen_at = now;
      } else if (now - watch->seen_at >= timeout &&
                 !watch->stalled.load(std::memory_order_relaxed)) {
        stalled.push_back(watch);
      }
    }
    // TryCancel may run the stream's reactions, its OnDone included, on
    // this thread at once; OnDone unregisters (Unwatch, lock-free here),
    // so each watch is checked to be still registered before it is used.
    for (StreamWatch* watch : stalled) {
      if (watches_.count(watch) == 0) continue;
      watch->stalled.store(true, std::memory_order_relaxed);
      metrics_.StreamStalled();
      watch->context->TryCancel();
    }
  }
}

void HeadEyeServiceImpl::Watch(StreamWatch* watch) {
  if (!watchdog_.joinable()) return;
  std::lock_guard<std::mutex> lock(watch_mutex_);
  watch->seen = watch->completions.load(std::memory_order_relaxed);
  watch->seen_at = absl::Now();
  watches_.insert(watch);
}

void HeadEyeServiceImpl::Unwatch(StreamWatch* watch) {
  if (!watchdog_.joinable()) return;
  if (tl_on_watchdog) {  // The watchdog holds watch_mutex_.
    watches_.erase(watch);
    return;
  }
  std::lock_guard<std::mutex> lock(watch_mutex_);
  watches_.erase(watch);
}

HeadEyeServiceImpl::~HeadEyeServiceImpl() {
  if (watchdog_.joinable()) {
    {
      std::lock_guard<std::mutex> lock(watch_mutex_);
      watch_stop_ = true;
    }
    watch_wake_.notify_all();
    watchdog_.join();
  }
  if (const uint64_t dropped = failed_call_logs_.TakeDropped(); dropped > 0) {
    Log(spdlog::level::warn,
        absl::StrCat(dropped,
                     " lines about failed calls were dropped by "
                     "--invalid_call_logs_per_second since the last one"),
        {{"event", "log_lines_dropped"}, {"dropped_lines", dropped}});
  }
}

absl::Status HeadEyeServiceImpl::AdmitCall(const std::string& client,
                                           grpc::ServerContextBase* context) {
  const int64_t retry_ms = absl::ToInt64Milliseconds(kCallRefusalRetryAfter);
  absl::Status refusal;
  {
    std::lock_guard<std::mutex> lock(calls_mutex_);
    if (calls_in_flight_ >= options_.max_calls_total) {
      refusal = absl::ResourceExhaustedError(absl::StrCat(
          "the server is at its limit of ", options_.max_calls_total,
          " calls in flight (--max_calls_total); retry after ", retry_ms,
          " ms, with backoff"));
    } else {
      auto held = calls_by_client_.find(client);
      if (held == calls_by_client_.end() || held->second < calls_per_client_) {
        if (held == calls_by_client_.end()) {
          held = calls_by_client_.emplace(client, 0).first;
        }
        ++held->second;
        ++calls_in_flight_;
        return absl::OkStatus();
      }
      refusal = absl::ResourceExhaustedError(absl::StrCat(
          "client ", client, " is at its share of the server's calls: ",
          held->second, " in flight (--max_calls_per_client; ",
          "--max_calls_total is ", options_.max_calls_total, "); retry after ",
          retry_ms, " ms, once one of them has ended"));
      refusal.SetPayload(kFieldPayloadUrl, absl::Cord(kCallShareLimit));
    }
  }
  if (InvalidField(refusal) == kCallShareLimit) metrics_.ClientRefused(client);
  context->AddTrailingMetadata(kRetryPushbackKey, absl::StrCat(retry_ms));
  return refusal;
}

void HeadEyeServiceImpl::ReleaseCall(const std::string& client) {
  std::lock_guard<std::mutex> lock(calls_mutex_);
  --calls_in_flight_;
  auto held = calls_by_client_.find(client);
  if (held != calls_by_client_.end() && --held->second == 0) {
    calls_by_client_.erase(held);
  }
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
  const std::string client = ClientOf(*context, options_.client_metadata_key);
  if (absl::Status admitted = AdmitCall(client, context); !admitted.ok()) {
    stream->Fail(admitted);
    return stream;
  }
  stream->set_admitted(client);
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

template <typename Encoding>
void HeadEyeServiceImpl::StreamScript(ClipStream<Encoding>* stream,
                                      const v1::GazeScript& request) {
  const bool behaviour = Encoding::kMethod == Method::kSynthesizeBehaviour;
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
    stream->Fail(behaviour ? UnderScript(status) : status);
    return;
  }
  const uint32_t frames_per_chunk = request.frames_per_chunk() == 0
                                        ? kDefaultFramesPerChunk
                                        : request.frames_per_chunk();
  stream->Begin(*std::move(clip), request.start_frame(), frames_per_chunk);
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
  const std::string client = ClientOf(*context, options_.client_metadata_key);
  if (absl::Status admitted = AdmitCall(client, context); !admitted.ok()) {
    stream->Fail(admitted);
    return stream;
  }
  stream->set_admitted(client);
  StreamScript(stream, request);
  return stream;
}

absl::StatusOr<v1::GazeScript> HeadEyeServiceImpl::BehaviourScript(
    const v1::BehaviourRequest& request) const {
  const v1::GazeScript& asked = request.script();
  absl::StatusOr<const ModelTables*> tables = models_->Find(asked.model());
  if (!tables.ok()) return UnderScript(tables.status());
  absl::StatusOr<GazeScript> script =
      wire::ExpandBehaviourRequest(request, **tables);
  if (!script.ok()) return script.status();
  return wire::ScriptToProto(*script, asked.start_frame(),
                             asked.frames_per_chunk(), asked.model());
}

grpc::ServerWriteReactor<grpc::ByteBuffer>*
HeadEyeServiceImpl::SynthesizeBehaviour(grpc::CallbackServerContext* context,
                                        const grpc::ByteBuffer* raw) {
  auto* stream = new ClipStream<BehaviourChunks>(this, context);
  v1::BehaviourRequest request;
  if (absl::Status parsed =
          ParseBody(*raw, kMalformedBehaviourMessage, &request);
      !parsed.ok()) {
    stream->Fail(parsed);
    return stream;
  }
  stream->set_description(DescribeBehaviour(request));
  const std::string client = ClientOf(*context, options_.client_metadata_key);
  if (absl::Status admitted = AdmitCall(client, context); !admitted.ok()) {
    stream->Fail(admitted);
    return stream;
  }
  stream->set_admitted(client);
  absl::StatusOr<v1::GazeScript> script = BehaviourScript(request);
  if (!script.ok()) {
    stream->Fail(script.status());
    return stream;
  }
  StreamScript(stream, *script);
  return stream;
}

template <typename Request, typename Answer>
grpc::ServerUnaryReactor* HeadEyeServiceImpl::Unary(
    grpc::CallbackServerContext* context, const grpc::ByteBuffer* raw,
    grpc::ByteBuffer* response, Method method, const char* name,
    const char* malformed, std::string (*describe)(const Request&),
    const std::function<absl::StatusOr<Answer>(const Request&)>& answer,
    UnarySummary (*summary)(const Answer&)) {
  const uint64_t id = next_call_id_.fetch_add(1, std::memory_order_relaxed);
  const absl::Time start = absl::Now();
  metrics_.CallStarted(method);
  ConnectionFirstSeen(context->peer());
  Request request;
  const absl::Status parsed = ParseBody(*raw, malformed, &request);
  const std::string description = parsed.ok() ? describe(request) : "unparsed";
  const std::string client = ClientOf(*context, options_.client_metadata_key);
  const absl::Status admission =
      parsed.ok() ? AdmitCall(client, context) : parsed;
  const bool admitted = parsed.ok() && admission.ok();
  const absl::StatusOr<Answer> result =
      admitted ? answer(request) : absl::StatusOr<Answer>(admission);
  const absl::Status status = result.status();
  const std::string code(absl::StatusCodeToString(status.code()));
  if (result.ok()) {
    bool own_buffer = false;
    grpc::SerializationTraits<Answer>::Serialize(*result, response,
                                                 &own_buffer);
    metrics_.ResponseSent(response->Length());
    const UnarySummary said = summary(*result);
    Log(spdlog::level::debug,
        absl::StrCat(name, " #", id, " from ", context->peer(), " (",
                     description, "): OK, ", said.text, " in ",
                     absl::StrFormat("%.3f", SecondsSince(start) * 1e3), " ms"),
        {{"event", "call"},
         {"method", name},
         {"id", id},
         {"peer", context->peer()},
         {"request", description},
         {"code", code},
         {said.field, said.value},
         {"ms", SecondsSince(start) * 1e3}});
  } else {
    CountRefusal(status);
    LogFailedCall(
        absl::StrCat(name, " #", id, " from ", context->peer(), " (",
                     description, ") failed: ", code, ": ", status.message()),
        {{"event", "call"},
         {"method", name},
         {"id", id},
         {"peer", context->peer()},
         {"request", description},
         {"code", code},
         {"error", status.message()},
         {"ended_by", "server"},
         {"ms", SecondsSince(start) * 1e3}});
    AttachField(context, status);
  }
  if (admitted) ReleaseCall(client);
  metrics_.CallEnded(method, status.code(), SecondsSince(start));
  grpc::ServerUnaryReactor* reactor = context->DefaultReactor();
  reactor->Finish(wire::ToGrpcStatus(status));
  return reactor;
}

grpc::ServerUnaryReactor* HeadEyeServiceImpl::ExpandBehaviour(
    grpc::CallbackServerContext* context, const grpc::ByteBuffer* raw,
    grpc::ByteBuffer* response) {
  return Unary<v1::BehaviourRequest, v1::GazeScript>(
      context, raw, response, Method::kExpandBehaviour, "ExpandBehaviour",
      kMalformedBehaviourMessage, &DescribeBehaviour,
      [this](const v1::BehaviourRequest& request) {
        return BehaviourScript(request);
      },
      [](const v1::GazeScript& script) {
        return UnarySummary{absl::StrCat(script.targets_size(), " targets"),
                            "targets", script.targets_size()};
      });
}

grpc::ServerUnaryReactor* HeadEyeServiceImpl::Plan(
    grpc::CallbackServerContext* context, const grpc::ByteBuffer* raw,
    grpc::ByteBuffer* response) {
  return Unary<v1::GazeRequest, v1::GazePlan>(
      context, raw, response, Method::kPlan, "Plan", kMalformedRequestMessage,
      &DescribeRequest,
      [this](const v1::GazeRequest& request) -> absl::StatusOr<v1::GazePlan> {
        const absl::StatusOr<Clip> clip = ShiftClip(request);
        if (!clip.ok()) return clip.status();
        v1::GazePlan proto;
        wire::PlanToProto(*clip->plan(), &proto);
        proto.set_model(wire::ModelFromProto(request));
        return proto;
      },
      [](const v1::GazePlan& plan) {
        return UnarySummary{absl::StrCat("N = ", plan.frame_count()), "frames",
                            static_cast<int64_t>(plan.frame_count())};
      });
}

grpc::ServerBidiReactor<grpc::ByteBuffer, grpc::ByteBuffer>*
HeadEyeServiceImpl::Live(grpc::CallbackServerContext* context) {
  auto* stream = new LiveStream(this, context);
  stream->Start();
  return stream;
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
