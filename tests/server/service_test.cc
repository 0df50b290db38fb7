// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// headeye-server over the wire: the real binary on a free loopback port,
// called with the generated stubs. Frames and plans against the model, the
// contract's error table, resume, flow control, cancel, deadline, health
// and reflection.

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <thread>
#include <vector>

#include "gmock/gmock.h"
#include "grpc/health/v1/health.grpc.pb.h"
#include "gtest/gtest.h"
#include "headeye/model/frame.h"
#include "headeye/model/plan.h"
#include "proto/wire.h"
#include "tests/server/server_test_util.h"
#include "tests/support/tolerance.h"

namespace headeye::testing {
namespace {

using std::chrono::milliseconds;
using ::testing::HasSubstr;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

GazeRequest ModelRequest(const v1::GazeRequest& proto) {
  absl::StatusOr<GazeRequest> request = wire::RequestFromProto(proto);
  EXPECT_TRUE(request.ok()) << request.status();
  return *request;
}

// One server for the suite: the calls here do not depend on each other or
// on the log.
class ServiceTest : public SharedServerTest {
 protected:
  void SetUp() override {
    ASSERT_NE(server_, nullptr);
    stub_ = server_->NewStub();
  }

  // Every frame of the stream equals the model's exactly (the doubles cross
  // the wire bit for bit), from `first` on, and there are N - first.
  void ExpectFramesEqualModel(const v1::GazeRequest& request) {
    absl::StatusOr<GazePlan> plan = MakeGazePlan(ModelRequest(request));
    ASSERT_TRUE(plan.ok()) << plan.status();
    const StreamResult stream = ReadStream(*stub_, request);
    ASSERT_TRUE(stream.status.ok()) << stream.status.error_message();
    ASSERT_EQ(stream.frames.size(), plan->frame_count - request.start_frame());
    for (size_t k = 0; k < stream.frames.size(); ++k) {
      absl::StatusOr<Frame> got = wire::FrameFromProto(stream.frames[k]);
      ASSERT_TRUE(got.ok()) << got.status();
      const Frame want = EvaluateFrame(
          *plan, request.start_frame() + static_cast<uint32_t>(k));
      ASSERT_TRUE(FramesNear(*got, want, 0.0));
      ASSERT_EQ(got->time_s, want.time_s);
    }
  }

  // A good call right after a bad one: the server serves as before.
  void ExpectGoodCallWorks() {
    const StreamResult good = ReadStream(*stub_, MakeRequest(55, 2.0, 60));
    EXPECT_TRUE(good.status.ok()) << good.status.error_message();
    EXPECT_EQ(good.frames.size(), 121u);
  }

