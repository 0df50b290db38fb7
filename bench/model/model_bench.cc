// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// headeye_model_bench: how fast the model evaluates frames, in every mode,
// beside the floor, the same closed form written here as a bare loop (the
// math inlined by hand, no plan structs, no calls into the library).
//
// Each benchmark evaluates whole clips (frames 0..N-1 of one request) and
// reports items_per_second = frames per second on one core. Before timing,
// the bare loop is checked against the library frame by frame (to 1e-12
// degrees and equal phases), so the floor computes the same thing.
//
//   headeye_model_bench --benchmark_repetitions=5
//       --benchmark_report_aggregates_only=true --benchmark_min_time=0.5
// (one command line; the exact one used is in docs/performance.md).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "absl/types/span.h"
#include "benchmark/benchmark.h"
#include "headeye/model/frame.h"
#include "headeye/model/plan.h"
#include "headeye/model/request.h"

namespace headeye {
namespace {

struct BenchRequest {
  const char* name;
  double angle_deg, display_time_s, fps;
};

// The paper's figure 9 case at a game's 60 fps; a 10 s clip at 120 fps
// (mostly the hold after the motion); the clamp-heavy 90 degree case.
const BenchRequest kRequests[] = {
    {"55deg_2s_60fps", 55.0, 2.0, 60.0},
    {"m30deg_10s_120fps", -30.0, 10.0, 120.0},
    {"90deg_0.75s_1000fps", 90.0, 0.75, 1000.0},
};

GazePlan PlanFor(const BenchRequest& r, SynthesisMode mode) {
  GazeRequest request;
  request.angle_deg = r.angle_deg;
  request.display_time_s = r.display_time_s;
  request.fps = r.fps;
  request.mode = mode;
  return *MakeGazePlan(request);
}

// What every loop folds each frame into, so that no frame's work can be
// dropped by the optimiser; DoNotOptimize'd once per clip.
struct Checksum {
  double angles = 0.0;
  uint32_t phases = 0;
  void Add(const Frame& f) {
    angles += f.head_yaw_deg + f.eye_yaw_deg + f.gaze_yaw_deg;
    phases += static_cast<uint32_t>(static_cast<int>(f.eye_phase) * 4 +
                                    static_cast<int>(f.head_phase));
  }
};

// A whole clip's frames, written by the loop under test and then read back
// into a checksum: every loop, library or floor, produces the same Frames
// (all their fields) in memory, so none is timed for less output than
// another.
Checksum SumOf(const std::vector<Frame>& frames) {
  Checksum sum;
  for (const Frame& f : frames) sum.Add(f);
  return sum;
}

// --- The library -------------------------------------------------------------

// The clip through EvaluateFrames (`batched`, as the script server and the
// exporters fill a chunk) or one EvaluateFrame call a frame (as the
// per-frame Synthesize stream pulls them).
void BM_Library(benchmark::State& state, const BenchRequest& r,
                SynthesisMode mode, bool batched) {
  const GazePlan plan = PlanFor(r, mode);
  const uint32_t n = plan.frame_count;
  std::vector<Frame> frames(n);
  for (auto _ : state) {
    if (batched) {
      EvaluateFrames(plan, 0, absl::MakeSpan(frames));
    } else {
      for (uint32_t i = 0; i < n; ++i) frames[i] = EvaluateFrame(plan, i);
    }
    benchmark::DoNotOptimize(SumOf(frames));
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * n);
  state.counters["frames_per_clip"] = n;
}

// --- The floor: the same closed form as a bare loop --------------------------

// The numbers of one request, as plain locals: part starts, durations,
// amplitudes and shape constants (read from a plan once, outside the timed
// loop; the loop itself touches no library code or struct).
struct Constants {
  double fps;
  bool paper;
  double omr;
  double sac_start, sac_dur, sac_end, sac_amp, sac_a, sac_b;
  double vor_start, vor_dur, vor_end, vor_amp, vor_a, vor_b;
  double head_start, head_dur, head_end, head_amp, head_a, head_b;
  uint32_t n;
};

Constants ConstantsOf(const GazePlan& p) {
  return {p.request.fps,
          p.request.mode == SynthesisMode::kPaper,
          p.oculomotor_range_deg,
          p.eye_saccade.start_s,
          p.eye_saccade.duration_s,
          p.eye_saccade.end_s,
          p.eye_saccade.amplitude_deg,
          p.eye_saccade.shape.a,
          p.eye_saccade.shape.b,
          p.eye_vor.start_s,
          p.eye_vor.duration_s,
          p.eye_vor.end_s,
          p.eye_vor.amplitude_deg,
          p.eye_vor.shape.a,
          p.eye_vor.shape.b,
          p.head_movement.start_s,
          p.head_movement.duration_s,
          p.head_movement.end_s,
          p.head_movement.amplitude_deg,
          p.head_movement.shape.a,
          p.head_movement.shape.b,
          p.frame_count};
}

constexpr double kHalfPi = 1.57079632679489661923;

// Frame i of the clip, written out: P(t) = 0 before a part, g(u) inside,
// 1 after, with g(u) = e^(a (u - 1)) sin(pi u / 2)^b (model-spec D4, D7);
// PAPER: E = sac + vor; GAZE_LOCKED: E = clamp(G* - H, -OMR, OMR).
// always_inline so the floor really is one loop body.
__attribute__((always_inline)) inline void BareFrame(const Constants& c,
                                                     uint32_t i, Frame* f) {
  const double t = static_cast<double>(i) / c.fps;
  double ph = 0.0;
  if (t >= c.head_end) {
    ph = 1.0;
  } else if (t >= c.head_start) {
    const double u = (t - c.head_start) / c.head_dur;
    ph = std::exp(c.head_a * (u - 1.0) +
                  c.head_b * std::log(std::sin(kHalfPi * u)));
  }
  double ps = 0.0;
  if (t >= c.sac_end) {
    ps = 1.0;
  } else if (t >= c.sac_start) {
    const double u = (t - c.sac_start) / c.sac_dur;
    ps = std::exp(c.sac_a * (u - 1.0) +
                  c.sac_b * std::log(std::sin(kHalfPi * u)));
  }
  const double h = c.head_amp * ph;
  double e;
  if (c.paper) {
    double pv = 0.0;
    if (t >= c.vor_end) {
      pv = 1.0;
    } else if (t >= c.vor_start) {
      const double u = (t - c.vor_start) / c.vor_dur;
      pv = std::exp(c.vor_a * (u - 1.0) +
                    c.vor_b * std::log(std::sin(kHalfPi * u)));
    }
    e = c.sac_amp * ps + c.vor_amp * pv;
  } else {
    e = std::min(std::max(c.sac_amp * ps - h, -c.omr), c.omr);
  }
  *f = Frame();
  f->index = i;
  f->time_s = t;
  f->head_yaw_deg = h;
  f->eye_yaw_deg = e;
  f->gaze_yaw_deg = h + e;
  f->eye_phase = static_cast<EyePhase>(t < c.sac_start ? 0
                                       : t < c.sac_end ? 1
                                       : t < c.vor_end ? 2
                                                       : 3);
  f->head_phase = static_cast<HeadPhase>(t < c.head_start ? 0
                                         : t < c.head_end ? 1
                                                          : 2);
}

// NATURAL's numbers as plain locals (docs/model.md, "NATURAL").
struct NaturalConstants {
  double fps;
  double sign, a, head_end, omr, w0, r0;
  double g_start, g_dur, g_end, skew;
  double head_start, head_dur, head_end_s;
  double land_s, vor_end_s;
  uint32_t n;
};

NaturalConstants NaturalConstantsOf(const GazePlan& p) {
  return {p.request.fps,
          p.sign,
          p.abs_angle_deg,
          std::fabs(p.head_movement.amplitude_deg),
          p.oculomotor_range_deg,
          p.natural.soft_limit_width_deg,
          p.natural.soft_limit_release_deg,
          p.natural.desired_gaze.start_s,
          p.natural.desired_gaze.duration_s,
          p.natural.desired_gaze.end_s,
          p.natural.saccade_skew,
          p.head_movement.start_s,
          p.head_movement.duration_s,
          p.head_movement.end_s,
          p.eye_saccade.end_s,
          p.eye_vor.end_s,
          p.frame_count};
}

// mj(u) = 10 u^3 - 15 u^4 + 6 u^5 on [0, 1], its second half as
// 1 - mj(1 - u) (as the library computes it, so the floor is the same
// arithmetic).
__attribute__((always_inline)) inline double BareMj(double u) {
  if (u > 0.5) {
    const double v = 1.0 - u;
    return 1.0 - v * v * v * (10.0 + v * (-15.0 + 6.0 * v));
  }
  return u * u * u * (10.0 + u * (-15.0 + 6.0 * u));
}

// NATURAL frame i written out: H = rA mj, G* = A p(u; S) (two halves of
// mj), R = (rA - H) + (A - G*), w = w0 R / (R + R0) (only near the limit),
// E = soft limit of G* - H; phases from the plan's times.
__attribute__((always_inline)) inline void BareNaturalFrame(
    const NaturalConstants& c, uint32_t i, Frame* f) {
  const double t = static_cast<double>(i) / c.fps;
  double h;
  int hp;
  if (t < c.head_start) {
    h = 0.0;
    hp = 0;
  } else if (t < c.head_end_s) {
    h = c.head_end * BareMj((t - c.head_start) / c.head_dur);
    hp = 1;
  } else {
    h = c.head_end;
    hp = 2;
  }
  double g;
  if (t < c.g_start) {
    g = 0.0;
  } else if (t < c.g_end) {
    const double u = (t - c.g_start) / c.g_dur;
    if (u < c.skew) {
      const double rise = 2.0 * c.skew;
      g = c.a * (rise * BareMj(u / rise));
    } else {
      const double fall = 2.0 * (1.0 - c.skew);
      g = c.a * (1.0 - fall * BareMj((1.0 - u) / fall));
    }
  } else {
    g = c.a;
  }
  const double x = g - h;
  const double ax = std::fabs(x);
  double e;
  if (ax <= c.omr - c.w0) {  // Inside the band whatever its width (w <= w0).
    e = x;
  } else {
    const double rem = (c.head_end - h) + (c.a - g);
    const double w = c.w0 * (rem / (rem + c.r0));
    if (ax <= c.omr - w) {
      e = x;
    } else if (ax >= c.omr + w) {
      e = std::copysign(c.omr, x);
    } else {
      const double d = ax - c.omr + w;
      e = std::copysign(ax - d * d / (4.0 * w), x);
    }
  }
  *f = Frame();
  f->index = i;
  f->time_s = t;
  f->head_yaw_deg = c.sign * h + 0.0;
  f->eye_yaw_deg = c.sign * e + 0.0;
  f->gaze_yaw_deg = f->head_yaw_deg + f->eye_yaw_deg + 0.0;
  f->eye_phase = static_cast<EyePhase>(t < c.g_start     ? 0
                                       : t < c.land_s    ? 1
                                       : t < c.vor_end_s ? 2
                                                         : 3);
  f->head_phase = static_cast<HeadPhase>(hp);
}

// The floor must compute what the library does: checked once per run.
bool BareLoopMatchesLibrary(const GazePlan& plan, std::string* why) {
  const Constants c = ConstantsOf(plan);
  const NaturalConstants nc = NaturalConstantsOf(plan);
  const bool natural = plan.request.mode == SynthesisMode::kNatural;
  for (uint32_t i = 0; i < c.n; ++i) {
    Frame bare;
    if (natural) {
      BareNaturalFrame(nc, i, &bare);
    } else {
      BareFrame(c, i, &bare);
    }
    const Frame f = EvaluateFrame(plan, i);
    if (std::fabs(bare.head_yaw_deg - f.head_yaw_deg) > 1e-12 ||
        std::fabs(bare.eye_yaw_deg - f.eye_yaw_deg) > 1e-12 ||
        std::fabs(bare.gaze_yaw_deg - f.gaze_yaw_deg) > 1e-12 ||
        bare.eye_phase != f.eye_phase || bare.head_phase != f.head_phase ||
        bare.index != f.index || bare.time_s != f.time_s ||
        bare.head_pitch_deg != f.head_pitch_deg ||
        bare.eye_pitch_deg != f.eye_pitch_deg ||
        bare.gaze_pitch_deg != f.gaze_pitch_deg ||
        bare.eyelid_closure != f.eyelid_closure ||
        bare.target_index != f.target_index) {
      *why = "bare loop differs from the library at frame " + std::to_string(i);
      return false;
    }
  }
  return true;
}

void BM_BareLoop(benchmark::State& state, const BenchRequest& r,
                 SynthesisMode mode) {
  const GazePlan plan = PlanFor(r, mode);
  std::string why;
  if (!BareLoopMatchesLibrary(plan, &why)) {
    state.SkipWithError(why.c_str());
    return;
  }
  const Constants c = ConstantsOf(plan);
  std::vector<Frame> frames(c.n);
  for (auto _ : state) {
    for (uint32_t i = 0; i < c.n; ++i) BareFrame(c, i, &frames[i]);
    benchmark::DoNotOptimize(SumOf(frames));
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * c.n);
  state.counters["frames_per_clip"] = c.n;
}

// NATURAL's floor: its own loop, so that neither floor pays for the other
// mode's branches.
void BM_BareNaturalLoop(benchmark::State& state, const BenchRequest& r) {
  const GazePlan plan = PlanFor(r, SynthesisMode::kNatural);
  std::string why;
  if (!BareLoopMatchesLibrary(plan, &why)) {
    state.SkipWithError(why.c_str());
    return;
  }
  const NaturalConstants c = NaturalConstantsOf(plan);
  std::vector<Frame> frames(c.n);
  for (auto _ : state) {
    for (uint32_t i = 0; i < c.n; ++i) BareNaturalFrame(c, i, &frames[i]);
    benchmark::DoNotOptimize(SumOf(frames));
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * c.n);
  state.counters["frames_per_clip"] = c.n;
}

// Planning, once per request (what a stream pays before its first frame).
void BM_MakeGazePlan(benchmark::State& state, SynthesisMode mode) {
  GazeRequest request;
  request.angle_deg = 55.0;
  request.display_time_s = 2.0;
  request.fps = 60.0;
  request.mode = mode;
  for (auto _ : state) {
    absl::StatusOr<GazePlan> plan = MakeGazePlan(request);
    benchmark::DoNotOptimize(plan);
  }
  state.SetItemsProcessed(state.iterations());
}

// Registered side by side: library then floor, per request and mode.
const int kRegistered = [] {
  for (SynthesisMode mode : {SynthesisMode::kGazeLocked, SynthesisMode::kPaper,
                             SynthesisMode::kNatural}) {
    const std::string m(SynthesisModeName(mode));
    for (const BenchRequest& r : kRequests) {
      benchmark::RegisterBenchmark(
          ("Library/" + m + "/" + r.name).c_str(),
          [r, mode](benchmark::State& s) { BM_Library(s, r, mode, true); });
      benchmark::RegisterBenchmark(
          ("LibraryPerFrame/" + m + "/" + r.name).c_str(),
          [r, mode](benchmark::State& s) { BM_Library(s, r, mode, false); });
      if (mode == SynthesisMode::kNatural) {
        benchmark::RegisterBenchmark(
            ("BareLoop/" + m + "/" + r.name).c_str(),
            [r](benchmark::State& s) { BM_BareNaturalLoop(s, r); });
      } else {
        benchmark::RegisterBenchmark(
            ("BareLoop/" + m + "/" + r.name).c_str(),
            [r, mode](benchmark::State& s) { BM_BareLoop(s, r, mode); });
      }
    }
    benchmark::RegisterBenchmark(
        ("MakeGazePlan/" + m).c_str(),
        [mode](benchmark::State& s) { BM_MakeGazePlan(s, mode); });
  }
  return 0;
}();

}  // namespace
}  // namespace headeye

BENCHMARK_MAIN();
