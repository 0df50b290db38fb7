// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// The invalid-input matrix (first of all tests): every request
// field against NaN, +-inf, each bound and the next double past it; the
// start frame against N; and model tables broken in each way
// ValidateModelTables promises to catch.

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "headeye/model/frame.h"
#include "headeye/model/plan.h"
#include "headeye/model/request.h"
#include "headeye/model/tables.h"

namespace headeye {
namespace {

using ::testing::HasSubstr;

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kDenormMin = std::numeric_limits<double>::denorm_min();

enum class Field { kAngle, kDisplayTime, kFps };

struct FieldInfo {
  const char* name;   // As the contract spells it (and the payload).
  const char* range;  // As the message must state it.
};

FieldInfo InfoOf(Field field) {
  switch (field) {
    case Field::kAngle:
      return {kAngleField, "[-90, 90]"};
    case Field::kDisplayTime:
      return {kDisplayTimeField, "(0, 60]"};
    case Field::kFps:
      return {kFpsField, "(0, 1000]"};
  }
  return {"?", "?"};
}

// The paper's figure 9 request, valid in every field.
GazeRequest ValidRequest() {
  GazeRequest r;
  r.angle_deg = 55.0;
  r.display_time_s = 2.0;
  r.fps = 30.0;
  return r;
}

GazeRequest With(Field field, double value) {
  GazeRequest r = ValidRequest();
  switch (field) {
    case Field::kAngle:
      r.angle_deg = value;
      break;
    case Field::kDisplayTime:
      r.display_time_s = value;
      break;
    case Field::kFps:
      r.fps = value;
      break;
  }
  return r;
}

struct InvalidCase {
  Field field;
  double value;
  const char* label;
};

std::vector<InvalidCase> InvalidCases() {
  return {
      {Field::kAngle, kNan, "angle_nan"},
      {Field::kAngle, kInf, "angle_pos_inf"},
      {Field::kAngle, -kInf, "angle_neg_inf"},
      {Field::kAngle, std::nextafter(90.0, kInf), "angle_just_above_90"},
      {Field::kAngle, std::nextafter(-90.0, -kInf), "angle_just_below_m90"},
      {Field::kAngle, 180.0, "angle_180"},
      {Field::kDisplayTime, kNan, "display_time_nan"},
      {Field::kDisplayTime, kInf, "display_time_pos_inf"},
      {Field::kDisplayTime, -kInf, "display_time_neg_inf"},
      {Field::kDisplayTime, 0.0, "display_time_zero"},
      {Field::kDisplayTime, -0.0, "display_time_neg_zero"},
      {Field::kDisplayTime, std::nextafter(0.0, -1.0), "display_time_below_0"},
      {Field::kDisplayTime, -1.0, "display_time_m1"},
      {Field::kDisplayTime, std::nextafter(60.0, kInf),
       "display_time_just_above_60"},
      {Field::kFps, kNan, "fps_nan"},
      {Field::kFps, kInf, "fps_pos_inf"},
      {Field::kFps, -kInf, "fps_neg_inf"},
      {Field::kFps, 0.0, "fps_zero"},
      {Field::kFps, -0.0, "fps_neg_zero"},
      {Field::kFps, std::nextafter(0.0, -1.0), "fps_below_0"},
      {Field::kFps, -30.0, "fps_m30"},
      {Field::kFps, std::nextafter(1000.0, kInf), "fps_just_above_1000"},
  };
}

class InvalidRequestTest : public ::testing::TestWithParam<InvalidCase> {};

TEST_P(InvalidRequestTest, RejectedNamingFieldAndRange) {
  const InvalidCase& c = GetParam();
  const FieldInfo info = InfoOf(c.field);
  const GazeRequest request = With(c.field, c.value);

  const absl::Status status = ValidateGazeRequest(request);
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument) << status;
  EXPECT_THAT(std::string(status.message()), HasSubstr(info.name));
  EXPECT_THAT(std::string(status.message()), HasSubstr(info.range));
  EXPECT_EQ(InvalidField(status), info.name);

