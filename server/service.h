// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// The headeye.v1.HeadEyeService implementation: a thin adapter over the
// model (proto -> model types, a Clip made against the tables of the model
// named, its frames -> proto, wire::ToGrpcStatus), on gRPC's callback API
// so that no thread blocks on a slow client. Every streaming RPC is served
// by one reactor, ClipStream (clip_stream.h).
//
// The methods are registered raw (request and responses as byte buffers):
// the service parses the request itself, so a body that is no GazeRequest
// gets INVALID_ARGUMENT with a message and a log line (gRPC's own parse
// failure would end the call with a bare status and no trace), and it
// knows the size of every response it sends (the bytes metric).

#ifndef HEADEYE_SERVER_SERVICE_H_
#define HEADEYE_SERVER_SERVICE_H_

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <thread>

#include "absl/status/statusor.h"
#include "absl/time/time.h"
#include "grpcpp/grpcpp.h"
#include "headeye/model/clip.h"
#include "headeye/model/tables.h"
#include "headeye/v1/headeye.grpc.pb.h"
#include "server/log.h"
#include "server/metrics.h"
#include "server/model_registry.h"
#include "server/server_options.h"

namespace headeye::server {

// What the service itself enforces and reports; the server fills it from
// ServerOptions (same meanings and defaults).
struct ServiceOptions {
  int max_calls_total = kDefaultMaxCallsTotal;
  // The most of max_calls_total one client may hold at once, [1,
  // max_calls_total]; 0 = kDefaultCallShareDivisor's share,
  // max(1, max_calls_total / 4), so that one client cannot take every slot.
  // A client is its peer address without the port, or under mutual TLS the
  // identity its certificate proves (ClientOf).
  int max_calls_per_client = 0;
  // Behind a front that terminates the clients' connections (nginx in the
  // pod), every call's peer is the front: the client is then this request
  // metadata key's value, which the front sets to the client's address and
  // overwrites if the client sent one. Empty: the peer, as above. Set it only
  // where nothing but the front can reach the server.
  std::string client_metadata_key;
  // A stream none of whose writes has completed for this long (the client
  // stopped reading, and flow control holds the server) is cancelled by the
  // server and its slot freed; 0 = never.
  absl::Duration stream_stall_timeout = kDefaultStreamStallTimeout;
  uint32_t max_frames_per_call = kDefaultMaxFramesPerCall;
  int invalid_call_logs_per_second = kDefaultInvalidCallLogsPerSecond;
  // Only to name why the server cut a call (the log line and its code).
  absl::Duration shutdown_grace = kDefaultShutdownGrace;
  absl::Duration max_connection_age = kDefaultMaxConnectionAge;
  absl::Duration max_connection_age_grace = kDefaultMaxConnectionAgeGrace;
};

template <typename Encoding>
class ClipStream;

// The share of max_calls_total a client may hold when max_calls_per_client
// is 0: a quarter, so at least three others find room beside it.
inline constexpr int kDefaultCallShareDivisor = 4;
// The retry hint of a call refused for a slot (RESOURCE_EXHAUSTED), in the
// trailing metadata under kRetryPushbackKey (gRPC's own retry policy reads
// it) and in the message.
inline constexpr absl::Duration kCallRefusalRetryAfter = absl::Seconds(1);
inline constexpr char kRetryPushbackKey[] = "grpc-retry-pushback-ms";

// The slots one client may hold under `options` (max_calls_per_client, or
// its default for 0).
int CallsPerClient(const ServiceOptions& options);

// Who a call counts against for max_calls_per_client: under mutual TLS
// "x509:" and the identity the client's certificate proves; otherwise the
// peer without its port ("ipv4:10.1.2.3", "ipv6:[::1]"; other transports
// as gRPC names them). With a `client_metadata_key` (ServiceOptions) that
// the call carries, "forwarded:" and its value (at most 64 bytes kept).
std::string ClientOf(const grpc::ServerContextBase& context,
                     const std::string& client_metadata_key = "");
// The peer part of ClientOf: `peer` (grpc::ServerContext::peer()) without
// the port of an ipv4: or ipv6: address; anything else as it is.
std::string ClientOfPeer(std::string peer);

// The message a body that does not parse gets (INVALID_ARGUMENT).
inline constexpr char kMalformedRequestMessage[] =
    "request body is not a valid headeye.v1.GazeRequest";

// The message a SynthesizeScript body that does not parse gets.
inline constexpr char kMalformedScriptMessage[] =
    "request body is not a valid headeye.v1.GazeScript";

// SynthesizeScript's frames per FrameChunk when the script asks for 0,
// chosen from the service bench's chunk-size sweep (docs/performance.md,
// "SynthesizeScript"): frames per server CPU-second rise up to 64-256 frames
// per chunk and fall past 1024, and a chunk of 256 is about 23 KB.
inline constexpr uint32_t kDefaultFramesPerChunk = 256;

// The message a behaviour request body that does not parse gets.
inline constexpr char kMalformedBehaviourMessage[] =
    "request body is not a valid headeye.v1.BehaviourRequest";

using HeadEyeRawService = v1::HeadEyeService::WithRawCallbackMethod_Synthesize<
    v1::HeadEyeService::WithRawCallbackMethod_Plan<
        v1::HeadEyeService::WithRawCallbackMethod_SynthesizeScript<
            v1::HeadEyeService::WithCallbackMethod_ListModels<
                v1::HeadEyeService::WithRawCallbackMethod_Live<
                    v1::HeadEyeService::WithRawCallbackMethod_ExpandBehaviour<
                        v1::HeadEyeService::
                            WithRawCallbackMethod_SynthesizeBehaviour<
                                v1::HeadEyeService::Service>>>>>>>;

class HeadEyeServiceImpl final : public HeadEyeRawService {
 public:
  // `tables` must be valid (ValidateModelTables) and outlive the service;
  // they are served as the built-in "paper", the only model.
  explicit HeadEyeServiceImpl(const ModelTables& tables = DefaultModelTables(),
                              const ServiceOptions& options = {});
  // Serves every model of `models`, which must outlive the service.
  explicit HeadEyeServiceImpl(const ModelRegistry* models,
                              const ServiceOptions& options = {});
  ~HeadEyeServiceImpl() override;

