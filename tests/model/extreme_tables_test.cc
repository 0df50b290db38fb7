// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// Regression tests from fuzz/tables_fuzzer: tables that ValidateModelTables
// accepts (every number finite, table_fps > 0) but whose durations make a
// clip longer than a uint32 frame count. MakeGazePlan used to cast the
// frame count regardless (undefined behaviour: "inf is outside the range of
// representable values of type 'unsigned int'"); it now refuses. Gaze
// scripts plan each shift through MakeGazePlan and took its result as
// always OK, so such tables (or angles that overflow the pose) aborted the
// process (absl's StatusOr check) in MakeScriptPlan; they are now refused
// with INVALID_ARGUMENT naming the target.

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "headeye/model/plan.h"
#include "headeye/model/request.h"
#include "headeye/model/script.h"
#include "headeye/model/tables.h"

namespace headeye {
namespace {

using ::testing::HasSubstr;

TEST(ExtremeTablesTest, TinyTableFpsGivesAnErrorNotAHugeFrameCount) {
  ModelTables tables = DefaultModelTables();
  tables.table_fps = 1e-300;  // Durations of frames / 1e-300 s: infinite.
  ASSERT_TRUE(ValidateModelTables(tables).ok());
  GazeRequest request;
  request.angle_deg = 55;
  request.display_time_s = 2;
  request.fps = 60;
  const absl::StatusOr<GazePlan> plan = MakeGazePlan(request, tables);
  ASSERT_FALSE(plan.ok());
  EXPECT_EQ(plan.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(plan.status().message()),
              HasSubstr("more than 4294967295 frames"));
}

TEST(ExtremeTablesTest, FrameCountJustInsideUint32IsServed) {
  // table_fps = 1e-3: durations of ~10 frames become ~1e4 s, N ~ 6e5 at
  // 60 fps: large but representable, so planned.
  ModelTables tables = DefaultModelTables();
  tables.table_fps = 1e-3;
  GazeRequest request;
  request.angle_deg = 55;
  request.display_time_s = 2;
  request.fps = 60;
  const absl::StatusOr<GazePlan> plan = MakeGazePlan(request, tables);
  ASSERT_TRUE(plan.ok()) << plan.status();
  EXPECT_GT(plan->frame_count, 100000u);
}

constexpr SynthesisMode kModes[] = {
    SynthesisMode::kGazeLocked, SynthesisMode::kPaper, SynthesisMode::kNatural};

GazeScript OneTargetScript(SynthesisMode mode) {
  GazeScript script;
  GazeTarget target;
  target.yaw_deg = 55;
  target.display_time_s = 2;
  script.targets = {target};
  script.fps = 60;
  script.mode = mode;
  return script;
}

TEST(ExtremeTablesTest, ScriptOnTablesTooLongToCountIsRefusedNotAnAbort) {
  ModelTables tables = DefaultModelTables();
  tables.table_fps = 1e-300;
  ASSERT_TRUE(ValidateModelTables(tables).ok());
  for (SynthesisMode mode : kModes) {
    SCOPED_TRACE(SynthesisModeName(mode));
    for (double end_time_s : {0.0, 1.0}) {
      GazeScript script = OneTargetScript(mode);
      script.end_time_s = end_time_s;  // A short clip changes nothing.
      const absl::StatusOr<ScriptPlan> plan = MakeScriptPlan(script, tables);
      ASSERT_FALSE(plan.ok());
      EXPECT_EQ(plan.status().code(), absl::StatusCode::kInvalidArgument);
      EXPECT_THAT(std::string(plan.status().message()),
                  HasSubstr("targets[0]: the model's tables cannot plan this "
                            "shift: model tables: the clip would be"));
      // The fault is the model's: no request field to point at.
      EXPECT_EQ(InvalidField(plan.status()), "");
      EXPECT_EQ(ValidateGazeScript(script, tables), plan.status());
    }
  }
}

TEST(ExtremeTablesTest, ScriptWhosePoseOverflowsIsRefusedAtTheNextTarget) {
  // The fuzzer's input: one row whose eye saccade angle slope is 1.4e308,
  // so PAPER's first shift turns the eye to infinity and the second shift
  // starts from a pose that is not finite (its amplitude NaN).
  ModelTables tables;
  DisplayTimeRow row;
  row.display_time_s = 22.36146163659663;
  row.fits.eye_latency = {5.217167739884994, 61};
  row.fits.eye_saccade_duration = {26.523303422611335, -76.909856126203522};
  row.fits.eye_vor_duration = {-8.2609836086117037e+307, 74};
  row.fits.eye_saccade_angle = {1.376606865243718e+308, 9};
  row.fits.eye_vor_angle = {9, 9};
  row.fits.head_latency = {9, 9};
  row.fits.head_movement_duration = {9, 9};
  row.fits.head_movement_angle = {9, 9};
  tables.rows = {row};
  tables.eye_saccade_shape = tables.eye_vor_shape =
      tables.head_movement_shape = {9, 9};
  tables.table_fps = 9;
  tables.oculomotor_range_deg = 9;
  ASSERT_TRUE(ValidateModelTables(tables).ok());
  GazeScript script;
  script.targets = {{0, 41.702026681983625, -42.359828122553182, 60},
                    {3, 90, 60, 60}};
  script.start = {90, 59.999999999986358, 6.3, 5.04};
  script.fps = 999.99999999999739;
  script.mode = SynthesisMode::kPaper;
  const absl::StatusOr<ScriptPlan> plan = MakeScriptPlan(script, tables);
  ASSERT_FALSE(plan.ok());
  EXPECT_EQ(plan.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(plan.status().message()),
              HasSubstr("targets[1]: the model's tables cannot plan this "
                        "shift: "));
  EXPECT_EQ(InvalidField(plan.status()), "");
}

TEST(ExtremeTablesTest, ScriptOnLongButCountableTablesStillPlans) {
  // table_fps = 1e-3: durations of ~10 frames become ~1e4 s, as for the
  // single shift above, and every mode plans; with end_time_s set the clip
  // is cut there.
  ModelTables tables = DefaultModelTables();
  tables.table_fps = 1e-3;
  for (SynthesisMode mode : kModes) {
    SCOPED_TRACE(SynthesisModeName(mode));
    GazeScript script = OneTargetScript(mode);
    absl::StatusOr<ScriptPlan> plan = MakeScriptPlan(script, tables);
    ASSERT_TRUE(plan.ok()) << plan.status();
    EXPECT_GT(plan->frame_count, 100000u);
    script.end_time_s = 10;
    plan = MakeScriptPlan(script, tables);
    ASSERT_TRUE(plan.ok()) << plan.status();
    EXPECT_EQ(plan->frame_count, 601u);
  }
}

}  // namespace
}  // namespace headeye
