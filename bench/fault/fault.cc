// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// RunFault (fault.h): the streams, the checking, the faults, the sampling.
//
// Each stream is a Slot that runs one job (a request or script, read to its
// end) after another over the callback API; a job's calls are Call
// reactors, one per attempt. Slow readers pace their reads on the
// Scheduler, holding the reactor (AddHold) while a read waits so that it
// cannot end under the timer. Every frame is checked on the gRPC thread
// that delivers it.

#include "bench/fault/fault.h"

#include <signal.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <functional>
#include <memory>
#include <mutex>
#include <queue>
#include <thread>
#include <type_traits>
#include <utility>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "absl/time/clock.h"
#include "grpcpp/grpcpp.h"
#include "headeye/model/plan.h"
#include "headeye/model/script.h"
#include "headeye/model/tables.h"
#include "headeye/v1/headeye.grpc.pb.h"
#include "proto/wire.h"
#include "tests/support/same_bits.h"

namespace headeye::bench {
namespace {

using Clock = std::chrono::steady_clock;

// Each call's deadline: far above any clip's time (a slow reader's lasts at
// most slow_clip_s), so that only a stuck call reaches it.
constexpr absl::Duration kCallDeadline = absl::Seconds(120);
// The resume policy of client/remote.h: the first backoff, doubled per
// retry without progress up to 2 s; the same numbers for the channels'
// reconnect backoff (MakeChannel). More retries than the library's default
// of 5, so that a stream outlasts a long drain and the restart after it.
constexpr absl::Duration kInitialBackoff = absl::Milliseconds(100);
constexpr absl::Duration kMaxBackoff = absl::Seconds(2);
constexpr int kMaxRetries = 30;
// An UNAVAILABLE call without frames this soon after the server came back
// is a reconnect still in its backoff, not a fault of the new server.
constexpr absl::Duration kReconnectSettle = absl::Seconds(5);  // 2 x 2 s + 1.
// Problems kept in detail per kind.
constexpr int kDetailsPerKind = 5;
// The calls in flight get this long past the duration (plus a slow clip)
// to end before they are cancelled and the run fails.
constexpr absl::Duration kDrainTimeout = absl::Seconds(60);
// Signal to exit: SIGTERM's must be within the grace plus this.
constexpr absl::Duration kStopMargin = absl::Seconds(2);

std::string CodeName(int code) {
  return absl::StatusCodeToString(static_cast<absl::StatusCode>(code));
}

std::string FormatCodes(const std::map<int, int>& codes) {
  std::vector<std::string> parts;
  for (const auto& [code, n] : codes) {
    parts.push_back(absl::StrCat(CodeName(code), " ", n));
  }
  return parts.empty() ? "none" : absl::StrJoin(parts, ", ");
}

template <typename Count>
std::string FormatCodes(const std::map<int, Count>& codes) {
  std::map<int, int> narrow;
  for (const auto& [code, n] : codes) narrow[code] = static_cast<int>(n);
  return FormatCodes(narrow);
}

double Seconds(Clock::duration d) {
  return std::chrono::duration<double>(d).count();
}

// The 1-minute load average, or 0 when /proc/loadavg cannot be read.
double LoadAverage() {
  double load = 0;
  if (FILE* f = std::fopen("/proc/loadavg", "r")) {
    if (std::fscanf(f, "%lf", &load) != 1) load = 0;
    std::fclose(f);
  }
  return load;
}

double SelfCpuSeconds() {
  rusage usage;
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_utime.tv_sec + usage.ru_stime.tv_sec +
         1e-6 * (usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

using ::headeye::testing::SameBits;

// Runs callbacks at their time on one thread of its own.
class Scheduler {
 public:
  Scheduler() : thread_([this] { Loop(); }) {}
  ~Scheduler() {
    {
      std::lock_guard<std::mutex> lock(mu_);
      stop_ = true;
    }
    wake_.notify_all();
    thread_.join();
  }

  void At(Clock::time_point when, std::function<void()> f) {
    {
      std::lock_guard<std::mutex> lock(mu_);
      queue_.push({when, sequence_++, std::move(f)});
    }
    wake_.notify_all();
  }

 private:
  struct Entry {
    Clock::time_point when;
    uint64_t sequence;  // FIFO among equal times.
    std::function<void()> f;
    bool operator>(const Entry& other) const {
      return when != other.when ? when > other.when : sequence > other.sequence;
    }
  };

  void Loop() {
    std::unique_lock<std::mutex> lock(mu_);
    while (!stop_) {
      if (queue_.empty()) {
        wake_.wait(lock);
        continue;
      }
      if (Clock::now() < queue_.top().when) {
        wake_.wait_until(lock, queue_.top().when);
        continue;
      }
      std::function<void()> f = std::move(const_cast<Entry&>(queue_.top()).f);
      queue_.pop();
      lock.unlock();
      f();
      lock.lock();
    }
  }

  std::mutex mu_;
  std::condition_variable wake_;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> queue_;
  uint64_t sequence_ = 0;
  bool stop_ = false;
  std::thread thread_;  // Last: starts once the rest is built.
};

double Uniform(std::mt19937_64& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}
bool Chance(std::mt19937_64& rng, double p) {
  return std::bernoulli_distribution(p)(rng);
}
template <typename T>
T Pick(std::mt19937_64& rng, std::initializer_list<T> values) {
  const size_t k =
      std::uniform_int_distribution<size_t>(0, values.size() - 1)(rng);
  return values.begin()[k];
}

v1::SynthesisMode RandomMode(std::mt19937_64& rng) {
  return Pick(rng, {v1::SYNTHESIS_MODE_GAZE_LOCKED, v1::SYNTHESIS_MODE_PAPER,
                    v1::SYNTHESIS_MODE_NATURAL});
}

// Film, video, game and high rates, and anything in between.
double RandomFps(std::mt19937_64& rng) {
  if (Chance(rng, 0.3)) return Uniform(rng, 1.0, 1000.0);
  return Pick(rng, {24.0, 29.97, 30.0, 60.0, 90.0, 120.0, 240.0, 1000.0});
}

// 0, or a tenth of the time a frame that leaves at least `min_left` (>= 1).
uint32_t RandomStartFrame(std::mt19937_64& rng, uint32_t frame_count,
                          uint32_t min_left) {
  if (frame_count <= min_left || !Chance(rng, 0.1)) return 0;
  return std::uniform_int_distribution<uint32_t>(0,
                                                 frame_count - min_left)(rng);
}

}  // namespace

const char* FaultName(Fault fault) {
  switch (fault) {
    case Fault::kNone:
      return "none";
    case Fault::kSigterm:
      return "sigterm";
    case Fault::kSigkill:
      return "sigkill";
  }
  return "none";
}

absl::StatusOr<Fault> ParseFault(const std::string& name) {
  for (Fault f : {Fault::kNone, Fault::kSigterm, Fault::kSigkill}) {
    if (name == FaultName(f)) return f;
  }
  return absl::InvalidArgumentError(
      absl::StrCat("fault must be none, sigterm or sigkill; got '", name, "'"));
}

absl::Status ValidateFaultOptions(const FaultOptions& o) {
  auto bad = [](absl::string_view what) {
    return absl::InvalidArgumentError(what);
  };
  if (o.target.empty() && o.server_binary.empty()) {
    return bad("server_binary or target must be set");
  }
  if (!o.target.empty() && o.fault != Fault::kNone) {
    return bad("fault needs a server this tool starts (no target)");
  }
  if (o.streams < 1) return bad("streams must be >= 1");
  if (o.channels < 1) return bad("channels must be >= 1");
  if (o.duration <= absl::ZeroDuration()) return bad("duration must be > 0");
  if (o.warmup < absl::ZeroDuration()) return bad("warmup must be >= 0");
  if (!(o.script_fraction >= 0 && o.script_fraction <= 1)) {
    return bad("script_fraction must be in [0, 1]");
  }
  if (!(o.slow_fraction >= 0 && o.slow_fraction <= 1)) {
    return bad("slow_fraction must be in [0, 1]");
  }
  if (!(o.slow_fps > 0 && o.slow_fps <= 1e6)) {
    return bad("slow_fps must be in (0, 1e6]");
  }
  if (!(o.slow_clip_s > 0 && o.slow_clip_s <= 3600) ||
      o.slow_fps * o.slow_clip_s < 100) {
    return bad(
        "slow_clip_s must be in (0, 3600] with slow_fps * slow_clip_s "
        ">= 100 frames");
  }
  if (o.slow_min_frames > 4000 ||
      o.slow_min_frames > o.slow_fps * o.slow_clip_s) {
    return bad(
        "slow_min_frames must be in [0, 4000] and at most slow_fps * "
        "slow_clip_s");
  }
  if (o.fault != Fault::kNone && (o.fault_count < 1 || o.fault_count > 1000)) {
    return bad("fault_count must be in [1, 1000]");
  }
  if (o.shutdown_grace < absl::ZeroDuration()) {
    return bad("shutdown_grace must be >= 0");
  }
  if (!(o.max_rss_growth_mib >= 0)) return bad("max_rss_growth_mib >= 0");
  if (o.max_fd_growth < 0) return bad("max_fd_growth must be >= 0");
  return absl::OkStatus();
}

absl::Status CompareFrame(const Frame& expected, const v1::HeadEyeFrame& got) {
  absl::StatusOr<Frame> decoded = wire::FrameFromProto(got);
  if (!decoded.ok()) return decoded.status();
  const Frame* frame = &*decoded;
  auto differ = [&](const char* field, auto want, auto have) {
    return absl::DataLossError(
        absl::StrFormat("frame %u: %s is %s, the model says %s", expected.index,
                        field, absl::StrCat(have), absl::StrCat(want)));
  };
  auto differ_bits = [&](const char* field, double want, double have) {
    return absl::DataLossError(
        absl::StrFormat("frame %u: %s is %.17g, the model says %.17g",
                        expected.index, field, have, want));
  };
  if (frame->index != expected.index) {
    return differ("index", expected.index, frame->index);
  }
  for (const auto& [name, field] : kFrameDoubles) {
    if (!SameBits(expected.*field, (*frame).*field)) {
      return differ_bits(name, expected.*field, (*frame).*field);
    }
  }
  if (frame->eye_phase != expected.eye_phase) {
    return differ("eye_phase", std::string(EyePhaseName(expected.eye_phase)),
                  std::string(EyePhaseName(frame->eye_phase)));
  }
  if (frame->head_phase != expected.head_phase) {
    return differ("head_phase", std::string(HeadPhaseName(expected.head_phase)),
                  std::string(HeadPhaseName(frame->head_phase)));
  }
  if (frame->target_index != expected.target_index) {
    return differ("target_index", expected.target_index, frame->target_index);
  }
  return absl::OkStatus();
}

v1::GazeRequest RandomRequest(std::mt19937_64& rng, uint32_t min_frames,
                              uint32_t max_frames) {
  for (;;) {
    v1::GazeRequest request;
    request.set_mode(RandomMode(rng));
    request.set_angle_deg(Chance(rng, 0.1)
                              ? Pick(rng, {-90.0, -0.0, 0.0, 1e-3, 90.0})
                              : Uniform(rng, -90.0, 90.0));
    request.set_display_time_s(Chance(rng, 0.1)
                                   ? Pick(rng, {1e-3, 0.5, 2.0, 10.0})
                                   : Uniform(rng, 0.05, 5.0));
    request.set_fps(RandomFps(rng));
    absl::StatusOr<GazeRequest> model = wire::RequestFromProto(request);
    if (!model.ok()) continue;
    absl::StatusOr<GazePlan> plan = MakeGazePlan(*model);
    if (!plan.ok() || plan->frame_count > max_frames ||
        plan->frame_count < min_frames) {
      continue;
    }
    request.set_start_frame(RandomStartFrame(
        rng, plan->frame_count, std::max<uint32_t>(min_frames, 1)));
    return request;
  }
}

v1::GazeScript RandomScript(std::mt19937_64& rng, uint32_t min_frames,
                            uint32_t max_frames) {
  for (;;) {
    v1::GazeScript script;
    const int targets = std::uniform_int_distribution<int>(1, 6)(rng);
    // Gaps as short as 50 ms land inside the previous shift, so NATURAL
    // brakes motion in flight.
    double onset = Chance(rng, 0.3) ? 0.0 : Uniform(rng, 0.0, 0.5);
    for (int k = 0; k < targets; ++k) {
      v1::GazeTarget* target = script.add_targets();
      target->set_onset_s(onset);
      target->set_yaw_deg(Uniform(rng, -90.0, 90.0));
      target->set_pitch_deg(Chance(rng, 0.2) ? 0.0 : Uniform(rng, -60.0, 60.0));
      target->set_display_time_s(Chance(rng, 0.5) ? 0.0
                                                  : Uniform(rng, 0.1, 3.0));
      onset += Uniform(rng, 0.05, 1.5);
    }
    if (Chance(rng, 0.5)) {
      v1::GazePose* start = script.mutable_start();
      start->set_head_yaw_deg(Uniform(rng, -30.0, 30.0));
      start->set_head_pitch_deg(Uniform(rng, -20.0, 20.0));
      start->set_eye_yaw_deg(Uniform(rng, -10.0, 10.0));
      start->set_eye_pitch_deg(Uniform(rng, -5.0, 5.0));
    }
    script.set_fps(RandomFps(rng));
    script.set_mode(RandomMode(rng));
    if (Chance(rng, 0.5)) {
      script.set_end_time_s(script.targets(targets - 1).onset_s() +
                            Uniform(rng, 0.2, 3.0));
    }
    script.set_blinks(Chance(rng, 0.5));
    script.set_seed(rng());
    if (Chance(rng, 0.6)) {
      script.set_frames_per_chunk(
          Chance(rng, 0.5)
              ? Pick<uint32_t>(rng, {1, 7, 64, 256, 1000, 4096})
              : std::uniform_int_distribution<uint32_t>(1, 512)(rng));
    }
    absl::StatusOr<GazeScript> model =
        wire::ScriptFromProto(script, DefaultModelTables());
    if (!model.ok()) continue;
    absl::StatusOr<ScriptPlan> plan = MakeScriptPlan(*model);
    if (!plan.ok() || plan->frame_count > max_frames ||
        plan->frame_count < min_frames) {
      continue;
    }
    script.set_start_frame(RandomStartFrame(rng, plan->frame_count,
                                            std::max<uint32_t>(min_frames, 1)));
    return script;
  }
}

namespace {

class Runner;

// One stream's current job: a request or a script, its plan (the frames
// the server must send are computed from it), and how far it got.
struct Job {
  bool is_script = false;
  v1::GazeRequest request;
  v1::GazeScript script;
  GazePlan plan;
  ScriptPlan script_plan;
  uint32_t frame_count = 0;
  uint32_t next = 0;  // The next frame due.
  int calls = 0;
  int retries = 0;      // Calls in a row without a frame.
  bool broken = false;  // A wrong index: the job has failed.

  Frame Expected(uint32_t index) const {
    return is_script ? EvaluateScriptFrame(script_plan, index)
                     : EvaluateFrame(plan, index);
  }
};

// What a call saw of the fault state when it started.
struct CallStart {
  int epoch = 0;  // Faults injected so far.
  bool down = false;
  bool settling = false;  // Within kReconnectSettle of a restart.
  bool slow = false;
  uint32_t start_frame = 0;
};

class Slot {
 public:
  Slot(Runner* runner, int id, bool slow, v1::HeadEyeService::Stub* stub,
       uint64_t seed)
      : runner_(runner), id_(id), slow_(slow), stub_(stub), rng_(seed) {}

  void NextJob();

  // Called on the delivering thread, one message at a time: false when the
  // call must stop (an index out of sequence; the job is broken).
  bool CheckFrame(const v1::HeadEyeFrame& message);
  bool CheckChunk(const v1::FrameChunk& chunk);
  void CallDone(const grpc::Status& status, const CallStart& start);

  bool slow() const { return slow_; }
  v1::HeadEyeService::Stub* stub() const { return stub_; }
  const Job& job() const { return *job_; }
  Runner* runner() const { return runner_; }
  int id() const { return id_; }

  // The context of the call in flight, to cancel a stuck one.
  void SetContext(grpc::ClientContext* context) {
    std::lock_guard<std::mutex> lock(mu_);
    context_ = context;
  }
  void Cancel() {
    std::lock_guard<std::mutex> lock(mu_);
    if (context_ != nullptr) context_->TryCancel();
  }

 private:
  void StartCall();
  // The next call of the job from its next frame, after the backoff.
  void Resume();

  Runner* const runner_;
  const int id_;
  const bool slow_;
  v1::HeadEyeService::Stub* const stub_;
  std::mt19937_64 rng_;
  std::unique_ptr<Job> job_;
  std::mutex mu_;
  grpc::ClientContext* context_ = nullptr;
};

// The whole run.
class Runner {
 public:
  explicit Runner(const FaultOptions& options) : options_(options) {}

  absl::StatusOr<FaultReport> Run();

  const FaultOptions& options() const { return options_; }
  Scheduler& scheduler() { return scheduler_; }
  bool accepting() const { return accepting_.load(); }
  bool cancelled() const { return cancelled_.load(); }

  CallStart NoteCallStart(uint32_t start_frame, bool slow) {
    std::lock_guard<std::mutex> lock(fault_mu_);
    ++active_calls_;
    if (slow) ++active_slow_calls_;
    return {epoch_, down_, Clock::now() < settled_at_, slow, start_frame};
  }
  // Whether a call that started as `start` and ended now overlapped a
  // fault; decrements the calls in flight.
  bool NoteCallEnd(const CallStart& start) {
    std::lock_guard<std::mutex> lock(fault_mu_);
    --active_calls_;
    if (start.slow) --active_slow_calls_;
    return start.epoch != epoch_ || start.down || down_;
  }
  // Whether a call a fault ended can be made again: the server is started
  // again after every fault.
  bool ServerComesBack() const { return options_.restart; }

  void CountFrame() { frames_checked_.fetch_add(1, std::memory_order_relaxed); }

  void JobStarted(const Job& job, bool slow) {
    std::lock_guard<std::mutex> lock(stats_mu_);
    ++report_.started;
    ++(job.is_script ? report_.scripts : report_.synthesize);
    if (slow) ++report_.slow;
    const int mode = job.is_script ? job.script.mode() : job.request.mode();
    ++report_.by_mode[mode == v1::SYNTHESIS_MODE_PAPER     ? 1
                      : mode == v1::SYNTHESIS_MODE_NATURAL ? 2
                                                           : 0];
  }
  void CallStarted(bool resumed) {
    std::lock_guard<std::mutex> lock(stats_mu_);
    ++report_.calls;
    if (resumed) ++report_.resumes;
  }
  // A call a fault ended (it will be resumed or the job is cut).
  void CallCutByFault(const CallStart& start, const grpc::Status& status,
                      uint32_t frames) {
    const int code = status.error_code();
    int epoch;
    {
      std::lock_guard<std::mutex> lock(fault_mu_);
      epoch = epoch_;
    }
    std::lock_guard<std::mutex> lock(stats_mu_);
    ++report_.fault_codes[code];
    if (report_.faults.empty()) return;
    // Started while the server was down (or reconnecting after it) and no
    // other fault since: refused in the fault `epoch - 1`. Otherwise it was
    // in flight at the fault `epoch`.
    if ((start.down || start.settling) && start.epoch == epoch && frames == 0) {
      const size_t k = start.epoch - 1;
      if (start.epoch > 0 && k < report_.faults.size()) {
        ++report_.faults[k].refused[code];
        report_.fault_messages.emplace("refused " + CodeName(code),
                                       status.error_message());
      }
    } else if (static_cast<size_t>(start.epoch) < report_.faults.size()) {
      ++report_.faults[start.epoch].cut[code];
      if (start.slow) ++report_.faults[start.epoch].cut_slow;
      if (frames == 0) ++report_.faults[start.epoch].cut_unstarted;
      report_.fault_messages.emplace("cut " + CodeName(code),
                                     status.error_message());
    }
  }
  // A call that ended OK though a fault came while it was in flight.
  void CallSurvivedFault(const CallStart& start) {
    std::lock_guard<std::mutex> lock(stats_mu_);
    if (!start.down &&
        static_cast<size_t>(start.epoch) < report_.faults.size()) {
      ++report_.faults[start.epoch].completed;
    }
  }
  void JobEnded(const Job& job, bool completed, bool cut, int code) {
    std::lock_guard<std::mutex> lock(stats_mu_);
    if (completed) {
      ++report_.completed;
      if (job.calls > 1) ++report_.completed_after_resume;
    } else if (cut) {
      ++report_.cut;
    } else {
      ++report_.failed;
      ++report_.failed_codes[code];
    }
  }
  void UnavailableOutsideFault() {
    std::lock_guard<std::mutex> lock(stats_mu_);
    ++report_.unavailable_outside_faults;
  }
  void FramesLost(uint64_t n) {
    std::lock_guard<std::mutex> lock(stats_mu_);
    report_.lost += n;
  }
  void FramesDuplicated(uint64_t n) {
    std::lock_guard<std::mutex> lock(stats_mu_);
    report_.duplicated += n;
  }
  void Mismatch() {
    std::lock_guard<std::mutex> lock(stats_mu_);
    ++report_.mismatches;
  }
  void Problem(const std::string& kind, const std::string& detail) {
    std::lock_guard<std::mutex> lock(stats_mu_);
    if (++problem_counts_[kind] <= kDetailsPerKind) {
      report_.problems.push_back(absl::StrCat(kind, ": ", detail));
    }
  }
  std::string Describe(const Slot& slot) const;

  void SlotDone() {
    std::lock_guard<std::mutex> lock(slots_mu_);
    if (--slots_running_ == 0) slots_done_.notify_all();
  }

 private:
  absl::Status StartServer(int port);
  void Sample();
  void SampleLoop();
  void InjectFault(int k);
  void Progress(double t_s);

  const FaultOptions options_;
  Scheduler scheduler_;
  std::atomic<bool> accepting_{true};
  std::atomic<bool> cancelled_{false};
  std::atomic<uint64_t> frames_checked_{0};

  std::mutex fault_mu_;
  int epoch_ = 0;
  bool down_ = false;
  Clock::time_point settled_at_;
  int active_calls_ = 0;
  int active_slow_calls_ = 0;

  std::mutex stats_mu_;
  FaultReport report_;
  std::map<std::string, int> problem_counts_;

  std::mutex slots_mu_;
  std::condition_variable slots_done_;
  int slots_running_ = 0;

  // The server and its samples (life_mu_ guards report_.lives and pid_).
  ServerChild server_;
  std::string port_file_;
  std::string log_file_;
  int listen_port_ = 0;
  std::mutex life_mu_;
  pid_t pid_ = 0;
  Clock::time_point run_start_;
  std::atomic<bool> sampling_{true};
};

// One call of a job: Synthesize (HeadEyeFrame) or SynthesizeScript
// (FrameChunk) from the job's next frame.
template <typename Message>
class Call final : public grpc::ClientReadReactor<Message> {
 public:
  static constexpr bool kScript = std::is_same_v<Message, v1::FrameChunk>;

  explicit Call(Slot* slot)
      : slot_(slot),
        start_(slot->runner()->NoteCallStart(slot->job().next, slot->slow())),
        due_(Clock::now()) {
    context_.set_deadline(std::chrono::system_clock::now() +
                          absl::ToChronoSeconds(kCallDeadline));
    slot_->SetContext(&context_);
    if constexpr (kScript) {
      script_ = slot->job().script;
      script_.set_start_frame(start_.start_frame);
      slot->stub()->async()->SynthesizeScript(&context_, &script_, this);
    } else {
      request_ = slot->job().request;
      request_.set_start_frame(start_.start_frame);
      slot->stub()->async()->Synthesize(&context_, &request_, this);
    }
    this->StartRead(&message_);
    this->StartCall();
  }

  void OnReadDone(bool ok) override {
    if (!ok) return;  // OnDone follows with the status.
    bool go_on;
    int frames = 1;
    if constexpr (kScript) {
      go_on = slot_->CheckChunk(message_);
      frames = message_.frames_size();
    } else {
      go_on = slot_->CheckFrame(message_);
    }
    if (!go_on) {
      context_.TryCancel();
      return;
    }
    if (!slot_->slow()) {
      this->StartRead(&message_);
      return;
    }
    // At most slow_fps frames a second: the next read waits its turn, and
    // the hold keeps the call from ending under the timer.
    const double fps = slot_->runner()->options().slow_fps;
    due_ = std::max(due_, Clock::now()) +
           std::chrono::duration_cast<Clock::duration>(
               std::chrono::duration<double>(frames / fps));
    this->AddHold();
    slot_->runner()->scheduler().At(due_, [this] {
      this->StartRead(&message_);
      this->RemoveHold();
    });
  }

  void OnDone(const grpc::Status& status) override {
    slot_->SetContext(nullptr);
    Slot* slot = slot_;
    const CallStart start = start_;
    delete this;
    slot->CallDone(status, start);
  }

 private:
  Slot* const slot_;
  const CallStart start_;
  grpc::ClientContext context_;
  v1::GazeRequest request_;
  v1::GazeScript script_;
  Message message_;
  Clock::time_point due_;
};

std::string Runner::Describe(const Slot& slot) const {
  const Job& job = slot.job();
  std::string what =
      job.is_script ? absl::StrCat("script ", job.script.ShortDebugString())
                    : absl::StrCat("request ", job.request.ShortDebugString());
  return absl::StrCat("stream ", slot.id(), slot.slow() ? " (slow)" : "",
                      ", call ", job.calls, ", ", what);
}

void Slot::NextJob() {
  if (!runner_->accepting() || runner_->cancelled()) {
    job_.reset();
    runner_->SlotDone();
    return;
  }
  auto job = std::make_unique<Job>();
  const FaultOptions& options = runner_->options();
  const uint32_t max_frames =
      slow_ ? static_cast<uint32_t>(options.slow_fps * options.slow_clip_s)
            : kMaxScriptFrames;
  const uint32_t min_frames = slow_ ? options.slow_min_frames : 0;
  job->is_script = Chance(rng_, options.script_fraction);
  if (job->is_script) {
    job->script = RandomScript(rng_, min_frames, max_frames);
    job->script_plan = *MakeScriptPlan(
        *wire::ScriptFromProto(job->script, DefaultModelTables()));
    job->frame_count = job->script_plan.frame_count;
    job->next = job->script.start_frame();
  } else {
    job->request = RandomRequest(rng_, min_frames, max_frames);
    job->plan = *MakeGazePlan(*wire::RequestFromProto(job->request));
    job->frame_count = job->plan.frame_count;
    job->next = job->request.start_frame();
  }
  job_ = std::move(job);
  runner_->JobStarted(*job_, slow_);
  StartCall();
}

void Slot::StartCall() {
  runner_->CallStarted(job_->calls > 0);
  ++job_->calls;
  if (job_->is_script) {
    new Call<v1::FrameChunk>(this);
  } else {
    new Call<v1::HeadEyeFrame>(this);
  }
}

bool Slot::CheckFrame(const v1::HeadEyeFrame& message) {
  Job& job = *job_;
  const uint32_t index = message.index();
  if (index != job.next || index >= job.frame_count) {
    if (index < job.next) {
      runner_->FramesDuplicated(1);
    } else if (index < job.frame_count) {
      runner_->FramesLost(index - job.next);
    } else {
      runner_->Mismatch();
    }
    runner_->Problem("frame out of sequence",
                     absl::StrCat("frame ", index, " where ", job.next,
                                  " of N = ", job.frame_count, " was due; ",
                                  runner_->Describe(*this)));
    job.broken = true;
    return false;
  }
  runner_->CountFrame();
  if (absl::Status s = CompareFrame(job.Expected(index), message); !s.ok()) {
    runner_->Mismatch();
    runner_->Problem("frame mismatch",
                     absl::StrCat(s.message(), "; ", runner_->Describe(*this)));
  }
  ++job.next;
  job.retries = 0;
  return true;
}

bool Slot::CheckChunk(const v1::FrameChunk& chunk) {
  if (chunk.frames_size() == 0) {
    runner_->Mismatch();
    runner_->Problem("empty chunk", runner_->Describe(*this));
    job_->broken = true;
    return false;
  }
  for (const v1::HeadEyeFrame& frame : chunk.frames()) {
    if (!CheckFrame(frame)) return false;
  }
  return true;
}

void Slot::CallDone(const grpc::Status& status, const CallStart& start) {
  Job& job = *job_;
  const uint32_t frames = job.next - start.start_frame;
  const int code = status.error_code();
  // Overlapped a fault, or was refused by a channel still in its reconnect
  // backoff just after a restart.
  const bool fault =
      runner_->NoteCallEnd(start) ||
      (start.settling && frames == 0 && code == grpc::StatusCode::UNAVAILABLE);
  if (job.broken) {
    runner_->JobEnded(job, false, false, code);
    NextJob();
    return;
  }
  if (status.ok()) {
    if (fault) runner_->CallSurvivedFault(start);  // In flight at a SIGTERM.
    if (job.next != job.frame_count) {
      runner_->FramesLost(job.frame_count - job.next);
      runner_->Problem(
          "stream ended short",
          absl::StrCat("OK after frame ", job.next, " of N = ", job.frame_count,
                       "; ", runner_->Describe(*this)));
      runner_->JobEnded(job, false, false, code);
    } else {
      runner_->JobEnded(job, true, false, code);
    }
    NextJob();
    return;
  }
  // A resumed call told start_frame >= N: every frame had come, only the
  // status was lost with the connection (client/remote.h does the same).
  if (code == grpc::StatusCode::OUT_OF_RANGE && job.calls > 1 &&
      start.start_frame == job.frame_count && job.next == job.frame_count) {
    runner_->JobEnded(job, true, false, code);
    NextJob();
    return;
  }
  const bool clean = code == grpc::StatusCode::UNAVAILABLE ||
                     code == grpc::StatusCode::CANCELLED;
  const bool resumable = !runner_->cancelled() && job.retries < kMaxRetries;
  if (fault && clean) {
    runner_->CallCutByFault(start, status, frames);
    if (!runner_->ServerComesBack()) {
      runner_->JobEnded(job, false, true, code);
      NextJob();
      return;
    }
    if (resumable) {
      Resume();
      return;
    }
  } else if (code == grpc::StatusCode::UNAVAILABLE && resumable) {
    // No fault explains it, so the run fails; but a client of the library
    // (client/remote.h) resumes an UNAVAILABLE stream, and so does this
    // one, so that the frames after it are still checked for loss.
    runner_->Problem("UNAVAILABLE outside a fault (resumed)",
                     absl::StrCat("'", status.error_message(), "' after ",
                                  frames, " frames from ", start.start_frame,
                                  " of N = ", job.frame_count, "; ",
                                  runner_->Describe(*this)));
    runner_->UnavailableOutsideFault();
    Resume();
    return;
  }
  runner_->Problem(absl::StrCat("unexpected ", CodeName(code)),
                   absl::StrCat("'", status.error_message(), "' after ", frames,
                                " frames from ", start.start_frame,
                                " of N = ", job.frame_count,
                                fault ? " (during a fault)" : "", "; ",
                                runner_->Describe(*this)));
  runner_->JobEnded(job, false, false, code);
  NextJob();
}

void Slot::Resume() {
  ++job_->retries;
  absl::Duration backoff = kInitialBackoff;
  for (int r = 1; r < job_->retries && backoff < kMaxBackoff; ++r) {
    backoff *= 2;
  }
  backoff = std::min(backoff, kMaxBackoff);
  runner_->scheduler().At(Clock::now() + absl::ToChronoNanoseconds(backoff),
                          [this] { StartCall(); });
}

absl::Status Runner::StartServer(int port) {
  std::vector<std::string> argv = {
      options_.server_binary, absl::StrCat("--listen=127.0.0.1:", port),
      "--port_file=" + port_file_, "--log_level=warn",
      "--shutdown_grace=" + absl::FormatDuration(options_.shutdown_grace),
      // A SIGTERM here times the grace alone (server_args may set a drain
      // window; tests/server/hostile_server_test.cc covers it).
      "--drain_window=0"};
  argv.insert(argv.end(), options_.server_args.begin(),
              options_.server_args.end());
  absl::Status started;
  // On a restart the port may still be held for a moment after a kill.
  const int attempts = port == 0 ? 1 : 50;
  for (int attempt = 0; attempt < attempts; ++attempt) {
    started = server_.Start(argv, port_file_, log_file_);
    if (started.ok() || attempt + 1 == attempts) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  if (!started.ok()) return started;
  std::lock_guard<std::mutex> lock(life_mu_);
  pid_ = server_.pid();
  ServerLife& life = report_.lives.emplace_back();
  life.pid = pid_;
  life.start_s = Seconds(Clock::now() - run_start_);
  return absl::OkStatus();
}

void Runner::Sample() {
  {
    const double load = LoadAverage();
    std::lock_guard<std::mutex> lock(stats_mu_);
    report_.load_max = std::max(report_.load_max, load);
    report_.load_end = load;
  }
  pid_t pid;
  {
    std::lock_guard<std::mutex> lock(life_mu_);
    pid = pid_;
  }
  if (pid <= 0) return;
  ProcessSample sample;
  sample.t_s = Seconds(Clock::now() - run_start_);
  absl::StatusOr<ProcessMemory> memory = ReadProcessMemory(pid);
  absl::StatusOr<int> fds = CountOpenFds(pid);
  if (!memory.ok() || !fds.ok()) return;
  sample.memory = *memory;
  sample.fds = *fds;
  std::lock_guard<std::mutex> lock(life_mu_);
  if (pid != pid_ || report_.lives.empty()) return;
  ServerLife& life = report_.lives.back();
  life.samples.push_back(sample);
  if (!life.has_warm &&
      sample.t_s - life.start_s >= absl::ToDoubleSeconds(options_.warmup)) {
    life.has_warm = true;
    life.warm = sample;
  }
}

void Runner::SampleLoop() {
  Clock::time_point next = Clock::now();
  while (sampling_.load()) {
    next += std::chrono::seconds(1);
    while (sampling_.load() && Clock::now() < next) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    if (sampling_.load()) Sample();
  }
}

void Runner::InjectFault(int k) {
  Sample();  // The life's last sample.
  const Fault fault = options_.fault;
  {
    std::lock_guard<std::mutex> lock(life_mu_);
    pid_ = 0;  // No more samples of this process.
  }
  // Without a restart nothing new is started from now on: the jobs the
  // fault cuts end there.
  if (!options_.restart) accepting_ = false;
  int in_flight, in_flight_slow;
  {
    std::lock_guard<std::mutex> lock(fault_mu_);
    down_ = true;
    epoch_ = k + 1;
    in_flight = active_calls_;
    in_flight_slow = active_slow_calls_;
  }
  const Clock::time_point signalled = Clock::now();
  {
    std::lock_guard<std::mutex> lock(stats_mu_);
    FaultEvent& event = report_.faults[k];
    event.fault = fault;
    event.at_s = Seconds(signalled - run_start_);
    event.in_flight = in_flight;
    event.in_flight_slow = in_flight_slow;
  }
  server_.Signal(fault == Fault::kSigterm ? SIGTERM : SIGKILL);
  const absl::Duration limit = fault == Fault::kSigterm
                                   ? options_.shutdown_grace + kStopMargin
                                   : absl::Seconds(5);
  absl::StatusOr<ChildExit> exit = server_.Wait(limit);
  if (!exit.ok()) {
    Problem("server exit",
            absl::StrCat("no exit within ", absl::FormatDuration(limit), " of ",
                         FaultName(fault), "; killed"));
    server_.Signal(SIGKILL);
    exit = server_.Wait(absl::InfiniteDuration());
  }
  const Clock::time_point exited = Clock::now();
  const ChildExit how = exit.value_or(ChildExit());
  if (fault == Fault::kSigterm && !(how.exited && how.exit_code == 0)) {
    Problem("server exit",
            absl::StrCat("SIGTERM: ", DescribeExit(how), ", not exit 0"));
  }
  if (fault == Fault::kSigkill && how.signal != SIGKILL) {
    Problem("server exit", absl::StrCat("SIGKILL: ", DescribeExit(how)));
  }
  {
    std::lock_guard<std::mutex> lock(life_mu_);
    report_.lives.back().exit = how;
    report_.server_cpu_s += how.cpu_s;
  }
  bool restarted = false;
  if (options_.restart) {
    if (absl::Status s = StartServer(listen_port_); !s.ok()) {
      Problem("restart", std::string(s.message()));
    } else {
      restarted = true;
      Sample();
    }
  }
  const Clock::time_point serving = Clock::now();
  {
    std::lock_guard<std::mutex> lock(fault_mu_);
    down_ = !restarted;
    settled_at_ = serving + absl::ToChronoNanoseconds(kReconnectSettle);
  }
  std::lock_guard<std::mutex> lock(stats_mu_);
  FaultEvent& event = report_.faults[k];
  event.stop_s = Seconds(exited - signalled);
  event.exit = how;
  event.restarted = restarted;
  event.restart_s = restarted ? Seconds(serving - exited) : 0;
}

void Runner::Progress(double t_s) {
  if (options_.progress == nullptr) return;
  std::lock_guard<std::mutex> lock(stats_mu_);
  *options_.progress << absl::StrFormat(
      "[%5.1f s] streams %u started, %u completed, %u failed; %u frames "
      "checked, %u mismatched\n",
      t_s, report_.started, report_.completed, report_.failed,
      frames_checked_.load(), report_.mismatches);
  options_.progress->flush();
}

absl::StatusOr<FaultReport> Runner::Run() {
  run_start_ = Clock::now();
  report_.load_start = LoadAverage();
  const bool own = options_.target.empty();
  std::string target = options_.target;
  if (own) {
    const std::string stem =
        absl::StrCat(options_.work_dir, "/headeye_fault.", getpid());
    port_file_ = stem + ".port";
    log_file_ = stem + ".server.log";
    std::remove(log_file_.c_str());
    if (absl::Status s = StartServer(0); !s.ok()) return s;
    listen_port_ = server_.port();
    target = absl::StrCat("127.0.0.1:", listen_port_);
  } else if (options_.target_pid > 0) {
    std::lock_guard<std::mutex> lock(life_mu_);
    pid_ = options_.target_pid;
    report_.lives.emplace_back().pid = pid_;
  }
  const absl::StatusOr<double> target_cpu_0 =
      own || options_.target_pid <= 0 ? absl::StatusOr<double>(0.0)
                                      : ProcessCpuSeconds(options_.target_pid);
  Sample();
  std::thread sampler([this] { SampleLoop(); });
  report_.faults.resize(options_.fault == Fault::kNone ? 0
                                                       : options_.fault_count);

  // Fast and slow streams on connections of their own; the slow ones keep
  // gRPC's initial flow-control window.
  const int slow_streams =
      static_cast<int>(std::lround(options_.streams * options_.slow_fraction));
  const int slow_channels =
      slow_streams == 0
          ? 0
          : std::max(1, static_cast<int>(std::ceil(options_.channels *
                                                   options_.slow_fraction)));
  std::vector<std::unique_ptr<v1::HeadEyeService::Stub>> fast_stubs, slow_stubs;
  for (int c = 0; c < options_.channels + slow_channels; ++c) {
    const bool slow = c >= options_.channels;
    grpc::ChannelArguments args;
    args.SetInt(GRPC_ARG_USE_LOCAL_SUBCHANNEL_POOL, 1);
    args.SetInt(GRPC_ARG_INITIAL_RECONNECT_BACKOFF_MS,
                static_cast<int>(absl::ToInt64Milliseconds(kInitialBackoff)));
    args.SetInt(GRPC_ARG_MAX_RECONNECT_BACKOFF_MS,
                static_cast<int>(absl::ToInt64Milliseconds(kMaxBackoff)));
    if (slow) args.SetInt(GRPC_ARG_HTTP2_BDP_PROBE, 0);
    (slow ? slow_stubs : fast_stubs)
        .push_back(v1::HeadEyeService::NewStub(grpc::CreateCustomChannel(
            target, grpc::InsecureChannelCredentials(), args)));
  }
  std::vector<std::unique_ptr<Slot>> slots;
  for (int s = 0; s < options_.streams; ++s) {
    const bool slow = s < slow_streams;
    v1::HeadEyeService::Stub* stub =
        slow ? slow_stubs[s % slow_stubs.size()].get()
             : fast_stubs[(s - slow_streams) % fast_stubs.size()].get();
    slots.push_back(std::make_unique<Slot>(this, s, slow, stub,
                                           options_.seed * 1000003 + s));
  }
  slots_running_ = options_.streams;
  const double client_cpu_0 = SelfCpuSeconds();
  const Clock::time_point load_start = Clock::now();
  for (std::unique_ptr<Slot>& slot : slots) slot->NextJob();

  // Faults at their times, a progress line every 10 s, until the end.
  const Clock::time_point end =
      load_start + absl::ToChronoNanoseconds(options_.duration);
  int next_fault = 0;
  Clock::time_point next_progress = load_start + std::chrono::seconds(10);
  while (Clock::now() < end && accepting_.load()) {
    const Clock::time_point fault_at =
        next_fault < static_cast<int>(report_.faults.size())
            ? load_start + absl::ToChronoNanoseconds(options_.duration *
                                                     (next_fault + 1) /
                                                     (options_.fault_count + 1))
            : end;
    const Clock::time_point wake = std::min({fault_at, next_progress, end});
    std::this_thread::sleep_until(wake);
    if (Clock::now() >= fault_at &&
        next_fault < static_cast<int>(report_.faults.size())) {
      InjectFault(next_fault);
      if (options_.progress != nullptr) {
        std::lock_guard<std::mutex> lock(stats_mu_);
        const FaultEvent& e = report_.faults[next_fault];
        *options_.progress << absl::StrFormat(
            "[%5.1f s] fault %d: %s, %d calls in flight; %s after %.0f ms%s\n",
            e.at_s, next_fault + 1, FaultName(e.fault), e.in_flight,
            DescribeExit(e.exit), 1000 * e.stop_s,
            e.restarted ? absl::StrFormat("; serving again after %.0f ms",
                                          1000 * e.restart_s)
                        : "");
      }
      ++next_fault;
      if (!options_.restart) break;
    }
    if (Clock::now() >= next_progress) {
      Progress(Seconds(Clock::now() - load_start));
      next_progress += std::chrono::seconds(10);
    }
  }
  accepting_ = false;
  {
    std::unique_lock<std::mutex> lock(slots_mu_);
    const auto drain = absl::ToChronoNanoseconds(
        kDrainTimeout + absl::Seconds(options_.slow_clip_s));
    if (!slots_done_.wait_for(lock, drain,
                              [this] { return slots_running_ == 0; })) {
      Problem("stuck streams",
              absl::StrCat(slots_running_, " still running ",
                           absl::FormatDuration(absl::FromChrono(drain)),
                           " after the end; cancelled"));
      cancelled_ = true;
      lock.unlock();
      for (std::unique_ptr<Slot>& slot : slots) slot->Cancel();
      lock.lock();
      slots_done_.wait(lock, [this] { return slots_running_ == 0; });
    }
  }
  report_.wall_s = Seconds(Clock::now() - load_start);
  report_.client_cpu_s = SelfCpuSeconds() - client_cpu_0;
  report_.frames_checked = frames_checked_.load();
  sampling_ = false;
  sampler.join();
  Sample();  // The end of the last life, with no load.

  if (own && server_.running()) {
    {
      std::lock_guard<std::mutex> lock(life_mu_);
      pid_ = 0;
    }
    absl::StatusOr<ChildExit> exit = server_.Stop();
    if (!exit.ok() || !exit->exited || exit->exit_code != 0) {
      Problem("server exit",
              absl::StrCat("the final SIGTERM: ",
                           exit.ok() ? DescribeExit(*exit)
                                     : std::string(exit.status().message())));
    }
    if (exit.ok()) {
      report_.lives.back().exit = *exit;
      report_.server_cpu_s += exit->cpu_s;
    }
  } else if (!own && options_.target_pid > 0) {
    absl::StatusOr<double> cpu = ProcessCpuSeconds(options_.target_pid);
    if (cpu.ok() && target_cpu_0.ok()) {
      report_.server_cpu_s = *cpu - *target_cpu_0;
    }
  }
  if (own) std::remove(port_file_.c_str());

  // The verdict's other parts.
  if (report_.completed == 0) {
    Problem("no stream completed", "the run proves nothing");
  }
  for (size_t i = 0; i < report_.lives.size(); ++i) {
    const ServerLife& life = report_.lives[i];
    if (!life.has_warm || life.samples.empty()) continue;
    const ProcessSample& end_sample = life.samples.back();
    const double growth_mib =
        (end_sample.memory.rss_kib - life.warm.memory.rss_kib) / 1024.0;
    if (growth_mib > options_.max_rss_growth_mib) {
      Problem("RSS growth",
              absl::StrFormat("server life %d: %.1f MiB after warm-up, %.1f "
                              "MiB at its end (+%.1f > %.1f MiB)",
                              i + 1, life.warm.memory.rss_kib / 1024.0,
                              end_sample.memory.rss_kib / 1024.0, growth_mib,
                              options_.max_rss_growth_mib));
    }
    if (end_sample.fds - life.warm.fds > options_.max_fd_growth) {
      Problem("fd growth",
              absl::StrFormat("server life %d: %d fds after warm-up, %d at "
                              "its end (> +%d)",
                              i + 1, life.warm.fds, end_sample.fds,
                              options_.max_fd_growth));
    }
  }
  for (const auto& [kind, count] : problem_counts_) {
    if (count > kDetailsPerKind) {
      report_.problems.push_back(
          absl::StrCat(kind, ": ", count - kDetailsPerKind, " more"));
    }
  }
  return report_;
}

}  // namespace

absl::StatusOr<FaultReport> RunFault(const FaultOptions& options) {
  if (absl::Status s = ValidateFaultOptions(options); !s.ok()) return s;
  Runner runner(options);
  return runner.Run();
}

std::string FormatReport(const FaultOptions& o, const FaultReport& r) {
  std::string out;
  const int slow = static_cast<int>(std::lround(o.streams * o.slow_fraction));
  absl::StrAppendFormat(
      &out,
      "headeye_fault: %d streams (%d slow, each at most %g frames/s) over %d "
      "connections (+%s for the slow ones) for %s, %.0f %% scripts; %s\n",
      o.streams, slow, o.slow_fps, o.channels,
      slow == 0
          ? "0"
          : absl::StrCat(std::max(
                1, static_cast<int>(std::ceil(o.channels * o.slow_fraction)))),
      absl::FormatDuration(o.duration), 100 * o.script_fraction,
      o.fault == Fault::kNone
          ? std::string("no faults")
          : absl::StrFormat(
                "fault %s x%d, %s, shutdown_grace %s", FaultName(o.fault),
                o.fault_count,
                o.restart ? "restarted on the same port" : "no restart",
                absl::FormatDuration(o.shutdown_grace)));
  absl::StrAppendFormat(
      &out,
      "streams: %u started (%u Synthesize, %u scripts; GAZE_LOCKED %u, PAPER "
      "%u, NATURAL %u; %u slow), %u completed (%u after resuming), %u cut, "
      "%u failed%s\n",
      r.started, r.synthesize, r.scripts, r.by_mode[0], r.by_mode[1],
      r.by_mode[2], r.slow, r.completed, r.completed_after_resume, r.cut,
      r.failed,
      r.failed_codes.empty()
          ? ""
          : absl::StrCat(" (", FormatCodes(r.failed_codes), ")"));
  absl::StrAppendFormat(
      &out,
      "calls: %u (%u resumed at the next frame missing); ended by a "
      "fault: %s\n",
      r.calls, r.resumes, FormatCodes(r.fault_codes));
  if (r.unavailable_outside_faults > 0) {
    absl::StrAppendFormat(&out,
                          "  and %u calls ended UNAVAILABLE outside any fault "
                          "(resumed; see the problems)\n",
                          r.unavailable_outside_faults);
  }
  for (const auto& [kind, message] : r.fault_messages) {
    absl::StrAppendFormat(&out, "  first %s: %s\n", kind, message);
  }
  absl::StrAppendFormat(
      &out,
      "frames: %u checked in %.1f s (%.0f frames/s), %u mismatched, %u lost, "
      "%u duplicated\n",
      r.frames_checked, r.wall_s,
      r.wall_s > 0 ? r.frames_checked / r.wall_s : 0, r.mismatches, r.lost,
      r.duplicated);
  for (size_t k = 0; k < r.faults.size(); ++k) {
    const FaultEvent& e = r.faults[k];
    int cut = 0, refused = 0;
    for (const auto& [code, n] : e.cut) cut += n;
    for (const auto& [code, n] : e.refused) refused += n;
    absl::StrAppendFormat(
        &out,
        "fault %d %s at %.1f s: %d calls in flight (%d slow), %d of them "
        "completed, %d cut (%d slow, %d before their first frame; %s); %d "
        "calls refused while it was down "
        "(%s); %s after %.0f ms%s\n",
        k + 1, FaultName(e.fault), e.at_s, e.in_flight, e.in_flight_slow,
        e.completed, cut, e.cut_slow, e.cut_unstarted, FormatCodes(e.cut),
        refused, FormatCodes(e.refused), DescribeExit(e.exit), 1000 * e.stop_s,
        e.restarted ? absl::StrFormat(", serving again %.0f ms later",
                                      1000 * e.restart_s)
                    : "");
  }
  if (o.target.empty() || o.target_pid > 0) {
    absl::StrAppendFormat(
        &out,
        "server: %d process%s, %.1f CPU-s (%.0f %% of a "
        "core over the run); this tool: %.1f CPU-s\n",
        r.lives.size(), r.lives.size() == 1 ? "" : "es", r.server_cpu_s,
        r.wall_s > 0 ? 100 * r.server_cpu_s / r.wall_s : 0, r.client_cpu_s);
  }
  absl::StrAppendFormat(&out,
                        "machine: load average %.2f at the start, %.2f at "
                        "most, %.2f at the end (this run's own included)\n",
                        r.load_start, r.load_max, r.load_end);
  auto mib = [](const ProcessSample& s) { return s.memory.rss_kib / 1024.0; };
  for (size_t i = 0; i < r.lives.size(); ++i) {
    const ServerLife& life = r.lives[i];
    if (life.samples.empty()) continue;
    double max_rss = 0, max_hwm = 0;
    int max_fds = 0;
    for (const ProcessSample& s : life.samples) {
      max_rss = std::max(max_rss, mib(s));
      max_hwm = std::max(max_hwm, s.memory.hwm_kib / 1024.0);
      max_fds = std::max(max_fds, s.fds);
    }
    const ProcessSample& first = life.samples.front();
    const ProcessSample& last = life.samples.back();
    absl::StrAppendFormat(
        &out,
        "server %d (pid %d, %.1f-%.1f s, %d samples): RSS MiB start %.1f, "
        "after warm-up %s, max %.1f, end %.1f (VmHWM %.1f); fds start %d, "
        "after warm-up %s, max %d, end %d\n",
        i + 1, life.pid, life.start_s, last.t_s, life.samples.size(),
        mib(first),
        life.has_warm ? absl::StrFormat("%.1f", mib(life.warm)) : "-", max_rss,
        mib(last), max_hwm, first.fds,
        life.has_warm ? absl::StrCat(life.warm.fds) : "-", max_fds, last.fds);
  }
  if (r.ok()) {
    out += "result: PASS\n";
  } else {
    out += absl::StrCat("result: FAIL, ", r.problems.size(), " problem",
                        r.problems.size() == 1 ? "" : "s", ":\n");
    for (const std::string& p : r.problems) out += "  " + p + "\n";
  }
  return out;
}

}  // namespace headeye::bench