  std::unique_ptr<v1::HeadEyeService::Stub> stub_;
};

TEST_F(ServiceTest, FramesEqualTheModelInEveryMode) {
  for (v1::SynthesisMode mode :
       {v1::SYNTHESIS_MODE_GAZE_LOCKED, v1::SYNTHESIS_MODE_PAPER,
        v1::SYNTHESIS_MODE_NATURAL, v1::SYNTHESIS_MODE_UNSPECIFIED}) {
    SCOPED_TRACE(v1::SynthesisMode_Name(mode));
    ExpectFramesEqualModel(MakeRequest(55, 2.0, 60, mode));  // Figure 9.
    ExpectFramesEqualModel(MakeRequest(-30, 0.75, 29.97, mode));
    ExpectFramesEqualModel(MakeRequest(0, 1.0, 30, mode));
    ExpectFramesEqualModel(MakeRequest(90, 0.3, 120, mode));  // Clamped T.
    ExpectFramesEqualModel(MakeRequest(10, 0.5, 1000, mode));
  }
}

TEST_F(ServiceTest, UnspecifiedModeIsServedAsGazeLocked) {
  const StreamResult unspecified = ReadStream(
      *stub_, MakeRequest(40, 1.0, 60, v1::SYNTHESIS_MODE_UNSPECIFIED));
  const StreamResult locked = ReadStream(
      *stub_, MakeRequest(40, 1.0, 60, v1::SYNTHESIS_MODE_GAZE_LOCKED));
  ASSERT_TRUE(unspecified.status.ok());
  ASSERT_EQ(unspecified.frames.size(), locked.frames.size());
  for (size_t k = 0; k < locked.frames.size(); ++k) {
    EXPECT_EQ(unspecified.frames[k].SerializeAsString(),
              locked.frames[k].SerializeAsString());
  }
}

TEST_F(ServiceTest, PlanEqualsTheModelsPlan) {
  for (const v1::GazeRequest& request :
       {MakeRequest(55, 2.0, 60, v1::SYNTHESIS_MODE_PAPER),
        MakeRequest(-55, 3.0, 60, v1::SYNTHESIS_MODE_GAZE_LOCKED),
        MakeRequest(20, 0.75, 24, v1::SYNTHESIS_MODE_UNSPECIFIED)}) {
    SCOPED_TRACE(request.ShortDebugString());
    grpc::ClientContext context;
    context.set_deadline(In(milliseconds(5000)));
    v1::GazePlan reply;
    const grpc::Status status = stub_->Plan(&context, request, &reply);
    ASSERT_TRUE(status.ok()) << status.error_message();
    absl::StatusOr<GazePlan> want = MakeGazePlan(ModelRequest(request));
    ASSERT_TRUE(want.ok());
    // The wire carries the model's plan completely: converting it back
    // gives the same plan, which converts to the same bytes.
    absl::StatusOr<GazePlan> got = wire::PlanFromProto(reply);
    ASSERT_TRUE(got.ok()) << got.status();
    v1::GazePlan want_proto, got_proto;
    wire::PlanToProto(*want, &want_proto);
    wire::PlanToProto(*got, &got_proto);
    // The reply also names the model served: the built-in one here.
    v1::GazePlan want_reply = want_proto;
    want_reply.set_model("paper");
    EXPECT_EQ(reply.SerializeAsString(), want_reply.SerializeAsString());
    EXPECT_EQ(got_proto.SerializeAsString(), want_proto.SerializeAsString());
    EXPECT_EQ(got->abs_angle_deg, want->abs_angle_deg);
    EXPECT_EQ(got->sign, want->sign);
    // What the contract lists, spelled out.
    EXPECT_NE(reply.mode(), v1::SYNTHESIS_MODE_UNSPECIFIED);
    EXPECT_EQ(reply.frame_count(), want->frame_count);
    EXPECT_EQ(reply.end_time_s(), want->end_time_s);
    EXPECT_EQ(reply.model_display_time_s(), want->model_display_time_s);
    EXPECT_EQ(reply.display_time_clamped(),
              request.display_time_s() != want->model_display_time_s);
    EXPECT_EQ(reply.head_share(), want->head_share);
    EXPECT_EQ(reply.eye_saccade().start_s(), want->eye_saccade.start_s);
    EXPECT_EQ(reply.eye_saccade().shape().a(),
              DefaultModelTables().eye_saccade_shape.a);
    EXPECT_EQ(reply.head_movement().shape().b(),
              DefaultModelTables().head_movement_shape.b);
    EXPECT_EQ(reply.eye_vor().amplitude_deg(), want->eye_vor.amplitude_deg);
    EXPECT_EQ(reply.table_fps(), 30.0);
  }
}

TEST_F(ServiceTest, PlanReportsTheClampedDisplayTime) {
  grpc::ClientContext context;
  v1::GazePlan reply;
  ASSERT_TRUE(stub_->Plan(&context, MakeRequest(55, 3.0, 60), &reply).ok());
  EXPECT_TRUE(reply.display_time_clamped());
  EXPECT_EQ(reply.requested_display_time_s(), 3.0);
  EXPECT_EQ(reply.model_display_time_s(), 2.0);
  EXPECT_EQ(reply.mode(), v1::SYNTHESIS_MODE_GAZE_LOCKED);
  grpc::ClientContext inside;
  ASSERT_TRUE(stub_->Plan(&inside, MakeRequest(55, 1.25, 60), &reply).ok());
  EXPECT_FALSE(reply.display_time_clamped());
  EXPECT_EQ(reply.model_display_time_s(), 1.25);
}

// api-contract.md, Errors: every row over the wire, for both RPCs, each
// followed by a good call.
struct ErrorRow {
  std::string name;
  v1::GazeRequest request;
  grpc::StatusCode code;
  std::string field;
  std::vector<std::string> message_names;  // Substrings of the message.
};

std::vector<ErrorRow> ErrorTable() {
  auto with_mode = [](int mode) {
    v1::GazeRequest r = MakeRequest(55, 2.0, 60);
    r.set_mode(static_cast<v1::SynthesisMode>(mode));
    return r;
  };
  const auto kInvalid = grpc::StatusCode::INVALID_ARGUMENT;
  std::vector<ErrorRow> rows;
  for (double angle : {kNaN, kInf, -kInf, 90.000001, -90.5, 1e300}) {
    rows.push_back({"angle " + std::to_string(angle),
                    MakeRequest(angle, 2.0, 60),
                    kInvalid,
                    "angle_deg",
                    {"angle_deg", "[-90, 90]"}});
  }
  for (double t : {kNaN, kInf, -kInf, 0.0, -0.0, -1.0, 60.000001}) {
    rows.push_back({"display_time " + std::to_string(t),
                    MakeRequest(55, t, 60),
                    kInvalid,
                    "display_time_s",
                    {"display_time_s", "(0, 60]"}});
  }
  for (double fps : {kNaN, kInf, -kInf, 0.0, -30.0, 1000.5}) {
    rows.push_back({"fps " + std::to_string(fps),
                    MakeRequest(55, 2.0, fps),
                    kInvalid,
                    "fps",
                    {"fps", "(0, 1000]"}});
  }
  for (int mode : {4, 7, -1, 1000}) {
    rows.push_back({"mode " + std::to_string(mode),
                    with_mode(mode),
                    kInvalid,
                    "mode",
                    {"mode"}});
  }
  return rows;
}

TEST_F(ServiceTest, EveryErrorRowOverTheWireThenAGoodCall) {
  for (const ErrorRow& row : ErrorTable()) {
    SCOPED_TRACE(row.name);
    const StreamResult stream = ReadStream(*stub_, row.request);
    EXPECT_EQ(stream.status.error_code(), row.code)
        << stream.status.error_message();
    EXPECT_TRUE(stream.frames.empty());
    for (const std::string& name : row.message_names) {
      EXPECT_THAT(stream.status.error_message(), HasSubstr(name));
    }
    auto field = stream.trailers.find(wire::kFieldMetadataKey);
    ASSERT_NE(field, stream.trailers.end());
    EXPECT_EQ(field->second, row.field);
    ExpectGoodCallWorks();

    grpc::ClientContext context;
    v1::GazePlan reply;
    const grpc::Status plan = stub_->Plan(&context, row.request, &reply);
    EXPECT_EQ(plan.error_code(), row.code);
    for (const std::string& name : row.message_names) {
      EXPECT_THAT(plan.error_message(), HasSubstr(name));
    }
    ExpectGoodCallWorks();
  }
}

TEST_F(ServiceTest, StartFrameAtOrPastTheEndIsOutOfRangeNamingN) {
  // 55 deg, 2.0 s, 60 fps: N = 121.
  for (uint32_t start :
       {121u, 122u, 5000u, std::numeric_limits<uint32_t>::max()}) {
    SCOPED_TRACE(start);
    const StreamResult stream = ReadStream(
        *stub_, MakeRequest(55, 2.0, 60, v1::SYNTHESIS_MODE_PAPER, start));
    EXPECT_EQ(stream.status.error_code(), grpc::StatusCode::OUT_OF_RANGE);
    EXPECT_THAT(stream.status.error_message(), HasSubstr("N = 121"));
    EXPECT_TRUE(stream.frames.empty());
    auto field = stream.trailers.find(wire::kFieldMetadataKey);
    ASSERT_NE(field, stream.trailers.end());
    EXPECT_EQ(field->second, "start_frame");
    ExpectGoodCallWorks();
  }
  // The last frame itself is served.
  const StreamResult last = ReadStream(
      *stub_, MakeRequest(55, 2.0, 60, v1::SYNTHESIS_MODE_PAPER, 120));
  ASSERT_TRUE(last.status.ok());
  ASSERT_EQ(last.frames.size(), 1u);
  EXPECT_EQ(last.frames[0].index(), 120u);
}

TEST_F(ServiceTest, ResumeFromStartFrameEqualsTheStreamsSuffix) {
  for (v1::SynthesisMode mode :
       {v1::SYNTHESIS_MODE_GAZE_LOCKED, v1::SYNTHESIS_MODE_PAPER}) {
    const v1::GazeRequest full = MakeRequest(-70, 1.5, 90, mode);
    const StreamResult whole = ReadStream(*stub_, full);
    ASSERT_TRUE(whole.status.ok());
    const uint32_t n = static_cast<uint32_t>(whole.frames.size());
    for (uint32_t start : {1u, 7u, n / 2, n - 2, n - 1}) {
      SCOPED_TRACE(start);
      v1::GazeRequest resumed = full;
      resumed.set_start_frame(start);
      const StreamResult suffix = ReadStream(*stub_, resumed);
      ASSERT_TRUE(suffix.status.ok());
      ASSERT_EQ(suffix.frames.size(), n - start);
      for (uint32_t k = 0; k < suffix.frames.size(); ++k) {
        ASSERT_EQ(suffix.frames[k].SerializeAsString(),
                  whole.frames[start + k].SerializeAsString());
      }
    }
    ExpectFramesEqualModel(MakeRequest(-70, 1.5, 90, mode, 33));
  }
}

// Coalesced writes (buffer_hint) must not strand the frames: clips of one
// frame (resumed at N - 1), two frames (a whole 2-frame clip and a resume at
// N - 2), a short and a long clip all complete well within the deadline.
// Each call has a connection of its own: a hinted first write that carries
// the initial metadata (instead of sending it first) hangs the first stream
// of a fresh connection, while a connection that has carried a stream
// already hides it.
TEST_F(ServiceTest, ShortAndLongStreamsCompleteWithinTheDeadline) {
  struct Case {
    v1::GazeRequest request;
    size_t frames;
  };
  // fps 0.5: t_end = max(1, t_E4, t_H3) < 2 s, so N = 2.
  const std::vector<Case> cases = {
      {MakeRequest(55, 2.0, 60, v1::SYNTHESIS_MODE_PAPER, 120), 1},
      {MakeRequest(55, 2.0, 60, v1::SYNTHESIS_MODE_PAPER, 119), 2},
      {MakeRequest(30, 1.0, 0.5), 2},
      {MakeRequest(30, 1.0, 0.5, v1::SYNTHESIS_MODE_GAZE_LOCKED, 1), 1},
      {MakeRequest(40, 1.0, 30), 33},
      {MakeRequest(55, 60, 1000), 60001},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.request.ShortDebugString());
    grpc::ChannelArguments own_connection;
    own_connection.SetInt(GRPC_ARG_USE_LOCAL_SUBCHANNEL_POOL, 1);
    auto stub =
        v1::HeadEyeService::NewStub(server_->NewChannel(own_connection));
    const auto start = std::chrono::steady_clock::now();
    const StreamResult stream =
        ReadStream(*stub, c.request, milliseconds(5000));
    EXPECT_TRUE(stream.status.ok())
        << stream.status.error_code() << " " << stream.status.error_message();
    EXPECT_EQ(stream.frames.size(), c.frames);
    EXPECT_LT(std::chrono::steady_clock::now() - start, milliseconds(4000));
    for (size_t k = 0; k < stream.frames.size(); ++k) {
      ASSERT_EQ(stream.frames[k].index(), c.request.start_frame() + k);
    }
  }
}

TEST_F(ServiceTest, ConcurrentStreamsAreEachComplete) {
  std::vector<std::thread> clients;
  std::vector<StreamResult> results(8);
  for (int c = 0; c < 8; ++c) {
    clients.emplace_back([this, c, &results] {
      results[c] = ReadStream(
          *stub_, MakeRequest(10.0 * c - 35, 2.0, 240,
                              c % 2 ? v1::SYNTHESIS_MODE_PAPER
                                    : v1::SYNTHESIS_MODE_GAZE_LOCKED));
    });
  }
  for (std::thread& t : clients) t.join();
  for (int c = 0; c < 8; ++c) {
    ASSERT_TRUE(results[c].status.ok());
    absl::StatusOr<GazePlan> plan = MakeGazePlan(ModelRequest(MakeRequest(
        10.0 * c - 35, 2.0, 240,
        c % 2 ? v1::SYNTHESIS_MODE_PAPER : v1::SYNTHESIS_MODE_GAZE_LOCKED)));
    ASSERT_EQ(results[c].frames.size(), plan->frame_count);
    for (uint32_t i = 0; i < plan->frame_count; ++i) {
      absl::StatusOr<Frame> got = wire::FrameFromProto(results[c].frames[i]);
      ASSERT_TRUE(FramesNear(*got, EvaluateFrame(*plan, i), 0.0));
    }
  }
}

TEST_F(ServiceTest, HealthIsServingForTheServerAndTheService) {
  auto health = grpc::health::v1::Health::NewStub(server_->NewChannel());
  for (const char* service : {"", "headeye.v1.HeadEyeService"}) {
    SCOPED_TRACE(service);
    grpc::ClientContext context;
    context.set_deadline(In(milliseconds(5000)));
    grpc::health::v1::HealthCheckRequest request;
    request.set_service(service);
    grpc::health::v1::HealthCheckResponse response;
    ASSERT_TRUE(health->Check(&context, request, &response).ok());
    EXPECT_EQ(response.status(),
              grpc::health::v1::HealthCheckResponse::SERVING);
  }
  grpc::ClientContext context;
  grpc::health::v1::HealthCheckRequest request;
  request.set_service("no.such.Service");
  grpc::health::v1::HealthCheckResponse response;
  EXPECT_EQ(health->Check(&context, request, &response).error_code(),
            grpc::StatusCode::NOT_FOUND);
}

// Server reflection, as a generic tool uses it: buf curl discovers the
// services and the schema from the server alone (no .proto given) and
// calls Plan with JSON.
TEST_F(ServiceTest, ReflectionLetsAGenericToolListAndCall) {
  const std::string url = "http://" + server_->target();
  SubprocessOptions options;
  options.timeout = std::chrono::seconds(60);
  options.working_dir = ::testing::TempDir();  // No buf.yaml, no protos.
  const SubprocessResult list =
      RunSubprocess({HEADEYE_BUF_PATH, "curl", "--protocol", "grpc",
                     "--http2-prior-knowledge", "--list-methods", url},
                    options);
  ASSERT_TRUE(list.ok()) << list.Describe();
  for (const char* method :
       {"headeye.v1.HeadEyeService/Synthesize",
        "headeye.v1.HeadEyeService/Plan", "grpc.health.v1.Health/Check",
        "grpc.health.v1.Health/Watch",
        "grpc.reflection.v1alpha.ServerReflection/ServerReflectionInfo"}) {
    EXPECT_THAT(list.stdout_text, HasSubstr(method));
  }
  const SubprocessResult plan = RunSubprocess(
      {HEADEYE_BUF_PATH, "curl", "--protocol", "grpc",
       "--http2-prior-knowledge", "-d",
       R"({"angle_deg": 55, "display_time_s": 2, "fps": 60, "mode": "SYNTHESIS_MODE_PAPER"})",
       url + "/headeye.v1.HeadEyeService/Plan"},
      options);
  ASSERT_TRUE(plan.ok()) << plan.Describe();
  EXPECT_THAT(plan.stdout_text, HasSubstr("\"frameCount\": 121"));
  EXPECT_THAT(plan.stdout_text,
              HasSubstr("\"mode\": \"SYNTHESIS_MODE_PAPER\""));
  const SubprocessResult health = RunSubprocess(
      {HEADEYE_BUF_PATH, "curl", "--protocol", "grpc",
       "--http2-prior-knowledge", url + "/grpc.health.v1.Health/Check"},
      options);
  ASSERT_TRUE(health.ok()) << health.Describe();
  EXPECT_THAT(health.stdout_text, HasSubstr("\"status\": \"SERVING\""));
}

// The tests below read the server's log, so each has a server of its own.

void ExpectGoodCallAfter(ServerProcess& server) {
  auto stub = server.NewStub();
  const StreamResult good = ReadStream(*stub, MakeRequest(55, 2.0, 60));
  EXPECT_TRUE(good.status.ok()) << good.status.error_message();
  EXPECT_EQ(good.frames.size(), 121u);
}

// A client that reads a few frames, stalls, then cancels: the server must
// not have run ahead through the clip while the client stalled (HTTP/2
// flow control holds it to a window), and must stop for good on the
// cancel. Its warn line says how many frames it generated.
TEST(ServiceCancelTest, ClientCancelStopsTheServersGeneration) {
  ServerProcess server;
  ASSERT_TRUE(server.Start());
  // No BDP probing: the client's receive window stays at its initial 64 KiB,
  // so the bound below does not depend on gRPC's window tuning.
  grpc::ChannelArguments args;
  args.SetInt(GRPC_ARG_HTTP2_BDP_PROBE, 0);
  auto stub = v1::HeadEyeService::NewStub(server.NewChannel(args));
  grpc::ClientContext context;
  context.set_deadline(In(milliseconds(20000)));
  auto reader =
      stub->Synthesize(&context, MakeRequest(55, 60, 1000));  // N = 60001.
  v1::HeadEyeFrame frame;
  for (int k = 0; k < 10; ++k) ASSERT_TRUE(reader->Read(&frame));
  // Unthrottled, the server makes the whole clip in well under this.
  std::this_thread::sleep_for(milliseconds(500));
  const auto cancelled_at = std::chrono::steady_clock::now();
  context.TryCancel();
  EXPECT_EQ(reader->Finish().error_code(), grpc::StatusCode::CANCELLED);

  const std::optional<FailedStreamLine> line =
      WaitForFailedStream(server, milliseconds(5000));
  ASSERT_TRUE(line.has_value()) << server.Log();
  EXPECT_LT(std::chrono::steady_clock::now() - cancelled_at,
            milliseconds(3000));
  EXPECT_EQ(line->code, "CANCELLED");
  EXPECT_EQ(line->asked, 60001);
  EXPECT_GE(line->generated, 10);
  // 64 KiB of window and one 64 KiB write buffer hold about 3000 frames of
  // ~45 bytes; anything near 60001 would mean the server ignored flow
  // control or kept generating after the cancel.
  EXPECT_LT(line->generated, 10000) << server.Log();
  ExpectGoodCallAfter(server);
}

TEST(ServiceCancelTest, DeadlineExceededStopsTheServersGeneration) {
  ServerProcess server;
  ASSERT_TRUE(server.Start());
  grpc::ChannelArguments args;
  args.SetInt(GRPC_ARG_HTTP2_BDP_PROBE, 0);
  auto stub = v1::HeadEyeService::NewStub(server.NewChannel(args));
  grpc::ClientContext context;
  const int scale = TestTimeScale();
  context.set_deadline(In(milliseconds(300 * scale)));
  auto reader = stub->Synthesize(&context, MakeRequest(-55, 60, 1000));
  v1::HeadEyeFrame frame;
  ASSERT_TRUE(reader->Read(&frame));
  std::this_thread::sleep_for(milliseconds(600 * scale));  // Past it.
  while (reader->Read(&frame)) {
  }
  EXPECT_EQ(reader->Finish().error_code(), grpc::StatusCode::DEADLINE_EXCEEDED);
  const std::optional<FailedStreamLine> line =
      WaitForFailedStream(server, milliseconds(5000));
  ASSERT_TRUE(line.has_value()) << server.Log();
  EXPECT_EQ(line->code, "DEADLINE_EXCEEDED");
  EXPECT_LT(line->generated, 10000) << server.Log();
  ExpectGoodCallAfter(server);
}

}  // namespace
}  // namespace headeye::testing
