// Copyright 2026 The headeye Authors.

#include "client/backend.h"

namespace headeye::client {
namespace {

class LocalBackend final : public Backend {
 public:
  absl::Status Synthesize(const GazeRequest& request, uint32_t start_frame,
                          const FrameSink& sink) override {
    absl::StatusOr<GazePlan> plan = MakeGazePlan(request);
    if (!plan.ok()) return plan.status();
    if (absl::Status s = CheckStartFrame(*plan, start_frame); !s.ok()) return s;
    for (uint32_t i = start_frame; i < plan->frame_count; ++i) {
      if (absl::Status s = sink(EvaluateFrame(*plan, i)); !s.ok()) return s;
    }
    return absl::OkStatus();
  }

  absl::StatusOr<GazePlan> Plan(const GazeRequest& request) override {
    return MakeGazePlan(request);
  }
};

}  // namespace

std::unique_ptr<Backend> MakeLocalBackend() {
  return std::make_unique<LocalBackend>();
}

}  // namespace headeye::client
