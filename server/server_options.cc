// Copyright 2026 The headeye Authors.

#include "server/server_options.h"

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"

namespace headeye::server {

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
  if (options.max_concurrent_streams < 1) {
    return absl::InvalidArgumentError(absl::StrCat(
        "--max_concurrent_streams: must be in [1, ", kMaxMaxConcurrentStreams,
        "]; got ", options.max_concurrent_streams));
  }
  // Both durations become int32 milliseconds in gRPC's channel arguments.
  if (options.shutdown_grace < absl::ZeroDuration() ||
      options.shutdown_grace >
          absl::Milliseconds(std::numeric_limits<int32_t>::max())) {
    return absl::InvalidArgumentError(
        absl::StrCat("--shutdown_grace: must be in [0, 596h] (e.g. 10s); got ",
                     absl::FormatDuration(options.shutdown_grace)));
  }
  if (options.max_connection_age < absl::ZeroDuration() ||
      (options.max_connection_age > absl::ZeroDuration() &&
       options.max_connection_age < absl::Milliseconds(1)) ||
      options.max_connection_age >
          absl::Milliseconds(std::numeric_limits<int32_t>::max())) {
    return absl::InvalidArgumentError(absl::StrCat(
        "--max_connection_age: must be 0 (unlimited) or in [1ms, 596h] (e.g. "
        "300s); got ",
        absl::FormatDuration(options.max_connection_age)));
  }
  if (absl::StatusOr<spdlog::level::level_enum> level =
          ParseLogLevel(options.log_level);
      !level.ok()) {
    return level.status();
  }
  return absl::OkStatus();
}

}  // namespace headeye::server
