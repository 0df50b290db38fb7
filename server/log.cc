// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0

#include "server/log.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <memory>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/time/clock.h"
#include "google/protobuf/stubs/logging.h"
#include "grpc/support/log.h"
#include "headeye/model/numbers.h"
#include "spdlog/sinks/stdout_sinks.h"
#include "spdlog/spdlog.h"

namespace headeye::server {
namespace {

std::atomic<LogFormat> g_format{LogFormat::kText};

// The limiter whose Allow granted the next line written on this thread
// (LogRateLimiter::Allow(uint64_t*)), charged with that line's bytes.
thread_local LogRateLimiter* t_charge_next_line = nullptr;

LogRateLimiter& GrpcLogLimiter() {
  static LogRateLimiter* limiter =
      new LogRateLimiter(kGrpcLogLinesPerSecond, kGrpcLogBytesPerSecond);
  return *limiter;
}

// Length of the valid UTF-8 sequence at text[i], or 0 if none starts there.
size_t Utf8SequenceLength(absl::string_view text, size_t i) {
  const auto byte = [&](size_t k) {
    return static_cast<unsigned char>(text[k]);
  };
  const unsigned char lead = byte(i);
  size_t length = 0;
  if (lead >= 0xC2 && lead <= 0xDF)
    length = 2;
  else if (lead >= 0xE0 && lead <= 0xEF)
    length = 3;
  else if (lead >= 0xF0 && lead <= 0xF4)
    length = 4;
  else
    return 0;
  if (i + length > text.size()) return 0;
  for (size_t k = 1; k < length; ++k) {
    if ((byte(i + k) & 0xC0) != 0x80) return 0;
  }
  // Overlong forms, surrogates and code points past U+10FFFF.
  if (lead == 0xE0 && byte(i + 1) < 0xA0) return 0;
  if (lead == 0xED && byte(i + 1) >= 0xA0) return 0;
  if (lead == 0xF0 && byte(i + 1) < 0x90) return 0;
  if (lead == 0xF4 && byte(i + 1) >= 0x90) return 0;
  return length;
}

// gRPC's gpr_log lines, at their own severity, with where they come from,
// behind the rate limiter of library lines (gRPC's and protobuf's): a client
// can make gRPC log a line per connection (a failed handshake), and those must
// not flood the log either.
void FromGrpc(gpr_log_func_args* args) {
  spdlog::level::level_enum level = spdlog::level::info;
  if (args->severity == GPR_LOG_SEVERITY_DEBUG) level = spdlog::level::debug;
  if (args->severity == GPR_LOG_SEVERITY_ERROR) level = spdlog::level::err;
  if (!spdlog::should_log(level)) return;
  uint64_t dropped = 0;
  if (!GrpcLogLimiter().Allow(&dropped)) return;
  const std::string where =
      absl::StrCat(args->file != nullptr ? args->file : "?", ":", args->line);
  const absl::string_view message =
      args->message != nullptr ? args->message : "";
  if (g_format == LogFormat::kText) {
    Log(level, absl::StrCat(
                   "grpc ", where, ": ", message,
                   dropped == 0
                       ? ""
                       : absl::StrCat(" (", dropped,
                                      " library lines dropped before this)")));
  } else {
    Log(level, message,
        {{"source", "grpc"}, {"where", where}, {"dropped_lines", dropped}});
  }
}

// protobuf's own lines (a string field with invalid UTF-8, say, which a
// client sends at will) the same way, under the same limiter.
void FromProtobuf(google::protobuf::LogLevel severity, const char* file,
                  int line, const std::string& message) {
  spdlog::level::level_enum level = spdlog::level::warn;
  if (severity == google::protobuf::LOGLEVEL_INFO) level = spdlog::level::info;
  if (severity >= google::protobuf::LOGLEVEL_ERROR) level = spdlog::level::err;
  if (!spdlog::should_log(level)) return;
  uint64_t dropped = 0;
  if (!GrpcLogLimiter().Allow(&dropped)) return;
  const std::string where =
      absl::StrCat(file != nullptr ? file : "?", ":", line);
  if (g_format == LogFormat::kText) {
    Log(level, absl::StrCat(
                   "protobuf ", where, ": ", message,
                   dropped == 0
                       ? ""
                       : absl::StrCat(" (", dropped,
                                      " library lines dropped before this)")));
  } else {
    Log(level, message,
        {{"source", "protobuf"}, {"where", where}, {"dropped_lines", dropped}});
  }
}

void AppendHexEscape(unsigned char c, std::string* out) {
  static constexpr char kHex[] = "0123456789abcdef";
  out->append("\\x");
  out->push_back(kHex[c >> 4]);
  out->push_back(kHex[c & 0xF]);
}

}  // namespace

LogFormat ParseLogFormat(absl::string_view text) {
  return text == "json" ? LogFormat::kJson : LogFormat::kText;
}

void SetUpLogging(spdlog::level::level_enum level, LogFormat format) {
  g_format = format;
  auto logger = std::make_shared<spdlog::logger>(
      "headeye-server", std::make_shared<spdlog::sinks::stderr_sink_mt>());
  // No colour codes: the lines end up in container logs.
  if (format == LogFormat::kJson) {
    logger->set_pattern(R"({"time":"%Y-%m-%dT%H:%M:%S.%e%z","level":"%l",%v})");
  } else {
    logger->set_pattern("%Y-%m-%dT%H:%M:%S.%e%z %L %v");
  }
  logger->set_level(level);
  logger->flush_on(spdlog::level::trace);
  spdlog::set_default_logger(std::move(logger));
  gpr_set_log_function(FromGrpc);
  google::protobuf::SetLogHandler(FromProtobuf);
}

LogField::LogField(absl::string_view k, int64_t v)
    : key(k), value(absl::StrCat(v)), is_number(true) {}
LogField::LogField(absl::string_view k, uint64_t v)
    : key(k), value(absl::StrCat(v)), is_number(true) {}
LogField::LogField(absl::string_view k, double v)
    : key(k), value(FormatShortest(v)), is_number(std::isfinite(v)) {}

namespace {

// The escapes text and JSON lines share: a backslash and the three
// whitespace controls as \\ \n \r \t. False (nothing appended) for any
// other byte.
bool AppendShortEscape(unsigned char c, std::string* out) {
  switch (c) {
    case '\\':
      *out += "\\\\";
      return true;
    case '\n':
      *out += "\\n";
      return true;
    case '\r':
      *out += "\\r";
      return true;
    case '\t':
      *out += "\\t";
      return true;
    default:
      return false;
  }
}

}  // namespace

std::string JsonQuote(absl::string_view text) {
  std::string out = "\"";
  out.reserve(text.size() + 2);
  for (size_t i = 0; i < text.size();) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c < 0x80) {
      if (c == '"') {
        out += "\\\"";
      } else if (!AppendShortEscape(c, &out)) {
        if (c < 0x20 || c == 0x7F) {
          static constexpr char kHex[] = "0123456789abcdef";
          out += "\\u00";
          out += kHex[c >> 4];
          out += kHex[c & 0xF];
        } else {
          out += static_cast<char>(c);
        }
      }
      ++i;
      continue;
    }
    const size_t length = Utf8SequenceLength(text, i);
    if (length == 0) {
      out += "\\ufffd";
      ++i;
    } else {
      out.append(text.data() + i, length);
      i += length;
    }
  }
  out += '"';
  return out;
}

