// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// The hand-written frame encoder against headeye.v1's descriptor. Frames
// are made by filling a HeadEyeFrame through reflection, every field the
// descriptor lists (so a field added to the proto is filled too), and
// taking it to a model Frame with FrameFromProto; the encoder's bytes must
// then be protobuf's serialization of that reflectively filled message,
// byte for byte, and parse back to it. A field the encoder (or the
// conversion) does not carry is lost on the way and fails the test by name.

#include "proto/frame_encoder.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "gmock/gmock.h"
#include "google/protobuf/descriptor.h"
#include "google/protobuf/message.h"
#include "gtest/gtest.h"
#include "headeye/model/frame.h"
#include "proto/wire.h"

namespace headeye {
namespace {

using google::protobuf::FieldDescriptor;

// Doubles a frame may carry on the wire, the proto3 default and its
// look-alikes included: each is sent exactly when its bits are not zero.
double EdgeDouble(std::mt19937_64& rng) {
  static const double kEdges[] = {
      0.0,
      -0.0,
      std::numeric_limits<double>::quiet_NaN(),
      -std::numeric_limits<double>::quiet_NaN(),
      std::numeric_limits<double>::infinity(),
      -std::numeric_limits<double>::infinity(),
      std::numeric_limits<double>::denorm_min(),
      -std::numeric_limits<double>::denorm_min(),
      std::numeric_limits<double>::max(),
      std::numeric_limits<double>::lowest(),
      -1.0,
      1.0,
  };
  const uint64_t pick = rng() % 24;
  if (pick < sizeof kEdges / sizeof kEdges[0]) return kEdges[pick];
  if (pick < 18) {  // Any bit pattern: NaNs with payloads, any sign.
    const uint64_t bits = rng();
    double value;
    std::memcpy(&value, &bits, sizeof value);
    return value;
  }
  return std::uniform_real_distribution<double>(-180.0, 180.0)(rng);
}

uint32_t EdgeUint32(std::mt19937_64& rng) {
  static const uint32_t kEdges[] = {0, 1, 127, 128, 16383, 16384, 0xFFFFFFFFu};
  const uint64_t pick = rng() % 10;
  if (pick < 7) return kEdges[pick];
  return static_cast<uint32_t>(rng());
}

// Fills every field of `message` through reflection. `nonzero` keeps every
// value away from the proto3 default (so every field is on the wire).
void FillByReflection(std::mt19937_64& rng, bool nonzero,
                      v1::HeadEyeFrame* message) {
  const google::protobuf::Descriptor* descriptor = message->GetDescriptor();
  const google::protobuf::Reflection* reflection = message->GetReflection();
  for (int i = 0; i < descriptor->field_count(); ++i) {
    const FieldDescriptor* field = descriptor->field(i);
    ASSERT_FALSE(field->is_repeated()) << field->full_name();
    switch (field->cpp_type()) {
      case FieldDescriptor::CPPTYPE_DOUBLE: {
        double value = EdgeDouble(rng);
        while (nonzero) {
          uint64_t bits;
          std::memcpy(&bits, &value, sizeof bits);
          if (bits != 0) break;
          value = EdgeDouble(rng);
        }
        reflection->SetDouble(message, field, value);
        break;
      }
      case FieldDescriptor::CPPTYPE_UINT32: {
        uint32_t value = EdgeUint32(rng);
        while (nonzero && value == 0) value = EdgeUint32(rng);
        reflection->SetUInt32(message, field, value);
        break;
      }
      case FieldDescriptor::CPPTYPE_ENUM: {
        // The server never sends an UNSPECIFIED (0) phase.
        const google::protobuf::EnumDescriptor* type = field->enum_type();
        ASSERT_GT(type->value_count(), 1) << field->full_name();
        const int k = 1 + static_cast<int>(rng() % (type->value_count() - 1));
        ASSERT_NE(type->value(k)->number(), 0) << field->full_name();
        reflection->SetEnumValue(message, field, type->value(k)->number());
        break;
      }
      default:
        FAIL() << field->full_name()
               << ": a field type this test (and the encoder) does not "
                  "handle yet";
    }
  }
}

// The Frame a reflectively filled message stands for.
Frame FrameOf(const v1::HeadEyeFrame& message) {
  absl::StatusOr<Frame> frame = wire::FrameFromProto(message);
  EXPECT_TRUE(frame.ok()) << frame.status();
  return frame.ok() ? *frame : Frame{};
}

std::string Encode(const Frame& frame) {
  std::string bytes(wire::kMaxFrameBytes, '\0');
  bytes.resize(wire::EncodeFrame(frame, bytes.data()));
  return bytes;
}

// Every field of the descriptor, compared by value (bits for doubles), so a
// failure names the field that was lost.
void ExpectSameFields(const v1::HeadEyeFrame& got,
                      const v1::HeadEyeFrame& want) {
  const google::protobuf::Descriptor* descriptor = want.GetDescriptor();
  const google::protobuf::Reflection* reflection = want.GetReflection();
  for (int i = 0; i < descriptor->field_count(); ++i) {
    const FieldDescriptor* field = descriptor->field(i);
    switch (field->cpp_type()) {
      case FieldDescriptor::CPPTYPE_DOUBLE: {
        const double a = reflection->GetDouble(got, field);
        const double b = reflection->GetDouble(want, field);
        EXPECT_EQ(std::memcmp(&a, &b, sizeof a), 0)
            << field->name() << ": " << a << " vs " << b;
        break;
      }
      case FieldDescriptor::CPPTYPE_UINT32:
        EXPECT_EQ(reflection->GetUInt32(got, field),
                  reflection->GetUInt32(want, field))
            << field->name();
        break;
      case FieldDescriptor::CPPTYPE_ENUM:
        EXPECT_EQ(reflection->GetEnumValue(got, field),
                  reflection->GetEnumValue(want, field))
            << field->name();
        break;
      default:
        ADD_FAILURE() << field->name() << ": type not compared";
    }
  }
}

TEST(FrameEncoderTest, EveryFieldOfTheDescriptorIsEncoded) {
  std::mt19937_64 rng(1);
  for (int trial = 0; trial < 200; ++trial) {
    SCOPED_TRACE(trial);
    v1::HeadEyeFrame want;
    FillByReflection(rng, /*nonzero=*/true, &want);
    const std::string bytes = Encode(FrameOf(want));
    v1::HeadEyeFrame got;
    ASSERT_TRUE(got.ParseFromString(bytes));
    EXPECT_TRUE(got.GetReflection()->GetUnknownFields(got).empty());
    const google::protobuf::Descriptor* descriptor = got.GetDescriptor();
    for (int i = 0; i < descriptor->field_count(); ++i) {
      const FieldDescriptor* field = descriptor->field(i);
      EXPECT_TRUE(got.GetReflection()->HasField(got, field))
          << field->name() << " (field " << field->number()
          << ") is not encoded";
    }
    ExpectSameFields(got, want);
  }
}

TEST(FrameEncoderTest, BytesAreProtobufsSerializationOfTheReflectiveMessage) {
  std::mt19937_64 rng(2);
  for (int trial = 0; trial < 5000; ++trial) {
    SCOPED_TRACE(trial);
    v1::HeadEyeFrame want;
    FillByReflection(rng, /*nonzero=*/false, &want);
    const Frame frame = FrameOf(want);
    const std::string bytes = Encode(frame);
    ASSERT_LE(bytes.size(), wire::kMaxFrameBytes);
    EXPECT_EQ(bytes, want.SerializeAsString());
    v1::HeadEyeFrame got;
    ASSERT_TRUE(got.ParseFromString(bytes));
    ExpectSameFields(got, want);
    // FrameToProto, the reader's side, builds the same message.
    v1::HeadEyeFrame converted;
    wire::FrameToProto(frame, &converted);
    EXPECT_EQ(converted.SerializeAsString(), bytes);
  }
}

TEST(FrameEncoderTest, AllZeroFrameIsTheEmptyMessageButItsPhases) {
  Frame frame;  // Index 0, every number +0.0, LATENCY phases.
  v1::HeadEyeFrame want;
  want.set_eye_phase(v1::EYE_PHASE_LATENCY);
  want.set_head_phase(v1::HEAD_PHASE_LATENCY);
  EXPECT_EQ(Encode(frame), want.SerializeAsString());
  EXPECT_EQ(Encode(frame).size(), 4u);
}

TEST(FrameEncoderTest, ChunksAreProtobufsSerializationOfTheReflectiveChunk) {
  std::mt19937_64 rng(3);
  for (size_t count : {size_t{0}, size_t{1}, size_t{2}, size_t{7}, size_t{256},
                       size_t{4096}}) {
    SCOPED_TRACE(count);
    v1::FrameChunk want;
    std::vector<Frame> frames;
    for (size_t i = 0; i < count; ++i) {
      v1::HeadEyeFrame* message = want.add_frames();
      FillByReflection(rng, /*nonzero=*/i % 2 == 0, message);
      frames.push_back(FrameOf(*message));
    }
    const std::string expected = want.SerializeAsString();
    const size_t bound = wire::MaxFrameChunkBytes(count);
    ASSERT_LE(expected.size(), bound);
    std::string buffer(bound + 16, '\x5a');
    const size_t written = wire::EncodeFrameChunk(frames, buffer.data());
    ASSERT_EQ(written, expected.size());
    EXPECT_EQ(buffer.substr(0, written), expected);
    // Nothing past the bound is touched.
    EXPECT_EQ(buffer.substr(bound), std::string(16, '\x5a'));
    std::string appended = "prefix";
    wire::AppendFrameChunkBytes(frames, &appended);
    EXPECT_EQ(appended, "prefix" + expected);
    v1::FrameChunk converted;
    wire::FramesToChunk(frames, &converted);
    EXPECT_EQ(converted.SerializeAsString(), expected);
  }
}

// The bound holds for the largest frame there is: every field sent, the
// varints at their longest.
TEST(FrameEncoderTest, WidestFrameStaysInsideTheBound) {
  Frame widest;
  widest.index = 0xFFFFFFFFu;
  widest.target_index = 0xFFFFFFFFu;
  widest.eye_phase = EyePhase::kFixation;
  widest.head_phase = HeadPhase::kHold;
  for (double* v :
       {&widest.time_s, &widest.head_yaw_deg, &widest.eye_yaw_deg,
        &widest.gaze_yaw_deg, &widest.head_pitch_deg, &widest.eye_pitch_deg,
        &widest.gaze_pitch_deg, &widest.eyelid_closure}) {
    *v = -1.0e300;
  }
  v1::HeadEyeFrame message;
  wire::FrameToProto(widest, &message);
  EXPECT_LE(message.ByteSizeLong(), wire::kMaxFrameBytes);
  std::string buffer(wire::kMaxFrameBytes + 16, '\x5a');
  const size_t written = wire::EncodeFrame(widest, buffer.data());
  ASSERT_EQ(written, message.ByteSizeLong());
  EXPECT_EQ(buffer.substr(0, written), message.SerializeAsString());
  EXPECT_EQ(buffer.substr(wire::kMaxFrameBytes), std::string(16, '\x5a'));
}

}  // namespace
}  // namespace headeye
