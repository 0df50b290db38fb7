// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// Golden digests of PAPER and GAZE_LOCKED: one FNV-1a 64 hash per mode over
// the raw bits of every frame (time, head, eye, gaze, both phases) and of
// every plan (timeline, amplitudes, shapes, head share, t_end, N) of a sweep.
// The constants were computed from the code before NATURAL was added; they
// prove that adding modes leaves the two existing ones bit-identical, frame
// by frame, which a tolerance-based comparison cannot.
//
// Bit-identity depends on the platform's libm (exp, log, sin) and on the
// compiler keeping IEEE double semantics (no -ffast-math, no x87). The
// constants are those of x86-64 with glibc and GCC 12 at -O2; on another
// platform a mismatch here means "recompute the constants there", which the
// failure message makes easy by printing the digest it got.

#include <algorithm>
#include <cinttypes>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "absl/types/span.h"
#include "gtest/gtest.h"
#include "headeye/model/frame.h"
#include "headeye/model/plan.h"
#include "headeye/model/request.h"
#include "tests/model/model_test_util.h"

namespace headeye {
namespace {

using ::headeye::testing::PlanOf;
using ::headeye::testing::Request;

// FNV-1a, 64 bit (Fowler, Noll, Vo): offset basis and prime of the
// published algorithm.
class Fnv1a64 {
 public:
  void AddBytes(const void* data, size_t size) {
    const unsigned char* p = static_cast<const unsigned char*>(data);
    for (size_t k = 0; k < size; ++k) {
      hash_ ^= p[k];
      hash_ *= 0x100000001b3ULL;
    }
  }
  void AddDouble(double value) {
    uint64_t bits;
    std::memcpy(&bits, &value, sizeof(bits));
    AddBytes(&bits, sizeof(bits));
  }
  void AddUint32(uint32_t value) { AddBytes(&value, sizeof(value)); }
  uint64_t hash() const { return hash_; }

