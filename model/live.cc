// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0

#include "headeye/model/live.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/cord.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_replace.h"
#include "headeye/model/limits.h"
#include "headeye/model/numbers.h"
#include "headeye/model/request.h"
#include "model/internal/blinks.h"
#include "model/internal/check.h"
#include "model/internal/pitch.h"
#include "model/internal/script_plan.h"
#include "model/internal/space.h"

namespace headeye {
namespace internal {

struct LiveClipImpl {
  std::shared_ptr<const ModelTables> tables;
  ScriptPlanData plan;
  RigGeometry rig;
  size_t path_keys = 0;  // Over the targets so far (a script's bound).
};

}  // namespace internal
namespace {

// The next onset is unknown when a live target is planned.
void SetDisplayTime(GazeTarget* target) {
  if (target->display_time_s == 0.0) {
    target->display_time_s = kLastTargetDisplayTimeS;
  }
}

}  // namespace

LiveClip::LiveClip(std::unique_ptr<internal::LiveClipImpl> impl)
    : impl_(std::move(impl)) {}
LiveClip::LiveClip(LiveClip&&) noexcept = default;
LiveClip& LiveClip::operator=(LiveClip&&) noexcept = default;
LiveClip::~LiveClip() = default;

absl::StatusOr<LiveClip> LiveClip::Make(const GazeScript& script,
                                        const ModelTables& tables) {
  return Make(script, std::make_shared<const ModelTables>(tables));
}

absl::StatusOr<LiveClip> LiveClip::Make(
    const GazeScript& script, std::shared_ptr<const ModelTables> tables) {
  HEADEYE_CHECK(tables != nullptr);
  GazeScript base = script;
  std::vector<GazeTarget> targets = std::move(base.targets);
  base.targets.clear();
  if (base.end_time_s == 0.0) base.end_time_s = kLiveEndTimeS;
  // Every field but the targets, which Append checks one by one: the
  // script's checks see one target at rest so that only the lower bound on
  // their count, which a live clip does not have, is left out.
  GazeScript fields = base;
  fields.targets = {GazeTarget{.display_time_s = kLastTargetDisplayTimeS}};
  if (absl::Status s = internal::ValidateScriptFields(fields, *tables);
      !s.ok()) {
    return s;
  }
  auto impl = std::make_unique<internal::LiveClipImpl>();
  internal::ScriptPlanData& plan = impl->plan;
  plan.script = std::move(base);
  plan.oculomotor_range = OculomotorRangeOf(*tables);
  plan.blinks = MakeEmptyBlinkPlan(plan.script.blinks, plan.script.seed,
                                   plan.script.blink_rate_per_min > 0
                                       ? plan.script.blink_rate_per_min
                                       : kDefaultBlinkRatePerMin);
  // Points may come at any time: the per-eye corrections are planned for
  // every shift (for targets at infinity they leave the eyes as they are).
  impl->rig = internal::RigGeometryOf(plan.script.rig);
  plan.space.rig = impl->rig;
  plan.space.enabled = true;
  // Behaviour-spec 2.6; an hour at 1000 fps is kMaxScriptFrames.
  plan.end_time_s = plan.script.end_time_s;
  const double frames =
      std::ceil(plan.end_time_s * plan.script.fps - 1e-9) + 1.0;
  HEADEYE_CHECK(frames <= kMaxScriptFrames);
  plan.frame_count = static_cast<uint32_t>(frames);
  impl->tables = std::move(tables);
  LiveClip clip(std::move(impl));
  for (const GazeTarget& t : targets) {
    if (absl::Status s = clip.Append(t); !s.ok()) return s;
  }
  return clip;
}

absl::Status LiveClip::Append(const GazeTarget& target) {
  internal::ScriptPlanData& plan = impl_->plan;
  std::vector<GazeTarget>& targets = plan.script.targets;
  const size_t k = targets.size();
  if (absl::Status s = CheckField(*FindLimit(kGazeScriptLimits, kTargetsField),
                                  kTargetsField, static_cast<double>(k + 1));
      !s.ok()) {
    return s;
  }
  targets.push_back(target);
  SetDisplayTime(&targets.back());
  absl::Status s = internal::ValidateScriptTarget(plan.script, k);
  size_t path_keys = impl_->path_keys;
  if (s.ok()) {
    s = internal::ValidateTargetInSpace(plan.script, k, impl_->rig, &path_keys);
  }
  // Planning fails only for absurd tables, before anything is changed.
  if (s.ok()) s = internal::AppendScriptShift(*impl_->tables, &plan);
  if (!s.ok()) {
    targets.pop_back();
    return s;
  }
  impl_->path_keys = path_keys;
  return absl::OkStatus();
}

const GazeScript& LiveClip::script() const { return impl_->plan.script; }
size_t LiveClip::target_count() const {
  return impl_->plan.script.targets.size();
}
uint32_t LiveClip::frame_count() const { return impl_->plan.frame_count; }
double LiveClip::end_time_s() const { return impl_->plan.end_time_s; }
double LiveClip::fps() const { return impl_->plan.script.fps; }

void LiveClip::Evaluate(uint32_t first, absl::Span<Frame> out) const {
  HEADEYE_CHECK(first <= impl_->plan.frame_count &&
                out.size() <= impl_->plan.frame_count - first);
  internal::EvaluateScriptFrames(impl_->plan, first, out);
}

Frame LiveClip::EvaluateFrame(uint32_t index) const {
  HEADEYE_CHECK(index < impl_->plan.frame_count);
  return internal::EvaluateScriptFrame(impl_->plan, index);
}

// --- LiveSession -------------------------------------------------------------

namespace {

absl::Status WithField(absl::Status status, const std::string& path) {
  status.SetPayload(kFieldPayloadUrl, absl::Cord(path));
  return status;
}

// `status` (about a script's field `path`) as about the input's field
// `to`, its message naming `to` where it named `path` (prefix: the part
// of `path` that is replaced, the whole path if empty), and the character.
absl::Status Renamed(const absl::Status& status, const std::string& from,
                     const std::string& to, uint32_t id) {
  const auto payload = status.GetPayload(kFieldPayloadUrl);
  const std::string path = payload ? std::string(*payload) : "";
  std::string new_path = to;
  if (!from.empty() && path.rfind(from, 0) == 0) {
    new_path = to + path.substr(from.size());
  } else if (from.empty() && !path.empty()) {
    new_path = to + "." + path;
  }
  std::string message(status.message());
  if (!path.empty()) {
    message = absl::StrReplaceAll(message, {{path, new_path}});
  }
  return WithField(absl::Status(status.code(),
                                absl::StrCat(message, " (character ", id, ")")),
                   new_path);
}

absl::Status Invalid(const std::string& path, const std::string& message) {
  return WithField(absl::InvalidArgumentError(message), path);
}
absl::Status Exhausted(const std::string& path, const std::string& message) {
  return WithField(absl::ResourceExhaustedError(message), path);
}

}  // namespace

struct LiveSession::Impl {
  struct Character {
    uint32_t id = 0;
    double start_s = 0.0;
    LiveClip clip;
    uint32_t next = 0;  // Frames taken.
    // The clip's, kept here for the walk over every character each tick,
    // and the session times of frames next and next + 1 (start_s + i /
    // fps, as DueEnd compares them), so a tick's usual case (one frame
    // due, or none) costs two comparisons.
    double fps = 0.0;
    uint32_t frame_count = 0;
    double next_due_s = 0.0;
    double after_due_s = 0.0;
    void SetNext(uint32_t i) {
      next = i;
      next_due_s = start_s + static_cast<double>(i) / fps;
      after_due_s = start_s + static_cast<double>(i + 1) / fps;
    }
    // Each tick takes the next frame or two: the lookups carry over, and
    // frames are evaluated kAhead at a time (the plan's cache lines are
    // then fetched once for several ticks). Frames [ahead_first,
    // ahead_first + ahead.size()) are the clip's as it is: a new target
    // clears them (it may change the frames from its onset on).
    internal::ScriptCursor cursor;
    std::vector<Frame> ahead;
    uint32_t ahead_first = 0;
  };
  static constexpr uint32_t kAhead = 8;
  // Sorted by id (the order frames are taken in): a tick walks them all,
  // which a contiguous array does fastest; adding and removing are rare.
  std::vector<Character> characters;

