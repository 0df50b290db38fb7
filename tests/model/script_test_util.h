// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// Helpers shared by the gaze-script suites: planning in one line and
// random scripts from a fixed generator (bitwise comparison is
// tests/support/same_bits.h).

#ifndef HEADEYE_TESTS_MODEL_SCRIPT_TEST_UTIL_H_
#define HEADEYE_TESTS_MODEL_SCRIPT_TEST_UTIL_H_

#include <cmath>
#include <cstdint>
#include <string>
#include <utility>

#include "gtest/gtest.h"
#include "headeye/model/frame.h"
#include "headeye/model/script.h"
#include "model/internal/script_plan.h"
#include "tests/support/same_bits.h"
#include "tests/support/test_random.h"

namespace headeye::testing {

inline constexpr double kScriptPi = 3.14159265358979323846;

// The plan of a script the caller knows is valid; a failure is reported and
// an empty plan (N = 0) returned.
inline ScriptPlan ScriptPlanOf(const GazeScript& script) {
  absl::StatusOr<ScriptPlan> plan = MakeScriptPlan(script);
  EXPECT_TRUE(plan.ok()) << plan.status();
  return plan.ok() ? *std::move(plan) : ScriptPlan{};
}

// The general script path's plan (model/internal/script_plan.h), never the
// single-shift fast path a Clip takes for a one-target script, so that the
// suites compare the script model itself with the single shift. Its
// EvaluateScriptFrame(s)/At are found by argument-dependent lookup. A
// failure is reported and an empty plan (N = 0) returned.
inline internal::ScriptPlanData ScriptDataOf(
    const GazeScript& script,
    const ModelTables& tables = DefaultModelTables()) {
  absl::StatusOr<internal::ScriptPlanData> plan =
      internal::PlanScript(script, tables);
  EXPECT_TRUE(plan.ok()) << plan.status();
  return plan.ok() ? *std::move(plan) : internal::ScriptPlanData{};
}

// K targets, onsets `min_gap`..`max_gap` apart (short gaps retarget
// mid-shift), yaw and pitch over their ranges (pitch 0 if !pitch),
// display times from {0, random}, and a start pose inside the range.
inline GazeScript RandomScript(uint64_t seed, int k_count, double min_gap,
                               double max_gap, bool pitch, SynthesisMode mode,
                               double fps) {
  TestRandom r(seed);
  GazeScript s;
  s.fps = fps;
  s.mode = mode;
  s.start.head_yaw_deg = r.Uniform(-60, 60);
  s.start.head_pitch_deg = pitch ? r.Uniform(-30, 30) : 0.0;
  const double angle = r.Uniform(0, 2 * kScriptPi);
  const double radius = r.Uniform(0, 0.95);
  s.start.eye_yaw_deg = radius * 50.0 * std::cos(angle);
  s.start.eye_pitch_deg = pitch ? radius * 40.0 * std::sin(angle) : 0.0;
  double onset = r.Uniform(0, 0.5);
  for (int k = 0; k < k_count; ++k) {
    GazeTarget t;
    t.onset_s = onset;
    t.yaw_deg = r.Uniform(-90, 90);
    t.pitch_deg = pitch ? r.Uniform(-60, 60) : 0.0;
    t.display_time_s = r.Uniform(0, 1) < 0.5 ? 0.0 : r.Uniform(0.3, 2.5);
    s.targets.push_back(t);
    onset += r.Uniform(min_gap, max_gap);
  }
  return s;
}

}  // namespace headeye::testing

#endif  // HEADEYE_TESTS_MODEL_SCRIPT_TEST_UTIL_H_
