// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0

#include "proto/live_wire.h"

#include <cstring>
#include <string>
#include <utility>
#include <vector>

#include "proto/frame_encoder.h"
#include "proto/wire.h"

namespace headeye::wire {
namespace {

// Protobuf's wire types of the fields written here.
constexpr int kWireVarint = 0;
constexpr int kWireFixed64 = 1;
constexpr int kWireLength = 2;

void PutVarint(uint64_t value, std::string* out) {
  while (value >= 0x80) {
    out->push_back(static_cast<char>(value | 0x80));
    value >>= 7;
  }
  out->push_back(static_cast<char>(value));
}

void PutTag(int field, int wire_type, std::string* out) {
  PutVarint(static_cast<uint64_t>((field << 3) | wire_type), out);
}

// One target through a script, so that it is read as a script's target is.
GazeTarget TargetToModel(const v1::GazeTarget& proto) {
  v1::GazeScript script;
  *script.add_targets() = proto;
  return std::move(ToModel(script).targets[0]);
}

Vec3 Vec3Of(const v1::Vec3& v) { return {v.x_m(), v.y_m(), v.z_m()}; }
void Vec3ToProto(const Vec3& v, v1::Vec3* proto) {
  proto->set_x_m(v.x_m);
  proto->set_y_m(v.y_m);
  proto->set_z_m(v.z_m);
}

Conversation ConversationToModel(const v1::Conversation& proto) {
  Conversation c;
  c.partner_eyes = Vec3Of(proto.partner_eyes());
  for (const v1::Turn& t : proto.turns()) {
    c.turns.push_back({t.start_s(), static_cast<Role>(t.role())});
  }
  c.listening_face_share = proto.listening_face_share();
  c.speaking_face_share = proto.speaking_face_share();
  c.turn_aversion_chance = proto.turn_aversion_chance();
  return c;
}

void ConversationToProto(const Conversation& c, v1::Conversation* proto) {
  Vec3ToProto(c.partner_eyes, proto->mutable_partner_eyes());
  for (const Turn& t : c.turns) {
    v1::Turn* turn = proto->add_turns();
    turn->set_start_s(t.start_s);
    turn->set_role(static_cast<v1::Role>(t.role));
  }
  proto->set_listening_face_share(c.listening_face_share);
  proto->set_speaking_face_share(c.speaking_face_share);
  proto->set_turn_aversion_chance(c.turn_aversion_chance);
}

std::vector<LiveCharacter> AddToModel(const v1::LiveInput& proto) {
  std::vector<LiveCharacter> add;
  add.reserve(proto.add_size());
  for (const v1::LiveCharacter& c : proto.add()) {
    add.push_back(
        {.id = c.id(), .start_s = c.start_s(), .script = ToModel(c.script())});
  }
  return add;
}

void AddToProto(const std::vector<LiveCharacter>& add,
                const std::vector<std::string>& models, v1::LiveInput* proto) {
  for (size_t i = 0; i < add.size(); ++i) {
    const LiveCharacter& c = add[i];
    v1::LiveCharacter* a = proto->add_add();
    a->set_id(c.id);
    a->set_start_s(c.start_s);
    *a->mutable_script() = ScriptToProto(
        c.script, 0, 0, i < models.size() ? models[i] : std::string());
  }
}

v1::GazeTarget TargetToProto(const GazeTarget& target) {
  GazeScript one;
  one.targets = {target};
  return ScriptToProto(one, 0).targets(0);
}

}  // namespace

LiveBehaviourInput ToLiveBehaviourInput(const v1::LiveInput& proto) {
  LiveBehaviourInput input;
  input.add = AddToModel(proto);
  input.events.reserve(proto.events_size());
  for (const v1::LiveEvent& e : proto.events()) {
    LiveBehaviourEvent event{.id = e.id()};
    if (e.has_target()) event.target = TargetToModel(e.target());
    if (e.has_turn()) {
      LiveTurn turn{.start_s = e.turn().start_s(),
                    .role = static_cast<Role>(e.turn().role())};
      if (e.turn().has_conversation()) {
        turn.conversation = ConversationToModel(e.turn().conversation());
      }
      event.turn = std::move(turn);
    }
    input.events.push_back(std::move(event));
  }
  input.remove.assign(proto.remove().begin(), proto.remove().end());
  input.advance_to_s = proto.advance_to_s();
  return input;
}

v1::LiveInput LiveBehaviourInputToProto(
    const LiveBehaviourInput& input, const std::vector<std::string>& models) {
  v1::LiveInput proto;
  AddToProto(input.add, models, &proto);
  for (const LiveBehaviourEvent& e : input.events) {
    v1::LiveEvent* event = proto.add_events();
    event->set_id(e.id);
    if (e.target.has_value())
      *event->mutable_target() = TargetToProto(*e.target);
    if (e.turn.has_value()) {
      v1::LiveTurn* turn = event->mutable_turn();
      turn->set_start_s(e.turn->start_s);
      turn->set_role(static_cast<v1::Role>(e.turn->role));
      if (e.turn->conversation.has_value()) {
        ConversationToProto(*e.turn->conversation,
                            turn->mutable_conversation());
      }
    }
  }
  for (uint32_t id : input.remove) proto.add_remove(id);
  proto.set_advance_to_s(input.advance_to_s);
  return proto;
}

LiveInput ToModel(const v1::LiveInput& proto) {
  LiveInput input;
  input.add = AddToModel(proto);
  input.events.reserve(proto.events_size());
  for (const v1::LiveEvent& e : proto.events()) {
    input.events.push_back({.id = e.id(), .target = TargetToModel(e.target())});
  }
  input.remove.assign(proto.remove().begin(), proto.remove().end());
  input.advance_to_s = proto.advance_to_s();
  return input;
}

const std::string& LiveModelOf(const v1::LiveInput& proto, int i) {
  return proto.add(i).script().model();
}

v1::LiveInput LiveInputToProto(const LiveInput& input,
                               const std::vector<std::string>& models) {
  v1::LiveInput proto;
  AddToProto(input.add, models, &proto);
  for (const LiveEvent& e : input.events) {
    v1::LiveEvent* event = proto.add_events();
    event->set_id(e.id);
    *event->mutable_target() = TargetToProto(e.target);
  }
  for (uint32_t id : input.remove) proto.add_remove(id);
  proto.set_advance_to_s(input.advance_to_s);
  return proto;
}

void CharacterFramesToProto(uint32_t id, absl::Span<const Frame> frames,
                            v1::LiveOutput* proto) {
  v1::CharacterFrames* c = proto->add_characters();
  c->set_id(id);
  for (const Frame& f : frames) FrameToProto(f, c->add_frames());
}

namespace {

// A length-delimited field's body written at `body` = start + 3 (tag and a
// two-byte length before it) ending at `end`: its length put in, the body
// moved back a byte when the length fits one. Returns the field's end.
char* CloseField(char* start, char* end) {
  char* const body = start + 3;
  const size_t length = static_cast<size_t>(end - body);
  if (length < 0x80) {
    start[1] = static_cast<char>(length);
    std::memmove(start + 2, body, length);
    return end - 1;
  }
  start[1] = static_cast<char>(length | 0x80);
  start[2] = static_cast<char>(length >> 7);
  return end;
}

char* PutVarintAt(uint64_t value, char* p) {
  while (value >= 0x80) {
    *p++ = static_cast<char>(value | 0x80);
    value >>= 7;
  }
  *p++ = static_cast<char>(value);
  return p;
}

}  // namespace

void LiveOutputEncoder::Add(uint32_t id, absl::Span<const Frame> frames) {
  // CharacterFrames (field 1 of LiveOutput): id (left out when 0, as proto3
  // does), then each frame as a length-delimited field 2, written in place
  // with two-byte lengths while they fit (below 16384 bytes).
  const size_t most = 3 + 6 + frames.size() * (3 + kMaxFrameBytes);
  if (most - 3 < 16384) {
    const size_t at = bytes_.size();
    bytes_.resize(at + most);
    char* const start = bytes_.data() + at;
    start[0] = static_cast<char>((1 << 3) | kWireLength);
    char* p = start + 3;
    if (id != 0) {
      *p++ = static_cast<char>((1 << 3) | kWireVarint);
      p = PutVarintAt(id, p);
    }
    for (const Frame& f : frames) {
      p[0] = static_cast<char>((2 << 3) | kWireLength);
      p = CloseField(p, p + 3 + EncodeFrame(f, p + 3));
    }
    bytes_.resize(static_cast<size_t>(CloseField(start, p) - bytes_.data()));
    return;
  }
  character_.clear();
  if (id != 0) {
    PutTag(1, kWireVarint, &character_);
    PutVarint(id, &character_);
  }
  char frame[kMaxFrameBytes];
  for (const Frame& f : frames) {
    const size_t n = EncodeFrame(f, frame);
    PutTag(2, kWireLength, &character_);
    PutVarint(n, &character_);
    character_.append(frame, n);
  }
  PutTag(1, kWireLength, &bytes_);
  PutVarint(character_.size(), &bytes_);
  bytes_.append(character_);
}

const std::string& LiveOutputEncoder::Finish(double advanced_to_s) {
  uint64_t bits;
  std::memcpy(&bits, &advanced_to_s, sizeof bits);
  if (bits != 0) {
    PutTag(2, kWireFixed64, &bytes_);
    for (int i = 0; i < 8; ++i) {
      bytes_.push_back(static_cast<char>(bits >> (8 * i)));
    }
  }
  return bytes_;
}

}  // namespace headeye::wire
