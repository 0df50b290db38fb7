// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// headeye_live_bench: one Live session of N characters driven at 60 Hz
// over loopback against a real headeye-server (a child process, so its CPU
// time is its own), then SynthesizeScript of the same frames, side by side.
//
// For each N of --characters: the session adds N NATURAL characters (60
// fps, blinks on) and advances the clock by 1/60 s per tick for --seconds,
// each tick giving about N/120 characters a new target (one every 2 s
// each); with --paced the ticks follow the wall clock (a game's loop),
// otherwise they go back to back (the server's throughput). It reports the
// server's CPU per character-second (and so characters at 60 fps per
// server core) and the latency from writing an advance to reading its
// LiveOutput (p50, p99). Then it streams every character's script (its
// targets, end_time_s the session's length) with SynthesizeScript, 8 at
// once, and reports the same CPU per character-second. The first 20
// characters' frames are checked bit for bit against SynthesizeScript's.

#include <sched.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "absl/flags/flag.h"
#include "absl/flags/parse.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"
#include "absl/time/clock.h"
#include "absl/time/time.h"
#include "bench/support/server_child.h"
#include "grpcpp/grpcpp.h"
#include "headeye/model/live.h"
#include "headeye/v1/headeye.grpc.pb.h"
#include "proto/live_wire.h"
#include "proto/wire.h"
#include "tests/support/same_bits.h"

ABSL_FLAG(std::string, characters, "10,1000,10000",
          "Comma-separated session sizes N.");
ABSL_FLAG(double, seconds, 10.0, "Session length, seconds of clock.");
ABSL_FLAG(bool, paced, true, "Ticks follow the wall clock at 60 Hz.");
ABSL_FLAG(bool, pin, false, "Server on CPU 1, this client on CPU 0.");

namespace headeye::bench {
namespace {

constexpr double kTickS = 1.0 / 60.0;

bool PinTo(int cpu) {
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  return sched_setaffinity(0, sizeof set, &set) == 0;
}

double Percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(p * v.size()))];
}

