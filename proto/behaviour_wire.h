// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// Behaviour requests between headeye.v1 and the behaviour library
// (headeye/behaviour/behaviour.h), for the server's ExpandBehaviour and
// SynthesizeBehaviour and the CLI's behave: one conversion and one
// expansion in the wire's words, so that both RPCs and the CLI refuse and
// expand a request alike.

#ifndef HEADEYE_PROTO_BEHAVIOUR_WIRE_H_
#define HEADEYE_PROTO_BEHAVIOUR_WIRE_H_

#include "absl/status/statusor.h"
#include "headeye/behaviour/behaviour.h"
#include "headeye/model/script.h"
#include "headeye/model/tables.h"
#include "headeye/v1/headeye.pb.h"

namespace headeye::wire {

// The model request `proto` asks for, field by field, unchecked: the
// script through ToModel (its start_frame, model and frames_per_chunk are
// the caller's), an unset Vec3 as the origin, a span with no kind as
// std::monostate, a role number as it is (an unknown one is refused by the
// validation, naming the turn's role).
BehaviourRequest ToModel(const v1::BehaviourRequest& proto);

// ExpandBehaviour of ToModel(proto) against `tables`, in the wire's words:
// a refused mode number named "script.mode" with ModeError's message.
absl::StatusOr<GazeScript> ExpandBehaviourRequest(
    const v1::BehaviourRequest& proto, const ModelTables& tables);

}  // namespace headeye::wire

#endif  // HEADEYE_PROTO_BEHAVIOUR_WIRE_H_
