// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// headeye_service_bench: drives N concurrent Synthesize streams over
// loopback for a fixed time against
//   service       the real headeye-server binary (child process),
//   floor         a bare gRPC server in this tool (child process) that
//                 streams pre-built frames of the same request, so the same
//                 bytes, with the same write strategy (initial metadata
//                 first, buffer_hint on all but the last frame, the last
//                 with the status), and nothing else: no model, no
//                 conversion, no validation, no health or reflection,
//   floor_nohint  the same floor writing each frame on its own (no
//                 buffer_hint): what the write strategy is worth,
// one after another, with the same client. Reports frames/s, streams/s,
// time to first and to last frame (p50/p90/p99), and the server's CPU time
// (from /proc), hence streams and frames per server-CPU-second: the
// "per core" figures. With --pin the server runs on CPU 1 and this client
// on CPU 0.
//
// Script mode (--targets=script,script_floor): the same with SynthesizeScript
// streams of a fixed gaze script (--script_seconds long at --fps, a target
// every 0.8 s in yaw and pitch, blinks on) in chunks of --frames_per_chunk
// (0: the server's default) against
//   script        the real headeye-server,
//   script_floor  the floor streaming the same pre-built FrameChunks with
//                 the same write strategy.
//
// The servers run as children so their CPU time is theirs alone; the floor
// child is this binary started with --serve_floor.

#include <sched.h>
#include <signal.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <iostream>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "absl/flags/flag.h"
#include "absl/flags/parse.h"
#include "absl/flags/usage.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"
#include "absl/time/clock.h"
#include "absl/time/time.h"
#include "bench/support/server_child.h"
#include "common/atomic_file.h"
#include "common/flag_names.h"
#include "common/heap.h"
#include "grpcpp/grpcpp.h"
#include "headeye/model/frame.h"
#include "headeye/model/plan.h"
#include "headeye/model/script.h"
#include "headeye/v1/headeye.grpc.pb.h"
#include "proto/wire.h"

ABSL_FLAG(int, streams, 16, "Concurrent streams (each back to back), >= 1.");
ABSL_FLAG(int, channels, 4,
          "Client connections the streams are spread over, >= 1.");
ABSL_FLAG(absl::Duration, duration, absl::Seconds(5),
          "Measured time per target, > 0 (after --warmup).");
ABSL_FLAG(absl::Duration, warmup, absl::Seconds(1),
          "Load before measuring, per target, >= 0.");
ABSL_FLAG(double, angle, 55, "Request: target yaw, degrees, [-90, 90].");
ABSL_FLAG(double, display_time, 2.0, "Request: display time, s, (0, 60].");
ABSL_FLAG(double, fps, 60, "Request: frame rate, Hz, (0, 1000].");
ABSL_FLAG(std::string, mode, "paper", "Request: gaze_locked or paper.");
ABSL_FLAG(std::string, targets, "service,floor,floor_nohint",
          "Comma-separated: service, floor, floor_nohint, script, "
          "script_floor.");
ABSL_FLAG(double, script_seconds, 60,
          "Script targets: the script's length, s, (0, 3600].");
ABSL_FLAG(uint32_t, frames_per_chunk, 0,
          "Script targets: frames per FrameChunk, 0 (the server's default) "
          "or 1 .. 4096.");
ABSL_FLAG(uint32_t, floor_chunk, 256,
          "Internal: the script floor's chunk size (the server's for 0).");
ABSL_FLAG(std::string, server_binary, HEADEYE_SERVER_PATH,
          "The headeye-server binary for the service target.");
ABSL_FLAG(bool, pin, true,
          "Pin the server to CPU 1 and the client to CPU 0 (needs 2 CPUs).");
ABSL_FLAG(int, heap_retain_mib, headeye::kDefaultHeapRetainMib,
          "Freed heap memory each malloc arena of this client and of the "
          "floor keeps, MiB, as headeye-server's flag of that name and with "
          "its default, which the service target gets; 0 = glibc's "
          "defaults. [0, 2047].");
