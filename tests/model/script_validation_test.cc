// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// The invalid-input matrix of gaze scripts (api-contract.md, "Errors
// added"): every field against NaN, +-inf, each bound and the next double
// past it, with the contract's field path as the payload and in the
// message; the ordering of onsets; the start pose against the oculomotor
// ellipse; the frame cap; the start frame against N.

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "headeye/model/request.h"
#include "headeye/model/script.h"
#include "headeye/model/tables.h"

namespace headeye {
namespace {

using ::testing::HasSubstr;

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

double Above(double x) { return std::nextafter(x, kInf); }
double Below(double x) { return std::nextafter(x, -kInf); }

// Five targets, valid in every field, with mixed yaw and pitch.
GazeScript ValidScript() {
  GazeScript s;
  s.targets = {{0.0, 20.0, 5.0, 0.0},
               {0.7, -30.0, 10.0, 1.0},
               {1.5, 40.0, -20.0, 0.0},
               {3.0, 0.0, 0.0, 2.0},
               {4.0, 10.0, 30.0, 0.0}};
  s.start = {5.0, -3.0, 10.0, 4.0};
  s.fps = 60.0;
  return s;
}

struct InvalidCase {
  const char* label;
  void (*mutate)(GazeScript*, double);
  double value;
  const char* path;   // The payload, exactly.
  const char* range;  // A substring the message must contain.
};

void SetOnset3(GazeScript* s, double v) { s->targets[3].onset_s = v; }
void SetYaw3(GazeScript* s, double v) { s->targets[3].yaw_deg = v; }
void SetPitch3(GazeScript* s, double v) { s->targets[3].pitch_deg = v; }
void SetDisplay3(GazeScript* s, double v) { s->targets[3].display_time_s = v; }
void SetOnset0(GazeScript* s, double v) { s->targets[0].onset_s = v; }
void SetHeadYaw(GazeScript* s, double v) { s->start.head_yaw_deg = v; }
void SetHeadPitch(GazeScript* s, double v) { s->start.head_pitch_deg = v; }
void SetEyeYaw(GazeScript* s, double v) {
  s->start.eye_yaw_deg = v;
  s->start.eye_pitch_deg = 0.0;
}
void SetEyePitch(GazeScript* s, double v) {
  s->start.eye_yaw_deg = 0.0;
  s->start.eye_pitch_deg = v;
}
void SetFps(GazeScript* s, double v) { s->fps = v; }
void SetEndTime(GazeScript* s, double v) { s->end_time_s = v; }

std::vector<InvalidCase> InvalidCases() {
  std::vector<InvalidCase> cases;
  auto add = [&](const char* label, void (*mutate)(GazeScript*, double),
                 std::vector<double> values, const char* path,
                 const char* range) {
    for (double v : values) cases.push_back({label, mutate, v, path, range});
  };
  // targets[3].onset_s: below 0 or not finite. (Out of order is its own
  // test below; -1 is also below targets[2].onset_s, but the range comes
  // first.)
  add("onset", SetOnset3, {kNan, kInf, -kInf, -1.0, Below(0.0)},
      "targets[3].onset_s", ">= 0");
  add("onset0", SetOnset0, {kNan, -kInf, Below(0.0)}, "targets[0].onset_s",
      ">= 0");
  add("yaw", SetYaw3, {kNan, kInf, -kInf, Above(90.0), Below(-90.0), 180.0},
      "targets[3].yaw_deg", "[-90, 90]");
  add("pitch", SetPitch3, {kNan, kInf, -kInf, Above(60.0), Below(-60.0), 90.0},
      "targets[3].pitch_deg", "[-60, 60]");
  add("display", SetDisplay3, {kNan, kInf, -kInf, Below(0.0), Above(60.0)},
      "targets[3].display_time_s", "[0, 60]");
  add("head_yaw", SetHeadYaw, {kNan, kInf, Above(90.0), Below(-90.0)},
      "start.head_yaw_deg", "[-90, 90]");
  add("head_pitch", SetHeadPitch, {kNan, -kInf, Above(60.0), Below(-60.0)},
      "start.head_pitch_deg", "[-60, 60]");
  add("eye_yaw", SetEyeYaw, {kNan, kInf, Above(50.0), Below(-50.0), 90.0},
      "start.eye_yaw_deg", "[-50, 50]");
  add("eye_pitch", SetEyePitch, {kNan, -kInf, Above(40.0), Below(-40.0)},
      "start.eye_pitch_deg", "[-40, 40]");
  add("fps", SetFps,
      {kNan, kInf, -kInf, 0.0, -0.0, Below(0.0), -30.0, Above(1000.0)}, "fps",
      "(0, 1000]");
  add("end_time", SetEndTime, {kNan, kInf, -kInf, Below(0.0), Above(3600.0)},
      "end_time_s", "(0, 3600]");
  return cases;
}

class InvalidScriptTest : public ::testing::TestWithParam<InvalidCase> {};

TEST_P(InvalidScriptTest, RejectedNamingThePathAndRange) {
  const InvalidCase& c = GetParam();
  GazeScript script = ValidScript();
  ASSERT_TRUE(ValidateGazeScript(script).ok());
  c.mutate(&script, c.value);

  const absl::Status status = ValidateGazeScript(script);
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument) << status;
  EXPECT_EQ(InvalidField(status), c.path) << status;
  EXPECT_THAT(std::string(status.message()), HasSubstr(c.path));
  EXPECT_THAT(std::string(status.message()), HasSubstr(c.range));
  const absl::StatusOr<ScriptPlan> plan = MakeScriptPlan(script);
  EXPECT_EQ(plan.status(), status);
}

INSTANTIATE_TEST_SUITE_P(Matrix, InvalidScriptTest,
                         ::testing::ValuesIn(InvalidCases()),
                         [](const ::testing::TestParamInfo<InvalidCase>& info) {
                           return std::string(info.param.label) + "_" +
                                  std::to_string(info.index);
                         });

// The bounds themselves are valid.
TEST(ScriptBoundsTest, InclusiveBoundsAccepted) {
  GazeScript s = ValidScript();
  s.targets[1].yaw_deg = 90.0;
  s.targets[2].yaw_deg = -90.0;
  s.targets[1].pitch_deg = 60.0;
  s.targets[2].pitch_deg = -60.0;
  s.targets[3].display_time_s = 60.0;
  s.targets[4].display_time_s = 0.0;
  s.start = {-90.0, 60.0, 50.0, 0.0};
  s.fps = 1000.0;
  s.end_time_s = 3599.999;  // N = 3,600,000 exactly at 1000 fps.
  EXPECT_TRUE(ValidateGazeScript(s).ok()) << ValidateGazeScript(s);
  s.start = {90.0, -60.0, 0.0, -40.0};
  s.fps = std::numeric_limits<double>::denorm_min();
  s.end_time_s = 3600.0;
  EXPECT_TRUE(ValidateGazeScript(s).ok()) << ValidateGazeScript(s);
  s.start = {0.0, 0.0, -50.0, 0.0};
  s.end_time_s = 0.0;
  EXPECT_TRUE(ValidateGazeScript(s).ok()) << ValidateGazeScript(s);
  s.start = {0.0, 0.0, 0.0, 40.0};
  s.targets[0].onset_s = std::numeric_limits<double>::denorm_min();
  EXPECT_TRUE(ValidateGazeScript(s).ok()) << ValidateGazeScript(s);
}

TEST(ScriptTargetsTest, CountOutOfRangeNamesTargets) {
  GazeScript s = ValidScript();
  s.targets.clear();
  absl::Status status = ValidateGazeScript(s);
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(InvalidField(status), "targets");
  EXPECT_THAT(std::string(status.message()), HasSubstr("1 to 10000"));

  s.fps = 1.0;  // Keep N small: 10001 s at 1 fps.
  for (size_t k = 0; k < 10001; ++k) {
    s.targets.push_back({static_cast<double>(k), 0.0, 0.0, 0.0});
  }
  status = ValidateGazeScript(s);
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(InvalidField(status), "targets");
  s.targets.pop_back();
  EXPECT_TRUE(ValidateGazeScript(s).ok()) << ValidateGazeScript(s);
}

TEST(ScriptOnsetOrderTest, FirstNonIncreasingOnsetNamed) {
  GazeScript s = ValidScript();
  s.targets[2].onset_s = s.targets[1].onset_s;  // Equal: not increasing.
  s.targets[4].onset_s = 0.5;                   // Also out of order, later.
  absl::Status status = ValidateGazeScript(s);
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(InvalidField(status), "targets[2].onset_s") << status;
  EXPECT_THAT(std::string(status.message()), HasSubstr("targets[1].onset_s"));

  s = ValidScript();
  s.targets[4].onset_s = Below(s.targets[3].onset_s);
  status = ValidateGazeScript(s);
  EXPECT_EQ(InvalidField(status), "targets[4].onset_s") << status;

  s.targets[4].onset_s = Above(s.targets[3].onset_s);
  EXPECT_TRUE(ValidateGazeScript(s).ok());
}

TEST(ScriptStartPoseTest, EyeOutsideTheEllipseNamesEyeYaw) {
  GazeScript s = ValidScript();
  // Each inside its own semi-axis, together outside: (45/50)^2 + (30/40)^2
  // = 0.81 + 0.5625 > 1.
  s.start.eye_yaw_deg = 45.0;
  s.start.eye_pitch_deg = 30.0;
  absl::Status status = ValidateGazeScript(s);
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(InvalidField(status), "start.eye_yaw_deg") << status;
  EXPECT_THAT(std::string(status.message()), HasSubstr("oculomotor range"));
  // Just inside: (40/50)^2 + (23/40)^2 = 0.64 + 0.330625 < 1.
  s.start.eye_yaw_deg = -40.0;
  s.start.eye_pitch_deg = 23.0;
  EXPECT_TRUE(ValidateGazeScript(s).ok());
}

TEST(ScriptStartPoseTest, RangeFollowsTheTables) {
  ModelTables tables = DefaultModelTables();
  tables.oculomotor_range_deg = 30.0;  // Vertical 24.
  GazeScript s = ValidScript();
  s.start.eye_yaw_deg = 31.0;
  s.start.eye_pitch_deg = 0.0;
  absl::Status status = ValidateGazeScript(s, tables);
  EXPECT_EQ(InvalidField(status), "start.eye_yaw_deg");
  EXPECT_THAT(std::string(status.message()), HasSubstr("[-30, 30]"));
  s.start.eye_yaw_deg = 0.0;
  s.start.eye_pitch_deg = 25.0;
  status = ValidateGazeScript(s, tables);
  EXPECT_EQ(InvalidField(status), "start.eye_pitch_deg");
  EXPECT_THAT(std::string(status.message()), HasSubstr("[-24, 24]"));
}

TEST(ScriptModeTest, UnknownModeNamed) {
  for (int bad : {0, 4, 77, -1}) {
    GazeScript s = ValidScript();
    s.mode = static_cast<SynthesisMode>(bad);
    const absl::Status status = ValidateGazeScript(s);
    EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
    EXPECT_EQ(InvalidField(status), "mode");
    EXPECT_EQ(std::string(status.message()),
              "mode must be GAZE_LOCKED, PAPER or NATURAL; got " +
                  std::to_string(bad));
  }
}

// The cap is an hour at the highest rate: frames 0 .. 3,600,000 at 1000 fps,
// N = kMaxScriptFrames = 3,600,001, accepted; one frame more is not.
TEST(ScriptFrameCapTest, AnHourAt1000FpsIsTheCap) {
  EXPECT_EQ(kMaxScriptFrames, 3600001u);
  GazeScript s = ValidScript();
  s.fps = 1000.0;
  s.end_time_s = 3600.0;  // N = 3,600,001.
  absl::StatusOr<ScriptPlan> plan = MakeScriptPlan(s);
  ASSERT_TRUE(plan.ok()) << plan.status();
  EXPECT_EQ(plan->frame_count, 3600001u);
  EXPECT_EQ(EvaluateScriptFrame(*plan, 3600000).time_s, 3600.0);

  s.end_time_s = 3599.999;  // N = 3,600,000.
  plan = MakeScriptPlan(s);
  ASSERT_TRUE(plan.ok()) << plan.status();
  EXPECT_EQ(plan->frame_count, 3600000u);
}

// end_time_s <= 3600 at fps <= 1000 is at most the cap, so an end that is
// set never exceeds it, at the bound or at any rate below it.
TEST(ScriptFrameCapTest, AnEndInRangeNeverExceedsTheCap) {
  GazeScript s = ValidScript();
  s.end_time_s = kMaxScriptEndTimeS;
  for (double fps : {1000.0, std::nextafter(1000.0, 0.0), 999.9995, 29.97}) {
    s.fps = fps;
    absl::StatusOr<ScriptPlan> plan = MakeScriptPlan(s);
    ASSERT_TRUE(plan.ok()) << fps << " " << plan.status();
    EXPECT_LE(plan->frame_count, kMaxScriptFrames) << fps;
  }
}

TEST(ScriptFrameCapTest, OverTheCapNamesFpsWhenTheTargetsImplyTheLength) {
  GazeScript s = ValidScript();
  s.fps = 1000.0;
  s.targets[4].onset_s = 3600.0;  // The implied end is beyond 3600 s.
  const absl::Status status = ValidateGazeScript(s);
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(InvalidField(status), "fps") << status;
  // A huge onset does not overflow anything: still a clean error.
  s.targets[4].onset_s = 1e300;
  EXPECT_EQ(InvalidField(ValidateGazeScript(s)), "fps");
  // With end_time_s set, the far target is simply never reached.
  s.end_time_s = 10.0;
  EXPECT_TRUE(ValidateGazeScript(s).ok()) << ValidateGazeScript(s);
}

// Both edges of the cap with the length the targets imply: the last shift
// ending at 3600 s exactly (onset 3540, shown 60 s) gives N = 3,600,001;
// a millisecond later, N = 3,600,002 is refused naming fps.
TEST(ScriptFrameCapTest, ImpliedLengthAtAndPastTheCap) {
  GazeScript s = ValidScript();
  s.fps = 1000.0;
  s.targets[4].onset_s = 3540.0;
  s.targets[4].display_time_s = 60.0;
  absl::StatusOr<ScriptPlan> plan = MakeScriptPlan(s);
  ASSERT_TRUE(plan.ok()) << plan.status();
  EXPECT_EQ(plan->end_time_s, 3600.0);
  EXPECT_EQ(plan->frame_count, kMaxScriptFrames);

  s.targets[4].onset_s = 3540.001;
  const absl::Status status = ValidateGazeScript(s);
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(InvalidField(status), "fps") << status;
  EXPECT_EQ(std::string(status.message()),
            "the script would have N = 3600002 frames (t_end = 3600.001 s, "
            "implied by the targets, at fps 1000); at most 3600001 are "
            "allowed: lower fps or set end_time_s");
}

// The first offence in the documented order is the one reported.
TEST(ScriptOrderTest, FirstOffenceReported) {
  GazeScript s = ValidScript();
  s.fps = kNan;
  s.end_time_s = -1.0;
  s.start.head_yaw_deg = 100.0;
  s.targets[4].pitch_deg = 70.0;
  s.targets[2].yaw_deg = kNan;
  EXPECT_EQ(InvalidField(ValidateGazeScript(s)), "targets[2].yaw_deg");
  s.targets[2].yaw_deg = 0.0;
  EXPECT_EQ(InvalidField(ValidateGazeScript(s)), "targets[4].pitch_deg");
  s.targets[4].pitch_deg = 0.0;
  EXPECT_EQ(InvalidField(ValidateGazeScript(s)), "start.head_yaw_deg");
  s.start.head_yaw_deg = 0.0;
  EXPECT_EQ(InvalidField(ValidateGazeScript(s)), "fps");
  s.fps = 30.0;
  EXPECT_EQ(InvalidField(ValidateGazeScript(s)), "end_time_s");
}

TEST(ScriptTablesTest, BrokenTablesRejected) {
  ModelTables tables = DefaultModelTables();
  tables.rows.clear();
  const absl::Status status = ValidateGazeScript(ValidScript(), tables);
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(status.message()), HasSubstr("rows"));
}

