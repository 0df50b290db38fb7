// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// The invalid-input matrix of targets in space (api-contract.md, third
// round's errors): a position beside an angle, a path beside either, a
// point too near the eyes or outside the ranges, paths outside NATURAL,
// path keys out of order, of mixed kinds or too many, and the rig. Each
// case names its field path as the payload and in the message.

#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "headeye/model/request.h"
#include "headeye/model/script.h"

namespace headeye {
namespace {

using ::testing::HasSubstr;

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// Two targets, the second a point, and a third a path: valid in NATURAL.
GazeScript ValidSpaceScript() {
  GazeScript s;
  s.fps = 60.0;
  s.mode = SynthesisMode::kNatural;
  s.targets.push_back({.onset_s = 0.0, .yaw_deg = 20.0});
  s.targets.push_back({.onset_s = 1.0, .position = Vec3{0.3, 0.2, 2.0}});
  GazeTarget moving;
  moving.onset_s = 2.0;
  moving.path = {{.time_s = 0.0, .position = Vec3{-1.0, 0.1, 2.0}},
                 {.time_s = 1.0, .position = Vec3{1.0, 0.1, 2.0}}};
  s.targets.push_back(moving);
  return s;
}

struct SpaceCase {
  const char* label;
  void (*mutate)(GazeScript*);
  const char* path;     // The payload, exactly.
  const char* message;  // A substring the message must contain.
};

std::vector<SpaceCase> Cases() {
  return {
      {"position_and_yaw", [](GazeScript* s) { s->targets[1].yaw_deg = 5.0; },
       "targets[1].position", "must be 0 with a position"},
      {"position_and_pitch",
       [](GazeScript* s) { s->targets[1].pitch_deg = -5.0; },
       "targets[1].position", "targets[1].position and an angle"},
      {"path_and_angle", [](GazeScript* s) { s->targets[2].yaw_deg = 1.0; },
       "targets[2].path", "must be unset with a path"},
      {"path_and_position",
       [](GazeScript* s) {
         s->targets[2].position = Vec3{0, 0, 1};
       },
       "targets[2].path", "got a position too"},
      {"point_too_near",
       [](GazeScript* s) {
         s->targets[1].position = Vec3{0.0, 0.1, 0.2};
       },
       "targets[1].position", "at least 0.15 metres from the eye midpoint"},
      {"point_just_too_near",
       [](GazeScript* s) {
         s->targets[1].position = Vec3{0.0, 0.1, 0.09 + 0.1499};
       },
       "targets[1].position", "at least 0.15 metres"},
      {"point_behind",
       [](GazeScript* s) {
         s->targets[1].position = Vec3{0.0, 0.1, -1.0};
       },
       "targets[1].position", "within yaw [-90, 90] and pitch [-60, 60]"},
      {"point_too_high",
       [](GazeScript* s) {
         s->targets[1].position = Vec3{0.0, 3.0, 1.0};
       },
       "targets[1].position", "pitch"},
      {"point_nan",
       [](GazeScript* s) {
         s->targets[1].position = Vec3{kNan, 0.0, 1.0};
       },
       "targets[1].position", "targets[1].position.x_m must be a finite"},
      {"point_inf",
       [](GazeScript* s) {
         s->targets[1].position = Vec3{0.0, 0.0, kInf};
       },
       "targets[1].position", "targets[1].position.z_m must be a finite"},
      {"point_huge",
       [](GazeScript* s) {
         s->targets[1].position = Vec3{0.0, 2e6, 1.0};
       },
       "targets[1].position", "[-1e+06, 1e+06] metres"},
      {"path_in_gaze_locked",
       [](GazeScript* s) { s->mode = SynthesisMode::kGazeLocked; },
       "targets[2].path", "needs mode NATURAL; got GAZE_LOCKED"},
      {"path_in_paper", [](GazeScript* s) { s->mode = SynthesisMode::kPaper; },
       "targets[2].path", "needs mode NATURAL; got PAPER"},
      {"path_not_from_0",
       [](GazeScript* s) { s->targets[2].path[0].time_s = 0.1; },
       "targets[2].path[0].time_s", "must be 0"},
      {"path_not_increasing",
       [](GazeScript* s) { s->targets[2].path[1].time_s = 0.0; },
       "targets[2].path[1].time_s", "strictly increasing"},
      {"path_time_nan",
       [](GazeScript* s) { s->targets[2].path[1].time_s = kNan; },
       "targets[2].path[1].time_s", "[0, 3600] seconds"},
      {"path_time_past_hour",
       [](GazeScript* s) {
         s->targets[2].path[1].time_s = std::nextafter(3600.0, kInf);
       },
       "targets[2].path[1].time_s", "[0, 3600] seconds"},
      {"path_mixed",
       [](GazeScript* s) { s->targets[2].path[1].position.reset(); },
       "targets[2].path", "one kind"},
      {"path_key_point_and_angle",
       [](GazeScript* s) { s->targets[2].path[1].yaw_deg = 3.0; },
       "targets[2].path[1].position", "exclusive"},
      {"path_key_too_near",
       [](GazeScript* s) {
         s->targets[2].path[1].position = Vec3{0.0, 0.1, 0.1};
       },
       "targets[2].path[1].position", "at least 0.15 metres"},
      {"path_angle_key_out_of_range",
       [](GazeScript* s) {
         s->targets[2].path = {{.time_s = 0.0, .yaw_deg = 10.0},
                               {.time_s = 1.0, .pitch_deg = 61.0}};
       },
       "targets[2].path[1].pitch_deg", "[-60, 60] degrees"},
      {"path_too_many_keys",
       [](GazeScript* s) {
         std::vector<TargetKey>& path = s->targets[2].path;
         path.clear();
         for (int j = 0; j <= 10000; ++j) {
           path.push_back({.time_s = j * 0.01, .yaw_deg = 0.0});
         }
       },
       "targets[2].path", "must hold 0 to 10000 keys; got 10001"},
      {"script_too_many_keys",
       [](GazeScript* s) {
         s->targets.resize(2);
         for (int k = 0; k < 11; ++k) {
           GazeTarget t;
           t.onset_s = 2.0 + k;
           for (int j = 0; j < 10000; ++j) {
             t.path.push_back({.time_s = j * 0.01, .yaw_deg = 1.0});
           }
           s->targets.push_back(t);
         }
       },
       "targets[12].path", "at most 100000 keys in all"},
      {"interocular_small", [](GazeScript* s) { s->rig.interocular_m = 0.039; },
       "rig.interocular_m", "0 (0.063) or a finite number in [0.04, 0.08]"},
      {"interocular_large",
       [](GazeScript* s) { s->rig.interocular_m = std::nextafter(0.08, kInf); },
       "rig.interocular_m", "[0.04, 0.08] metres"},
      {"interocular_negative",
       [](GazeScript* s) { s->rig.interocular_m = -0.063; },
       "rig.interocular_m", "got -0.063"},
      {"interocular_nan", [](GazeScript* s) { s->rig.interocular_m = kNan; },
       "rig.interocular_m", "[0.04, 0.08]"},
      {"midpoint_x_nan",
       [](GazeScript* s) {
         s->rig.eye_midpoint = Vec3{kNan, 0.1, 0.09};
       },
       "rig.eye_midpoint.x_m", "[-0.5, 0.5] metres"},
      {"midpoint_y_far",
       [](GazeScript* s) {
         s->rig.eye_midpoint = Vec3{0.0, 0.6, 0.09};
       },
       "rig.eye_midpoint.y_m", "[-0.5, 0.5] metres; got 0.6"},
      {"midpoint_z_inf",
       [](GazeScript* s) {
         s->rig.eye_midpoint = Vec3{0.0, 0.1, -kInf};
       },
       "rig.eye_midpoint.z_m", "[-0.5, 0.5]"},
      // The rig moves the eyes, and with them what is too near.
      {"point_near_moved_midpoint",
       [](GazeScript* s) {
         s->rig.eye_midpoint = Vec3{0.0, 0.1, 0.4};
         s->targets[1].position = Vec3{0.0, 0.1, 0.5};
       },
       "targets[1].position", "eye midpoint at rest (0, 0.1, 0.4)"},
  };
}

class SpaceValidationTest : public ::testing::TestWithParam<SpaceCase> {};

TEST_P(SpaceValidationTest, NamesTheFieldAndTheRange) {
  GazeScript s = ValidSpaceScript();
  ASSERT_TRUE(ValidateGazeScript(s).ok());
  GetParam().mutate(&s);
  const absl::Status status = ValidateGazeScript(s);
  ASSERT_EQ(status.code(), absl::StatusCode::kInvalidArgument) << status;
  EXPECT_THAT(std::string(status.message()), HasSubstr(GetParam().message));
  EXPECT_THAT(std::string(status.message()), HasSubstr(GetParam().path));
  const auto payload = status.GetPayload(kFieldPayloadUrl);
  ASSERT_TRUE(payload.has_value());
  EXPECT_EQ(std::string(*payload), GetParam().path);
}

INSTANTIATE_TEST_SUITE_P(Matrix, SpaceValidationTest,
                         ::testing::ValuesIn(Cases()),
                         [](const ::testing::TestParamInfo<SpaceCase>& info) {
                           return std::string(info.param.label);
                         });

// The bounds themselves are allowed.
TEST(SpaceValidationTest, BoundsAreAllowed) {
  GazeScript s = ValidSpaceScript();
  for (double io : {0.0, 0.04, 0.063, 0.08}) {
    s.rig.interocular_m = io;
    EXPECT_TRUE(ValidateGazeScript(s).ok()) << io;
  }
  s.rig.eye_midpoint = Vec3{0.5, -0.5, 0.5};
  s.targets[1].position = Vec3{0.5, -0.5, 0.5 + 0.15};
  s.targets[2].path = {{.time_s = 0.0, .position = Vec3{0.5, -0.5, 2.0}},
                       {.time_s = 3600.0, .position = Vec3{0.6, -0.4, 2.0}}};
  EXPECT_TRUE(ValidateGazeScript(s).ok()) << ValidateGazeScript(s);
  // A point straight to the side, at yaw 90 exactly, is in range.
  s.rig = {};
  s.targets[1].position = Vec3{2.0, 0.1, 0.09};
  EXPECT_TRUE(ValidateGazeScript(s).ok()) << ValidateGazeScript(s);
  // A path of one key is a point (or angle) held.
  s.targets[2].path.resize(1);
  EXPECT_TRUE(ValidateGazeScript(s).ok()) << ValidateGazeScript(s);
}

// Points are fine in every mode; only paths need NATURAL.
TEST(SpaceValidationTest, PointsInEveryMode) {
  GazeScript s = ValidSpaceScript();
  s.targets.resize(2);
  for (SynthesisMode mode : {SynthesisMode::kGazeLocked, SynthesisMode::kPaper,
                             SynthesisMode::kNatural}) {
    s.mode = mode;
    EXPECT_TRUE(ValidateGazeScript(s).ok()) << ValidateGazeScript(s);
  }
}

}  // namespace
}  // namespace headeye
