// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// Internal to the model library: finding a time's place in a sorted vector,
// O(log n) cold and O(1) when a hint from the previous, nearby lookup is
// still right, as it is for consecutive frames of a stream. The answer is
// the same with any hint, so frames never depend on how they were asked for.

#ifndef HEADEYE_MODEL_INTERNAL_SORTED_LOOKUP_H_
#define HEADEYE_MODEL_INTERNAL_SORTED_LOOKUP_H_

#include <algorithm>
#include <cstddef>
#include <vector>

namespace headeye::internal {

// The index of the last element of `v` whose key(element) <= t, or -1 if
// there is none. `v` must be sorted by key, non-decreasing. `hint` (any
// value) is tried first, then hint + 1, then a binary search.
template <typename T, typename Key>
std::ptrdiff_t LastAtOrBefore(const std::vector<T>& v, double t, size_t hint,
                              Key key) {
  const size_t n = v.size();
  if (n == 0 || !(key(v[0]) <= t)) return -1;
  const auto fits = [&](size_t i) {
    return key(v[i]) <= t && (i + 1 == n || !(key(v[i + 1]) <= t));
  };
  if (hint < n && fits(hint)) return static_cast<std::ptrdiff_t>(hint);
  if (hint + 1 < n && fits(hint + 1)) {
    return static_cast<std::ptrdiff_t>(hint + 1);
  }
  const auto it = std::upper_bound(
      v.begin(), v.end(), t,
      [&](double time, const T& element) { return time < key(element); });
  return (it - v.begin()) - 1;
}

}  // namespace headeye::internal

#endif  // HEADEYE_MODEL_INTERNAL_SORTED_LOOKUP_H_