uint64_t Next(uint64_t* state) {
  uint64_t z = (*state += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}
double Uniform(uint64_t* state, double lo, double hi) {
  return lo + (hi - lo) * (static_cast<double>(Next(state) >> 11) * 0x1.0p-53);
}

struct Result {
  double live_cpu_per_char_s = 0;
  double p50_ms = 0, p99_ms = 0;
  double script_cpu_per_char_s = 0;
  uint64_t frames = 0;
  int checked = 0;
  bool same = true;
};

absl::StatusOr<Result> RunOne(int n) {
  const std::string port_file =
      absl::StrCat("/tmp/headeye_live_bench_port_", getpid());
  ServerChild server;
  const bool pin = absl::GetFlag(FLAGS_pin);
  if (pin) PinTo(1);
  absl::Status started = server.Start(
      {HEADEYE_SERVER_PATH, "--listen=127.0.0.1:0", "--port-file=" + port_file,
       "--log_level=warn", "--stream_stall_timeout=0s"},
      port_file);
  if (pin) PinTo(0);
  if (!started.ok()) return started;
  auto channel = grpc::CreateChannel(absl::StrCat("127.0.0.1:", server.port()),
                                     grpc::InsecureChannelCredentials());
  auto stub = v1::HeadEyeService::NewStub(channel);

  const double seconds = absl::GetFlag(FLAGS_seconds);
  std::vector<GazeScript> scripts(n);
  std::vector<double> last_onset(n, -1.0);
  std::vector<std::vector<Frame>> kept(std::min(n, 20));
  uint64_t rng = 12345;
  LiveInput first;
  for (int id = 0; id < n; ++id) {
    GazeScript& s = scripts[id];
    s.fps = 60.0;
    s.mode = SynthesisMode::kNatural;
    s.blinks = true;
    s.seed = id;
    s.end_time_s = seconds;
    first.add.push_back(
        {.id = static_cast<uint32_t>(id), .start_s = 0.0, .script = [&] {
           GazeScript live = s;
           live.end_time_s = 0.0;
           return live;
         }()});
  }
  Result result;
  std::vector<double> latencies;
  grpc::ClientContext context;
  auto stream = stub->Live(&context);
  const double cpu_start = server.CpuSeconds();
  const absl::Time wall_start = absl::Now();
  const int ticks = static_cast<int>(std::floor(seconds / kTickS + 1e-9));
  for (int tick = 0; tick <= ticks; ++tick) {
    const double clock = tick * kTickS;
    LiveInput in = tick == 0 ? std::move(first) : LiveInput();
    in.advance_to_s = clock;
    // About one new target per character every 2 s.
    const int events = std::max(1, n / 120);
    for (int e = 0; e < events; ++e) {
      const int id = static_cast<int>(Next(&rng) % n);
      const double onset =
          std::max(last_onset[id] + 0.05, clock + Uniform(&rng, 0.02, 0.2));
      GazeTarget t{onset, Uniform(&rng, -60, 60), Uniform(&rng, -20, 20), 2.0};
      in.events.push_back({.id = static_cast<uint32_t>(id), .target = t});
      last_onset[id] = onset;
      if (onset < seconds) scripts[id].targets.push_back(t);
    }
    if (absl::GetFlag(FLAGS_paced)) {
      absl::SleepFor(wall_start + absl::Seconds(clock) - absl::Now());
    }
    const absl::Time sent = absl::Now();
    if (!stream->Write(wire::LiveInputToProto(in))) break;
    v1::LiveOutput out;
    if (!stream->Read(&out)) break;
    latencies.push_back(absl::ToDoubleMilliseconds(absl::Now() - sent));
    for (const v1::CharacterFrames& c : out.characters()) {
      result.frames += c.frames_size();
      if (c.id() < kept.size()) {
        for (const auto& f : c.frames()) {
          kept[c.id()].push_back(*wire::FrameFromProto(f));
        }
      }
    }
  }
  stream->WritesDone();
  const grpc::Status status = stream->Finish();
  if (!status.ok()) {
    return absl::InternalError(absl::StrCat("Live: ", status.error_message()));
  }
  const double live_cpu = server.CpuSeconds() - cpu_start;
  result.live_cpu_per_char_s = live_cpu / (static_cast<double>(n) * seconds);
  result.p50_ms = Percentile(latencies, 0.5);
  result.p99_ms = Percentile(latencies, 0.99);

  // The same frames through SynthesizeScript, 8 streams at once.
  const double script_cpu_start = server.CpuSeconds();
  std::vector<std::thread> workers;
  std::atomic<int> next{0};
  std::atomic<bool> same{true};
  std::atomic<int> checked{0};
  for (int w = 0; w < 8; ++w) {
    workers.emplace_back([&] {
      for (int id = next++; id < n; id = next++) {
        GazeScript& s = scripts[id];
        if (s.targets.empty()) continue;
        grpc::ClientContext c;
        auto reader =
            stub->SynthesizeScript(&c, wire::ScriptToProto(s, 0, 256));
        v1::FrameChunk chunk;
        size_t i = 0;
        while (reader->Read(&chunk)) {
          if (id < static_cast<int>(kept.size())) {
            for (const auto& f : chunk.frames()) {
              const Frame frame = *wire::FrameFromProto(f);
              if (i < kept[id].size() &&
                  !testing::SameFrame(frame, kept[id][i])) {
                same = false;
              }
              ++i;
            }
          }
        }
        if (id < static_cast<int>(kept.size())) ++checked;
        reader->Finish();
      }
    });
  }
  for (std::thread& t : workers) t.join();
  const double script_cpu = server.CpuSeconds() - script_cpu_start;
  result.script_cpu_per_char_s =
      script_cpu / (static_cast<double>(n) * seconds);
  result.same = same;
  result.checked = checked;
  (void)server.Stop();
  return result;
}

}  // namespace
}  // namespace headeye::bench

int main(int argc, char** argv) {
  absl::ParseCommandLine(argc, argv);
  std::printf(
      "| N | frames | Live server CPU per character-s | characters at 60 fps "
      "per core | advance->output p50 / p99 ms | SynthesizeScript CPU per "
      "character-s | Live / Script | checked |\n|---|---|---|---|---|---|---|"
      "---|\n");
  for (absl::string_view part :
       absl::StrSplit(absl::GetFlag(FLAGS_characters), ',')) {
    int n = 0;
    if (!absl::SimpleAtoi(part, &n) || n < 1) {
      std::fprintf(stderr, "--characters: bad size '%s'\n",
                   std::string(part).c_str());
      return 2;
    }
    absl::StatusOr<headeye::bench::Result> r = headeye::bench::RunOne(n);
    if (!r.ok()) {
      std::fprintf(stderr, "N = %d: %s\n", n, r.status().ToString().c_str());
      return 1;
    }
    std::printf(
        "| %d | %llu | %.2f us | %.0f | %.2f / %.2f | %.2f us | %.2fx | %d %s "
        "|\n",
        n, static_cast<unsigned long long>(r->frames),
        r->live_cpu_per_char_s * 1e6, 1.0 / r->live_cpu_per_char_s, r->p50_ms,
        r->p99_ms, r->script_cpu_per_char_s * 1e6,
        r->live_cpu_per_char_s / r->script_cpu_per_char_s, r->checked,
        r->same ? "same" : "DIFFER");
    std::fflush(stdout);
  }
  return 0;
}
