// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// Targets in space over the wire, on the real headeye-server binary: every
// error row of points, paths and the rig (each followed by a good call on
// the same server, naming its field in the headeye-field trailer), and the
// frames of scripts with points and paths equal to the model's to the bit
// for several chunk sizes and start frames.

#include <string>
#include <vector>

#include "gmock/gmock.h"
#include "grpcpp/grpcpp.h"
#include "gtest/gtest.h"
#include "headeye/model/script.h"
#include "headeye/v1/headeye.grpc.pb.h"
#include "proto/wire.h"
#include "server/service.h"
#include "tests/model/script_test_util.h"
#include "tests/server/server_test_util.h"

namespace headeye::testing {
namespace {

using ::testing::HasSubstr;

struct Result {
  std::vector<v1::FrameChunk> chunks;
  grpc::Status status;
  std::string field;
};

Result Read(v1::HeadEyeService::Stub& stub, const v1::GazeScript& script) {
  Result result;
  grpc::ClientContext context;
  context.set_deadline(In(std::chrono::milliseconds(60000)));
  auto reader = stub.SynthesizeScript(&context, script);
  v1::FrameChunk chunk;
  while (reader->Read(&chunk)) result.chunks.push_back(chunk);
  result.status = reader->Finish();
  for (const auto& [key, value] : context.GetServerTrailingMetadata()) {
    if (std::string(key.data(), key.size()) == wire::kFieldMetadataKey) {
      result.field = std::string(value.data(), value.size());
    }
  }
  return result;
}

void SetPoint(v1::Vec3* v, double x, double y, double z) {
  v->set_x_m(x);
  v->set_y_m(y);
  v->set_z_m(z);
}

// NATURAL: an angle, a point, and a path of points.
v1::GazeScript GoodScript() {
  v1::GazeScript s;
  s.set_fps(60);
  s.set_mode(v1::SYNTHESIS_MODE_NATURAL);
  auto* a = s.add_targets();
  a->set_onset_s(0.0);
  a->set_yaw_deg(20);
  auto* b = s.add_targets();
  b->set_onset_s(1.0);
  SetPoint(b->mutable_position(), 0.2, 0.1, 0.5);
  auto* c = s.add_targets();
  c->set_onset_s(2.0);
  auto* k0 = c->add_path();
  SetPoint(k0->mutable_position(), -1.0, 0.1, 2.0);
  auto* k1 = c->add_path();
  k1->set_time_s(1.0);
  SetPoint(k1->mutable_position(), 1.0, 0.1, 2.0);
  return s;
}

struct Row {
  const char* name;
  void (*edit)(v1::GazeScript*);
  const char* field;
  const char* message;
};

const Row kRows[] = {
    {"PositionAndAngle",
     [](v1::GazeScript* s) { s->mutable_targets(1)->set_yaw_deg(3); },
     "targets[1].position", "must be 0 with a position"},
    {"PathAndAngle",
     [](v1::GazeScript* s) { s->mutable_targets(2)->set_pitch_deg(3); },
     "targets[2].path", "must be unset with a path"},
    {"PathAndPosition",
     [](v1::GazeScript* s) {
       SetPoint(s->mutable_targets(2)->mutable_position(), 0, 0, 1);
     },
     "targets[2].path", "must be unset with a path"},
    {"PointTooNear",
     [](v1::GazeScript* s) {
       SetPoint(s->mutable_targets(1)->mutable_position(), 0, 0.1, 0.2);
     },
     "targets[1].position", "at least 0.15 metres"},
    {"PointOutsideTheRanges",
     [](v1::GazeScript* s) {
       SetPoint(s->mutable_targets(1)->mutable_position(), 0, 0.1, -2);
     },
     "targets[1].position", "within yaw [-90, 90] and pitch [-60, 60]"},
    {"PathInGazeLocked",
     [](v1::GazeScript* s) { s->set_mode(v1::SYNTHESIS_MODE_GAZE_LOCKED); },
     "targets[2].path", "needs mode NATURAL"},
    {"PathInPaper",
     [](v1::GazeScript* s) { s->set_mode(v1::SYNTHESIS_MODE_PAPER); },
     "targets[2].path", "needs mode NATURAL"},
    {"PathNotFromZero",
     [](v1::GazeScript* s) {
       s->mutable_targets(2)->mutable_path(0)->set_time_s(0.5);
     },
     "targets[2].path[0].time_s", "must be 0"},
    {"PathNotIncreasing",
     [](v1::GazeScript* s) {
       s->mutable_targets(2)->mutable_path(1)->set_time_s(0);
     },
     "targets[2].path[1].time_s", "strictly increasing"},
    {"PathPastAnHour",
     [](v1::GazeScript* s) {
       s->mutable_targets(2)->mutable_path(1)->set_time_s(3601);
     },
     "targets[2].path[1].time_s", "[0, 3600] seconds"},
    {"PathMixedKinds",
     [](v1::GazeScript* s) {
       auto* key = s->mutable_targets(2)->mutable_path(1);
       key->clear_position();
       key->set_yaw_deg(10);
     },
     "targets[2].path", "one kind"},
    {"PathTooManyKeys",
     [](v1::GazeScript* s) {
       auto* t = s->mutable_targets(2);
       t->clear_path();
       for (int j = 0; j <= 10000; ++j) {
         auto* key = t->add_path();
         key->set_time_s(j * 0.01);
         key->set_yaw_deg(1);
       }
     },
     "targets[2].path", "0 to 10000 keys"},
    {"InterocularOutOfRange",
     [](v1::GazeScript* s) { s->mutable_rig()->set_interocular_m(0.09); },
     "rig.interocular_m", "[0.04, 0.08] metres"},
    {"EyeMidpointOutOfRange",
     [](v1::GazeScript* s) {
       SetPoint(s->mutable_rig()->mutable_eye_midpoint(), 0, 0.1, 0.7);
     },
     "rig.eye_midpoint.z_m", "[-0.5, 0.5] metres"},
};

class SpaceErrorTest : public SharedServerTest,
                       public ::testing::WithParamInterface<Row> {};

TEST_P(SpaceErrorTest, RefusedNamingTheFieldThenAGoodCallServes) {
  const Row& row = GetParam();
  auto stub = server_->NewStub();
  v1::GazeScript bad = GoodScript();
  row.edit(&bad);
  const Result refused = Read(*stub, bad);
  EXPECT_EQ(refused.status.error_code(), grpc::INVALID_ARGUMENT)
      << refused.status.error_message();
  EXPECT_THAT(refused.status.error_message(), HasSubstr(row.message));
  EXPECT_THAT(refused.status.error_message(), HasSubstr(row.field));
  EXPECT_EQ(refused.field, row.field);
  EXPECT_TRUE(refused.chunks.empty());
  const Result good = Read(*stub, GoodScript());
  ASSERT_TRUE(good.status.ok()) << good.status.error_message();
  EXPECT_FALSE(good.chunks.empty());
}

INSTANTIATE_TEST_SUITE_P(Rows, SpaceErrorTest, ::testing::ValuesIn(kRows),
                         [](const ::testing::TestParamInfo<Row>& info) {
                           return std::string(info.param.name);
                         });

// More than 100000 keys in a script is a request of about 2 MB, past the
// default --max_receive_message_bytes (512 KiB, refused before the model
// sees it): on a server that takes 4 MiB it is the model's refusal.
TEST(SpaceLimitsTest, ScriptKeysOverTheCapOnALargerServer) {
  ServerProcess server;
  ASSERT_TRUE(server.Start({"--max_receive_message_bytes=4194304"}));
  auto stub = server.NewStub();
  v1::GazeScript bad = GoodScript();
  for (int k = 0; k < 10; ++k) {
    auto* t = bad.add_targets();
    t->set_onset_s(4.0 + k);
    for (int j = 0; j < 10000; ++j) {
      auto* key = t->add_path();
      key->set_time_s(j * 0.01);
      key->set_yaw_deg(1);
    }
  }
  const Result refused = Read(*stub, bad);
  EXPECT_EQ(refused.status.error_code(), grpc::INVALID_ARGUMENT)
      << refused.status.error_message();
  EXPECT_THAT(refused.status.error_message(),
              HasSubstr("at most 100000 keys in all"));
  EXPECT_EQ(refused.field, "targets[12].path");
  EXPECT_TRUE(Read(*stub, GoodScript()).status.ok());
}

// The model's frames to the bit, with their per-eye and target fields, in
// any chunking and from any start frame.
TEST_F(SharedServerTest, PointsAndPathsAreTheModelsFrames) {
  auto stub = server_->NewStub();
  const absl::StatusOr<GazeScript> script =
      wire::ScriptFromProto(GoodScript(), DefaultModelTables());
  ASSERT_TRUE(script.ok()) << script.status();
  const ScriptPlan plan = ScriptPlanOf(*script);
  bool converged = false;
  for (uint32_t per_chunk : {1u, 13u, 0u}) {
    for (uint32_t start : {0u, 70u, plan.frame_count - 1}) {
      v1::GazeScript request = GoodScript();
      request.set_start_frame(start);
      request.set_frames_per_chunk(per_chunk);
      const Result got = Read(*stub, request);
      ASSERT_TRUE(got.status.ok()) << got.status.error_message();
      uint32_t next = start;
      v1::HeadEyeFrame want;
      for (const v1::FrameChunk& chunk : got.chunks) {
        for (const v1::HeadEyeFrame& frame : chunk.frames()) {
          want.Clear();
          wire::FrameToProto(EvaluateScriptFrame(plan, next), &want);
          ASSERT_EQ(frame.SerializeAsString(), want.SerializeAsString())
              << "frame " << next;
          converged =
              converged ||
              frame.left_eye_yaw_deg() - frame.right_eye_yaw_deg() < -5.0;
          ++next;
        }
      }
      EXPECT_EQ(next, plan.frame_count);
    }
  }
  EXPECT_TRUE(converged);  // The near point's vergence reached the wire.
}

}  // namespace
}  // namespace headeye::testing
