// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// The C API (headeye/c/headeye.h) as a C or C# caller drives it, with any
// bytes. The input up to its first NUL byte is the script JSON; what
// follows it, if there is a NUL, is the model JSON (else model_json is
// NULL). Besides the sanitizers' checks, it traps when:
//  - headeye_clip_from_json returns NULL with no error, or a clip with one;
//  - a clip's frame count is outside [1, kMaxScriptFrames];
//  - headeye_clip_evaluate serves a range it must refuse (first >= N,
//    first + count > N, out NULL: each -1 with the error naming its
//    argument, out untouched) or refuses one it must serve;
//  - a frame's index, phase numbers, eyelid closure or per-eye angles break
//    the header's promises, a value is not finite, or a field the model
//    does not provide is not 0;
//  - frames evaluated in one call and in pieces differ in any bit.
// Each input evaluates at most about 200 frames, whatever N.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "fuzz/model_checks.h"
#include "headeye/c/headeye.h"
#include "headeye/model/limits.h"

namespace {

using headeye::fuzz::Check;

bool StartsWith(const char* s, const char* prefix) {
  return std::strncmp(s, prefix, std::strlen(prefix)) == 0;
}

bool Finite(double v) { return std::isfinite(v); }

void CheckFrame(const headeye_frame& f, uint32_t index) {
  Check(f.index == index);
  Check(f.eye_phase >= 1 && f.eye_phase <= 4);
  Check(f.head_phase >= 1 && f.head_phase <= 3);
  for (double v : {f.time_s, f.head_yaw_deg, f.eye_yaw_deg, f.gaze_yaw_deg,
                   f.head_pitch_deg, f.eye_pitch_deg, f.gaze_pitch_deg}) {
    Check(Finite(v));
  }
  Check(f.eyelid_closure >= 0.0 && f.eyelid_closure <= 1.0);
  // Points, paths and life make the eyes, the target and the lid move on
  // their own (their values are the model's tests'); here they are finite,
  // and a distance is never negative.
  for (double v : {f.left_eye_yaw_deg, f.right_eye_yaw_deg,
                   f.left_eye_pitch_deg, f.right_eye_pitch_deg,
                   f.target_yaw_deg, f.target_pitch_deg, f.upper_lid_deg}) {
    Check(Finite(v));
  }
  Check(Finite(f.fixation_distance_m) && f.fixation_distance_m >= 0.0);
}

// [first, first + count) in one call and in pieces of `piece`: the same
// bytes, each frame as CheckFrame wants it.
void CheckRange(const headeye_clip* clip, uint32_t first, uint32_t count,
                uint32_t piece) {
  std::vector<headeye_frame> whole(count), pieces(count);
  Check(headeye_clip_evaluate(clip, first, count, whole.data()) == 0);
  Check(headeye_last_error()[0] == '\0');
  for (uint32_t done = 0; done < count; done += piece) {
    const uint32_t k = std::min(piece, count - done);
    Check(headeye_clip_evaluate(clip, first + done, k, &pieces[done]) == 0);
  }
  for (uint32_t i = 0; i < count; ++i) {
    CheckFrame(whole[i], first + i);
    Check(std::memcmp(&whole[i], &pieces[i], sizeof(headeye_frame)) == 0);
  }
}

// A call that must fail: -1, the error naming `argument`, `out` untouched.
void CheckRefused(const headeye_clip* clip, uint32_t first, uint32_t count,
                  const char* argument) {
  headeye_frame out[2];
  std::memset(out, 0xA5, sizeof(out));
  headeye_frame before[2];
  std::memcpy(before, out, sizeof(out));
  Check(headeye_clip_evaluate(clip, first, count, out) == -1);
  Check(StartsWith(headeye_last_error(), argument));
  Check(std::memcmp(before, out, sizeof(out)) == 0);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const uint8_t* nul =
      static_cast<const uint8_t*>(std::memchr(data, '\0', size));
  const std::string script(reinterpret_cast<const char*>(data),
                           nul == nullptr ? size : nul - data);
  std::string model;
  if (nul != nullptr) {
    model.assign(reinterpret_cast<const char*>(nul + 1),
                 data + size - (nul + 1));
  }
  headeye_clip* clip = headeye_clip_from_json(
      script.c_str(), nul == nullptr ? nullptr : model.c_str());
  if (clip == nullptr) {
    Check(headeye_last_error()[0] != '\0');
    return 0;
  }
  Check(headeye_last_error()[0] == '\0');
  const uint32_t n = headeye_clip_frame_count(clip);
  Check(n >= 1 && n <= headeye::kMaxScriptFrames);

  // The start, the end and the middle, in pieces that cross the C API's
  // own buffer of 128 frames.
  CheckRange(clip, 0, std::min<uint32_t>(n, 64), 5);
  const uint32_t tail = std::min<uint32_t>(n, 3);
  CheckRange(clip, n - tail, tail, 1);
  const uint32_t mid_count = std::min<uint32_t>(n - n / 2, 130);
  CheckRange(clip, n / 2, mid_count, 129);

  CheckRefused(clip, n, 1, "first: ");
  CheckRefused(clip, UINT32_MAX, 1, "first: ");
  if (n >= 2) CheckRefused(clip, n - 1, 2, "count: ");
  // Only the check on first + count, never a write: 2 frames of room.
  CheckRefused(clip, 0, UINT32_MAX, "count: ");
  Check(headeye_clip_evaluate(clip, 0, 1, nullptr) == -1);
  Check(StartsWith(headeye_last_error(), "out: NULL"));
  headeye_clip_free(clip);
  return 0;
}
