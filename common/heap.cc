// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0

#include "common/heap.h"

#include <malloc.h>

#include <algorithm>

namespace headeye {

bool RetainFreedHeap(int mib) {
  if (mib <= 0) return true;
  constexpr int kMaxMib = 2047;  // mallopt takes the bytes as an int.
  constexpr int kMmapThresholdBytes = 4 << 20;
  const int bytes = std::min(mib, kMaxMib) << 20;
  return mallopt(M_TRIM_THRESHOLD, bytes) == 1 &&
         mallopt(M_MMAP_THRESHOLD, std::min(kMmapThresholdBytes, bytes)) == 1;
}

}  // namespace headeye
