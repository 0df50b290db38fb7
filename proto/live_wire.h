// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// Live sessions on the wire (the Live RPC): LiveInput to and from the
// model's LiveInput (headeye/model/live.h), LiveOutput from the model's
// frames, and the hand-written encoder of a LiveOutput, whose bytes equal
// protobuf's serialization of the message LiveOutputToProto builds.

#ifndef HEADEYE_PROTO_LIVE_WIRE_H_
#define HEADEYE_PROTO_LIVE_WIRE_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/types/span.h"
#include "headeye/behaviour/live.h"
#include "headeye/model/frame.h"
#include "headeye/model/live.h"
#include "headeye/v1/headeye.pb.h"

namespace headeye::wire {

// The model input, field by field, unchecked (the session checks it), its
// events' targets only (a turn is read by ToLiveBehaviourInput); each
// character's tables are left unset: the caller resolves
// add[i].script.model (LiveModelOf).
LiveInput ToModel(const v1::LiveInput& proto);
// The same with the events as they are: a target, a turn, both or neither
// (as has_target and has_turn say), for LiveBehaviourSession; a turn's
// role number as it is (an unknown one is refused by the session, naming
// the turn's role).
LiveBehaviourInput ToLiveBehaviourInput(const v1::LiveInput& proto);
// The model name add[i] asks for ("" = the built-in).
const std::string& LiveModelOf(const v1::LiveInput& proto, int i);
// The wire input for `input`, with `models[i]` as add[i]'s model name
// (missing or "" = the built-in).
v1::LiveInput LiveInputToProto(const LiveInput& input,
                               const std::vector<std::string>& models = {});
v1::LiveInput LiveBehaviourInputToProto(
    const LiveBehaviourInput& input,
    const std::vector<std::string>& models = {});

// The frames of one character of a LiveOutput, into `proto` (appended).
void CharacterFramesToProto(uint32_t id, absl::Span<const Frame> frames,
                            v1::LiveOutput* proto);

// Appends to `out` the bytes a LiveOutput's characters and clock serialize
// to: Add each character's frames in order, then Finish; Clear to reuse.
class LiveOutputEncoder {
 public:
  void Add(uint32_t id, absl::Span<const Frame> frames);
  // The advanced_to_s field, last (field order); returns the bytes.
  const std::string& Finish(double advanced_to_s);
  void Clear() { bytes_.clear(); }
  const std::string& bytes() const { return bytes_; }

 private:
  std::string bytes_;
  std::string character_;
};

}  // namespace headeye::wire

#endif  // HEADEYE_PROTO_LIVE_WIRE_H_
