// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// Scripts at the contract's limits: 10,000 targets over an hour at 1000 fps
// (3,600,001 frames, the most a script may have) plan quickly, in memory
// proportional to the targets and not to the frames, and stream every frame
// without allocating.
//
// Memory is measured by counting the bytes operator new hands out while a
// scope is open; the replacement below is global to this test binary but
// counts nothing outside such a scope.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <new>
#include <vector>

#include "gtest/gtest.h"
#include "headeye/model/clip.h"
#include "headeye/model/limits.h"
#include "headeye/model/script.h"
#include "model/internal/pitch.h"

namespace {

std::atomic<bool> g_counting{false};
std::atomic<uint64_t> g_bytes{0};
std::atomic<uint64_t> g_allocations{0};

void* Allocate(std::size_t size) {
  if (g_counting.load(std::memory_order_relaxed)) {
    g_bytes.fetch_add(size, std::memory_order_relaxed);
    g_allocations.fetch_add(1, std::memory_order_relaxed);
  }
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}

}  // namespace

void* operator new(std::size_t size) { return Allocate(size); }
void* operator new[](std::size_t size) { return Allocate(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace headeye {
namespace {

// Bytes and allocations operator new served while alive.
class AllocationScope {
 public:
  AllocationScope() {
    g_bytes = 0;
    g_allocations = 0;
    g_counting = true;
  }
  ~AllocationScope() { g_counting = false; }
  uint64_t bytes() const { return g_bytes.load(); }
  uint64_t allocations() const { return g_allocations.load(); }
};

// K targets spread evenly over `span_s`, alternating wide yaw and pitch
// (so most onsets retarget a shift still moving), blinks on.
GazeScript Spread(size_t k_count, double span_s, double fps) {
  GazeScript s;
  s.fps = fps;
  s.end_time_s = 3600.0;  // N = 3,600,001 at 1000 fps: the cap.
  s.blinks = true;
  s.seed = 42;
  for (size_t k = 0; k < k_count; ++k) {
    const double phase = static_cast<double>(k % 7) / 7.0;
    s.targets.push_back(
        {span_s * static_cast<double>(k) / static_cast<double>(k_count),
         (k % 2 == 0 ? 1.0 : -1.0) * (20.0 + 60.0 * phase),
         (k % 3 == 0 ? 1.0 : -1.0) * 40.0 * phase, 0.0});
  }
  return s;
}

TEST(ScriptScaleTest,
     TenThousandTargetsOneHourAt1000FpsPlanQuicklyInLinearMemory) {
  const GazeScript script = Spread(10000, 3599.0, 1000.0);
  uint64_t bytes = 0;
  absl::StatusOr<Clip> plan;
  const auto t0 = std::chrono::steady_clock::now();
  {
    AllocationScope scope;
    plan = Clip::Make(script);
    bytes = scope.bytes();
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0)
          .count();
  ASSERT_TRUE(plan.ok()) << plan.status();
  EXPECT_EQ(plan->frame_count(), kMaxScriptFrames);
  // Quick: a few milliseconds on this machine; 2 s leaves room for a loaded
  // or sanitized build.
  EXPECT_LT(seconds, 2.0);
  // O(K): well under 2 KB per target (a buffered clip would be about 100
  // bytes per frame, 360 MB here).
  EXPECT_LT(bytes, 2048u * 10000u) << bytes << " bytes";
  RecordProperty("plan_bytes", static_cast<int>(bytes));
  RecordProperty("plan_ms", static_cast<int>(seconds * 1000));

  // The same hour with 100 targets plans in about a hundredth of the
  // memory: the plan grows with K, not with N.
  uint64_t small_bytes = 0;
  {
    AllocationScope scope;
    absl::StatusOr<Clip> small = Clip::Make(Spread(100, 3599.0, 1000.0));
    ASSERT_TRUE(small.ok());
    EXPECT_EQ(small->frame_count(), kMaxScriptFrames);
    small_bytes = scope.bytes();
  }
  EXPECT_LT(small_bytes * 20, bytes) << small_bytes << " vs " << bytes;
}

// Every one of the 3,600,001 frames streamed in chunks into one buffer:
// nothing is allocated, whatever the frame.
TEST(ScriptScaleTest, StreamsTheWholeHourWithoutAllocating) {
  const absl::StatusOr<Clip> plan = Clip::Make(Spread(10000, 3599.0, 1000.0));
  const OculomotorRange range = OculomotorRangeOf(DefaultModelTables());
  ASSERT_TRUE(plan.ok());
  std::vector<Frame> chunk(4096);
  double checksum = 0.0;
  double max_radius = 0.0;
  uint32_t closed = 0;
  uint64_t allocations = 0;
  {
    AllocationScope scope;
    for (uint32_t first = 0; first < plan->frame_count(); first += 4096) {
      const uint32_t count =
          std::min<uint32_t>(4096, plan->frame_count() - first);
      plan->Evaluate(first, absl::MakeSpan(chunk.data(), count));
      for (uint32_t j = 0; j < count; ++j) {
        const Frame& f = chunk[j];
        checksum += f.gaze_yaw_deg + f.gaze_pitch_deg;
        max_radius = std::max(max_radius, OculomotorRadius(range, f.eye_yaw_deg,
                                                           f.eye_pitch_deg));
        closed += f.eyelid_closure == 1.0;
      }
    }
    allocations = scope.allocations();
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_TRUE(std::isfinite(checksum));
  EXPECT_LE(max_radius, 1.0 + 1e-12);
  EXPECT_GT(closed, 0u);  // Blinks happened along the way.
  const Frame last = plan->EvaluateFrame(plan->frame_count() - 1);
  EXPECT_EQ(last.index, 3600000u);
  EXPECT_EQ(last.time_s, 3600.0);
  EXPECT_EQ(last.target_index, 9999u);
}

}  // namespace
}  // namespace headeye
