// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// Unit tests of the pieces between the wire and the model: conversions,
// the status mapping, server options, the shared flag-name rewriting.

#include "proto/wire.h"

#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "absl/strings/cord.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "headeye/model/frame.h"
#include "headeye/model/plan.h"
#include "headeye/model/script.h"
#include "tests/support/tolerance.h"

namespace headeye {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

TEST(WireTest, ModeFromProtoServesUnspecifiedAsGazeLockedAndPassesUnknownOn) {
  EXPECT_EQ(wire::ModeFromProto(v1::SYNTHESIS_MODE_UNSPECIFIED),
            SynthesisMode::kGazeLocked);
  EXPECT_EQ(wire::ModeFromProto(v1::SYNTHESIS_MODE_GAZE_LOCKED),
            SynthesisMode::kGazeLocked);
  EXPECT_EQ(wire::ModeFromProto(v1::SYNTHESIS_MODE_PAPER),
            SynthesisMode::kPaper);
  EXPECT_EQ(wire::ModeFromProto(v1::SYNTHESIS_MODE_NATURAL),
            SynthesisMode::kNatural);
  for (SynthesisMode mode : {SynthesisMode::kGazeLocked, SynthesisMode::kPaper,
                             SynthesisMode::kNatural}) {
    EXPECT_EQ(wire::ModeFromProto(wire::ModeToProto(mode)), mode);
  }
  // Any other number is no mode: the model refuses it naming "mode", and
  // the wire words the refusal with the number sent.
  for (int bad : {4, -1, 42, std::numeric_limits<int>::max(),
                  std::numeric_limits<int>::min()}) {
    SCOPED_TRACE(bad);
    GazeRequest request;
    request.angle_deg = 10;
    request.display_time_s = 1;
    request.fps = 30;
    request.mode = wire::ModeFromProto(bad);
    const absl::Status refused = ValidateGazeRequest(request);
    ASSERT_EQ(InvalidField(refused), "mode");
    const absl::Status worded = wire::InWireTerms(refused, bad);
    EXPECT_EQ(worded.code(), absl::StatusCode::kInvalidArgument);
    EXPECT_EQ(worded, wire::ModeError(bad));
    EXPECT_THAT(std::string(worded.message()),
                HasSubstr("mode must be SYNTHESIS_MODE_UNSPECIFIED (0, served "
                          "as GAZE_LOCKED)"));
    EXPECT_THAT(std::string(worded.message()),
                HasSubstr("; got " + std::to_string(bad)));
    EXPECT_EQ(InvalidField(worded), "mode");
  }
}

TEST(WireTest, InWireTermsKeepsEveryOtherStatus) {
  EXPECT_TRUE(wire::InWireTerms(absl::OkStatus(), 42).ok());
  absl::Status angle = absl::InvalidArgumentError("angle_deg must be ...");
  angle.SetPayload(kFieldPayloadUrl, absl::Cord("angle_deg"));
  EXPECT_EQ(wire::InWireTerms(angle, 42), angle);
  const absl::Status plain = absl::NotFoundError("no model");
  EXPECT_EQ(wire::InWireTerms(plain, 7), plain);
}

// The conversions check nothing: every value crosses as it is, bit for bit,
// for the model to refuse when the clip is made.
TEST(WireTest, ToModelIsTotal) {
  v1::GazeRequest request;
  request.set_angle_deg(std::numeric_limits<double>::quiet_NaN());
  request.set_display_time_s(-0.0);
  request.set_fps(1e300);
  request.set_mode(static_cast<v1::SynthesisMode>(77));
  const GazeRequest model = wire::ToModel(request);
  EXPECT_TRUE(std::isnan(model.angle_deg));
  EXPECT_TRUE(std::signbit(model.display_time_s));
  EXPECT_EQ(model.fps, 1e300);
  EXPECT_EQ(model.mode, wire::ModeFromProto(77));

  v1::GazeScript script;
  for (int k = 0; k < 3; ++k) {
    v1::GazeTarget* t = script.add_targets();
    t->set_onset_s(3.0 - k);  // Decreasing: the model's to refuse.
    t->set_yaw_deg(-500.0 * k);
    t->set_pitch_deg(std::numeric_limits<double>::infinity());
    t->set_display_time_s(-1);
  }
  script.mutable_start()->set_eye_yaw_deg(80);
  script.set_fps(-3);
  script.set_mode(static_cast<v1::SynthesisMode>(-5));
  script.set_end_time_s(1e9);
  script.set_blinks(true);
  script.set_seed(99);
  const GazeScript converted = wire::ToModel(script);
  ASSERT_EQ(converted.targets.size(), 3u);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(converted.targets[k].onset_s, 3.0 - k);
    EXPECT_EQ(converted.targets[k].yaw_deg, -500.0 * k);
    EXPECT_EQ(converted.targets[k].pitch_deg,
              std::numeric_limits<double>::infinity());
    EXPECT_EQ(converted.targets[k].display_time_s, -1);
  }
  EXPECT_EQ(converted.start.eye_yaw_deg, 80);
  EXPECT_EQ(converted.fps, -3);
  EXPECT_EQ(converted.mode, wire::ModeFromProto(-5));
  EXPECT_EQ(converted.end_time_s, 1e9);
  EXPECT_TRUE(converted.blinks);
  EXPECT_EQ(converted.seed, 99u);
}

