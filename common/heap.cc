// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0

#include "common/heap.h"

#include <malloc.h>

#include <algorithm>

namespace headeye {

bool RetainFreedHeap(int mib) {
  if (mib <= 0) return true;
  // Above a script chunk's largest buffer (4096 frames, 528 KB), below
  // the transient buffers of an oversized request, which go back at once.
  constexpr int kMmapThresholdBytes = 1 << 20;
  const int bytes = std::min(mib, kMaxHeapRetainMib) << 20;
  return mallopt(M_TRIM_THRESHOLD, bytes) == 1 &&
         mallopt(M_MMAP_THRESHOLD, std::min(kMmapThresholdBytes, bytes)) == 1;
}

}  // namespace headeye
