// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// headeye.v1 <-> model types. The server is proto -> model, call, model ->
// proto; the remote CLI is the reverse. Both go through these functions so
// that the two ends cannot disagree on a field, an enum value or a status.
// Every conversion is exact: doubles cross the wire bit for bit.
//
// The conversions from proto to the model's requests (ToModel) are total
// and check nothing: the model checks a request once, when the clip that
// serves it is made against the tables of the model named (clip.h), and
// InWireTerms words its refusal as the wire's.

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
#include "proto/frame_encoder.h"

namespace headeye::wire {

// The trailing-metadata key under which the server names the request field
// a non-OK status is about ("angle_deg", "start_frame", ...), so that a
// client can point at its own input (the CLI names its flag) without
// parsing the message. Absent when the status is about no field.
inline constexpr char kFieldMetadataKey[] = "headeye-field";

// SynthesisMode both ways. UNSPECIFIED (0) is served as GAZE_LOCKED (the
// contract); GAZE_LOCKED, PAPER and NATURAL are the model's; any other
// number becomes a SynthesisMode value no mode has, which the model refuses
// naming "mode" when the clip is made (InWireTerms words it).
SynthesisMode ModeFromProto(int proto_mode);
v1::SynthesisMode ModeToProto(SynthesisMode mode);

// The wire's refusal of the mode number `proto_mode`: INVALID_ARGUMENT
// naming "mode", the values allowed and the one received.
absl::Status ModeError(int proto_mode);

// A refusal of the model's (Clip::Make, Clip::MakeShift, the validators) as
// the wire words it for a request whose mode field was `proto_mode`: a
// refused mode gets ModeError's message, which names the proto's values and
// the number sent; every other status is returned as it is.
absl::Status InWireTerms(absl::Status status, int proto_mode);

// The model request a GazeRequest asks for, field by field, unchecked
// (mode through ModeFromProto). start_frame and model are not part of it.
GazeRequest ToModel(const v1::GazeRequest& proto);

// ToModel checked as the model checks it (ValidateGazeRequest), in the
// wire's words: INVALID_ARGUMENT naming the first bad field (angle_deg,
// display_time_s, fps, then mode) and its range, with the field as the
// status payload (request.h). For clients that check before they send; the
// server checks once, when it makes the clip.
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

// The model script a GazeScript asks for, field by field, unchecked (mode
// through ModeFromProto). start_frame, model and frames_per_chunk are not
// part of it.
GazeScript ToModel(const v1::GazeScript& proto);

// ToModel checked against `tables` (the model's OMR bounds the start pose)
// in the wire's words: INVALID_ARGUMENT naming the first bad field path as
// ValidateGazeScript orders them (an unknown mode number where the model
// checks the mode), then frames_per_chunk. For clients that check before
// they send; the server checks once, when it makes the clip.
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

// The hand-written encoder of the bytes FrameToProto and FramesToChunk's
// messages serialize to is proto/frame_encoder.h (included above).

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
