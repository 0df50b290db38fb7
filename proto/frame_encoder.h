// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// The server's hand-written encoder of frames: the bytes protobuf would
// produce for a HeadEyeFrame (Synthesize's message) or a FrameChunk
// (SynthesizeScript's), written straight from model Frames into a caller's
// buffer without building the messages, copying them or zero-filling the
// buffer first. The bytes equal protobuf's serialization of the messages
// FrameToProto / FramesToChunk (wire.h) build, byte for byte: fields in
// number order, proto3 defaults left out (a double only when its bits are
// not all zero, so -0.0 and every NaN are sent as they are). Its test walks
// headeye.v1's descriptor, so a field added to HeadEyeFrame and not here
// fails it.

#ifndef HEADEYE_PROTO_FRAME_ENCODER_H_
#define HEADEYE_PROTO_FRAME_ENCODER_H_

#include <cstddef>
#include <string>

#include "absl/types/span.h"
#include "headeye/model/frame.h"
#include "headeye/v1/headeye.pb.h"

namespace headeye::wire {

// The phases' wire values (never UNSPECIFIED).
v1::EyePhase EyePhaseToProto(EyePhase phase);
v1::HeadPhase HeadPhaseToProto(HeadPhase phase);

// The most bytes one encoded HeadEyeFrame takes: three varints of at most
// five bytes and two of one, with their one-byte tags, eleven doubles with
// one-byte tags (fields 2-15) and five with two-byte tags (16-20).
inline constexpr size_t kMaxFrameBytes = 3 * 6 + 2 * 2 + 11 * 9 + 5 * 10;

// The serialized HeadEyeFrame of `frame` into `out`, which must have room
// for kMaxFrameBytes; returns its length (at most that). Bytes of `out`
// past the length, up to the bound, may be overwritten (a field left out is
// still written, then not counted).
size_t EncodeFrame(const Frame& frame, char* out);

// The serialized FrameChunk of `frames` into `out`, which must have room for
// MaxFrameChunkBytes(frames.size()); returns its length, with the same
// proviso on the bytes past it. An empty span gives 0 bytes (an empty
// chunk).
size_t EncodeFrameChunk(absl::Span<const Frame> frames, char* out);

// An upper bound on the serialized FrameChunk of `frame_count` frames:
// kMaxFrameBytes and three bytes of tag and length a frame.
size_t MaxFrameChunkBytes(size_t frame_count);

// EncodeFrameChunk's bytes appended to `out`.
void AppendFrameChunkBytes(absl::Span<const Frame> frames, std::string* out);

}  // namespace headeye::wire

#endif  // HEADEYE_PROTO_FRAME_ENCODER_H_
