// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// Bitwise equality of doubles and of frames: the one comparison the suites,
// fuzzers and benches use when a claim is "the same bits" (a resumed
// stream, another chunking, another code path, a value through the wire).
// Without gtest: SameBits, FirstFrameDifference, SameFrame. With gtest
// included before this header: FramesIdentical too, an AssertionResult that
// says which field differs.

#ifndef HEADEYE_TESTS_SUPPORT_SAME_BITS_H_
#define HEADEYE_TESTS_SUPPORT_SAME_BITS_H_

#include <cstdint>
#include <cstring>
#include <iomanip>
#include <string>

#include "headeye/model/frame.h"

namespace headeye::testing {

// a and b have the same bits: +0 and -0 differ, a NaN equals the same NaN.
inline bool SameBits(double a, double b) {
  uint64_t x, y;
  std::memcpy(&x, &a, sizeof x);
  std::memcpy(&y, &b, sizeof y);
  return x == y;
}

// The doubles of a Frame, with their names.
struct FrameDouble {
  const char* name;
  double Frame::*field;
};
inline constexpr FrameDouble kFrameDoubles[] = {
    {"time_s", &Frame::time_s},
    {"head_yaw_deg", &Frame::head_yaw_deg},
    {"eye_yaw_deg", &Frame::eye_yaw_deg},
    {"gaze_yaw_deg", &Frame::gaze_yaw_deg},
    {"head_pitch_deg", &Frame::head_pitch_deg},
    {"eye_pitch_deg", &Frame::eye_pitch_deg},
    {"gaze_pitch_deg", &Frame::gaze_pitch_deg},
    {"eyelid_closure", &Frame::eyelid_closure},
    {"left_eye_yaw_deg", &Frame::left_eye_yaw_deg},
    {"right_eye_yaw_deg", &Frame::right_eye_yaw_deg},
    {"left_eye_pitch_deg", &Frame::left_eye_pitch_deg},
    {"right_eye_pitch_deg", &Frame::right_eye_pitch_deg},
    {"target_yaw_deg", &Frame::target_yaw_deg},
    {"target_pitch_deg", &Frame::target_pitch_deg},
    {"fixation_distance_m", &Frame::fixation_distance_m},
    {"upper_lid_deg", &Frame::upper_lid_deg},
};

// The name of the first field in which a and b differ (doubles by their
// bits), or nullptr when they are the same frame. Allocates nothing.
inline const char* FirstFrameDifference(const Frame& a, const Frame& b) {
  if (a.index != b.index) return "index";
  for (const FrameDouble& d : kFrameDoubles) {
    if (!SameBits(a.*d.field, b.*d.field)) return d.name;
  }
  if (a.eye_phase != b.eye_phase) return "eye_phase";
  if (a.head_phase != b.head_phase) return "head_phase";
  if (a.target_index != b.target_index) return "target_index";
  return nullptr;
}

inline bool SameFrame(const Frame& a, const Frame& b) {
  return FirstFrameDifference(a, b) == nullptr;
}

}  // namespace headeye::testing

#ifdef GOOGLETEST_INCLUDE_GTEST_GTEST_H_
namespace headeye::testing {

// Every field of two frames, doubles to the bit; the failure names the
// frame, the field and both values.
inline ::testing::AssertionResult FramesIdentical(const Frame& a,
                                                  const Frame& b) {
  const char* field = FirstFrameDifference(a, b);
  if (field == nullptr) return ::testing::AssertionSuccess();
  ::testing::AssertionResult failure = ::testing::AssertionFailure();
  failure << "frame " << b.index << ": " << field << " differs";
  for (const FrameDouble& d : kFrameDoubles) {
    if (std::string(d.name) == field) {
      failure << " (" << std::setprecision(17) << a.*d.field << " vs "
              << b.*d.field << ")";
    }
  }
  return failure;
}

}  // namespace headeye::testing
#endif  // GOOGLETEST_INCLUDE_GTEST_GTEST_H_

#endif  // HEADEYE_TESTS_SUPPORT_SAME_BITS_H_
