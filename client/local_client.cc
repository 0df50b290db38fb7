// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0

#include "headeye/client/client.h"

namespace headeye::client {
namespace {

class LocalClient final : public Client {
 public:
  explicit LocalClient(const ModelTables& tables) : tables_(tables) {}

  absl::Status Synthesize(const GazeRequest& request, uint32_t start_frame,
                          const FrameSink& sink) override {
    absl::StatusOr<GazePlan> plan = MakeGazePlan(request, tables_);
    if (!plan.ok()) return plan.status();
    if (absl::Status s = CheckStartFrame(*plan, start_frame); !s.ok()) return s;
    for (uint32_t i = start_frame; i < plan->frame_count; ++i) {
      if (absl::Status s = sink(EvaluateFrame(*plan, i)); !s.ok()) return s;
    }
    return absl::OkStatus();
  }

  absl::StatusOr<GazePlan> Plan(const GazeRequest& request) override {
    return MakeGazePlan(request, tables_);
  }

  absl::Status SynthesizeScript(const GazeScript& script, uint32_t start_frame,
                                const FrameSink& sink) override {
    absl::StatusOr<ScriptPlan> plan = MakeScriptPlan(script, tables_);
    if (!plan.ok()) return plan.status();
    if (absl::Status s = CheckScriptStartFrame(*plan, start_frame); !s.ok()) {
      return s;
    }
    // By index, one frame at a time: no buffer of the clip (up to 3.6 M
    // frames).
    for (uint32_t i = start_frame; i < plan->frame_count; ++i) {
      if (absl::Status s = sink(EvaluateScriptFrame(*plan, i)); !s.ok()) {
        return s;
      }
    }
    return absl::OkStatus();
  }

 private:
  const ModelTables& tables_;
};

}  // namespace

std::unique_ptr<Client> MakeLocalClient(const ModelTables& tables) {
  return std::make_unique<LocalClient>(tables);
}

}  // namespace headeye::client
