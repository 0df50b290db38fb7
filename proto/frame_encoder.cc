// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0

#include "proto/frame_encoder.h"

#include <cstdint>
#include <cstring>

namespace headeye::wire {
namespace {

// Protobuf's wire types.
constexpr int kWireVarint = 0;
constexpr int kWireFixed64 = 1;
constexpr int kWireLengthDelimited = 2;

inline char* PutVarint(uint64_t value, char* p) {
  while (value >= 0x80) {
    *p++ = static_cast<char>(value | 0x80);
    value >>= 7;
  }
  *p++ = static_cast<char>(value);
  return p;
}

// Tags of fields 1..15 are one byte.
inline char* PutTag(int field, int wire_type, char* p) {
  *p++ = static_cast<char>((field << 3) | wire_type);
  return p;
}

inline char* PutUint(int field, uint64_t value, char* p) {
  if (value == 0) return p;
  return PutVarint(value, PutTag(field, kWireVarint, p));
}

// A fixed64 is the value's 8 bytes little-endian, which on a little-endian
// machine is its memory: one 8-byte copy.
inline void PutFixed64(uint64_t bits, char* p) {
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
  std::memcpy(p, &bits, sizeof bits);
#else
  for (int i = 0; i < 8; ++i) p[i] = static_cast<char>(bits >> (8 * i));
#endif
}

// Written whether or not it is sent, and then kept only if its bits are
// not all zero (proto3 leaves out a default): no branch on the value, whose
// zeros (pitch in a yaw-only script, the lid between blinks) come and go
// unpredictably. The caller's buffer has room for all 9 bytes.
inline char* PutDouble(int field, double value, char* p) {
  uint64_t bits;
  std::memcpy(&bits, &value, sizeof bits);
  *p = static_cast<char>((field << 3) | kWireFixed64);
  PutFixed64(bits, p + 1);
  return p + (bits != 0 ? 9 : 0);
}

// A HeadEyeFrame's fields, in number order.
inline char* PutFrame(const Frame& f, char* p) {
  p = PutUint(1, f.index, p);
  p = PutDouble(2, f.time_s, p);
  p = PutDouble(3, f.head_yaw_deg, p);
  p = PutDouble(4, f.eye_yaw_deg, p);
  p = PutDouble(5, f.gaze_yaw_deg, p);
  p = PutUint(6, static_cast<uint64_t>(EyePhaseToProto(f.eye_phase)), p);
  p = PutUint(7, static_cast<uint64_t>(HeadPhaseToProto(f.head_phase)), p);
  p = PutDouble(8, f.head_pitch_deg, p);
  p = PutDouble(9, f.eye_pitch_deg, p);
  p = PutDouble(10, f.gaze_pitch_deg, p);
  p = PutDouble(11, f.eyelid_closure, p);
  p = PutUint(12, f.target_index, p);
  return p;
}

// Each frame in a chunk: its tag, a one-byte length (a frame is < 128
// bytes), its fields.
static_assert(kMaxFrameBytes < 128);
constexpr size_t kMaxChunkEntryBytes = 2 + kMaxFrameBytes;

}  // namespace

v1::EyePhase EyePhaseToProto(EyePhase phase) {
  switch (phase) {
    case EyePhase::kLatency:
      return v1::EYE_PHASE_LATENCY;
    case EyePhase::kSaccade:
      return v1::EYE_PHASE_SACCADE;
    case EyePhase::kVor:
      return v1::EYE_PHASE_VOR;
    case EyePhase::kFixation:
      return v1::EYE_PHASE_FIXATION;
  }
  return v1::EYE_PHASE_UNSPECIFIED;
}

v1::HeadPhase HeadPhaseToProto(HeadPhase phase) {
  switch (phase) {
    case HeadPhase::kLatency:
      return v1::HEAD_PHASE_LATENCY;
    case HeadPhase::kMovement:
      return v1::HEAD_PHASE_MOVEMENT;
    case HeadPhase::kHold:
      return v1::HEAD_PHASE_HOLD;
  }
  return v1::HEAD_PHASE_UNSPECIFIED;
}

size_t EncodeFrame(const Frame& frame, char* out) {
  return static_cast<size_t>(PutFrame(frame, out) - out);
}

size_t MaxFrameChunkBytes(size_t frame_count) {
  return frame_count * kMaxChunkEntryBytes;
}

size_t EncodeFrameChunk(absl::Span<const Frame> frames, char* out) {
  char* p = out;
  for (const Frame& frame : frames) {
    p = PutTag(1, kWireLengthDelimited, p);
    char* const length = p++;
    char* const end = PutFrame(frame, p);
    *length = static_cast<char>(end - p);
    p = end;
  }
  return static_cast<size_t>(p - out);
}

void AppendFrameChunkBytes(absl::Span<const Frame> frames, std::string* out) {
  const size_t at = out->size();
  out->resize(at + MaxFrameChunkBytes(frames.size()));
  out->resize(at + EncodeFrameChunk(frames, out->data() + at));
}

}  // namespace headeye::wire
