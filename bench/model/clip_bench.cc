// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// Clip::Evaluate beside the entry points it replaces, in one process so the
// rows read side by side (items_per_second = frames per second, one core):
//  - ClipVsOld/<mode>/shift_55deg_2s_60fps/{gaze_plan, clip_shift,
//    clip_script}: the figure 9 request as EvaluateFrames over its GazePlan,
//    as Clip::MakeShift and as Clip::Make(SingleShift), the whole clip per
//    iteration;
//  - ClipVsOld/<mode>/script_100targets_2min_60fps_blinks/{script_plan,
//    deprecated, clip}: a game-like script in chunks of 4096 through the
//    script planner's own evaluation (the code the script functions ran
//    before Clip), through the deprecated EvaluateScriptFrames wrapper, and
//    through Clip::Evaluate.

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "benchmark/benchmark.h"
#include "headeye/model/clip.h"
#include "headeye/model/frame.h"
#include "headeye/model/plan.h"
#include "headeye/model/script.h"
#include "model/internal/script_plan.h"

namespace headeye {
namespace {

GazeRequest Figure9(SynthesisMode mode) {
  GazeRequest r;
  r.angle_deg = 55.0;
  r.display_time_s = 2.0;
  r.fps = 60.0;
  r.mode = mode;
  return r;
}

// 100 oblique targets over two minutes with blinks, as script_bench.cc's.
GazeScript GameScript(SynthesisMode mode) {
  GazeScript s;
  s.fps = 60.0;
  s.mode = mode;
  s.blinks = true;
  s.seed = 7;
  s.end_time_s = 120.0;
  for (size_t k = 0; k < 100; ++k) {
    const double phase = static_cast<double>(k % 7) / 7.0;
    s.targets.push_back({120.0 * static_cast<double>(k) / 100.0,
                         (k % 2 == 0 ? 1.0 : -1.0) * (20.0 + 60.0 * phase),
                         (k % 3 == 0 ? 1.0 : -1.0) * 40.0 * phase, 0.0});
  }
  return s;
}

enum class Path { kOld, kDeprecated, kClip };

// `evaluate(first, span)` over [0, n) in chunks of `chunk`.
template <typename Evaluate>
void Run(benchmark::State& state, uint32_t n, uint32_t chunk,
         Evaluate evaluate) {
  std::vector<Frame> buffer(std::min(n, chunk));
  for (auto _ : state) {
    for (uint32_t first = 0; first < n; first += chunk) {
      const uint32_t count = std::min(chunk, n - first);
      evaluate(first, absl::MakeSpan(buffer.data(), count));
      benchmark::DoNotOptimize(buffer.data());
      benchmark::ClobberMemory();
    }
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * n);
}

void BM_Shift(benchmark::State& state, SynthesisMode mode, Path path) {
  const GazeRequest r = Figure9(mode);
  const GazePlan plan = *MakeGazePlan(r);
  const Clip shift = *Clip::MakeShift(r);
  const Clip script = *Clip::Make(SingleShift(r));
  const uint32_t n = plan.frame_count;
  switch (path) {
    case Path::kOld:
      return Run(state, n, n, [&](uint32_t first, absl::Span<Frame> out) {
        EvaluateFrames(plan, first, out);
      });
    case Path::kDeprecated:
      return Run(state, n, n, [&](uint32_t first, absl::Span<Frame> out) {
        shift.Evaluate(first, out);
      });
    case Path::kClip:
      return Run(state, n, n, [&](uint32_t first, absl::Span<Frame> out) {
        script.Evaluate(first, out);
      });
  }
}

void BM_Script(benchmark::State& state, SynthesisMode mode, Path path) {
  const GazeScript s = GameScript(mode);
  const internal::ScriptPlanData data =
      *internal::PlanScript(s, DefaultModelTables());
  const ScriptPlan deprecated = *MakeScriptPlan(s);
  const Clip clip = *Clip::Make(s);
  const uint32_t n = clip.frame_count();
  constexpr uint32_t kChunk = 4096;
  switch (path) {
    case Path::kOld:
      return Run(state, n, kChunk, [&](uint32_t first, absl::Span<Frame> out) {
        internal::EvaluateScriptFrames(data, first, out);
      });
    case Path::kDeprecated:
      return Run(state, n, kChunk, [&](uint32_t first, absl::Span<Frame> out) {
        EvaluateScriptFrames(deprecated, first, out);
      });
    case Path::kClip:
      return Run(state, n, kChunk, [&](uint32_t first, absl::Span<Frame> out) {
        clip.Evaluate(first, out);
      });
  }
}

const struct {
  SynthesisMode mode;
  const char* name;
} kModes[] = {{SynthesisMode::kGazeLocked, "gaze_locked"},
              {SynthesisMode::kPaper, "paper"},
              {SynthesisMode::kNatural, "natural"}};

const bool kRegistered = [] {
  for (const auto& m : kModes) {
    const std::string shift =
        std::string("ClipVsOld/") + m.name + "/shift_55deg_2s_60fps/";
    benchmark::RegisterBenchmark((shift + "gaze_plan").c_str(), BM_Shift,
                                 m.mode, Path::kOld);
    benchmark::RegisterBenchmark((shift + "clip_shift").c_str(), BM_Shift,
                                 m.mode, Path::kDeprecated);
    benchmark::RegisterBenchmark((shift + "clip_script").c_str(), BM_Shift,
                                 m.mode, Path::kClip);
    const std::string script = std::string("ClipVsOld/") + m.name +
                               "/script_100targets_2min_60fps_blinks/";
    benchmark::RegisterBenchmark((script + "script_plan").c_str(), BM_Script,
                                 m.mode, Path::kOld);
    benchmark::RegisterBenchmark((script + "deprecated").c_str(), BM_Script,
                                 m.mode, Path::kDeprecated);
    benchmark::RegisterBenchmark((script + "clip").c_str(), BM_Script, m.mode,
                                 Path::kClip);
  }
  return true;
}();

}  // namespace
}  // namespace headeye
