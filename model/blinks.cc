// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// Blink planning and the lids' closure over time.

#include "model/internal/blinks.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <utility>

#include "model/internal/sorted_lookup.h"

namespace headeye {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kInfinity = std::numeric_limits<double>::infinity();

uint64_t Mix(uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

// The blink of spontaneous slot j, started at clip time start_s.
Blink SpontaneousBlinkAt(uint64_t seed, uint64_t slot, double start_s) {
  return MakeBlink(
      start_s,
      BlinkUniform(seed, BlinkStream::kSpontaneous, slot, BlinkDraw::kClosing),
      BlinkUniform(seed, BlinkStream::kSpontaneous, slot, BlinkDraw::kHold),
      BlinkUniform(seed, BlinkStream::kSpontaneous, slot, BlinkDraw::kOpening));
}

// Fixation time of slot j's blink.
double SlotFixationTime(uint64_t seed, uint64_t slot) {
  const double u = BlinkUniform(seed, BlinkStream::kSpontaneous, slot,
                                BlinkDraw::kOccursOrPosition);
  return kSpontaneousSlotS * static_cast<double>(slot) +
         kSpontaneousSlotMarginS +
         (kSpontaneousSlotS - 2.0 * kSpontaneousSlotMarginS) * u;
}

// The clip time at which fixation time reaches `fixation_s` (>= 0): in the
// last window whose fixation_start_s <= fixation_s.
double ClipTimeOfFixation(const BlinkPlan& plan, double fixation_s,
                          size_t* hint) {
  const std::ptrdiff_t i = internal::LastAtOrBefore(
      plan.windows, fixation_s, *hint,
      [](const FixationWindow& w) { return w.fixation_start_s; });
  const size_t w_index = i < 0 ? 0 : static_cast<size_t>(i);
  *hint = w_index;
  const FixationWindow& w = plan.windows[w_index];
  return w.start_s + (fixation_s - w.fixation_start_s);
}

double FixationTimeWithHint(const BlinkPlan& plan, double t, size_t* hint) {
  const std::ptrdiff_t i = internal::LastAtOrBefore(
      plan.windows, t, *hint,
      [](const FixationWindow& w) { return w.start_s; });
  if (i < 0) return 0.0;
  *hint = static_cast<size_t>(i);
  const FixationWindow& w = plan.windows[*hint];
  return w.fixation_start_s + (std::min(t, w.end_s) - w.start_s);
}

// Calls visit(b) for the spontaneous blinks starting in clip time
// [from_s, to_s), in order.
template <typename Visit>
void VisitSpontaneousBlinks(const BlinkPlan& plan, double from_s, double to_s,
                            Visit visit) {
  if (!plan.enabled || !(from_s < to_s)) return;
  const double first = std::floor(std::max(0.0, FixationTimeAt(plan, from_s)) /
                                  kSpontaneousSlotS);
  size_t hint = 0;
  for (double j = std::max(0.0, first - 1.0); j < kSpontaneousMaxSlot; ++j) {
    const uint64_t slot = static_cast<uint64_t>(j);
    const double start =
        ClipTimeOfFixation(plan, SlotFixationTime(plan.seed, slot), &hint);
    if (start >= to_s) break;
    if (start >= from_s) visit(SpontaneousBlinkAt(plan.seed, slot, start));
  }
}

}  // namespace

uint64_t SplitMix64Output(uint64_t seed, uint64_t n) {
  return Mix(seed + n * kSplitMix64Gamma);
}

double UnitIntervalOf(uint64_t x) {
  return static_cast<double>(x >> 11) * 0x1.0p-53;
}

double BlinkUniform(uint64_t seed, BlinkStream stream, uint64_t key,
                    BlinkDraw draw) {
  const uint64_t n = 16 * key + 2 * static_cast<uint64_t>(draw) +
                     static_cast<uint64_t>(stream) + 1;
  return UnitIntervalOf(SplitMix64Output(seed, n));
}

Blink MakeBlink(double start_s, double u_closing, double u_hold,
                double u_opening) {
  Blink b;
  b.start_s = start_s;
  b.closed_s = start_s + kBlinkClosingMinS +
               (kBlinkClosingMaxS - kBlinkClosingMinS) * u_closing;
  b.reopen_s =
      b.closed_s + kBlinkHoldMinS + (kBlinkHoldMaxS - kBlinkHoldMinS) * u_hold;
  b.end_s = b.reopen_s + kBlinkOpeningMinS +
            (kBlinkOpeningMaxS - kBlinkOpeningMinS) * u_opening;
  return b;
}

double BlinkClosureAt(const Blink& blink, double t) {
  if (!(t >= blink.start_s) || t >= blink.end_s) return 0.0;
  if (t < blink.closed_s) {
    const double x = (t - blink.start_s) / (blink.closed_s - blink.start_s);
    return 0.5 * (1.0 - std::cos(kPi * x));
  }
  if (t <= blink.reopen_s) return 1.0;
  const double x = (t - blink.reopen_s) / (blink.end_s - blink.reopen_s);
  return 0.5 * (1.0 + std::cos(kPi * x));
}

double GazeBlinkProbability(double amplitude_deg) {
  if (!(amplitude_deg > kGazeBlinkMinAmplitudeDeg)) return 0.0;
  if (amplitude_deg >= kGazeBlinkFullAmplitudeDeg) {
    return kGazeBlinkMaxProbability;
  }
  return kGazeBlinkMaxProbability *
         (amplitude_deg - kGazeBlinkMinAmplitudeDeg) /
         (kGazeBlinkFullAmplitudeDeg - kGazeBlinkMinAmplitudeDeg);
}

namespace {

// The gaze-evoked blink shift k would have if nothing cut it: nullopt when
// its draw says none, when it would start inside its own saccade (a NATURAL
// retarget while a saccade is in flight has its saccade from the onset on,
// and so no blink of its own) or before the previous gaze-evoked blink has
// ended (`previous_end`).
std::optional<Blink> GazeEvokedBlinkOf(uint64_t seed, uint64_t k,
                                       const BlinkShift& s,
                                       double previous_end) {
  const double p = GazeBlinkProbability(s.amplitude_deg);
  if (!(BlinkUniform(seed, BlinkStream::kGazeEvoked, k,
                     BlinkDraw::kOccursOrPosition) < p)) {
    return std::nullopt;
  }
  const double lead =
      kGazeBlinkLeadMaxS *
      (1.0 - BlinkUniform(seed, BlinkStream::kGazeEvoked, k, BlinkDraw::kLead));
  const double start = std::max(s.onset_s, s.first_motion_s - lead);
  if (!(start < s.saccade_start_s) || start < previous_end) return std::nullopt;
  return MakeBlink(
      start,
      BlinkUniform(seed, BlinkStream::kGazeEvoked, k, BlinkDraw::kClosing),
      BlinkUniform(seed, BlinkStream::kGazeEvoked, k, BlinkDraw::kHold),
      BlinkUniform(seed, BlinkStream::kGazeEvoked, k, BlinkDraw::kOpening));
}

// Sweeps one forbidden stretch [from, to) (in increasing `from` over the
// whole plan) into the windows: the time since the last one, if any, is a
// window.
void Forbid(double from, double to, BlinkPlan* plan) {
  BlinkPlan::Resume& r = plan->resume;
  if (to <= r.cursor_s) return;
  if (from > r.cursor_s) {
    plan->windows.push_back({r.cursor_s, from, r.fixation_s});
    r.fixation_s += from - r.cursor_s;
  }
  r.cursor_s = to;
}

// Sweeps shift `s`'s forbidden stretches, each from kBlinkMaxDurationS
// before it but never from before the shift's onset (the planner does not
// look ahead, behaviour-spec 2.9): its saccade and lead-in, cut at
// `next_onset`, and
// its gaze-evoked blink `blink` (if it drew one), which it keeps only if
// the blink starts before `next_onset`; a blink it does not keep still
// forbids its lead-in up to the next onset, as it did before that onset
// was known. Both start in [onset_s, next_onset), so shift by shift is in
// increasing order.
void ForbidShift(const BlinkShift& s, double next_onset, const Blink* blink,
                 BlinkPlan* plan) {
  std::pair<double, double> stretches[2];
  int n = 0;
  // The lead-in counts up to the next onset even when the saccade would
  // have started after it.
  const double saccade_from =
      std::max(s.onset_s, s.saccade_start_s - kBlinkMaxDurationS);
  const double saccade_end = std::min(s.saccade_end_s, next_onset);
  if (saccade_from < saccade_end) stretches[n++] = {saccade_from, saccade_end};
  if (blink != nullptr) {
    const double from =
        std::max(s.onset_s, blink->start_s - kBlinkMaxDurationS);
    const double to = blink->start_s < next_onset
                          ? blink->end_s
                          : std::min(blink->start_s, next_onset);
    if (from < to) stretches[n++] = {from, to};
  }
  if (n == 2 && stretches[1] < stretches[0]) {
    std::swap(stretches[0], stretches[1]);
  }
  for (int i = 0; i < n; ++i) {
    Forbid(stretches[i].first, stretches[i].second, plan);
  }
}

}  // namespace

BlinkPlan MakeEmptyBlinkPlan(bool enabled, uint64_t seed) {
  BlinkPlan plan;
  plan.enabled = enabled;
  plan.seed = seed;
  if (enabled) plan.windows.push_back({0.0, kInfinity, 0.0});
  return plan;
}

void AppendBlinkShift(const BlinkShift& shift, BlinkPlan* plan) {
  if (!plan->enabled) return;
  BlinkPlan::Resume& r = plan->resume;
  // The last shift's stretches were swept uncut: undo them (and the open
  // window), then sweep them as this onset cuts them, for good.
  plan->windows.resize(r.windows);
  if (r.has_last) {
    // A blink must start before the next onset.
    if (r.last_blink && !(r.last_blink->start_s < shift.onset_s)) {
      plan->gaze_evoked.pop_back();
    }
    ForbidShift(r.last, shift.onset_s, r.last_blink ? &*r.last_blink : nullptr,
                plan);
    r.windows = plan->windows.size();
  }
  const double saved_cursor = r.cursor_s;
  const double saved_fixation = r.fixation_s;

  const uint32_t k = r.has_last ? r.last_index + 1 : 0;
  const double previous_end = plan->gaze_evoked.empty()
                                  ? -kInfinity
                                  : plan->gaze_evoked.back().blink.end_s;
  const std::optional<Blink> blink =
      GazeEvokedBlinkOf(plan->seed, k, shift, previous_end);
  if (blink) plan->gaze_evoked.push_back({k, *blink});
  r.last_blink = blink;
  ForbidShift(shift, kInfinity, blink ? &*blink : nullptr, plan);
  plan->windows.push_back({r.cursor_s, kInfinity, r.fixation_s});
  r.cursor_s = saved_cursor;
  r.fixation_s = saved_fixation;
  r.has_last = true;
  r.last = shift;
  r.last_index = k;
}

BlinkPlan MakeBlinkPlan(bool enabled, uint64_t seed,
                        absl::Span<const BlinkShift> shifts) {
  BlinkPlan plan = MakeEmptyBlinkPlan(enabled, seed);
  for (const BlinkShift& s : shifts) AppendBlinkShift(s, &plan);
  return plan;
}

double FixationTimeAt(const BlinkPlan& plan, double t) {
  size_t hint = 0;
  return FixationTimeWithHint(plan, t, &hint);
}

std::vector<Blink> SpontaneousBlinksBetween(const BlinkPlan& plan,
                                            double from_s, double to_s) {
  std::vector<Blink> blinks;
  VisitSpontaneousBlinks(plan, from_s, to_s,
                         [&](const Blink& b) { blinks.push_back(b); });
  return blinks;
}

void ForEachBlinkOverlapping(const BlinkPlan& plan, double from_s, double to_s,
                             absl::FunctionRef<void(const Blink&)> visit) {
  if (!plan.enabled || !(from_s <= to_s)) return;
  // Gaze-evoked blinks are disjoint and in start order: from the last one
  // started at or before from_s (it may still be running) on.
  const std::ptrdiff_t g = internal::LastAtOrBefore(
      plan.gaze_evoked, from_s, 0,
      [](const GazeEvokedBlink& b) { return b.blink.start_s; });
  for (size_t k = g < 0 ? 0 : static_cast<size_t>(g);
       k < plan.gaze_evoked.size(); ++k) {
    const Blink& b = plan.gaze_evoked[k].blink;
    if (b.start_s > to_s) break;
    if (b.end_s > from_s) visit(b);
  }
  // A spontaneous blink lasts at most kBlinkMaxDurationS, so one that
  // overlaps the span started in [from_s - that, to_s].
  VisitSpontaneousBlinks(plan, from_s - kBlinkMaxDurationS,
                         std::nextafter(to_s, kInfinity), [&](const Blink& b) {
                           if (b.end_s > from_s) visit(b);
                         });
}

namespace {

// Slot j's entry in the cursor, filled with its fixation time (and its
// clip start still to be computed) if it held another slot or plan.
BlinkCursor::Slot& SlotMemo(const BlinkPlan& plan, uint64_t slot,
                            BlinkCursor* cursor) {
  BlinkCursor::Slot& memo = cursor->slots[slot & 1];
  if (memo.slot != slot || memo.plan != &plan) {
    memo.slot = slot;
    memo.plan = &plan;
    memo.fixation_s = SlotFixationTime(plan.seed, slot);
    memo.start_s = std::numeric_limits<double>::quiet_NaN();
  }
  return memo;
}

}  // namespace

double EyelidClosureAt(const BlinkPlan& plan, double t, BlinkCursor* cursor) {
  if (!plan.enabled) return 0.0;
  BlinkCursor local;
  BlinkCursor& c = cursor != nullptr ? *cursor : local;
  double closure = 0.0;
  // The last gaze-evoked blink started at or before t.
  const std::ptrdiff_t g = internal::LastAtOrBefore(
      plan.gaze_evoked, t, c.gaze,
      [](const GazeEvokedBlink& b) { return b.blink.start_s; });
  if (g >= 0) {
    c.gaze = static_cast<size_t>(g);
    closure = BlinkClosureAt(plan.gaze_evoked[c.gaze].blink, t);
  }
  // The last spontaneous blink whose fixation time has been reached: in the
  // current slot, or else in the one before (its blink lies at least the
  // margin before the current slot's start, so it has been reached).
  const double fixation = FixationTimeWithHint(plan, t, &c.window);
  const double current = std::floor(fixation / kSpontaneousSlotS);
  if (current >= 0.0 && current < kSpontaneousMaxSlot) {
    uint64_t slot = static_cast<uint64_t>(current);
    BlinkCursor::Slot* memo = &SlotMemo(plan, slot, &c);
    if (memo->fixation_s > fixation && slot > 0) {
      --slot;
      memo = &SlotMemo(plan, slot, &c);
    }
    if (memo->fixation_s <= fixation) {
      if (std::isnan(memo->start_s)) {
        memo->start_s =
            ClipTimeOfFixation(plan, memo->fixation_s, &c.fixation_window);
      }
      const double start = memo->start_s;
      // Most of the time the blink is long over: skip drawing its
      // durations (the result is the same, 0).
      if (t - start < kBlinkMaxDurationS) {
        const Blink b = SpontaneousBlinkAt(plan.seed, slot, start);
        closure = std::max(closure, BlinkClosureAt(b, t));
      }
    }
  }
  return closure;
}

}  // namespace headeye
