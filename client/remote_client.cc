// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0

#include <algorithm>
#include <chrono>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <variant>

#include "absl/strings/cord.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_replace.h"
#include "absl/time/clock.h"
#include "client/retry_backoff.h"
#include "grpc/health/v1/health.grpc.pb.h"
#include "grpcpp/grpcpp.h"
#include "headeye/client/remote.h"
#include "headeye/v1/headeye.grpc.pb.h"
#include "proto/wire.h"

namespace headeye::client {
namespace {

using Deadline = std::chrono::system_clock::time_point;

Deadline DeadlineAfter(absl::Duration d) {
  return std::chrono::system_clock::now() +
         std::chrono::microseconds(absl::ToInt64Microseconds(d));
}

// The call's status as the model's kind of status: code, message on one
// line (the CLI prints it on one stderr line), field payload.
//
// CANCELLED becomes UNAVAILABLE, and so is retried: this client cancels a
// call only after its sink stopped reading (EndAttempt returns the sink's
// status then, not the call's), so a CANCELLED the call returns was the
// server's or the transport's doing. A server shutting down cancels the
// calls that were just arriving (measured with headeye_fault: 8 of 48 in
// flight at a SIGTERM), and a rolling restart must not fail them.
absl::Status CallStatus(const grpc::Status& status,
                        const grpc::ClientContext& context) {
  absl::Status result =
      wire::FromGrpcStatus(status, context.GetServerTrailingMetadata());
  if (result.code() == absl::StatusCode::kCancelled) {
    absl::Status retryable = absl::UnavailableError(
        absl::StrCat("the server or the connection cancelled the call (a "
                     "server shutting down does): ",
                     result.message()));
    result.ForEachPayload(
        [&retryable](absl::string_view url, const absl::Cord& p) {
          retryable.SetPayload(url, p);
        });
    result = std::move(retryable);
  }
  if (result.ok() || result.message().find('\n') == absl::string_view::npos) {
    return result;
  }
  absl::Status one_line(result.code(),
                        absl::StrReplaceAll(result.message(), {{"\n", " "}}));
  result.ForEachPayload(
      [&one_line](absl::string_view url, const absl::Cord& p) {
        one_line.SetPayload(url, p);
      });
  return one_line;
}

// What a connection attempt that is still failing at the deadline failed
// with, in gRPC's words ("failed to connect to all addresses; last error:
// ... Connection refused", a TLS handshake error, ...), or "" when gRPC
// has none to give (still connecting). gRPC keeps that only in the status
// of a call that fails fast, so a health check (read-only, and refused
// before it leaves this process while the channel is in
// TRANSIENT_FAILURE) asks for it.
std::string LastConnectionError(const std::shared_ptr<grpc::Channel>& channel) {
  if (channel->GetState(false) != GRPC_CHANNEL_TRANSIENT_FAILURE) return "";
  grpc::ClientContext context;
  context.set_deadline(DeadlineAfter(absl::Milliseconds(100)));
  grpc::health::v1::HealthCheckResponse response;
  const grpc::Status status = grpc::health::v1::Health::NewStub(channel)->Check(
      &context, grpc::health::v1::HealthCheckRequest(), &response);
  if (status.error_code() != grpc::StatusCode::UNAVAILABLE) return "";
  return absl::StrReplaceAll(status.error_message(), {{"\n", " "}});
}

// Waits until `channel` is connected (READY), at most until `deadline`:
// gRPC meanwhile keeps (re)connecting with its own backoff (MakeChannel),
// so a server that comes up is found within one reconnect backoff. OK, or
// UNAVAILABLE naming the target, the deadline and (when gRPC has it) why
// the last connection attempt failed.
absl::Status AwaitConnected(const std::shared_ptr<grpc::Channel>& channel,
                            const RemoteOptions& options, Deadline deadline) {
  if (channel->WaitForConnected(deadline)) return absl::OkStatus();
  const std::string why = LastConnectionError(channel);
  return absl::UnavailableError(absl::StrCat(
      "could not connect to ", options.target, " within the deadline of ",
      absl::FormatDuration(options.deadline),
      why.empty() ? " (still connecting)" : ": ", why));
}

// Counts UNAVAILABLE attempts in a row without progress and sleeps the
// jittered backoff (retry_backoff.h) between them.
class Retrier {
 public:
  explicit Retrier(const RemoteOptions& options)
      : max_retries_(options.max_retries),
        backoff_(options.initial_backoff, std::random_device()()) {}

