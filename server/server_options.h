// Copyright 2026 The headeye Authors.
//
// headeye-server's settings and their defaults. main() fills ServerOptions
// from flags of the same names (--listen, --max_concurrent_streams, ...,
// dashes accepted); the defaults live here as named constants so that tests
// can check the deployment manifests against them.

#ifndef HEADEYE_SERVER_SERVER_OPTIONS_H_
#define HEADEYE_SERVER_SERVER_OPTIONS_H_

#include <cstdint>
#include <limits>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/time/time.h"
#include "spdlog/common.h"

namespace headeye::server {

// --listen: loopback only by default; a container passes 0.0.0.0:50051.
inline constexpr char kDefaultListen[] = "127.0.0.1:50051";
inline constexpr int kDefaultPort = 50051;
// --max_concurrent_streams: HTTP/2 streams (calls) at once per connection.
inline constexpr int kDefaultMaxConcurrentStreams = 100;
inline constexpr int kMaxMaxConcurrentStreams =
    std::numeric_limits<int32_t>::max();
// --shutdown_grace: how long in-flight calls get to finish after SIGTERM.
// A Kubernetes terminationGracePeriodSeconds must exceed it.
inline constexpr int kDefaultShutdownGraceSeconds = 10;
inline constexpr absl::Duration kDefaultShutdownGrace =
    absl::Seconds(kDefaultShutdownGraceSeconds);
// --max_connection_age: connections are closed (GOAWAY, in-flight calls
// finish) after this long, so clients re-resolve and load spreads onto new
// replicas. 0 = unlimited.
inline constexpr int kDefaultMaxConnectionAgeSeconds = 300;
inline constexpr absl::Duration kDefaultMaxConnectionAge =
    absl::Seconds(kDefaultMaxConnectionAgeSeconds);
// --log_level: trace, debug, info, warn or error.
inline constexpr char kDefaultLogLevel[] = "info";

struct ServerOptions {
  // "host:port" to listen on, e.g. "127.0.0.1:50051", "0.0.0.0:50051",
  // "[::1]:50051"; port 0 picks a free port (see port_file).
  std::string listen = kDefaultListen;
  // Concurrent calls per HTTP/2 connection, [1, 2^31 - 1]; further calls on
  // that connection queue in the client until one ends.
  int max_concurrent_streams = kDefaultMaxConcurrentStreams;
  // Time in-flight calls get after SIGTERM/SIGINT, [0, 596h]; calls running
  // then are cancelled. Also the grace a connection past max_connection_age
  // gives its calls.
  absl::Duration shutdown_grace = kDefaultShutdownGrace;
  // Maximum connection age, 0 (unlimited) or [1ms, 596h].
  absl::Duration max_connection_age = kDefaultMaxConnectionAge;
  // Minimum level logged: trace, debug, info, warn or error.
  std::string log_level = kDefaultLogLevel;
  // When not empty, the port actually bound is written there (decimal and a
  // newline, via a temporary file and a rename) once the server accepts
  // calls: how a caller learns the port picked for "host:0".
  std::string port_file;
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
