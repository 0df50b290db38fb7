// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// NATURAL's life between and around shifts (docs/model.md, "Life"): the
// switches of GazeScript.life and what they add to a script's frames.

#ifndef HEADEYE_MODEL_INTERNAL_LIFE_H_
#define HEADEYE_MODEL_INTERNAL_LIFE_H_

#include "headeye/model/script.h"

namespace headeye::internal {

// True when any switch of `life` is on.
inline bool AnyLife(const Life& life) {
  return life.microsaccades || life.lids_follow_gaze || life.blink_eye_dip ||
         life.corrective_saccades || life.variability;
}

}  // namespace headeye::internal

#endif  // HEADEYE_MODEL_INTERNAL_LIFE_H_