 private:
  uint64_t hash_ = 0xcbf29ce484222325ULL;
};

std::vector<double> GoldenAngles() {
  std::vector<double> angles;
  for (int x = -90; x <= 90; x += 5) angles.push_back(x);
  for (double x : {-77.7, -33.3, -0.25, 1e-6, 12.345, 61.3, 89.999}) {
    angles.push_back(x);
  }
  return angles;
}
const double kGoldenTimes[] = {0.3, 0.5, 0.75, 1.0, 1.5, 2.0, 3.0, 60.0};
const double kGoldenFps[] = {24.0,  29.97, 30.0,  60.0,
                             120.0, 240.0, 500.0, 1000.0};

void AddPart(const PartPlan& part, Fnv1a64* h) {
  h->AddDouble(part.start_s);
  h->AddDouble(part.duration_s);
  h->AddDouble(part.end_s);
  h->AddDouble(part.amplitude_deg);
  h->AddDouble(part.shape.a);
  h->AddDouble(part.shape.b);
}

// The fields of the plan as they were before NATURAL; fields added later
// are not hashed, so adding them does not change the digest.
void AddPlan(const GazePlan& plan, Fnv1a64* h) {
  h->AddDouble(plan.abs_angle_deg);
  h->AddDouble(plan.sign);
  h->AddDouble(plan.model_display_time_s);
  for (int p = 0; p < kParameterCount; ++p) {
    h->AddDouble(plan.parameters.*kParameterMembers<double>[p]);
  }
  AddPart(plan.eye_latency, h);
  AddPart(plan.eye_saccade, h);
  AddPart(plan.eye_vor, h);
  AddPart(plan.head_latency, h);
  AddPart(plan.head_movement, h);
  h->AddDouble(plan.eye_paper_end_s);
  h->AddDouble(plan.head_share);
  h->AddDouble(plan.oculomotor_range_deg);
  h->AddDouble(plan.end_time_s);
  h->AddUint32(plan.frame_count);
}

void AddFrame(const Frame& f, Fnv1a64* h) {
  h->AddUint32(f.index);
  h->AddDouble(f.time_s);
  h->AddDouble(f.head_yaw_deg);
  h->AddDouble(f.eye_yaw_deg);
  h->AddDouble(f.gaze_yaw_deg);
  h->AddUint32(static_cast<uint32_t>(f.eye_phase));
  h->AddUint32(static_cast<uint32_t>(f.head_phase));
}

struct Digests {
  uint64_t plans;
  uint64_t frames;
  uint64_t frame_count;
};

// Frames one EvaluateFrame call each, or (batched) through EvaluateFrames
// in chunks of an odd size, so chunk edges fall everywhere in the clip.
Digests DigestOf(SynthesisMode mode, bool batched) {
  constexpr uint32_t kChunk = 97;
  std::vector<Frame> chunk(kChunk);
  Fnv1a64 plans, frames;
  uint64_t count = 0;
  for (double x : GoldenAngles()) {
    for (double t : kGoldenTimes) {
      for (double fps : kGoldenFps) {
        const GazePlan plan = PlanOf(Request(x, t, fps, mode));
        AddPlan(plan, &plans);
        for (uint32_t i = 0; i < plan.frame_count && !batched; ++i) {
          AddFrame(EvaluateFrame(plan, i), &frames);
        }
        for (uint32_t first = 0; first < plan.frame_count && batched;
             first += kChunk) {
          const absl::Span<Frame> span(
              chunk.data(), std::min(kChunk, plan.frame_count - first));
          EvaluateFrames(plan, first, span);
          for (const Frame& f : span) AddFrame(f, &frames);
        }
        count += plan.frame_count;
      }
    }
  }
  return {plans.hash(), frames.hash(), count};
}

std::string Hex(uint64_t v) {
  char buffer[24];
  std::snprintf(buffer, sizeof(buffer), "0x%016" PRIx64, v);
  return buffer;
}

// Frame by frame and batched: both must give the frames of the digest.
void ExpectDigests(SynthesisMode mode, const Digests& expected) {
  for (bool batched : {false, true}) {
    SCOPED_TRACE(batched ? "EvaluateFrames" : "EvaluateFrame");
    const Digests got = DigestOf(mode, batched);
    EXPECT_EQ(got.frame_count, expected.frame_count);
    EXPECT_EQ(Hex(got.plans), Hex(expected.plans))
        << SynthesisModeName(mode) << " plans changed";
    EXPECT_EQ(Hex(got.frames), Hex(expected.frames))
        << SynthesisModeName(mode) << " frames changed";
  }
}

// NATURAL has no digest from before it existed; batched evaluation must
// still give exactly the frames EvaluateFrame gives.
TEST(GoldenDigestTest, NaturalBatchedEqualsFrameByFrame) {
  const Digests one = DigestOf(SynthesisMode::kNatural, false);
  const Digests batched = DigestOf(SynthesisMode::kNatural, true);
  EXPECT_EQ(one.frame_count, batched.frame_count);
  EXPECT_EQ(Hex(one.frames), Hex(batched.frames));
}

TEST(GoldenDigestTest, PaperUnchanged) {
  ExpectDigests(SynthesisMode::kPaper,
                {0x0994380a8a371a91ULL, 0xb0ac942bea0627c7ULL, 6167250});
}

TEST(GoldenDigestTest, GazeLockedUnchanged) {
  ExpectDigests(SynthesisMode::kGazeLocked,
                {0x4ab74790b25f2e41ULL, 0x3a38616d0542ebbaULL, 6167250});
}

// The digest sees single bits: the smallest change to one frame of one
// request changes it (so the tests above can fail).
TEST(GoldenDigestTest, OneUlpChangesTheDigest) {
  const GazePlan plan = PlanOf(Request(55, 2.0, 60, SynthesisMode::kPaper));
  Fnv1a64 a, b;
  for (uint32_t i = 0; i < plan.frame_count; ++i) {
    Frame f = EvaluateFrame(plan, i);
    AddFrame(f, &a);
    if (i == 40) f.eye_yaw_deg = std::nextafter(f.eye_yaw_deg, 1e300);
    AddFrame(f, &b);
  }
  EXPECT_NE(a.hash(), b.hash());
}

}  // namespace
}  // namespace headeye
