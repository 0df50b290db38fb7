// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// Model files: conversion between ModelTables and headeye.v1.ModelFile,
// field-by-field validation with JSON paths, and the JSON file itself.

#include "proto/model_file.h"

#include <openssl/evp.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>

#include "absl/strings/cord.h"
#include "absl/strings/str_cat.h"
#include "google/protobuf/descriptor.h"
#include "google/protobuf/message.h"
#include "google/protobuf/util/json_util.h"
#include "headeye/model/numbers.h"

namespace headeye {
namespace {

// The eight lines of a row in ParameterSet order (tables.h); their JSON
// names are kParameterNames. Plain function pointers rather than pointers
// to the proto's member functions: GCC 12's UndefinedBehaviorSanitizer
// miscomputes the index into an array of member-function pointers and
// stops the program on a false "index out of bounds" (as it did here, in
// every server start, which writes the built-in model file).
struct RowLine {
  v1::ModelFileLine* (*mutable_line)(v1::ModelFileRow&);
  const v1::ModelFileLine& (*line)(const v1::ModelFileRow&);
  bool (*has_line)(const v1::ModelFileRow&);
};
#define HEADEYE_ROW_LINE(field)                                       \
  RowLine {                                                           \
    [](v1::ModelFileRow& row) { return row.mutable_##field(); },      \
        [](const v1::ModelFileRow& row) -> const v1::ModelFileLine& { \
          return row.field();                                         \
        },                                                            \
        [](const v1::ModelFileRow& row) { return row.has_##field(); } \
  }
constexpr RowLine kRowLines[kParameterCount] = {
    HEADEYE_ROW_LINE(eye_latency),
    HEADEYE_ROW_LINE(eye_saccade_duration),
    HEADEYE_ROW_LINE(eye_vor_duration),
    HEADEYE_ROW_LINE(eye_saccade_angle),
    HEADEYE_ROW_LINE(eye_vor_angle),
    HEADEYE_ROW_LINE(head_latency),
    HEADEYE_ROW_LINE(head_movement_duration),
    HEADEYE_ROW_LINE(head_movement_angle),
};
#undef HEADEYE_ROW_LINE

absl::Status FieldError(const std::string& path, const std::string& what) {
  absl::Status status = absl::InvalidArgumentError(absl::StrCat(path, what));
  status.SetPayload(kModelFieldPayloadUrl, absl::Cord(path));
  return status;
}

// A present, finite number at `path`, with `positive` also > 0.
absl::Status CheckNumber(bool present, double value, const std::string& path,
                         bool positive) {
  if (!present) {
    return FieldError(path, positive
                                ? " is missing; it must be a finite number > 0"
                                : " is missing; it must be a finite number");
  }
  if (!std::isfinite(value) || (positive && !(value > 0))) {
    return FieldError(
        path, absl::StrCat(positive ? " must be a finite number > 0"
                                    : " must be a finite number",
                           "; got ", FormatShortest(value),
                           value == 0 ? " (a field left out reads as 0)" : ""));
  }
  return absl::OkStatus();
}

absl::Status ShapeFromFile(bool present, const v1::ModelFileShape& in,
                           const std::string& path, ShapeConstants* out) {
  if (!present) {
    return FieldError(path, " is missing; it needs a (finite) and b (> 0)");
  }
  if (absl::Status s = CheckNumber(in.has_a(), in.a(), path + ".a", false);
      !s.ok()) {
    return s;
  }
  if (absl::Status s = CheckNumber(in.has_b(), in.b(), path + ".b", true);
      !s.ok()) {
    return s;
  }
  out->a = in.a();
  out->b = in.b();
  return absl::OkStatus();
}

void ShapeToFile(const ShapeConstants& in, v1::ModelFileShape* out) {
  out->set_a(in.a + 0.0);
  out->set_b(in.b + 0.0);
}

absl::Status ReadWholeFile(const std::string& path, std::string* out) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int err = errno;
    if (err == ENOENT) {
      return absl::NotFoundError(absl::StrCat(path, ": no such file"));
    }
    return absl::FailedPreconditionError(
        absl::StrCat(path, ": cannot open: ", std::strerror(err)));
  }
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) {
    return absl::DataLossError(absl::StrCat(path, ": read error"));
  }
  *out = std::move(buffer).str();
  return absl::OkStatus();
}

// protobuf's JSON parser starts a message about a field with its path in
// parentheses, "(rows[0].eye_latency.slope): invalid value ...", or, for an
// unknown field, the parent's path and the name: "(rows[0].eye_latency)
// slopee: Cannot find field." or "rowz: Cannot find field.". Splits that
// into the field's path and what is wrong with it; the path is "" when the
// message names no field (a syntax error).
struct JsonError {
  std::string path;
  std::string what;
};
JsonError SplitJsonError(const std::string& message) {
  JsonError out{"", message};
  std::string parent;
  size_t rest = 0;
  if (!message.empty() && message[0] == '(') {
    const size_t close = message.find(')');
    if (close == std::string::npos) return out;
    parent = message.substr(1, close - 1);
    rest = close + 1;
    if (rest < message.size() && message[rest] == ':') ++rest;
    while (rest < message.size() && message[rest] == ' ') ++rest;
    out = {parent, message.substr(rest)};
  }
  static constexpr char kUnknown[] = ": Cannot find field.";
  const size_t unknown = message.find(kUnknown, rest);
  if (unknown != std::string::npos &&
      message.find_first_of(" :", rest) == unknown) {
    const std::string name = message.substr(rest, unknown - rest);
    out.path = parent.empty() ? name : absl::StrCat(parent, ".", name);
    out.what = "unknown field (misspelt, or not in this format version)";
  }
  return out;
}

}  // namespace

