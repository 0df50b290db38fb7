// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// headeye_fault, the load-and-fault tool (fault_main.cc is its command
// line): N concurrent streams against a real headeye-server for a set time,
// a random mix of Synthesize calls (single shifts in PAPER, GAZE_LOCKED and
// NATURAL) and SynthesizeScript calls (small random gaze scripts), every
// frame received checked bit for bit against the model evaluated here
// (EvaluateFrame, EvaluateScriptFrame) and every index sequence checked for
// gaps and duplicates. A fraction of the streams read slowly, so the
// server's flow control holds them. The server's RSS and open file
// descriptors are sampled every second. Faults on request: SIGTERM under
// load (in-flight streams must finish within --shutdown_grace or end with a
// clean status, and the server must exit 0) or SIGKILL, each followed by a
// restart on the same port, after which the cut streams resume from the
// next frame missing as the client library does (client/remote.h), and
// every frame is still checked: none may be lost or duplicated.

#ifndef HEADEYE_BENCH_FAULT_FAULT_H_
#define HEADEYE_BENCH_FAULT_FAULT_H_

#include <sys/types.h>

#include <cstdint>
#include <map>
#include <ostream>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/time/time.h"
#include "bench/support/server_child.h"
#include "headeye/model/frame.h"
#include "headeye/v1/headeye.pb.h"

namespace headeye::bench {

enum class Fault { kNone, kSigterm, kSigkill };

// "none", "sigterm", "sigkill" both ways; INVALID_ARGUMENT for another name.
const char* FaultName(Fault fault);
absl::StatusOr<Fault> ParseFault(const std::string& name);

struct FaultOptions {
  // The server: `server_binary` started as a child on 127.0.0.1, port 0 the
  // first time and the same port on every restart, with --log_level=warn,
  // --shutdown_grace=shutdown_grace, --drain_window=0 and `server_args`
  // appended; or, when `target` ("host:port") is set, an existing server
  // (no faults then; its /proc figures are read when target_pid is set).
  std::string server_binary;
  std::vector<std::string> server_args;
  std::string target;
  pid_t target_pid = 0;
  // The child's port file and its stderr (the server's log) go here.
  std::string work_dir = "/tmp";

  // Concurrent streams, >= 1, each starting its next call when one ends,
  // for `duration` (> 0); calls in flight then are read to their end.
  int streams = 8;
  // Connections the fast streams are spread over (>= 1); the slow streams
  // get their own, with BDP probing off so that each holds gRPC's initial
  // 64 KiB window (how flow control holds a slow reader).
  int channels = 4;
  absl::Duration duration = absl::Seconds(10);
  // When the "after warm-up" RSS and fd sample is taken, per server life.
  absl::Duration warmup = absl::Seconds(2);
  // Shares of the streams, in [0, 1]: gaze scripts among the calls, slow
  // readers among the streams.
  double script_fraction = 0.5;
  double slow_fraction = 0.25;
  // A slow reader takes at most slow_fps frames per second (> 0), and its
  // clips have at most slow_fps * slow_clip_s frames, so one lasts at most
  // slow_clip_s (> 0) plus the server's time, and at least slow_min_frames
  // from their start_frame, in [0, 4000] and at most the former: 2000
  // frames are 90-160 KB on the wire (45-80 bytes a frame), more than
  // gRPC's initial 64 KiB stream window, so the server cannot send a slow
  // clip whole and flow control holds the rest.
  double slow_fps = 2000;
  double slow_clip_s = 4;
  uint32_t slow_min_frames = 2000;

  // `fault_count` faults (>= 1 when fault is not kNone) evenly spaced over
  // the duration: fault k at duration * (k + 1) / (fault_count + 1). With
  // `restart` the server is started again on the same port at once after
  // each (after its exit for SIGTERM); without, the run ends with the first.
  Fault fault = Fault::kNone;
  int fault_count = 1;
  bool restart = true;
  absl::Duration shutdown_grace = absl::Seconds(2);

