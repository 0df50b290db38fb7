// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0

#include "server/metrics.h"

#include <dirent.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>

#include "absl/memory/memory.h"
#include "absl/strings/str_cat.h"
#include "civetweb.h"
#include "grpcpp/grpcpp.h"
#include "headeye/model/numbers.h"

#ifndef HEADEYE_VERSION
#define HEADEYE_VERSION "unknown"
#endif

namespace headeye::server {
namespace {

// A label value as the text format wants it: backslash, double quote and
// line feed escaped.
std::string EscapeLabel(absl::string_view value) {
  std::string out;
  for (char c : value) {
    if (c == '\\') {
      out += "\\\\";
    } else if (c == '"') {
      out += "\\\"";
    } else if (c == '\n') {
      out += "\\n";
    } else {
      out += c;
    }
  }
  return out;
}

// A sample value: integers as integers, the rest in shortest round-trip
// form (the format takes Go's ParseFloat syntax).
std::string Value(double v) {
  if (std::isinf(v)) return v > 0 ? "+Inf" : "-Inf";
  if (std::isnan(v)) return "NaN";
  return FormatShortest(v);
}

void Header(std::string* out, absl::string_view name, absl::string_view type,
            absl::string_view help) {
  absl::StrAppend(out, "# HELP ", name, " ", help, "\n# TYPE ", name, " ", type,
                  "\n");
}

// Resident set size in bytes, from /proc/self/statm (pages).
double ResidentBytes() {
  std::ifstream statm("/proc/self/statm");
  long pages_total = 0;
  long pages_resident = 0;
  if (!(statm >> pages_total >> pages_resident)) return 0;
  return static_cast<double>(pages_resident) * sysconf(_SC_PAGESIZE);
}

double OpenFds() {
  DIR* dir = opendir("/proc/self/fd");
  if (dir == nullptr) return 0;
  int count = 0;
  while (const dirent* entry = readdir(dir)) {
    if (entry->d_name[0] != '.') ++count;
  }
  closedir(dir);
  return count - 1;  // Not the directory stream's own descriptor.
}

}  // namespace

absl::string_view MethodName(Method method) {
  switch (method) {
    case Method::kSynthesize:
      return "Synthesize";
    case Method::kPlan:
      return "Plan";
    case Method::kExpandBehaviour:
      return "ExpandBehaviour";
    case Method::kSynthesizeBehaviour:
      return "SynthesizeBehaviour";
    case Method::kSynthesizeScript:
      return "SynthesizeScript";
    case Method::kLive:
      break;
  }
  return "Live";
}

void Metrics::CallStarted(Method method) {
  in_flight_[static_cast<int>(method)].fetch_add(1, std::memory_order_relaxed);
  if (IsStream(method)) {
    streams_in_flight_.fetch_add(1, std::memory_order_relaxed);
  }
}

void Metrics::Observe(Histogram& h, double seconds) {
  size_t bucket = 0;
  while (bucket < kLatencyBuckets.size() && seconds > kLatencyBuckets[bucket]) {
    ++bucket;
  }
  h.buckets[bucket].fetch_add(1, std::memory_order_relaxed);
  h.sum_nanos.fetch_add(static_cast<uint64_t>(std::llround(seconds * 1e9)),
                        std::memory_order_relaxed);
  h.count.fetch_add(1, std::memory_order_relaxed);
}

void Metrics::RenderHistogram(const std::string& name,
                              const std::array<Histogram, kMethodCount>& all,
                              bool streams_only, std::string* out) {
  for (int m = 0; m < kMethodCount; ++m) {
    if (streams_only && !IsStream(static_cast<Method>(m))) continue;
    const Histogram& h = all[m];
    const std::string method(MethodName(static_cast<Method>(m)));
    uint64_t cumulative = 0;
    for (size_t b = 0; b <= kLatencyBuckets.size(); ++b) {
      cumulative += h.buckets[b].load(std::memory_order_relaxed);
      absl::StrAppend(
          out, name, "_bucket{method=\"", method, "\",le=\"",
          b < kLatencyBuckets.size() ? Value(kLatencyBuckets[b]) : "+Inf",
          "\"} ", cumulative, "\n");
    }
    absl::StrAppend(out, name, "_sum{method=\"", method, "\"} ",
                    Value(h.sum_nanos.load(std::memory_order_relaxed) * 1e-9),
                    "\n", name, "_count{method=\"", method, "\"} ", cumulative,
                    "\n");
  }
}

void Metrics::CallEnded(Method method, absl::StatusCode code, double seconds) {
  const int m = static_cast<int>(method);
  const int c = static_cast<int>(code);
  if (c >= 0 && c < kCodeCount) {
    calls_[m][c].fetch_add(1, std::memory_order_relaxed);
  }
  Observe(latency_[m], seconds);
  in_flight_[m].fetch_sub(1, std::memory_order_relaxed);
  if (IsStream(method)) {
    streams_in_flight_.fetch_sub(1, std::memory_order_relaxed);
  }
}

void Metrics::FramesSent(uint64_t frames, size_t bytes) {
  frames_sent_.fetch_add(frames, std::memory_order_relaxed);
  bytes_sent_.fetch_add(bytes, std::memory_order_relaxed);
}

void Metrics::FrameSent(size_t bytes) {
  frames_sent_.fetch_add(1, std::memory_order_relaxed);
  bytes_sent_.fetch_add(bytes, std::memory_order_relaxed);
}

void Metrics::FramesDelivered(uint64_t frames) {
  frames_delivered_.fetch_add(frames, std::memory_order_relaxed);
}

void Metrics::FirstFrameDelivered(Method method, double seconds) {
  Observe(first_frame_[static_cast<int>(method)], seconds);
}

void Metrics::StreamStalled() {
  stalled_streams_.fetch_add(1, std::memory_order_relaxed);
}

void Metrics::ClientRefused(absl::string_view client) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = refused_by_client_.find(client);
  if (it != refused_by_client_.end()) {
    ++it->second;
  } else if (refused_by_client_.size() < kMaxClientLabels) {
    refused_by_client_.emplace(std::string(client), 1);
  } else {
    ++refused_by_client_["other"];
  }
}

