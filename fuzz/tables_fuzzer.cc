// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// The model-tables validation: arbitrary tables (rows, fits, shapes, table
// frame rate, oculomotor range) built from the input go through
// ValidateModelTables; tables it accepts must then plan every valid request
// in every mode (GAZE_LOCKED, PAPER, NATURAL) and a small script without
// undefined behaviour (the sanitizers' checks), and their frames must be
// what model_checks.h asks: a plan with at least one frame (or
// INVALID_ARGUMENT for a clip too long to count), a bounded sample of frames
// (ends, spread, part boundaries) with the right index and time, the same bits
// from EvaluateFrame and EvaluateFrames, and, when every number in the tables
// is within kPlausible in magnitude, finite values with gaze = head + eye and
// the eye within the oculomotor range (docs/reliability.md, "Fuzzing").

#include <fuzzer/FuzzedDataProvider.h>

#include <cmath>
#include <cstddef>
#include <cstdint>

#include "fuzz/model_checks.h"
#include "headeye/model/request.h"
#include "headeye/model/script.h"
#include "headeye/model/tables.h"

namespace {

// Mostly plausible values, sometimes anything (NaN, infinities, huge).
double Number(FuzzedDataProvider& in) {
  switch (in.ConsumeIntegralInRange<int>(0, 3)) {
    case 0:
      return in.ConsumeFloatingPoint<double>();
    case 1:
      return in.ConsumeFloatingPointInRange<double>(-100.0, 100.0);
    case 2:
      return in.ConsumeFloatingPointInRange<double>(0.0, 60.0);
    default:
      return static_cast<double>(in.ConsumeIntegralInRange<int>(-2, 90));
  }
}

headeye::SynthesisMode Mode(FuzzedDataProvider& in) {
  switch (in.ConsumeIntegralInRange<int>(0, 2)) {
    case 0:
      return headeye::SynthesisMode::kGazeLocked;
    case 1:
      return headeye::SynthesisMode::kPaper;
    default:
      return headeye::SynthesisMode::kNatural;
  }
}

headeye::ShapeConstants Shape(FuzzedDataProvider& in) {
  headeye::ShapeConstants shape;
  shape.a = Number(in);
  shape.b = Number(in);
  return shape;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  FuzzedDataProvider in(data, size);
  headeye::ModelTables tables;
  const int rows = in.ConsumeIntegralInRange<int>(0, 6);
  for (int r = 0; r < rows; ++r) {
    headeye::DisplayTimeRow row;
    row.display_time_s = Number(in);
    for (int p = 0; p < headeye::kParameterCount; ++p) {
      headeye::LinearFit& fit =
          row.fits.*headeye::kParameterMembers<headeye::LinearFit>[p];
      fit.slope = Number(in);
      fit.intercept = Number(in);
    }
    tables.rows.push_back(row);
  }
  tables.eye_saccade_shape = Shape(in);
  tables.eye_vor_shape = Shape(in);
  tables.head_movement_shape = Shape(in);
  tables.table_fps = Number(in);
  tables.oculomotor_range_deg = Number(in);
  if (!headeye::ValidateModelTables(tables).ok()) return 0;
  const bool plausible = headeye::fuzz::Plausible(tables);

  for (int k = 0; k < 3 && in.remaining_bytes() > 0; ++k) {
    headeye::GazeRequest request;
    request.angle_deg = in.ConsumeFloatingPointInRange<double>(-90.0, 90.0);
    request.display_time_s = in.ConsumeFloatingPointInRange<double>(1e-6, 60.0);
    request.fps = in.ConsumeFloatingPointInRange<double>(1e-3, 1000.0);
    request.mode = Mode(in);
    if (!headeye::ValidateGazeRequest(request).ok()) continue;
    headeye::fuzz::CheckRequest(tables, request, plausible);
  }

  // A script of up to three targets, from a start pose inside the tables'
  // oculomotor range.
  if (in.remaining_bytes() == 0) return 0;
  headeye::GazeScript script;
  const int targets = in.ConsumeIntegralInRange<int>(1, 3);
  double onset = 0.0;
  for (int k = 0; k < targets; ++k) {
    headeye::GazeTarget t;
    t.onset_s = onset;
    t.yaw_deg = in.ConsumeFloatingPointInRange<double>(-90.0, 90.0);
    t.pitch_deg = in.ConsumeFloatingPointInRange<double>(-60.0, 60.0);
    t.display_time_s = in.ConsumeFloatingPointInRange<double>(0.0, 60.0);
    script.targets.push_back(t);
    onset += in.ConsumeFloatingPointInRange<double>(1e-3, 3.0);
  }
  const headeye::OculomotorRange range = headeye::OculomotorRangeOf(tables);
  script.start.head_yaw_deg = in.ConsumeFloatingPointInRange<double>(-90, 90);
  script.start.head_pitch_deg = in.ConsumeFloatingPointInRange<double>(-60, 60);
  // 0.7 of each semi-axis: inside the ellipse (0.49 + 0.49 < 1).
  script.start.eye_yaw_deg =
      in.ConsumeFloatingPointInRange<double>(-0.7, 0.7) * range.yaw_deg;
  script.start.eye_pitch_deg =
      in.ConsumeFloatingPointInRange<double>(-0.7, 0.7) * range.pitch_deg;
  script.fps = in.ConsumeFloatingPointInRange<double>(1e-3, 1000.0);
  script.mode = Mode(in);
  script.blinks = in.ConsumeBool();
  script.seed = in.ConsumeIntegral<uint64_t>();
  headeye::fuzz::CheckScript(tables, script, plausible);
  return 0;
}
