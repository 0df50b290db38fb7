// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// The server's Prometheus metrics: counters and histograms the service
// updates on every call (lock-free on the hot path), rendered in the
// Prometheus text exposition format 0.0.4, and MetricsHttpServer, which
// serves that text at GET /metrics (civetweb, plain HTTP) for --metrics_listen.
//
// Exposed (all prefixed headeye_):
//   calls_total{method,code}             counter: calls ended, by status
//   call_duration_seconds{method}        histogram: call start to end
//   frames_sent_total                    counter: frames handed to gRPC
//   frames_delivered_total               counter: frames whose write
//                                        completed (reached the transport)
//   time_to_first_frame_seconds{method}  histogram: call start to its
//                                        first write's completion
//   stalled_streams_total                counter: streams cancelled by
//                                        --stream_stall_timeout
//   client_refusals_total{client}        counter: calls refused by
//                                        --max_calls_per_client, by client
//                                        (the first kMaxClientLabels
//                                        clients, the rest as "other")
//   response_bytes_sent_total            counter: serialized response bytes
//   streams_in_flight                    gauge: streaming calls running
//   calls_in_flight                      gauge: headeye.v1 calls running
//   rejected_requests_total{field}       counter: INVALID_ARGUMENT /
//                                        OUT_OF_RANGE by the field named,
//                                        "request" for an unparsable body
//   limit_rejections_total{limit}        counter: calls refused by a limit
//                                        (the call quota: max_calls_total,
//                                        max_calls_per_client)
//   log_lines_dropped_total              counter: rate-limited log lines
//   connections_accepted_total           counter: connections accepted
//   accept_postponed_total               counter: accepts put off for want
//                                        of a descriptor (EMFILE, ...)
//   build_info{version,grpc_version}     gauge 1
// and process_resident_memory_bytes, process_open_fds (from /proc).

#ifndef HEADEYE_SERVER_METRICS_H_
#define HEADEYE_SERVER_METRICS_H_

#include <array>
#include <atomic>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

struct mg_context;
struct mg_connection;

namespace headeye::server {

enum class Method {
  kSynthesize = 0,
  kPlan = 1,
  kSynthesizeScript = 2,
  kLive = 3,
  kExpandBehaviour = 4,
  kSynthesizeBehaviour = 5,
};
inline constexpr int kMethodCount = 6;
// Whether `method` streams frames (Plan and ExpandBehaviour are unary).
inline constexpr bool IsStream(Method method) {
  return method != Method::kPlan && method != Method::kExpandBehaviour;
}
absl::string_view MethodName(Method method);

class Metrics {
 public:
  // Upper bounds of the latency buckets, seconds (+Inf implied).
  static constexpr std::array<double, 16> kLatencyBuckets = {
      0.0005, 0.001, 0.0025, 0.005, 0.01, 0.025, 0.05, 0.1,
      0.25,   0.5,   1,      2.5,   5,    10,    30,   120};

  Metrics() = default;
  Metrics(const Metrics&) = delete;
  Metrics& operator=(const Metrics&) = delete;

  void CallStarted(Method method);
  // `seconds` from the call's start; `code` its final status.
  void CallEnded(Method method, absl::StatusCode code, double seconds);
  void FrameSent(size_t bytes);
  // A message of `frames` frames (a FrameChunk) of `bytes` bytes.
  void FramesSent(uint64_t frames, size_t bytes);
  void ResponseSent(size_t bytes);  // a unary response
  // `frames` frames whose write completed.
  void FramesDelivered(uint64_t frames);
  // A streaming call's first write completed `seconds` after its start.
  void FirstFrameDelivered(Method method, double seconds);
  void StreamStalled();
  // A call of `client` refused by its share of the call slots.
  void ClientRefused(absl::string_view client);
  // A request refused for `field` ("angle_deg", ..., "request").
  void RequestRejected(absl::string_view field);
  // A call refused by a limit ("max_calls_total", "max_frames_per_call").
  void LimitRejected(absl::string_view limit);
  void LogLinesDropped(uint64_t lines);
  // Live sessions: characters joining (+) or leaving (-), events applied.
  void LiveCharacters(int64_t delta);
  void LiveEvents(uint64_t events);
  // The server's accept loop: a connection taken, or accept() put off
  // because no descriptor (or buffer) was free.
  void ConnectionAccepted();
  void AcceptPostponed();

