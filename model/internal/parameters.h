// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// The tables evaluated at one (A, T), private to the model library, its
// tests and the in-tree calibration tools (which simulate recordings from
// the same parameters the synthesis uses).

#ifndef HEADEYE_MODEL_INTERNAL_PARAMETERS_H_
#define HEADEYE_MODEL_INTERNAL_PARAMETERS_H_

#include "headeye/model/tables.h"

namespace headeye {

// The parameters at |angle| = abs_angle_deg (degrees, expected in [0, 90])
// and display time display_time_s (seconds, clamped to the rows, model-spec
// D3), negatives clamped to 0, in table units. `tables` must be valid
// (ValidateModelTables).
ParameterSet<double> EvaluateParameters(const ModelTables& tables,
                                        double abs_angle_deg,
                                        double display_time_s);

}  // namespace headeye

#endif  // HEADEYE_MODEL_INTERNAL_PARAMETERS_H_
