// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0

#include "headeye/model/live.h"

#include <cmath>
#include <memory>
#include <utility>
#include <vector>

#include "headeye/model/limits.h"
#include "model/internal/blinks.h"
#include "model/internal/check.h"
#include "model/internal/pitch.h"
#include "model/internal/script_plan.h"

namespace headeye {
namespace internal {

struct LiveClipImpl {
  std::shared_ptr<const ModelTables> tables;
  ScriptPlanData plan;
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
  plan.blinks = MakeEmptyBlinkPlan(plan.script.blinks, plan.script.seed);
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
  // Planning fails only for absurd tables, before anything is changed.
  if (s.ok()) s = internal::AppendScriptShift(*impl_->tables, &plan);
  if (!s.ok()) targets.pop_back();
  return s;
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

}  // namespace headeye