std::string TextEscape(absl::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (size_t i = 0; i < text.size();) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c >= 0x80) {
      const size_t length = Utf8SequenceLength(text, i);
      if (length == 0) {
        AppendHexEscape(c, &out);
        ++i;
      } else {
        out.append(text.data() + i, length);
        i += length;
      }
      continue;
    }
    if (!AppendShortEscape(c, &out)) {
      if (c < 0x20 || c == 0x7F) {
        AppendHexEscape(c, &out);
      } else {
        out.push_back(static_cast<char>(c));
      }
    }
    ++i;
  }
  return out;
}

std::string TruncateForLog(absl::string_view text, size_t max_bytes) {
  if (text.size() <= max_bytes) return std::string(text);
  size_t keep = max_bytes;
  // Back off over continuation bytes so no sequence is split.
  while (keep > 0 && (static_cast<unsigned char>(text[keep]) & 0xC0) == 0x80) {
    --keep;
  }
  return absl::StrCat(text.substr(0, keep), "...[+", text.size() - keep,
                      " bytes]");
}

LogFormat log_format() { return g_format; }

void Log(spdlog::level::level_enum level, absl::string_view text,
         std::initializer_list<LogField> fields) {
  LogFields(level, text, fields.begin(), fields.size());
}

void LogFields(spdlog::level::level_enum level, absl::string_view text,
               const LogField* fields, size_t count) {
  LogRateLimiter* const charge = std::exchange(t_charge_next_line, nullptr);
  if (!spdlog::should_log(level)) return;
  std::string line;
  if (g_format == LogFormat::kText) {
    line = TextEscape(TruncateForLog(text, kMaxLogMessageBytes));
  } else {
    line = absl::StrCat("\"msg\":",
                        JsonQuote(TruncateForLog(text, kMaxLogMessageBytes)));
    for (const LogField* field = fields; field != fields + count; ++field) {
      absl::StrAppend(
          &line, ",", JsonQuote(TruncateForLog(field->key, kMaxLogFieldBytes)),
          ":",
          field->is_number
              ? field->value
              : JsonQuote(TruncateForLog(field->value, kMaxLogFieldBytes)));
    }
  }
  if (charge != nullptr) charge->Charge(line.size());
  spdlog::log(level, "{}", line);
}

