// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0

#include "proto/strict_json.h"

#include <cctype>
#include <cstddef>
#include <map>
#include <string>
#include <utility>

#include "absl/strings/cord.h"
#include "absl/strings/str_cat.h"
#include "google/protobuf/util/json_util.h"
#include "headeye/model/request.h"

namespace headeye::wire {
namespace {

using google::protobuf::Descriptor;
using google::protobuf::FieldDescriptor;

// Well-known types whose JSON is not an object of their fields (a
// Timestamp is a string, a Struct any object): their keys are only checked
// for repeats.
bool HasSpecialJson(const Descriptor& d) {
  return d.file()->name().rfind("google/protobuf/", 0) == 0;
}

// The field `key` names in `message`: its proto name or its JSON name.
const FieldDescriptor* FieldForKey(const Descriptor& message,
                                   const std::string& key) {
  if (const FieldDescriptor* field = message.FindFieldByName(key)) {
    return field;
  }
  for (int i = 0; i < message.field_count(); ++i) {
    if (message.field(i)->json_name() == key) return message.field(i);
  }
  return nullptr;
}

// What a JSON value is read as: a message (its fields' spellings are
// checked), or anything else (an object's keys are checked for repeats
// only).
struct Schema {
  const Descriptor* message = nullptr;
};

// Where an object key was seen, to name both places of a repeat.
struct Seen {
  std::string key;
  int line = 0;
  int column = 0;
};

class Checker {
 public:
  explicit Checker(std::string_view text) : text_(text) {}

  absl::Status Check(const Descriptor& descriptor) {
    SkipSpace();
    if (AtEnd()) return Error("", "expected a JSON object, got no text");
    if (Peek() != '{') {
      return Error("", "expected a JSON object ({...}) at the top level");
    }
    if (absl::Status s = Value(Schema{&descriptor}, "", 0); !s.ok()) {
      return s;
    }
    SkipSpace();
    if (!AtEnd()) {
      return Error("", "unexpected text after the end of the JSON object");
    }
    return absl::OkStatus();
  }

 private:
  bool AtEnd() const { return pos_ >= text_.size(); }
  char Peek() const { return text_[pos_]; }

  void Advance() {
    if (text_[pos_] == '\n') {
      ++line_;
      line_start_ = pos_ + 1;
    }
    ++pos_;
  }

  void SkipSpace() {
    while (!AtEnd() && (Peek() == ' ' || Peek() == '\t' || Peek() == '\n' ||
                        Peek() == '\r')) {
      Advance();
    }
  }

  int Column() const { return static_cast<int>(pos_ - line_start_) + 1; }

  absl::Status Error(const std::string& path, const std::string& what) {
    absl::Status status = absl::InvalidArgumentError(
        absl::StrCat(line_, ":", Column(), ": ",
                     path.empty() ? "(top level)" : path, ": ", what));
    if (!path.empty()) status.SetPayload(kFieldPayloadUrl, absl::Cord(path));
    return status;
  }

  // What the text holds at the current position, for messages.
  std::string Found() const {
    if (AtEnd()) return "the end of the text";
    const char c = Peek();
    if (c == '\'') return "a single quote (JSON strings take double quotes)";
    if (c == '/') return "'/' (JSON has no comments)";
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
      return absl::StrCat("the control character ",
                          static_cast<int>(static_cast<unsigned char>(c)));
    }
    return absl::StrCat("'", std::string(1, c), "'");
  }

  absl::Status Value(const Schema& schema, const std::string& path, int depth) {
    SkipSpace();
    if (AtEnd())
      return Error(path, "expected a value, got the end of the text");
    switch (Peek()) {
      case '{':
        return Object(schema, path, depth + 1);
      case '[':
        return Array(schema, path, depth + 1);
      case '"':
        return String(path, nullptr);
      case 't':
        return Literal("true", path);
      case 'f':
        return Literal("false", path);
      case 'n':
        return Literal("null", path);
      default:
        if (Peek() == '-' || (Peek() >= '0' && Peek() <= '9')) {
          return Number(path);
        }
        return Error(path, absl::StrCat("expected a value, got ", Found()));
    }
  }

  absl::Status Literal(std::string_view word, const std::string& path) {
    if (text_.substr(pos_, word.size()) != word) {
      return Error(path, absl::StrCat("expected a value, got ", Found()));
    }
    for (size_t i = 0; i < word.size(); ++i) Advance();
    return absl::OkStatus();
  }

