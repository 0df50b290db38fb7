// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// A LiveClip is a gaze script that grows one target at a time while its
// frames are being played (behaviour-spec section 6): a game learns its
// characters' targets as it runs. Each Append plans the new shift from the
// state the previous one has at the new onset, exactly as Clip::Make plans
// the whole script, and never re-plans the past; blinks and everything else
// plan without looking ahead (behaviour-spec 2.9). So at any moment the
// frames are those of Clip::Make(script()), bit for bit, and a frame before
// an appended target's onset is the same as before the Append.
//
//   headeye::GazeScript script;            // targets may be empty
//   script.fps = 60;
//   script.blinks = true;
//   absl::StatusOr<headeye::LiveClip> clip = headeye::LiveClip::Make(script);
//   ...
//   absl::Status s = clip->Append({.onset_s = 1.25, .yaw_deg = 30});
//   clip->Evaluate(first, absl::MakeSpan(frames));
//
// A live clip's script has end_time_s 0 read as kLiveEndTimeS (an hour) and
// every display_time_s 0 read as kLastTargetDisplayTimeS (2 s): the next
// onset is unknown when a target is planned.
//
// Not thread-safe: Append and Evaluate on one clip must not overlap. A
// LiveClip is movable, not copyable.

#ifndef HEADEYE_MODEL_LIVE_H_
#define HEADEYE_MODEL_LIVE_H_

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "absl/functional/function_ref.h"
#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "headeye/model/frame.h"
#include "headeye/model/script.h"
#include "headeye/model/tables.h"

namespace headeye {

// A live clip's end when its script's end_time_s is 0, seconds.
inline constexpr double kLiveEndTimeS = 3600.0;

namespace internal {
struct LiveClipImpl;
}  // namespace internal

class LiveClip {
 public:
  // Validates `script` as ValidateGazeScript does, except that it may have
  // no targets, and plans its targets (INVALID_ARGUMENT naming the field,
  // e.g. "targets[2].yaw_deg", and its range). `tables` is shared, not
  // copied; the other overload copies it once.
  static absl::StatusOr<LiveClip> Make(
      const GazeScript& script, std::shared_ptr<const ModelTables> tables);
  static absl::StatusOr<LiveClip> Make(
      const GazeScript& script,
      const ModelTables& tables = DefaultModelTables());

  LiveClip(LiveClip&&) noexcept;
  LiveClip& operator=(LiveClip&&) noexcept;
  ~LiveClip();

  // Appends `target` as targets[K] of the script (K = target_count()):
  // checked as the script validator checks a target (INVALID_ARGUMENT
  // naming "targets[K].onset_s" and so on: onset_s finite, in range and
  // greater than the last target's; yaw, pitch, display time in range; at
  // most kMaxScriptTargets targets, naming "targets"). On error the clip is
  // unchanged. Frames before the target's onset do not change. O(1)
  // amortized time; memory O(1) a target.
  absl::Status Append(const GazeTarget& target);

  // The script so far: the one given, display times of 0 written as 2 s,
  // end_time_s as the clip's end, and the appended targets. Clip::Make of
  // it gives this clip's frames.
  const GazeScript& script() const;
  size_t target_count() const;
  // N = ceil(end_time_s * fps - 1e-9) + 1, fixed when made.
  uint32_t frame_count() const;
  double end_time_s() const;
  double fps() const;

  // Frames [first, first + out.size()), as Clip::Evaluate (checked:
  // first + out.size() <= frame_count()).
  void Evaluate(uint32_t first, absl::Span<Frame> out) const;
  // Frame `index` < frame_count() (checked).
  Frame EvaluateFrame(uint32_t index) const;