TEST(ScriptStartFrameTest, OutOfRangeNamesN) {
  const absl::StatusOr<ScriptPlan> plan = MakeScriptPlan(ValidScript());
  ASSERT_TRUE(plan.ok());
  const uint32_t n = plan->frame_count;
  ASSERT_GT(n, 1u);
  EXPECT_TRUE(CheckScriptStartFrame(*plan, 0).ok());
  EXPECT_TRUE(CheckScriptStartFrame(*plan, n - 1).ok());
  for (uint32_t bad : {n, n + 1, std::numeric_limits<uint32_t>::max()}) {
    const absl::Status status = CheckScriptStartFrame(*plan, bad);
    EXPECT_EQ(status.code(), absl::StatusCode::kOutOfRange);
    EXPECT_THAT(std::string(status.message()),
                HasSubstr("N = " + std::to_string(n)));
    EXPECT_EQ(InvalidField(status), "start_frame");
  }
}

TEST(ScriptFramesPerChunkTest, ZeroToMaxValid) {
  for (uint32_t ok : {0u, 1u, 64u, 4096u}) {
    EXPECT_TRUE(ValidateFramesPerChunk(ok).ok()) << ok;
  }
  for (uint32_t bad : {4097u, 100000u, std::numeric_limits<uint32_t>::max()}) {
    const absl::Status status = ValidateFramesPerChunk(bad);
    EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
    EXPECT_EQ(InvalidField(status), "frames_per_chunk");
    EXPECT_THAT(std::string(status.message()), HasSubstr("1 .. 4096"));
  }
}

TEST(ScriptFieldPathTest, Spelling) {
  EXPECT_EQ(TargetFieldPath(0, kOnsetField), "targets[0].onset_s");
  EXPECT_EQ(TargetFieldPath(9999, kPitchField), "targets[9999].pitch_deg");
}

}  // namespace
}  // namespace headeye
