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
  explicit LiveClip(std::unique_ptr<internal::LiveClipImpl> impl);
  std::unique_ptr<internal::LiveClipImpl> impl_;
};

}  // namespace headeye

#endif  // HEADEYE_MODEL_LIVE_H_
