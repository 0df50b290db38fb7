// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// How much freed memory glibc's malloc keeps instead of handing it back to
// the kernel, for the programs that stream frames (the server, the service
// bench and its floor server).

#ifndef HEADEYE_COMMON_HEAP_H_
#define HEADEYE_COMMON_HEAP_H_

namespace headeye {

// The programs' default for RetainFreedHeap (headeye-server's and the
// service bench's --heap_retain_mib), and the most it takes: mallopt takes
// the bytes as an int.
inline constexpr int kDefaultHeapRetainMib = 64;
inline constexpr int kMaxHeapRetainMib = 2047;

// Lets each malloc arena keep up to `mib` MiB (0 .. kMaxHeapRetainMib) of
// freed heap
// for reuse (M_TRIM_THRESHOLD) and serve blocks below min(1 MiB, that) from
// the heap (M_MMAP_THRESHOLD), for the whole process. At glibc's defaults
// (128 KiB, adjusted as blocks come and go) a stream's buffers of tens of
// kilobytes are returned and faulted in again over and over, which cost a
// saturated server 4-11 % of its frames and the bench's reading client more
// than half of them (docs/performance.md, "The allocator"). mib = 0 changes
// nothing and returns true; otherwise false when the allocator refuses
// (ASan's does; under TSan glibc takes the setting, which TSan's own
// allocator then ignores), which only costs speed. Call it before the
// threads start.
bool RetainFreedHeap(int mib);

}  // namespace headeye

#endif  // HEADEYE_COMMON_HEAP_H_