  std::vector<Character>::iterator Find(uint32_t id) {
    const auto it = std::lower_bound(
        characters.begin(), characters.end(), id,
        [](const Character& c, uint32_t key) { return c.id < key; });
    return it != characters.end() && it->id == id ? it : characters.end();
  }
  double clock_s = 0.0;
  bool started = false;
  size_t targets = 0;
  std::vector<Frame> scratch;

  // One past the last frame of `c` due at `clock`: frame i is due once
  // start_s + i / fps <= clock (i / fps is frame i's time_s, to the bit).
  static uint32_t DueEnd(const Character& c, double clock) {
    const double fps = c.fps;
    const uint32_t n = c.frame_count;
    if (c.next >= n || !(c.next_due_s <= clock)) return c.next;
    if (c.next + 1 == n || !(c.after_due_s <= clock)) return c.next + 1;
    if (!(c.start_s <= clock)) return c.next;
    const auto due = [&](uint32_t i) {
      return c.start_s + static_cast<double>(i) / fps <= clock;
    };
    double x = std::floor((clock - c.start_s) * fps);
    x = std::min(std::max(x, 0.0), static_cast<double>(n - 1));
    uint32_t i = static_cast<uint32_t>(x);
    while (i + 1 < n && due(i + 1)) ++i;
    while (i > 0 && !due(i)) --i;
    return std::max(c.next, i + 1);
  }