 private:
  friend class LiveSession;  // Evaluates with a cursor kept per character.
  explicit LiveClip(std::unique_ptr<internal::LiveClipImpl> impl);
  std::unique_ptr<internal::LiveClipImpl> impl_;
};

// --- Live sessions (behaviour-spec section 6) --------------------------------
//
// Many characters driven by one clock, the game's. The caller applies the
// session's inputs in order (each adds characters, gives them new targets,
// removes some, then moves the clock on) and takes the frames that have
// become due: a character's frame i once the clock reaches
// start_s + i / fps, in order, never ahead of the clock. Each character's
// frames are those of Clip::Make on the script it amounts to (LiveClip),
// however the inputs were split, as long as every target arrives before
// the clock reaches its onset. Frames depend only on the inputs.

// At most this many characters at once in a session.
inline constexpr size_t kMaxLiveCharacters = 10000;
// A session's clock ends here, seconds.
inline constexpr double kMaxLiveClockS = 3600.0;
// At most this many frames become due in one input (a game advances every
// tick; a long jump with many characters must be cut into steps), so that
// the answer to one advance stays under 4 MiB (a frame is at most 174 bytes
// on the wire), gRPC's default limit for a message a client receives.
inline constexpr size_t kMaxLiveFramesPerAdvance = 20000;
// At most this many targets in a session in all (its characters' scripts'
// and events'), which bounds its memory: about 1 KB a target.
inline constexpr size_t kMaxLiveSessionTargets = 1000000;

struct LiveCharacter {
  // Unique among the characters present.
  uint32_t id = 0;
  // Session time of the character's frame 0, seconds: finite, >= the clock
  // when it is added, <= kMaxLiveClockS.
  double start_s = 0.0;
  // As LiveClip::Make's (targets may be empty).
  GazeScript script = {};
  // The model to plan with; nullptr = DefaultModelTables().
  std::shared_ptr<const ModelTables> tables = nullptr;
};

struct LiveEvent {
  uint32_t id = 0;  // A character present.
  // onset_s on the character's clock (seconds since its start_s), after
  // its last target's onset and no earlier than the session clock; no
  // frame at or after it may have been taken yet.
  GazeTarget target = {};
};

struct LiveInput {
  std::vector<LiveCharacter> add = {};
  std::vector<LiveEvent> events = {};  // This input's additions included.
  std::vector<uint32_t> remove = {};
  // The clock, seconds: finite, non-decreasing, <= kMaxLiveClockS.
  double advance_to_s = 0.0;
};

class LiveSession {
 public:
  LiveSession();
  LiveSession(LiveSession&&) noexcept;
  LiveSession& operator=(LiveSession&&) noexcept;
  ~LiveSession();

  // Applies `input`: its additions, events and removals in that order, then
  // the clock. Errors name the input's field: INVALID_ARGUMENT for a first
  // input without `add`, a duplicate ("add[i].id") or unknown
  // ("events[i].id", "remove[i]") id, an invalid script
  // ("add[i].script.fps") or target ("events[i].target.yaw_deg"), an event
  // in the past ("events[i].target.onset_s"), a clock going back or not
  // finite ("advance_to_s"); RESOURCE_EXHAUSTED for more than
  // kMaxLiveCharacters characters or kMaxLiveSessionTargets targets
  // ("add", "events"), a clock past kMaxLiveClockS or more than
  // kMaxLiveFramesPerAdvance frames due at once ("advance_to_s"). After an
  // error the session is to be ended: what the input changed before it is
  // not undone. The frames taken before stay valid.
  absl::Status Apply(const LiveInput& input);

  // Calls visit(id, frames) for every character that has frames due and
  // not yet taken, in increasing id, with those frames (consecutive,
  // continuing the character's previous ones; the span lives until visit
  // returns), and counts them taken. A character whose last frame has been
  // taken leaves the session (its id may be added again). Returns the
  // number of frames.
  size_t TakeDue(
      absl::FunctionRef<void(uint32_t id, absl::Span<const Frame> frames)>
          visit);

  double clock_s() const;
  size_t character_count() const;
  // The frames of character `id` taken so far; nullopt if it is not in the
  // session (never added, removed, or ended).
  std::optional<uint32_t> frames_taken(uint32_t id) const;
  size_t target_count() const;
  // Frames due and not yet taken.
  size_t frames_due() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace headeye

#endif  // HEADEYE_MODEL_LIVE_H_
