// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0

#include "proto/behaviour_wire.h"

#include <string>
#include <utility>

#include "absl/strings/cord.h"
#include "absl/strings/str_cat.h"
#include "headeye/model/request.h"
#include "proto/wire.h"

namespace headeye::wire {
namespace {

Vec3 Vec3Of(const v1::Vec3& v) { return {v.x_m(), v.y_m(), v.z_m()}; }

}  // namespace

BehaviourRequest ToModel(const v1::BehaviourRequest& proto) {
  BehaviourRequest request;
  request.script = ToModel(proto.script());
  request.spans.reserve(proto.spans_size());
  for (const v1::BehaviourSpan& s : proto.spans()) {
    BehaviourSpan span;
    span.start_s = s.start_s();
    span.end_s = s.end_s();
    if (s.has_conversation()) {
      const v1::Conversation& c = s.conversation();
      Conversation conversation;
      conversation.partner_eyes = Vec3Of(c.partner_eyes());
      conversation.turns.reserve(c.turns_size());
      for (const v1::Turn& t : c.turns()) {
        conversation.turns.push_back(
            {t.start_s(), static_cast<Role>(t.role())});
      }
      conversation.listening_face_share = c.listening_face_share();
      conversation.speaking_face_share = c.speaking_face_share();
      conversation.turn_aversion_chance = c.turn_aversion_chance();
      span.kind = std::move(conversation);
    } else if (s.has_idle()) {
      Idle idle;
      idle.points.reserve(s.idle().points_size());
      for (const v1::PointOfInterest& p : s.idle().points()) {
        idle.points.push_back({Vec3Of(p.position()), p.salience()});
      }
      idle.fixation_median_s = s.idle().fixation_median_s();
      span.kind = std::move(idle);
    }
    request.spans.push_back(std::move(span));
  }
  return request;
}

absl::StatusOr<GazeScript> ExpandBehaviourRequest(
    const v1::BehaviourRequest& proto, const ModelTables& tables) {
  absl::StatusOr<GazeScript> script = ExpandBehaviour(ToModel(proto), tables);
  if (!script.ok() && InvalidField(script.status()) == "script.mode") {
    const absl::Status mode = ModeError(proto.script().mode());
    absl::Status named(mode.code(), absl::StrCat("script.", mode.message()));
    named.SetPayload(kFieldPayloadUrl, absl::Cord("script.mode"));
    return named;
  }
  return script;
}

}  // namespace headeye::wire
