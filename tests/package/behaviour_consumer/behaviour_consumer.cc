// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// headeye_behaviour_consumer: an engine that links headeye::behaviour (and
// the model under it) alone. It expands a ten-second conversation twice,
// checks the two scripts are the same and that the model plays it, and
// that a turn without a role is refused naming it. Prints "targets K
// frames N" and exits 0 only if all of it held.

#include <cstdio>
#include <string>

#include "absl/status/statusor.h"
#include "headeye/behaviour/behaviour.h"
#include "headeye/model/clip.h"

namespace {

int Fail(const std::string& what) {
  std::fprintf(stderr, "headeye_behaviour_consumer: %s\n", what.c_str());
  return 1;
}

}  // namespace

int main() {
  headeye::BehaviourRequest request;
  request.script.fps = 30;
  request.script.mode = headeye::SynthesisMode::kNatural;
  request.script.end_time_s = 10;
  request.script.seed = 5;
  headeye::Conversation talk;
  talk.partner_eyes = {0.0, 0.1, 1.5};
  talk.turns = {{0.0, headeye::Role::kSpeaking},
                {5.0, headeye::Role::kListening}};
  headeye::BehaviourSpan span;
  span.start_s = 0;
  span.end_s = 10;
  span.kind = talk;
  request.spans = {span};

  absl::StatusOr<headeye::GazeScript> a = headeye::ExpandBehaviour(request);
  absl::StatusOr<headeye::GazeScript> b = headeye::ExpandBehaviour(request);
  if (!a.ok()) return Fail(a.status().ToString());
  if (!b.ok() || a->targets.size() != b->targets.size()) {
    return Fail("the same request gave different scripts");
  }
  for (size_t k = 0; k < a->targets.size(); ++k) {
    if (a->targets[k].onset_s != b->targets[k].onset_s) {
      return Fail("the same request gave different onsets");
    }
  }
  absl::StatusOr<headeye::Clip> clip = headeye::Clip::Make(*a);
  if (!clip.ok()) return Fail(clip.status().ToString());

  std::get<headeye::Conversation>(request.spans[0].kind).turns[1].role =
      headeye::Role::kUnspecified;
  const absl::Status refused = headeye::ValidateBehaviourRequest(request);
  if (refused.ok() ||
      refused.message().find("turns[1].role") == absl::string_view::npos) {
    return Fail("a turn without a role was not refused naming it");
  }
  std::printf("targets %zu frames %u\n", a->targets.size(),
              clip->frame_count());
  return 0;
}