  // Whether another attempt may follow a failure with `status`; if so,
  // sleeps the backoff first.
  bool ShouldRetry(const absl::Status& status) {
    if (status.code() != absl::StatusCode::kUnavailable ||
        retries_ >= max_retries_) {
      return false;
    }
    ++retries_;
    absl::SleepFor(backoff_.Next());
    return true;
  }

  // An attempt delivered something: the next failure starts afresh.
  void Progressed() {
    retries_ = 0;
    backoff_.Reset();
  }

 private:
  const int max_retries_;
  RetryBackoff backoff_;
  int retries_ = 0;
};

// One call with retries: each attempt gets its own deadline, waits for the
// channel within it (AwaitConnected) and then makes `call(deadline)`, which
// returns the call's status; UNAVAILABLE from either is retried (Retrier).
// The call itself fails fast rather than waiting for ready: the channel
// was READY a moment before, and a connection lost in between is then a
// quick UNAVAILABLE and a retry that waits again, instead of a wait that
// would end as DEADLINE_EXCEEDED.
template <typename Call>
absl::Status CallWithRetries(const std::shared_ptr<grpc::Channel>& channel,
                             const RemoteOptions& options, Call call) {
  Retrier retrier(options);
  for (;;) {
    const Deadline deadline = DeadlineAfter(options.deadline);
    absl::Status status = AwaitConnected(channel, options, deadline);
    if (status.ok()) status = call(deadline);
    if (status.ok() || !retrier.ShouldRetry(status)) return status;
  }
}

class RemoteClient final : public Client {
 public:
  RemoteClient(std::shared_ptr<grpc::Channel> channel, RemoteOptions options)
      : channel_(std::move(channel)),
        stub_(v1::HeadEyeService::NewStub(channel_)),
        options_(std::move(options)) {}

  // A single shift streams from the Synthesize RPC (one frame a message),
  // a script from SynthesizeScript (chunks of frames); both through the
  // one resume loop, so they resume, retry and check frames alike.
  absl::Status SynthesizeClip(const ClipSource& source, uint32_t start_frame,
                              const FrameSink& sink) override {
    if (const GazeRequest* request = std::get_if<GazeRequest>(&source)) {
      // Built once: a resumed attempt changes only start_frame.
      v1::GazeRequest proto =
          wire::RequestToProto(*request, start_frame, options_.model);
      return Resume(start_frame, [&](uint32_t* next, Deadline deadline) {
        proto.set_start_frame(*next);
        return StreamAttempt<v1::HeadEyeFrame>(
            deadline,
            [&](grpc::ClientContext* context) {
              return stub_->Synthesize(context, proto);
            },
            [&](const v1::HeadEyeFrame& message) {
              return Deliver(message, sink, next);
            });
      });
    }
    v1::GazeScript proto = wire::ScriptToProto(std::get<GazeScript>(source),
                                               start_frame, 0, options_.model);
    return Resume(start_frame, [&](uint32_t* next, Deadline deadline) {
      proto.set_start_frame(*next);
      return StreamAttempt<v1::FrameChunk>(
          deadline,
          [&](grpc::ClientContext* context) {
            return stub_->SynthesizeScript(context, proto);
          },
          [&](const v1::FrameChunk& chunk) {
            if (chunk.frames_size() == 0) {
              return absl::DataLossError(
                  absl::StrCat("the server sent an empty chunk where frame ",
                               *next, " was due"));
            }
            for (const v1::HeadEyeFrame& message : chunk.frames()) {
              if (absl::Status s = Deliver(message, sink, next); !s.ok()) {
                return s;
              }
            }
            return absl::OkStatus();
          });
    });
  }

  absl::StatusOr<GazePlan> Plan(const GazeRequest& request) override {
    const v1::GazeRequest proto =
        wire::RequestToProto(request, 0, options_.model);
    v1::GazePlan reply;
    const absl::Status status =
        CallWithRetries(channel_, options_, [&](Deadline deadline) {
          grpc::ClientContext context;
          context.set_deadline(deadline);
          reply.Clear();
          return CallStatus(stub_->Plan(&context, proto, &reply), context);
        });
    if (!status.ok()) return status;
    return wire::PlanFromProto(reply);
  }

