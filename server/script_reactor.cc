// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// SynthesizeScript: a gaze script's frames in FrameChunks, on the same rules
// as Synthesize (service.cc): initial metadata first, one write outstanding
// at a time, each chunk evaluated by index (EvaluateScriptFrames) only when
// the previous write has completed, buffer_hint on every write but the last,
// which carries the status, and the same limits, metrics and log lines.

#include <algorithm>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/cord.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/time/clock.h"
#include "absl/time/time.h"
#include "absl/types/span.h"
#include "headeye/model/numbers.h"
#include "headeye/model/script.h"
#include "proto/wire.h"
#include "server/reactor_annotations.h"
#include "server/service.h"
#include "spdlog/spdlog.h"

namespace headeye::server {
namespace {

// The field a refusal names for a body that does not parse.
constexpr char kRequestBodyField[] = "request";
// The limit a script longer than --max_frames_per_call names.
constexpr char kFrameCapLimit[] = "max_frames_per_call";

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

absl::Status ParseScript(const grpc::ByteBuffer& raw, v1::GazeScript* script) {
  if (!raw.Valid()) {
    return absl::CancelledError(
        "the request never arrived (the client cancelled, or the server "
        "reset the stream under --memory_quota_mib)");
  }
  grpc::ByteBuffer copy(raw);  // Deserialize consumes its buffer.
  const size_t bytes = raw.Length();
  if (!grpc::SerializationTraits<v1::GazeScript>::Deserialize(&copy, script)
           .ok()) {
    absl::Status status = absl::InvalidArgumentError(
        absl::StrCat(kMalformedScriptMessage, " (", bytes, " bytes)"));
    status.SetPayload(kFieldPayloadUrl, absl::Cord(kRequestBodyField));
    return status;
  }
  return absl::OkStatus();
}

double SecondsSince(absl::Time start) {
  return absl::ToDoubleSeconds(absl::Now() - start);
}

}  // namespace

// One SynthesizeScript call; FrameStream's structure (service.cc): exactly
// one operation outstanding from Begin until Finish, every path ends in
// Finish.
class HeadEyeServiceImpl::ScriptStream final
    : public grpc::ServerWriteReactor<grpc::ByteBuffer> {
 public:
  ScriptStream(HeadEyeServiceImpl* service,
               grpc::CallbackServerContext* context)
      : service_(service),
        context_(context),
        id_(service->next_call_id_.fetch_add(1, std::memory_order_relaxed)),
        peer_(context->peer()),
        start_time_(absl::Now()),
        connection_first_seen_(service->ConnectionFirstSeen(peer_)) {
    service_->metrics_.CallStarted(Method::kSynthesizeScript);
  }

  void set_description(std::string description) {
    description_ = std::move(description);
  }
  void set_admitted() { admitted_ = true; }

  void Fail(const absl::Status& status) {
    outcome_ = status;
    refused_ = true;
    service_->CountRefusal(status);
    if (const std::string field = InvalidField(status); !field.empty()) {
      context_->AddTrailingMetadata(wire::kFieldMetadataKey, field);
    }
    HEADEYE_OPERATION_START(this);
    Finish(wire::ToGrpcStatus(status));
  }

  // Streams frames [start_frame, plan.frame_count) in chunks of
  // `frames_per_chunk` (>= 1); start_frame must be valid
  // (CheckScriptStartFrame).
  void Begin(ScriptPlan plan, uint32_t start_frame, uint32_t frames_per_chunk) {
    plan_ = std::move(plan);
    first_ = start_frame;
    next_ = start_frame;
    frames_.resize(std::min(frames_per_chunk, plan_.frame_count - start_frame));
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
          absl::StrCat("SynthesizeScript #", id_, " from ", peer_, " (",
                       description_, "): OK, ", generated,
                       " frames generated [", first_, ", ", next_, ") in ",
                       chunks_, " chunks in ",
                       absl::StrFormat("%.3f", seconds * 1e3), " ms"),
          {{"event", "call"},
           {"method", "SynthesizeScript"},
           {"id", id_},
           {"peer", peer_},
           {"request", description_},
           {"code", code},
           {"frames", generated},
           {"chunks", chunks_},
           {"ms", seconds * 1e3}});
    } else {
      const uint32_t asked = refused_ ? 0 : plan_.frame_count - first_;
      service_->LogFailedCall(
          absl::StrCat("SynthesizeScript #", id_, " from ", peer_, " (",
                       description_, ") failed: ", code, ": ",
                       outcome_.message(), "; ", generated, " of ", asked,
                       " frames generated after ",
                       absl::StrFormat("%.3f", seconds * 1e3), " ms"),
          {{"event", "call"},
           {"method", "SynthesizeScript"},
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
    service_->metrics_.CallEnded(Method::kSynthesizeScript, outcome_.code(),
                                 seconds);
    if (admitted_) service_->ReleaseCall();
    delete this;
  }

 private:
  // Evaluates the next chunk and writes it; the last goes with the OK
  // status in one operation.
  void WriteNext() {
    const uint32_t count = static_cast<uint32_t>(
        std::min<size_t>(frames_.size(), plan_.frame_count - next_));
    const absl::Span<Frame> frames(frames_.data(), count);
    EvaluateScriptFrames(plan_, next_, frames);
    // Encoded straight from the frames into gRPC's slice (the bytes
    // protobuf would produce for the FrameChunk, without building its
    // messages, copying them or zero-filling a buffer first).
    grpc::Slice slice(wire::MaxFrameChunkBytes(count));
    const size_t length = wire::EncodeFrameChunk(
        frames, reinterpret_cast<char*>(const_cast<uint8_t*>(slice.begin())));
    next_ += count;
    ++chunks_;
    service_->frames_generated_.fetch_add(count, std::memory_order_relaxed);
    grpc::Slice encoded = slice.sub(0, length);
    buffer_ = grpc::ByteBuffer(&encoded, 1);
    service_->metrics_.FramesSent(count, buffer_.Length());
    // Nothing of the stream is touched once the write has started.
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
  ScriptPlan plan_;
  uint32_t first_ = 0;
  uint32_t next_ = 0;
  uint64_t chunks_ = 0;
  // One chunk's frames, reused chunk after chunk, and its bytes (a slice
  // per chunk that gRPC frees once written): the call's memory is the plan
  // and about one chunk, whatever the clip's length. gRPC reads the buffer
  // until the write has completed.
  std::vector<Frame> frames_;
  grpc::ByteBuffer buffer_;
  absl::Status outcome_;
};

grpc::ServerWriteReactor<grpc::ByteBuffer>*
HeadEyeServiceImpl::SynthesizeScript(grpc::CallbackServerContext* context,
                                     const grpc::ByteBuffer* raw) {
  auto* stream = new ScriptStream(this, context);
  v1::GazeScript request;
  if (absl::Status parsed = ParseScript(*raw, &request); !parsed.ok()) {
    stream->Fail(parsed);
    return stream;
  }
  stream->set_description(DescribeScript(request));
  if (!AdmitCall()) {
    stream->Fail(absl::ResourceExhaustedError(absl::StrCat(
        "the server is at its limit of ", options_.max_calls_total,
        " calls in flight (--max_calls_total); retry later, with backoff")));
    return stream;
  }
  stream->set_admitted();
  absl::StatusOr<const ModelTables*> tables = models_->Find(request.model());
  if (!tables.ok()) {
    stream->Fail(tables.status());
    return stream;
  }
  absl::StatusOr<GazeScript> script = wire::ScriptFromProto(request, **tables);
  absl::StatusOr<ScriptPlan> plan =
      script.ok() ? MakeScriptPlan(*script, **tables) : script.status();
  absl::Status status =
      plan.ok() ? CheckScriptStartFrame(*plan, request.start_frame())
                : plan.status();
  if (status.ok() && plan->frame_count - request.start_frame() >
                         options_.max_frames_per_call) {
    status = absl::ResourceExhaustedError(absl::StrCat(
        "the script asks for ", plan->frame_count - request.start_frame(),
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
  stream->Begin(*std::move(plan), request.start_frame(), frames_per_chunk);
  return stream;
}

}  // namespace headeye::server
