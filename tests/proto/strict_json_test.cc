// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// proto/strict_json: every kind of text protobuf's JSON parser would take
// but a script must not say (a matrix of them, each with the place and the
// path it must name), protobuf's own errors after the check, and valid
// scripts reading exactly as protobuf reads them.

#include "proto/strict_json.h"

#include <ostream>
#include <string>

#include "absl/strings/cord.h"
#include "gmock/gmock.h"
#include "google/protobuf/util/json_util.h"
#include "gtest/gtest.h"
#include "headeye/model/request.h"
#include "headeye/v1/headeye.pb.h"

namespace headeye {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

struct Bad {
  const char* label;
  const char* json;
  const char* place;  // "LINE:COLUMN: PATH: ", the message's start.
  const char* what;   // In the message.
  const char* field;  // The payload; "" for none.
};

// Test names and failures show the case's label.
void PrintTo(const Bad& bad, std::ostream* os) { *os << bad.label; }

class StrictJsonBadTest : public ::testing::TestWithParam<Bad> {};

TEST_P(StrictJsonBadTest, IsRefusedNamingThePlaceAndThePath) {
  const Bad& c = GetParam();
  v1::GazeScript script;
  const absl::Status status = wire::StrictJsonToMessage(c.json, &script);
  ASSERT_EQ(status.code(), absl::StatusCode::kInvalidArgument) << status;
  EXPECT_THAT(std::string(status.message()), StartsWith(c.place));
  EXPECT_THAT(std::string(status.message()), HasSubstr(c.what));
  EXPECT_EQ(InvalidField(status), c.field);
}

INSTANTIATE_TEST_SUITE_P(
    Matrix, StrictJsonBadTest,
    ::testing::Values(
        // What protobuf 3.21 accepts silently.
        Bad{"TrailingCommaInObject", "{\"fps\": 30,}",
            "1:12: (top level): ", "trailing comma before '}'", ""},
        Bad{"TrailingCommaInArray",
            "{\"targets\": [{\"yaw_deg\": 1}, {\"yaw_deg\": 2},]}",
            "1:45: targets: ", "trailing comma before ']'", "targets"},
        Bad{"SingleQuotedKey", "{'fps': 30}",
            "1:2: (top level): ", "single quote", ""},
        Bad{"SingleQuotedValue", "{\"mode\": 'SYNTHESIS_MODE_PAPER'}",
            "1:10: mode: ", "single quote", "mode"},
        Bad{"DuplicateKey", "{\"fps\":30,\"fps\":60}", "1:11: fps: ",
            "the key \"fps\" is given twice (1:2 and here)", "fps"},
        Bad{"BothSpellings",
            "{\"targets\": [\n  {\"onset_s\": 0},\n  {\"onset_s\": 1},\n"
            "  {\"yawDeg\": 30, \"yaw_deg\": -30}\n]}",
            "4:18: targets[2].yaw_deg: ",
            "given twice, as \"yawDeg\" (4:4) and as \"yaw_deg\"",
            "targets[2].yaw_deg"},
        Bad{"BothSpellingsNested",
            "{\"start\": {\"eye_yaw_deg\": 1, \"eyeYawDeg\": 2}}",
            "1:30: start.eye_yaw_deg: ", "given twice", "start.eye_yaw_deg"},
        Bad{"DuplicateUnknownKey", "{\"nope\": 1, \"nope\": 2}",
            "1:13: nope: ", "given twice", "nope"},
        // Not JSON at all.
        Bad{"Empty", "", "1:1: (top level): ", "no text", ""},
        Bad{"NotAnObject", "[1]", "1:1: (top level): ", "a JSON object", ""},
        Bad{"Comment", "{\"fps\": 30 // sixty\n}",
            "1:12: (top level): ", "no comments", ""},
        Bad{"TextAfterTheObject", "{\"fps\": 30} x",
            "1:13: (top level): ", "after the end", ""},
        Bad{"UnquotedKey", "{fps: 30}",
            "1:2: (top level): ", "expected a double-quoted key, got 'f'", ""},
        Bad{"MissingColon", "{\"fps\" 30}", "1:8: fps: ", "expected ':'",
            "fps"},
        Bad{"MissingComma", "{\"fps\": 30 \"seed\": 1}",
            "1:12: (top level): ", "expected ',' or '}' after fps", ""},
        Bad{"Unterminated", "{\"fps\": 30",
            "1:11: (top level): ", "unterminated object", ""},
        Bad{"UnterminatedString", "{\"model\": \"pap",
            "1:15: model: ", "unterminated string", "model"},
        Bad{"LeadingZero", "{\"fps\": 030}", "1:10: fps: ", "leading zero",
            "fps"},
        Bad{"BareDot", "{\"fps\": 30.}", "1:12: fps: ", "digit after '.'",
            "fps"},
        Bad{"PlusSign", "{\"fps\": +30}", "1:9: fps: ", "expected a value",
            "fps"},
        Bad{"BadExponent", "{\"fps\": 3e}", "1:11: fps: ", "exponent", "fps"},
        Bad{"BadLiteral", "{\"blinks\": tru}",
            "1:12: blinks: ", "expected a value", "blinks"},
        Bad{"BadEscape", "{\"model\": \"a\\x\"}",
            "1:14: model: ", "invalid escape", "model"},
        Bad{"ShortUnicodeEscape", "{\"model\": \"\\u12\"}",
            "1:16: model: ", "four hex digits", "model"},
        Bad{"RawNewlineInString", "{\"model\": \"a\nb\"}",
            "1:13: model: ", "control character 10", "model"},
        // Past the strict check, protobuf's own refusals.
        Bad{"UnknownField", "{\"fsp\": 30}", "", "fsp", ""},
        Bad{"WrongType", "{\"fps\": \"fast\"}", "", "fps", ""}),
    [](const ::testing::TestParamInfo<Bad>& info) {
      return std::string(info.param.label);
    });

// Nesting deeper than kMaxJsonDepth is refused rather than recursed into;
// the long path is the payload.
TEST(StrictJsonTest, TheTooDeepPathIsItsPayload) {
  v1::GazeScript script;
  const std::string deep = "{\"targets\": " + std::string(70, '[');
  const absl::Status status = wire::StrictJsonToMessage(deep, &script);
  ASSERT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(InvalidField(status), StartsWith("targets[0][0][0]"));
}

// Valid scripts read exactly as protobuf alone reads them, in either
// spelling, with every JSON form (escapes, exponents, nulls, whitespace).
TEST(StrictJsonTest, ValidTextReadsAsProtobufReadsIt) {
  for (const char* json : {
           "{}",
           " \t\r\n{ } \n",
           "{\"targets\": [], \"fps\": 60}",
           "{\"targets\": [{\"onsetS\": 0, \"yawDeg\": 30.5},"
           " {\"onset_s\": 1.25e0, \"yaw_deg\": -2E1, \"pitchDeg\": 0.0}],"
           " \"start\": {\"headYawDeg\": -1, \"eye_pitch_deg\": 2},"
           " \"fps\": 59.94, \"mode\": \"SYNTHESIS_MODE_NATURAL\","
           " \"endTimeS\": null, \"blinks\": true, \"seed\": "
           "\"18446744073709551615\","
           " \"model\": \"a \\\"quoted\\\" \\u00e9 name\\n\", \"start_frame\": "
           "3}",
       }) {
    v1::GazeScript strict, loose;
    const absl::Status status = wire::StrictJsonToMessage(json, &strict);
    ASSERT_TRUE(status.ok()) << json << ": " << status;
    ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(json, &loose).ok());
    EXPECT_EQ(strict.SerializeAsString(), loose.SerializeAsString()) << json;
  }
  v1::GazeScript script;
  script.set_fps(1);
  ASSERT_TRUE(wire::StrictJsonToMessage("{\"seed\": 7}", &script).ok());
  EXPECT_EQ(script.fps(), 0.0);  // Cleared first.
  EXPECT_EQ(script.seed(), 7u);
}

// The check itself, on a message other than the script: the spellings are
// those of the message the text is read as.
TEST(StrictJsonTest, SpellingsAreThoseOfTheGivenMessage) {
  EXPECT_EQ(wire::CheckStrictJson("{\"angleDeg\": 1, \"angle_deg\": 2}",
                                  *v1::GazeRequest::descriptor())
                .code(),
            absl::StatusCode::kInvalidArgument);
  // Not both spellings of one GazeRequest field: two different keys.
  EXPECT_TRUE(wire::CheckStrictJson("{\"yawDeg\": 1, \"yaw_deg\": 2}",
                                    *v1::GazeRequest::descriptor())
                  .ok());
}

}  // namespace
}  // namespace headeye
