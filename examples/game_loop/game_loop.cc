// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// A game loop driving 1,000 NPCs on one live session at 60 Hz (docs/live.md):
// every tick some NPCs get a random look-at, the session is advanced to the
// tick's time and each NPC's new frames are kept (a game would pose its
// rig with the last one). At the end every NPC's frames are checked, bit
// for bit, against SynthesizeScript of the script it amounts to: its script
// with its look-ats appended (display_time_s 0 as 2 s) and end_time_s the
// session's length.
//
//   game_loop --target=127.0.0.1:50051 [--npcs=1000] [--seconds=5] [--paced]
//   game_loop --local
//
// Exit 0 when every NPC matches; 1 otherwise (with the first difference).

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "absl/status/status.h"
#include "absl/types/span.h"
#include "headeye/client/client.h"
#include "headeye/client/live.h"
#include "headeye/client/remote.h"
#include "headeye/model/frame.h"
#include "headeye/model/script.h"

namespace {

struct Args {
  std::string target;
  bool local = false;
  int npcs = 1000;
  double seconds = 5.0;
  bool paced = false;
};

bool Parse(int argc, char** argv, Args* args) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto value = [&](const char* name) -> const char* {
      const std::string prefix = std::string(name) + "=";
      return a.rfind(prefix, 0) == 0 ? argv[i] + prefix.size() : nullptr;
    };
    if (const char* v = value("--target")) {
      args->target = v;
    } else if (const char* v = value("--npcs")) {
      args->npcs = std::atoi(v);
    } else if (const char* v = value("--seconds")) {
      args->seconds = std::atof(v);
    } else if (a == "--local") {
      args->local = true;
    } else if (a == "--paced") {
      args->paced = true;
    } else {
      std::fprintf(stderr, "game_loop: unknown argument %s\n", a.c_str());
      return false;
    }
  }
  return args->local != !args->target.empty() && args->npcs >= 1 &&
         args->seconds > 0;
}

// A small deterministic generator (SplitMix64).
class Random {
 public:
  explicit Random(uint64_t seed) : state_(seed) {}
  double Uniform(double lo, double hi) {
    uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    z ^= z >> 31;
    return lo + (hi - lo) * (static_cast<double>(z >> 11) * 0x1.0p-53);
  }

 private:
  uint64_t state_;
};

bool SameBits(const headeye::Frame& a, const headeye::Frame& b) {
  const double* da[] = {&a.time_s,         &a.head_yaw_deg,   &a.eye_yaw_deg,
                        &a.gaze_yaw_deg,   &a.head_pitch_deg, &a.eye_pitch_deg,
                        &a.gaze_pitch_deg, &a.eyelid_closure};
  const double* db[] = {&b.time_s,         &b.head_yaw_deg,   &b.eye_yaw_deg,
                        &b.gaze_yaw_deg,   &b.head_pitch_deg, &b.eye_pitch_deg,
                        &b.gaze_pitch_deg, &b.eyelid_closure};
  for (size_t i = 0; i < sizeof da / sizeof da[0]; ++i) {
    if (std::memcmp(da[i], db[i], sizeof(double)) != 0) return false;
  }
  return a.index == b.index && a.eye_phase == b.eye_phase &&
         a.head_phase == b.head_phase && a.target_index == b.target_index;
}

}  // namespace