  // RFC 8259's number: -? (0 | [1-9][0-9]*) (. [0-9]+)? ([eE] [+-]? [0-9]+)?
  absl::Status Number(const std::string& path) {
    auto digits = [this] {
      size_t n = 0;
      while (!AtEnd() && Peek() >= '0' && Peek() <= '9') {
        Advance();
        ++n;
      }
      return n;
    };
    if (Peek() == '-') Advance();
    if (AtEnd() || !(Peek() >= '0' && Peek() <= '9')) {
      return Error(path, absl::StrCat("expected a digit, got ", Found()));
    }
    if (Peek() == '0') {
      Advance();
      if (!AtEnd() && Peek() >= '0' && Peek() <= '9') {
        return Error(path, "a number may not have a leading zero");
      }
    } else {
      digits();
    }
    if (!AtEnd() && Peek() == '.') {
      Advance();
      if (digits() == 0) {
        return Error(path,
                     absl::StrCat("expected a digit after '.', got ", Found()));
      }
    }
    if (!AtEnd() && (Peek() == 'e' || Peek() == 'E')) {
      Advance();
      if (!AtEnd() && (Peek() == '+' || Peek() == '-')) Advance();
      if (digits() == 0) {
        return Error(path, absl::StrCat("expected a digit in the exponent, "
                                        "got ",
                                        Found()));
      }
    }
    return absl::OkStatus();
  }

  // A double-quoted string with RFC 8259's escapes; its bytes (escapes
  // resolved for \", \\, \/ and the letters; \u kept as written, which is
  // enough to tell keys apart: protobuf's keys are ASCII) into `out`.
  absl::Status String(const std::string& path, std::string* out) {
    Advance();  // The opening quote.
    for (;;) {
      if (AtEnd()) return Error(path, "unterminated string");
      const char c = Peek();
      if (c == '"') {
        Advance();
        return absl::OkStatus();
      }
      if (static_cast<unsigned char>(c) < 0x20) {
        return Error(path, absl::StrCat("a string may not hold ", Found(),
                                        " (escape it)"));
      }
      if (c != '\\') {
        if (out != nullptr) out->push_back(c);
        Advance();
        continue;
      }
      Advance();
      if (AtEnd()) return Error(path, "unterminated string");
      const char e = Peek();
      static constexpr std::string_view kSimple = "\"\\/bfnrt";
      static constexpr std::string_view kMeaning = "\"\\/\b\f\n\r\t";
      if (const size_t k = kSimple.find(e); k != std::string_view::npos) {
        if (out != nullptr) out->push_back(kMeaning[k]);
        Advance();
        continue;
      }
      if (e != 'u') {
        return Error(path, absl::StrCat("invalid escape '\\", std::string(1, e),
                                        "' in a string"));
      }
      if (out != nullptr) out->append("\\u");
      Advance();
      for (int i = 0; i < 4; ++i) {
        if (AtEnd() || !std::isxdigit(static_cast<unsigned char>(Peek()))) {
          return Error(path, "\\u takes four hex digits");
        }
        if (out != nullptr) out->push_back(Peek());
        Advance();
      }
    }
  }

  absl::Status Array(const Schema& schema, const std::string& path, int depth) {
    if (depth > kMaxJsonDepth) {
      return Error(
          path, absl::StrCat("nested deeper than ", kMaxJsonDepth, " levels"));
    }
    Advance();  // '['
    SkipSpace();
    if (!AtEnd() && Peek() == ']') {
      Advance();
      return absl::OkStatus();
    }
    for (size_t k = 0;; ++k) {
      const std::string element = absl::StrCat(path, "[", k, "]");
      SkipSpace();
      if (!AtEnd() && Peek() == ']') {
        return Error(path, "trailing comma before ']'");
      }
      if (absl::Status s = Value(schema, element, depth); !s.ok()) return s;
      SkipSpace();
      if (AtEnd()) return Error(path, "unterminated array (no ']')");
      if (Peek() == ']') {
        Advance();
        return absl::OkStatus();
      }
      if (Peek() != ',') {
        return Error(path, absl::StrCat("expected ',' or ']' after ", element,
                                        ", got ", Found()));
      }
      Advance();
    }
  }

