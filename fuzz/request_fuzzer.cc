// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// What headeye-server does with the bytes of a request, end to end without
// the network: parse as headeye.v1.GazeRequest, validate (RequestFromProto),
// plan (MakeGazePlan), check start_frame, then evaluate the frames served
// (at most kMaxFrames per input, plus the last one) and convert each to the
// wire and back. Besides the sanitizers' checks, it traps when:
//  - a refused request's status is not INVALID_ARGUMENT naming a field;
//  - CheckStartFrame disagrees with start_frame < N;
//  - a frame has the wrong index, a non-finite value, a gaze that is not
//    head + eye, or does not survive the wire bit for bit;
//  - the plan does not survive the wire: PlanFromProto(PlanToProto(plan))
//    must give the same frames.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "google/protobuf/stubs/logging.h"
#include "headeye/model/frame.h"
#include "headeye/model/plan.h"
#include "headeye/model/request.h"
#include "headeye/v1/headeye.pb.h"
#include "proto/wire.h"
#include "tests/support/same_bits.h"

namespace {

// Frames evaluated per input: the work a 60 s clip at 1000 fps would cost
// is capped so that the fuzzer explores inputs, not long clips.
constexpr uint32_t kMaxFrames = 2048;

using headeye::testing::SameBits;
using headeye::testing::SameFrame;

void Check(bool condition) {
  if (!condition) __builtin_trap();
}

void CheckFrame(const headeye::GazePlan& plan, const headeye::GazePlan& wired,
                uint32_t index) {
  const headeye::Frame frame = headeye::EvaluateFrame(plan, index);
  Check(frame.index == index);
  Check(std::isfinite(frame.time_s) && std::isfinite(frame.head_yaw_deg) &&
        std::isfinite(frame.eye_yaw_deg) && std::isfinite(frame.gaze_yaw_deg));
  Check(SameBits(frame.gaze_yaw_deg, frame.head_yaw_deg + frame.eye_yaw_deg));
  headeye::v1::HeadEyeFrame proto;
  headeye::wire::FrameToProto(frame, &proto);
  const absl::StatusOr<headeye::Frame> back =
      headeye::wire::FrameFromProto(proto);
  Check(back.ok() && SameFrame(*back, frame));
  Check(SameFrame(headeye::EvaluateFrame(wired, index), frame));
}

}  // namespace

// Protobuf logs every string field with invalid UTF-8 it parses; the
// fuzzer makes millions of them.
extern "C" int LLVMFuzzerInitialize(int*, char***) {
  google::protobuf::SetLogHandler(nullptr);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  headeye::v1::GazeRequest proto;
  if (!proto.ParseFromArray(data, static_cast<int>(size))) return 0;
  const absl::StatusOr<headeye::GazeRequest> request =
      headeye::wire::RequestFromProto(proto);
  if (!request.ok()) {
    Check(request.status().code() == absl::StatusCode::kInvalidArgument);
    Check(!headeye::InvalidField(request.status()).empty());
    return 0;
  }
  const absl::StatusOr<headeye::GazePlan> plan =
      headeye::MakeGazePlan(*request);
  // A request that validates always plans with the built-in tables.
  Check(plan.ok());
  Check(plan->frame_count >= 1);
  const uint32_t start = proto.start_frame();
  const absl::Status start_ok = headeye::CheckStartFrame(*plan, start);
  Check(start_ok.ok() == (start < plan->frame_count));
  if (!start_ok.ok()) {
    Check(start_ok.code() == absl::StatusCode::kOutOfRange);
    return 0;
  }
  headeye::v1::GazePlan plan_proto;
  headeye::wire::PlanToProto(*plan, &plan_proto);
  const absl::StatusOr<headeye::GazePlan> wired =
      headeye::wire::PlanFromProto(plan_proto);
  Check(wired.ok() && wired->frame_count == plan->frame_count);
  const uint32_t end = plan->frame_count - start > kMaxFrames
                           ? start + kMaxFrames
                           : plan->frame_count;
  for (uint32_t i = start; i < end; ++i) CheckFrame(*plan, *wired, i);
  CheckFrame(*plan, *wired, plan->frame_count - 1);
  return 0;
}