std::string Sha256Hex(std::string_view bytes) {
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int length = 0;
  // EVP_Digest with SHA-256 cannot fail for in-memory input short of an
  // allocation failure inside OpenSSL; an empty result would then show.
  if (EVP_Digest(bytes.data(), bytes.size(), digest, &length, EVP_sha256(),
                 nullptr) != 1) {
    return "";
  }
  static constexpr char kHex[] = "0123456789abcdef";
  std::string hex;
  hex.reserve(2 * length);
  for (unsigned int i = 0; i < length; ++i) {
    hex.push_back(kHex[digest[i] >> 4]);
    hex.push_back(kHex[digest[i] & 15]);
  }
  return hex;
}

v1::ModelFile ModelTablesToFile(const ModelTables& tables,
                                const std::string& name,
                                const std::string& description) {
  v1::ModelFile file;
  file.set_format_version(kModelFileFormatVersion);
  file.set_name(name);
  file.set_description(description);
  for (const DisplayTimeRow& row : tables.rows) {
    v1::ModelFileRow* out = file.add_rows();
    out->set_display_time_s(row.display_time_s);
    for (int k = 0; k < kParameterCount; ++k) {
      const LinearFit& fit = row.fits.*kParameterMembers<LinearFit>[k];
      v1::ModelFileLine* line = kRowLines[k].mutable_line(*out);
      line->set_slope(fit.slope + 0.0);
      line->set_intercept(fit.intercept + 0.0);
    }
  }
  ShapeToFile(tables.eye_saccade_shape, file.mutable_eye_saccade_shape());
  ShapeToFile(tables.eye_vor_shape, file.mutable_eye_vor_shape());
  ShapeToFile(tables.head_movement_shape, file.mutable_head_movement_shape());
  file.set_table_fps(tables.table_fps);
  file.set_oculomotor_range_deg(tables.oculomotor_range_deg);
  return file;
}

v1::ModelFile PaperModelFile() {
  v1::ModelFile file = ModelTablesToFile(
      DefaultModelTables(), "paper",
      "Tables 1-3 of Kagiyama et al., \"Automatic synthesis of head and eye "
      "movements of game characters that follow a change of gaze point\": "
      "nine subjects, targets at -90..90 degrees, display times 0.5-2.0 s; "
      "durations in frames at 30 fps, angles in degrees, the oculomotor "
      "range of 50 degrees is the project's (docs/model-spec.md section 5).");
  file.mutable_provenance()->set_source("paper");
  file.mutable_provenance()->set_generator("headeye_write_paper_model");
  return file;
}