  size_t Due(double clock) const {
    size_t total = 0;
    for (const Character& c : characters) total += DueEnd(c, clock) - c.next;
    return total;
  }
};

LiveSession::LiveSession() : impl_(std::make_unique<Impl>()) {}
LiveSession::LiveSession(LiveSession&&) noexcept = default;
LiveSession& LiveSession::operator=(LiveSession&&) noexcept = default;
LiveSession::~LiveSession() = default;

absl::Status LiveSession::Apply(const LiveInput& input) {
  Impl& s = *impl_;
  const double clock = s.clock_s;
  if (!s.started && input.add.empty()) {
    return Invalid("add",
                   "the session's first input must add at least one "
                   "character (add is empty)");
  }
  s.started = true;
  for (size_t i = 0; i < input.add.size(); ++i) {
    const LiveCharacter& a = input.add[i];
    const std::string at = absl::StrCat("add[", i, "]");
    if (s.Find(a.id) != s.characters.end()) {
      return Invalid(absl::StrCat(at, ".id"),
                     absl::StrCat(at, ".id ", a.id,
                                  " is already in the session (ids are "
                                  "unique while present)"));
    }
    if (s.characters.size() >= kMaxLiveCharacters) {
      return Exhausted(
          "add",
          absl::StrCat("a session holds at most ", kMaxLiveCharacters,
                       " characters at once; ", at, " would be one more"));
    }
    if (!(a.start_s >= clock && a.start_s <= kMaxLiveClockS)) {
      return Invalid(
          absl::StrCat(at, ".start_s"),
          absl::StrCat(at, ".start_s must be in [the session clock, ",
                       FormatShortest(kMaxLiveClockS), "] = [",
                       FormatShortest(clock), ", ",
                       FormatShortest(kMaxLiveClockS), "] seconds; got ",
                       FormatShortest(a.start_s)));
    }
    if (s.targets + a.script.targets.size() > kMaxLiveSessionTargets) {
      return Exhausted(
          "add",
          absl::StrCat("a session holds at most ", kMaxLiveSessionTargets,
                       " targets in all; ", at, " would pass it"));
    }
    absl::StatusOr<LiveClip> clip = a.tables != nullptr
                                        ? LiveClip::Make(a.script, a.tables)
                                        : LiveClip::Make(a.script);
    if (!clip.ok()) {
      return Renamed(clip.status(), "", absl::StrCat(at, ".script"), a.id);
    }
    s.targets += a.script.targets.size();
    const double fps = clip->fps();
    const uint32_t frame_count = clip->frame_count();
    const auto at_id = std::lower_bound(
        s.characters.begin(), s.characters.end(), a.id,
        [](const Impl::Character& c, uint32_t key) { return c.id < key; });
    const auto added =
        s.characters.insert(at_id, Impl::Character{.id = a.id,
                                                   .start_s = a.start_s,
                                                   .clip = *std::move(clip),
                                                   .next = 0,
                                                   .fps = fps,
                                                   .frame_count = frame_count,
                                                   .next_due_s = 0.0,
                                                   .after_due_s = 0.0,
                                                   .cursor = {},
                                                   .ahead = {},
                                                   .ahead_first = 0});
    added->SetNext(0);
  }
  for (size_t i = 0; i < input.events.size(); ++i) {
    const LiveEvent& e = input.events[i];
    const std::string at = absl::StrCat("events[", i, "]");
    const auto it = s.Find(e.id);
    if (it == s.characters.end()) {
      return Invalid(
          absl::StrCat(at, ".id"),
          absl::StrCat(at, ".id ", e.id, " is not a character of the session"));
    }
    Impl::Character& c = *it;
    const double onset = e.target.onset_s;
    const std::string onset_path = absl::StrCat(at, ".target.onset_s");
    // Behaviour-spec 6.1: only the future may change. A frame at or after
    // the onset must not have been taken (frame i has time_s i / fps).
    if (std::isfinite(onset) &&
        (!(c.start_s + onset >= clock) ||
         (c.next > 0 &&
          !(onset > static_cast<double>(c.next - 1) / c.clip.fps())))) {
      return Invalid(
          onset_path,
          absl::StrCat(onset_path, " is in the past: ", FormatShortest(onset),
                       " s on the character's clock is session time ",
                       FormatShortest(c.start_s + onset),
                       ", before the session clock ", FormatShortest(clock),
                       " or at a frame already sent (character ", e.id, ")"));
    }
    if (s.targets + 1 > kMaxLiveSessionTargets) {
      return Exhausted(
          "events",
          absl::StrCat("a session holds at most ", kMaxLiveSessionTargets,
                       " targets in all; ", at, " would pass it"));
    }
    const size_t k = c.clip.target_count();
    if (absl::Status st = c.clip.Append(e.target); !st.ok()) {
      return Renamed(st, absl::StrCat(kTargetsField, "[", k, "]"),
                     absl::StrCat(at, ".target"), e.id);
    }
    c.cursor.ResetCache();
    c.ahead.clear();
    ++s.targets;
  }
  for (size_t i = 0; i < input.remove.size(); ++i) {
    const auto it = s.Find(input.remove[i]);
    if (it == s.characters.end()) {
      const std::string at = absl::StrCat("remove[", i, "]");
      return Invalid(at, absl::StrCat(at, " ", input.remove[i],
                                      " is not a character of the session"));
    }
    s.targets -= it->clip.target_count();
    s.characters.erase(it);
  }
  const double to = input.advance_to_s;
  if (!(to >= clock)) {
    return Invalid(
        "advance_to_s",
        absl::StrCat("advance_to_s must not go back: the clock is ",
                     FormatShortest(clock), " s; got ", FormatShortest(to)));
  }
  if (!(to <= kMaxLiveClockS)) {
    return Exhausted(
        "advance_to_s",
        absl::StrCat("a session lasts at most ", FormatShortest(kMaxLiveClockS),
                     " s of clock; advance_to_s ", FormatShortest(to),
                     " is past it"));
  }
  // With no character added and the clock where it was, nothing has become
  // due since the last advance was checked.
  const size_t due = input.add.empty() && to == clock ? 0 : s.Due(to);
  if (due > kMaxLiveFramesPerAdvance) {
    return Exhausted(
        "advance_to_s",
        absl::StrCat("advance_to_s ", FormatShortest(to), " would make ", due,
                     " frames due at once; at most ", kMaxLiveFramesPerAdvance,
                     " are: advance in smaller steps"));
  }
  s.clock_s = to;
  return absl::OkStatus();
}

size_t LiveSession::TakeDue(
    absl::FunctionRef<void(uint32_t id, absl::Span<const Frame> frames)>
        visit) {
  Impl& s = *impl_;
  size_t total = 0;
  size_t kept = 0;
  for (size_t i = 0; i < s.characters.size(); ++i) {
    Impl::Character& c = s.characters[i];
    const uint32_t end = Impl::DueEnd(c, s.clock_s);
    if (end > c.next) {
      const uint32_t count = end - c.next;
      absl::Span<const Frame> frames;
      if (c.next >= c.ahead_first &&
          end - c.ahead_first <= static_cast<uint32_t>(c.ahead.size())) {
        frames =
            absl::MakeConstSpan(c.ahead).subspan(c.next - c.ahead_first, count);
      } else if (count >= Impl::kAhead) {
        // A long step: straight into the scratch buffer.
        if (s.scratch.size() < count) s.scratch.resize(count);
        const absl::Span<Frame> out(s.scratch.data(), count);
        internal::EvaluateScriptFrames(c.clip.impl_->plan, c.next, out,
                                       &c.cursor);
        frames = out;
      } else {
        c.ahead.resize(std::min(Impl::kAhead, c.frame_count - c.next));
        c.ahead_first = c.next;
        internal::EvaluateScriptFrames(c.clip.impl_->plan, c.next,
                                       absl::MakeSpan(c.ahead), &c.cursor);
        frames = absl::MakeConstSpan(c.ahead).first(count);
      }
      visit(c.id, frames);
      c.SetNext(end);
      total += count;
    }
    // Behaviour-spec 6.3: a character ends at its clip's end.
    if (c.next == c.clip.frame_count()) {
      s.targets -= c.clip.target_count();
      continue;
    }
    if (kept != i) s.characters[kept] = std::move(c);
    ++kept;
  }
  s.characters.erase(s.characters.begin() + static_cast<std::ptrdiff_t>(kept),
                     s.characters.end());
  return total;
}

double LiveSession::clock_s() const { return impl_->clock_s; }
size_t LiveSession::character_count() const { return impl_->characters.size(); }
size_t LiveSession::target_count() const { return impl_->targets; }
std::optional<uint32_t> LiveSession::frames_taken(uint32_t id) const {
  const auto& characters = impl_->characters;
  const auto it = std::lower_bound(
      characters.begin(), characters.end(), id,
      [](const Impl::Character& c, uint32_t key) { return c.id < key; });
  if (it == characters.end() || it->id != id) return std::nullopt;
  return it->next;
}
size_t LiveSession::frames_due() const { return impl_->Due(impl_->clock_s); }

}  // namespace headeye