TEST(WireTest, RequestFromProtoChecksNumbersBeforeMode) {
  v1::GazeRequest proto;
  proto.set_angle_deg(120);
  proto.set_display_time_s(1);
  proto.set_fps(30);
  proto.set_mode(static_cast<v1::SynthesisMode>(9));
  EXPECT_EQ(InvalidField(wire::RequestFromProto(proto).status()), "angle_deg");
  proto.set_angle_deg(12);
  EXPECT_EQ(InvalidField(wire::RequestFromProto(proto).status()), "mode");
  proto.set_mode(v1::SYNTHESIS_MODE_PAPER);
  absl::StatusOr<GazeRequest> request = wire::RequestFromProto(proto);
  ASSERT_TRUE(request.ok());
  EXPECT_EQ(request->angle_deg, 12);
  EXPECT_EQ(request->mode, SynthesisMode::kPaper);
}

TEST(WireTest, RequestRoundTrip) {
  GazeRequest request;
  request.angle_deg = -33.25;
  request.display_time_s = 0.75;
  request.fps = 29.97;
  request.mode = SynthesisMode::kPaper;
  const v1::GazeRequest proto = wire::RequestToProto(request, 17);
  EXPECT_EQ(proto.start_frame(), 17u);
  absl::StatusOr<GazeRequest> back = wire::RequestFromProto(proto);
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(back->angle_deg, request.angle_deg);
  EXPECT_EQ(back->display_time_s, request.display_time_s);
  EXPECT_EQ(back->fps, request.fps);
  EXPECT_EQ(back->mode, request.mode);
}

// GazeRequest.model: "" on the wire is the built-in "paper"; any other
// name travels as is (names are case-sensitive).
TEST(WireTest, ModelNameBothWays) {
  GazeRequest request;
  request.angle_deg = 10;
  request.display_time_s = 1;
  request.fps = 30;
  const v1::GazeRequest unnamed = wire::RequestToProto(request, 0);
  EXPECT_EQ(unnamed.model(), "");
  EXPECT_EQ(wire::ModelFromProto(unnamed), "paper");
  const v1::GazeRequest named = wire::RequestToProto(request, 3, "Studio");
  EXPECT_EQ(named.model(), "Studio");
  EXPECT_EQ(named.start_frame(), 3u);
  EXPECT_EQ(wire::ModelFromProto(named), "Studio");
  EXPECT_EQ(wire::RequestToProto(request, 3, "").model(), "");
}