  // MakeGazePlan refuses the same way and computes nothing.
  const absl::StatusOr<GazePlan> plan = MakeGazePlan(request);
  ASSERT_FALSE(plan.ok());
  EXPECT_EQ(plan.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(InvalidField(plan.status()), info.name);
  EXPECT_THAT(std::string(plan.status().message()), HasSubstr(info.range));
}

INSTANTIATE_TEST_SUITE_P(Matrix, InvalidRequestTest,
                         ::testing::ValuesIn(InvalidCases()),
                         [](const ::testing::TestParamInfo<InvalidCase>& info) {
                           return std::string(info.param.label);
                         });

TEST(InvalidRequestTest, MessageShowsTheValueReceived) {
  EXPECT_THAT(
      std::string(ValidateGazeRequest(With(Field::kAngle, kNan)).message()),
      HasSubstr("got nan"));
  EXPECT_THAT(
      std::string(ValidateGazeRequest(With(Field::kFps, -kInf)).message()),
      HasSubstr("got -inf"));
  EXPECT_THAT(
      std::string(
          ValidateGazeRequest(With(Field::kDisplayTime, 61.5)).message()),
      HasSubstr("got 61.5"));
}

TEST(InvalidRequestTest, UnknownModeIsRejected) {
  // 0 is the wire's UNSPECIFIED, which a front end maps to kGazeLocked
  // before it builds a request; 4 is the first value past kNatural; -1 and 7
  // further out.
  for (int bad : {0, 4, 7, -1}) {
    GazeRequest r = ValidRequest();
    r.mode = static_cast<SynthesisMode>(bad);
    const absl::Status status = ValidateGazeRequest(r);
    EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument) << bad;
    EXPECT_EQ(InvalidField(status), kModeField) << bad;
    EXPECT_EQ(std::string(status.message()),
              "mode must be GAZE_LOCKED, PAPER or NATURAL; got " +
                  std::to_string(bad));
    EXPECT_FALSE(MakeGazePlan(r).ok()) << bad;
    EXPECT_EQ(SynthesisModeName(r.mode), "UNKNOWN") << bad;
  }
}

TEST(InvalidRequestTest, ModesHaveTheWireNumbers) {
  EXPECT_EQ(static_cast<int>(SynthesisMode::kGazeLocked), 1);
  EXPECT_EQ(static_cast<int>(SynthesisMode::kPaper), 2);
  EXPECT_EQ(static_cast<int>(SynthesisMode::kNatural), 3);
  // Every mode is served (each switch on the mode knows it).
  for (SynthesisMode mode : {SynthesisMode::kGazeLocked, SynthesisMode::kPaper,
                             SynthesisMode::kNatural}) {
    GazeRequest r = ValidRequest();
    r.mode = mode;
    EXPECT_TRUE(ValidateSynthesisMode(mode).ok());
    const absl::StatusOr<GazePlan> plan = MakeGazePlan(r);
    ASSERT_TRUE(plan.ok()) << plan.status();
    EXPECT_EQ(plan->request.mode, mode);
    EXPECT_NE(SynthesisModeName(mode), "UNKNOWN");
  }
}

// Every other field's checks come first and hold in every mode: a bad
// angle with mode NATURAL names the angle.
TEST(InvalidRequestTest, FieldChecksHoldInNatural) {
  for (Field field : {Field::kAngle, Field::kDisplayTime, Field::kFps}) {
    GazeRequest r = With(field, kNan);
    r.mode = SynthesisMode::kNatural;
    const absl::Status status = ValidateGazeRequest(r);
    EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
    EXPECT_NE(InvalidField(status), kModeField);
    EXPECT_NE(InvalidField(status), "");
  }
}

TEST(InvalidRequestTest, OkStatusHasNoFieldPayload) {
  EXPECT_EQ(InvalidField(absl::OkStatus()), "");
  EXPECT_EQ(InvalidField(absl::InternalError("x")), "");
}

struct ValidCase {
  Field field;
  double value;
  const char* label;
};

class ValidBoundTest : public ::testing::TestWithParam<ValidCase> {};

TEST_P(ValidBoundTest, AcceptedAndPlanned) {
  const ValidCase& c = GetParam();
  for (SynthesisMode mode : {SynthesisMode::kGazeLocked, SynthesisMode::kPaper,
                             SynthesisMode::kNatural}) {
    GazeRequest request = With(c.field, c.value);
    request.mode = mode;
    EXPECT_TRUE(ValidateGazeRequest(request).ok());
    const absl::StatusOr<GazePlan> plan = MakeGazePlan(request);
    ASSERT_TRUE(plan.ok()) << plan.status();
    ASSERT_GE(plan->frame_count, 1u);
    // The first and the last frame are finite at every valid bound.
    for (uint32_t i : {0u, plan->frame_count - 1}) {
      const Frame f = EvaluateFrame(*plan, i);
      EXPECT_TRUE(std::isfinite(f.head_yaw_deg) &&
                  std::isfinite(f.eye_yaw_deg) &&
                  std::isfinite(f.gaze_yaw_deg) && std::isfinite(f.time_s))
          << "frame " << i;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    Bounds, ValidBoundTest,
    ::testing::Values(ValidCase{Field::kAngle, 90.0, "angle_90"},
                      ValidCase{Field::kAngle, -90.0, "angle_m90"},
                      ValidCase{Field::kAngle, 0.0, "angle_0"},
                      ValidCase{Field::kAngle, -0.0, "angle_neg_zero"},
                      ValidCase{Field::kDisplayTime, 60.0, "display_time_60"},
                      ValidCase{Field::kDisplayTime, kDenormMin,
                                "display_time_denorm_min"},
                      ValidCase{Field::kDisplayTime, 1e-9, "display_time_1e_9"},
                      ValidCase{Field::kFps, 1000.0, "fps_1000"},
                      ValidCase{Field::kFps, kDenormMin, "fps_denorm_min"},
                      ValidCase{Field::kFps, 0.5, "fps_half"}),
    [](const ::testing::TestParamInfo<ValidCase>& info) {
      return std::string(info.param.label);
    });

TEST(ValidBoundTest, LongestClipAtTheBounds) {
  // 60 s at 1000 fps: t_end = 60, N = ceil(60000 - 1e-9) + 1 = 60001.
  GazeRequest r = ValidRequest();
  r.display_time_s = 60.0;
  r.fps = 1000.0;
  const absl::StatusOr<GazePlan> plan = MakeGazePlan(r);
  ASSERT_TRUE(plan.ok());
  EXPECT_EQ(plan->frame_count, 60001u);
  EXPECT_EQ(EvaluateFrame(*plan, 60000).time_s, 60.0);
}

TEST(CheckStartFrameTest, LastFrameOkFrameCountOutOfRange) {
  // Figure 9 at 30 fps: t_end = 2.0 s, N = ceil(60 - 1e-9) + 1 = 61.
  const absl::StatusOr<GazePlan> plan = MakeGazePlan(ValidRequest());
  ASSERT_TRUE(plan.ok());
  ASSERT_EQ(plan->frame_count, 61u);
  EXPECT_TRUE(CheckStartFrame(*plan, 0).ok());
  EXPECT_TRUE(CheckStartFrame(*plan, 60).ok());
  for (uint32_t bad : {61u, 62u, 1000u, 0xFFFFFFFFu}) {
    const absl::Status status = CheckStartFrame(*plan, bad);
    EXPECT_EQ(status.code(), absl::StatusCode::kOutOfRange) << bad;
    EXPECT_THAT(std::string(status.message()), HasSubstr("N = 61"));
    EXPECT_THAT(std::string(status.message()), HasSubstr("start_frame"));
    EXPECT_EQ(InvalidField(status), kStartFrameField);
  }
}

// --- ValidateModelTables --------------------------------------------------

void ExpectTablesRejected(const ModelTables& tables, const std::string& what) {
  const absl::Status status = ValidateModelTables(tables);
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument) << what;
  EXPECT_THAT(std::string(status.message()), HasSubstr(what));
  // A plan is never computed from broken tables.
  const absl::StatusOr<GazePlan> plan = MakeGazePlan(ValidRequest(), tables);
  EXPECT_EQ(plan.status().code(), absl::StatusCode::kInvalidArgument) << what;
}

TEST(ValidateModelTablesTest, DefaultTablesAreValid) {
  EXPECT_TRUE(ValidateModelTables(DefaultModelTables()).ok());
}

TEST(ValidateModelTablesTest, EmptyRows) {
  ModelTables t = DefaultModelTables();
  t.rows.clear();
  ExpectTablesRejected(t, "rows must not be empty");
}

TEST(ValidateModelTablesTest, UnsortedOrDuplicateRows) {
  ModelTables swapped = DefaultModelTables();
  std::swap(swapped.rows[1], swapped.rows[2]);
  ExpectTablesRejected(swapped, "rows[2].display_time_s");

  ModelTables duplicate = DefaultModelTables();
  duplicate.rows[3].display_time_s = duplicate.rows[2].display_time_s;
  ExpectTablesRejected(duplicate, "rows[3].display_time_s");
}

TEST(ValidateModelTablesTest, RowDisplayTimeNotPositiveOrNotFinite) {
  for (double bad : {0.0, -0.5, kNan, kInf, -kInf}) {
    ModelTables t = DefaultModelTables();
    t.rows[0].display_time_s = bad;
    ExpectTablesRejected(t, "rows[0].display_time_s");
  }
}

TEST(ValidateModelTablesTest, NonFiniteFit) {
  for (double bad : {kNan, kInf, -kInf}) {
    ModelTables slope = DefaultModelTables();
    slope.rows[2].fits.eye_vor_angle.slope = bad;
    ExpectTablesRejected(slope, "rows[2].eye_vor_angle");

    ModelTables intercept = DefaultModelTables();
    intercept.rows[0].fits.head_movement_duration.intercept = bad;
    ExpectTablesRejected(intercept, "rows[0].head_movement_duration");
  }
}

TEST(ValidateModelTablesTest, ShapeBNotPositiveOrNotFinite) {
  for (double bad : {0.0, -0.07, kNan, kInf}) {
    ModelTables sac = DefaultModelTables();
    sac.eye_saccade_shape.b = bad;
    ExpectTablesRejected(sac, "eye_saccade_shape");
    ModelTables vor = DefaultModelTables();
    vor.eye_vor_shape.b = bad;
    ExpectTablesRejected(vor, "eye_vor_shape");
    ModelTables head = DefaultModelTables();
    head.head_movement_shape.b = bad;
    ExpectTablesRejected(head, "head_movement_shape");
  }
}

TEST(ValidateModelTablesTest, ShapeANotFinite) {
  for (double bad : {kNan, kInf, -kInf}) {
    ModelTables t = DefaultModelTables();
    t.head_movement_shape.a = bad;
    ExpectTablesRejected(t, "head_movement_shape");
  }
}

TEST(ValidateModelTablesTest, TableFpsNotPositiveOrNotFinite) {
  for (double bad : {0.0, -30.0, kNan, kInf}) {
    ModelTables t = DefaultModelTables();
    t.table_fps = bad;
    ExpectTablesRejected(t, "table_fps");
  }
}

TEST(ValidateModelTablesTest, OculomotorRangeNotPositiveOrNotFinite) {
  for (double bad : {0.0, -50.0, kNan, kInf}) {
    ModelTables t = DefaultModelTables();
    t.oculomotor_range_deg = bad;
    ExpectTablesRejected(t, "oculomotor_range_deg");
  }
}

TEST(ValidateModelTablesTest, SingleRowIsValidAndUsedForEveryT) {
  ModelTables t = DefaultModelTables();
  t.rows.erase(t.rows.begin() + 1, t.rows.end());  // Only the 0.5 s row.
  ASSERT_TRUE(ValidateModelTables(t).ok());
  GazeRequest r = ValidRequest();
  r.display_time_s = 1.7;
  const absl::StatusOr<GazePlan> plan = MakeGazePlan(r, t);
  ASSERT_TRUE(plan.ok()) << plan.status();
  EXPECT_EQ(plan->model_display_time_s, 0.5);
  // theta^E_2 of the 0.5 s row at A = 55: 0.03 * 55 + 47.32 = 48.97.
  EXPECT_NEAR(plan->parameters.eye_saccade_angle, 48.97, 1e-12);
}

}  // namespace
}  // namespace headeye