LogRateLimiter::LogRateLimiter(int lines_per_second, int64_t bytes_per_second)
    : lines_per_second_(lines_per_second),
      bytes_per_second_(bytes_per_second >= 0
                            ? static_cast<double>(bytes_per_second)
                            : static_cast<double>(lines_per_second) *
                                  kLogBytesPerLine),
      line_tokens_(lines_per_second_),
      byte_tokens_(bytes_per_second_),
      last_refill_(absl::Now()) {}

bool LogRateLimiter::AllowLocked(uint64_t* dropped) {
  const absl::Time now = absl::Now();
  const double elapsed = absl::ToDoubleSeconds(now - last_refill_);
  line_tokens_ =
      std::min(lines_per_second_, line_tokens_ + lines_per_second_ * elapsed);
  byte_tokens_ =
      std::min(bytes_per_second_, byte_tokens_ + bytes_per_second_ * elapsed);
  last_refill_ = now;
  if (line_tokens_ < 1.0 || byte_tokens_ <= 0.0) {
    ++dropped_;
    return false;
  }
  line_tokens_ -= 1.0;
  *dropped = std::exchange(dropped_, 0);
  return true;
}

bool LogRateLimiter::Allow(uint64_t* dropped) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!AllowLocked(dropped)) return false;
  t_charge_next_line = this;
  return true;
}

bool LogRateLimiter::Allow(size_t bytes, uint64_t* dropped) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!AllowLocked(dropped)) return false;
  byte_tokens_ -= static_cast<double>(bytes);
  return true;
}

void LogRateLimiter::Charge(size_t bytes) {
  std::lock_guard<std::mutex> lock(mutex_);
  byte_tokens_ -= static_cast<double>(bytes);
}

uint64_t LogRateLimiter::TakeDropped() {
  std::lock_guard<std::mutex> lock(mutex_);
  return std::exchange(dropped_, 0);
}

}  // namespace headeye::server