void Metrics::ResponseSent(size_t bytes) {
  bytes_sent_.fetch_add(bytes, std::memory_order_relaxed);
}

void Metrics::RequestRejected(absl::string_view field) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = rejected_by_field_.find(field);
  if (it == rejected_by_field_.end()) {
    rejected_by_field_.emplace(std::string(field), 1);
  } else {
    ++it->second;
  }
}

void Metrics::LimitRejected(absl::string_view limit) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = rejected_by_limit_.find(limit);
  if (it == rejected_by_limit_.end()) {
    rejected_by_limit_.emplace(std::string(limit), 1);
  } else {
    ++it->second;
  }
}

void Metrics::LogLinesDropped(uint64_t lines) {
  log_lines_dropped_.fetch_add(lines, std::memory_order_relaxed);
}

void Metrics::LiveCharacters(int64_t delta) {
  live_characters_.fetch_add(delta, std::memory_order_relaxed);
}

void Metrics::LiveEvents(uint64_t events) {
  live_events_.fetch_add(events, std::memory_order_relaxed);
}

void Metrics::LiveFramesSent(uint64_t frames, size_t bytes) {
  live_frames_.fetch_add(frames, std::memory_order_relaxed);
  FramesSent(frames, bytes);
}

void Metrics::ConnectionAccepted() {
  connections_accepted_.fetch_add(1, std::memory_order_relaxed);
}

void Metrics::AcceptPostponed() {
  accept_postponed_.fetch_add(1, std::memory_order_relaxed);
}

uint64_t Metrics::calls(Method method, absl::StatusCode code) const {
  return calls_[static_cast<int>(method)][static_cast<int>(code)].load(
      std::memory_order_relaxed);
}