// Internal: run the floor server in this process.
ABSL_FLAG(std::string, serve_floor, "",
          "Internal: serve the floor, writing the bound port to this file.");
ABSL_FLAG(bool, floor_buffer_hint, true,
          "Internal: the floor coalesces writes with buffer_hint.");

namespace headeye::bench {
namespace {

using Clock = std::chrono::steady_clock;

// The server's frames_per_chunk for 0 (server/service.h,
// kDefaultFramesPerChunk); the bench does not link the server library.
constexpr uint32_t kServerDefaultChunk = 256;

absl::StatusOr<v1::GazeRequest> BenchRequest() {
  v1::GazeRequest request;
  request.set_angle_deg(absl::GetFlag(FLAGS_angle));
  request.set_display_time_s(absl::GetFlag(FLAGS_display_time));
  request.set_fps(absl::GetFlag(FLAGS_fps));
  const std::string mode = absl::GetFlag(FLAGS_mode);
  if (mode != "paper" && mode != "gaze_locked") {
    return absl::InvalidArgumentError("--mode: gaze_locked or paper");
  }
  request.set_mode(mode == "paper" ? v1::SYNTHESIS_MODE_PAPER
                                   : v1::SYNTHESIS_MODE_GAZE_LOCKED);
  absl::StatusOr<GazeRequest> model_request = wire::RequestFromProto(request);
  if (!model_request.ok()) return model_request.status();
  return request;
}

// The script targets' script: a target every 0.8 s, alternating sides and
// heights, over --script_seconds at --fps, in --mode, with blinks.
absl::StatusOr<v1::GazeScript> BenchScript() {
  absl::StatusOr<v1::GazeRequest> request = BenchRequest();
  if (!request.ok()) return request.status();
  GazeScript script;
  const double seconds = absl::GetFlag(FLAGS_script_seconds);
  for (int k = 0; k * 0.8 < seconds - 1.0 && k < 10000; ++k) {
    script.targets.push_back({0.25 + 0.8 * k, k % 2 == 0 ? 35.0 : -30.0,
                              (k % 3) * 15.0 - 15.0, 0.0});
  }
  if (script.targets.empty()) script.targets.push_back({0.0, 35.0, 10.0, 0.0});
  script.fps = request->fps();
  script.mode = request->mode() == v1::SYNTHESIS_MODE_PAPER
                    ? SynthesisMode::kPaper
                    : SynthesisMode::kGazeLocked;
  script.end_time_s = seconds;
  script.blinks = true;
  script.seed = 1;
  v1::GazeScript proto =
      wire::ScriptToProto(script, 0, absl::GetFlag(FLAGS_frames_per_chunk));
  absl::StatusOr<GazeScript> checked =
      wire::ScriptFromProto(proto, DefaultModelTables());
  if (!checked.ok()) return checked.status();
  return proto;
}

absl::StatusOr<ScriptPlan> BenchScriptPlan(const v1::GazeScript& proto) {
  absl::StatusOr<GazeScript> script =
      wire::ScriptFromProto(proto, DefaultModelTables());
  if (!script.ok()) return script.status();
  return MakeScriptPlan(*script);
}

// ---- The floor: pre-built frames, the service's write strategy. ----

class FloorService final : public v1::HeadEyeService::CallbackService {
 public:
  FloorService(std::vector<v1::HeadEyeFrame> frames,
               std::vector<v1::FrameChunk> chunks, bool buffer_hint)
      : frames_(std::move(frames)),
        chunks_(std::move(chunks)),
        buffer_hint_(buffer_hint) {}

  // The script's pre-built chunks from the first; start_frame is not
  // honoured (the bench always starts at 0).
  grpc::ServerWriteReactor<v1::FrameChunk>* SynthesizeScript(
      grpc::CallbackServerContext* /*context*/,
      const v1::GazeScript* /*request*/) override {
    return new ChunkWriter(this);
  }

