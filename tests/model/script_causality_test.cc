// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// Causality (behaviour-spec 2.9): a script's frames before a target's onset
// do not depend on that target or any later one. Random scripts, blinks on
// and off, in every mode, are cut at every onset: the prefix's frames before
// the cut must be the full script's, bit for bit. Display times are set
// (a display time of 0 reads the next onset, the one exception).

#include <algorithm>
#include <cstdint>
#include <vector>

#include "gtest/gtest.h"
#include "headeye/model/frame.h"
#include "headeye/model/script.h"
#include "model/internal/script_plan.h"
#include "tests/model/script_test_util.h"
#include "tests/support/same_bits.h"

namespace headeye {
namespace {

using ::headeye::testing::FramesIdentical;
using ::headeye::testing::RandomScript;
using ::headeye::testing::ScriptDataOf;
using ::headeye::testing::TestRandom;

struct CutCase {
  SynthesisMode mode;
  bool blinks;
  double min_gap_s;
  double max_gap_s;
};

// Every prefix of `script` (cut at each onset) against the whole script,
// over the frames before the cut. Returns how many cuts saw a blink.
int ExpectPrefixesAgree(const GazeScript& script) {
  const internal::ScriptPlanData full = ScriptDataOf(script);
  std::vector<Frame> full_frames(full.frame_count);
  internal::EvaluateScriptFrames(full, 0, absl::MakeSpan(full_frames));
  int cuts_with_blinks = 0;
  for (size_t cut = 1; cut < script.targets.size(); ++cut) {
    GazeScript prefix = script;
    prefix.targets.resize(cut);
    const internal::ScriptPlanData plan = ScriptDataOf(prefix);
    const double cut_s = script.targets[cut].onset_s;
    bool blink = false;
    for (uint32_t i = 0; i < full.frame_count && i < plan.frame_count; ++i) {
      const Frame& f = full_frames[i];
      if (!(f.time_s < cut_s)) break;
      // One by one and in a run: both paths must agree with the full one.
      const Frame alone = internal::EvaluateScriptFrame(plan, i);
      if (::testing::AssertionResult same = FramesIdentical(f, alone); !same) {
        ADD_FAILURE() << same.message() << "; cut " << cut << " at " << cut_s
                      << " s, seed " << script.seed;
        return -1;
      }
      blink = blink || f.eyelid_closure > 0.0;
    }
    std::vector<Frame> run(
        std::min<size_t>(plan.frame_count, full.frame_count));
    internal::EvaluateScriptFrames(plan, 0, absl::MakeSpan(run));
    for (const Frame& f : run) {
      if (!(f.time_s < cut_s)) break;
      if (::testing::AssertionResult same =
              FramesIdentical(full_frames[f.index], f);
          !same) {
        ADD_FAILURE() << same.message() << "; run, cut " << cut << " at "
                      << cut_s << " s";
        return -1;
      }
    }
    cuts_with_blinks += blink;
  }
  return cuts_with_blinks;
}

TEST(CausalityTest, PrefixFramesBeforeEachCutAreTheFullScripts) {
  int cuts_with_blinks = 0;
  for (const CutCase& c : {
           CutCase{SynthesisMode::kNatural, true, 0.05, 1.5},
           CutCase{SynthesisMode::kNatural, true, 0.3, 3.0},
           CutCase{SynthesisMode::kGazeLocked, true, 0.05, 1.5},
           CutCase{SynthesisMode::kGazeLocked, true, 0.3, 3.0},
           CutCase{SynthesisMode::kPaper, true, 0.05, 1.5},
           CutCase{SynthesisMode::kPaper, true, 0.3, 3.0},
           CutCase{SynthesisMode::kNatural, false, 0.02, 1.0},
           CutCase{SynthesisMode::kGazeLocked, false, 0.02, 1.0},
           CutCase{SynthesisMode::kPaper, false, 0.02, 1.0},
       }) {
    for (uint64_t seed = 1; seed <= 12; ++seed) {
      GazeScript s = RandomScript(seed * 7919, 24, c.min_gap_s, c.max_gap_s,
                                  /*pitch=*/seed % 2 == 0, c.mode, 60.0);
      TestRandom r(seed);
      for (GazeTarget& t : s.targets) t.display_time_s = r.Uniform(0.3, 2.5);
      s.blinks = c.blinks;
      s.seed = seed * 31 + 5;
      s.end_time_s = s.targets.back().onset_s + 3.0;
      const int n = ExpectPrefixesAgree(s);
      if (n < 0) return;
      cuts_with_blinks += n;
    }
  }
  // The cuts exercise blinks (spontaneous ones near later saccades most).
  EXPECT_GT(cuts_with_blinks, 200);
}

// A spontaneous blink that starts just before a shift's onset runs on into
// the shift's saccade: adding the target changes nothing before its onset
// and the lids stay as they were through the blink.
TEST(CausalityTest, BlinkStartedBeforeAnOnsetRunsOnIntoTheSaccade) {
  int found = 0;
  for (uint64_t seed = 1; seed <= 400 && found < 5; ++seed) {
    GazeScript s;
    s.fps = 1000.0;
    s.blinks = true;
    s.seed = seed;
    s.mode = SynthesisMode::kGazeLocked;
    s.targets = {{0.0, 20.0, 0.0, 2.0}};
    s.end_time_s = 20.0;
    const internal::ScriptPlanData one = ScriptDataOf(s);
    const std::vector<Blink> blinks =
        SpontaneousBlinksBetween(one.blinks, 1.0, 15.0);
    ASSERT_FALSE(blinks.empty());
    const Blink b = blinks.front();
    s.targets.push_back({b.start_s + 0.001, -20.0, 0.0, 0.5});
    const internal::ScriptPlanData two = ScriptDataOf(s);
    const double saccade_s =
        two.shifts[1].onset_s + two.shifts[1].eye_saccade.start_s;
    if (!(saccade_s < b.end_s - 0.01)) continue;
    const Frame in_saccade = internal::EvaluateScriptAt(two, saccade_s + 0.005);
    ASSERT_EQ(in_saccade.eye_phase, EyePhase::kSaccade);
    EXPECT_GT(in_saccade.eyelid_closure, 0.0) << seed;
    EXPECT_EQ(in_saccade.eyelid_closure,
              internal::EvaluateScriptAt(one, saccade_s + 0.005).eyelid_closure)
        << seed;
    ++found;
  }
  EXPECT_EQ(found, 5);
}

}  // namespace
}  // namespace headeye