int main(int argc, char** argv) {
  Args args;
  if (!Parse(argc, argv, &args)) {
    std::fprintf(stderr,
                 "usage: game_loop (--target=HOST:PORT | --local) [--npcs=N] "
                 "[--seconds=S] [--paced]\n");
    return 2;
  }
  headeye::client::RemoteOptions remote;
  remote.target = args.target;
  std::unique_ptr<headeye::client::LiveSession> session;
  std::unique_ptr<headeye::client::Client> client;
  if (args.local) {
    session = headeye::client::MakeLocalLiveSession();
    client = headeye::client::MakeLocalClient();
  } else {
    auto s = headeye::client::MakeRemoteLiveSession(remote);
    auto c = headeye::client::MakeRemoteClient(remote);
    if (!s.ok() || !c.ok()) {
      std::fprintf(stderr, "game_loop: %s\n",
                   (!s.ok() ? s.status() : c.status()).ToString().c_str());
      return 1;
    }
    session = *std::move(s);
    client = *std::move(c);
  }

  // The NPCs: NATURAL, blinking, each with its own seed and start pose.
  const int n = args.npcs;
  Random random(2026);
  std::vector<headeye::GazeScript> scripts(n);
  std::vector<double> last_onset(n, -1.0);
  std::vector<std::vector<headeye::Frame>> frames(n);
  for (int id = 0; id < n; ++id) {
    headeye::GazeScript& s = scripts[id];
    s.fps = 60.0;
    s.mode = headeye::SynthesisMode::kNatural;
    s.blinks = true;
    s.seed = 1000 + id;
    s.start.head_yaw_deg = random.Uniform(-30, 30);
    session->Add(id, 0.0, s);
  }

  const auto sink = [&](uint32_t id, absl::Span<const headeye::Frame> f) {
    frames[id].insert(frames[id].end(), f.begin(), f.end());
  };
  const auto wall_start = std::chrono::steady_clock::now();
  const int ticks = static_cast<int>(std::floor(args.seconds * 60 + 1e-9));
  for (int tick = 0; tick <= ticks; ++tick) {
    const double now = tick / 60.0;
    // Something catches a few NPCs' eyes: a target 50-300 ms ahead.
    for (int e = 0; e < n / 100 + 1; ++e) {
      const int id = static_cast<int>(random.Uniform(0, n));
      const double onset =
          std::max(last_onset[id] + 0.05, now + random.Uniform(0.05, 0.3));
      const headeye::GazeTarget look{onset, random.Uniform(-70, 70),
                                     random.Uniform(-25, 25), 0.0};
      session->LookAt(id, look);
      last_onset[id] = onset;
      headeye::GazeTarget as_script = look;
      as_script.display_time_s = 2.0;  // The session reads 0 as 2 s.
      scripts[id].targets.push_back(as_script);
    }
    if (args.paced) {
      std::this_thread::sleep_until(
          wall_start +
          std::chrono::microseconds(static_cast<int64_t>(now * 1e6)));
    }
    if (absl::Status s = session->Advance(now, sink); !s.ok()) {
      std::fprintf(stderr, "game_loop: tick %d: %s\n", tick,
                   s.ToString().c_str());
      return 1;
    }
  }
  if (absl::Status s = session->Close(); !s.ok()) {
    std::fprintf(stderr, "game_loop: %s\n", s.ToString().c_str());
    return 1;
  }

  // Every NPC against SynthesizeScript of its script.
  int checked = 0;
  uint64_t total = 0;
  for (int id = 0; id < n; ++id) {
    headeye::GazeScript& s = scripts[id];
    if (s.targets.empty()) continue;
    s.end_time_s = args.seconds;
    size_t i = 0;
    bool same = true;
    const absl::Status status =
        client->SynthesizeScript(s, 0, [&](const headeye::Frame& f) {
          if (i < frames[id].size() && !SameBits(f, frames[id][i])) {
            same = false;
          }
          ++i;
          return absl::OkStatus();
        });
    if (!status.ok() || !same || i != frames[id].size()) {
      std::fprintf(stderr,
                   "game_loop: NPC %d differs from SynthesizeScript (%s, %zu "
                   "frames vs %zu)\n",
                   id, status.ToString().c_str(), i, frames[id].size());
      return 1;
    }
    ++checked;
    total += i;
  }
  std::printf(
      "%d NPCs, %d ticks at 60 Hz, %llu frames: all %d checked equal "
      "SynthesizeScript bit for bit\n",
      n, ticks + 1, static_cast<unsigned long long>(total), checked);
  return 0;
}