  grpc::ServerWriteReactor<v1::HeadEyeFrame>* Synthesize(
      grpc::CallbackServerContext* /*context*/,
      const v1::GazeRequest* request) override {
    return new Writer(
        this, std::min<size_t>(request->start_frame(), frames_.size() - 1));
  }

 private:
  class Writer final : public grpc::ServerWriteReactor<v1::HeadEyeFrame> {
   public:
    Writer(FloorService* service, size_t first)
        : service_(service), next_(first) {
      StartSendInitialMetadata();
    }
    void OnSendInitialMetadataDone(bool ok) override {
      ok ? WriteNext() : Finish(grpc::Status::CANCELLED);
    }
    void OnWriteDone(bool ok) override {
      ok ? WriteNext() : Finish(grpc::Status::CANCELLED);
    }
    void OnDone() override { delete this; }

   private:
    void WriteNext() {
      const std::vector<v1::HeadEyeFrame>& frames = service_->frames_;
      const v1::HeadEyeFrame* frame = &frames[next_++];
      if (next_ == frames.size()) {
        StartWriteAndFinish(frame, grpc::WriteOptions(), grpc::Status::OK);
      } else if (service_->buffer_hint_) {
        StartWrite(frame, grpc::WriteOptions().set_buffer_hint());
      } else {
        StartWrite(frame);
      }
    }
    FloorService* const service_;
    size_t next_;
  };

  class ChunkWriter final : public grpc::ServerWriteReactor<v1::FrameChunk> {
   public:
    explicit ChunkWriter(FloorService* service) : service_(service) {
      StartSendInitialMetadata();
    }
    void OnSendInitialMetadataDone(bool ok) override {
      ok ? WriteNext() : Finish(grpc::Status::CANCELLED);
    }
    void OnWriteDone(bool ok) override {
      ok ? WriteNext() : Finish(grpc::Status::CANCELLED);
    }
    void OnDone() override { delete this; }

   private:
    void WriteNext() {
      const std::vector<v1::FrameChunk>& chunks = service_->chunks_;
      const v1::FrameChunk* chunk = &chunks[next_++];
      if (next_ == chunks.size()) {
        StartWriteAndFinish(chunk, grpc::WriteOptions(), grpc::Status::OK);
      } else {
        StartWrite(chunk, grpc::WriteOptions().set_buffer_hint());
      }
    }
    FloorService* const service_;
    size_t next_ = 0;
  };

