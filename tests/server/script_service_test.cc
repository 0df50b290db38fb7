// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// SynthesizeScript on the real headeye-server binary: every row of the
// script error table over the wire (each followed by a good call on the same
// server), frames equal to the model's EvaluateScriptFrame to the bit for
// several scripts, chunk sizes and start frames (behaviour-spec 2.8), the
// chunk invariants, one target equal to Synthesize (2.2), and constant
// server memory while a 1-hour script is read slowly.

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>
#include <string>
#include <thread>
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
#include "tests/support/programs.h"

namespace headeye::testing {
namespace {

using ::testing::HasSubstr;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

struct ScriptResult {
  std::vector<v1::FrameChunk> chunks;
  grpc::Status status;
  std::multimap<std::string, std::string> trailers;
  std::string Field() const {
    auto it = trailers.find(wire::kFieldMetadataKey);
    return it == trailers.end() ? "" : it->second;
  }
};

ScriptResult ReadScript(v1::HeadEyeService::Stub& stub,
                        const v1::GazeScript& script) {
  ScriptResult result;
  grpc::ClientContext context;
  context.set_deadline(In(std::chrono::milliseconds(60000)));
  auto reader = stub.SynthesizeScript(&context, script);
  v1::FrameChunk chunk;
  while (reader->Read(&chunk)) result.chunks.push_back(chunk);
  result.status = reader->Finish();
  for (const auto& [key, value] : context.GetServerTrailingMetadata()) {
    result.trailers.emplace(std::string(key.data(), key.size()),
                            std::string(value.data(), value.size()));
  }
  return result;
}

// A small valid script: two targets, pitch, 60 fps.
v1::GazeScript GoodScript() {
  v1::GazeScript s;
  auto* a = s.add_targets();
  a->set_onset_s(0.1);
  a->set_yaw_deg(30);
  a->set_pitch_deg(10);
  auto* b = s.add_targets();
  b->set_onset_s(0.9);
  b->set_yaw_deg(-20);
  b->set_pitch_deg(-15);
  b->set_display_time_s(1.0);
  s.set_fps(60);
  return s;
}

// --- The error table --------------------------------------------------------

struct ErrorRow {
  const char* name;
  void (*edit)(v1::GazeScript*);
  grpc::StatusCode code;
  const char* field;    // The headeye-field trailer.
  const char* message;  // A part of the message (the field, N, the model).
};

const ErrorRow kErrorRows[] = {
    {"NoTargets", [](v1::GazeScript* s) { s->clear_targets(); },
     grpc::INVALID_ARGUMENT, "targets", "targets"},
    {"TooManyTargets",
     [](v1::GazeScript* s) {
       s->clear_targets();
       for (int k = 0; k < 10001; ++k) {
         auto* t = s->add_targets();
         t->set_onset_s(k * 0.01);
       }
     },
     grpc::INVALID_ARGUMENT, "targets", "10000"},
    {"OnsetNaN",
     [](v1::GazeScript* s) { s->mutable_targets(0)->set_onset_s(kNaN); },
     grpc::INVALID_ARGUMENT, "targets[0].onset_s", "targets[0].onset_s"},
    {"OnsetNegative",
     [](v1::GazeScript* s) { s->mutable_targets(0)->set_onset_s(-0.5); },
     grpc::INVALID_ARGUMENT, "targets[0].onset_s", "targets[0].onset_s"},
    {"OnsetNotIncreasing",
     [](v1::GazeScript* s) { s->mutable_targets(1)->set_onset_s(0.1); },
     grpc::INVALID_ARGUMENT, "targets[1].onset_s", "targets[1].onset_s"},
    {"OnsetDecreasing",
     [](v1::GazeScript* s) { s->mutable_targets(1)->set_onset_s(0.05); },
     grpc::INVALID_ARGUMENT, "targets[1].onset_s", "targets[1].onset_s"},
    {"YawNaN",
     [](v1::GazeScript* s) { s->mutable_targets(1)->set_yaw_deg(kNaN); },
     grpc::INVALID_ARGUMENT, "targets[1].yaw_deg", "targets[1].yaw_deg"},
    {"YawOutOfRange",
     [](v1::GazeScript* s) { s->mutable_targets(0)->set_yaw_deg(90.5); },
     grpc::INVALID_ARGUMENT, "targets[0].yaw_deg", "targets[0].yaw_deg"},
    {"PitchInfinite",
     [](v1::GazeScript* s) { s->mutable_targets(1)->set_pitch_deg(-kInf); },
     grpc::INVALID_ARGUMENT, "targets[1].pitch_deg", "targets[1].pitch_deg"},
    {"PitchOutOfRange",
     [](v1::GazeScript* s) { s->mutable_targets(1)->set_pitch_deg(60.5); },
     grpc::INVALID_ARGUMENT, "targets[1].pitch_deg", "targets[1].pitch_deg"},
    {"DisplayTimeNaN",
     [](v1::GazeScript* s) { s->mutable_targets(1)->set_display_time_s(kNaN); },
     grpc::INVALID_ARGUMENT, "targets[1].display_time_s",
     "targets[1].display_time_s"},
    {"DisplayTimeOutOfRange",
     [](v1::GazeScript* s) { s->mutable_targets(0)->set_display_time_s(61); },
     grpc::INVALID_ARGUMENT, "targets[0].display_time_s",
     "targets[0].display_time_s"},
    {"StartHeadYawOutOfRange",
     [](v1::GazeScript* s) { s->mutable_start()->set_head_yaw_deg(-91); },
     grpc::INVALID_ARGUMENT, "start.head_yaw_deg", "start.head_yaw_deg"},
    {"StartHeadPitchNaN",
     [](v1::GazeScript* s) { s->mutable_start()->set_head_pitch_deg(kNaN); },
     grpc::INVALID_ARGUMENT, "start.head_pitch_deg", "start.head_pitch_deg"},
    {"StartEyeYawOutsideTheRange",
     [](v1::GazeScript* s) { s->mutable_start()->set_eye_yaw_deg(50.5); },
     grpc::INVALID_ARGUMENT, "start.eye_yaw_deg", "start.eye_yaw_deg"},
    {"StartEyePitchOutsideTheRange",
     [](v1::GazeScript* s) { s->mutable_start()->set_eye_pitch_deg(-40.5); },
     grpc::INVALID_ARGUMENT, "start.eye_pitch_deg", "start.eye_pitch_deg"},
    // Each axis inside its semi-axis, the point outside the ellipse
    // (0.8^2 + 0.75^2 > 1).
    {"StartEyeOutsideTheEllipse",
     [](v1::GazeScript* s) {
       s->mutable_start()->set_eye_yaw_deg(40);
       s->mutable_start()->set_eye_pitch_deg(30);
     },
     grpc::INVALID_ARGUMENT, "start.eye_yaw_deg", "start.eye_yaw_deg"},
    {"FpsZero", [](v1::GazeScript* s) { s->set_fps(0); },
     grpc::INVALID_ARGUMENT, "fps", "fps"},
    {"FpsTooHigh", [](v1::GazeScript* s) { s->set_fps(1000.5); },
     grpc::INVALID_ARGUMENT, "fps", "fps"},
    {"FpsNaN", [](v1::GazeScript* s) { s->set_fps(kNaN); },
     grpc::INVALID_ARGUMENT, "fps", "fps"},
    {"UnknownMode",
     [](v1::GazeScript* s) { s->set_mode(static_cast<v1::SynthesisMode>(9)); },
     grpc::INVALID_ARGUMENT, "mode", "mode"},
    {"EndTimeNegative", [](v1::GazeScript* s) { s->set_end_time_s(-1); },
     grpc::INVALID_ARGUMENT, "end_time_s", "end_time_s"},
    {"EndTimeTooLong", [](v1::GazeScript* s) { s->set_end_time_s(3600.5); },
     grpc::INVALID_ARGUMENT, "end_time_s", "end_time_s"},
    {"EndTimeNaN", [](v1::GazeScript* s) { s->set_end_time_s(kNaN); },
     grpc::INVALID_ARGUMENT, "end_time_s", "end_time_s"},
    // The last target ends past 3600 s: the length is the targets', so fps.
    {"FramesOverTheCapByTargets",
     [](v1::GazeScript* s) {
       s->set_fps(1000);
       s->mutable_targets(1)->set_onset_s(3599.5);
     },
     grpc::INVALID_ARGUMENT, "fps", "3600001"},
    // Life is NATURAL's alone; an unspecified mode is GAZE_LOCKED.
    {"LifeInGazeLocked",
     [](v1::GazeScript* s) { s->mutable_life()->set_microsaccades(true); },
     grpc::INVALID_ARGUMENT, "life", "NATURAL"},
    {"LifeInPaper",
     [](v1::GazeScript* s) {
       s->set_mode(v1::SYNTHESIS_MODE_PAPER);
       s->mutable_life()->set_lids_follow_gaze(true);
     },
     grpc::INVALID_ARGUMENT, "life", "NATURAL"},
    {"BlinkRateTooHigh",
     [](v1::GazeScript* s) { s->set_blink_rate_per_min(61); },
     grpc::INVALID_ARGUMENT, "blink_rate_per_min", "[1, 60]"},
    {"BlinkRateBelowOne",
     [](v1::GazeScript* s) { s->set_blink_rate_per_min(0.5); },
     grpc::INVALID_ARGUMENT, "blink_rate_per_min", "[1, 60]"},
    {"BlinkRateNaN", [](v1::GazeScript* s) { s->set_blink_rate_per_min(kNaN); },
     grpc::INVALID_ARGUMENT, "blink_rate_per_min", "blink_rate_per_min"},
    {"FramesPerChunkTooLarge",
     [](v1::GazeScript* s) { s->set_frames_per_chunk(4097); },
     grpc::INVALID_ARGUMENT, "frames_per_chunk", "frames_per_chunk"},
    // GoodScript has N = 2.9 * 60 + 1... whatever it is, 10^6 is past it.
    {"StartFrameAtOrPastN",
     [](v1::GazeScript* s) { s->set_start_frame(1000000); }, grpc::OUT_OF_RANGE,
     "start_frame", "N = "},
    {"UnknownModel", [](v1::GazeScript* s) { s->set_model("no-such-model"); },
     grpc::NOT_FOUND, "model", "no-such-model"},
};

class ScriptErrorTest : public SharedServerTest,
                        public ::testing::WithParamInterface<ErrorRow> {};

TEST_P(ScriptErrorTest, RefusedNamingTheFieldThenAGoodCallServes) {
  const ErrorRow& row = GetParam();
  auto stub = server_->NewStub();
  v1::GazeScript bad = GoodScript();
  row.edit(&bad);
  const ScriptResult refused = ReadScript(*stub, bad);
  EXPECT_EQ(refused.status.error_code(), row.code)
      << refused.status.error_message();
  EXPECT_THAT(refused.status.error_message(), HasSubstr(row.message));
  EXPECT_EQ(refused.Field(), row.field);
  EXPECT_TRUE(refused.chunks.empty());

  const ScriptResult good = ReadScript(*stub, GoodScript());
  ASSERT_TRUE(good.status.ok()) << good.status.error_message();
  EXPECT_FALSE(good.chunks.empty());
}

INSTANTIATE_TEST_SUITE_P(Rows, ScriptErrorTest, ::testing::ValuesIn(kErrorRows),
                         [](const ::testing::TestParamInfo<ErrorRow>& info) {
                           return std::string(info.param.name);
                         });

TEST_F(SharedServerTest, StartFrameRefusalNamesN) {
  const ScriptPlan plan =
      ScriptPlanOf(*wire::ScriptFromProto(GoodScript(), DefaultModelTables()));
  v1::GazeScript script = GoodScript();
  script.set_start_frame(plan.frame_count);
  const ScriptResult at_n = ReadScript(*server_->NewStub(), script);
  EXPECT_EQ(at_n.status.error_code(), grpc::OUT_OF_RANGE);
  EXPECT_THAT(at_n.status.error_message(),
              HasSubstr(std::to_string(plan.frame_count)));
  // The last frame alone is served.
  script.set_start_frame(plan.frame_count - 1);
  const ScriptResult last = ReadScript(*server_->NewStub(), script);
  ASSERT_TRUE(last.status.ok()) << last.status.error_message();
  ASSERT_EQ(last.chunks.size(), 1u);
  ASSERT_EQ(last.chunks[0].frames_size(), 1);
  EXPECT_EQ(last.chunks[0].frames(0).index(), plan.frame_count - 1);
}

TEST_F(SharedServerTest, ModelPaperAndEmptyAreTheBuiltInTables) {
  v1::GazeScript script = GoodScript();
  const ScriptResult unnamed = ReadScript(*server_->NewStub(), script);
  script.set_model("paper");
  const ScriptResult paper = ReadScript(*server_->NewStub(), script);
  ASSERT_TRUE(unnamed.status.ok());
  ASSERT_TRUE(paper.status.ok());
  ASSERT_EQ(unnamed.chunks.size(), paper.chunks.size());
  for (size_t c = 0; c < paper.chunks.size(); ++c) {
    EXPECT_EQ(unnamed.chunks[c].SerializeAsString(),
              paper.chunks[c].SerializeAsString());
  }
}

// --- Values -----------------------------------------------------------------

// The scripts served below, as the model sees them.
std::vector<GazeScript> ValueScripts() {
  std::vector<GazeScript> scripts;
  // Hand-made: pitch, a start pose, PAPER, an explicit end.
  GazeScript paper;
  paper.targets = {
      {0.2, 40.0, 20.0, 0.0}, {1.1, -35.0, -25.0, 0.8}, {2.0, 10.0, 45.0, 0.0}};
  paper.start = {10.0, -5.0, -20.0, 8.0};
  paper.fps = 59.94;
  paper.mode = SynthesisMode::kPaper;
  paper.end_time_s = 4.5;
  scripts.push_back(paper);
  // NATURAL with blinks, retargets mid-shift.
  scripts.push_back(
      RandomScript(11, 12, 0.05, 0.9, true, SynthesisMode::kNatural, 120.0));
  scripts.back().blinks = true;
  scripts.back().seed = 0xC0FFEEull;
  // GAZE_LOCKED at 1000 fps.
  scripts.push_back(
      RandomScript(12, 6, 0.2, 1.5, true, SynthesisMode::kGazeLocked, 1000.0));
  return scripts;
}

TEST_F(SharedServerTest, FramesAreTheModelsForAnyChunkingAndStartFrame) {
  auto stub = server_->NewStub();
  for (const GazeScript& script : ValueScripts()) {
    const ScriptPlan plan = ScriptPlanOf(script);
    ASSERT_GT(plan.frame_count, 100u);
    for (uint32_t per_chunk : {1u, 7u, 0u, 4096u}) {
      for (uint32_t start : {0u, 1u, 99u, plan.frame_count - 1}) {
        SCOPED_TRACE(::testing::Message()
                     << SynthesisModeName(script.mode) << " chunk=" << per_chunk
                     << " start=" << start << " N=" << plan.frame_count);
        const ScriptResult got =
            ReadScript(*stub, wire::ScriptToProto(script, start, per_chunk));
        ASSERT_TRUE(got.status.ok()) << got.status.error_message();
        const uint32_t limit =
            per_chunk == 0 ? server::kDefaultFramesPerChunk : per_chunk;
        uint32_t next = start;
        v1::HeadEyeFrame want;
        for (size_t c = 0; c < got.chunks.size(); ++c) {
          const v1::FrameChunk& chunk = got.chunks[c];
          ASSERT_GE(chunk.frames_size(), 1);
          ASSERT_LE(static_cast<uint32_t>(chunk.frames_size()), limit);
          // Full chunks but the last.
          if (c + 1 < got.chunks.size()) {
            ASSERT_EQ(static_cast<uint32_t>(chunk.frames_size()), limit);
          }
          for (const v1::HeadEyeFrame& frame : chunk.frames()) {
            ASSERT_EQ(frame.index(), next);
            want.Clear();
            wire::FrameToProto(EvaluateScriptFrame(plan, next), &want);
            // Doubles are serialized as their bits: equal bytes, equal bits.
            ASSERT_EQ(frame.SerializeAsString(), want.SerializeAsString())
                << "frame " << next;
            ++next;
          }
        }
        EXPECT_EQ(next, plan.frame_count);
      }
    }
  }
}

TEST_F(SharedServerTest, BlinksAndPitchReachTheWire) {
  GazeScript script = ValueScripts()[1];
  const ScriptResult got =
      ReadScript(*server_->NewStub(), wire::ScriptToProto(script, 0));
  ASSERT_TRUE(got.status.ok());
  double max_closure = 0, max_pitch = 0;
  uint32_t max_target = 0;
  for (const auto& chunk : got.chunks) {
    for (const auto& f : chunk.frames()) {
      max_closure = std::max(max_closure, f.eyelid_closure());
      max_pitch = std::max(max_pitch, std::fabs(f.gaze_pitch_deg()));
      max_target = std::max(max_target, f.target_index());
    }
  }
  EXPECT_GT(max_closure, 0.5);  // At least one blink closes the lids.
  EXPECT_GT(max_pitch, 1.0);
  EXPECT_EQ(max_target, script.targets.size() - 1);
}

// NATURAL's life over the wire: the lids follow the eyes' pitch, the
// microsaccades move the gaze during fixations, and the frames are the
// model's.
TEST_F(SharedServerTest, LifeReachesTheWire) {
  v1::GazeScript proto = GoodScript();
  proto.set_mode(v1::SYNTHESIS_MODE_NATURAL);
  proto.set_end_time_s(4.0);
  proto.set_seed(5);
  v1::Life* life = proto.mutable_life();
  life->set_microsaccades(true);
  life->set_lids_follow_gaze(true);
  const ScriptResult got = ReadScript(*server_->NewStub(), proto);
  ASSERT_TRUE(got.status.ok());
  double max_lid = 0;
  for (const auto& chunk : got.chunks) {
    for (const auto& f : chunk.frames()) {
      max_lid = std::max(max_lid, std::fabs(f.upper_lid_deg()));
      ASSERT_EQ(f.upper_lid_deg(),
                (f.eye_pitch_deg() < 0 ? 1.0 : 0.7) * f.eye_pitch_deg() + 0.0);
    }
  }
  EXPECT_GT(max_lid, 5.0);
  // The last frame is held on the target only to within the
  // microsaccades' 1 deg, and not exactly: life moves it.
  const auto& last =
      got.chunks.back().frames(got.chunks.back().frames_size() - 1);
  EXPECT_LT(std::fabs(last.gaze_yaw_deg() + 20), 1.0);
  EXPECT_NE(last.gaze_yaw_deg(), -20.0);
}

// The cap is an hour at the highest rate: end_time_s 3600 at 1000 fps is
// N = 3,600,001 frames, accepted; its last frame is served alone.
TEST_F(SharedServerTest, AnHourAtTheHighestRateIsServed) {
  auto stub = server_->NewStub();
  v1::GazeScript script = GoodScript();
  script.set_fps(1000);
  script.set_end_time_s(3600);
  script.set_start_frame(3600000);
  const ScriptResult result = ReadScript(*stub, script);
  ASSERT_TRUE(result.status.ok()) << result.status.error_message();
  ASSERT_EQ(result.chunks.size(), 1u);
  ASSERT_EQ(result.chunks[0].frames_size(), 1);
  EXPECT_EQ(result.chunks[0].frames(0).index(), 3600000u);
  EXPECT_EQ(result.chunks[0].frames(0).time_s(), 3600.0);
}

// behaviour-spec 2.2 over the wire: one target at onset 0 from rest with
// pitch 0 is Synthesize's clip, frame for frame, byte for byte.
TEST_F(SharedServerTest, OneTargetIsSynthesizeOverTheWire) {
  auto stub = server_->NewStub();
  for (v1::SynthesisMode mode :
       {v1::SYNTHESIS_MODE_GAZE_LOCKED, v1::SYNTHESIS_MODE_PAPER,
        v1::SYNTHESIS_MODE_NATURAL}) {
    for (double angle : {-62.5, 7.25, 45.0}) {
      SCOPED_TRACE(::testing::Message() << mode << " angle=" << angle);
      const StreamResult single =
          ReadStream(*stub, MakeRequest(angle, 1.3, 59.94, mode));
      ASSERT_TRUE(single.status.ok());
      v1::GazeScript script;
      auto* t = script.add_targets();
      t->set_yaw_deg(angle);
      t->set_display_time_s(1.3);
      script.set_fps(59.94);
      script.set_mode(mode);
      script.set_frames_per_chunk(7);
      const ScriptResult chunks = ReadScript(*stub, script);
      ASSERT_TRUE(chunks.status.ok());
      std::vector<const v1::HeadEyeFrame*> frames;
      for (const auto& chunk : chunks.chunks) {
        for (const auto& f : chunk.frames()) frames.push_back(&f);
      }
      ASSERT_EQ(frames.size(), single.frames.size());
      for (size_t i = 0; i < frames.size(); ++i) {
        ASSERT_EQ(frames[i]->SerializeAsString(),
                  single.frames[i].SerializeAsString())
            << "frame " << i;
      }
    }
  }
}

// --max_frames_per_call bounds the frames a call asks for, N - start_frame.
TEST(ScriptLimitsTest, FrameCapCountsTheFramesAskedFor) {
  ServerProcess server;
  ASSERT_TRUE(server.Start({"--max_frames_per_call=100"}));
  const ScriptPlan plan =
      ScriptPlanOf(*wire::ScriptFromProto(GoodScript(), DefaultModelTables()));
  ASSERT_GT(plan.frame_count, 100u);
  auto stub = server.NewStub();
  v1::GazeScript script = GoodScript();
  const ScriptResult over = ReadScript(*stub, script);
  EXPECT_EQ(over.status.error_code(), grpc::RESOURCE_EXHAUSTED);
  EXPECT_THAT(over.status.error_message(), HasSubstr("--max_frames_per_call"));
  EXPECT_TRUE(over.chunks.empty());
  script.set_start_frame(plan.frame_count - 100);
  const ScriptResult fits = ReadScript(*stub, script);
  ASSERT_TRUE(fits.status.ok()) << fits.status.error_message();
  uint32_t frames = 0;
  for (const auto& chunk : fits.chunks) frames += chunk.frames_size();
  EXPECT_EQ(frames, 100u);
}

// --- Memory -----------------------------------------------------------------

// The resident set of process `pid`, kB (VmRSS in /proc/<pid>/status).
long RssKb(pid_t pid) {
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  }
  return -1;
}

// A 1-hour, 1000 fps script (3,599,001 frames, about 250 MB on the wire)
// read slowly for a few seconds: the server evaluates chunk by chunk as the
// client reads, so its resident memory stays within a few MB of where it
// started, far below the clip's size; then the client cancels.
TEST(ScriptMemoryTest, ServerMemoryIsBoundedWhileAnHourLongScriptIsReadSlowly) {
  ServerProcess server;
  ASSERT_TRUE(server.Start());
  const pid_t pid = server.process().pid();
  GazeScript script;
  script.targets = {{0.5, 30.0, 10.0, 0.0}, {1800.0, -40.0, -20.0, 0.0}};
  script.fps = 1000.0;
  script.end_time_s = 3599.0;
  script.blinks = true;
  auto stub = server.NewStub();
  grpc::ClientContext context;
  auto reader =
      stub->SynthesizeScript(&context, wire::ScriptToProto(script, 0, 64));
  v1::FrameChunk chunk;
  ASSERT_TRUE(reader->Read(&chunk));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const long before = RssKb(pid);
  ASSERT_GT(before, 0);
  long peak = before;
  uint64_t frames = chunk.frames_size();
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(3);
  while (std::chrono::steady_clock::now() < until) {
    ASSERT_TRUE(reader->Read(&chunk));
    frames += chunk.frames_size();
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
    peak = std::max(peak, RssKb(pid));
  }
  context.TryCancel();
  while (reader->Read(&chunk)) {
  }
  EXPECT_EQ(reader->Finish().error_code(), grpc::CANCELLED);
  // A slow read: far from the whole clip.
  EXPECT_LT(frames, 1000000u);
  // The clip's frames as Frame structs alone would be about 290 MB.
  // Under the sanitizers the server grew by 17 MB (ASan) and 42 MB (TSan)
  // where the release build stays under 16: their bound is under half the
  // clip, which still shows it is not buffered.
  constexpr long kBoundKb = kSanitizedAllocator ? 128 * 1024 : 16 * 1024;
  EXPECT_LT(peak - before, kBoundKb)
      << "before " << before << " kB, peak " << peak << " kB, " << frames
      << " frames read";
  // The server still serves.
  const ScriptResult good = ReadScript(*stub, GoodScript());
  EXPECT_TRUE(good.status.ok()) << good.status.error_message();
}

}  // namespace
}  // namespace headeye::testing
