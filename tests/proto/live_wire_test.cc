// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// The Live RPC's wire (proto/live_wire.h): the hand-written LiveOutput
// encoder gives protobuf's serialization of the same message byte for byte
// (ids 0 and large, empty characters, a clock of 0 and -0, every frame
// field), and a LiveInput survives the round trip through the model.

#include "proto/live_wire.h"

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "gtest/gtest.h"
#include "headeye/model/frame.h"
#include "headeye/model/live.h"
#include "proto/wire.h"

namespace headeye::wire {
namespace {

Frame Busy(uint32_t index, double x) {
  Frame f;
  f.index = index;
  f.time_s = index / 60.0;
  f.head_yaw_deg = x;
  f.eye_yaw_deg = -x / 3;
  f.gaze_yaw_deg = x * 2 / 3;
  f.head_pitch_deg = x / 7;
  f.eye_pitch_deg = -0.0;
  f.gaze_pitch_deg = 1e-300;
  f.eyelid_closure = 0.5;
  f.target_index = index / 3;
  f.eye_phase = EyePhase::kSaccade;
  f.head_phase = HeadPhase::kMovement;
  f.left_eye_yaw_deg = x + 0.1;
  f.right_eye_yaw_deg = x - 0.1;
  f.left_eye_pitch_deg = 0.2;
  f.right_eye_pitch_deg = -0.2;
  f.target_yaw_deg = 30;
  f.target_pitch_deg = -10;
  f.fixation_distance_m = 0.75;
  f.upper_lid_deg = std::numeric_limits<double>::denorm_min();
  return f;
}

TEST(LiveOutputEncoderTest, BytesEqualProtobufs) {
  for (double clock : {0.0, -0.0, 1.0 / 3, 3600.0}) {
    LiveOutputEncoder encoder;
    v1::LiveOutput proto;
    const std::vector<std::pair<uint32_t, std::vector<Frame>>> characters = {
        {0, {Frame()}},
        {7, {Busy(0, 12.5), Busy(1, -80.25), Frame()}},
        {4294967295u, {Busy(3600000, 1e-9)}},
        {300, {}},
        // Past two-byte lengths: the encoder's other path.
        {9, std::vector<Frame>(120, Busy(5, 3.0))}};
    for (const auto& [id, frames] : characters) {
      encoder.Add(id, frames);
      CharacterFramesToProto(id, frames, &proto);
    }
    proto.set_advanced_to_s(clock);
    EXPECT_EQ(encoder.Finish(clock), proto.SerializeAsString()) << clock;
  }
  LiveOutputEncoder empty;
  EXPECT_EQ(empty.Finish(0.0), "");
}

TEST(LiveInputWireTest, RoundTripThroughTheModel) {
  LiveInput input;
  GazeScript script;
  script.fps = 60;
  script.mode = SynthesisMode::kNatural;
  script.blinks = true;
  script.seed = 99;
  script.targets = {{0.5, 10.0, -5.0, 1.0}};
  input.add = {{.id = 3, .start_s = 1.5, .script = script}};
  input.events = {{.id = 3, .target = {2.0, -30.0, 4.0, 0.0}}};
  input.remove = {9, 10};
  input.advance_to_s = 1.25;
  const v1::LiveInput proto = LiveInputToProto(input, {"other"});
  EXPECT_EQ(LiveModelOf(proto, 0), "other");
  const LiveInput back = ToModel(proto);
  ASSERT_EQ(back.add.size(), 1u);
  EXPECT_EQ(back.add[0].id, 3u);
  EXPECT_EQ(back.add[0].start_s, 1.5);
  EXPECT_EQ(back.add[0].script.seed, 99u);
  EXPECT_EQ(back.add[0].script.targets[0].pitch_deg, -5.0);
  ASSERT_EQ(back.events.size(), 1u);
  EXPECT_EQ(back.events[0].target.yaw_deg, -30.0);
  EXPECT_EQ(back.remove, (std::vector<uint32_t>{9, 10}));
  EXPECT_EQ(back.advance_to_s, 1.25);
}

TEST(LiveInputWireTest, TurnsRoundTripAsTheyAre) {
  Conversation talk;
  talk.partner_eyes = {0.25, 0.1, 1.5};
  talk.speaking_face_share = 0.4;
  talk.turn_aversion_chance = 0.7;
  LiveBehaviourInput input;
  input.events = {
      {.id = 3, .target = GazeTarget{.onset_s = 2.0, .yaw_deg = -30.0}},
      {.id = 3,
       .turn =
           LiveTurn{
               .start_s = 2.5, .role = Role::kSpeaking, .conversation = talk}},
      {.id = 4, .turn = LiveTurn{.start_s = 3.0, .role = Role::kListening}},
      {.id = 5},
      {.id = 6,
       .target = GazeTarget{.onset_s = 1.0},
       .turn = LiveTurn{.start_s = 1.0, .role = static_cast<Role>(7)}},
  };
  input.advance_to_s = 1.25;
  const v1::LiveInput proto = LiveBehaviourInputToProto(input);
  EXPECT_TRUE(proto.events(1).turn().has_conversation());
  EXPECT_FALSE(proto.events(2).turn().has_conversation());
  EXPECT_FALSE(proto.events(3).has_target());
  EXPECT_FALSE(proto.events(3).has_turn());
  const LiveBehaviourInput back = ToLiveBehaviourInput(proto);
  ASSERT_EQ(back.events.size(), 5u);
  EXPECT_EQ(back.events[0].target->yaw_deg, -30.0);
  EXPECT_FALSE(back.events[0].turn.has_value());
  const LiveTurn& t = *back.events[1].turn;
  EXPECT_EQ(t.start_s, 2.5);
  EXPECT_EQ(t.role, Role::kSpeaking);
  ASSERT_TRUE(t.conversation.has_value());
  EXPECT_EQ(t.conversation->partner_eyes.x_m, 0.25);
  EXPECT_EQ(t.conversation->speaking_face_share, 0.4);
  EXPECT_EQ(t.conversation->turn_aversion_chance, 0.7);
  EXPECT_TRUE(t.conversation->turns.empty());
  EXPECT_FALSE(back.events[1].target.has_value());
  EXPECT_FALSE(back.events[2].turn->conversation.has_value());
  EXPECT_FALSE(back.events[3].target.has_value());
  EXPECT_FALSE(back.events[3].turn.has_value());
  EXPECT_TRUE(back.events[4].target.has_value());
  EXPECT_EQ(static_cast<int>(back.events[4].turn->role), 7);
  EXPECT_EQ(back.advance_to_s, 1.25);
}

}  // namespace
}  // namespace headeye::wire
