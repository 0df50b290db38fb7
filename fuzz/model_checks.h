// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// What the tables and model-file fuzzers ask of tables that validate
// (ValidateModelTables): every valid request plans and a bounded sample of
// its frames (the clip's ends, an even spread, both sides of every part
// boundary) is what frame.h promises, unless the clip would be longer than a
// uint32 frame count (INVALID_ARGUMENT), and a small script plans or is
// refused for its length. Frames must be finite only when every number in the
// tables is within kPlausible in magnitude (the shapes' a within
// kPlausibleShapeA, the oculomotor range at least kPlausibleMinRange):
// ValidateModelTables asks for finite numbers only, and finite but absurd
// ones (an angle intercept of 8e307 degrees, a shape's a of -910, a range
// of 5e-322 degrees) do overflow (docs/reliability.md, "Fuzzing").
// Header-only, for the fuzz targets alone.

#ifndef HEADEYE_FUZZ_MODEL_CHECKS_H_
#define HEADEYE_FUZZ_MODEL_CHECKS_H_

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "headeye/model/clip.h"
#include "headeye/model/frame.h"
#include "headeye/model/plan.h"
#include "headeye/model/request.h"
#include "headeye/model/script.h"
#include "headeye/model/tables.h"
#include "model/internal/pitch.h"
#include "tests/support/same_bits.h"

