// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// ExpandBehaviour and SynthesizeBehaviour on the real headeye-server binary
// over a free loopback port: the behaviour error table over the wire
// (each refusal naming its field in the message and the trailing metadata,
// a good call after it), the script ExpandBehaviour returns equal to the
// behaviour library's, and SynthesizeBehaviour's chunks equal, byte for
// byte, to SynthesizeScript's of that script, for several chunkings and
// start frames.

#include <chrono>
#include <limits>
#include <string>
#include <vector>

#include "gmock/gmock.h"
#include "grpcpp/grpcpp.h"
#include "gtest/gtest.h"
#include "headeye/behaviour/behaviour.h"
#include "headeye/v1/headeye.grpc.pb.h"
#include "proto/behaviour_wire.h"
#include "proto/wire.h"
#include "tests/server/server_test_util.h"
#include "tests/support/programs.h"

namespace headeye::testing {
namespace {

using ::testing::HasSubstr;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Call {
  std::vector<v1::FrameChunk> chunks;
  v1::GazeScript script;
  grpc::Status status;
  std::string field;
};

std::string FieldOf(const grpc::ClientContext& context) {
  for (const auto& [key, value] : context.GetServerTrailingMetadata()) {
    if (std::string(key.data(), key.size()) == wire::kFieldMetadataKey) {
      return std::string(value.data(), value.size());
    }
  }
  return "";
}

template <typename Request>
Call Stream(v1::HeadEyeService::Stub& stub, const Request& request) {
  Call call;
  grpc::ClientContext context;
  context.set_deadline(In(std::chrono::milliseconds(60000)));
  std::unique_ptr<grpc::ClientReader<v1::FrameChunk>> reader;
  if constexpr (std::is_same_v<Request, v1::GazeScript>) {
    reader = stub.SynthesizeScript(&context, request);
  } else {
    reader = stub.SynthesizeBehaviour(&context, request);
  }
  v1::FrameChunk chunk;
  while (reader->Read(&chunk)) call.chunks.push_back(chunk);
  call.status = reader->Finish();
  call.field = FieldOf(context);
  return call;
}

Call Expand(v1::HeadEyeService::Stub& stub, const v1::BehaviourRequest& r) {
  Call call;
  grpc::ClientContext context;
  context.set_deadline(In(std::chrono::milliseconds(30000)));
  call.status = stub.ExpandBehaviour(&context, r, &call.script);
  call.field = FieldOf(context);
  return call;
}

void SetVec(v1::Vec3* v, double x, double y, double z) {
  v->set_x_m(x);
  v->set_y_m(y);
  v->set_z_m(z);
}

// A minute: a conversation of six turns, then idle with three points.
v1::BehaviourRequest Dialogue() {
  v1::BehaviourRequest r;
  v1::GazeScript* s = r.mutable_script();
  s->set_fps(60);
  s->set_mode(v1::SYNTHESIS_MODE_NATURAL);
  s->set_end_time_s(60);
  s->set_blinks(true);
  s->set_seed(12345);
  v1::BehaviourSpan* talk = r.add_spans();
  talk->set_start_s(0);
  talk->set_end_s(40);
  v1::Conversation* c = talk->mutable_conversation();
  SetVec(c->mutable_partner_eyes(), 0.2, 0.12, 1.4);
  const double starts[] = {0, 5.5, 12, 19.5, 26, 33};
  for (int i = 0; i < 6; ++i) {
    v1::Turn* t = c->add_turns();
    t->set_start_s(starts[i]);
    t->set_role(i % 2 == 0 ? v1::ROLE_SPEAKING : v1::ROLE_LISTENING);
  }
  v1::BehaviourSpan* idle = r.add_spans();
  idle->set_start_s(40);
  idle->set_end_s(60);
  const double points[3][4] = {
      {1.0, 0.3, 3.0, 3}, {-0.8, -0.2, 2.0, 2}, {0.1, 0.8, 4.0, 1}};
  for (const auto& p : points) {
    v1::PointOfInterest* poi = idle->mutable_idle()->add_points();
    SetVec(poi->mutable_position(), p[0], p[1], p[2]);
    poi->set_salience(p[3]);
  }
  return r;
}

class BehaviourServiceTest : public SharedServerTest {
 protected:
  void SetUp() override {
    ASSERT_NE(server_, nullptr);
    stub_ = v1::HeadEyeService::NewStub(grpc::CreateChannel(
        server_->target(), grpc::InsecureChannelCredentials()));
  }
  std::unique_ptr<v1::HeadEyeService::Stub> stub_;
};

struct Row {
  const char* name;
  void (*edit)(v1::BehaviourRequest&);
  grpc::StatusCode code;
  const char* field;
};

const Row kRows[] = {
    {"targets given",
     [](v1::BehaviourRequest& r) { r.mutable_script()->add_targets(); },
     grpc::StatusCode::INVALID_ARGUMENT, "script.targets"},
    {"no end",
     [](v1::BehaviourRequest& r) { r.mutable_script()->set_end_time_s(0); },
     grpc::StatusCode::INVALID_ARGUMENT, "script.end_time_s"},
    {"no spans", [](v1::BehaviourRequest& r) { r.clear_spans(); },
     grpc::StatusCode::INVALID_ARGUMENT, "spans"},
    {"overlapping",
     [](v1::BehaviourRequest& r) { r.mutable_spans(1)->set_start_s(39); },
     grpc::StatusCode::INVALID_ARGUMENT, "spans[1].start_s"},
    {"outside the clip",
     [](v1::BehaviourRequest& r) { r.mutable_spans(1)->set_end_s(61); },
     grpc::StatusCode::INVALID_ARGUMENT, "spans[1].end_s"},
    {"no kind",
     [](v1::BehaviourRequest& r) { r.mutable_spans(1)->clear_idle(); },
     grpc::StatusCode::INVALID_ARGUMENT, "spans[1].kind"},
    {"first turn late",
     [](v1::BehaviourRequest& r) {
       r.mutable_spans(0)
           ->mutable_conversation()
           ->mutable_turns(0)
           ->set_start_s(1);
     },
     grpc::StatusCode::INVALID_ARGUMENT,
     "spans[0].conversation.turns[0].start_s"},
    {"role unspecified",
     [](v1::BehaviourRequest& r) {
       r.mutable_spans(0)->mutable_conversation()->mutable_turns(2)->set_role(
           v1::ROLE_UNSPECIFIED);
     },
     grpc::StatusCode::INVALID_ARGUMENT, "spans[0].conversation.turns[2].role"},
    {"partner unset",
     [](v1::BehaviourRequest& r) {
       r.mutable_spans(0)->mutable_conversation()->clear_partner_eyes();
     },
     grpc::StatusCode::INVALID_ARGUMENT, "spans[0].conversation.partner_eyes"},
    {"salience NaN",
     [](v1::BehaviourRequest& r) {
       r.mutable_spans(1)->mutable_idle()->mutable_points(2)->set_salience(
           kNaN);
     },
     grpc::StatusCode::INVALID_ARGUMENT, "spans[1].idle.points[2].salience"},
    {"share out of range",
     [](v1::BehaviourRequest& r) {
       r.mutable_spans(0)->mutable_conversation()->set_speaking_face_share(0.9);
     },
     grpc::StatusCode::INVALID_ARGUMENT,
     "spans[0].conversation.speaking_face_share"},
    {"fps", [](v1::BehaviourRequest& r) { r.mutable_script()->set_fps(0); },
     grpc::StatusCode::INVALID_ARGUMENT, "script.fps"},
    {"mode",
     [](v1::BehaviourRequest& r) {
       r.mutable_script()->set_mode(static_cast<v1::SynthesisMode>(9));
     },
     grpc::StatusCode::INVALID_ARGUMENT, "script.mode"},
    {"model",
     [](v1::BehaviourRequest& r) { r.mutable_script()->set_model("nope"); },
     grpc::StatusCode::NOT_FOUND, "script.model"},
};

TEST_F(BehaviourServiceTest, EveryErrorRowOverTheWire) {
  for (const Row& row : kRows) {
    SCOPED_TRACE(row.name);
    v1::BehaviourRequest r = Dialogue();
    row.edit(r);
    const Call expand = Expand(*stub_, r);
    const Call stream = Stream(*stub_, r);
    for (const Call* call : {&expand, &stream}) {
      EXPECT_EQ(call->status.error_code(), row.code)
          << call->status.error_message();
      EXPECT_EQ(call->field, row.field);
      EXPECT_THAT(
          call->status.error_message(),
          HasSubstr(row.code == grpc::StatusCode::NOT_FOUND ? "nope"
                                                            : row.field));
    }
    EXPECT_TRUE(stream.chunks.empty());
    // The server serves the next call as before.
    EXPECT_TRUE(Expand(*stub_, Dialogue()).status.ok());
  }
  // The stream's own checks, named under script.
  v1::BehaviourRequest r = Dialogue();
  r.mutable_script()->set_frames_per_chunk(5000);
  Call call = Stream(*stub_, r);
  EXPECT_EQ(call.status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(call.field, "script.frames_per_chunk");
  r = Dialogue();
  r.mutable_script()->set_start_frame(3601);
  call = Stream(*stub_, r);
  EXPECT_EQ(call.status.error_code(), grpc::StatusCode::OUT_OF_RANGE);
  EXPECT_EQ(call.field, "script.start_frame");
}

TEST_F(BehaviourServiceTest, ExpandBehaviourIsTheLibrarysScript) {
  const v1::BehaviourRequest r = Dialogue();
  const Call call = Expand(*stub_, r);
  ASSERT_TRUE(call.status.ok()) << call.status.error_message();
  absl::StatusOr<GazeScript> local =
      wire::ExpandBehaviourRequest(r, DefaultModelTables());
  ASSERT_TRUE(local.ok()) << local.status();
  const v1::GazeScript expected = wire::ScriptToProto(*local, 0, 0, "");
  EXPECT_EQ(call.script.SerializeAsString(), expected.SerializeAsString());
  EXPECT_GT(call.script.targets_size(), 20);
  EXPECT_EQ(call.script.seed(), 12345u);
  // The same request again: the same script.
  EXPECT_EQ(Expand(*stub_, r).script.SerializeAsString(),
            call.script.SerializeAsString());
}

TEST_F(BehaviourServiceTest, SynthesizeBehaviourEqualsScriptOfItsExpansion) {
  for (const uint32_t chunk : {0u, 1u, 97u, 4096u}) {
    for (const uint32_t start : {0u, 1234u, 3600u}) {
      SCOPED_TRACE(::testing::Message()
                   << "chunk " << chunk << " start " << start);
      v1::BehaviourRequest r = Dialogue();
      r.mutable_script()->set_frames_per_chunk(chunk);
      r.mutable_script()->set_start_frame(start);
      const Call expanded = Expand(*stub_, r);
      ASSERT_TRUE(expanded.status.ok()) << expanded.status.error_message();
      EXPECT_EQ(expanded.script.frames_per_chunk(), chunk);
      EXPECT_EQ(expanded.script.start_frame(), start);
      const Call script = Stream(*stub_, expanded.script);
      const Call behaviour = Stream(*stub_, r);
      ASSERT_TRUE(script.status.ok()) << script.status.error_message();
      ASSERT_TRUE(behaviour.status.ok()) << behaviour.status.error_message();
      ASSERT_EQ(script.chunks.size(), behaviour.chunks.size());
      size_t frames = 0;
      for (size_t i = 0; i < script.chunks.size(); ++i) {
        ASSERT_EQ(script.chunks[i].SerializeAsString(),
                  behaviour.chunks[i].SerializeAsString())
            << "chunk " << i;
        frames += behaviour.chunks[i].frames_size();
      }
      EXPECT_EQ(frames, 3601u - start);
      EXPECT_EQ(behaviour.chunks.front().frames(0).index(), start);
    }
  }
}

}  // namespace
}  // namespace headeye::testing
