// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0

#include "server/server_options.h"

#include "absl/strings/ascii.h"
#include "absl/strings/escaping.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"

namespace headeye::server {
namespace {

// Every duration becomes int32 milliseconds in gRPC's channel arguments.
constexpr absl::Duration kMaxChannelArgDuration =
    absl::Milliseconds(std::numeric_limits<int32_t>::max());

absl::Status CheckIntRange(const char* flag, int64_t value, int64_t low,
                           int64_t high) {
  if (value >= low && value <= high) return absl::OkStatus();
  return absl::InvalidArgumentError(
      absl::StrCat(flag, ": must be in [", low, ", ", high, "]; got ", value));
}

// [low, 596h], or also exactly 0 when `zero_allowed` (meaning "never").
absl::Status CheckDuration(const char* flag, absl::Duration value,
                           absl::Duration low, bool zero_allowed,
                           const char* example) {
  if (zero_allowed && value == absl::ZeroDuration()) return absl::OkStatus();
  if (value >= low && value <= kMaxChannelArgDuration) return absl::OkStatus();
  return absl::InvalidArgumentError(
      absl::StrCat(flag, ": must be ", zero_allowed ? "0 (never) or " : "",
                   "in [", absl::FormatDuration(low), ", 596h] (e.g. ", example,
                   "); got ", absl::FormatDuration(value)));
}

// A key gRPC accepts as request metadata and a front can set: lowercase
// letters, digits, '-', '_' and '.', not gRPC's own "grpc-" keys, not a
// binary ("-bin") one.
absl::Status CheckClientMetadataKey(const std::string& key) {
  if (key.empty()) return absl::OkStatus();
  constexpr size_t kMaxKeyBytes = 64;
  bool ok = key.size() <= kMaxKeyBytes && !absl::StartsWith(key, "grpc-") &&
            !absl::EndsWith(key, "-bin");
  for (const char c : key) {
    ok = ok && (absl::ascii_islower(c) || absl::ascii_isdigit(c) || c == '-' ||
                c == '_' || c == '.');
  }
  if (ok) return absl::OkStatus();
  return absl::InvalidArgumentError(absl::StrCat(
      "--client_metadata_key: must be empty or at most 64 of a-z, 0-9, '-', "
      "'_', '.', not starting \"grpc-\" nor ending \"-bin\"; got \"",
      absl::CEscape(key.substr(0, kMaxKeyBytes)), "\""));
}

}  // namespace

absl::StatusOr<spdlog::level::level_enum> ParseLogLevel(
    const std::string& text) {
  const std::string level = absl::AsciiStrToLower(text);
  if (level == "trace") return spdlog::level::trace;
  if (level == "debug") return spdlog::level::debug;
  if (level == "info") return spdlog::level::info;
  if (level == "warn") return spdlog::level::warn;
  if (level == "error") return spdlog::level::err;
  return absl::InvalidArgumentError(absl::StrCat(
      "--log_level: must be trace, debug, info, warn or error; got '", text,
      "'"));
}

absl::Status ValidateServerOptions(const ServerOptions& options) {
  if (options.listen.empty() || options.listen.find(':') == std::string::npos) {
    return absl::InvalidArgumentError(absl::StrCat(
        "--listen: must be host:port (e.g. 127.0.0.1:50051, 0.0.0.0:50051, "
        "[::1]:50051; port 0 picks a free port); got '",
        options.listen, "'"));
  }
  if (absl::Status s = CheckIntRange("--max_concurrent_streams",
                                     options.max_concurrent_streams, 1,
                                     kMaxMaxConcurrentStreams);
      !s.ok()) {
    return s;
  }
  if (absl::Status s =
          CheckIntRange("--max_calls_total", options.max_calls_total, 1,
                        std::numeric_limits<int32_t>::max());
      !s.ok()) {
    return s;
  }
  if (absl::Status s =
          CheckIntRange("--max_calls_per_client", options.max_calls_per_client,
                        0, std::numeric_limits<int32_t>::max());
      !s.ok()) {
    return s;
  }
  if (absl::Status s = CheckClientMetadataKey(options.client_metadata_key);
      !s.ok()) {
    return s;
  }
  if (absl::Status s =
          CheckDuration("--stream_stall_timeout", options.stream_stall_timeout,
                        absl::Milliseconds(1), /*zero_allowed=*/true, "30s");
      !s.ok()) {
    return s;
  }
  if (absl::Status s = CheckIntRange(
          "--max_receive_message_bytes", options.max_receive_message_bytes,
          kMinMaxReceiveMessageBytes, kMaxMaxReceiveMessageBytes);
      !s.ok()) {
    return s;
  }
  if (absl::Status s = CheckIntRange("--memory_quota_mib",
                                     options.memory_quota_mib, 1, 1 << 20);
      !s.ok()) {
    return s;
  }
  if (absl::Status s =
          CheckIntRange("--max_threads", options.max_threads, 4, 65536);
      !s.ok()) {
    return s;
  }
  if (absl::Status s = CheckIntRange(
          "--heap_retain_mib", options.heap_retain_mib, 0, kMaxHeapRetainMib);
      !s.ok()) {
    return s;
  }
  if (absl::Status s =
          CheckDuration("--max_connection_idle", options.max_connection_idle,
                        absl::Milliseconds(1), /*zero_allowed=*/true, "120s");
      !s.ok()) {
    return s;
  }
  if (absl::Status s =
          CheckDuration("--keepalive_time", options.keepalive_time,
                        absl::Seconds(1), /*zero_allowed=*/false, "60s");
      !s.ok()) {
    return s;
  }
  if (absl::Status s =
          CheckDuration("--keepalive_timeout", options.keepalive_timeout,
                        absl::Milliseconds(1), /*zero_allowed=*/false, "20s");
      !s.ok()) {
    return s;
  }
  if (absl::Status s = CheckDuration("--keepalive_min_client_interval",
                                     options.keepalive_min_client_interval,
                                     absl::ZeroDuration(),
                                     /*zero_allowed=*/true, "10s");
      !s.ok()) {
    return s;
  }
  if (absl::Status s =
          CheckDuration("--shutdown_grace", options.shutdown_grace,
                        absl::ZeroDuration(), /*zero_allowed=*/true, "10s");
      !s.ok()) {
    // Same message as before the helper: "[0, 596h]".
    return absl::InvalidArgumentError(
        absl::StrCat("--shutdown_grace: must be in [0, 596h] (e.g. 10s); got ",
                     absl::FormatDuration(options.shutdown_grace)));
  }
  if (absl::Status s =
          CheckDuration("--drain_window", options.drain_window,
                        absl::ZeroDuration(), /*zero_allowed=*/true, "5s");
      !s.ok()) {
    return s;
  }
  if (options.tls_reload_interval < absl::Seconds(1) ||
      options.tls_reload_interval > absl::Hours(24)) {
    return absl::InvalidArgumentError(
        absl::StrCat("--tls_reload_interval: must be in [1s, 24h] (e.g. 60s); "
                     "got ",
                     absl::FormatDuration(options.tls_reload_interval)));
  }
  if (options.max_connection_age != absl::ZeroDuration() &&
      !CheckDuration("--max_connection_age", options.max_connection_age,
                     absl::Milliseconds(1), false, "300s")
           .ok()) {
    return absl::InvalidArgumentError(absl::StrCat(
        "--max_connection_age: must be 0 (unlimited) or in [1ms, 596h] (e.g. "
        "300s); got ",
        absl::FormatDuration(options.max_connection_age)));
  }
  if (absl::Status s = CheckDuration(
          "--max_connection_age_grace", options.max_connection_age_grace,
          absl::ZeroDuration(), /*zero_allowed=*/true, "120s");
      !s.ok()) {
    return s;
  }
  if (absl::Status s =
          CheckIntRange("--max_frames_per_call", options.max_frames_per_call, 1,
                        kDefaultMaxFramesPerCall);
      !s.ok()) {
    return s;
  }
  if (options.tls_cert.empty() != options.tls_key.empty()) {
    return absl::InvalidArgumentError(
        "--tls_cert, --tls_key: give both (the certificate chain and its "
        "private key, PEM files) or neither");
  }
  if (!options.tls_client_ca.empty() && options.tls_cert.empty()) {
    return absl::InvalidArgumentError(
        "--tls_client_ca: needs --tls_cert and --tls_key (mutual TLS is TLS "
        "with client certificates)");
  }
  if (absl::Status s =
          CheckIntRange("--invalid_call_logs_per_second",
                        options.invalid_call_logs_per_second, 0, 1000000);
      !s.ok()) {
    return s;
  }
  if (!options.metrics_listen.empty() &&
      options.metrics_listen.find(':') == std::string::npos) {
    return absl::InvalidArgumentError(
        absl::StrCat("--metrics_listen: must be host:port (e.g. 0.0.0.0:9090, "
                     "127.0.0.1:0) or empty (no metrics); got '",
                     options.metrics_listen, "'"));
  }
  if (options.log_format != "text" && options.log_format != "json") {
    return absl::InvalidArgumentError(absl::StrCat(
        "--log_format: must be text or json; got '", options.log_format, "'"));
  }
  if (absl::StatusOr<spdlog::level::level_enum> level =
          ParseLogLevel(options.log_level);
      !level.ok()) {
    return level.status();
  }
  return absl::OkStatus();
}

}  // namespace headeye::server