  const std::vector<v1::HeadEyeFrame> frames_;
  const std::vector<v1::FrameChunk> chunks_;
  const bool buffer_hint_;
};

int ServeFloor(const std::string& port_file) {
  absl::StatusOr<v1::GazeRequest> request = BenchRequest();
  if (!request.ok()) {
    std::cerr << request.status().message() << "\n";
    return 2;
  }
  absl::StatusOr<GazePlan> plan =
      MakeGazePlan(*wire::RequestFromProto(*request));
  std::vector<v1::HeadEyeFrame> frames(plan->frame_count);
  for (uint32_t i = 0; i < plan->frame_count; ++i) {
    wire::FrameToProto(EvaluateFrame(*plan, i), &frames[i]);
  }
  std::vector<v1::FrameChunk> chunks;
  if (absl::StatusOr<v1::GazeScript> script = BenchScript(); script.ok()) {
    absl::StatusOr<ScriptPlan> script_plan = BenchScriptPlan(*script);
    const uint32_t per_chunk = absl::GetFlag(FLAGS_floor_chunk);
    std::vector<Frame> chunk_frames(per_chunk);
    for (uint32_t first = 0; first < script_plan->frame_count;
         first += per_chunk) {
      const uint32_t count =
          std::min(per_chunk, script_plan->frame_count - first);
      absl::Span<Frame> span(chunk_frames.data(), count);
      EvaluateScriptFrames(*script_plan, first, span);
      wire::FramesToChunk(span, &chunks.emplace_back());
    }
  }
  FloorService service(std::move(frames), std::move(chunks),
                       absl::GetFlag(FLAGS_floor_buffer_hint));
  int port = 0;
  grpc::ServerBuilder builder;
  builder.AddListeningPort("127.0.0.1:0", grpc::InsecureServerCredentials(),
                           &port);
  builder.RegisterService(&service);
  builder.AddChannelArgument(GRPC_ARG_MAX_CONCURRENT_STREAMS, 1000);
  builder.AddChannelArgument(GRPC_ARG_ALLOW_REUSEPORT, 0);
  std::unique_ptr<grpc::Server> server = builder.BuildAndStart();
  if (server == nullptr || port == 0) return 1;
  if (!headeye::WriteFileAtomically(port_file, absl::StrCat(port, "\n")).ok()) {
    return 1;
  }
  sigset_t stop;
  sigemptyset(&stop);
  sigaddset(&stop, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop, nullptr);
  int signal = 0;
  sigwait(&stop, &signal);
  server->Shutdown(std::chrono::system_clock::now());
  return 0;
}

// ---- The driver. ----

// Pins thread `pid` (0: the calling thread) to `cpu`; threads it starts
// later, and processes it spawns, inherit that.
bool PinTo(pid_t pid, int cpu) {
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  return sched_setaffinity(pid, sizeof set, &set) == 0;
}

double Percentile(std::vector<double> values, double p) {
  if (values.empty()) return 0;
  std::sort(values.begin(), values.end());
  const size_t k = std::min(values.size() - 1,
                            static_cast<size_t>(p * (values.size() - 1) + 0.5));
  return values[k];
}

struct StreamStats {
  double first_us;  // Call start to the first frame.
  double last_us;   // Call start to the last frame.
};

class Driver;

// One stream: reads every frame, checks the indices, reports on OnDone.
class StreamCall final : public grpc::ClientReadReactor<v1::HeadEyeFrame> {
 public:
  StreamCall(Driver* driver, int slot, v1::HeadEyeService::Stub* stub,
             const v1::GazeRequest& request);
  void OnReadDone(bool ok) override;
  void OnDone(const grpc::Status& status) override;

 private:
  Driver* const driver_;
  const int slot_;
  grpc::ClientContext context_;
  const v1::GazeRequest request_;
  v1::HeadEyeFrame frame_;
  uint32_t frames_ = 0;
  bool in_order_ = true;
  Clock::time_point start_, first_, last_;
};

class Driver {
 public:
  // `stubs` must outlive the driver.
  // With `script` set, the streams are SynthesizeScript calls of it.
  Driver(const std::vector<std::unique_ptr<v1::HeadEyeService::Stub>>& stubs,
         v1::GazeRequest request, uint32_t frame_count,
         const v1::GazeScript* script = nullptr)
      : stubs_(stubs),
        request_(std::move(request)),
        frame_count_(frame_count),
        script_(script) {}

  // Runs `streams` slots back to back until `until`; blocks until all are
  // done.
  void Run(int streams, Clock::time_point until) {
    until_ = until;
    active_ = streams;
    for (int s = 0; s < streams; ++s) StartOne(s);
    std::unique_lock<std::mutex> lock(mu_);
    done_.wait(lock, [this] { return active_ == 0; });
  }

  void Finished(int slot, const grpc::Status& status, uint32_t frames,
                bool in_order, const StreamStats& stats) {
    {
      std::lock_guard<std::mutex> lock(mu_);
      if (status.ok() && frames == frame_count_ && in_order) {
        stats_.push_back(stats);
        frames_ += frames;
      } else {
        ++errors_;
        if (errors_ <= 3) {
          std::cerr << "stream error: " << status.error_code() << " "
                    << status.error_message() << " frames " << frames << "\n";
        }
      }
    }
    if (Clock::now() < until_) {
      StartOne(slot);
      return;
    }
    std::lock_guard<std::mutex> lock(mu_);
    if (--active_ == 0) done_.notify_all();
  }

