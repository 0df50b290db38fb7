// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// The model's data: the paper's Tables 1-3 (model-spec section 2) as one
// value type, so that a model calibrated from new recordings can replace the
// embedded default without touching the synthesis code.
//
//   headeye::ModelTables tables = headeye::DefaultModelTables();
//   tables.oculomotor_range_deg = 45;          // degrees, finite, > 0
//   if (absl::Status s = headeye::ValidateModelTables(tables); !s.ok()) ...
//   headeye::Clip::Make(script, tables);       // clip.h

#ifndef HEADEYE_MODEL_TABLES_H_
#define HEADEYE_MODEL_TABLES_H_

#include <vector>

#include "absl/status/status.h"

namespace headeye {

// One parameter as a straight line against the absolute target angle A:
// value = slope * A + intercept. The unit of the value is the parameter's
// (frames at ModelTables::table_fps for durations, degrees for angles); the
// slope is that unit per degree of A.
struct LinearFit {
  double slope = 0.0;
  double intercept = 0.0;

  // Evaluates the line at `abs_angle_deg` (expected in [0, 90]).
  double At(double abs_angle_deg) const {
    return slope * abs_angle_deg + intercept;
  }
};

// The eight parameters of model-spec section 1, in table units: durations in
// table frames, angles in degrees. Used both for one row of the tables (as
// LinearFit) and for the values evaluated at one (A, T) (as double).
template <typename T>
struct ParameterSet {
  T eye_latency;             // T^E_1, frames.
  T eye_saccade_duration;    // T^E_2, frames.
  T eye_vor_duration;        // T^E_3, frames.
  T eye_saccade_angle;       // theta^E_2, degrees.
  T eye_vor_angle;           // theta^E_3, degrees (how far the eye turns back).
  T head_latency;            // T^H_1, frames.
  T head_movement_duration;  // T^H_2, frames.
  T head_movement_angle;     // theta^H_2, degrees.
};

// The members of ParameterSet in declaration order, with their names, so code
// that treats the eight alike (interpolation, validation, printing) does not
// list them again.
inline constexpr int kParameterCount = 8;
template <typename T>
inline constexpr T ParameterSet<T>::*kParameterMembers[kParameterCount] = {
    &ParameterSet<T>::eye_latency,
    &ParameterSet<T>::eye_saccade_duration,
    &ParameterSet<T>::eye_vor_duration,
    &ParameterSet<T>::eye_saccade_angle,
    &ParameterSet<T>::eye_vor_angle,
    &ParameterSet<T>::head_latency,
    &ParameterSet<T>::head_movement_duration,
    &ParameterSet<T>::head_movement_angle,
};
inline constexpr const char* kParameterNames[kParameterCount] = {
    "eye_latency",
    "eye_saccade_duration",
    "eye_vor_duration",
    "eye_saccade_angle",
    "eye_vor_angle",
    "head_latency",
    "head_movement_duration",
    "head_movement_angle",
};

// Tables 1 and 2: one row per measured display time.
struct DisplayTimeRow {
  double display_time_s = 0.0;  // The row's display time T, seconds, > 0.
  ParameterSet<LinearFit> fits;
};

// Equation (4)'s constants for one moving part (Table 3). The shape is
// g(u) = e^(a (u - 1)) * sin(pi u / 2)^b on normalised time u in [0, 1]
// (model-spec D4); b must be > 0 so that g(0) = 0.
struct ShapeConstants {
  double a = 0.0;
  double b = 1.0;
};

// A complete gaze-shift model. DefaultModelTables() is the paper's.
struct ModelTables {
  // Rows in strictly increasing display_time_s; at least one. Between two
  // rows each parameter is interpolated linearly in T; outside the first and
  // last row the nearest row is used (model-spec D3).
  std::vector<DisplayTimeRow> rows;
  ShapeConstants eye_saccade_shape;    // a^E_2, b^E_2.
  ShapeConstants eye_vor_shape;        // a^E_3, b^E_3.
  ShapeConstants head_movement_shape;  // a^H_2, b^H_2.
  // Frame rate the table durations are counted in, Hz (the paper's 30 fps,
  // model-spec D1). Must be finite and > 0.
  double table_fps = 30.0;
  // GAZE_LOCKED's oculomotor range: the eye never turns further than this
  // from the head, degrees (model-spec section 5). Finite, > 0.
  double oculomotor_range_deg = 50.0;
};

// The paper's Tables 1-3 with the spec's 30 fps and 50 degree OMR. The
// returned reference is to an immutable process-wide value.
const ModelTables& DefaultModelTables();

// Checks that `tables` can drive the synthesis: at least one row, rows in
// strictly increasing positive finite display time, every number finite,
// every shape's b > 0, table_fps and oculomotor_range_deg > 0. Returns
// INVALID_ARGUMENT naming the offending field otherwise.
absl::Status ValidateModelTables(const ModelTables& tables);

}  // namespace headeye

#endif  // HEADEYE_MODEL_TABLES_H_