  int64_t streams_in_flight() const {
    return streams_in_flight_.load(std::memory_order_relaxed);
  }
  uint64_t frames_sent() const {
    return frames_sent_.load(std::memory_order_relaxed);
  }
  uint64_t frames_delivered() const {
    return frames_delivered_.load(std::memory_order_relaxed);
  }
  uint64_t stalled_streams() const {
    return stalled_streams_.load(std::memory_order_relaxed);
  }
  int64_t live_characters() const {
    return live_characters_.load(std::memory_order_relaxed);
  }
  uint64_t live_events() const {
    return live_events_.load(std::memory_order_relaxed);
  }
  uint64_t live_frames() const {
    return live_frames_.load(std::memory_order_relaxed);
  }
  // A LiveOutput of `frames` frames, `bytes` bytes (FramesSent as well).
  void LiveFramesSent(uint64_t frames, size_t bytes);

  // Distinct client labels of client_refusals_total; more are "other", so
  // that clients picking new addresses cannot grow the metrics unbounded.
  static constexpr size_t kMaxClientLabels = 32;
  uint64_t calls(Method method, absl::StatusCode code) const;

  // The exposition text, every metric with its HELP and TYPE lines.
  std::string Render() const;

 private:
  static constexpr int kCodeCount = 17;  // OK .. UNAUTHENTICATED
  struct Histogram {
    std::array<std::atomic<uint64_t>, kLatencyBuckets.size() + 1> buckets{};
    std::atomic<uint64_t> count{0};
    std::atomic<uint64_t> sum_nanos{0};
  };

  static void Observe(Histogram& h, double seconds);
  // `name`_bucket/_sum/_count by method (without Plan if `streams_only`).
  static void RenderHistogram(const std::string& name,
                              const std::array<Histogram, kMethodCount>& all,
                              bool streams_only, std::string* out);

  std::array<std::array<std::atomic<uint64_t>, kCodeCount>, kMethodCount>
      calls_{};
  std::array<Histogram, kMethodCount> latency_;
  std::array<Histogram, kMethodCount> first_frame_;
  std::atomic<uint64_t> frames_delivered_{0};
  std::atomic<uint64_t> stalled_streams_{0};
  std::array<std::atomic<int64_t>, kMethodCount> in_flight_{};
  std::atomic<int64_t> streams_in_flight_{0};
  std::atomic<uint64_t> frames_sent_{0};
  std::atomic<uint64_t> bytes_sent_{0};
  std::atomic<uint64_t> log_lines_dropped_{0};
  std::atomic<int64_t> live_characters_{0};
  std::atomic<uint64_t> live_events_{0};
  std::atomic<uint64_t> live_frames_{0};
  std::atomic<uint64_t> connections_accepted_{0};
  std::atomic<uint64_t> accept_postponed_{0};
  // Rare events (refusals): a map under a mutex is cheap enough.
  mutable std::mutex mutex_;
  std::map<std::string, uint64_t, std::less<>> rejected_by_field_;
  std::map<std::string, uint64_t, std::less<>> rejected_by_limit_;
  std::map<std::string, uint64_t, std::less<>> refused_by_client_;
};

// GET /metrics over plain HTTP/1.1 on its own port (civetweb, two
// threads); every other path is 404.
class MetricsHttpServer {
 public:
  // Listens on `listen` ("host:port"; port 0 picks one). UNAVAILABLE
  // naming --metrics_listen when it cannot.
  static absl::StatusOr<std::unique_ptr<MetricsHttpServer>> Start(
      const std::string& listen, const Metrics* metrics);
  ~MetricsHttpServer();

  int port() const { return port_; }

 private:
  MetricsHttpServer() = default;
  static int HandleMetrics(struct mg_connection* connection, void* self);

  const Metrics* metrics_ = nullptr;
  mg_context* context_ = nullptr;
  int port_ = 0;
};

}  // namespace headeye::server

#endif  // HEADEYE_SERVER_METRICS_H_