  std::vector<StreamStats> TakeStats() {
    std::lock_guard<std::mutex> lock(mu_);
    return std::move(stats_);
  }
  uint64_t frames() const { return frames_; }
  uint64_t errors() const { return errors_; }

 private:
  void StartOne(int slot);

  const std::vector<std::unique_ptr<v1::HeadEyeService::Stub>>& stubs_;
  const v1::GazeRequest request_;
  const uint32_t frame_count_;
  const v1::GazeScript* const script_;
  Clock::time_point until_;
  std::mutex mu_;
  std::condition_variable done_;
  int active_ = 0;
  std::vector<StreamStats> stats_;
  uint64_t frames_ = 0;
  uint64_t errors_ = 0;
};

StreamCall::StreamCall(Driver* driver, int slot, v1::HeadEyeService::Stub* stub,
                       const v1::GazeRequest& request)
    : driver_(driver), slot_(slot), request_(request), start_(Clock::now()) {
  context_.set_deadline(std::chrono::system_clock::now() +
                        std::chrono::seconds(60));
  stub->async()->Synthesize(&context_, &request_, this);
  StartRead(&frame_);
  StartCall();
}

void StreamCall::OnReadDone(bool ok) {
  if (!ok) return;  // OnDone follows with the status.
  const Clock::time_point now = Clock::now();
  if (frames_ == 0) first_ = now;
  last_ = now;
  in_order_ = in_order_ && frame_.index() == request_.start_frame() + frames_;
  ++frames_;
  StartRead(&frame_);
}

void StreamCall::OnDone(const grpc::Status& status) {
  const StreamStats stats{
      std::chrono::duration<double, std::micro>(first_ - start_).count(),
      std::chrono::duration<double, std::micro>(last_ - start_).count()};
  driver_->Finished(slot_, status, frames_, in_order_, stats);
  delete this;
}

// One script stream: reads every chunk, checks the frames' indices.
class ScriptCall final : public grpc::ClientReadReactor<v1::FrameChunk> {
 public:
  ScriptCall(Driver* driver, int slot, v1::HeadEyeService::Stub* stub,
             const v1::GazeScript& script)
      : driver_(driver), slot_(slot), script_(script), start_(Clock::now()) {
    context_.set_deadline(std::chrono::system_clock::now() +
                          std::chrono::seconds(600));
    stub->async()->SynthesizeScript(&context_, &script_, this);
    StartRead(&chunk_);
    StartCall();
  }
  void OnReadDone(bool ok) override {
    if (!ok) return;
    const Clock::time_point now = Clock::now();
    if (frames_ == 0) first_ = now;
    last_ = now;
    in_order_ = in_order_ && chunk_.frames_size() > 0;
    for (const v1::HeadEyeFrame& f : chunk_.frames()) {
      in_order_ = in_order_ && f.index() == frames_;
      ++frames_;
    }
    StartRead(&chunk_);
  }
  void OnDone(const grpc::Status& status) override;

