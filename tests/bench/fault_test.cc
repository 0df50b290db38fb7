// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// headeye_fault (bench/fault/fault.h) kept from rotting: its option checks,
// the frame comparison every received frame goes through, its random
// requests and scripts, and short runs against the real headeye-server:
// one SIGKILL with restart and resume, one SIGTERM under load, and a
// server set up to refuse calls, which the tool must report as a failure.
// Plus the server-child helpers it shares with the service bench.

#include "bench/fault/fault.h"

#include <signal.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <set>
#include <string>

#include "absl/time/time.h"
#include "bench/support/server_child.h"
#include "gmock/gmock.h"
#include "grpcpp/support/status.h"
#include "gtest/gtest.h"
#include "headeye/model/frame.h"
#include "headeye/model/plan.h"
#include "headeye/model/script.h"
#include "proto/wire.h"
#include "tests/support/programs.h"

namespace headeye::bench {
namespace {

using ::testing::HasSubstr;

FaultOptions BaseOptions() {
  FaultOptions options;
  options.server_binary = testing::kServerPath;
  options.streams = 8;
  options.duration = absl::Seconds(5);
  options.warmup = absl::Seconds(1);
  return options;
}

// ---- Options. ----

TEST(FaultOptionsTest, EveryUnusableOptionIsNamed) {
  struct Case {
    const char* name;
    void (*edit)(FaultOptions&);
    const char* message;
  };
  const Case cases[] = {
      {"no server", [](FaultOptions& o) { o.server_binary.clear(); },
       "server_binary or target"},
      {"fault on a target",
       [](FaultOptions& o) {
         o.target = "127.0.0.1:1";
         o.fault = Fault::kSigkill;
       },
       "fault needs a server"},
      {"streams 0", [](FaultOptions& o) { o.streams = 0; }, "streams"},
      {"channels 0", [](FaultOptions& o) { o.channels = 0; }, "channels"},
      {"duration 0", [](FaultOptions& o) { o.duration = absl::ZeroDuration(); },
       "duration"},
      {"warmup < 0", [](FaultOptions& o) { o.warmup = -absl::Seconds(1); },
       "warmup"},
      {"script_fraction > 1", [](FaultOptions& o) { o.script_fraction = 1.5; },
       "script_fraction"},
      {"script_fraction NaN",
       [](FaultOptions& o) {
         o.script_fraction = std::numeric_limits<double>::quiet_NaN();
       },
       "script_fraction"},
      {"slow_fraction < 0", [](FaultOptions& o) { o.slow_fraction = -0.1; },
       "slow_fraction"},
      {"slow_fps 0", [](FaultOptions& o) { o.slow_fps = 0; }, "slow_fps"},
      {"slow_min_frames over 4000",
       [](FaultOptions& o) {
         o.slow_clip_s = 10;
         o.slow_min_frames = 4001;
       },
       "slow_min_frames"},
      {"slow_min_frames over the longest slow clip",
       [](FaultOptions& o) {
         o.slow_fps = 100;
         o.slow_clip_s = 5;
       },
       "slow_min_frames"},
      {"slow clips under 100 frames",
       [](FaultOptions& o) {
         o.slow_fps = 10;
         o.slow_clip_s = 5;
       },
       "slow_clip_s"},
      {"fault_count 0",
       [](FaultOptions& o) {
         o.fault = Fault::kSigterm;
         o.fault_count = 0;
       },
       "fault_count"},
      {"shutdown_grace < 0",
       [](FaultOptions& o) { o.shutdown_grace = -absl::Seconds(1); },
       "shutdown_grace"},
      {"max_fd_growth < 0", [](FaultOptions& o) { o.max_fd_growth = -1; },
       "max_fd_growth"},
  };
  for (const Case& c : cases) {
    FaultOptions options = BaseOptions();
    c.edit(options);
    const absl::Status status = ValidateFaultOptions(options);
    EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument) << c.name;
    EXPECT_THAT(status.message(), HasSubstr(c.message)) << c.name;
    EXPECT_EQ(RunFault(options).status().code(),
              absl::StatusCode::kInvalidArgument)
        << c.name;
  }
  EXPECT_TRUE(ValidateFaultOptions(BaseOptions()).ok());
}

TEST(FaultOptionsTest, FaultNamesRoundTrip) {
  for (Fault f : {Fault::kNone, Fault::kSigterm, Fault::kSigkill}) {
    absl::StatusOr<Fault> parsed = ParseFault(FaultName(f));
    ASSERT_TRUE(parsed.ok());
    EXPECT_EQ(*parsed, f);
  }
  EXPECT_THAT(ParseFault("SIGKILL").status().message(),
              HasSubstr("none, sigterm or sigkill"));
  EXPECT_FALSE(ParseFault("").ok());
}

// ---- The frame comparison. ----

Frame ScriptFrame() {
  GazeScript script;
  script.targets = {{0.1, 40.0, 20.0, 0.0}, {0.6, -30.0, -10.0, 0.0}};
  script.fps = 60;
  script.mode = SynthesisMode::kNatural;
  script.blinks = true;
  script.seed = 3;
  absl::StatusOr<ScriptPlan> plan = MakeScriptPlan(script);
  EXPECT_TRUE(plan.ok()) << plan.status();
  return EvaluateScriptFrame(*plan, 40);  // Mid-shift: no field is 0.
}

TEST(CompareFrameTest, TheSameFrameMatches) {
  const Frame frame = ScriptFrame();
  v1::HeadEyeFrame proto;
  wire::FrameToProto(frame, &proto);
  EXPECT_TRUE(CompareFrame(frame, proto).ok());
}

TEST(CompareFrameTest, OneBitOffInAnyDoubleIsNamed) {
  const Frame frame = ScriptFrame();
  for (const auto& [name, field] : bench::kFrameDoubles) {
    Frame sent = frame;
    sent.*field = std::nextafter(sent.*field, 1e300);  // The last bit.
    v1::HeadEyeFrame proto;
    wire::FrameToProto(sent, &proto);
    const absl::Status status = CompareFrame(frame, proto);
    EXPECT_EQ(status.code(), absl::StatusCode::kDataLoss) << name;
    EXPECT_THAT(status.message(), HasSubstr(name));
  }
}

TEST(CompareFrameTest, MinusZeroIsNotZero) {
  Frame frame;  // A single shift's pitch fields are +0.0.
  frame.index = 5;
  Frame sent = frame;
  sent.head_pitch_deg = -0.0;
  v1::HeadEyeFrame proto;
  wire::FrameToProto(sent, &proto);
  EXPECT_THAT(CompareFrame(frame, proto).message(),
              HasSubstr("head_pitch_deg"));
}

TEST(CompareFrameTest, IndexPhasesAndTargetAreCompared) {
  const Frame frame = ScriptFrame();
  auto check = [&](void (*edit)(v1::HeadEyeFrame&), const char* field) {
    v1::HeadEyeFrame proto;
    wire::FrameToProto(frame, &proto);
    edit(proto);
    EXPECT_THAT(CompareFrame(frame, proto).message(), HasSubstr(field));
  };
  check([](v1::HeadEyeFrame& p) { p.set_index(p.index() + 1); }, "index");
  check(
      [](v1::HeadEyeFrame& p) {
        p.set_eye_phase(p.eye_phase() == v1::EYE_PHASE_VOR
                            ? v1::EYE_PHASE_FIXATION
                            : v1::EYE_PHASE_VOR);
      },
      "eye_phase");
  check(
      [](v1::HeadEyeFrame& p) {
        p.set_head_phase(p.head_phase() == v1::HEAD_PHASE_HOLD
                             ? v1::HEAD_PHASE_MOVEMENT
                             : v1::HEAD_PHASE_HOLD);
      },
      "head_phase");
  check([](v1::HeadEyeFrame& p) { p.set_target_index(p.target_index() + 1); },
        "target_index");
  // A phase the server never sends is refused before any comparison.
  v1::HeadEyeFrame proto;
  wire::FrameToProto(frame, &proto);
  proto.set_eye_phase(v1::EYE_PHASE_UNSPECIFIED);
  EXPECT_FALSE(CompareFrame(frame, proto).ok());
}

// ---- The random requests and scripts. ----

TEST(RandomJobsTest, RequestsAreValidInEveryModeWithinTheFrameCap) {
  std::mt19937_64 rng(7);
  std::set<int> modes;
  int resumed = 0;
  for (int i = 0; i < 3000; ++i) {
    const uint32_t cap = i % 2 == 0 ? 8000 : kMaxScriptFrames;
    const uint32_t least = i % 3 == 0 ? 2000 : 0;
    const v1::GazeRequest request = RandomRequest(rng, least, cap);
    absl::StatusOr<GazeRequest> model = wire::RequestFromProto(request);
    ASSERT_TRUE(model.ok()) << model.status() << request.ShortDebugString();
    absl::StatusOr<GazePlan> plan = MakeGazePlan(*model);
    ASSERT_TRUE(plan.ok()) << plan.status();
    EXPECT_LE(plan->frame_count, cap);
    EXPECT_GE(plan->frame_count - request.start_frame(), least);
    EXPECT_TRUE(CheckStartFrame(*plan, request.start_frame()).ok());
    modes.insert(request.mode());
    if (request.start_frame() > 0) ++resumed;
  }
  EXPECT_EQ(modes, (std::set<int>{v1::SYNTHESIS_MODE_GAZE_LOCKED,
                                  v1::SYNTHESIS_MODE_PAPER,
                                  v1::SYNTHESIS_MODE_NATURAL}));
  EXPECT_GT(resumed, 150);  // About a tenth start past frame 0.
  EXPECT_LT(resumed, 450);
}

TEST(RandomJobsTest, ScriptsAreValidAndVaried) {
  std::mt19937_64 rng(11);
  std::set<int> modes, target_counts;
  int blinks = 0, chunked = 0, started_later = 0;
  for (int i = 0; i < 1000; ++i) {
    const uint32_t least = i % 3 == 0 ? 2000 : 0;
    const v1::GazeScript script = RandomScript(rng, least, 8000);
    absl::StatusOr<GazeScript> model =
        wire::ScriptFromProto(script, DefaultModelTables());
    ASSERT_TRUE(model.ok()) << model.status() << script.ShortDebugString();
    absl::StatusOr<ScriptPlan> plan = MakeScriptPlan(*model);
    ASSERT_TRUE(plan.ok()) << plan.status();
    EXPECT_LE(plan->frame_count, 8000u);
    EXPECT_GE(plan->frame_count - script.start_frame(), least);
    EXPECT_TRUE(CheckScriptStartFrame(*plan, script.start_frame()).ok());
    modes.insert(script.mode());
    target_counts.insert(script.targets_size());
    blinks += script.blinks();
    chunked += script.frames_per_chunk() != 0;
    started_later += script.start_frame() > 0;
  }
  EXPECT_EQ(modes.size(), 3u);
  EXPECT_EQ(target_counts, (std::set<int>{1, 2, 3, 4, 5, 6}));
  EXPECT_GT(blinks, 300);
  EXPECT_GT(chunked, 300);
  EXPECT_GT(started_later, 50);
}

// ---- Short runs on the real server. ----

TEST(RunFaultTest, SigkillAndRestartLosesAndDuplicatesNothing) {
  FaultOptions options = BaseOptions();
  options.fault = Fault::kSigkill;
  options.fault_count = 1;
  absl::StatusOr<FaultReport> report = RunFault(options);
  ASSERT_TRUE(report.ok()) << report.status();
  EXPECT_TRUE(report->ok()) << FormatReport(options, *report);
  EXPECT_GT(report->frames_checked, 10000u);
  EXPECT_EQ(report->mismatches + report->lost + report->duplicated, 0u);
  EXPECT_EQ(report->completed, report->started);
  EXPECT_GT(report->synthesize, 0u);
  EXPECT_GT(report->scripts, 0u);
  EXPECT_GT(report->slow, 0u);
  ASSERT_EQ(report->faults.size(), 1u);
  const FaultEvent& kill = report->faults[0];
  EXPECT_EQ(kill.exit.signal, SIGKILL);
  EXPECT_TRUE(kill.restarted);
  EXPECT_GT(kill.in_flight, 0);
  // Every call the kill ended was made again from its next frame.
  uint64_t ended_by_fault = 0;
  for (const auto& [code, n] : report->fault_codes) {
    EXPECT_TRUE(code == grpc::StatusCode::UNAVAILABLE ||
                code == grpc::StatusCode::CANCELLED)
        << code;
    ended_by_fault += n;
  }
  EXPECT_EQ(report->resumes,
            ended_by_fault + report->unavailable_outside_faults);
  ASSERT_EQ(report->lives.size(), 2u);
  EXPECT_NE(report->lives[0].pid, report->lives[1].pid);
  EXPECT_TRUE(report->lives[1].exit.exited);  // The final SIGTERM: exit 0.
  EXPECT_EQ(report->lives[1].exit.exit_code, 0);
  EXPECT_GT(report->server_cpu_s, 0);
  for (const ServerLife& life : report->lives) {
    ASSERT_FALSE(life.samples.empty());
    EXPECT_GT(life.samples.front().memory.rss_kib, 1024);
    EXPECT_GT(life.samples.front().fds, 2);
  }
}

TEST(RunFaultTest, SigtermUnderLoadDrainsWithinTheGraceAndExitsZero) {
  FaultOptions options = BaseOptions();
  options.duration = absl::Seconds(4);
  options.slow_fraction = 0.5;
  options.fault = Fault::kSigterm;
  options.shutdown_grace = absl::Seconds(1);
  absl::StatusOr<FaultReport> report = RunFault(options);
  ASSERT_TRUE(report.ok()) << report.status();
  EXPECT_TRUE(report->ok()) << FormatReport(options, *report);
  ASSERT_EQ(report->faults.size(), 1u);
  const FaultEvent& term = report->faults[0];
  EXPECT_TRUE(term.exit.exited);
  EXPECT_EQ(term.exit.exit_code, 0);
  EXPECT_LT(term.stop_s, 1.0 + 2.0);
  EXPECT_GT(term.in_flight, 0);
  int cut = 0;
  for (const auto& [code, n] : term.cut) cut += n;
  EXPECT_LE(term.completed + cut, term.in_flight);
  EXPECT_EQ(report->completed, report->started);
}

TEST(RunFaultTest, RefusedCallsFailTheRun) {
  // Scripts over 200 frames are refused (RESOURCE_EXHAUSTED): no fault
  // explains that, so the run fails and says so.
  FaultOptions options = BaseOptions();
  options.streams = 4;
  options.duration = absl::Seconds(1);
  options.slow_fraction = 0;
  options.server_args = {"--max_frames_per_call=200"};
  absl::StatusOr<FaultReport> report = RunFault(options);
  ASSERT_TRUE(report.ok()) << report.status();
  EXPECT_FALSE(report->ok());
  EXPECT_GT(report->failed_codes[grpc::StatusCode::RESOURCE_EXHAUSTED], 0u);
  EXPECT_GT(report->completed, 0u);  // The short ones still pass.
  const std::string text = FormatReport(options, *report);
  EXPECT_THAT(text, HasSubstr("result: FAIL"));
  EXPECT_THAT(text, HasSubstr("unexpected RESOURCE_EXHAUSTED"));
}

TEST(RunFaultTest, AServerThatDoesNotStartIsAnError) {
  FaultOptions options = BaseOptions();
  options.server_binary = "/nonexistent/headeye-server";
  EXPECT_EQ(RunFault(options).status().code(), absl::StatusCode::kUnavailable);
}

// ---- The server-child helpers. ----

TEST(ServerChildTest, ProcReadersSeeThisProcess) {
  absl::StatusOr<ProcessMemory> memory = ReadProcessMemory(getpid());
  ASSERT_TRUE(memory.ok()) << memory.status();
  EXPECT_GT(memory->rss_kib, 0);
  EXPECT_GE(memory->hwm_kib, memory->rss_kib);
  absl::StatusOr<int> fds = CountOpenFds(getpid());
  ASSERT_TRUE(fds.ok());
  const int extra = dup(STDOUT_FILENO);
  EXPECT_EQ(*CountOpenFds(getpid()), *fds + 1);
  close(extra);
  absl::StatusOr<double> cpu = ProcessCpuSeconds(getpid());
  ASSERT_TRUE(cpu.ok());
  EXPECT_GE(*cpu, 0);
  EXPECT_FALSE(ReadProcessMemory(-1).ok());
  EXPECT_FALSE(CountOpenFds(-1).ok());
}

TEST(ServerChildTest, AChildThatExitsBeforeServingIsReported) {
  ServerChild child;
  const std::string port_file =
      absl::StrCat(::testing::TempDir(), "/no_port.", getpid());
  const absl::Status status = child.Start({"/bin/false"}, port_file);
  EXPECT_EQ(status.code(), absl::StatusCode::kUnavailable);
  EXPECT_THAT(status.message(), HasSubstr("exit 1"));
  EXPECT_FALSE(child.running());
  EXPECT_EQ(child.Start({"/nonexistent"}, port_file).code(),
            absl::StatusCode::kUnavailable);
}

TEST(ServerChildTest, DescribesExits) {
  ChildExit exit;
  exit.exited = true;
  exit.exit_code = 3;
  EXPECT_EQ(DescribeExit(exit), "exit 3");
  exit.exited = false;
  exit.signal = SIGKILL;
  EXPECT_EQ(DescribeExit(exit), "killed by SIGKILL");
}

}  // namespace
}  // namespace headeye::bench
