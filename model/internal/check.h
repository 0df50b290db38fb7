// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// Precondition checks of the model's public functions: a violated one is a
// programming error in the caller, reported with its place and stopped, in
// every build type (Debian's abseil predates absl/log/check.h).

#ifndef HEADEYE_MODEL_INTERNAL_CHECK_H_
#define HEADEYE_MODEL_INTERNAL_CHECK_H_

#include <cstdio>
#include <cstdlib>

#include "absl/base/optimization.h"

#define HEADEYE_CHECK(condition)                                       \
  do {                                                                 \
    if (ABSL_PREDICT_FALSE(!(condition))) {                            \
      std::fprintf(stderr, "%s:%d: headeye precondition failed: %s\n", \
                   __FILE__, __LINE__, #condition);                    \
      std::abort();                                                    \
    }                                                                  \
  } while (false)

#endif  // HEADEYE_MODEL_INTERNAL_CHECK_H_
