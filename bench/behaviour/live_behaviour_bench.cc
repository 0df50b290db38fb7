// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// One tick (an input at 60 Hz and the frames it makes due) of a live
// session of N NATURAL characters (60 fps, blinks), in three forms side by
// side: the model's LiveSession with about N/120 new targets a tick (one
// every 2 s a character); LiveBehaviourSession on the same inputs (what
// the server runs now: its cost without conversations); and
// LiveBehaviourSession with every character in a conversation, a turn
// every 2-6 s sent 2 s ahead, no targets (the conversations choose them),
// beside the model's LiveSession given point targets near a face at about
// the rate a conversation chooses them (two a second a character).

#include <cstdint>
#include <memory>
#include <type_traits>
#include <vector>

#include "benchmark/benchmark.h"
#include "headeye/behaviour/behaviour.h"
#include "headeye/behaviour/live.h"
#include "headeye/model/frame.h"
#include "headeye/model/live.h"
#include "headeye/model/script.h"

namespace headeye {
namespace {

constexpr double kTick = 1.0 / 60.0;
// Sessions are started again before this much clock (an hour is the most).
constexpr double kSessionS = 600.0;

class Random {
 public:
  explicit Random(uint64_t seed) : state_(seed) {}
  double Uniform(double lo, double hi) {
    state_ += 0x9E3779B97F4A7C15ULL;
    uint64_t z = state_;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    z ^= z >> 31;
    return lo + (hi - lo) * (static_cast<double>(z >> 11) * 0x1.0p-53);
  }

 private:
  uint64_t state_;
};

GazeScript Npc(uint32_t id) {
  GazeScript s;
  s.fps = 60;
  s.mode = SynthesisMode::kNatural;
  s.blinks = true;
  s.seed = id;
  return s;
}

enum class Form { kModel, kModelPoints, kBehaviourTargets, kBehaviourTalking };

// The inputs of one session, tick by tick.
class Game {
 public:
  Game(int n, Form form)
      : n_(n), form_(form), random_(n), next_turn_(n), talking_(n, false) {
    for (int i = 0; i < n; ++i) next_turn_[i] = random_.Uniform(0.5, 3.0);
  }

  LiveBehaviourInput Next() {
    LiveBehaviourInput in;
    const double now = clock_;
    clock_ += kTick;
    if (now == 0.0) {
      for (int i = 0; i < n_; ++i) {
        in.add.push_back({.id = static_cast<uint32_t>(i), .script = Npc(i)});
      }
    }
    for (int i = 0; i < n_; ++i) {
      if (form_ == Form::kBehaviourTalking) {
        // Turns sent 2 s ahead.
        if (next_turn_[i] - 2.0 <= now) {
          LiveTurn turn{
              .start_s = next_turn_[i],
              .role = turns_ % 2 ? Role::kSpeaking : Role::kListening};
          if (!talking_[i]) {
            talking_[i] = true;
            Conversation c;
            c.partner_eyes = {0.2, 0.1, 1.4};
            turn.conversation = c;
          }
          in.events.push_back({.id = static_cast<uint32_t>(i), .turn = turn});
          next_turn_[i] += random_.Uniform(2.0, 6.0);
          ++turns_;
        }
      } else if (form_ == Form::kModelPoints) {
        // About as many targets as a conversation chooses (two a second),
        // points on and beside a face.
        if (random_.Uniform(0, 1) < 2.0 * kTick) {
          in.events.push_back(
              {.id = static_cast<uint32_t>(i),
               .target = GazeTarget{
                   .onset_s = clock_ + 0.001,
                   .position = Vec3{random_.Uniform(-0.2, 0.4),
                                    random_.Uniform(0.0, 0.2), 1.4}}});
        }
      } else if (random_.Uniform(0, 1) < kTick / 2.0) {
        in.events.push_back(
            {.id = static_cast<uint32_t>(i),
             .target = GazeTarget{.onset_s = clock_ + 0.001,
                                  .yaw_deg = random_.Uniform(-40, 40)}});
      }
    }
    in.advance_to_s = clock_;
    return in;
  }

  double clock() const { return clock_; }

 private:
  const int n_;
  const Form form_;
  Random random_;
  std::vector<double> next_turn_;
  std::vector<bool> talking_;
  uint64_t turns_ = 0;
  double clock_ = 0.0;
};

LiveInput ModelInput(const LiveBehaviourInput& in) {
  LiveInput out{
      .add = in.add, .remove = in.remove, .advance_to_s = in.advance_to_s};
  for (const LiveBehaviourEvent& e : in.events) {
    out.events.push_back({.id = e.id, .target = *e.target});
  }
  return out;
}

template <typename Session>
void Run(benchmark::State& state, Form form) {
  const int n = static_cast<int>(state.range(0));
  std::unique_ptr<Session> session;
  std::unique_ptr<Game> game;
  size_t frames = 0;
  const auto tick = [&]() -> size_t {
    const LiveBehaviourInput in = game->Next();
    absl::Status s;
    if constexpr (std::is_same_v<Session, LiveSession>) {
      s = session->Apply(ModelInput(in));
    } else {
      s = session->Apply(in);
    }
    if (!s.ok()) state.SkipWithError("an input was refused");
    return session->TakeDue([](uint32_t, absl::Span<const Frame> f) {
      benchmark::DoNotOptimize(f.data());
    });
  };
  // A new session, its first second (adding, the first plans) untimed.
  const auto start = [&]() {
    session = std::make_unique<Session>();
    game = std::make_unique<Game>(n, form);
    while (game->clock() < 1.0) tick();
  };
  start();
  for (auto _ : state) {
    if (game->clock() >= kSessionS) {
      state.PauseTiming();
      start();
      state.ResumeTiming();
    }
    frames += tick();
  }
  state.counters["frames_per_tick"] = benchmark::Counter(
      static_cast<double>(frames), benchmark::Counter::kAvgIterations);
}

void BM_LiveTick_Model(benchmark::State& state) {
  Run<LiveSession>(state, Form::kModel);
}
void BM_LiveTick_ModelPoints(benchmark::State& state) {
  Run<LiveSession>(state, Form::kModelPoints);
}
void BM_LiveTick_BehaviourTargets(benchmark::State& state) {
  Run<LiveBehaviourSession>(state, Form::kBehaviourTargets);
}
void BM_LiveTick_BehaviourTalking(benchmark::State& state) {
  Run<LiveBehaviourSession>(state, Form::kBehaviourTalking);
}
BENCHMARK(BM_LiveTick_Model)->Arg(100)->Arg(1000);
BENCHMARK(BM_LiveTick_ModelPoints)->Arg(100)->Arg(1000);
BENCHMARK(BM_LiveTick_BehaviourTargets)->Arg(100)->Arg(1000);
BENCHMARK(BM_LiveTick_BehaviourTalking)->Arg(100)->Arg(1000);

}  // namespace
}  // namespace headeye

BENCHMARK_MAIN();