 private:
  // Attempts from start_frame until one ends the stream: each waits for
  // the channel within its deadline (AwaitConnected), then
  // `attempt(&next, deadline)` makes one call from next on and advances
  // next past every frame it delivered to the sink, returning the call's
  // status (or the sink's). UNAVAILABLE is retried from the next frame
  // missing, with backoff reset by progress; DEADLINE_EXCEEDED after
  // progress goes on at once; the call fails fast, as in CallWithRetries.
  template <typename Attempt>
  absl::Status Resume(uint32_t start_frame, Attempt attempt) {
    uint32_t next = start_frame;
    Retrier retrier(options_);
    for (;;) {
      const uint32_t attempt_start = next;
      const Deadline deadline = DeadlineAfter(options_.deadline);
      absl::Status status = AwaitConnected(channel_, options_, deadline);
      if (status.ok()) status = attempt(&next, deadline);
      if (next != attempt_start) retrier.Progressed();
      if (status.ok()) return status;
      // A resumed attempt told that start_frame >= N: frame next - 1 was
      // the last one (it exists, so N = next), and only the final status
      // had been lost with the connection.
      if (status.code() == absl::StatusCode::kOutOfRange &&
          next > start_frame && attempt_start == next) {
        return absl::OkStatus();
      }
      // The attempt's deadline cut a stream that was making progress (a
      // long clip, or a sink that reads slowly and holds the server back by
      // flow control): the deadline is per attempt, so the next one goes
      // on from the frame missing, at once. An attempt that delivered
      // nothing in its whole deadline ends the call.
      if (status.code() == absl::StatusCode::kDeadlineExceeded &&
          next != attempt_start) {
        continue;
      }
      if (!retrier.ShouldRetry(status)) return status;
    }
  }

  // One streaming call made with `open(context)` under `deadline`, each
  // message handed to `take` until the stream ends or `take` refuses one:
  // the attempt's status (EndAttempt).
  template <typename Message, typename Open, typename Take>
  static absl::Status StreamAttempt(Deadline deadline, Open open, Take take) {
    grpc::ClientContext context;
    context.set_deadline(deadline);
    auto reader = open(&context);
    Message message;
    absl::Status stopped;  // Why the client stopped reading, if it did.
    while (stopped.ok() && reader->Read(&message)) stopped = take(message);
    return EndAttempt(stopped, context, *reader);
  }

  // Hands frame `message`, which must be frame *next, to the sink and
  // advances *next; the reason to stop reading otherwise.
  static absl::Status Deliver(const v1::HeadEyeFrame& message,
                              const FrameSink& sink, uint32_t* next) {
    if (message.index() != *next) {
      return absl::DataLossError(absl::StrCat("the server sent frame ",
                                              message.index(), " where frame ",
                                              *next, " was due"));
    }
    absl::StatusOr<Frame> frame = wire::FrameFromProto(message);
    if (!frame.ok()) return frame.status();
    if (absl::Status s = sink(*frame); !s.ok()) return s;
    ++*next;
    return absl::OkStatus();
  }

  // The attempt's status: `stopped` (after cancelling the call) when the
  // client stopped reading, the call's otherwise.
  template <typename Reader>
  static absl::Status EndAttempt(const absl::Status& stopped,
                                 grpc::ClientContext& context, Reader& reader) {
    if (!stopped.ok()) {
      context.TryCancel();
      reader.Finish();
      return stopped;
    }
    return CallStatus(reader.Finish(), context);
  }

