// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// A Clip is the one thing every path through headeye synthesizes: a gaze
// script (script.h) planned once against the model tables that will serve
// it, then evaluated by frame index into a caller's buffer. A single gaze
// shift is a one-target script (SingleShift), made and evaluated the same
// way; the clip keeps a fast path for it so single shifts keep their speed.
//
//   absl::StatusOr<headeye::Clip> clip =
//       headeye::Clip::Make(headeye::SingleShift({.angle_deg = 30,
//                                                  .display_time_s = 1,
//                                                  .fps = 60}));
//   if (!clip.ok()) return clip.status();   // names the field and its range
//   std::vector<headeye::Frame> frames(clip->frame_count());
//   clip->Evaluate(0, absl::MakeSpan(frames));
//
// A Clip is immutable once made and cheap to copy (it shares its plan), so
// any number of threads may evaluate one clip at once.

#ifndef HEADEYE_MODEL_CLIP_H_
#define HEADEYE_MODEL_CLIP_H_

#include <cstdint>
#include <memory>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "headeye/model/frame.h"
#include "headeye/model/plan.h"
#include "headeye/model/request.h"
#include "headeye/model/script.h"
#include "headeye/model/tables.h"

namespace headeye {

// Which Frame fields a clip's outputs carry. A single shift
// (Clip::MakeShift) is horizontal, has no blinks and one target, so its
// files keep the seven channels of the first contract; every script
// carries the pitch, eyelid and target channels whatever their values, so
// a script's files always have the same columns. The per-eye, aim and
// upper-lid channels are carried by the scripts that make them differ from
// their defaults (ScriptChannels), or when a caller asks (All()); without
// them a file is what it was before those fields existed.
struct ChannelSet {
  bool pitch = false;      // head_pitch_deg, eye_pitch_deg, gaze_pitch_deg.
  bool eyelid = false;     // eyelid_closure.
  bool target = false;     // target_index.
  bool eyes = false;       // left/right_eye_yaw_deg, left/right_eye_pitch_deg.
  bool aim = false;        // target_yaw_deg, target_pitch_deg,
                           // fixation_distance_m.
  bool upper_lid = false;  // upper_lid_deg.

  // Every channel: every Frame field in the outputs.
  static ChannelSet All() {
    return {.pitch = true,
            .eyelid = true,
            .target = true,
            .eyes = true,
            .aim = true,
            .upper_lid = true};
  }
  // Any of the script's channels.
  bool script() const { return pitch || eyelid || target; }
  friend bool operator==(const ChannelSet& a, const ChannelSet& b) {
    return a.pitch == b.pitch && a.eyelid == b.eyelid && a.target == b.target &&
           a.eyes == b.eyes && a.aim == b.aim && a.upper_lid == b.upper_lid;
  }
};

// The channels of `script`'s clip: pitch, eyelid and target always; eyes
// and aim when a target is a point or a path (the eyes then differ, and
// the target moves); upper_lid with life.lids_follow_gaze.
ChannelSet ScriptChannels(const GazeScript& script);

namespace internal {
struct ClipImpl;
}  // namespace internal

class Clip {
 public:
  // Validates `script` against `tables` (ValidateGazeScript: INVALID_ARGUMENT
  // naming the field path and its range) and plans it, in O(K log K) time
  // and O(K) memory for K targets. `tables` is copied where the clip needs
  // it; the clip does not refer to it afterwards.
  static absl::StatusOr<Clip> Make(
      const GazeScript& script,
      const ModelTables& tables = DefaultModelTables());

  // The single shift `request` (ValidateGazeRequest's errors, naming the
  // GazeRequest's fields) as a clip. Its frames equal those of
  // Make(SingleShift(request)) to the bit; its channel set is the single
  // shift's (no pitch, eyelid or target channels) and plan() describes it.
  static absl::StatusOr<Clip> MakeShift(
      const GazeRequest& request,
      const ModelTables& tables = DefaultModelTables());

  // N = ceil(end_time_s * fps - 1e-9) + 1 frames, at least 1.
  uint32_t frame_count() const;
  // The clip's end t_end, seconds (model-spec D6, behaviour-spec 2.6).
  double end_time_s() const;
  // Frames per second, (0, 1000]: frame i is at i / fps seconds.
  double fps() const;
  SynthesisMode mode() const;
  ChannelSet channels() const;

  // OK when frames can be served from `start_frame` on; OUT_OF_RANGE naming
  // N (payload start_frame) when start_frame >= frame_count().
  absl::Status CheckStartFrame(uint32_t start_frame) const;

  // Frames [first, first + out.size()) into `out`, each a pure function of
  // its index: any chunking or starting frame gives the same bits.
  // first + out.size() > frame_count() is a programming error (checked).
  void Evaluate(uint32_t first, absl::Span<Frame> out) const;
  // Frame `index`; index < frame_count() (checked).
  Frame EvaluateFrame(uint32_t index) const;
  // The continuous curves at time `time_s` (any finite value; before the
  // first onset holds the start pose), every Frame field but `index`.
  Frame EvaluateAt(double time_s) const;

  // The single shift's plan (the Plan RPC, engines evaluating frames
  // themselves: plan.h), for a clip made by MakeShift; nullptr otherwise.
  const GazePlan* plan() const;

 private:
  explicit Clip(std::shared_ptr<const internal::ClipImpl> impl);
  std::shared_ptr<const internal::ClipImpl> impl_;
};

}  // namespace headeye

#endif  // HEADEYE_MODEL_CLIP_H_
