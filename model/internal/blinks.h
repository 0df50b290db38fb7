// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// Eyelids (behaviour-spec section 3): gaze-evoked blinks at a script's
// shifts, spontaneous blinks during fixations, the closure of one blink over
// time, and the counter-based generator all their randomness comes from.
//
// Every random number is a pure function of (seed, what it is for), never of
// the order frames are asked for, so any frame of a script can be evaluated
// on its own and a resumed stream is exactly the missing suffix
// (behaviour-spec 2.8). Gaze-evoked blinks (at most one per shift) are
// decided when the script is planned; spontaneous blinks are not stored at
// all: they are placed in fixed slots of "fixation time" (the time a
// spontaneous blink may start in, see FixationWindow) and computed from the
// slot's number when a frame needs them, so a script of any length plans in
// memory proportional to its number of targets.

#ifndef HEADEYE_MODEL_INTERNAL_BLINKS_H_
#define HEADEYE_MODEL_INTERNAL_BLINKS_H_

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "absl/functional/function_ref.h"
#include "absl/types/span.h"

namespace headeye {

// --- The generator -----------------------------------------------------------
//
// SplitMix64 (Steele, Lea and Flood 2014; the seeding generator of Vigna's
// xoshiro family): state_n = seed + n * 0x9E3779B97F4A7C15 (mod 2^64) and
// output_n = Mix(state_n), with
//   Mix(z): z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9;
//           z = (z ^ (z >> 27)) * 0x94D049BB133111EB;
//           return z ^ (z >> 31)            (all mod 2^64).
// Output n is computed directly from n, so draws are counter-based.
inline constexpr uint64_t kSplitMix64Gamma = 0x9E3779B97F4A7C15ULL;

// Output number n (n >= 1 is the n-th value a SplitMix64 engine seeded with
// `seed` returns; seed 0 starts 0xE220A8397B1DCDAF, 0x6E789E6AA1B965F4).
uint64_t SplitMix64Output(uint64_t seed, uint64_t n);

// A raw output mapped to [0, 1): (x >> 11) * 2^-53, exact in a double.
double UnitIntervalOf(uint64_t x);

// What a draw is for. Gaze-evoked draws are keyed by the shift's index k,
// spontaneous ones by their fixation-time slot j.
enum class BlinkStream : uint64_t { kGazeEvoked = 0, kSpontaneous = 1 };
enum class BlinkDraw : uint64_t {
  kOccursOrPosition = 0,  // Gaze-evoked: whether; spontaneous: where in slot.
  kLead = 1,              // Gaze-evoked: how far ahead of the first onset.
  kClosing = 2,           // Closing duration.
  kHold = 3,              // Full-closure duration.
  kOpening = 4,           // Reopening duration.
};

// UnitIntervalOf(SplitMix64Output(seed, n)) with
// n = 16 * key + 2 * draw + stream + 1: every (stream, key, draw) its own
// output, for keys below 2^60.
double BlinkUniform(uint64_t seed, BlinkStream stream, uint64_t key,
                    BlinkDraw draw);

// --- Kinematics (behaviour-spec 3.3) -----------------------------------------
//
// Evinger, Manning and Sibony (1991) measured the lid's down phase as fast
// and short and its up phase as slower and longer; behaviour-spec 3.3 puts
// them at about 60-100 ms and 150-250 ms with a brief full closure between.
// Each blink draws its three durations uniformly inside these bounds.
inline constexpr double kBlinkClosingMinS = 0.060;
inline constexpr double kBlinkClosingMaxS = 0.100;
inline constexpr double kBlinkHoldMinS = 0.020;
inline constexpr double kBlinkHoldMaxS = 0.050;
inline constexpr double kBlinkOpeningMinS = 0.150;
inline constexpr double kBlinkOpeningMaxS = 0.250;
// The longest blink, start to fully open: 0.4 s.
inline constexpr double kBlinkMaxDurationS =
    kBlinkClosingMaxS + kBlinkHoldMaxS + kBlinkOpeningMaxS;

// One blink on the clip's clock: the lids leave their resting place at
// start_s, are fully closed over [closed_s, reopen_s] and back at rest at
// end_s (start_s < closed_s < reopen_s < end_s).
struct Blink {
  double start_s = 0.0;
  double closed_s = 0.0;
  double reopen_s = 0.0;
  double end_s = 0.0;
};

// The blink starting at `start_s` with its durations from three uniforms
// in [0, 1): closing = min + (max - min) * u_closing, and so on.
Blink MakeBlink(double start_s, double u_closing, double u_hold,
                double u_opening);

// The closure of one blink at time t (seconds, any value): 0 before start_s
// and from end_s on, (1 - cos(pi x)) / 2 while closing (x the fraction of the
// closing time gone), 1 held, (1 + cos(pi x)) / 2 while reopening. In [0, 1],
// continuous, with zero velocity where the phases meet.
double BlinkClosureAt(const Blink& blink, double time_s);

// --- Gaze-evoked blinks (behaviour-spec 3.1) ---------------------------------
//
// Evinger et al. (1994) found lid-closing (orbicularis oculi) activity with
// 97 % of saccadic gaze shifts larger than 33 degrees, the blink beginning
// with the first of the head's and the eye's movement, and with the eyes
// closed 39 ms ahead of the head on average. So: probability 0 up to 5
// degrees (fixational-size shifts), rising linearly to 0.97 at 33 degrees and
// 0.97 beyond; the blink starts kGazeBlinkLeadMaxS * (1 - u) before the
// earlier onset (never after it, so never inside the saccade it accompanies;
// never before the target's own onset). A shift whose saccade is under way
// from its onset (a NATURAL retarget while a saccade is in flight) has no
// blink of its own.
inline constexpr double kGazeBlinkMinAmplitudeDeg = 5.0;
inline constexpr double kGazeBlinkFullAmplitudeDeg = 33.0;
inline constexpr double kGazeBlinkMaxProbability = 0.97;
inline constexpr double kGazeBlinkLeadMaxS = 0.040;

// The probability above, for a gaze amplitude |Delta| in degrees (>= 0).
double GazeBlinkProbability(double amplitude_deg);

// --- Spontaneous blinks (behaviour-spec 3.2) ---------------------------------
//
// Resting rate about 15 per minute (10-20: Doughty 2001). Fixation time runs
// only while a spontaneous blink may start: not in a saccade, not within
// kBlinkMaxDurationS before one once its shift's onset has passed (so a
// blink that starts after the onset is fully open before the saccade), and
// likewise not over a gaze-evoked blink or just before it. The planner never
// looks ahead (behaviour-spec 2.9): nothing is forbidden before a shift's
// onset, so a blink that started before it runs on, and the frames before
// an onset do not depend on that target or any later one. It
// is cut into slots of kSpontaneousSlotS = 4 s, 15 per minute; slot j holds
// one blink at fixation time 4 j + 0.5 + 3 u, u = the slot's position draw,
// so consecutive spontaneous blinks are 1-7 s of fixation time apart (mean
// 4 s) and never overlap.
inline constexpr double kSpontaneousSlotS = 4.0;
inline constexpr double kSpontaneousSlotMarginS = 0.5;
// Slots from 2^52 on (beyond about 5.7e8 years of fixation) hold no blink,
// so the slot number stays exact in a double.
inline constexpr double kSpontaneousMaxSlot = 4503599627370496.0;  // 2^52

// A stretch of clip time [start_s, end_s) in which spontaneous blinks may
// start, and the fixation time at its start (the total length of the
// windows before it). The last window has end_s = +infinity.
struct FixationWindow {
  double start_s = 0.0;
  double end_s = 0.0;
  double fixation_start_s = 0.0;
};

// What the blink planner needs of one shift of a script, on the clip's
// clock (seconds).
struct BlinkShift {
  double onset_s = 0.0;
  // The next target's onset (+infinity for the last): a shift's saccade
  // ends there at the latest, and its blink must start before it. Read by
  // MakeBlinkPlan only; AppendBlinkShift takes it from the next shift.
  double next_onset_s = 0.0;
  // The earlier of the eye's saccade onset and the head's movement onset.
  double first_motion_s = 0.0;
  // The eye's SACCADE phase [saccade_start_s, saccade_end_s), before the
  // cut at next_onset_s.
  double saccade_start_s = 0.0;
  double saccade_end_s = 0.0;
  // |Delta|, degrees.
  double amplitude_deg = 0.0;
};

struct GazeEvokedBlink {
  uint32_t shift_index = 0;
  Blink blink;
};

// Everything blinks need at frame time. With enabled = false it is empty
// and the closure is 0 everywhere.
struct BlinkPlan {
  bool enabled = false;
  uint64_t seed = 0;
  // In increasing start_s, pairwise disjoint: a shift whose blink would
  // start before the previous gaze-evoked blink has ended, or after the next
  // onset, has none.
  std::vector<GazeEvokedBlink> gaze_evoked;
  // In increasing start_s, disjoint, positive lengths; at least one.
  std::vector<FixationWindow> windows;