std::string Metrics::Render() const {
  std::string out;
  Header(&out, "headeye_calls_total", "counter",
         "headeye.v1 calls ended, by method and gRPC status code.");
  for (int m = 0; m < kMethodCount; ++m) {
    for (int c = 0; c < kCodeCount; ++c) {
      const uint64_t n = calls_[m][c].load(std::memory_order_relaxed);
      // OK always, the other codes once they occurred.
      if (n == 0 && c != 0) continue;
      absl::StrAppend(
          &out, "headeye_calls_total{method=\"",
          MethodName(static_cast<Method>(m)), "\",code=\"",
          absl::StatusCodeToString(static_cast<absl::StatusCode>(c)), "\"} ", n,
          "\n");
    }
  }
  Header(&out, "headeye_call_duration_seconds", "histogram",
         "Time from a call's start to its end (the last frame written for "
         "Synthesize), seconds.");
  RenderHistogram("headeye_call_duration_seconds", latency_,
                  /*streams_only=*/false, &out);
  Header(&out, "headeye_frames_sent_total", "counter",
         "Frames handed to gRPC over all Synthesize calls.");
  absl::StrAppend(&out, "headeye_frames_sent_total ",
                  frames_sent_.load(std::memory_order_relaxed), "\n");
  Header(&out, "headeye_frames_delivered_total", "counter",
         "Frames whose write completed (they reached the transport), over "
         "all streaming calls.");
  absl::StrAppend(&out, "headeye_frames_delivered_total ",
                  frames_delivered_.load(std::memory_order_relaxed), "\n");
  Header(&out, "headeye_time_to_first_frame_seconds", "histogram",
         "Time from a streaming call's start to its first write's "
         "completion, seconds.");
  RenderHistogram("headeye_time_to_first_frame_seconds", first_frame_,
                  /*streams_only=*/true, &out);
  Header(&out, "headeye_stalled_streams_total", "counter",
         "Streams the server cancelled because no write completed for "
         "--stream_stall_timeout.");
  absl::StrAppend(&out, "headeye_stalled_streams_total ",
                  stalled_streams_.load(std::memory_order_relaxed), "\n");
  Header(&out, "headeye_response_bytes_sent_total", "counter",
         "Serialized response message bytes (without gRPC and HTTP/2 "
         "framing).");
  absl::StrAppend(&out, "headeye_response_bytes_sent_total ",
                  bytes_sent_.load(std::memory_order_relaxed), "\n");
  Header(&out, "headeye_streams_in_flight", "gauge",
         "Synthesize calls running now.");
  absl::StrAppend(&out, "headeye_streams_in_flight ",
                  streams_in_flight_.load(std::memory_order_relaxed), "\n");
  Header(&out, "headeye_calls_in_flight", "gauge",
         "headeye.v1 calls running now, by method.");
  for (int m = 0; m < kMethodCount; ++m) {
    absl::StrAppend(&out, "headeye_calls_in_flight{method=\"",
                    MethodName(static_cast<Method>(m)), "\"} ",
                    in_flight_[m].load(std::memory_order_relaxed), "\n");
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    Header(&out, "headeye_rejected_requests_total", "counter",
           "Requests refused as invalid, by the request field named "
           "(\"request\": the body is no GazeRequest).");
    for (const auto& [field, n] : rejected_by_field_) {
      absl::StrAppend(&out, "headeye_rejected_requests_total{field=\"",
                      EscapeLabel(field), "\"} ", n, "\n");
    }
    Header(&out, "headeye_limit_rejections_total", "counter",
           "Calls refused by a server limit, by the limit's flag name.");
    for (const auto& [limit, n] : rejected_by_limit_) {
      absl::StrAppend(&out, "headeye_limit_rejections_total{limit=\"",
                      EscapeLabel(limit), "\"} ", n, "\n");
    }
    Header(&out, "headeye_client_refusals_total", "counter",
           "Calls refused by --max_calls_per_client, by client (peer "
           "address or mTLS identity; past the first few, \"other\").");
    for (const auto& [client, n] : refused_by_client_) {
      absl::StrAppend(&out, "headeye_client_refusals_total{client=\"",
                      EscapeLabel(client), "\"} ", n, "\n");
    }
  }
  Header(&out, "headeye_live_sessions", "gauge",
         "Live sessions running now (as headeye_calls_in_flight's Live).");
  absl::StrAppend(&out, "headeye_live_sessions ",
                  in_flight_[static_cast<int>(Method::kLive)].load(
                      std::memory_order_relaxed),
                  "\n");
  Header(&out, "headeye_live_characters", "gauge",
         "Characters in the Live sessions running now.");
  absl::StrAppend(&out, "headeye_live_characters ",
                  live_characters_.load(std::memory_order_relaxed), "\n");
  Header(&out, "headeye_live_events_total", "counter",
         "Targets added to Live sessions' characters (events applied).");
  absl::StrAppend(&out, "headeye_live_events_total ",
                  live_events_.load(std::memory_order_relaxed), "\n");
  Header(&out, "headeye_live_frames_total", "counter",
         "Frames sent in LiveOutputs (also in headeye_frames_sent_total).");
  absl::StrAppend(&out, "headeye_live_frames_total ",
                  live_frames_.load(std::memory_order_relaxed), "\n");
  Header(&out, "headeye_log_lines_dropped_total", "counter",
         "Log lines about refused calls dropped by the rate limit.");
  absl::StrAppend(&out, "headeye_log_lines_dropped_total ",
                  log_lines_dropped_.load(std::memory_order_relaxed), "\n");
  Header(&out, "headeye_connections_accepted_total", "counter",
         "Connections the server's accept loop handed to gRPC.");
  absl::StrAppend(&out, "headeye_connections_accepted_total ",
                  connections_accepted_.load(std::memory_order_relaxed), "\n");
  Header(&out, "headeye_accept_postponed_total", "counter",
         "Times accept() found no descriptor or buffer free; the connection "
         "waited in the backlog.");
  absl::StrAppend(&out, "headeye_accept_postponed_total ",
                  accept_postponed_.load(std::memory_order_relaxed), "\n");
  Header(&out, "headeye_build_info", "gauge",
         "Always 1; the labels say what is running.");
  absl::StrAppend(&out, "headeye_build_info{version=\"",
                  EscapeLabel(HEADEYE_VERSION), "\",grpc_version=\"",
                  EscapeLabel(grpc::Version()), "\"} 1\n");
  Header(&out, "process_resident_memory_bytes", "gauge",
         "Resident memory size in bytes.");
  absl::StrAppend(&out, "process_resident_memory_bytes ",
                  Value(ResidentBytes()), "\n");
  Header(&out, "process_open_fds", "gauge", "Open file descriptors.");
  absl::StrAppend(&out, "process_open_fds ", Value(OpenFds()), "\n");
  return out;
}

