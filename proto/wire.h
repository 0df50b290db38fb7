// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// headeye.v1 <-> model types. The server is proto -> model, call, model ->
// proto; the remote CLI is the reverse. Both go through these functions so
// that the two ends cannot disagree on a field, an enum value or a status.
// Every conversion is exact: doubles cross the wire bit for bit.

#ifndef HEADEYE_PROTO_WIRE_H_
#define HEADEYE_PROTO_WIRE_H_

#include <cstdint>
#include <map>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "grpcpp/support/status.h"
#include "grpcpp/support/string_ref.h"
#include "headeye/model/frame.h"
#include "headeye/model/plan.h"
#include "headeye/model/request.h"
#include "headeye/model/script.h"
#include "headeye/model/tables.h"
#include "headeye/v1/headeye.pb.h"

namespace headeye::wire {

// The trailing-metadata key under which the server names the request field
// a non-OK status is about ("angle_deg", "start_frame", ...), so that a
// client can point at its own input (the CLI names its flag) without
// parsing the message. Absent when the status is about no field.
inline constexpr char kFieldMetadataKey[] = "headeye-field";

// SynthesisMode both ways. UNSPECIFIED is served as GAZE_LOCKED (the
// contract); a number that is no SynthesisMode value is INVALID_ARGUMENT
// naming "mode".
absl::StatusOr<SynthesisMode> ModeFromProto(int proto_mode);
v1::SynthesisMode ModeToProto(SynthesisMode mode);

// The request a GazeRequest asks for, validated: INVALID_ARGUMENT naming
// the first bad field (angle_deg, display_time_s, fps, then mode) and its
// range, with the field as the status payload (request.h). start_frame is
// not part of the model request; see CheckStartFrame.
absl::StatusOr<GazeRequest> RequestFromProto(const v1::GazeRequest& proto);
// The wire request for `request` starting at `start_frame`.
v1::GazeRequest RequestToProto(const GazeRequest& request,
                               uint32_t start_frame);

// Frames both ways, every field (1-12; a single shift's pitch, eyelid and
// target fields are 0 and go out as proto3 defaults, so its wire bytes are
// unchanged). FrameFromProto rejects a phase that is UNSPECIFIED or unknown
// (DATA_LOSS: the server never sends one).
void FrameToProto(const Frame& frame, v1::HeadEyeFrame* proto);
absl::StatusOr<Frame> FrameFromProto(const v1::HeadEyeFrame& proto);

// The model a request names, both ways (GazeRequest.model, GazePlan.model).
// The model library knows nothing of model names, so they travel beside the
// model request: "" on the wire means the built-in kBuiltinModelName.
inline constexpr char kBuiltinModelName[] = "paper";
// The field a status about the model name carries (NOT_FOUND for a name
// the server has not loaded), as kFieldPayloadUrl and kFieldMetadataKey.
inline constexpr char kModelField[] = "model";
// RequestToProto with GazeRequest.model = `model` ("" = the built-in).
v1::GazeRequest RequestToProto(const GazeRequest& request, uint32_t start_frame,
                               const std::string& model);
// The model `proto` asks for: its model field, kBuiltinModelName when empty.
std::string ModelFromProto(const v1::GazeRequest& proto);

// Gaze scripts. frames_per_chunk is the server's: 0 means its default, else
// 1 .. kMaxFramesPerChunk; the model name is resolved by the server before
// the script is read (NOT_FOUND naming it otherwise).
inline constexpr uint32_t kMaxFramesPerChunk = 4096;
inline constexpr char kFramesPerChunkField[] = "frames_per_chunk";

// The script a GazeScript asks for, validated against `tables` (the
// model's OMR bounds the start pose): INVALID_ARGUMENT naming the first bad
// field path as ValidateGazeScript orders them (an unknown mode number is
// reported where the model checks the mode), then frames_per_chunk.
// start_frame and model are not part of the model's script.
absl::StatusOr<GazeScript> ScriptFromProto(const v1::GazeScript& proto,
                                           const ModelTables& tables);
// The wire script for `script` from `start_frame` in chunks of
// `frames_per_chunk` (0: the server's default) on `model` ("" = built-in).
v1::GazeScript ScriptToProto(const GazeScript& script, uint32_t start_frame,
                             uint32_t frames_per_chunk = 0,
                             const std::string& model = "");
// OK for 0 (the server's default) and 1 .. kMaxFramesPerChunk; otherwise
// INVALID_ARGUMENT naming frames_per_chunk.
absl::Status CheckFramesPerChunk(uint32_t frames_per_chunk);

// `frames` into `chunk` (cleared first), each through FrameToProto; the
// reader takes a chunk apart with FrameFromProto per frame.
void FramesToChunk(absl::Span<const Frame> frames, v1::FrameChunk* chunk);

// The serialized bytes of the FrameChunk FramesToChunk would build, equal
// to protobuf's serialization of it byte for byte (fields in number order,
// proto3 defaults left out: a double only when its bits are not all zero,
// so -0.0 is sent), appended to `out` without building the messages: what
// the server writes per chunk.
void AppendFrameChunkBytes(absl::Span<const Frame> frames, std::string* out);

// The same bytes written to `out`, which must have room for
// MaxFrameChunkBytes(frames.size()); returns the length of the bytes (at
// most that). Bytes of `out` between that length and the bound may be
// overwritten (a field left out is still written, then not counted). For a
// caller that owns the memory the bytes go to (the server encodes into a gRPC
// slice, with no copy and no zero fill).
size_t EncodeFrameChunk(absl::Span<const Frame> frames, char* out);

// An upper bound on the serialized FrameChunk of `frame_count` frames: 94
// bytes a frame.
size_t MaxFrameChunkBytes(size_t frame_count);

// Plans both ways. PlanFromProto gives back exactly the
// model's GazePlan (request, derived |angle| and sign included); it rejects
// a mode other than GAZE_LOCKED or PAPER (DATA_LOSS).
void PlanToProto(const GazePlan& plan, v1::GazePlan* proto);
absl::StatusOr<GazePlan> PlanFromProto(const v1::GazePlan& proto);

// The one mapping from the model's statuses to the wire's: same code (absl
// and gRPC share the canonical numbering), same message. The field payload
// travels separately, under kFieldMetadataKey.
grpc::Status ToGrpcStatus(const absl::Status& status);

// The reverse, for clients: the code and message, and the field payload
// from `trailing_metadata` (a ClientContext's GetServerTrailingMetadata())
// when the server sent one.
absl::Status FromGrpcStatus(
    const grpc::Status& status,
    const std::multimap<grpc::string_ref, grpc::string_ref>& trailing_metadata);

}  // namespace headeye::wire

#endif  // HEADEYE_PROTO_WIRE_H_