  // Where AppendBlinkShift resumes: the last shift (whose saccade the next
  // onset may cut and whose blink it may drop), and the windows and the
  // sweep's state (the end of the forbidden time so far and the fixation
  // time there) from before the last shift's forbidden stretches.
  struct Resume {
    bool has_last = false;
    BlinkShift last;
    uint32_t last_index = 0;
    // The last shift's gaze-evoked blink, the last of gaze_evoked, if it
    // has one.
    std::optional<Blink> last_blink;
    size_t windows = 0;
    double cursor_s = 0.0;
    double fixation_s = 0.0;
  };
  Resume resume;
};

// An empty plan (no shifts yet): one window from 0 on when enabled.
BlinkPlan MakeEmptyBlinkPlan(bool enabled, uint64_t seed);

// Extends `plan` by the script's next shift, whose onset_s is greater than
// every earlier shift's (its next_onset_s is ignored: +infinity until a
// further shift is appended). Only the plan from the new shift's onset on
// changes, and the result equals MakeBlinkPlan over all the shifts. O(1)
// amortized time and memory.
void AppendBlinkShift(const BlinkShift& shift, BlinkPlan* plan);

// Plans the blinks of a script whose shifts are `shifts` (in onset order):
// MakeEmptyBlinkPlan, then AppendBlinkShift for each. O(K) time and memory
// for K shifts.
BlinkPlan MakeBlinkPlan(bool enabled, uint64_t seed,
                        absl::Span<const BlinkShift> shifts);

// Fixation time at clip time t: the total length of the windows before t.
double FixationTimeAt(const BlinkPlan& plan, double time_s);

// The spontaneous blinks starting in clip time [from_s, to_s), in order
// (for tests and tools; frames use EyelidClosureAt).
std::vector<Blink> SpontaneousBlinksBetween(const BlinkPlan& plan,
                                            double from_s, double to_s);

// Calls visit(b) for every blink b, gaze-evoked or spontaneous, that
// overlaps clip time [from_s, to_s]: b.start_s <= to_s and b.end_s > from_s.
// The gaze-evoked ones come first, then the spontaneous ones, each kind in
// increasing start_s. Outside these blinks EyelidClosureAt is 0, so a run of
// frames evaluates the closure only inside them (EvaluateScriptFrames).
// O(log K + the blinks visited) and allocates nothing; visits none when
// blinks are off or from_s > to_s.
void ForEachBlinkOverlapping(const BlinkPlan& plan, double from_s, double to_s,
                             absl::FunctionRef<void(const Blink&)> visit);

// Where the previous EyelidClosureAt landed in the plan's vectors, so that
// a run of nearby, increasing times (a stream of frames) finds its place in
// O(1), and remembers the spontaneous slots it last looked at, so that
// consecutive frames in one slot (a slot is several seconds long) do not
// draw its blink time again. Any cursor, fresh or stale, gives the same
// closure: what it remembers are values of pure functions of the plan and
// the slot, tagged with the plan they came from (by address: do not carry
// a cursor over to a new plan that may live where a destroyed one did).
struct BlinkCursor {
  size_t gaze = 0;
  size_t window = 0;
  size_t fixation_window = 0;
  // Spontaneous slot j's fixation time and clip start, in entry j % 2
  // (the current slot and the one before it are the two EyelidClosureAt
  // looks at). `slot` is UINT64_MAX for an empty entry.
  struct Slot {
    uint64_t slot = UINT64_MAX;
    const void* plan = nullptr;
    double fixation_s = 0.0;
    double start_s = 0.0;  // NaN until computed.
  };
  Slot slots[2];
};

// The lids' closure at clip time t, in [0, 1]: the closure of the blink in
// progress, 0 if none (or if blinks are off). O(log K); `cursor` (optional)
// is read as a hint and updated.
double EyelidClosureAt(const BlinkPlan& plan, double time_s,
                       BlinkCursor* cursor = nullptr);

}  // namespace headeye

#endif  // HEADEYE_MODEL_INTERNAL_BLINKS_H_
