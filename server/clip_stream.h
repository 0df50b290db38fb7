// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// ClipStream<Encoding>: the one reactor every streaming RPC serves a Clip
// (clip.h) through. What the RPCs differ in is the Encoding: how many
// frames go in a message and how they are written (one HeadEyeFrame a
// message for Synthesize, a FrameChunk of N frames for SynthesizeScript).
// The rules are the stream's, for all of them:
//  - the initial metadata goes out first and alone (a buffer_hint write
//    before it has been sent would leave the headers buffered with the
//    frames and the stream hanging);
//  - exactly one operation (initial metadata or a write) is outstanding
//    from Begin until Finish, so the reactions that touch the members run
//    one after another, never concurrently, and every path ends in Finish
//    (a cancel fails the outstanding operation);
//  - the next message is evaluated only when the previous write has
//    completed, so flow control holds the server to one message's buffer
//    and a cancel or a passed deadline stops the generation at the next
//    message;
//  - every write but the last has buffer_hint; the last carries the OK
//    status (StartWriteAndFinish);
//  - the call's log line, metrics and the reason a cut call ended (WhyCut)
//    are the service's.
// Only service.cc includes this header.

#ifndef HEADEYE_SERVER_CLIP_STREAM_H_
#define HEADEYE_SERVER_CLIP_STREAM_H_

#include <algorithm>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/time/clock.h"
#include "absl/time/time.h"
#include "absl/types/span.h"
#include "grpcpp/grpcpp.h"
#include "headeye/model/clip.h"
#include "headeye/model/frame.h"
#include "proto/frame_encoder.h"
#include "proto/wire.h"
#include "server/log.h"
#include "server/metrics.h"
#include "server/reactor_annotations.h"
#include "server/service.h"
#include "spdlog/spdlog.h"

namespace headeye::server {

// Synthesize's messages: one HeadEyeFrame each.
struct FramePerMessage {
  static constexpr Method kMethod = Method::kSynthesize;
  static constexpr char kName[] = "Synthesize";
  // Whether the call's log line counts its messages ("in 3 chunks").
  static constexpr bool kLogsMessages = false;
  static size_t MaxBytes(size_t /*frames*/) { return wire::kMaxFrameBytes; }
  // `frames` holds exactly one frame.
  static size_t Encode(absl::Span<const Frame> frames, char* out) {
    return wire::EncodeFrame(frames[0], out);
  }
};

// SynthesizeScript's messages: a FrameChunk of up to frames_per_chunk.
struct FrameChunks {
  static constexpr Method kMethod = Method::kSynthesizeScript;
  static constexpr char kName[] = "SynthesizeScript";
  static constexpr bool kLogsMessages = true;
  static size_t MaxBytes(size_t frames) {
    return wire::MaxFrameChunkBytes(frames);
  }
  static size_t Encode(absl::Span<const Frame> frames, char* out) {
    return wire::EncodeFrameChunk(frames, out);
  }
};

// SynthesizeBehaviour's messages: SynthesizeScript's chunks, counted as
// their own method.
struct BehaviourChunks : FrameChunks {
  static constexpr Method kMethod = Method::kSynthesizeBehaviour;
  static constexpr char kName[] = "SynthesizeBehaviour";
};

template <typename Encoding>
class ClipStream final : public grpc::ServerWriteReactor<grpc::ByteBuffer> {
 public:
  ClipStream(HeadEyeServiceImpl* service, grpc::CallbackServerContext* context)
      : service_(service),
        context_(context),
        id_(service->next_call_id_.fetch_add(1, std::memory_order_relaxed)),
        peer_(context->peer()),
        start_time_(absl::Now()),
        connection_first_seen_(service->ConnectionFirstSeen(peer_)) {
    service_->metrics_.CallStarted(Encoding::kMethod);
  }

  // The request as the log lines show it.
  void set_description(std::string description) {
    description_ = std::move(description);
  }
  // The call holds a slot of `client`'s (AdmitCall), released once its
  // last operation is handed to gRPC (ReleaseSlot): the client may start
  // its next call as soon as it has the status, before OnDone runs here.
  void set_admitted(std::string client) {
    admitted_ = true;
    client_ = std::move(client);
  }

