// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// The tests' own generator for their inputs (targets, turns, splits):
// SplitMix64, its outputs mapped to [0, 1), so that the inputs are the same
// on every machine and a failure names a seed that reproduces it.

#ifndef HEADEYE_TESTS_SUPPORT_TEST_RANDOM_H_
#define HEADEYE_TESTS_SUPPORT_TEST_RANDOM_H_

#include <cstdint>

namespace headeye::testing {

class TestRandom {
 public:
  explicit TestRandom(uint64_t seed) : state_(seed) {}
  // Uniform in [lo, hi).
  double Uniform(double lo, double hi) {
    state_ += 0x9E3779B97F4A7C15ULL;
    uint64_t z = state_;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    z ^= z >> 31;
    return lo + (hi - lo) * (static_cast<double>(z >> 11) * 0x1.0p-53);
  }

 private:
  uint64_t state_;
};

}  // namespace headeye::testing

#endif  // HEADEYE_TESTS_SUPPORT_TEST_RANDOM_H_
