// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// Gaze-script frames per second, registered into headeye_model_bench so they
// run in the same process as the single-shift Library/* benchmarks of
// model_bench.cc and can be read side by side:
//  - Script/<mode>/1target_55deg_2s_60fps: the figure 9 request as a
//    one-target script (the same frames as Library/<mode>/55deg_2s_60fps),
//    so the ratio is the script machinery's own cost;
//  - Script/<mode>/100targets_2min_60fps[_blinks][_chunked]: a game-like
//    script, 100 oblique targets over two minutes, without and with blinks,
//    frame by frame (EvaluateScriptFrame, each lookup cold) and in chunks of
//    4096 (EvaluateScriptFrames, each frame starting from the previous
//    one's place);
//  - Script/<mode>/10000targets_1h_1000fps_blinks: the contract's limit,
//    3,600,000 frames per clip, streamed in chunks of 4096;
//  - MakeScriptPlan/<mode>/10000targets: planning that script;
//  - the NATURAL rows again with every life switch on (suffix _life).
// Each reports items_per_second = frames (or plans) per second on one core.

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "benchmark/benchmark.h"
#include "headeye/model/frame.h"
#include "headeye/model/script.h"

namespace headeye {
namespace {

GazeScript OneTarget(SynthesisMode mode) {
  GazeScript s;
  s.targets = {{0.0, 55.0, 0.0, 2.0}};
  s.fps = 60.0;
  s.mode = mode;
  return s;
}

// K targets evenly over span_s, alternating wide yaw and pitch.
GazeScript Spread(size_t k_count, double span_s, double fps, SynthesisMode mode,
                  bool blinks, double end_time_s) {
  GazeScript s;
  s.fps = fps;
  s.mode = mode;
  s.blinks = blinks;
  s.seed = 7;
  s.end_time_s = end_time_s;
  for (size_t k = 0; k < k_count; ++k) {
    const double phase = static_cast<double>(k % 7) / 7.0;
    s.targets.push_back(
        {span_s * static_cast<double>(k) / static_cast<double>(k_count),
         (k % 2 == 0 ? 1.0 : -1.0) * (20.0 + 60.0 * phase),
         (k % 3 == 0 ? 1.0 : -1.0) * 40.0 * phase, 0.0});
  }
  return s;
}

struct Checksum {
  double angles = 0.0;
  uint32_t other = 0;
  void Add(const Frame& f) {
    angles += f.head_yaw_deg + f.eye_yaw_deg + f.gaze_yaw_deg +
              f.head_pitch_deg + f.eye_pitch_deg + f.gaze_pitch_deg +
              f.eyelid_closure + f.upper_lid_deg;
    other += static_cast<uint32_t>(f.eye_phase) * 4 +
             static_cast<uint32_t>(f.head_phase) + f.target_index;
  }
};

// Frame by frame through EvaluateScriptFrame, like Library/* does.
void BM_ScriptFrames(benchmark::State& state, const GazeScript& script) {
  const absl::StatusOr<ScriptPlan> plan = MakeScriptPlan(script);
  if (!plan.ok()) {
    state.SkipWithError(std::string(plan.status().message()).c_str());
    return;
  }
  const uint32_t n = plan->frame_count;
  for (auto _ : state) {
    Checksum sum;
    for (uint32_t i = 0; i < n; ++i) sum.Add(EvaluateScriptFrame(*plan, i));
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * n);
  state.counters["frames_per_clip"] = n;
}

// In chunks of 4096 through EvaluateScriptFrames, as a stream would.
void BM_ScriptChunks(benchmark::State& state, const GazeScript& script) {
  const absl::StatusOr<ScriptPlan> plan = MakeScriptPlan(script);
  if (!plan.ok()) {
    state.SkipWithError(std::string(plan.status().message()).c_str());
    return;
  }
  const uint32_t n = plan->frame_count;
  std::vector<Frame> chunk(4096);
  for (auto _ : state) {
    Checksum sum;
    for (uint32_t first = 0; first < n; first += 4096) {
      const uint32_t count = std::min<uint32_t>(4096, n - first);
      EvaluateScriptFrames(*plan, first, absl::MakeSpan(chunk.data(), count));
      for (uint32_t j = 0; j < count; ++j) sum.Add(chunk[j]);
    }
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * n);
  state.counters["frames_per_clip"] = n;
}

void BM_MakeScriptPlan(benchmark::State& state, const GazeScript& script) {
  for (auto _ : state) {
    absl::StatusOr<ScriptPlan> plan = MakeScriptPlan(script);
    benchmark::DoNotOptimize(plan);
  }
  state.SetItemsProcessed(state.iterations());
}

const int kRegistered = [] {
  for (SynthesisMode mode : {SynthesisMode::kGazeLocked, SynthesisMode::kPaper,
                             SynthesisMode::kNatural}) {
    const std::string m(SynthesisModeName(mode));
    const GazeScript one = OneTarget(mode);
    benchmark::RegisterBenchmark(
        ("Script/" + m + "/1target_55deg_2s_60fps").c_str(),
        [one](benchmark::State& s) { BM_ScriptFrames(s, one); });
    for (bool blinks : {false, true}) {
      const GazeScript game = Spread(100, 120.0, 60.0, mode, blinks, 0.0);
      const std::string name =
          "Script/" + m + "/100targets_2min_60fps" + (blinks ? "_blinks" : "");
      benchmark::RegisterBenchmark(name.c_str(), [game](benchmark::State& s) {
        BM_ScriptFrames(s, game);
      });
      benchmark::RegisterBenchmark(
          (name + "_chunked").c_str(),
          [game](benchmark::State& s) { BM_ScriptChunks(s, game); });
    }
    const GazeScript hour = Spread(10000, 3599.0, 1000.0, mode, true, 3599.999);
    benchmark::RegisterBenchmark(
        ("Script/" + m + "/10000targets_1h_1000fps_blinks").c_str(),
        [hour](benchmark::State& s) { BM_ScriptChunks(s, hour); })
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(
        ("MakeScriptPlan/" + m + "/10000targets").c_str(),
        [hour](benchmark::State& s) { BM_MakeScriptPlan(s, hour); })
        ->Unit(benchmark::kMillisecond);
  }
  // NATURAL with every life switch on, beside the same scripts without
  // (the NATURAL rows above).
  const auto with_life = [](GazeScript s) {
    s.life = {.microsaccades = true,
              .lids_follow_gaze = true,
              .blink_eye_dip = true,
              .corrective_saccades = true,
              .variability = true};
    return s;
  };
  const GazeScript one = with_life(OneTarget(SynthesisMode::kNatural));
  benchmark::RegisterBenchmark(
      "Script/NATURAL/1target_55deg_2s_60fps_life",
      [one](benchmark::State& s) { BM_ScriptFrames(s, one); });
  for (bool blinks : {false, true}) {
    const GazeScript game = with_life(
        Spread(100, 120.0, 60.0, SynthesisMode::kNatural, blinks, 0.0));
    const std::string name =
        std::string("Script/NATURAL/100targets_2min_60fps") +
        (blinks ? "_blinks" : "") + "_life";
    benchmark::RegisterBenchmark(name.c_str(), [game](benchmark::State& s) {
      BM_ScriptFrames(s, game);
    });
    benchmark::RegisterBenchmark(
        (name + "_chunked").c_str(),
        [game](benchmark::State& s) { BM_ScriptChunks(s, game); });
  }
  const GazeScript hour = with_life(
      Spread(10000, 3599.0, 1000.0, SynthesisMode::kNatural, true, 3599.999));
  benchmark::RegisterBenchmark(
      "Script/NATURAL/10000targets_1h_1000fps_blinks_life",
      [hour](benchmark::State& s) { BM_ScriptChunks(s, hour); })
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark(
      "MakeScriptPlan/NATURAL/10000targets_life",
      [hour](benchmark::State& s) { BM_MakeScriptPlan(s, hour); })
      ->Unit(benchmark::kMillisecond);
  return 0;
}();

}  // namespace
}  // namespace headeye