absl::StatusOr<std::unique_ptr<MetricsHttpServer>> MetricsHttpServer::Start(
    const std::string& listen, const Metrics* metrics) {
  static const bool initialised = [] {
    mg_init_library(0);
    return true;
  }();
  (void)initialised;
  auto server = absl::WrapUnique(new MetricsHttpServer);
  server->metrics_ = metrics;
  // civetweb writes "host:port" for IPv4 and "[addr]:port" for IPv6 the
  // way --listen does. No document root: nothing but /metrics is served.
  const char* options[] = {"listening_ports",
                           listen.c_str(),
                           "num_threads",
                           "2",
                           "request_timeout_ms",
                           "10000",
                           "enable_keep_alive",
                           "yes",
                           nullptr};
  mg_callbacks callbacks;
  std::memset(&callbacks, 0, sizeof(callbacks));
  // civetweb prints its own errors to stderr otherwise; the status says it.
  callbacks.log_message = [](const ::mg_connection*, const char*) { return 1; };
  server->context_ = mg_start(&callbacks, nullptr, options);
  if (server->context_ == nullptr) {
    return absl::UnavailableError(
        absl::StrCat("--metrics_listen: cannot listen on ", listen,
                     " (address in use, or not an address of this machine)"));
  }
  mg_set_request_handler(server->context_, "/metrics", HandleMetrics,
                         server.get());
  mg_server_port ports[4];
  const int n = mg_get_server_ports(server->context_, 4, ports);
  if (n < 1) {
    return absl::UnavailableError(
        absl::StrCat("--metrics_listen: no port bound for ", listen));
  }
  server->port_ = ports[0].port;
  return server;
}

MetricsHttpServer::~MetricsHttpServer() {
  if (context_ != nullptr) mg_stop(context_);
}

int MetricsHttpServer::HandleMetrics(mg_connection* connection, void* self) {
  const mg_request_info* request = mg_get_request_info(connection);
  const bool head = std::strcmp(request->request_method, "HEAD") == 0;
  if (!head && std::strcmp(request->request_method, "GET") != 0) {
    mg_printf(connection,
              "HTTP/1.1 405 Method Not Allowed\r\nAllow: GET, HEAD\r\n"
              "Content-Length: 0\r\n\r\n");
    return 405;
  }
  const std::string body =
      static_cast<MetricsHttpServer*>(self)->metrics_->Render();
  mg_printf(connection,
            "HTTP/1.1 200 OK\r\n"
            "Content-Type: text/plain; version=0.0.4; charset=utf-8\r\n"
            "Content-Length: %zu\r\nCache-Control: no-store\r\n\r\n",
            body.size());
  if (!head) mg_write(connection, body.data(), body.size());
  return 200;
}

}  // namespace headeye::server
