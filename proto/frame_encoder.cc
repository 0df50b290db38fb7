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

// Tags of fields 1..15 are one byte, of 16..2047 two.
inline char* PutTag(int field, int wire_type, char* p) {
  return PutVarint(static_cast<uint64_t>((field << 3) | wire_type), p);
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
template <int kField>
inline char* PutDouble(double value, char* p) {
  static_assert(kField > 0 && kField < 2048);
  constexpr uint32_t kTag = (kField << 3) | kWireFixed64;
  constexpr int kTagBytes = kTag < 0x80 ? 1 : 2;
  uint64_t bits;
  std::memcpy(&bits, &value, sizeof bits);
  if constexpr (kTagBytes == 1) {
    p[0] = static_cast<char>(kTag);
  } else {
    p[0] = static_cast<char>(kTag | 0x80);
    p[1] = static_cast<char>(kTag >> 7);
  }
  PutFixed64(bits, p + kTagBytes);
  return p + (bits != 0 ? kTagBytes + 8 : 0);
}

// A HeadEyeFrame's fields, in number order.
inline char* PutFrame(const Frame& f, char* p) {
  p = PutUint(1, f.index, p);
  p = PutDouble<2>(f.time_s, p);
  p = PutDouble<3>(f.head_yaw_deg, p);
  p = PutDouble<4>(f.eye_yaw_deg, p);
  p = PutDouble<5>(f.gaze_yaw_deg, p);
  p = PutUint(6, static_cast<uint64_t>(EyePhaseToProto(f.eye_phase)), p);
  p = PutUint(7, static_cast<uint64_t>(HeadPhaseToProto(f.head_phase)), p);
  p = PutDouble<8>(f.head_pitch_deg, p);
  p = PutDouble<9>(f.eye_pitch_deg, p);
  p = PutDouble<10>(f.gaze_pitch_deg, p);
  p = PutDouble<11>(f.eyelid_closure, p);
  p = PutUint(12, f.target_index, p);
  p = PutDouble<13>(f.left_eye_yaw_deg, p);
  p = PutDouble<14>(f.right_eye_yaw_deg, p);
  p = PutDouble<15>(f.left_eye_pitch_deg, p);
  p = PutDouble<16>(f.right_eye_pitch_deg, p);
  p = PutDouble<17>(f.target_yaw_deg, p);
  p = PutDouble<18>(f.target_pitch_deg, p);
  p = PutDouble<19>(f.fixation_distance_m, p);
  p = PutDouble<20>(f.upper_lid_deg, p);
  return p;
}

// Each frame in a chunk: its tag, a two-byte length (a frame is < 16384
// bytes), its fields.
static_assert(kMaxFrameBytes < 16384);
constexpr size_t kMaxChunkEntryBytes = 3 + kMaxFrameBytes;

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
    // The length is written after the fields, in one byte when it fits
    // (moving the fields back by one) and in two otherwise.
    char* const body = p + 2;
    char* const end = PutFrame(frame, body);
    const size_t length = static_cast<size_t>(end - body);
    if (length < 0x80) {
      p[0] = static_cast<char>(length);
      std::memmove(p + 1, body, length);
      p += 1 + length;
    } else {
      p[0] = static_cast<char>(length | 0x80);
      p[1] = static_cast<char>(length >> 7);
      p = end;
    }
  }
  return static_cast<size_t>(p - out);
}

void AppendFrameChunkBytes(absl::Span<const Frame> frames, std::string* out) {
  const size_t at = out->size();
  out->resize(at + MaxFrameChunkBytes(frames.size()));
  out->resize(at + EncodeFrameChunk(frames, out->data() + at));
}

}  // namespace headeye::wire
