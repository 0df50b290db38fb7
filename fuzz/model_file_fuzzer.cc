// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// Model files (proto/model_file.h) as the CLI and the server load them: any
// text goes through ParseModelFile. Besides the sanitizers' checks, it
// traps when:
//  - a refusal is not INVALID_ARGUMENT with a message that starts with the
//    origin and says what is wrong;
//  - accepted tables do not validate (ValidateModelTables), or the digest
//    is not Sha256Hex of the text;
//  - saving does not load back (ModelFileToJson, then ParseModelFile): the
//    same tables bit for bit (-0 may become 0, the header says), name and
//    description, and the same text when saved again;
//  - the tables do not serve: a few valid requests in every mode and a
//    small script are checked as fuzz/model_checks.h says (plans, a bounded
//    sample of frames, finite for plausible tables).

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "fuzz/model_checks.h"
#include "google/protobuf/stubs/logging.h"
#include "headeye/model/request.h"
#include "headeye/model/script.h"
#include "headeye/model/tables.h"
#include "model/internal/pitch.h"
#include "proto/model_file.h"

namespace {

using headeye::fuzz::Check;
using headeye::fuzz::SameBits;

constexpr char kOrigin[] = "fuzz.json";

// Bit for bit, but for -0 read back as 0 (ModelTablesToFile).
bool Same(double a, double b) { return SameBits(a, b) || (a == 0 && b == 0); }

bool SameTables(const headeye::ModelTables& a, const headeye::ModelTables& b) {
  if (a.rows.size() != b.rows.size()) return false;
  for (size_t r = 0; r < a.rows.size(); ++r) {
    if (!Same(a.rows[r].display_time_s, b.rows[r].display_time_s)) {
      return false;
    }
    for (int p = 0; p < headeye::kParameterCount; ++p) {
      const auto member = headeye::kParameterMembers<headeye::LinearFit>[p];
      const headeye::LinearFit& x = a.rows[r].fits.*member;
      const headeye::LinearFit& y = b.rows[r].fits.*member;
      if (!Same(x.slope, y.slope) || !Same(x.intercept, y.intercept)) {
        return false;
      }
    }
  }
  const headeye::ShapeConstants* sa[] = {&a.eye_saccade_shape, &a.eye_vor_shape,
                                         &a.head_movement_shape};
  const headeye::ShapeConstants* sb[] = {&b.eye_saccade_shape, &b.eye_vor_shape,
                                         &b.head_movement_shape};
  for (int s = 0; s < 3; ++s) {
    if (!Same(sa[s]->a, sb[s]->a) || !Same(sa[s]->b, sb[s]->b)) return false;
  }
  return Same(a.table_fps, b.table_fps) &&
         Same(a.oculomotor_range_deg, b.oculomotor_range_deg);
}

bool IsLowerHex(const std::string& s) {
  if (s.size() != 64) return false;
  for (char c : s) {
    if (!((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'))) return false;
  }
  return true;
}

void CheckServes(const headeye::ModelTables& tables) {
  const bool plausible = headeye::fuzz::Plausible(tables);
  for (headeye::SynthesisMode mode :
       {headeye::SynthesisMode::kGazeLocked, headeye::SynthesisMode::kPaper,
        headeye::SynthesisMode::kNatural}) {
    // A large shift at the paper's display times, and a small one below
    // and past the rows at an odd frame rate.
    headeye::GazeRequest request;
    request.mode = mode;
    request.angle_deg = 55;
    request.display_time_s = 2;
    request.fps = 60;
    headeye::fuzz::CheckRequest(tables, request, plausible);
    request.angle_deg = -7.5;
    request.display_time_s = 0.25;
    request.fps = 29.97;
    headeye::fuzz::CheckRequest(tables, request, plausible);

    // An oblique retarget while the first shift is moving, from an eye off
    // centre, with blinks.
    headeye::GazeScript script;
    script.mode = mode;
    script.fps = 60;
    script.blinks = true;
    script.seed = 7;
    const headeye::OculomotorRange range = headeye::OculomotorRangeOf(tables);
    script.start.eye_yaw_deg = 0.25 * range.yaw_deg;
    script.start.eye_pitch_deg = -0.25 * range.pitch_deg;
    headeye::GazeTarget first;
    first.yaw_deg = 40;
    first.pitch_deg = 10;
    headeye::GazeTarget second;
    second.onset_s = 0.3;
    second.yaw_deg = -60;
    second.pitch_deg = -20;
    second.display_time_s = 1;
    script.targets = {first, second};
    headeye::fuzz::CheckScript(tables, script, plausible);
  }
}

}  // namespace

// Protobuf logs every string field with invalid UTF-8 it parses; the
// fuzzer makes millions of them.
extern "C" int LLVMFuzzerInitialize(int*, char***) {
  google::protobuf::SetLogHandler(nullptr);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const absl::StatusOr<headeye::LoadedModel> loaded =
      headeye::ParseModelFile(text, kOrigin);
  if (!loaded.ok()) {
    Check(loaded.status().code() == absl::StatusCode::kInvalidArgument);
    const std::string message(loaded.status().message());
    const std::string prefix = std::string(kOrigin) + ": ";
    Check(message.size() > prefix.size() &&
          message.compare(0, prefix.size(), prefix) == 0);
    return 0;
  }
  Check(headeye::ValidateModelTables(loaded->tables).ok());
  Check(loaded->sha256 == headeye::Sha256Hex(text) &&
        IsLowerHex(loaded->sha256));
  Check(loaded->name == loaded->file.name() &&
        loaded->description == loaded->file.description());

  // What SaveModelFile writes loads back to the same model.
  const absl::StatusOr<std::string> saved =
      headeye::ModelFileToJson(loaded->file);
  Check(saved.ok() && !saved->empty() && saved->back() == '\n');
  const absl::StatusOr<headeye::LoadedModel> reloaded =
      headeye::ParseModelFile(*saved, kOrigin);
  Check(reloaded.ok());
  Check(SameTables(reloaded->tables, loaded->tables));
  Check(reloaded->name == loaded->name &&
        reloaded->description == loaded->description);
  // Saving again gives the same text: printing is deterministic, so this
  // needs a second print only when the reloaded message differs from the
  // loaded one (it may: -0 is saved as 0).
  if (reloaded->file.SerializeAsString() != loaded->file.SerializeAsString()) {
    const absl::StatusOr<std::string> saved_again =
        headeye::ModelFileToJson(reloaded->file);
    Check(saved_again.ok() && *saved_again == *saved);
  }

  CheckServes(loaded->tables);
  return 0;
}
