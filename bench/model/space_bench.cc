// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// Targets in space beside the angle script they extend, in one process so
// the rows read side by side (items_per_second = frames per second, one
// core), each a whole clip through Clip::Evaluate in chunks of 4096, without
// blinks (their cost is the angle scripts' own), and Clip::Make of each
// (".../plan", plans per second):
//  - Space/<mode>/angles_100targets_2min_60fps: the game-like script of
//    clip_bench.cc, every target an angle (the baseline);
//  - Space/<mode>/points_100targets_2min_60fps: the same onsets, every
//    target a point between 0.3 and 5 m, so each eye fixates it and the
//    eyes converge;
//  - Space/natural/paths_20targets_2min_60fps: 20 moving targets, each a
//    path of points walking past at 1-4 m for 4 s then standing, and a
//    point between them: pursuit, catch-up saccades, the head following.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "benchmark/benchmark.h"
#include "headeye/model/clip.h"
#include "headeye/model/frame.h"
#include "headeye/model/script.h"

namespace headeye {
namespace {

GazeScript Angles(SynthesisMode mode) {
  GazeScript s;
  s.fps = 60.0;
  s.mode = mode;
  s.end_time_s = 120.0;
  for (size_t k = 0; k < 100; ++k) {
    const double phase = static_cast<double>(k % 7) / 7.0;
    s.targets.push_back({120.0 * static_cast<double>(k) / 100.0,
                         (k % 2 == 0 ? 1.0 : -1.0) * (20.0 + 60.0 * phase),
                         (k % 3 == 0 ? 1.0 : -1.0) * 40.0 * phase, 0.0});
  }
  return s;
}

GazeScript Points(SynthesisMode mode) {
  GazeScript s = Angles(mode);
  for (size_t k = 0; k < s.targets.size(); ++k) {
    GazeTarget& t = s.targets[k];
    const double distance = 0.3 + 4.7 * static_cast<double>(k % 5) / 4.0;
    const double yaw = t.yaw_deg * 0.6 * 3.14159265358979323846 / 180.0;
    t.position = Vec3{distance * std::sin(yaw),
                      0.1 + (k % 3 == 0 ? 0.2 : -0.1) * distance,
                      0.09 + distance * std::cos(yaw)};
    t.yaw_deg = 0.0;
    t.pitch_deg = 0.0;
  }
  return s;
}

GazeScript Paths() {
  GazeScript s;
  s.fps = 60.0;
  s.mode = SynthesisMode::kNatural;
  s.end_time_s = 120.0;
  for (size_t k = 0; k < 20; ++k) {
    const double onset = 6.0 * static_cast<double>(k);
    const double depth = 1.0 + 3.0 * static_cast<double>(k % 4) / 3.0;
    const double side = k % 2 == 0 ? 1.0 : -1.0;
    GazeTarget walk;
    walk.onset_s = onset;
    walk.path = {{.time_s = 0.0, .position = Vec3{-side * depth, 0.1, depth}},
                 {.time_s = 4.0, .position = Vec3{side * depth, 0.1, depth}}};
    s.targets.push_back(walk);
    s.targets.push_back(
        {.onset_s = onset + 5.0, .position = Vec3{0.0, 0.0, 0.5}});
  }
  return s;
}

void Run(benchmark::State& state, const GazeScript& script) {
  const absl::StatusOr<Clip> clip = Clip::Make(script);
  if (!clip.ok()) {
    state.SkipWithError(std::string(clip.status().message()).c_str());
    return;
  }
  const uint32_t n = clip->frame_count();
  constexpr uint32_t kChunk = 4096;
  std::vector<Frame> buffer(std::min(n, kChunk));
  for (auto _ : state) {
    for (uint32_t first = 0; first < n; first += kChunk) {
      const uint32_t count = std::min(kChunk, n - first);
      clip->Evaluate(first, absl::MakeSpan(buffer.data(), count));
      benchmark::DoNotOptimize(buffer.data());
      benchmark::ClobberMemory();
    }
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * n);
}

void Plan(benchmark::State& state, const GazeScript& script) {
  for (auto _ : state) {
    absl::StatusOr<Clip> clip = Clip::Make(script);
    benchmark::DoNotOptimize(clip);
  }
}

const bool kRegistered = [] {
  for (const auto& [mode, name] :
       {std::pair{SynthesisMode::kGazeLocked, "gaze_locked"},
        std::pair{SynthesisMode::kNatural, "natural"}}) {
    const std::string prefix = std::string("Space/") + name + "/";
    benchmark::RegisterBenchmark(
        (prefix + "angles_100targets_2min_60fps").c_str(),
        [mode = mode](benchmark::State& st) { Run(st, Angles(mode)); });
    benchmark::RegisterBenchmark(
        (prefix + "points_100targets_2min_60fps").c_str(),
        [mode = mode](benchmark::State& st) { Run(st, Points(mode)); });
    benchmark::RegisterBenchmark(
        (prefix + "angles_100targets_2min_60fps/plan").c_str(),
        [mode = mode](benchmark::State& st) { Plan(st, Angles(mode)); });
    benchmark::RegisterBenchmark(
        (prefix + "points_100targets_2min_60fps/plan").c_str(),
        [mode = mode](benchmark::State& st) { Plan(st, Points(mode)); });
  }
  benchmark::RegisterBenchmark("Space/natural/paths_20targets_2min_60fps",
                               [](benchmark::State& st) { Run(st, Paths()); });
  benchmark::RegisterBenchmark("Space/natural/paths_20targets_2min_60fps/plan",
                               [](benchmark::State& st) { Plan(st, Paths()); });
  return true;
}();

}  // namespace
}  // namespace headeye