namespace headeye::fuzz {

inline constexpr double kPlausible = 1e6;
// A shape's a is the exponent of g(u) = e^(a (u - 1)) sin(pi u / 2)^b
// (model-spec D4): for a < 0, g reaches e^-a near u = 0, which overflows
// from a < -709.8 on (the model-file fuzzer's head shape a = -910 made the
// head infinite); the paper's are 1.21, 0 and -0.19. Within 100, e^100
// times the largest plausible angle (9.1e7 degrees) stays finite.
inline constexpr double kPlausibleShapeA = 100;
// The eye's normalised radius divides angles by the oculomotor range and
// squares the ratio (pitch.h), which overflows for a range below about
// 1e-150 degrees (the model-file fuzzer's 5e-322 made a NATURAL script's eye
// NaN); 1e-100 keeps the square of any plausible angle's ratio finite.
inline constexpr double kPlausibleMinRange = 1e-100;
// Frames evaluated per request or script beyond the boundaries: spread
// evenly over N, whatever N (a clip of extreme tables may have 1e9 frames).
inline constexpr uint32_t kSpreadSamples = 12;
// Frames of the EvaluateFrames runs compared with EvaluateFrame.
inline constexpr uint32_t kRunFrames = 4;
// "Within a few ulp" of the oculomotor ellipse (pitch.h): generous, yet far
// below any visible overshoot.
inline constexpr double kEllipseSlack = 1e-12;

inline void Check(bool condition) {
  if (!condition) __builtin_trap();
}

using ::headeye::testing::SameBits;
using ::headeye::testing::SameFrame;

inline bool Plausible(double v) { return std::fabs(v) <= kPlausible; }

inline bool Plausible(const ModelTables& tables) {
  for (const DisplayTimeRow& row : tables.rows) {
    if (!Plausible(row.display_time_s)) return false;
    for (int p = 0; p < kParameterCount; ++p) {
      const LinearFit& fit = row.fits.*kParameterMembers<LinearFit>[p];
      if (!Plausible(fit.slope) || !Plausible(fit.intercept)) return false;
    }
  }
  for (const ShapeConstants* s :
       {&tables.eye_saccade_shape, &tables.eye_vor_shape,
        &tables.head_movement_shape}) {
    if (!(std::fabs(s->a) <= kPlausibleShapeA) || !Plausible(s->b)) {
      return false;
    }
  }
  return Plausible(tables.oculomotor_range_deg) &&
         tables.oculomotor_range_deg >= kPlausibleMinRange &&
         tables.table_fps >= 1.0 && Plausible(tables.table_fps);
}

// MakeGazePlan's refusal of tables whose durations make a clip of more than
// 2^32 frames: tiny table_fps or huge durations, which ValidateModelTables
// lets through (even plausible ones, at 1000 fps: 1e6 frames at 1 Hz).
inline bool TooLongForTables(const absl::Status& status) {
  return std::string(status.message()).find("more than 4294967295 frames") !=
         std::string::npos;
}

// The frame index at or before clip time t, if it is a frame.
inline bool IndexAt(double t, double fps, uint32_t count, uint32_t* index) {
  const double i = std::floor(t * fps);
  if (!(i >= 0 && i < count)) return false;
  *index = static_cast<uint32_t>(i);
  return true;
}

inline void CheckRequestFrame(const GazePlan& plan, const Frame& f,
                              uint32_t index, bool plausible) {
  Check(f.index == index);
  Check(SameBits(f.time_s, static_cast<double>(index) / plan.request.fps));
  if (!plausible) return;
  Check(std::isfinite(f.head_yaw_deg) && std::isfinite(f.eye_yaw_deg) &&
        std::isfinite(f.gaze_yaw_deg));
  Check(f.gaze_yaw_deg == f.head_yaw_deg + f.eye_yaw_deg);
  // GAZE_LOCKED's clamp and NATURAL's soft limit (N4) keep the eye within
  // the tables' oculomotor range; PAPER has none.
  if (plan.request.mode != SynthesisMode::kPaper) {
    Check(std::fabs(f.eye_yaw_deg) <= plan.oculomotor_range_deg);
  }
}

// Frames [first, first + kRunFrames) (cut at N) as one EvaluateFrames run,
// each the same bits as EvaluateFrame's and checked.
inline void CheckRequestRun(const GazePlan& plan, uint32_t first,
                            bool plausible) {
  const uint32_t length = std::min(kRunFrames, plan.frame_count - first);
  Frame run[kRunFrames];
  EvaluateFrames(plan, first, absl::MakeSpan(run, length));
  for (uint32_t i = 0; i < length; ++i) {
    const Frame f = EvaluateFrame(plan, first + i);
    CheckRequestFrame(plan, f, first + i, plausible);
    Check(SameFrame(run[i], f));
  }
}

// `request` must be valid. Plans it on `tables` and checks a sample of its
// frames. Tables with long durations may give a clip too long to count
// (INVALID_ARGUMENT, TooLongForTables).
inline void CheckRequest(const ModelTables& tables, const GazeRequest& request,
                         bool plausible) {
  const absl::StatusOr<GazePlan> plan = MakeGazePlan(request, tables);
  if (!plan.ok()) {
    Check(plan.status().code() == absl::StatusCode::kInvalidArgument);
    Check(TooLongForTables(plan.status()));
    return;
  }
  const uint32_t count = plan->frame_count;
  Check(count >= 1);
  CheckRequestRun(*plan, 0, plausible);
  CheckRequestRun(*plan, count - std::min(count, kRunFrames), plausible);
  for (uint32_t s = 1; s < kSpreadSamples; ++s) {
    const uint32_t i = static_cast<uint32_t>(static_cast<uint64_t>(count - 1) *
                                             s / kSpreadSamples);
    CheckRequestFrame(*plan, EvaluateFrame(*plan, i), i, plausible);
  }
  // Both sides of every part boundary, where the curves change branch.
  for (const PartPlan* part :
       {&plan->eye_latency, &plan->eye_saccade, &plan->eye_vor,
        &plan->head_latency, &plan->head_movement,
        &plan->natural.desired_gaze}) {
    for (double t : {part->start_s, part->end_s}) {
      uint32_t i;
      if (IndexAt(t, request.fps, count, &i)) {
        CheckRequestRun(*plan, i >= 1 ? i - 1 : 0, plausible);
      }
    }
  }
}

// `script` must have fields in range for `tables` (its start eye inside
// their oculomotor range). Plans it: OK, or INVALID_ARGUMENT for a clip over
// the frame cap (naming fps or end_time_s), which tables with long
// durations reach, or for a shift the tables cannot plan (naming the
// target, no field); frames of a plan are checked at its ends and onsets.
inline void CheckScript(const ModelTables& tables, const GazeScript& script,
                        bool plausible) {
  const absl::StatusOr<Clip> plan = Clip::Make(script, tables);
  if (!plan.ok()) {
    Check(plan.status().code() == absl::StatusCode::kInvalidArgument);
    const std::string field = InvalidField(plan.status());
    // A shift the tables cannot plan (script.h): too long to count, or,
    // for absurd tables only, from a pose they made non-finite.
    Check(field == kFpsField || field == kEndTimeField ||
          (field.empty() &&
           std::string(plan.status().message()).rfind("targets[", 0) == 0 &&
           (!plausible || TooLongForTables(plan.status()))));
    return;
  }
  const uint32_t count = plan->frame_count();
  Check(count >= 1 && count <= kMaxScriptFrames);
  uint32_t samples[2 + 2 * 8] = {0, count - 1};
  size_t n = 2;
  for (size_t k = 0; k < script.targets.size() && k < 8; ++k) {
    uint32_t i;
    if (IndexAt(script.targets[k].onset_s, script.fps, count, &i)) {
      samples[n++] = i;
      if (i + 1 < count) samples[n++] = i + 1;
    }
  }
  for (size_t s = 0; s < n; ++s) {
    const uint32_t i = samples[s];
    const Frame f = plan->EvaluateFrame(i);
    Check(f.index == i);
    Check(f.eyelid_closure >= 0.0 && f.eyelid_closure <= 1.0);
    Frame run[1];
    plan->Evaluate(i, absl::MakeSpan(run));
    Check(SameFrame(run[0], f));
    if (!plausible) continue;
    for (double v : {f.head_yaw_deg, f.eye_yaw_deg, f.gaze_yaw_deg,
                     f.head_pitch_deg, f.eye_pitch_deg, f.gaze_pitch_deg}) {
      Check(std::isfinite(v));
    }
    Check(f.gaze_yaw_deg == f.head_yaw_deg + f.eye_yaw_deg);
    Check(f.gaze_pitch_deg == f.head_pitch_deg + f.eye_pitch_deg);
    if (script.mode != SynthesisMode::kPaper) {
      Check(OculomotorRadius(OculomotorRangeOf(tables), f.eye_yaw_deg,
                             f.eye_pitch_deg) <= 1.0 + kEllipseSlack);
    }
  }
}

}  // namespace headeye::fuzz

#endif  // HEADEYE_FUZZ_MODEL_CHECKS_H_