  // Streams frames [start_frame, N): initial metadata first, then one frame
  // per write, the next frame evaluated only when the previous write has
  // completed (so flow control holds the server to one write buffer, and a
  // cancel or a passed deadline stops the generation at the next frame).
  // Writes are coalesced with buffer_hint except the last, which is sent
  // with the status (StartWriteAndFinish).
  grpc::ServerWriteReactor<grpc::ByteBuffer>* Synthesize(
      grpc::CallbackServerContext* context,
      const grpc::ByteBuffer* request) override;

  // Streams a gaze script's frames [start_frame, N) in FrameChunks of
  // frames_per_chunk (kDefaultFramesPerChunk for 0), with Synthesize's flow
  // control, cancellation, deadline and status rules: a chunk is evaluated
  // (by index) only when the previous write has completed, so memory is one
  // chunk whatever the clip's length.
  grpc::ServerWriteReactor<grpc::ByteBuffer>* SynthesizeScript(
      grpc::CallbackServerContext* context,
      const grpc::ByteBuffer* request) override;

  // The script a behaviour request amounts to (the behaviour library's
  // ExpandBehaviour against the tables of the model the script names),
  // counted and logged like Plan.
  grpc::ServerUnaryReactor* ExpandBehaviour(
      grpc::CallbackServerContext* context, const grpc::ByteBuffer* request,
      grpc::ByteBuffer* response) override;

  // SynthesizeScript of ExpandBehaviour(request): the same clip, checks
  // and chunks, through the same stream.
  grpc::ServerWriteReactor<grpc::ByteBuffer>* SynthesizeBehaviour(
      grpc::CallbackServerContext* context,
      const grpc::ByteBuffer* request) override;

  grpc::ServerUnaryReactor* Plan(grpc::CallbackServerContext* context,
                                 const grpc::ByteBuffer* request,
                                 grpc::ByteBuffer* response) override;

  // A live session (LiveStream, live_stream.h): one LiveInput read at a
  // time, each answered by one LiveOutput before the next is read. Counted
  // against max_calls_total and the client's share like a stream.
  grpc::ServerBidiReactor<grpc::ByteBuffer, grpc::ByteBuffer>* Live(
      grpc::CallbackServerContext* context) override;

  // Every model of the registry, in its order. Not counted against
  // max_calls_total: it reads a fixed list and never fails.
  grpc::ServerUnaryReactor* ListModels(
      grpc::CallbackServerContext* context,
      const v1::ListModelsRequest* request,
      v1::ListModelsResponse* response) override;

  // The models served; a call resolves its model name with
  // models().Find(name).
  const ModelRegistry& models() const { return *models_; }

  // From now on, a call the server cuts is logged as cut by the shutdown
  // (HeadEyeServer::Shutdown calls it first).
  void BeginShutdown() { shutting_down_.store(true); }

  const ServiceOptions& options() const { return options_; }
  const Metrics& metrics() const { return metrics_; }
  Metrics& metrics() { return metrics_; }

  // Frames evaluated and handed to gRPC since the service was made, over
  // all calls: what a test or the bench reads to see generation stop.
  uint64_t frames_generated() const {
    return frames_generated_.load(std::memory_order_relaxed);
  }
  // Synthesize and SynthesizeScript calls not yet done (OnDone not yet run).
  int64_t streams_in_flight() const { return metrics_.streams_in_flight(); }

