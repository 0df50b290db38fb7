// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// headeye-server's settings and their defaults. main() fills ServerOptions
// from flags of the same names (--listen, --max_concurrent_streams, ...,
// dashes accepted); the defaults live here as named constants so that tests
// can check the deployment manifests against them. docs/reliability.md says
// which measurement each limit's default comes from.

#ifndef HEADEYE_SERVER_SERVER_OPTIONS_H_
#define HEADEYE_SERVER_SERVER_OPTIONS_H_

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/time/time.h"
#include "common/heap.h"
#include "headeye/model/limits.h"
#include "spdlog/common.h"

namespace headeye::server {

// --listen: loopback only by default; a container passes 0.0.0.0:50051.
inline constexpr char kDefaultListen[] = "127.0.0.1:50051";
inline constexpr int kDefaultPort = 50051;
// --max_concurrent_streams: HTTP/2 streams (calls) at once per connection.
inline constexpr int kDefaultMaxConcurrentStreams = 100;
inline constexpr int kMaxMaxConcurrentStreams =
    std::numeric_limits<int32_t>::max();
// --max_calls_total: headeye.v1 calls (Synthesize and Plan) in flight at
// once over all connections; one more is refused with RESOURCE_EXHAUSTED.
// Health checks and reflection are not counted. A stream held by a slow
// reader costs 120-260 KiB of server RSS, and under a 2 MiB quota (the
// earlier default) gRPC began resetting streams past about 475 held streams
// (bench/results/reliability.md); 250 stays clear of both and of the pod's
// 256 Mi.
inline constexpr int kDefaultMaxCallsTotal = 250;
// --max_calls_per_client: the most of those one client (peer address, or
// mTLS identity) may hold; 0 = a quarter of --max_calls_total, at least 1.
inline constexpr int kDefaultMaxCallsPerClient = 0;
// --stream_stall_timeout: a stream none of whose writes completes for this
// long (its reader stopped) is cancelled and its slot freed; 0 = never.
inline constexpr absl::Duration kDefaultStreamStallTimeout = absl::Seconds(30);
// --max_receive_message_bytes: the largest request accepted. A GazeRequest
// is at most 45 bytes plus its model name; a GazeScript holds up to 10,000
// targets of at most 38 bytes each, so a script one target over the cap
// (about 380 KB) still reaches the server and gets its INVALID_ARGUMENT
// naming `targets`. A bigger message is refused with RESOURCE_EXHAUSTED
// before the server parses it.
inline constexpr int kDefaultMaxReceiveMessageBytes = 512 << 10;
inline constexpr int kMinMaxReceiveMessageBytes = 256;
inline constexpr int kMaxMaxReceiveMessageBytes = 64 << 20;
// --memory_quota_mib: gRPC's ResourceQuota for the transport's buffers.
// gRPC 1.51 reads a whole message before it checks its size, so this quota
// is what bounds an oversized request (at 2 MiB a 100 MiB request raised
// the peak RSS by 2.8 MB, 16 MiB: 15-22 MB, 128 MiB: 104 MB). But the quota
// is shared by every connection, and under pressure gRPC refuses valid
// traffic itself (GOAWAY "Buffers full", stream resets) where the server
// never sees it: at 2 MiB, 87 of 160 valid 290 KB scripts sent 32 at a
// time failed; from 4 MiB on none did (bench/results/hostile-load.md). 8 is
// twice that threshold and keeps an oversized request's cost near the
// size of the quota.
inline constexpr int kDefaultMemoryQuotaMib = 8;
// --max_threads: gRPC's ResourceQuota thread limit (its pollers and
// executor threads).
inline constexpr int kDefaultMaxThreads = 64;
// --heap_retain_mib: freed heap memory each of glibc malloc's arenas keeps
// for reuse instead of returning it to the kernel (M_TRIM_THRESHOLD), with
// blocks below 1 MiB taken from the heap rather than mmap'ed
// (M_MMAP_THRESHOLD). At glibc's defaults (128 KiB, then adjusted) the
// buffers of streamed chunks are handed back and faulted in again over and
// over: at 64 a saturated server streams 4-11 % more script frames per
// CPU-second, and a reading client with the same setting more than twice
// as many (docs/performance.md, "The allocator"). The cost is that the
// resident set stays near its peak after a burst, by at most this much per
// arena. 0 leaves glibc's defaults; at most 2047 (mallopt takes an int of
// bytes).
inline constexpr int kDefaultHeapRetainMib = headeye::kDefaultHeapRetainMib;
// --max_connection_idle: a connection without calls for this long is
// closed (GOAWAY). 0 = never.
inline constexpr int kDefaultMaxConnectionIdleSeconds = 120;
inline constexpr absl::Duration kDefaultMaxConnectionIdle =
    absl::Seconds(kDefaultMaxConnectionIdleSeconds);
// --keepalive_time / --keepalive_timeout: the server pings a connection
// after this long without traffic and closes it when the ack does not come
// within the timeout, so a vanished client (no FIN: a dead node, a dropped
// NAT entry) frees its streams.
inline constexpr int kDefaultKeepaliveTimeSeconds = 60;
inline constexpr absl::Duration kDefaultKeepaliveTime =
    absl::Seconds(kDefaultKeepaliveTimeSeconds);
inline constexpr int kDefaultKeepaliveTimeoutSeconds = 20;
inline constexpr absl::Duration kDefaultKeepaliveTimeout =
    absl::Seconds(kDefaultKeepaliveTimeoutSeconds);
// --keepalive_min_client_interval: clients may ping at most this often;
// more frequent pings count as strikes (two, then GOAWAY
// ENHANCE_YOUR_CALM).
inline constexpr int kDefaultKeepaliveMinClientIntervalSeconds = 10;
inline constexpr absl::Duration kDefaultKeepaliveMinClientInterval =
    absl::Seconds(kDefaultKeepaliveMinClientIntervalSeconds);
// --shutdown_grace: how long in-flight calls get to finish after SIGTERM.
// A Kubernetes terminationGracePeriodSeconds must exceed it.
inline constexpr int kDefaultShutdownGraceSeconds = 10;
inline constexpr absl::Duration kDefaultShutdownGrace =
    absl::Seconds(kDefaultShutdownGraceSeconds);
// --drain_window: after SIGTERM, how long health reports NOT_SERVING while
// the server still accepts and serves calls, so that load balancers and
// probes see the change before the listener closes. The window ends early
// once no headeye.v1 stream has been in flight for kDrainIdleEnd (an idle
// server has nobody to drain).
inline constexpr int kDefaultDrainWindowSeconds = 5;
inline constexpr absl::Duration kDefaultDrainWindow =
    absl::Seconds(kDefaultDrainWindowSeconds);
inline constexpr absl::Duration kDrainIdleEnd = absl::Milliseconds(250);
// --tls_reload_interval: how often the TLS files are checked for a new
// certificate, key or client CA (rotation without a restart).
inline constexpr int kDefaultTlsReloadIntervalSeconds = 60;
inline constexpr absl::Duration kDefaultTlsReloadInterval =
    absl::Seconds(kDefaultTlsReloadIntervalSeconds);
// --max_connection_age: connections are closed (GOAWAY, in-flight calls
// finish) after this long, so clients re-resolve and load spreads onto new
// replicas. 0 = unlimited.
inline constexpr int kDefaultMaxConnectionAgeSeconds = 300;
inline constexpr absl::Duration kDefaultMaxConnectionAge =
    absl::Seconds(kDefaultMaxConnectionAgeSeconds);
// --max_connection_age_grace: how long calls in flight on a connection
// past its age get to finish. The longest Synthesize clip lasts about 62 s
// when read in real time; twice that.
inline constexpr int kDefaultMaxConnectionAgeGraceSeconds = 120;
inline constexpr absl::Duration kDefaultMaxConnectionAgeGrace =
    absl::Seconds(kDefaultMaxConnectionAgeGraceSeconds);
// --max_frames_per_call: the most frames one call may ask for; the
// contract's cap for gaze scripts (kMaxScriptFrames, an hour at 1000 fps).
inline constexpr uint32_t kDefaultMaxFramesPerCall = kMaxScriptFrames;
// --log_level: trace, debug, info, warn or error.
inline constexpr char kDefaultLogLevel[] = "info";
// --log_format: text or json.
inline constexpr char kDefaultLogFormat[] = "text";
// --invalid_call_logs_per_second: warn lines for refused calls (invalid
// requests, limits) at most this many per second; the ones dropped are
// counted in the next line. 0 = none.
inline constexpr int kDefaultInvalidCallLogsPerSecond = 20;

struct ServerOptions {
  // "host:port" to listen on, e.g. "127.0.0.1:50051", "0.0.0.0:50051",
  // "[::1]:50051"; port 0 picks a free port (see port_file).
  std::string listen = kDefaultListen;
  // Concurrent calls per HTTP/2 connection, [1, 2^31 - 1]; further calls on
  // that connection queue in the client until one ends.
  int max_concurrent_streams = kDefaultMaxConcurrentStreams;
  // headeye.v1 calls in flight over all connections, [1, 2^31 - 1].
  int max_calls_total = kDefaultMaxCallsTotal;
  // Of those, the most one client may hold, [0, 2^31 - 1]; 0 = the default
  // share (ServiceOptions::max_calls_per_client).
  int max_calls_per_client = kDefaultMaxCallsPerClient;
  // The request metadata key a trusted front sets to the client's address
  // (ServiceOptions::client_metadata_key); empty = the peer. Lowercase
  // letters, digits, '-', '_' and '.', at most 64, not "grpc-" reserved.
  std::string client_metadata_key;
  // 0 (never) or [1ms, 596h]: how long a stream's write may stay pending.
  absl::Duration stream_stall_timeout = kDefaultStreamStallTimeout;
  // Largest request message in bytes, [256, 64 MiB].
  int max_receive_message_bytes = kDefaultMaxReceiveMessageBytes;
  // gRPC ResourceQuota: memory in MiB, [1, 1048576]; threads, [4, 65536].
  int memory_quota_mib = kDefaultMemoryQuotaMib;
  int max_threads = kDefaultMaxThreads;
  // Freed heap each malloc arena keeps, MiB, [0, 2047]; 0 = glibc's
  // defaults.
  int heap_retain_mib = kDefaultHeapRetainMib;
  // Idle connection timeout, 0 (never) or [1ms, 596h].
  absl::Duration max_connection_idle = kDefaultMaxConnectionIdle;
  // Server keepalive pings: interval [1s, 596h] and ack timeout
  // [1ms, 596h].
  absl::Duration keepalive_time = kDefaultKeepaliveTime;
  absl::Duration keepalive_timeout = kDefaultKeepaliveTimeout;
  // Whether clients may ping (and the server pings) on a connection with
  // no call in flight. false: such pings count as strikes.
  bool keepalive_permit_without_calls = false;
  // Shortest interval between client pings tolerated, [0, 596h].
  absl::Duration keepalive_min_client_interval =
      kDefaultKeepaliveMinClientInterval;
  // Time in-flight calls get after SIGTERM/SIGINT, [0, 596h]; calls running
  // then are cancelled.
  absl::Duration shutdown_grace = kDefaultShutdownGrace;
  // After SIGTERM/SIGINT, health is NOT_SERVING but calls are still
  // accepted and served for this long, [0, 596h]; 0 = refuse at once. Ends
  // early once no stream has been in flight for kDrainIdleEnd.
  absl::Duration drain_window = kDefaultDrainWindow;
  // Maximum connection age, 0 (unlimited) or [1ms, 596h]; gRPC jitters it
  // by +-10 % per connection.
  absl::Duration max_connection_age = kDefaultMaxConnectionAge;
  // Time calls in flight get once their connection is past its age,
  // [0, 596h]; calls running then are cancelled.
  absl::Duration max_connection_age_grace = kDefaultMaxConnectionAgeGrace;
  // Most frames one call may produce, [1, kMaxScriptFrames]. Read by the calls
  // whose length the client chooses freely (gaze scripts).
  uint32_t max_frames_per_call = kDefaultMaxFramesPerCall;
  // TLS: the server's certificate chain and private key (PEM files), both
  // or neither; with tls_client_ca (PEM CA bundle) every client must
  // present a certificate that CA signed (mutual TLS).
  std::string tls_cert;
  std::string tls_key;
  std::string tls_client_ca;
  // How often those files are read again, [1s, 24h]: a changed certificate
  // and key (or CA) is served to new connections from then on.
  absl::Duration tls_reload_interval = kDefaultTlsReloadInterval;
  // Serve grpc.reflection.v1alpha (for grpcurl, buf curl); off by default,
  // since it hands any client the whole schema.
  bool reflection = false;
  // "host:port" for the Prometheus endpoint (GET /metrics, plain HTTP);
  // empty = none; port 0 picks a free port (logged at start-up).
  std::string metrics_listen;
  // Minimum level logged: trace, debug, info, warn or error.
  std::string log_level = kDefaultLogLevel;
  // "text" (a timestamped line) or "json" (one JSON object per line).
  std::string log_format = kDefaultLogFormat;
  // Rate limit of warn lines for refused calls, [0, 1000000] per second.
  int invalid_call_logs_per_second = kDefaultInvalidCallLogsPerSecond;
  // When not empty, the port actually bound is written there (decimal and a
  // newline, via a temporary file and a rename) once the server accepts
  // calls: how a caller learns the port picked for "host:0".
  std::string port_file;
  // --model NAME=FILE, repeatable: model files to serve beside the
  // built-in "paper", by NAME (GazeRequest.model). Loaded and validated at
  // start-up (ModelRegistry::FromFlags); a bad value or file stops the
  // server with exit code 2.
  std::vector<std::string> models;
};

// OK, or INVALID_ARGUMENT naming the flag at fault and its allowed range
// ("--max_concurrent_streams: must be in [1, 2147483647]; got 0").
absl::Status ValidateServerOptions(const ServerOptions& options);

// "trace" | "debug" | "info" | "warn" | "error" (any case) to spdlog's
// level; INVALID_ARGUMENT naming --log_level otherwise.
absl::StatusOr<spdlog::level::level_enum> ParseLogLevel(
    const std::string& text);

}  // namespace headeye::server

#endif  // HEADEYE_SERVER_SERVER_OPTIONS_H_
