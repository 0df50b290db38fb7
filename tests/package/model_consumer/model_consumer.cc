// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// headeye_model_consumer: an engine that links headeye::model alone (no
// gRPC, protobuf or OpenSSL). It makes the paper's case as a Clip, checks
// its frame count and final gaze, checks that frames evaluated in chunks
// equal frames evaluated one by one, and that a bad request is refused
// naming its field. Prints "frames N gaze_end G" and exits 0 only if all of
// it held.

#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "headeye/model/clip.h"
#include "headeye/model/frame.h"
#include "headeye/model/request.h"
#include "headeye/model/script.h"

namespace {

int Fail(const std::string& what) {
  std::fprintf(stderr, "headeye_model_consumer: %s\n", what.c_str());
  return 1;
}

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

}  // namespace

int main() {
  headeye::GazeRequest request;
  request.angle_deg = 55;
  request.display_time_s = 2.0;
  request.fps = 60;
  request.mode = headeye::SynthesisMode::kPaper;

  absl::StatusOr<headeye::Clip> clip =
      headeye::Clip::Make(headeye::SingleShift(request));
  if (!clip.ok()) return Fail(clip.status().ToString());
  // 55 deg shown for 2.0 s at 60 fps: N = 121 frames.
  if (clip->frame_count() != 121) return Fail("frame count");
  std::vector<headeye::Frame> frames(clip->frame_count());
  clip->Evaluate(0, absl::MakeSpan(frames));
  // The paper's figure 9 ends at 54.12 deg, short of the target.
  const double gaze_end = frames.back().gaze_yaw_deg;
  if (std::abs(gaze_end - 54.12) > 1e-9) return Fail("final gaze");
  for (uint32_t i = 0; i < frames.size(); i += 7) {
    const headeye::Frame one = clip->EvaluateFrame(i);
    if (!SameBits(one.head_yaw_deg, frames[i].head_yaw_deg) ||
        !SameBits(one.eye_yaw_deg, frames[i].eye_yaw_deg) ||
        !SameBits(one.gaze_yaw_deg, frames[i].gaze_yaw_deg)) {
      return Fail("frame " + std::to_string(i) + " differs by chunking");
    }
  }

  headeye::GazeRequest bad = request;
  bad.fps = 0;
  absl::StatusOr<headeye::Clip> refused =
      headeye::Clip::Make(headeye::SingleShift(bad));
  if (refused.ok() ||
      refused.status().message().find("fps") == std::string::npos) {
    return Fail("fps = 0 was not refused naming fps");
  }
  std::printf("frames %u gaze_end %.2f\n", clip->frame_count(), gaze_end);
  return 0;
}