 private:
  Driver* const driver_;
  const int slot_;
  grpc::ClientContext context_;
  const v1::GazeScript script_;
  v1::FrameChunk chunk_;
  uint32_t frames_ = 0;
  bool in_order_ = true;
  Clock::time_point start_, first_, last_;
};

void ScriptCall::OnDone(const grpc::Status& status) {
  const StreamStats stats{
      std::chrono::duration<double, std::micro>(first_ - start_).count(),
      std::chrono::duration<double, std::micro>(last_ - start_).count()};
  driver_->Finished(slot_, status, frames_, in_order_, stats);
  delete this;
}

void Driver::StartOne(int slot) {
  if (script_ != nullptr) {
    new ScriptCall(this, slot, stubs_[slot % stubs_.size()].get(), *script_);
    return;
  }
  new StreamCall(this, slot, stubs_[slot % stubs_.size()].get(), request_);
}

struct TargetResult {
  std::string name;
  double seconds = 0;
  uint64_t streams = 0;
  uint64_t frames = 0;
  uint64_t errors = 0;
  double server_cpu_s = 0;
  double client_cpu_s = 0;
  std::vector<double> first_us, last_us;
};

double ProcessCpuSeconds() {
  rusage usage;
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_utime.tv_sec + usage.ru_stime.tv_sec +
         1e-6 * (usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

absl::StatusOr<TargetResult> RunTarget(const std::string& name,
                                       const v1::GazeRequest& request,
                                       uint32_t frame_count,
                                       const v1::GazeScript* script) {
  const bool is_script = name == "script" || name == "script_floor";
  if (is_script) {
    absl::StatusOr<ScriptPlan> plan = BenchScriptPlan(*script);
    if (!plan.ok()) return plan.status();
    frame_count = plan->frame_count;
  }
  const std::string port_file =
      absl::StrCat("/tmp/headeye_service_bench.", getpid(), ".", name, ".port");
  std::vector<std::string> argv;
  if (name == "service" || name == "script") {
    argv = {absl::GetFlag(FLAGS_server_binary), "--listen=127.0.0.1:0",
            "--port_file=" + port_file, "--log_level=warn",
            "--max_concurrent_streams=1000"};
  } else if (name == "floor" || name == "floor_nohint" ||
             name == "script_floor") {
    argv = {
        "/proc/self/exe",
        "--serve_floor=" + port_file,
        absl::StrCat("--floor_buffer_hint=", name == "floor"),
        absl::StrCat("--heap_retain_mib=",
                     absl::GetFlag(FLAGS_heap_retain_mib)),
        absl::StrCat("--angle=", request.angle_deg()),
        absl::StrCat("--display_time=", request.display_time_s()),
        absl::StrCat("--fps=", request.fps()),
        "--mode=" + absl::GetFlag(FLAGS_mode),
        absl::StrCat("--script_seconds=", absl::GetFlag(FLAGS_script_seconds)),
        absl::StrCat("--frames_per_chunk=",
                     absl::GetFlag(FLAGS_frames_per_chunk)),
        absl::StrCat("--floor_chunk=",
                     absl::GetFlag(FLAGS_frames_per_chunk) == 0
                         ? kServerDefaultChunk
                         : absl::GetFlag(FLAGS_frames_per_chunk))};
  } else {
    return absl::InvalidArgumentError(
        absl::StrCat("--targets: unknown target '", name, "'"));
  }
  ServerChild server;
  // A child inherits the affinity of the thread that spawns it, and every
  // thread it starts inherits it in turn: spawn from CPU 1, come back.
  const bool pin = absl::GetFlag(FLAGS_pin);
  if (pin) PinTo(0, 1);
  const absl::Status started = server.Start(argv, port_file);
  if (pin) PinTo(0, 0);
  if (!started.ok()) return started;
  std::remove(port_file.c_str());

  std::vector<std::unique_ptr<v1::HeadEyeService::Stub>> stubs;
  for (int c = 0; c < absl::GetFlag(FLAGS_channels); ++c) {
    grpc::ChannelArguments args;
    // One connection per channel: no sharing of subchannels between them.
    args.SetInt(GRPC_ARG_USE_LOCAL_SUBCHANNEL_POOL, 1);
    stubs.push_back(v1::HeadEyeService::NewStub(
        grpc::CreateCustomChannel(absl::StrCat("127.0.0.1:", server.port()),
                                  grpc::InsecureChannelCredentials(), args)));
  }
  const int streams = absl::GetFlag(FLAGS_streams);
  // Warm-up on the same connections: established, flow-control windows
  // grown, server threads started.
  {
    Driver warmup(stubs, request, frame_count, is_script ? script : nullptr);
    warmup.Run(streams, Clock::now() + absl::ToChronoNanoseconds(
                                           absl::GetFlag(FLAGS_warmup)));
  }
  Driver driver(stubs, request, frame_count, is_script ? script : nullptr);

  TargetResult result;
  result.name = name;
  const double server_cpu_0 = server.CpuSeconds();
  const double client_cpu_0 = ProcessCpuSeconds();
  const uint64_t frames_0 = driver.frames();
  const uint64_t errors_0 = driver.errors();
  const Clock::time_point start = Clock::now();
  driver.Run(streams,
             start + absl::ToChronoNanoseconds(absl::GetFlag(FLAGS_duration)));
  result.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  result.server_cpu_s = server.CpuSeconds() - server_cpu_0;
  result.client_cpu_s = ProcessCpuSeconds() - client_cpu_0;
  result.frames = driver.frames() - frames_0;
  result.errors = driver.errors() - errors_0;
  for (const StreamStats& s : driver.TakeStats()) {
    result.first_us.push_back(s.first_us);
    result.last_us.push_back(s.last_us);
  }
  result.streams = result.first_us.size();
  server.Stop().IgnoreError();
  return result;
}

int Run() {
  if (absl::GetFlag(FLAGS_streams) < 1 || absl::GetFlag(FLAGS_channels) < 1 ||
      absl::GetFlag(FLAGS_duration) <= absl::ZeroDuration()) {
    std::cerr << "headeye_service_bench: --streams and --channels must be >= "
                 "1, --duration > 0\n";
    return 2;
  }
  absl::StatusOr<v1::GazeRequest> request = BenchRequest();
  if (!request.ok()) {
    std::cerr << "headeye_service_bench: " << request.status().message()
              << "\n";
    return 2;
  }
  const uint32_t frame_count =
      MakeGazePlan(*wire::RequestFromProto(*request))->frame_count;
  v1::HeadEyeFrame sample;
  wire::FrameToProto(
      EvaluateFrame(*MakeGazePlan(*wire::RequestFromProto(*request)),
                    frame_count / 2),
      &sample);
  const absl::StatusOr<v1::GazeScript> script = BenchScript();
  if (script.ok()) {
    std::cout << absl::StrFormat(
        "script: %d targets, %g s at %g fps, N = %u frames, %u frames per "
        "chunk (0: the server's default, %u)\n",
        script->targets_size(), script->end_time_s(), script->fps(),
        BenchScriptPlan(*script)->frame_count, script->frames_per_chunk(),
        kServerDefaultChunk);
  }
  if (absl::GetFlag(FLAGS_pin) && !PinTo(0, 0)) {
    std::cerr << "headeye_service_bench: cannot pin to CPU 0 (--pin=false)\n";
    return 2;
  }

  std::cout << absl::StrFormat(
      "request: angle %g deg, display %g s, %g fps, %s: N = %u frames of ~%d "
      "bytes; %d streams over %d connections, %s per target%s\n\n",
      request->angle_deg(), request->display_time_s(), request->fps(),
      absl::GetFlag(FLAGS_mode), frame_count,
      static_cast<int>(sample.ByteSizeLong()), absl::GetFlag(FLAGS_streams),
      absl::GetFlag(FLAGS_channels),
      absl::FormatDuration(absl::GetFlag(FLAGS_duration)),
      absl::GetFlag(FLAGS_pin) ? "; server on CPU 1, client on CPU 0" : "");
  std::cout << "| target | streams/s | frames/s | first frame p50/p90/p99 "
               "ms | last frame p50/p90/p99 ms | server CPU | streams per "
               "server CPU-s | frames per server CPU-s | client CPU | errors "
               "|\n|---|---|---|---|---|---|---|---|---|---|\n";
  std::vector<TargetResult> results;
  const std::vector<std::string> targets =
      absl::StrSplit(absl::GetFlag(FLAGS_targets), ',', absl::SkipEmpty());
  for (const std::string& name : targets) {
    absl::StatusOr<TargetResult> r = RunTarget(
        name, *request, frame_count, script.ok() ? &*script : nullptr);
    if (!r.ok() && !script.ok() &&
        (name == "script" || name == "script_floor")) {
      r = script.status();
    }
    if (!r.ok()) {
      std::cerr << "headeye_service_bench: " << r.status().message() << "\n";
      return 1;
    }
    auto ms = [](const std::vector<double>& us, double p) {
      return Percentile(us, p) / 1000.0;
    };
    std::cout << absl::StrFormat(
        "| %s | %.0f | %.3g M | %.2f / %.2f / %.2f | %.2f / %.2f / %.2f | "
        "%.0f %% | %.0f | %.3g M | %.0f %% | %u |\n",
        r->name, r->streams / r->seconds, r->frames / r->seconds / 1e6,
        ms(r->first_us, 0.5), ms(r->first_us, 0.9), ms(r->first_us, 0.99),
        ms(r->last_us, 0.5), ms(r->last_us, 0.9), ms(r->last_us, 0.99),
        100 * r->server_cpu_s / r->seconds, r->streams / r->server_cpu_s,
        r->frames / r->server_cpu_s / 1e6, 100 * r->client_cpu_s / r->seconds,
        r->errors);
    std::cout.flush();
    results.push_back(*std::move(r));
  }
  auto find = [&results](const std::string& name) -> const TargetResult* {
    for (const TargetResult& r : results) {
      if (r.name == name) return &r;
    }
    return nullptr;
  };
  const TargetResult* service = find("service");
  const TargetResult* floor = find("floor");
  const TargetResult* nohint = find("floor_nohint");
  std::cout << "\n";
  if (service != nullptr && floor != nullptr) {
    std::cout << absl::StrFormat(
        "floor / service: %.2fx streams/s, %.2fx server CPU per stream\n",
        (floor->streams / floor->seconds) /
            (service->streams / service->seconds),
        (service->server_cpu_s / service->streams) /
            (floor->server_cpu_s / floor->streams));
  }
  if (floor != nullptr && nohint != nullptr) {
    std::cout << absl::StrFormat(
        "floor with buffer_hint / without: %.2fx frames/s, %.2fx server CPU "
        "per frame\n",
        (floor->frames / floor->seconds) / (nohint->frames / nohint->seconds),
        (nohint->server_cpu_s / nohint->frames) /
            (floor->server_cpu_s / floor->frames));
  }
  const TargetResult* script_service = find("script");
  const TargetResult* script_floor = find("script_floor");
  if (script_service != nullptr && script_floor != nullptr) {
    std::cout << absl::StrFormat(
        "script / script_floor: %.2fx frames/s, %.2fx frames per server "
        "CPU-s\n",
        (script_service->frames / script_service->seconds) /
            (script_floor->frames / script_floor->seconds),
        (script_service->frames / script_service->server_cpu_s) /
            (script_floor->frames / script_floor->server_cpu_s));
  }
  uint64_t errors = 0;
  for (const TargetResult& r : results) errors += r.errors;
  return errors == 0 ? 0 : 1;
}

}  // namespace
}  // namespace headeye::bench

int main(int argc, char** argv) {
  absl::SetProgramUsageMessage(
      "headeye_service_bench [--streams N] [--channels C] [--duration 5s] "
      "[--angle --display-time --fps --mode] [--targets "
      "service,floor,floor_nohint] [--pin]");
  std::vector<std::string> args = headeye::NormalizeFlagNames(argc, argv);
  std::vector<char*> arg_pointers;
  for (std::string& arg : args) arg_pointers.push_back(arg.data());
  absl::ParseCommandLine(static_cast<int>(arg_pointers.size()),
                         arg_pointers.data());
  const int heap_retain_mib = absl::GetFlag(FLAGS_heap_retain_mib);
  if (heap_retain_mib < 0 || heap_retain_mib > headeye::kMaxHeapRetainMib) {
    std::cerr << "--heap_retain_mib: must be in [0, "
              << headeye::kMaxHeapRetainMib << "]; got " << heap_retain_mib
              << "\n";
    return 2;
  }
  headeye::RetainFreedHeap(heap_retain_mib);
  const std::string serve_floor = absl::GetFlag(FLAGS_serve_floor);
  if (!serve_floor.empty()) return headeye::bench::ServeFloor(serve_floor);
  return headeye::bench::Run();
}