  // Ends the call with `status` before any frame: counted as a refusal,
  // its field (if any) in the trailing metadata.
  void Fail(const absl::Status& status) {
    outcome_ = status;
    refused_ = true;
    service_->CountRefusal(status);
    service_->AttachField(context_, status);
    ReleaseSlot();
    HEADEYE_OPERATION_START(this);
    Finish(wire::ToGrpcStatus(status));
  }

  // Streams frames [start_frame, clip.frame_count()) in messages of at most
  // `frames_per_message` (>= 1; Synthesize's is 1) frames. start_frame
  // must be valid (clip.CheckStartFrame).
  void Begin(Clip clip, uint32_t start_frame, uint32_t frames_per_message) {
    end_ = clip.frame_count();
    clip_.emplace(std::move(clip));
    first_ = start_frame;
    next_ = start_frame;
    frames_.resize(std::min(frames_per_message, end_ - start_frame));
    service_->Watch(&watch_);
    watched_ = true;
    HEADEYE_OPERATION_START(this);
    StartSendInitialMetadata();
  }

  void OnSendInitialMetadataDone(bool ok) override {
    HEADEYE_REACTION_BEGIN(this);
    watch_.completions.fetch_add(1, std::memory_order_relaxed);
    if (!ok) return EndEarly();
    WriteNext();
  }

  void OnWriteDone(bool ok) override {
    HEADEYE_REACTION_BEGIN(this);
    watch_.completions.fetch_add(1, std::memory_order_relaxed);
    if (!ok) return EndEarly();
    Delivered();
    WriteNext();
  }

