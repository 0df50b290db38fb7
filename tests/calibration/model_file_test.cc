// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// Model files: every bad file gets an error naming its JSON field path, then
// the values: the committed models/paper.json is the paper's tables exactly
// and byte for byte what headeye_write_paper_model writes, and save/load
// round trips are bit-exact.

#include "proto/model_file.h"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

#include "google/protobuf/util/json_util.h"
#include "gtest/gtest.h"
#include "headeye/model/tables.h"
#include "tests/support/same_bits.h"
#include "tests/support/temp_dir.h"

namespace headeye {
namespace {

using ::headeye::testing::ReadFile;

using ::headeye::testing::SameBits;

::testing::AssertionResult TablesIdentical(const ModelTables& a,
                                           const ModelTables& b) {
  if (a.rows.size() != b.rows.size()) {
    return ::testing::AssertionFailure() << "row counts differ";
  }
  for (size_t i = 0; i < a.rows.size(); ++i) {
    if (!SameBits(a.rows[i].display_time_s, b.rows[i].display_time_s)) {
      return ::testing::AssertionFailure()
             << "rows[" << i << "].display_time_s";
    }
    for (int k = 0; k < kParameterCount; ++k) {
      const LinearFit& fa = a.rows[i].fits.*kParameterMembers<LinearFit>[k];
      const LinearFit& fb = b.rows[i].fits.*kParameterMembers<LinearFit>[k];
      if (!SameBits(fa.slope, fb.slope) ||
          !SameBits(fa.intercept, fb.intercept)) {
        return ::testing::AssertionFailure()
               << "rows[" << i << "]." << kParameterNames[k] << ": ("
               << fa.slope << ", " << fa.intercept << ") vs (" << fb.slope
               << ", " << fb.intercept << ")";
      }
    }
  }
  const std::pair<const ShapeConstants*, const ShapeConstants*> shapes[] = {
      {&a.eye_saccade_shape, &b.eye_saccade_shape},
      {&a.eye_vor_shape, &b.eye_vor_shape},
      {&a.head_movement_shape, &b.head_movement_shape}};
  for (const auto& [sa, sb] : shapes) {
    if (!SameBits(sa->a, sb->a) || !SameBits(sa->b, sb->b)) {
      return ::testing::AssertionFailure() << "shape constants differ";
    }
  }
  if (!SameBits(a.table_fps, b.table_fps) ||
      !SameBits(a.oculomotor_range_deg, b.oculomotor_range_deg)) {
    return ::testing::AssertionFailure() << "table_fps or OMR differ";
  }
  return ::testing::AssertionSuccess();
}

// The paper's model file as JSON, with `edit` applied to the message first.
template <typename Edit>
std::string PaperJsonWith(Edit edit) {
  v1::ModelFile file = PaperModelFile();
  edit(file);
  google::protobuf::util::JsonPrintOptions options;
  options.preserve_proto_field_names = true;
  std::string json;
  EXPECT_TRUE(
      google::protobuf::util::MessageToJsonString(file, &json, options).ok());
  return json;
}

// Parsing `json` fails with INVALID_ARGUMENT, the message naming `path` and
// the payload being `path`.
void ExpectFieldError(const std::string& json, const std::string& path,
                      const std::string& message_part = "") {
  absl::StatusOr<LoadedModel> loaded = ParseModelFile(json, "test.json");
  ASSERT_FALSE(loaded.ok()) << "expected an error about " << path;
  EXPECT_EQ(loaded.status().code(), absl::StatusCode::kInvalidArgument);
  const std::string message(loaded.status().message());
  EXPECT_NE(message.find("test.json"), std::string::npos) << message;
  EXPECT_NE(message.find(path), std::string::npos) << message;
  if (!message_part.empty()) {
    EXPECT_NE(message.find(message_part), std::string::npos) << message;
  }
  const auto payload = loaded.status().GetPayload(kModelFieldPayloadUrl);
  ASSERT_TRUE(payload.has_value()) << message;
  EXPECT_EQ(std::string(*payload), path) << message;
}

TEST(ModelFileErrors, FormatVersionMissing) {
  ExpectFieldError(
      PaperJsonWith([](v1::ModelFile& f) { f.clear_format_version(); }),
      "format_version", "must be 1");
}

TEST(ModelFileErrors, FormatVersionUnknown) {
  ExpectFieldError(
      PaperJsonWith([](v1::ModelFile& f) { f.set_format_version(2); }),
      "format_version", "got 2");
}

TEST(ModelFileErrors, NoRows) {
  ExpectFieldError(PaperJsonWith([](v1::ModelFile& f) { f.clear_rows(); }),
                   "rows", "at least one row");
}

TEST(ModelFileErrors, SlopeMissing) {
  ExpectFieldError(PaperJsonWith([](v1::ModelFile& f) {
                     f.mutable_rows(2)->mutable_eye_latency()->clear_slope();
                   }),
                   "rows[2].eye_latency.slope", "is missing");
}

TEST(ModelFileErrors, InterceptNotFinite) {
  ExpectFieldError(PaperJsonWith([](v1::ModelFile& f) {
                     f.mutable_rows(0)->mutable_eye_vor_angle()->set_intercept(
                         std::numeric_limits<double>::quiet_NaN());
                   }),
                   "rows[0].eye_vor_angle.intercept", "finite");
}

TEST(ModelFileErrors, LineMissing) {
  ExpectFieldError(PaperJsonWith([](v1::ModelFile& f) {
                     f.mutable_rows(1)->clear_head_movement_angle();
                   }),
                   "rows[1].head_movement_angle", "all eight lines");
}

TEST(ModelFileErrors, DisplayTimeMissing) {
  ExpectFieldError(PaperJsonWith([](v1::ModelFile& f) {
                     f.mutable_rows(3)->clear_display_time_s();
                   }),
                   "rows[3].display_time_s", "> 0");
}

TEST(ModelFileErrors, DisplayTimesNotIncreasing) {
  ExpectFieldError(PaperJsonWith([](v1::ModelFile& f) {
                     f.mutable_rows(2)->set_display_time_s(1.0);
                   }),
                   "rows[2].display_time_s", "greater than rows[1]");
}

TEST(ModelFileErrors, ShapeBNotPositive) {
  ExpectFieldError(PaperJsonWith([](v1::ModelFile& f) {
                     f.mutable_eye_vor_shape()->set_b(0.0);
                   }),
                   "eye_vor_shape.b", "> 0");
}

TEST(ModelFileErrors, ShapeMissing) {
  ExpectFieldError(
      PaperJsonWith([](v1::ModelFile& f) { f.clear_head_movement_shape(); }),
      "head_movement_shape", "is missing");
}

TEST(ModelFileErrors, TableFpsInfinite) {
  ExpectFieldError(PaperJsonWith([](v1::ModelFile& f) {
                     f.set_table_fps(std::numeric_limits<double>::infinity());
                   }),
                   "table_fps", "finite number > 0");
}

TEST(ModelFileErrors, OculomotorRangeNegative) {
  ExpectFieldError(
      PaperJsonWith([](v1::ModelFile& f) { f.set_oculomotor_range_deg(-1.0); }),
      "oculomotor_range_deg", "got -1");
}

TEST(ModelFileErrors, NumberOfTheWrongType) {
  std::string json = ReadFile(HEADEYE_SOURCE_DIR "/models/paper.json");
  const std::string from = "\"slope\": 0.01";
  const size_t at = json.find(from);
  ASSERT_NE(at, std::string::npos);
  json.replace(at, from.size(), "\"slope\": \"abc\"");
  ExpectFieldError(json, "rows[0].eye_latency.slope", "invalid value");
}

TEST(ModelFileErrors, UnknownField) {
  std::string json = ReadFile(HEADEYE_SOURCE_DIR "/models/paper.json");
  const std::string from = "\"slope\": 0.01";
  const size_t at = json.find(from);
  ASSERT_NE(at, std::string::npos);
  json.replace(at, from.size(), "\"slopee\": 0.01");
  ExpectFieldError(json, "rows[0].eye_latency.slopee", "unknown field");
}

TEST(ModelFileErrors, NotJson) {
  absl::StatusOr<LoadedModel> loaded =
      ParseModelFile("{\"rows\": [", "broken.json");
  ASSERT_FALSE(loaded.ok());
  EXPECT_EQ(loaded.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(loaded.status().message().find("broken.json"), std::string::npos);
}

TEST(ModelFileErrors, NoSuchFile) {
  const headeye::testing::TempDir tmp;
  ASSERT_TRUE(tmp.ok());
  absl::StatusOr<LoadedModel> loaded =
      LoadModelFile(tmp.File("does-not-exist.json"));
  ASSERT_FALSE(loaded.ok());
  EXPECT_EQ(loaded.status().code(), absl::StatusCode::kNotFound);
}

TEST(ModelFileErrors, SaveRefusesInvalidTables) {
  const headeye::testing::TempDir tmp;
  ASSERT_TRUE(tmp.ok());
  v1::ModelFile file = PaperModelFile();
  file.mutable_eye_saccade_shape()->set_b(-1.0);
  const std::string path = tmp.File("invalid.json");
  const absl::Status status = SaveModelFile(path, file);
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(status.message().find("eye_saccade_shape.b"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(path));
}

TEST(Sha256, KnownDigests) {
  // FIPS 180-2's examples.
  EXPECT_EQ(Sha256Hex(""),
            "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(Sha256Hex("abc"),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

TEST(PaperModelFile, HoldsTheDefaultTablesExactly) {
  absl::StatusOr<LoadedModel> loaded =
      LoadModelFile(HEADEYE_SOURCE_DIR "/models/paper.json");
  ASSERT_TRUE(loaded.ok()) << loaded.status();
  EXPECT_TRUE(TablesIdentical(loaded->tables, DefaultModelTables()));
  EXPECT_EQ(loaded->name, "paper");
  EXPECT_EQ(loaded->file.provenance().source(), "paper");
  // Two hand-checked cells of the paper's tables, read from the JSON.
  EXPECT_EQ(loaded->tables.rows[3].fits.head_movement_angle.slope, 0.58);
  EXPECT_EQ(loaded->tables.rows[0].fits.eye_saccade_angle.intercept, 47.32);
  EXPECT_EQ(loaded->tables.head_movement_shape.a, -0.19);
}

TEST(PaperModelFile, IsWhatTheToolWrites) {
  const std::string committed =
      ReadFile(HEADEYE_SOURCE_DIR "/models/paper.json");
  absl::StatusOr<std::string> json = ModelFileToJson(PaperModelFile());
  ASSERT_TRUE(json.ok()) << json.status();
  EXPECT_EQ(*json, committed)
      << "regenerate with: headeye_write_paper_model models/paper.json";
  absl::StatusOr<LoadedModel> loaded =
      LoadModelFile(HEADEYE_SOURCE_DIR "/models/paper.json");
  ASSERT_TRUE(loaded.ok());
  EXPECT_EQ(loaded->sha256, Sha256Hex(committed));
}

ModelTables AwkwardTables() {
  ModelTables t = DefaultModelTables();
  // Doubles whose decimal forms are long or extreme.
  t.rows[0].fits.eye_latency = {0.1 + 0.2, 1.0 / 3.0};
  t.rows[1].fits.eye_vor_angle = {-1e-17, 5e-324};
  t.rows[2].fits.head_latency = {1e300, -1e-300};
  t.rows[3].fits.head_movement_angle = {std::nextafter(0.58, 1.0), 2.0 / 3.0};
  t.rows[3].display_time_s = std::nextafter(2.0, 3.0);
  t.eye_saccade_shape = {-5e-324, std::nextafter(0.0, 1.0)};
  t.table_fps = 29.97;
  t.oculomotor_range_deg = 1.0 / 7.0;
  return t;
}

TEST(ModelFileRoundTrip, SaveThenLoadIsBitExact) {
  const headeye::testing::TempDir tmp;
  ASSERT_TRUE(tmp.ok());
  const ModelTables tables = AwkwardTables();
  ASSERT_TRUE(ValidateModelTables(tables).ok());
  const std::string path = tmp.File("awkward.json");
  ASSERT_TRUE(SaveModelFile(path, ModelTablesToFile(tables, "a", "b")).ok());
  absl::StatusOr<LoadedModel> loaded = LoadModelFile(path);
  ASSERT_TRUE(loaded.ok()) << loaded.status();
  EXPECT_TRUE(TablesIdentical(loaded->tables, tables));
  EXPECT_EQ(loaded->name, "a");
  EXPECT_EQ(loaded->description, "b");
  EXPECT_EQ(loaded->sha256, Sha256Hex(ReadFile(path)));
}

TEST(ModelFileRoundTrip, LoadThenSaveGivesTheSameBytes) {
  const headeye::testing::TempDir tmp;
  ASSERT_TRUE(tmp.ok());
  const std::string first = tmp.File("first.json");
  const std::string second = tmp.File("second.json");
  ASSERT_TRUE(SaveModelFile(first, ModelTablesToFile(AwkwardTables())).ok());
  absl::StatusOr<LoadedModel> loaded = LoadModelFile(first);
  ASSERT_TRUE(loaded.ok()) << loaded.status();
  ASSERT_TRUE(SaveModelFile(second, loaded->file).ok());
  EXPECT_EQ(ReadFile(first), ReadFile(second));
}

TEST(ModelFileRoundTrip, FileMessageBothWays) {
  const ModelTables tables = AwkwardTables();
  absl::StatusOr<ModelTables> back =
      ModelTablesFromFile(ModelTablesToFile(tables));
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_TRUE(TablesIdentical(*back, tables));
}

TEST(ModelFileRoundTrip, NegativeZeroIsSavedAsZero) {
  const headeye::testing::TempDir tmp;
  ASSERT_TRUE(tmp.ok());
  ModelTables tables = DefaultModelTables();
  tables.rows[1].fits.eye_vor_angle.slope = -0.0;
  tables.eye_vor_shape.a = -0.0;
  const std::string path = tmp.File("negative-zero.json");
  ASSERT_TRUE(SaveModelFile(path, ModelTablesToFile(tables)).ok());
  absl::StatusOr<LoadedModel> loaded = LoadModelFile(path);
  ASSERT_TRUE(loaded.ok()) << loaded.status();
  EXPECT_TRUE(SameBits(loaded->tables.rows[1].fits.eye_vor_angle.slope, 0.0));
  EXPECT_TRUE(SameBits(loaded->tables.eye_vor_shape.a, 0.0));
  ASSERT_TRUE(SaveModelFile(path, loaded->file).ok());
  absl::StatusOr<LoadedModel> again = LoadModelFile(path);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(again->sha256, loaded->sha256);
}

TEST(ModelFileRoundTrip, NegativeZeroReadFromTheTextIsSavedAsZero) {
  // Found by fuzz/model_file_fuzzer: protobuf's JSON parser keeps "-0.0" as
  // -0 (only "-0" reads as 0), and ModelFileToJson printed that -0 as "-0",
  // so the saved file loaded back to other bits and saving it again gave
  // other bytes. Every -0 is now written as 0.
  std::string json = PaperJsonWith([](v1::ModelFile& file) {
    file.mutable_rows(1)->mutable_eye_vor_angle()->set_slope(1.25);
    file.mutable_eye_vor_shape()->set_a(1.25);
  });
  for (size_t at; (at = json.find("1.25")) != std::string::npos;) {
    json.replace(at, 4, "-0.0");
  }
  const absl::StatusOr<LoadedModel> loaded = ParseModelFile(json, "t.json");
  ASSERT_TRUE(loaded.ok()) << loaded.status();
  ASSERT_TRUE(std::signbit(loaded->tables.rows[1].fits.eye_vor_angle.slope))
      << "the parser no longer keeps -0.0; this test no longer tests that";

  const absl::StatusOr<std::string> saved = ModelFileToJson(loaded->file);
  ASSERT_TRUE(saved.ok()) << saved.status();
  EXPECT_EQ(saved->find(": -0,"), std::string::npos) << *saved;
  EXPECT_EQ(saved->find(": -0\n"), std::string::npos) << *saved;
  const absl::StatusOr<LoadedModel> reloaded = ParseModelFile(*saved, "t.json");
  ASSERT_TRUE(reloaded.ok()) << reloaded.status();
  EXPECT_TRUE(SameBits(reloaded->tables.rows[1].fits.eye_vor_angle.slope, 0.0));
  EXPECT_TRUE(SameBits(reloaded->tables.eye_vor_shape.a, 0.0));
  ModelTables expected = loaded->tables;
  expected.rows[1].fits.eye_vor_angle.slope = 0.0;
  expected.eye_vor_shape.a = 0.0;
  EXPECT_TRUE(TablesIdentical(reloaded->tables, expected));
  const absl::StatusOr<std::string> saved_again =
      ModelFileToJson(reloaded->file);
  ASSERT_TRUE(saved_again.ok());
  EXPECT_EQ(*saved_again, *saved);
}

TEST(ModelFileRoundTrip, SaveReplacesAnExistingFile) {
  const headeye::testing::TempDir tmp;
  ASSERT_TRUE(tmp.ok());
  const std::string path = tmp.File("replace.json");
  ASSERT_TRUE(SaveModelFile(path, ModelTablesToFile(AwkwardTables())).ok());
  ASSERT_TRUE(SaveModelFile(path, PaperModelFile()).ok());
  absl::StatusOr<LoadedModel> loaded = LoadModelFile(path);
  ASSERT_TRUE(loaded.ok());
  EXPECT_TRUE(TablesIdentical(loaded->tables, DefaultModelTables()));
}

}  // namespace
}  // namespace headeye