absl::StatusOr<ModelTables> ModelTablesFromFile(const v1::ModelFile& file) {
  if (file.format_version() != kModelFileFormatVersion) {
    return FieldError(
        "format_version",
        absl::StrCat(" must be ", kModelFileFormatVersion,
                     " (the layout this reader knows); got ",
                     file.format_version(),
                     file.format_version() == 0 ? " (missing)" : ""));
  }
  if (file.rows_size() == 0) {
    return FieldError("rows", " must hold at least one row");
  }
  ModelTables tables;
  tables.rows.resize(file.rows_size());
  for (int i = 0; i < file.rows_size(); ++i) {
    const v1::ModelFileRow& in = file.rows(i);
    DisplayTimeRow& out = tables.rows[i];
    const std::string row_path = absl::StrCat("rows[", i, "]");
    if (absl::Status s = CheckNumber(true, in.display_time_s(),
                                     row_path + ".display_time_s", true);
        !s.ok()) {
      return s;
    }
    if (i > 0 && !(in.display_time_s() > file.rows(i - 1).display_time_s())) {
      return FieldError(
          row_path + ".display_time_s",
          absl::StrCat(" must be greater than rows[", i - 1,
                       "].display_time_s (rows in increasing display time); "
                       "got ",
                       FormatShortest(in.display_time_s()), " after ",
                       FormatShortest(file.rows(i - 1).display_time_s())));
    }
    out.display_time_s = in.display_time_s();
    for (int k = 0; k < kParameterCount; ++k) {
      const std::string path = absl::StrCat(row_path, ".", kParameterNames[k]);
      if (!kRowLines[k].has_line(in)) {
        return FieldError(path, " is missing; every row needs all eight lines");
      }
      const v1::ModelFileLine& line = kRowLines[k].line(in);
      if (absl::Status s = CheckNumber(line.has_slope(), line.slope(),
                                       path + ".slope", false);
          !s.ok()) {
        return s;
      }
      if (absl::Status s = CheckNumber(line.has_intercept(), line.intercept(),
                                       path + ".intercept", false);
          !s.ok()) {
        return s;
      }
      LinearFit& fit = out.fits.*kParameterMembers<LinearFit>[k];
      fit.slope = line.slope();
      fit.intercept = line.intercept();
    }
  }
  if (absl::Status s =
          ShapeFromFile(file.has_eye_saccade_shape(), file.eye_saccade_shape(),
                        "eye_saccade_shape", &tables.eye_saccade_shape);
      !s.ok()) {
    return s;
  }
  if (absl::Status s =
          ShapeFromFile(file.has_eye_vor_shape(), file.eye_vor_shape(),
                        "eye_vor_shape", &tables.eye_vor_shape);
      !s.ok()) {
    return s;
  }
  if (absl::Status s = ShapeFromFile(
          file.has_head_movement_shape(), file.head_movement_shape(),
          "head_movement_shape", &tables.head_movement_shape);
      !s.ok()) {
    return s;
  }
  if (absl::Status s = CheckNumber(true, file.table_fps(), "table_fps", true);
      !s.ok()) {
    return s;
  }
  tables.table_fps = file.table_fps();
  if (absl::Status s = CheckNumber(true, file.oculomotor_range_deg(),
                                   "oculomotor_range_deg", true);
      !s.ok()) {
    return s;
  }
  tables.oculomotor_range_deg = file.oculomotor_range_deg();
  // Everything ValidateModelTables checks is checked above with the field's
  // path; this keeps the two from drifting apart should the model add a
  // rule. Its messages name the same fields ("rows[1].display_time_s").
  if (absl::Status s = ValidateModelTables(tables); !s.ok()) return s;
  return tables;
}

namespace {

// Every -0 in `message` (recursively) as 0. Protobuf prints -0 as "-0",
// which its JSON parser reads back as 0, while it reads "-0.0" as -0: a file
// loaded from "-0.0" and saved as is would load back to other bits, and
// saving it again would give other bytes (found by
// fuzz/model_file_fuzzer).
void NegativeZerosToZero(google::protobuf::Message* message) {
  using google::protobuf::FieldDescriptor;
  const google::protobuf::Descriptor* d = message->GetDescriptor();
  const google::protobuf::Reflection* r = message->GetReflection();
  for (int i = 0; i < d->field_count(); ++i) {
    const FieldDescriptor* f = d->field(i);
    if (f->cpp_type() == FieldDescriptor::CPPTYPE_DOUBLE) {
      if (f->is_repeated()) {
        for (int k = 0; k < r->FieldSize(*message, f); ++k) {
          if (r->GetRepeatedDouble(*message, f, k) == 0) {
            r->SetRepeatedDouble(message, f, k, 0.0);
          }
        }
      } else if ((!f->has_presence() || r->HasField(*message, f)) &&
                 r->GetDouble(*message, f) == 0) {
        r->SetDouble(message, f, 0.0);
      }
    } else if (f->cpp_type() == FieldDescriptor::CPPTYPE_MESSAGE) {
      if (f->is_repeated()) {
        for (int k = 0; k < r->FieldSize(*message, f); ++k) {
          NegativeZerosToZero(r->MutableRepeatedMessage(message, f, k));
        }
      } else if (r->HasField(*message, f)) {
        NegativeZerosToZero(r->MutableMessage(message, f));
      }
    }
  }
}

}  // namespace