  absl::Status Object(const Schema& schema, const std::string& path,
                      int depth) {
    if (depth > kMaxJsonDepth) {
      return Error(
          path, absl::StrCat("nested deeper than ", kMaxJsonDepth, " levels"));
    }
    const bool fields =
        schema.message != nullptr && !HasSpecialJson(*schema.message);
    std::map<std::string, Seen> keys;                    // By key as written.
    std::map<const FieldDescriptor*, Seen> fields_seen;  // By field.
    Advance();                                           // '{'
    SkipSpace();
    if (!AtEnd() && Peek() == '}') {
      Advance();
      return absl::OkStatus();
    }
    for (bool first = true;; first = false) {
      SkipSpace();
      if (!AtEnd() && Peek() == '}' && !first) {
        return Error(path, "trailing comma before '}'");
      }
      if (AtEnd() || Peek() != '"') {
        return Error(
            path, absl::StrCat("expected a double-quoted key, got ", Found()));
      }
      const Seen where{"", line_, Column()};
      std::string key;
      if (absl::Status s = String(path, &key); !s.ok()) return s;
      const FieldDescriptor* field =
          fields ? FieldForKey(*schema.message, key) : nullptr;
      const std::string child =
          field != nullptr
              ? (path.empty() ? field->name()
                              : absl::StrCat(path, ".", field->name()))
          : path.empty() ? key
                         : absl::StrCat(path, ".", key);
      if (auto it = keys.find(key); it != keys.end()) {
        return ErrorAt(where, child,
                       absl::StrCat("the key \"", key, "\" is given twice (",
                                    it->second.line, ":", it->second.column,
                                    " and here)"));
      }
      keys[key] = Seen{key, where.line, where.column};
      if (field != nullptr) {
        if (auto it = fields_seen.find(field); it != fields_seen.end()) {
          return ErrorAt(
              where, child,
              absl::StrCat("the field is given twice, as \"", it->second.key,
                           "\" (", it->second.line, ":", it->second.column,
                           ") and as \"", key, "\"; give it once"));
        }
        fields_seen[field] = Seen{key, where.line, where.column};
      }
      SkipSpace();
      if (AtEnd() || Peek() != ':') {
        return Error(child,
                     absl::StrCat("expected ':' after the key, got ", Found()));
      }
      Advance();
      // A message field's value is read as that message; a map's object
      // (whose keys are map keys, not fields) only for repeated keys.
      Schema value_schema;
      if (field != nullptr && !field->is_map() &&
          field->type() == FieldDescriptor::TYPE_MESSAGE) {
        value_schema.message = field->message_type();
      }
      if (absl::Status s = Value(value_schema, child, depth); !s.ok()) {
        return s;
      }
      SkipSpace();
      if (AtEnd()) return Error(path, "unterminated object (no '}')");
      if (Peek() == '}') {
        Advance();
        return absl::OkStatus();
      }
      if (Peek() != ',') {
        return Error(path, absl::StrCat("expected ',' or '}' after ", child,
                                        ", got ", Found()));
      }
      Advance();
    }
  }

  // An error at an earlier place (a key already read past).
  absl::Status ErrorAt(const Seen& where, const std::string& path,
                       const std::string& what) {
    absl::Status status = absl::InvalidArgumentError(
        absl::StrCat(where.line, ":", where.column, ": ", path, ": ", what));
    status.SetPayload(kFieldPayloadUrl, absl::Cord(path));
    return status;
  }

  std::string_view text_;
  size_t pos_ = 0;
  int line_ = 1;
  size_t line_start_ = 0;
};

}  // namespace

absl::Status CheckStrictJson(std::string_view json,
                             const Descriptor& descriptor) {
  return Checker(json).Check(descriptor);
}

absl::Status StrictJsonToMessage(std::string_view json,
                                 google::protobuf::Message* message) {
  if (absl::Status s = CheckStrictJson(json, *message->GetDescriptor());
      !s.ok()) {
    return s;
  }
  message->Clear();
  const auto parsed = google::protobuf::util::JsonStringToMessage(
      google::protobuf::StringPiece(json.data(), json.size()), message);
  if (!parsed.ok()) {
    return absl::InvalidArgumentError(std::string(parsed.message()));
  }
  return absl::OkStatus();
}

}  // namespace headeye::wire
