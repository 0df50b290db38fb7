// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// Eyelids and blinks (behaviour-spec section 3): the generator against its
// published outputs, the closure worked by hand, gaze-evoked probability by
// amplitude band over many seeded shifts, the spontaneous rate over a long
// fixation, no blink starting in a saccade (a spontaneous one running into
// one only if it started before that shift's onset), closing/hold/opening
// durations measured from frames, closure continuous in [0, 1], and the same
// seed giving the same frames.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "gtest/gtest.h"
#include "headeye/model/frame.h"
#include "headeye/model/script.h"
#include "model/internal/blinks.h"
#include "model/internal/script_plan.h"
#include "tests/model/script_test_util.h"

namespace headeye {
namespace {

constexpr double kPi = 3.14159265358979323846;

using ::headeye::testing::ScriptDataOf;

// --- The generator -----------------------------------------------------------

TEST(SplitMix64Test, PublishedOutputs) {
  // Seed 0: Vigna's splitmix64.c; seed 1234567: the Rosetta Code task.
  EXPECT_EQ(SplitMix64Output(0, 1), 0xE220A8397B1DCDAFULL);
  EXPECT_EQ(SplitMix64Output(0, 2), 0x6E789E6AA1B965F4ULL);
  EXPECT_EQ(SplitMix64Output(0, 3), 0x06C45D188009454FULL);
  EXPECT_EQ(SplitMix64Output(0, 4), 0xF88BB8A8724C81ECULL);
  EXPECT_EQ(SplitMix64Output(1234567, 1), 6457827717110365317ULL);
  EXPECT_EQ(SplitMix64Output(1234567, 2), 3203168211198807973ULL);
  EXPECT_EQ(SplitMix64Output(1234567, 3), 9817491932198370423ULL);
  EXPECT_EQ(SplitMix64Output(1234567, 4), 4593380528125082431ULL);
  EXPECT_EQ(SplitMix64Output(1234567, 5), 16408922859458223821ULL);
}

TEST(SplitMix64Test, UnitIntervalMapping) {
  EXPECT_EQ(UnitIntervalOf(0), 0.0);
  EXPECT_EQ(UnitIntervalOf(2047), 0.0);  // The low 11 bits are dropped.
  EXPECT_EQ(UnitIntervalOf(2048), 0x1.0p-53);
  EXPECT_EQ(UnitIntervalOf(~0ULL), 1.0 - 0x1.0p-53);
  EXPECT_EQ(UnitIntervalOf(1ULL << 63), 0.5);
}

TEST(SplitMix64Test, DrawLayout) {
  // n = 16 key + 2 draw + stream + 1, written out.
  const uint64_t seed = 0x0123456789ABCDEFULL;
  EXPECT_EQ(BlinkUniform(seed, BlinkStream::kGazeEvoked, 0,
                         BlinkDraw::kOccursOrPosition),
            UnitIntervalOf(SplitMix64Output(seed, 1)));
  EXPECT_EQ(BlinkUniform(seed, BlinkStream::kSpontaneous, 0,
                         BlinkDraw::kOccursOrPosition),
            UnitIntervalOf(SplitMix64Output(seed, 2)));
  EXPECT_EQ(
      BlinkUniform(seed, BlinkStream::kGazeEvoked, 3, BlinkDraw::kOpening),
      UnitIntervalOf(SplitMix64Output(seed, 16 * 3 + 8 + 0 + 1)));
  EXPECT_EQ(
      BlinkUniform(seed, BlinkStream::kSpontaneous, 1000, BlinkDraw::kLead),
      UnitIntervalOf(SplitMix64Output(seed, 16000 + 2 + 1 + 1)));
}

// --- Kinematics by hand ------------------------------------------------------

TEST(BlinkKinematicsTest, ClosureByHand) {
  // Shortest blink: closing 60 ms, hold 20 ms, reopening 150 ms.
  const Blink b = MakeBlink(1.0, 0.0, 0.0, 0.0);
  EXPECT_DOUBLE_EQ(b.closed_s, 1.06);
  EXPECT_DOUBLE_EQ(b.reopen_s, 1.08);
  EXPECT_DOUBLE_EQ(b.end_s, 1.23);
  EXPECT_EQ(BlinkClosureAt(b, 0.999), 0.0);
  EXPECT_EQ(BlinkClosureAt(b, 1.0), 0.0);
  EXPECT_NEAR(BlinkClosureAt(b, 1.03), 0.5, 1e-12);
  EXPECT_NEAR(BlinkClosureAt(b, 1.015), 0.5 * (1 - std::cos(kPi / 4)), 1e-12);
  EXPECT_EQ(BlinkClosureAt(b, 1.06), 1.0);
  EXPECT_EQ(BlinkClosureAt(b, 1.07), 1.0);
  EXPECT_EQ(BlinkClosureAt(b, 1.08), 1.0);
  EXPECT_NEAR(BlinkClosureAt(b, 1.155), 0.5, 1e-12);
  EXPECT_EQ(BlinkClosureAt(b, 1.23), 0.0);
  // Longest (u -> 1): 100, 50, 250 ms, 0.4 s in all.
  const double almost = 1.0 - 0x1.0p-53;
  const Blink c = MakeBlink(0.0, almost, almost, almost);
  EXPECT_NEAR(c.closed_s, 0.100, 1e-12);
  EXPECT_NEAR(c.reopen_s - c.closed_s, 0.050, 1e-12);
  EXPECT_NEAR(c.end_s - c.reopen_s, 0.250, 1e-12);
  EXPECT_LE(c.end_s, kBlinkMaxDurationS);
}

TEST(GazeBlinkProbabilityTest, RisesWithAmplitude) {
  EXPECT_EQ(GazeBlinkProbability(0.0), 0.0);
  EXPECT_EQ(GazeBlinkProbability(5.0), 0.0);
  EXPECT_NEAR(GazeBlinkProbability(19.0), 0.97 * 14.0 / 28.0, 1e-15);
  EXPECT_EQ(GazeBlinkProbability(33.0), 0.97);
  EXPECT_EQ(GazeBlinkProbability(120.0), 0.97);
  double previous = 0.0;
  for (double a = 0.0; a <= 60.0; a += 0.25) {
    ASSERT_GE(GazeBlinkProbability(a), previous);
    previous = GazeBlinkProbability(a);
  }
}

// --- Scripts with blinks -----------------------------------------------------

// Targets alternating at +-amplitude/2 in yaw, `gap_s` apart: after the
// first, every shift is `amplitude` (GAZE_LOCKED lands exactly).
GazeScript Alternating(double amplitude, int k_count, double gap_s,
                       uint64_t seed, double fps) {
  GazeScript s;
  s.fps = fps;
  s.blinks = true;
  s.seed = seed;
  for (int k = 0; k < k_count; ++k) {
    s.targets.push_back(
        {0.5 + gap_s * k, (k % 2 == 0 ? 0.5 : -0.5) * amplitude, 0.0, 0.0});
  }
  return s;
}

TEST(BlinksOffTest, ClosureIsZeroInEveryFrame) {
  GazeScript s = Alternating(80.0, 20, 1.0, 7, 1000.0);
  s.blinks = false;
  const internal::ScriptPlanData plan = ScriptDataOf(s);
  EXPECT_TRUE(plan.blinks.gaze_evoked.empty());
  for (uint32_t i = 0; i < plan.frame_count; ++i) {
    ASSERT_EQ(EvaluateScriptFrame(plan, i).eyelid_closure, 0.0) << i;
  }
}

TEST(GazeEvokedTest, ProbabilityByAmplitudeBand) {
  struct Band {
    double amplitude, low, high;
  };
  // 41 seeds x 49 shifts = 2009 shifts per band; bands at about +-5 sigma
  // of a binomial around the model's p (0.97, 0.485, 0).
  for (const Band& band : {Band{70.0, 0.95, 0.99}, Band{40.0, 0.95, 0.99},
                           Band{19.0, 0.43, 0.54}, Band{4.0, 0.0, 0.0}}) {
    int blinks = 0, shifts = 0;
    for (uint64_t seed = 1; seed <= 41; ++seed) {
      const internal::ScriptPlanData plan =
          ScriptDataOf(Alternating(band.amplitude, 50, 3.0, seed, 60.0));
      for (size_t k = 1; k < plan.shifts.size(); ++k) {
        ASSERT_NEAR(plan.shifts[k].amplitude_deg, band.amplitude, 1e-9);
        ++shifts;
      }
      for (const GazeEvokedBlink& g : plan.blinks.gaze_evoked) {
        blinks += g.shift_index >= 1;
      }
    }
    const double rate = static_cast<double>(blinks) / shifts;
    EXPECT_GE(rate, band.low) << band.amplitude << " deg";
    EXPECT_LE(rate, band.high) << band.amplitude << " deg";
  }
}

TEST(GazeEvokedTest, StartsWithin40MsBeforeTheFirstOnset) {
  int checked = 0;
  for (uint64_t seed = 1; seed <= 10; ++seed) {
    const internal::ScriptPlanData plan =
        ScriptDataOf(Alternating(50.0, 40, 2.0, seed, 1000.0));
    for (const GazeEvokedBlink& g : plan.blinks.gaze_evoked) {
      const ShiftPlan& s = plan.shifts[g.shift_index];
      const double first =
          s.onset_s + std::min(s.eye_saccade.start_s, s.head_movement.start_s);
      EXPECT_LT(g.blink.start_s, first);
      EXPECT_GE(g.blink.start_s, first - 0.040 - 1e-12);
      EXPECT_GE(g.blink.start_s, s.onset_s);
      // In the frames: closing from the first frame after the start.
      const uint32_t i =
          static_cast<uint32_t>(std::ceil(g.blink.start_s * 1000.0 + 1e-9));
      EXPECT_GT(EvaluateScriptFrame(plan, i + 1).eyelid_closure, 0.0);
      EXPECT_EQ(EvaluateScriptAt(plan, g.blink.start_s).eyelid_closure, 0.0);
      ++checked;
    }
  }
  EXPECT_GT(checked, 350);
}

TEST(SpontaneousTest, RateOverALongFixation) {
  for (uint64_t seed : {1ULL, 2ULL, 99ULL, 123456789ULL, ~0ULL}) {
    GazeScript s;
    s.targets = {{0.0, 10.0, 0.0, 0.0}};
    s.fps = 100.0;
    s.end_time_s = 3600.0;
    s.blinks = true;
    s.seed = seed;
    const internal::ScriptPlanData plan = ScriptDataOf(s);
    const std::vector<Blink> blinks =
        SpontaneousBlinksBetween(plan.blinks, 0.0, 3600.0);
    const double fixation_min = FixationTimeAt(plan.blinks, 3600.0) / 60.0;
    EXPECT_GT(fixation_min, 59.9);
    const double per_minute = blinks.size() / fixation_min;
    EXPECT_GE(per_minute, 14.5) << seed;  // 10-20 (Doughty 2001), ~15.
    EXPECT_LE(per_minute, 15.5) << seed;
    // Intervals: 1-7 s, mean 4 s.
    double sum = 0.0, shortest = 1e9, longest = 0.0;
    for (size_t i = 1; i < blinks.size(); ++i) {
      const double gap = blinks[i].start_s - blinks[i - 1].start_s;
      sum += gap;
      shortest = std::min(shortest, gap);
      longest = std::max(longest, gap);
    }
    EXPECT_GE(shortest, 1.0);
    EXPECT_LE(longest, 7.0);
    EXPECT_NEAR(sum / (blinks.size() - 1), 4.0, 0.2);
    // The frames show exactly these blinks (and the one gaze-evoked blink
    // the 10 degree shift may have): count rising edges of the closure.
    int episodes = 0;
    double previous = 0.0;
    for (uint32_t i = 0; i < plan.frame_count; ++i) {
      const double c = EvaluateScriptFrame(plan, i).eyelid_closure;
      episodes += previous == 0.0 && c > 0.0;
      previous = c;
    }
    EXPECT_EQ(episodes,
              static_cast<int>(blinks.size() + plan.blinks.gaze_evoked.size()));
  }
}

// A busy script: hundreds of shifts 0.3-2.5 s apart.
GazeScript Busy(uint64_t seed) {
  GazeScript s;
  s.fps = 1000.0;
  s.blinks = true;
  s.seed = seed;
  uint64_t x = seed;
  double onset = 0.2;
  for (int k = 0; k < 300; ++k) {
    x = SplitMix64Output(x, 1);
    const double u = UnitIntervalOf(x);
    s.targets.push_back(
        {onset, -80.0 + 160.0 * u, 50.0 * (u - 0.5) * (k % 2), 0.0});
    onset += 0.3 + 2.2 * UnitIntervalOf(SplitMix64Output(x, 2));
  }
  return s;
}

// No blink starts in a saccade, and a spontaneous blink overlaps a saccade
// only when it started before that shift's onset, before the planner knew
// of the shift (behaviour-spec 3.2 and 2.9): it runs on.
TEST(SpontaneousTest, NoBlinkStartsInASaccadeAndOnlyEarlierOnesRunIntoOne) {
  int spontaneous = 0, gaze = 0, run_on = 0;
  for (uint64_t seed = 1; seed <= 4; ++seed) {
    for (SynthesisMode mode :
         {SynthesisMode::kGazeLocked, SynthesisMode::kPaper,
          SynthesisMode::kNatural}) {
      GazeScript s = Busy(seed);
      s.mode = mode;
      const internal::ScriptPlanData plan = ScriptDataOf(s);
      for (const GazeEvokedBlink& g : plan.blinks.gaze_evoked) {
        ASSERT_NE(EvaluateScriptAt(plan, g.blink.start_s).eye_phase,
                  EyePhase::kSaccade);
        ++gaze;
      }
      for (const Blink& b :
           SpontaneousBlinksBetween(plan.blinks, 0.0, plan.end_time_s)) {
        ASSERT_NE(EvaluateScriptAt(plan, b.start_s).eye_phase,
                  EyePhase::kSaccade);
        const uint32_t k = EvaluateScriptAt(plan, b.start_s).target_index;
        // Sampled every 0.5 ms over the whole blink, ends included: in a
        // saccade only of a later shift.
        bool ran_on = false;
        for (double t = b.start_s; t <= b.end_s + 1e-12; t += 0.0005) {
          const Frame f = EvaluateScriptAt(plan, std::min(t, b.end_s));
          if (f.eye_phase == EyePhase::kSaccade) {
            ASSERT_GT(f.target_index, k)
                << "spontaneous blink at " << b.start_s;
            ASSERT_LT(b.start_s, s.targets[f.target_index].onset_s);
            ran_on = true;
          }
        }
        run_on += ran_on;
        ++spontaneous;
      }
    }
  }
  EXPECT_GT(spontaneous, 100);
  EXPECT_GT(gaze, 1000);
  EXPECT_GT(run_on, 0);
}

// Durations measured on 1000 fps frames, one blink after another.
TEST(BlinkFramesTest, ClosingHoldAndReopeningDurations) {
  GazeScript s;
  s.targets = {{0.0, 40.0, 0.0, 0.0}, {300.0, -40.0, 10.0, 0.0}};
  s.fps = 1000.0;
  s.end_time_s = 600.0;
  s.blinks = true;
  s.seed = 2024;
  const internal::ScriptPlanData plan = ScriptDataOf(s);
  std::vector<double> closing, hold, opening;
  uint32_t first_open = 0, first_closed = 0, last_closed = 0;
  double previous = 0.0;
  for (uint32_t i = 0; i < plan.frame_count; ++i) {
    const double c = EvaluateScriptFrame(plan, i).eyelid_closure;
    if (previous == 0.0 && c > 0.0) first_open = i;
    if (previous < 1.0 && c == 1.0) first_closed = i;
    if (c == 1.0) last_closed = i;
    if (previous > 0.0 && c == 0.0) {
      closing.push_back((first_closed - first_open) * 1e-3);
      hold.push_back((last_closed - first_closed + 1) * 1e-3);
      opening.push_back((i - last_closed) * 1e-3);
    }
    previous = c;
  }
  ASSERT_GT(closing.size(), 100u);
  auto check = [](const std::vector<double>& v, double lo, double hi,
                  const char* what) {
    const double mn = *std::min_element(v.begin(), v.end());
    const double mx = *std::max_element(v.begin(), v.end());
    // Each within its bounds (one frame of slack either way)...
    EXPECT_GE(mn, lo - 0.0011) << what;
    EXPECT_LE(mx, hi + 0.0011) << what;
    // ...and spread over them, not stuck at one value.
    EXPECT_LT(mn, lo + 0.25 * (hi - lo)) << what;
    EXPECT_GT(mx, hi - 0.25 * (hi - lo)) << what;
  };
  check(closing, 0.060, 0.100, "closing");
  check(hold, 0.020, 0.050, "hold");
  check(opening, 0.150, 0.250, "reopening");
}

TEST(BlinkFramesTest, ClosureContinuousAndInUnitInterval) {
  const internal::ScriptPlanData plan = ScriptDataOf(Busy(9));
  // Steepest slope of (1 - cos(pi x)) / 2 is pi / 2 per closing time, at
  // least 60 ms: per 1 ms frame at most pi / 120.
  const double max_step = kPi / 120.0 + 1e-12;
  double previous = 0.0, largest = 0.0;
  for (uint32_t i = 0; i < plan.frame_count; ++i) {
    const double c = EvaluateScriptFrame(plan, i).eyelid_closure;
    ASSERT_GE(c, 0.0);
    ASSERT_LE(c, 1.0);
    ASSERT_LE(std::fabs(c - previous), max_step) << "frame " << i;
    largest = std::max(largest, std::fabs(c - previous));
    previous = c;
  }
  EXPECT_GT(largest, 0.5 * max_step);  // Blinks were there.
}

TEST(BlinkSeedTest, SameSeedSameFramesOtherSeedOtherBlinks) {
  const internal::ScriptPlanData a = ScriptDataOf(Busy(5));
  const internal::ScriptPlanData b = ScriptDataOf(Busy(5));
  GazeScript other = Busy(5);
  other.seed = 6;  // Same targets, other blinks.
  const internal::ScriptPlanData c = ScriptDataOf(other);
  ASSERT_EQ(a.frame_count, c.frame_count);
  int differ = 0;
  for (uint32_t i = 0; i < a.frame_count; ++i) {
    const Frame fa = EvaluateScriptFrame(a, i);
    const Frame fb = EvaluateScriptFrame(b, i);
    const Frame fc = EvaluateScriptFrame(c, i);
    ASSERT_EQ(fa.eyelid_closure, fb.eyelid_closure) << i;
    ASSERT_EQ(fa.gaze_yaw_deg, fc.gaze_yaw_deg) << i;  // Blinks only.
    differ += fa.eyelid_closure != fc.eyelid_closure;
  }
  EXPECT_GT(differ, 1000);
}

// A cursor carried between lookups, in any order, changes nothing.
TEST(BlinkCursorTest, StaleOrFreshCursorSameClosure) {
  const internal::ScriptPlanData plan = ScriptDataOf(Busy(11));
  BlinkCursor cursor;
  uint64_t x = 3;
  int nonzero = 0;
  for (int i = 0; i < 200000; ++i) {
    x = SplitMix64Output(x, 1);
    // Mostly small steps forward, sometimes a jump anywhere.
    const double t = (i % 50 == 0) ? UnitIntervalOf(x) * plan.end_time_s
                                   : i * 0.002 + 0.01 * UnitIntervalOf(x);
    const double with = EyelidClosureAt(plan.blinks, t, &cursor);
    ASSERT_EQ(with, EyelidClosureAt(plan.blinks, t)) << t;
    nonzero += with > 0.0;
  }
  EXPECT_GT(nonzero, 1000);
}

// A cursor that remembers another plan's slots (same times, another seed
// and other windows) still gives each plan its own closure, alternating.
TEST(BlinkCursorTest, CursorSharedBetweenPlansSameClosure) {
  const internal::ScriptPlanData a = ScriptDataOf(Busy(11));
  const internal::ScriptPlanData b = ScriptDataOf(Busy(12));
  BlinkCursor cursor;
  int differ = 0;
  for (double t = 0.0; t < std::min(a.end_time_s, b.end_time_s); t += 0.001) {
    const double in_a = EyelidClosureAt(a.blinks, t, &cursor);
    const double in_b = EyelidClosureAt(b.blinks, t, &cursor);
    ASSERT_EQ(in_a, EyelidClosureAt(a.blinks, t)) << t;
    ASSERT_EQ(in_b, EyelidClosureAt(b.blinks, t)) << t;
    differ += in_a != in_b;
  }
  EXPECT_GT(differ, 100);
}

// The blinks ForEachBlinkOverlapping visits, in the order it visits them.
std::vector<Blink> BlinksOverlapping(const BlinkPlan& plan, double from_s,
                                     double to_s) {
  std::vector<Blink> blinks;
  ForEachBlinkOverlapping(plan, from_s, to_s,
                          [&](const Blink& b) { blinks.push_back(b); });
  return blinks;
}

// The lids outside every blink ForEachBlinkOverlapping visits are open, over a
// whole busy script at 1000 fps in spans of several lengths, and the span's
// blinks are exactly those of the plan (gaze-evoked and spontaneous) that
// overlap it: what EvaluateScriptFrames relies on to skip the others.
TEST(BlinksOverlappingTest, ClosureIsZeroOutsideTheBlinksOfTheSpan) {
  for (uint64_t seed : {11u, 12u, 13u}) {
    const internal::ScriptPlanData plan = ScriptDataOf(Busy(seed));
    const std::vector<Blink> all =
        BlinksOverlapping(plan.blinks, 0.0, plan.end_time_s);
    ASSERT_GT(all.size(), 100u);
    EXPECT_EQ(all.size(), plan.blinks.gaze_evoked.size() +
                              SpontaneousBlinksBetween(plan.blinks, -1.0,
                                                       plan.end_time_s + 1e-9)
                                  .size());
    // Gaze-evoked first, then spontaneous, each in start order.
    const size_t gaze = plan.blinks.gaze_evoked.size();
    for (size_t k = 1; k < all.size(); ++k) {
      if (k != gaze) {
        ASSERT_LE(all[k - 1].start_s, all[k].start_s) << k;
      }
    }
    int inside = 0;
    for (uint32_t span : {1u, 37u, 256u, 5000u}) {
      for (uint32_t first = 0; first < plan.frame_count; first += span) {
        const uint32_t last = std::min(first + span, plan.frame_count) - 1;
        const double from = first / plan.script.fps;
        const double to = last / plan.script.fps;
        const std::vector<Blink> blinks =
            BlinksOverlapping(plan.blinks, from, to);
        for (const Blink& b : blinks) {
          ASSERT_LE(b.start_s, to);
          ASSERT_GT(b.end_s, from);
        }
        for (uint32_t i = first; i <= last; ++i) {
          const double t = i / plan.script.fps;
          const bool in_one = std::any_of(
              blinks.begin(), blinks.end(),
              [t](const Blink& b) { return b.start_s <= t && t < b.end_s; });
          inside += in_one;
          if (!in_one) {
            ASSERT_EQ(EyelidClosureAt(plan.blinks, t), 0.0) << t;
          }
        }
      }
    }
    EXPECT_GT(inside, 10000);
  }
  GazeScript off = Busy(11);
  off.blinks = false;
  EXPECT_TRUE(BlinksOverlapping(ScriptDataOf(off).blinks, 0.0, 100.0).empty());
  const internal::ScriptPlanData plan = ScriptDataOf(Busy(11));
  EXPECT_TRUE(BlinksOverlapping(plan.blinks, 2.0, 1.0).empty());
}

// Frames evaluated in runs (which ask for the closure only inside a blink)
// carry the same closure, to the bit, as the closure asked for each frame.
TEST(BlinksOverlappingTest, RunsOfFramesHaveEachFramesOwnClosure) {
  const internal::ScriptPlanData plan = ScriptDataOf(Busy(12));
  const uint32_t n = std::min<uint32_t>(plan.frame_count, 200000);
  int closed = 0;
  for (uint32_t chunk : {1u, 3u, 256u, 4096u}) {
    std::vector<Frame> frames(chunk);
    for (uint32_t first = 0; first < n; first += chunk) {
      const uint32_t count = std::min(chunk, n - first);
      EvaluateScriptFrames(plan, first, absl::MakeSpan(frames.data(), count));
      for (uint32_t j = 0; j < count; ++j) {
        const double expected =
            EyelidClosureAt(plan.blinks, (first + j) / plan.script.fps);
        ASSERT_EQ(frames[j].eyelid_closure, expected) << first + j;
        closed += expected > 0.0;
      }
    }
  }
  EXPECT_GT(closed, 4000);
}

}  // namespace
}  // namespace headeye