  void OnDone() override {
    HEADEYE_REACTION_BEGIN(this);
    if (watched_) service_->Unwatch(&watch_);
    // The last message went with the status; it arrived unless the call
    // was cancelled meanwhile, which is then why the call ended.
    if (finishing_write_) {
      if (!context_->IsCancelled()) {
        Delivered();
      } else if (outcome_.ok()) {
        SetCutOutcome();
      }
    }
    const uint32_t generated = next_ - first_;
    const double seconds = absl::ToDoubleSeconds(absl::Now() - start_time_);
    const std::string code(absl::StatusCodeToString(outcome_.code()));
    if (outcome_.ok() && spdlog::should_log(spdlog::level::debug)) {
      const std::string messages =
          Encoding::kLogsMessages ? absl::StrCat(" in ", messages_, " chunks")
                                  : "";
      std::vector<LogField> fields = {
          {"event", "call"},    {"method", Encoding::kName}, {"id", id_},
          {"peer", peer_},      {"request", description_},   {"code", code},
          {"frames", generated}};
      if (Encoding::kLogsMessages) fields.emplace_back("chunks", messages_);
      fields.emplace_back("ms", seconds * 1e3);
      LogFields(spdlog::level::debug,
                absl::StrCat(Encoding::kName, " #", id_, " from ", peer_, " (",
                             description_, "): OK, ", generated,
                             " frames generated [", first_, ", ", next_, ")",
                             messages, " in ",
                             absl::StrFormat("%.3f", seconds * 1e3), " ms"),
                fields.data(), fields.size());
    } else if (!outcome_.ok()) {
      // Frames generated of those asked for: how early generation stopped.
      const uint32_t asked = refused_ ? 0 : end_ - first_;
      service_->LogFailedCall(
          absl::StrCat(Encoding::kName, " #", id_, " from ", peer_, " (",
                       description_, ") failed: ", code, ": ",
                       outcome_.message(), "; ", generated, " of ", asked,
                       " frames generated after ",
                       absl::StrFormat("%.3f", seconds * 1e3), " ms"),
          {{"event", "call"},
           {"method", Encoding::kName},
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
    service_->metrics_.CallEnded(Encoding::kMethod, outcome_.code(), seconds);
    if (admitted_) service_->ReleaseCall(client_);
    delete this;
  }

 private:
  // Evaluates the next message's frames and writes them; the last message
  // goes with the OK status in one operation.
  void WriteNext() {
    const uint32_t count =
        std::min<uint32_t>(static_cast<uint32_t>(frames_.size()), end_ - next_);
    const absl::Span<Frame> frames(frames_.data(), count);
    // One frame by index costs less than a batch of one.
    if (count == 1) {
      frames_[0] = clip_->EvaluateFrame(next_);
    } else {
      clip_->Evaluate(next_, frames);
    }
    // Encoded straight from the frames into gRPC's slice, cut to the bytes
    // written, which gRPC frees once written.
    grpc_slice slice = grpc_slice_malloc(Encoding::MaxBytes(count));
    const size_t length = Encoding::Encode(
        frames, reinterpret_cast<char*>(GRPC_SLICE_START_PTR(slice)));
    GRPC_SLICE_SET_LENGTH(slice, length);
    next_ += count;
    ++messages_;
    service_->frames_generated_.fetch_add(count, std::memory_order_relaxed);
    grpc::Slice encoded(slice, grpc::Slice::STEAL_REF);
    buffer_ = grpc::ByteBuffer(&encoded, 1);
    service_->metrics_.FramesSent(count, length);
    // Nothing of the stream is touched once the write has started: its
    // completion may run on another thread at once.
    const bool last = next_ == end_;
    writing_frames_ = count;
    finishing_write_ = last;
    if (last) ReleaseSlot();
    HEADEYE_OPERATION_START(this);
    if (last) {
      StartWriteAndFinish(&buffer_, grpc::WriteOptions(), grpc::Status::OK);
    } else {
      StartWrite(&buffer_, grpc::WriteOptions().set_buffer_hint());
    }
  }

  // The frames of the write that completed reached the transport: counted
  // as delivered, the first of them timed.
  void Delivered() {
    service_->metrics_.FramesDelivered(writing_frames_);
    if (!first_delivered_) {
      first_delivered_ = true;
      service_->metrics_.FirstFrameDelivered(
          Encoding::kMethod, absl::ToDoubleSeconds(absl::Now() - start_time_));
    }
    writing_frames_ = 0;
  }

  // Why an operation failed: the stall watchdog's cancel, or WhyCut's
  // reason.
  void SetCutOutcome() {
    if (watch_.stalled.load(std::memory_order_relaxed)) {
      outcome_ = absl::DeadlineExceededError(absl::StrCat(
          "ended by the server: no write completed for "
          "--stream_stall_timeout (",
          absl::FormatDuration(service_->options_.stream_stall_timeout),
          "); the client stopped reading"));
      ended_by_ = "server";
      return;
    }
    outcome_ = service_->WhyCut(context_, connection_first_seen_);
    ended_by_ =
        outcome_.code() == absl::StatusCode::kCancelled ? "client" : "server";
  }

  void EndEarly() {
    SetCutOutcome();
    const grpc::Status status = wire::ToGrpcStatus(outcome_);
    ReleaseSlot();
    HEADEYE_OPERATION_START(this);
    Finish(status);
  }

  // Gives the client's slot back (once): before the call's last operation
  // starts, since its completion may run OnDone on another thread at once.
  void ReleaseSlot() {
    if (!admitted_) return;
    admitted_ = false;
    service_->ReleaseCall(client_);
  }

  HeadEyeServiceImpl* const service_;
  grpc::CallbackServerContext* const context_;
  const uint64_t id_;
  const std::string peer_;
  const absl::Time start_time_;
  const absl::Time connection_first_seen_;
  std::string description_ = "unparsed";
  bool admitted_ = false;
  std::string client_;
  bool refused_ = false;
  // The stall watchdog's view of the stream (registered from Begin to
  // OnDone).
  HeadEyeServiceImpl::StreamWatch watch_{context_};
  bool watched_ = false;
  // The frames of the write outstanding, whether it carries the status, and
  // whether a write has completed yet.
  uint32_t writing_frames_ = 0;
  bool finishing_write_ = false;
  bool first_delivered_ = false;
  std::string ended_by_ = "server";
  std::optional<Clip> clip_;
  uint32_t first_ = 0;
  uint32_t next_ = 0;
  uint32_t end_ = 0;
  uint64_t messages_ = 0;
  // One message's frames, reused message after message, and its bytes:
  // the call's memory is the clip and about one message, whatever the
  // clip's length. gRPC reads the buffer until the write has completed.
  std::vector<Frame> frames_;
  grpc::ByteBuffer buffer_;
  absl::Status outcome_;
};

}  // namespace headeye::server

#endif  // HEADEYE_SERVER_CLIP_STREAM_H_