  const std::shared_ptr<grpc::Channel> channel_;
  std::unique_ptr<v1::HeadEyeService::Stub> stub_;
  const RemoteOptions options_;
};

}  // namespace

namespace {

// A file's bytes, "" when it cannot be read.
std::string ReadWhole(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

std::shared_ptr<grpc::Channel> MakeChannel(const RemoteOptions& options) {
  grpc::ChannelArguments args;
  args.SetLoadBalancingPolicyName("round_robin");
  const int backoff_ms = static_cast<int>(
      std::clamp<int64_t>(absl::ToInt64Milliseconds(options.initial_backoff), 1,
                          absl::ToInt64Milliseconds(kMaxBackoff)));
  // Reconnect soon after a server restart. GRPC_ARG_MIN_RECONNECT_BACKOFF_MS
  // is left alone: gRPC uses it as the minimum connect timeout (20 s), and a
  // short one fails every connection that takes longer to set up.
  args.SetInt(GRPC_ARG_INITIAL_RECONNECT_BACKOFF_MS, backoff_ms);
  args.SetInt(GRPC_ARG_MAX_RECONNECT_BACKOFF_MS,
              static_cast<int>(absl::ToInt64Milliseconds(kMaxBackoff)));
  if (options.tls_ca.empty()) {
    return grpc::CreateCustomChannel(options.target,
                                     grpc::InsecureChannelCredentials(), args);
  }
  grpc::SslCredentialsOptions ssl;
  ssl.pem_root_certs = ReadWhole(options.tls_ca);
  if (!options.tls_cert.empty()) {
    ssl.pem_cert_chain = ReadWhole(options.tls_cert);
    ssl.pem_private_key = ReadWhole(options.tls_key);
  }
  return grpc::CreateCustomChannel(options.target, grpc::SslCredentials(ssl),
                                   args);
}

absl::Status ValidateRemoteOptions(const RemoteOptions& options) {
  auto invalid = [](const char* option, const std::string& message) {
    absl::Status status =
        absl::InvalidArgumentError(absl::StrCat(option, " ", message));
    status.SetPayload(kFieldPayloadUrl, absl::Cord(option));
    return status;
  };
  if (options.target.empty()) {
    return invalid(kTargetOption,
                   "is required (host:port of a headeye-server, e.g. "
                   "127.0.0.1:50051)");
  }
  if (options.deadline <= absl::ZeroDuration() ||
      options.deadline == absl::InfiniteDuration()) {
    return invalid(kDeadlineOption,
                   absl::StrCat("must be a finite duration > 0 (e.g. 30s); "
                                "got ",
                                absl::FormatDuration(options.deadline)));
  }
  if (options.max_retries < 0) {
    return invalid(kMaxRetriesOption,
                   absl::StrCat("must be >= 0; got ", options.max_retries));
  }
  if (options.initial_backoff <= absl::ZeroDuration()) {
    return invalid(kInitialBackoffOption,
                   absl::StrCat("must be a duration > 0; got ",
                                absl::FormatDuration(options.initial_backoff)));
  }
  if (options.tls_cert.empty() != options.tls_key.empty()) {
    return invalid(options.tls_cert.empty() ? kTlsCertOption : kTlsKeyOption,
                   "and its partner come together: give tls_cert and tls_key "
                   "(the client certificate and its private key) or neither");
  }
  if (!options.tls_cert.empty() && options.tls_ca.empty()) {
    return invalid(kTlsCaOption,
                   "is required with a client certificate (the CA that "
                   "signed the server's certificate)");
  }
  for (const auto& [option, path] : {std::pair<const char*, const std::string&>{
                                         kTlsCaOption, options.tls_ca},
                                     {kTlsCertOption, options.tls_cert},
                                     {kTlsKeyOption, options.tls_key}}) {
    if (path.empty()) continue;
    std::ifstream in(path, std::ios::binary);
    if (!in) return invalid(option, absl::StrCat("cannot be read: ", path));
    if (ReadWhole(path).find("-----BEGIN ") == std::string::npos) {
      return invalid(option, absl::StrCat("is not a PEM file: ", path));
    }
  }
  return absl::OkStatus();
}

absl::StatusOr<std::unique_ptr<Client>> MakeRemoteClient(
    const RemoteOptions& options) {
  if (absl::Status s = ValidateRemoteOptions(options); !s.ok()) return s;
  return MakeRemoteClient(MakeChannel(options), options);
}

std::unique_ptr<Client> MakeRemoteClient(std::shared_ptr<grpc::Channel> channel,
                                         const RemoteOptions& options) {
  return std::make_unique<RemoteClient>(std::move(channel), options);
}

absl::StatusOr<std::vector<ModelInfo>> ListModels(
    std::shared_ptr<grpc::Channel> channel, const RemoteOptions& options) {
  std::unique_ptr<v1::HeadEyeService::Stub> stub =
      v1::HeadEyeService::NewStub(channel);
  v1::ListModelsResponse reply;
  const absl::Status status =
      CallWithRetries(channel, options, [&](Deadline deadline) {
        grpc::ClientContext context;
        context.set_deadline(deadline);
        reply.Clear();
        return CallStatus(
            stub->ListModels(&context, v1::ListModelsRequest(), &reply),
            context);
      });
  if (!status.ok()) return status;
  std::vector<ModelInfo> models;
  for (const v1::ModelInfo& info : reply.models()) {
    models.push_back({info.name(), info.content_sha256(), info.description()});
  }
  return models;
}

absl::StatusOr<std::vector<ModelInfo>> ListModels(
    const RemoteOptions& options) {
  if (absl::Status s = ValidateRemoteOptions(options); !s.ok()) return s;
  return ListModels(MakeChannel(options), options);
}

}  // namespace headeye::client