TEST(WireTest, FramesRoundTripExactlyWithEveryPhase) {
  GazeRequest request;
  request.angle_deg = 55;
  request.display_time_s = 2;
  request.fps = 60;
  for (SynthesisMode mode : {SynthesisMode::kGazeLocked, SynthesisMode::kPaper,
                             SynthesisMode::kNatural}) {
    request.mode = mode;
    absl::StatusOr<GazePlan> plan = MakeGazePlan(request);
    ASSERT_TRUE(plan.ok());
    std::vector<bool> eye_seen(4), head_seen(3);
    for (uint32_t i = 0; i < plan->frame_count; ++i) {
      const Frame frame = EvaluateFrame(*plan, i);
      v1::HeadEyeFrame proto;
      wire::FrameToProto(frame, &proto);
      EXPECT_NE(proto.eye_phase(), v1::EYE_PHASE_UNSPECIFIED);
      EXPECT_NE(proto.head_phase(), v1::HEAD_PHASE_UNSPECIFIED);
      absl::StatusOr<Frame> back = wire::FrameFromProto(proto);
      ASSERT_TRUE(back.ok());
      ASSERT_TRUE(testing::FramesNear(*back, frame, 0.0));
      eye_seen[static_cast<int>(frame.eye_phase)] = true;
      head_seen[static_cast<int>(frame.head_phase)] = true;
    }
    EXPECT_THAT(eye_seen, ElementsAre(true, true, true, true));
    EXPECT_THAT(head_seen, ElementsAre(true, true, true));
  }
  // The proto numbers are the contract's.
  v1::HeadEyeFrame proto;
  Frame frame;
  frame.eye_phase = EyePhase::kVor;
  frame.head_phase = HeadPhase::kHold;
  wire::FrameToProto(frame, &proto);
  EXPECT_EQ(static_cast<int>(proto.eye_phase()), 3);
  EXPECT_EQ(static_cast<int>(proto.head_phase()), 3);
}

TEST(WireTest, FrameFromProtoRejectsPhasesTheServerNeverSends) {
  v1::HeadEyeFrame proto;
  proto.set_index(4);
  proto.set_eye_phase(v1::EYE_PHASE_UNSPECIFIED);
  proto.set_head_phase(v1::HEAD_PHASE_HOLD);
  EXPECT_EQ(wire::FrameFromProto(proto).status().code(),
            absl::StatusCode::kDataLoss);
  proto.set_eye_phase(v1::EYE_PHASE_SACCADE);
  proto.set_head_phase(static_cast<v1::HeadPhase>(9));
  EXPECT_THAT(std::string(wire::FrameFromProto(proto).status().message()),
              HasSubstr("head_phase 9"));
}

TEST(WireTest, PlanRoundTripGivesTheModelsPlan) {
  GazeRequest request;
  request.angle_deg = -48;
  request.display_time_s = 2.5;
  request.fps = 24;
  for (SynthesisMode mode : {SynthesisMode::kGazeLocked, SynthesisMode::kPaper,
                             SynthesisMode::kNatural}) {
    request.mode = mode;
    absl::StatusOr<GazePlan> plan = MakeGazePlan(request);
    ASSERT_TRUE(plan.ok());
    v1::GazePlan proto;
    wire::PlanToProto(*plan, &proto);
    EXPECT_TRUE(proto.display_time_clamped());
    EXPECT_FALSE(proto.eye_latency().has_shape());
    EXPECT_TRUE(proto.eye_saccade().has_shape());
    absl::StatusOr<GazePlan> back = wire::PlanFromProto(proto);
    ASSERT_TRUE(back.ok());
    // Frames sampled from the reconstructed plan are the model's, bit for
    // bit: nothing the frames depend on was lost.
    for (uint32_t i = 0; i < plan->frame_count; ++i) {
      ASSERT_TRUE(testing::FramesNear(EvaluateFrame(*back, i),
                                      EvaluateFrame(*plan, i), 0.0));
    }
    EXPECT_EQ(back->sign, plan->sign);
    EXPECT_EQ(back->abs_angle_deg, plan->abs_angle_deg);
    EXPECT_EQ(back->eye_latency.shape.b, plan->eye_latency.shape.b);
    for (int p = 0; p < kParameterCount; ++p) {
      EXPECT_EQ(back->parameters.*kParameterMembers<double>[p],
                plan -> parameters.*kParameterMembers<double>[p])
          << kParameterNames[p];
    }
  }
  v1::GazePlan unspecified;
  EXPECT_EQ(wire::PlanFromProto(unspecified).status().code(),
            absl::StatusCode::kDataLoss);
}

