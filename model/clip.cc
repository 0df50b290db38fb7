// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0

#include "headeye/model/clip.h"

#include <memory>
#include <optional>
#include <utility>

#include "headeye/model/frame.h"
#include "headeye/model/limits.h"
#include "headeye/model/plan.h"
#include "headeye/model/script.h"
#include "model/internal/check.h"
#include "model/internal/script_plan.h"

namespace headeye {
namespace internal {

// A clip is a script plan, or, for a single shift and for any one-target
// script from rest that is one (horizontal, no blinks, the clip's length
// the shift's), the single shift's plan: the two give the same frames to
// the bit and the single shift's evaluation is the cheaper.
struct ClipImpl {
  std::optional<GazePlan> shift;
  std::optional<ScriptPlanData> script;
  ChannelSet channels;
  uint32_t frame_count = 0;
  double end_time_s = 0.0;
  double fps = 0.0;
  SynthesisMode mode = SynthesisMode::kGazeLocked;
  bool shift_is_public = false;  // plan() answers (made by MakeShift).
};

}  // namespace internal
namespace {

// The single shift a script is, when it is one: one target at onset 0,
// horizontal, at an angle, from rest, without blinks and without an end of
// its own.
std::optional<GazeRequest> AsSingleShift(const GazeScript& script) {
  if (script.targets.size() != 1 || script.blinks || script.end_time_s != 0.0)
    return std::nullopt;
  const GazeTarget& t = script.targets[0];
  const GazePose& p = script.start;
  // A point or a path is not an angle: it takes the script's path.
  if (t.position.has_value() || !t.path.empty()) return std::nullopt;
  if (t.onset_s != 0.0 || t.pitch_deg != 0.0 || p.head_yaw_deg != 0.0 ||
      p.head_pitch_deg != 0.0 || p.eye_yaw_deg != 0.0 || p.eye_pitch_deg != 0.0)
    return std::nullopt;
  GazeRequest request;
  request.angle_deg = t.yaw_deg;
  request.display_time_s =
      t.display_time_s == 0.0 ? kLastTargetDisplayTimeS : t.display_time_s;
  request.fps = script.fps;
  request.mode = script.mode;
  return request;
}

}  // namespace

ChannelSet ScriptChannels(const GazeScript& script) {
  ChannelSet channels{.pitch = true, .eyelid = true, .target = true};
  for (const GazeTarget& target : script.targets) {
    if (target.position.has_value() || !target.path.empty()) {
      channels.eyes = channels.aim = true;
    }
  }
  channels.upper_lid = script.life.lids_follow_gaze;
  return channels;
}

GazeScript SingleShift(const GazeRequest& request) {
  GazeScript script;
  script.targets = {{0.0, request.angle_deg, 0.0, request.display_time_s}};
  script.fps = request.fps;
  script.mode = request.mode;
  return script;
}

Clip::Clip(std::shared_ptr<const internal::ClipImpl> impl)
    : impl_(std::move(impl)) {}

absl::StatusOr<Clip> Clip::Make(const GazeScript& script,
                                const ModelTables& tables) {
  auto impl = std::make_shared<internal::ClipImpl>();
  impl->channels = ScriptChannels(script);
  impl->fps = script.fps;
  impl->mode = script.mode;
  if (const std::optional<GazeRequest> shift = AsSingleShift(script)) {
    if (absl::Status valid = internal::ValidateScriptFields(script, tables);
        !valid.ok()) {
      return valid;
    }
    // Tables that cannot plan the shift, or make it longer than a script
    // may be, fail in PlanScript below with the script's own message.
    absl::StatusOr<GazePlan> plan = MakeGazePlan(*shift, tables);
    if (plan.ok() && plan->frame_count <= kMaxScriptFrames) {
      impl->frame_count = plan->frame_count;
      impl->end_time_s = plan->end_time_s;
      impl->shift = *std::move(plan);
      return Clip(std::move(impl));
    }
  }
  absl::StatusOr<internal::ScriptPlanData> plan =
      internal::PlanScript(script, tables);
  if (!plan.ok()) return plan.status();
  impl->frame_count = plan->frame_count;
  impl->end_time_s = plan->end_time_s;
  impl->script = *std::move(plan);
  return Clip(std::move(impl));
}

absl::StatusOr<Clip> Clip::MakeShift(const GazeRequest& request,
                                     const ModelTables& tables) {
  absl::StatusOr<GazePlan> plan = MakeGazePlan(request, tables);
  if (!plan.ok()) return plan.status();
  auto impl = std::make_shared<internal::ClipImpl>();
  impl->fps = request.fps;
  impl->mode = request.mode;
  impl->frame_count = plan->frame_count;
  impl->end_time_s = plan->end_time_s;
  impl->shift = *std::move(plan);
  impl->shift_is_public = true;
  return Clip(std::move(impl));
}

uint32_t Clip::frame_count() const { return impl_->frame_count; }
double Clip::end_time_s() const { return impl_->end_time_s; }
double Clip::fps() const { return impl_->fps; }
SynthesisMode Clip::mode() const { return impl_->mode; }
ChannelSet Clip::channels() const { return impl_->channels; }

absl::Status Clip::CheckStartFrame(uint32_t start_frame) const {
  // A script's message names the script's N whichever path serves it.
  if (impl_->shift_is_public) {
    return headeye::CheckStartFrame(*impl_->shift, start_frame);
  }
  return internal::CheckScriptStartFrame(impl_->frame_count, start_frame);
}

void Clip::Evaluate(uint32_t first, absl::Span<Frame> out) const {
  HEADEYE_CHECK(first <= impl_->frame_count &&
                out.size() <= impl_->frame_count - first);
  if (impl_->shift) {
    EvaluateFrames(*impl_->shift, first, out);
  } else {
    internal::EvaluateScriptFrames(*impl_->script, first, out);
  }
}

Frame Clip::EvaluateFrame(uint32_t index) const {
  HEADEYE_CHECK(index < impl_->frame_count);
  if (impl_->shift) return headeye::EvaluateFrame(*impl_->shift, index);
  return internal::EvaluateScriptFrame(*impl_->script, index);
}

Frame Clip::EvaluateAt(double time_s) const {
  if (impl_->shift) {
    // Before a script's first onset the start pose (here straight ahead)
    // is held in FIXATION/HOLD; a single shift's curves say LATENCY there.
    if (!impl_->shift_is_public && time_s < 0.0) {
      Frame f;
      f.time_s = time_s;
      f.eye_phase = EyePhase::kFixation;
      f.head_phase = HeadPhase::kHold;
      return f;
    }
    return headeye::EvaluateAt(*impl_->shift, time_s);
  }
  return internal::EvaluateScriptAt(*impl_->script, time_s);
}

const GazePlan* Clip::plan() const {
  return impl_->shift_is_public ? &*impl_->shift : nullptr;
}

// --- The deprecated ScriptPlan functions (script.h) ----------------------

absl::StatusOr<ScriptPlan> MakeScriptPlan(const GazeScript& script,
                                          const ModelTables& tables) {
  absl::StatusOr<Clip> clip = Clip::Make(script, tables);
  if (!clip.ok()) return clip.status();
  ScriptPlan plan;
  plan.script = script;
  plan.end_time_s = clip->end_time_s();
  plan.frame_count = clip->frame_count();
  plan.clip = std::make_shared<const Clip>(*std::move(clip));
  return plan;
}

absl::Status CheckScriptStartFrame(const ScriptPlan& plan,
                                   uint32_t start_frame) {
  HEADEYE_CHECK(plan.clip != nullptr);
  return plan.clip->CheckStartFrame(start_frame);
}

Frame EvaluateScriptAt(const ScriptPlan& plan, double time_s) {
  HEADEYE_CHECK(plan.clip != nullptr);
  return plan.clip->EvaluateAt(time_s);
}

Frame EvaluateScriptFrame(const ScriptPlan& plan, uint32_t index) {
  HEADEYE_CHECK(plan.clip != nullptr);
  return plan.clip->EvaluateFrame(index);
}

void EvaluateScriptFrames(const ScriptPlan& plan, uint32_t first,
                          absl::Span<Frame> out) {
  HEADEYE_CHECK(plan.clip != nullptr);
  plan.clip->Evaluate(first, out);
}

}  // namespace headeye