  uint64_t seed = 1;  // The requests' and scripts' randomness.
  // Failure thresholds: a server life's RSS and open fds at its end over
  // those after its warm-up.
  double max_rss_growth_mib = 32;
  int max_fd_growth = 8;
  // A line per fault and every 10 s while running, when set.
  std::ostream* progress = nullptr;
};

// OK, or INVALID_ARGUMENT naming the first unusable option.
absl::Status ValidateFaultOptions(const FaultOptions& options);

// One sample of a server process.
struct ProcessSample {
  double t_s = 0;  // Since the run's start.
  ProcessMemory memory;
  int fds = 0;
};

// One server process, from its start (or, for a --target, the run's) to
// its end.
struct ServerLife {
  pid_t pid = 0;
  double start_s = 0;  // Since the run's start.
  std::vector<ProcessSample> samples;
  // The first sample at least `warmup` after start_s, if the life lasted.
  bool has_warm = false;
  ProcessSample warm;
  ChildExit exit;  // Unset for a --target.
};

// One injected fault and the streams it cut.
struct FaultEvent {
  Fault fault = Fault::kNone;
  double at_s = 0;             // Since the run's start.
  int in_flight = 0;           // Calls in flight when the signal was sent,
  int in_flight_slow = 0;      // of them slow readers.
  int completed = 0;           // Of those, the ones that still ended OK.
  std::map<int, int> cut;      // The others, by gRPC status code,
  int cut_slow = 0;            // of them slow readers,
  int cut_unstarted = 0;       // and before their first frame.
  std::map<int, int> refused;  // Calls started while it was down, by code.
  double stop_s = 0;           // Signal to exit.
  bool restarted = false;
  double restart_s = 0;  // Exit to serving again.
  ChildExit exit;
};

struct FaultReport {
  double wall_s = 0;  // Start of load to the last stream's end.
  // Streams (one request or script, read to its end over as many calls as
  // it took).
  uint64_t started = 0;
  uint64_t completed = 0;
  uint64_t completed_after_resume = 0;  // Of completed, over > 1 call.
  uint64_t cut = 0;     // Ended by a fault, not resumed (no restart).
  uint64_t failed = 0;  // Ended otherwise (see problems).
  std::map<int, uint64_t> failed_codes;  // The failed ones' last status.
  uint64_t synthesize = 0, scripts = 0, slow = 0;  // Of started.
  uint64_t by_mode[3] = {0, 0, 0};  // GAZE_LOCKED, PAPER, NATURAL.
  // Calls: resumed ones (start_frame = next frame missing) and the status
  // of each call a fault ended, by code.
  uint64_t calls = 0;
  uint64_t resumes = 0;
  // Calls that ended UNAVAILABLE with no fault to explain it: resumed like
  // the others (as the client library would), and a problem of the run.
  uint64_t unavailable_outside_faults = 0;
  std::map<int, uint64_t> fault_codes;
  // The first message of each kind ("cut UNAVAILABLE", "refused
  // CANCELLED": cut in flight, or refused while the server was down).
  std::map<std::string, std::string> fault_messages;
  // Frames.
  uint64_t frames_checked = 0;
  uint64_t mismatches = 0;
  uint64_t lost = 0;
  uint64_t duplicated = 0;
  // The server.
  double server_cpu_s = 0;
  // The machine's 1-minute load average (/proc/loadavg) at the start, its
  // highest in the per-second samples, and at the end: the load includes
  // this run's own.
  double load_start = 0, load_max = 0, load_end = 0;
  double client_cpu_s = 0;  // This process's, for the load (the machine is
                            // shared with it).
  std::vector<ServerLife> lives;
  std::vector<FaultEvent> faults;
  // Every reason the run failed (mismatches, lost or duplicated frames,
  // unexpected statuses, exits, growth past the thresholds), the first few
  // of each kind in detail; empty when it passed.
  std::vector<std::string> problems;

  bool ok() const { return problems.empty(); }
};

// Runs the load (and faults) `options` describe and reports. A status only
// when the run could not be made (bad options, the server did not start);
// what went wrong during it is in the report.
absl::StatusOr<FaultReport> RunFault(const FaultOptions& options);

// The summary headeye_fault prints: streams, calls, frames, faults, server
// CPU, RSS and fds, the problems and the verdict.
std::string FormatReport(const FaultOptions& options,
                         const FaultReport& report);

// ---- Exposed for tests. ----

// OK when `got` is `expected` exactly: index, phases, target index and
// every double bit for bit (-0.0 is not 0.0, and a NaN only equals the
// same NaN). DATA_LOSS naming the first field that differs, with both
// values, otherwise (or FrameFromProto's error).
absl::Status CompareFrame(const Frame& expected, const v1::HeadEyeFrame& got);

// The Frame's doubles by field name, the ones CompareFrame checks bit for
// bit.
inline constexpr std::pair<const char*, double Frame::*> kFrameDoubles[] = {
    {"time_s", &Frame::time_s},
    {"head_yaw_deg", &Frame::head_yaw_deg},
    {"eye_yaw_deg", &Frame::eye_yaw_deg},
    {"gaze_yaw_deg", &Frame::gaze_yaw_deg},
    {"head_pitch_deg", &Frame::head_pitch_deg},
    {"eye_pitch_deg", &Frame::eye_pitch_deg},
    {"gaze_pitch_deg", &Frame::gaze_pitch_deg},
    {"eyelid_closure", &Frame::eyelid_closure}};

// A random valid request in a random mode (each a third of the time), with
// a random start_frame a tenth of the time, of at most max_frames frames
// (>= 100) and at least min_frames (<= 4000, <= max_frames) from its
// start_frame.
v1::GazeRequest RandomRequest(std::mt19937_64& rng, uint32_t min_frames,
                              uint32_t max_frames);
// A random valid gaze script of 1 to 6 targets, same.
v1::GazeScript RandomScript(std::mt19937_64& rng, uint32_t min_frames,
                            uint32_t max_frames);

}  // namespace headeye::bench

#endif  // HEADEYE_BENCH_FAULT_FAULT_H_