absl::StatusOr<std::string> ModelFileToJson(const v1::ModelFile& file) {
  if (absl::StatusOr<ModelTables> tables = ModelTablesFromFile(file);
      !tables.ok()) {
    return tables.status();
  }
  google::protobuf::util::JsonPrintOptions options;
  options.add_whitespace = true;
  options.preserve_proto_field_names = true;
  // Zeros are printed too: a slope of 0 is a value a reader should see, and
  // the optional fields are printed whenever they are set.
  options.always_print_primitive_fields = true;
  v1::ModelFile normalized = file;
  NegativeZerosToZero(&normalized);
  std::string json;
  if (auto status = google::protobuf::util::MessageToJsonString(normalized,
                                                                &json, options);
      !status.ok()) {
    return absl::InternalError(
        absl::StrCat("model file: cannot print JSON: ", status.ToString()));
  }
  if (json.empty() || json.back() != '\n') json.push_back('\n');
  return json;
}

absl::StatusOr<LoadedModel> ParseModelFile(const std::string& json,
                                           const std::string& origin) {
  LoadedModel loaded;
  google::protobuf::util::JsonParseOptions options;
  options.ignore_unknown_fields = false;
  if (auto status = google::protobuf::util::JsonStringToMessage(
          json, &loaded.file, options);
      !status.ok()) {
    const JsonError e = SplitJsonError(status.message().as_string());
    if (e.path.empty()) {
      return absl::InvalidArgumentError(
          absl::StrCat(origin,
                       ": not a valid model file (proto3 JSON of "
                       "headeye.v1.ModelFile): ",
                       e.what));
    }
    absl::Status error = absl::InvalidArgumentError(
        absl::StrCat(origin, ": ", e.path, ": ", e.what));
    error.SetPayload(kModelFieldPayloadUrl, absl::Cord(e.path));
    return error;
  }
  absl::StatusOr<ModelTables> tables = ModelTablesFromFile(loaded.file);
  if (!tables.ok()) {
    absl::Status status = absl::InvalidArgumentError(
        absl::StrCat(origin, ": ", tables.status().message()));
    if (auto field = tables.status().GetPayload(kModelFieldPayloadUrl)) {
      status.SetPayload(kModelFieldPayloadUrl, *field);
    }
    return status;
  }
  loaded.tables = *std::move(tables);
  loaded.name = loaded.file.name();
  loaded.description = loaded.file.description();
  loaded.sha256 = Sha256Hex(json);
  return loaded;
}

absl::StatusOr<LoadedModel> LoadModelFile(const std::string& path) {
  std::string bytes;
  if (absl::Status s = ReadWholeFile(path, &bytes); !s.ok()) return s;
  return ParseModelFile(bytes, path);
}

absl::Status SaveModelFile(const std::string& path, const v1::ModelFile& file) {
  absl::StatusOr<std::string> json = ModelFileToJson(file);
  if (!json.ok()) {
    return absl::InvalidArgumentError(
        absl::StrCat(path, ": not saved: ", json.status().message()));
  }
  const std::string temporary = absl::StrCat(path, ".tmp.", getpid());
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) {
      return absl::FailedPreconditionError(
          absl::StrCat(temporary, ": cannot create: ", std::strerror(errno)));
    }
    out.write(json->data(), static_cast<std::streamsize>(json->size()));
    out.flush();
    if (!out) {
      std::remove(temporary.c_str());
      return absl::DataLossError(absl::StrCat(temporary, ": write error"));
    }
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    const int err = errno;
    std::remove(temporary.c_str());
    return absl::FailedPreconditionError(absl::StrCat(
        path, ": cannot replace with ", temporary, ": ", std::strerror(err)));
  }
  return absl::OkStatus();
}

}  // namespace headeye
