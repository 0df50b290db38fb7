// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// Text for doubles that reads back to the same bits.
//
//   headeye::FormatShortest(0.1);       // "0.1"
//   headeye::FormatShortest(-0.0);      // "-0"
//   std::string line = "t=";
//   headeye::AppendShortest(1e-5, &line);  // "t=1e-05"

#ifndef HEADEYE_MODEL_NUMBERS_H_
#define HEADEYE_MODEL_NUMBERS_H_

#include <string>

namespace headeye {

// Appends the shortest decimal form of `value` that parses back to exactly
// `value` (std::to_chars), e.g. "0.1", "1e-05", "-33.46". Non-finite values
// are written "nan", "inf" and "-inf"; -0 is written "-0".
void AppendShortest(double value, std::string* out);
std::string FormatShortest(double value);

}  // namespace headeye

#endif  // HEADEYE_MODEL_NUMBERS_H_
