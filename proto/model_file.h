// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// Model files: a ModelTables as headeye.v1.ModelFile in proto3 JSON, so that
// a model calibrated from new recordings (or edited by hand) can be loaded
// by the CLI and the server in place of the built-in paper tables. Loading
// validates every field and names it by its JSON path; saving writes bytes
// that load back to the same tables bit for bit.

#ifndef HEADEYE_PROTO_MODEL_FILE_H_
#define HEADEYE_PROTO_MODEL_FILE_H_

#include <cstdint>
#include <string>
#include <string_view>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "headeye/model/tables.h"
#include "headeye/v1/model_file.pb.h"

namespace headeye {

// The layout version this code reads and writes (ModelFile.format_version).
inline constexpr uint32_t kModelFileFormatVersion = 1;

// A status from ModelTablesFromFile / ParseModelFile about one field carries
// its JSON path ("rows[2].eye_latency.slope") as the payload under this URL.
inline constexpr char kModelFieldPayloadUrl[] = "headeye.dev/model-field";

// SHA-256 of `bytes` as 64 lowercase hex digits.
std::string Sha256Hex(std::string_view bytes);

// `tables` as a ModelFile with format_version = kModelFileFormatVersion,
// the given name and description and no provenance. Every double is copied
// exactly, except that -0 becomes 0 (protobuf's JSON parser reads "-0" as 0;
// the model treats the two alike), so that a saved file loads back to the
// same bits. `tables` should be valid (ValidateModelTables); this function does
// not check.
v1::ModelFile ModelTablesToFile(const ModelTables& tables,
                                const std::string& name = "",
                                const std::string& description = "");

// The paper's model (DefaultModelTables) as the file models/paper.json
// holds: name "paper", a description citing the paper, provenance source
// "paper".
v1::ModelFile PaperModelFile();

// The tables in `file`, validated: format_version must be
// kModelFileFormatVersion; every row, line, shape and number must be present
// and finite; display times > 0 and strictly increasing; b > 0; table_fps
// and oculomotor_range_deg > 0 (the rules of ValidateModelTables). Errors
// are INVALID_ARGUMENT with a message naming the field's JSON path and the
// allowed range, e.g. "rows[2].eye_latency.slope must be a finite number;
// got NaN", and the path as the kModelFieldPayloadUrl payload. Provenance
// is not checked beyond being well-formed JSON.
absl::StatusOr<ModelTables> ModelTablesFromFile(const v1::ModelFile& file);

// The JSON text SaveModelFile writes for `file`: proto3 JSON with the proto
// field names, indented one space per level, every set field printed (zeros
// too), numbers that parse back to the same doubles (every -0 written as
// 0, which the parser cannot keep apart: so the text loads back to a file
// that prints the same text), ending in a newline. INVALID_ARGUMENT if
// `file` does not validate (ModelTablesFromFile).
absl::StatusOr<std::string> ModelFileToJson(const v1::ModelFile& file);

struct LoadedModel {
  ModelTables tables;       // Validated.
  std::string name;         // ModelFile.name, may be empty.
  std::string description;  // ModelFile.description, may be empty.
  std::string sha256;       // Of the file's bytes, 64 lowercase hex digits.
  v1::ModelFile file;       // Everything the file holds (provenance too).
};

// Parses model-file JSON (`origin` names it in errors, e.g. the path).
// Unknown fields are errors (a misspelt field would otherwise be ignored
// and read as missing). INVALID_ARGUMENT "<origin>: <field path>: <what>"
// for a field of the wrong type, an unknown field or a field that does not
// validate (see ModelTablesFromFile), with the path as the
// kModelFieldPayloadUrl payload; "<origin>: not a valid model file ..." for
// text that is not JSON.
absl::StatusOr<LoadedModel> ParseModelFile(const std::string& json,
                                           const std::string& origin);

// Reads and parses the file at `path`. NOT_FOUND if it does not exist,
// other read errors as the operating system reports them, parse and
// validation errors as ParseModelFile (prefixed with the path).
absl::StatusOr<LoadedModel> LoadModelFile(const std::string& path);

// Validates `file` and writes ModelFileToJson(file) to `path`, through a
// temporary file in the same directory renamed over `path`, so a reader
// never sees half a file.
absl::Status SaveModelFile(const std::string& path, const v1::ModelFile& file);

}  // namespace headeye

#endif  // HEADEYE_PROTO_MODEL_FILE_H_