TEST(WireTest, ToGrpcStatusKeepsEveryCodeAndTheMessage) {
  EXPECT_TRUE(wire::ToGrpcStatus(absl::OkStatus()).ok());
  for (int code = 1; code <= 16; ++code) {
    const absl::Status status(static_cast<absl::StatusCode>(code), "why");
    const grpc::Status wire_status = wire::ToGrpcStatus(status);
    EXPECT_EQ(static_cast<int>(wire_status.error_code()), code);
    EXPECT_EQ(wire_status.error_message(), "why");
    EXPECT_EQ(absl::StatusCodeToString(status.code()),
              std::string(absl::StatusCodeToString(
                  static_cast<absl::StatusCode>(wire_status.error_code()))));
  }
  // Spot checks against gRPC's own names.
  EXPECT_EQ(wire::ToGrpcStatus(absl::InvalidArgumentError("x")).error_code(),
            grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(wire::ToGrpcStatus(absl::OutOfRangeError("x")).error_code(),
            grpc::StatusCode::OUT_OF_RANGE);
  EXPECT_EQ(wire::ToGrpcStatus(absl::UnavailableError("x")).error_code(),
            grpc::StatusCode::UNAVAILABLE);
}

TEST(WireTest, FromGrpcStatusRestoresTheFieldPayload) {
  std::multimap<grpc::string_ref, grpc::string_ref> trailers;
  const std::string key = wire::kFieldMetadataKey, value = "start_frame";
  trailers.emplace(grpc::string_ref(key), grpc::string_ref(value));
  const absl::Status status = wire::FromGrpcStatus(
      grpc::Status(grpc::StatusCode::OUT_OF_RANGE, "N = 121"), trailers);
  EXPECT_EQ(status.code(), absl::StatusCode::kOutOfRange);
  EXPECT_EQ(status.message(), "N = 121");
  EXPECT_EQ(InvalidField(status), "start_frame");
  EXPECT_TRUE(wire::FromGrpcStatus(grpc::Status::OK, trailers).ok());
  EXPECT_EQ(InvalidField(wire::FromGrpcStatus(
                grpc::Status(grpc::StatusCode::UNAVAILABLE, "down"), {})),
            "");
}

// --- Gaze scripts and frame fields 8-12 --------------------------------------

uint64_t Bits(double x) {
  uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

TEST(WireScriptTest, FrameFields8To12CrossBothWaysBitForBit) {
  Frame frame;
  frame.index = 77;
  frame.time_s = 1.2833333333333332;
  frame.head_yaw_deg = -12.000000000000002;
  frame.eye_yaw_deg = 3.5e-17;
  frame.gaze_yaw_deg = -11.999999999999998;
  frame.eye_phase = EyePhase::kVor;
  frame.head_phase = HeadPhase::kMovement;
  frame.head_pitch_deg = -0.0;  // Sign of zero kept.
  frame.eye_pitch_deg = 17.123456789012345;
  frame.gaze_pitch_deg = 17.123456789012346;
  frame.eyelid_closure = 0.30000000000000004;
  frame.target_index = 9999;
  v1::HeadEyeFrame proto;
  wire::FrameToProto(frame, &proto);
  EXPECT_EQ(proto.target_index(), 9999u);
  EXPECT_EQ(Bits(proto.eyelid_closure()), Bits(0.30000000000000004));
  v1::HeadEyeFrame parsed;
  ASSERT_TRUE(parsed.ParseFromString(proto.SerializeAsString()));
  absl::StatusOr<Frame> back = wire::FrameFromProto(parsed);
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_EQ(back->index, 77u);
  EXPECT_EQ(Bits(back->head_pitch_deg), Bits(-0.0));
  EXPECT_EQ(Bits(back->eye_pitch_deg), Bits(frame.eye_pitch_deg));
  EXPECT_EQ(Bits(back->gaze_pitch_deg), Bits(frame.gaze_pitch_deg));
  EXPECT_EQ(Bits(back->eyelid_closure), Bits(frame.eyelid_closure));
  EXPECT_EQ(back->target_index, 9999u);
  EXPECT_EQ(Bits(back->eye_yaw_deg), Bits(3.5e-17));
}

// A single shift's frame leaves the script's fields 8-12 at 0 and sends,
// of the per-eye and target fields, only both eyes' yaw (equal to the eye's,
// its target at infinity) and the target's yaw: nothing else on the wire.
TEST(WireScriptTest, YawOnlyFrameSendsOnlyItsYawFields) {
  GazeRequest request;
  request.angle_deg = 40;
  request.display_time_s = 1;
  request.fps = 60;
  absl::StatusOr<GazePlan> plan = MakeGazePlan(request);
  ASSERT_TRUE(plan.ok());
  v1::HeadEyeFrame proto;
  wire::FrameToProto(EvaluateFrame(*plan, 20), &proto);
  v1::HeadEyeFrame expected;
  expected.set_index(proto.index());
  expected.set_time_s(proto.time_s());
  expected.set_head_yaw_deg(proto.head_yaw_deg());
  expected.set_eye_yaw_deg(proto.eye_yaw_deg());
  expected.set_gaze_yaw_deg(proto.gaze_yaw_deg());
  expected.set_eye_phase(proto.eye_phase());
  expected.set_head_phase(proto.head_phase());
  expected.set_left_eye_yaw_deg(proto.eye_yaw_deg());
  expected.set_right_eye_yaw_deg(proto.eye_yaw_deg());
  expected.set_target_yaw_deg(40.0);
  EXPECT_NE(proto.eye_yaw_deg(), 0.0);
  EXPECT_EQ(proto.SerializeAsString(), expected.SerializeAsString());
}

GazeScript SampleScript() {
  GazeScript script;
  script.targets = {{0.25, 30.5, -12.25, 0.0}, {1.5, -44.0, 33.0, 0.75}};
  script.start = {5.0, -3.0, 10.0, -2.5};
  script.fps = 29.97;
  script.mode = SynthesisMode::kNatural;
  script.end_time_s = 4.0;
  script.blinks = true;
  script.seed = 0xFFFFFFFFFFFFFFFFull;
  return script;
}

TEST(WireScriptTest, ScriptRoundTripsEveryField) {
  const GazeScript script = SampleScript();
  const v1::GazeScript proto = wire::ScriptToProto(script, 12, 7, "paper");
  EXPECT_EQ(proto.targets_size(), 2);
  EXPECT_EQ(proto.start_frame(), 12u);
  EXPECT_EQ(proto.frames_per_chunk(), 7u);
  EXPECT_EQ(proto.model(), "paper");
  EXPECT_EQ(proto.seed(), 0xFFFFFFFFFFFFFFFFull);
  EXPECT_EQ(proto.mode(), v1::SYNTHESIS_MODE_NATURAL);
  absl::StatusOr<GazeScript> back =
      wire::ScriptFromProto(proto, DefaultModelTables());
  ASSERT_TRUE(back.ok()) << back.status();
  ASSERT_EQ(back->targets.size(), 2u);
  for (size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(back->targets[k].onset_s, script.targets[k].onset_s);
    EXPECT_EQ(back->targets[k].yaw_deg, script.targets[k].yaw_deg);
    EXPECT_EQ(back->targets[k].pitch_deg, script.targets[k].pitch_deg);
    EXPECT_EQ(back->targets[k].display_time_s,
              script.targets[k].display_time_s);
  }
  EXPECT_EQ(back->start.head_yaw_deg, 5.0);
  EXPECT_EQ(back->start.head_pitch_deg, -3.0);
  EXPECT_EQ(back->start.eye_yaw_deg, 10.0);
  EXPECT_EQ(back->start.eye_pitch_deg, -2.5);
  EXPECT_EQ(back->fps, 29.97);
  EXPECT_EQ(back->mode, SynthesisMode::kNatural);
  EXPECT_EQ(back->end_time_s, 4.0);
  EXPECT_TRUE(back->blinks);
  EXPECT_EQ(back->seed, 0xFFFFFFFFFFFFFFFFull);
}

TEST(WireScriptTest, UnsetStartAndModeAreRestAndGazeLocked) {
  v1::GazeScript proto;
  proto.add_targets()->set_yaw_deg(20);
  proto.set_fps(60);
  absl::StatusOr<GazeScript> script =
      wire::ScriptFromProto(proto, DefaultModelTables());
  ASSERT_TRUE(script.ok()) << script.status();
  EXPECT_EQ(script->mode, SynthesisMode::kGazeLocked);
  EXPECT_EQ(script->start.eye_yaw_deg, 0.0);
  EXPECT_FALSE(script->blinks);
}

// The model's order holds across the wire: fields before the mode are named
// first even when the mode is unknown; after it, the mode is.
TEST(WireScriptTest, UnknownModeIsReportedWhereTheModelChecksTheMode) {
  v1::GazeScript proto = wire::ScriptToProto(SampleScript(), 0);
  proto.set_mode(static_cast<v1::SynthesisMode>(42));
  proto.set_end_time_s(-5);  // Checked after the mode.
  absl::StatusOr<GazeScript> script =
      wire::ScriptFromProto(proto, DefaultModelTables());
  EXPECT_EQ(InvalidField(script.status()), "mode");
  proto.set_fps(0);  // Checked before the mode.
  script = wire::ScriptFromProto(proto, DefaultModelTables());
  EXPECT_EQ(InvalidField(script.status()), "fps");
  proto.set_fps(30);
  proto.mutable_targets(1)->set_pitch_deg(-70);
  script = wire::ScriptFromProto(proto, DefaultModelTables());
  EXPECT_EQ(InvalidField(script.status()), "targets[1].pitch_deg");
}

TEST(WireScriptTest, FramesPerChunkRange) {
  EXPECT_TRUE(wire::CheckFramesPerChunk(0).ok());
  EXPECT_TRUE(wire::CheckFramesPerChunk(1).ok());
  EXPECT_TRUE(wire::CheckFramesPerChunk(4096).ok());
  const absl::Status over = wire::CheckFramesPerChunk(4097);
  EXPECT_EQ(over.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(InvalidField(over), "frames_per_chunk");
  EXPECT_THAT(over.message(), HasSubstr("[1, 4096]"));
  v1::GazeScript proto = wire::ScriptToProto(SampleScript(), 0, 5000);
  EXPECT_EQ(
      InvalidField(wire::ScriptFromProto(proto, DefaultModelTables()).status()),
      "frames_per_chunk");
}

TEST(WireScriptTest, ChunkHoldsTheFramesInOrder) {
  absl::StatusOr<ScriptPlan> plan = MakeScriptPlan(SampleScript());
  ASSERT_TRUE(plan.ok());
  std::vector<Frame> frames(5);
  EvaluateScriptFrames(*plan, 40, absl::MakeSpan(frames));
  v1::FrameChunk chunk;
  chunk.add_frames()->set_index(999);  // Cleared first.
  wire::FramesToChunk(frames, &chunk);
  ASSERT_EQ(chunk.frames_size(), 5);
  for (int i = 0; i < 5; ++i) {
    absl::StatusOr<Frame> f = wire::FrameFromProto(chunk.frames(i));
    ASSERT_TRUE(f.ok());
    EXPECT_EQ(f->index, 40u + i);
    EXPECT_EQ(Bits(f->gaze_pitch_deg), Bits(frames[i].gaze_pitch_deg));
    EXPECT_EQ(Bits(f->eyelid_closure), Bits(frames[i].eyelid_closure));
    EXPECT_EQ(f->target_index, frames[i].target_index);
  }
}

}  // namespace
}  // namespace headeye