 private:
  template <typename Encoding>
  friend class ClipStream;
  friend class LiveStream;

  // The Clip a call streams, made against the tables of the model `model`
  // names (NOT_FOUND naming it when not loaded), its refusals in the
  // wire's words.
  absl::StatusOr<Clip> ShiftClip(const v1::GazeRequest& request) const;
  absl::StatusOr<Clip> ScriptClip(const v1::GazeScript& script) const;
  // The script of a behaviour request, on the wire (start_frame, model and
  // frames_per_chunk as the request's script has them).
  absl::StatusOr<v1::GazeScript> BehaviourScript(
      const v1::BehaviourRequest& request) const;
  // SynthesizeScript's checks after the parse and admission, then Begin.
  template <typename Encoding>
  void StreamScript(ClipStream<Encoding>* stream,
                    const v1::GazeScript& request);

  // What a unary call's OK answer says in its log line: "N = 121" with
  // {"frames", 121}.
  struct UnarySummary {
    std::string text;
    const char* field;
    int64_t value;
  };
  // One unary call, the same for every unary RPC: parse `raw` as a Request
  // (INVALID_ARGUMENT with `malformed` otherwise), admit it, `answer` it,
  // serialize the answer into `response`, log it (debug when OK, warn
  // through the rate limit when refused), count it, release it.
  template <typename Request, typename Answer>
  grpc::ServerUnaryReactor* Unary(
      grpc::CallbackServerContext* context, const grpc::ByteBuffer* raw,
      grpc::ByteBuffer* response, Method method, const char* name,
      const char* malformed, std::string (*describe)(const Request&),
      const std::function<absl::StatusOr<Answer>(const Request&)>& answer,
      UnarySummary (*summary)(const Answer&));

  // Counts a call of `client` in: OK, or RESOURCE_EXHAUSTED (and not
  // counted) past max_calls_total or the client's share, with the retry
  // hint added to `context`'s trailing metadata.
  absl::Status AdmitCall(const std::string& client,
                         grpc::ServerContextBase* context);
  void ReleaseCall(const std::string& client);

  // A stream the stall watchdog looks after: the count of its completed
  // operations, which the stream bumps and the watchdog reads.
  struct StreamWatch {
    explicit StreamWatch(grpc::CallbackServerContext* c) : context(c) {}
    grpc::CallbackServerContext* const context;
    std::atomic<uint64_t> completions{0};
    std::atomic<bool> stalled{false};
    // The watchdog's own, under watch_mutex_.
    uint64_t seen = 0;
    absl::Time seen_at;
  };
  void Watch(StreamWatch* watch);
  void Unwatch(StreamWatch* watch);
  void StartWatchdog();
  void RunStallWatchdog();
  // Remembers when connection `peer` was first seen; returns that time.
  absl::Time ConnectionFirstSeen(const std::string& peer);
  // Why a call whose write failed ended, named from the server's side:
  // DEADLINE_EXCEEDED, UNAVAILABLE (shutdown, connection age) or CANCELLED
  // (the client cancelled or went away).
  absl::Status WhyCut(const grpc::CallbackServerContext* context,
                      absl::Time connection_first_seen) const;
  // Logs a failed or refused call at warn level, through the rate limit.
  void LogFailedCall(absl::string_view text,
                     std::initializer_list<LogField> fields);
  // Refusal accounting: the field named, or the limit.
  void CountRefusal(const absl::Status& status);
  // Names the field a failed status is about in the trailing metadata,
  // where the client finds it (wire::kFieldMetadataKey).
  static void AttachField(grpc::CallbackServerContext* context,
                          const absl::Status& status);

  // Set when the service was made from bare tables.
  std::unique_ptr<const ModelRegistry> owned_models_;
  const ModelRegistry* const models_;
  const ServiceOptions options_;
  Metrics metrics_;
  LogRateLimiter failed_call_logs_;
  std::atomic<uint64_t> next_call_id_{1};
  std::atomic<uint64_t> frames_generated_{0};
  const int calls_per_client_;
  // Calls in flight in total and by client: admission is one lock per
  // call, not per frame.
  std::mutex calls_mutex_;
  int calls_in_flight_ = 0;
  std::map<std::string, int, std::less<>> calls_by_client_;
  // The stall watchdog: the streams in flight, a thread that scans them.
  std::mutex watch_mutex_;
  std::condition_variable watch_wake_;
  bool watch_stop_ = false;
  std::set<StreamWatch*> watches_;
  std::thread watchdog_;
  std::atomic<bool> shutting_down_{false};
  std::mutex connections_mutex_;
  std::map<std::string, absl::Time> connection_first_seen_;
  uint64_t connection_inserts_ = 0;
};

}  // namespace headeye::server

#endif  // HEADEYE_SERVER_SERVICE_H_
