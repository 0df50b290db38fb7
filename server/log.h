// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// headeye-server's log lines: one line per event on stderr, either text (a
// timestamp, a level letter and a sentence) or JSON (one object per line:
// time, level, msg, and the event's fields as their own keys, so a log
// pipeline can filter on method, code or peer without parsing the
// sentence). gRPC's and protobuf's own log lines are routed through the
// same logger and format, behind a rate limiter of their own. Lines about
// refused calls go through a rate limiter (lines and bytes) so that a flood of
// bad requests cannot turn into a flood of log I/O.
//
// Every line is one line whatever the request held: in text format the
// sentence has its control characters, backslashes and invalid UTF-8
// escaped (\n, \xNN), in JSON every string is an escaped literal; a
// sentence longer than kMaxLogMessageBytes or a field longer than
// kMaxLogFieldBytes is cut there and marked "...[+N bytes]".

#ifndef HEADEYE_SERVER_LOG_H_
#define HEADEYE_SERVER_LOG_H_

#include <cstdint>
#include <initializer_list>
#include <mutex>
#include <string>

#include "absl/strings/string_view.h"
#include "absl/time/time.h"
#include "spdlog/common.h"

namespace headeye::server {

enum class LogFormat { kText, kJson };

// The most bytes of a line's sentence, and of one field's value, written
// before the rest is cut (at a UTF-8 boundary) and replaced by the marker
// "...[+N bytes]" (N the bytes cut). A client-chosen model name or peer
// address thus costs at most this much per line.
inline constexpr size_t kMaxLogMessageBytes = 2048;
inline constexpr size_t kMaxLogFieldBytes = 512;
// gRPC's and protobuf's own lines (a handshake error per plaintext
// connection to a TLS port, a string field of invalid UTF-8) together at
// most this many a second, and this many bytes a second; the
// next line allowed says how many were dropped.
inline constexpr int kGrpcLogLinesPerSecond = 20;
inline constexpr int64_t kGrpcLogBytesPerSecond = 16 << 10;
// A LogRateLimiter's byte budget when none is given: this many bytes per
// line of its line budget.
inline constexpr int64_t kLogBytesPerLine = 1024;

// "text" or "json"; anything else is kText (ValidateServerOptions has
// refused it already).
LogFormat ParseLogFormat(absl::string_view text);

// Installs the process-wide logger on stderr (flushed per line: a crash or
// a kill loses none) and routes gRPC's and protobuf's log lines into it.
void SetUpLogging(spdlog::level::level_enum level, LogFormat format);

// One field of a structured line. Numbers are written bare in JSON,
// strings quoted and escaped.
struct LogField {
  LogField(absl::string_view k, absl::string_view v)
      : key(k), value(v), is_number(false) {}
  LogField(absl::string_view k, const std::string& v)
      : key(k), value(v), is_number(false) {}
  LogField(absl::string_view k, const char* v)
      : key(k), value(v), is_number(false) {}
  LogField(absl::string_view k, int64_t v);
  LogField(absl::string_view k, uint64_t v);
  LogField(absl::string_view k, int v) : LogField(k, int64_t{v}) {}
  LogField(absl::string_view k, uint32_t v) : LogField(k, uint64_t{v}) {}
  LogField(absl::string_view k, double v);

  absl::string_view key;
  std::string value;
  bool is_number;
};

// Logs `text` at `level`. In text format the line is the sentence alone
// (it names the fields already); in JSON it is
// {"time":..,"level":..,"msg":text, <fields>}.
void Log(spdlog::level::level_enum level, absl::string_view text,
         std::initializer_list<LogField> fields = {});
void LogFields(spdlog::level::level_enum level, absl::string_view text,
               const LogField* fields, size_t count);

// The format SetUpLogging installed (kText before it is called).
LogFormat log_format();

// `text` as a JSON string literal, quotes included (RFC 8259 escapes;
// invalid UTF-8 bytes become U+FFFD so the line stays valid JSON).
std::string JsonQuote(absl::string_view text);

// `text` for a text-format line: backslash, control characters (newline,
// carriage return, tab, escape, ...) and DEL become \\, \n, \r, \t or
// \xNN, and so do the bytes of invalid UTF-8; nothing else changes. The
// result holds no byte below 0x20.
std::string TextEscape(absl::string_view text);

// `text` cut to at most `max_bytes` (backing off to a UTF-8 boundary) with
// "...[+N bytes]" appended, N the bytes cut; `text` itself when it fits.
std::string TruncateForLog(absl::string_view text, size_t max_bytes);

// Two token buckets: up to `lines_per_second` lines and
// `bytes_per_second` bytes a second, bursts of as many. A line is allowed
// while both have credit; its bytes are charged when it is written, so a
// long line can put the byte bucket in debt and refuse the lines after it
// until it has refilled. Thread-safe.
class LogRateLimiter {
 public:
  // `lines_per_second` >= 0; `bytes_per_second` > 0, or -1 for
  // lines_per_second * kLogBytesPerLine.
  explicit LogRateLimiter(int lines_per_second, int64_t bytes_per_second = -1);

  // Whether a line may be written now. When it may, *dropped is set to how
  // many lines were refused since the last one allowed (to be reported in
  // that line) and reset, and the next line Log writes on this thread is
  // charged to this limiter at its written size.
  bool Allow(uint64_t* dropped);
  // The same, charging `bytes` now (for a caller that formats the line
  // first).
  bool Allow(size_t bytes, uint64_t* dropped);
  // Refused lines not yet reported (for the shutdown summary); resets.
  uint64_t TakeDropped();
  // Charges `bytes` written by a line this limiter allowed.
  void Charge(size_t bytes);

 private:
  bool AllowLocked(uint64_t* dropped);

  const double lines_per_second_;
  const double bytes_per_second_;
  std::mutex mutex_;
  double line_tokens_;
  double byte_tokens_;
  absl::Time last_refill_;
  uint64_t dropped_ = 0;
};

}  // namespace headeye::server

#endif  // HEADEYE_SERVER_LOG_H_
