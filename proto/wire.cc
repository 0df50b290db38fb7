// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0

#include "proto/wire.h"

#include <cmath>
#include <cstring>

#include "absl/strings/cord.h"
#include "absl/strings/str_cat.h"

namespace headeye::wire {
namespace {

absl::Status WithField(absl::Status status, const std::string& field) {
  status.SetPayload(kFieldPayloadUrl, absl::Cord(field));
  return status;
}

void PartToProto(const PartPlan& part, bool with_shape, v1::PlanPart* proto) {
  proto->set_start_s(part.start_s);
  proto->set_duration_s(part.duration_s);
  proto->set_end_s(part.end_s);
  proto->set_amplitude_deg(part.amplitude_deg);
  if (with_shape) {
    proto->mutable_shape()->set_a(part.shape.a);
    proto->mutable_shape()->set_b(part.shape.b);
  }
}

PartPlan PartFromProto(const v1::PlanPart& proto) {
  PartPlan part;
  part.start_s = proto.start_s();
  part.duration_s = proto.duration_s();
  part.end_s = proto.end_s();
  part.amplitude_deg = proto.amplitude_deg();
  // Latency parts carry no shape; the model's default stands for them.
  if (proto.has_shape()) {
    part.shape.a = proto.shape().a();
    part.shape.b = proto.shape().b();
  }
  return part;
}

// The plan's parameters and the proto's, field by field. Spelled out rather
// than looped over arrays of member pointers: UndefinedBehaviorSanitizer
// (GCC 12) reports an out-of-bounds index on such a loop over a variable
// template's array, and eight plain assignments leave nothing to misread.
void ParametersToProto(const ParameterSet<double>& p,
                       v1::ModelParameters* proto) {
  proto->set_eye_latency_frames(p.eye_latency);
  proto->set_eye_saccade_duration_frames(p.eye_saccade_duration);
  proto->set_eye_vor_duration_frames(p.eye_vor_duration);
  proto->set_eye_saccade_angle_deg(p.eye_saccade_angle);
  proto->set_eye_vor_angle_deg(p.eye_vor_angle);
  proto->set_head_latency_frames(p.head_latency);
  proto->set_head_movement_duration_frames(p.head_movement_duration);
  proto->set_head_movement_angle_deg(p.head_movement_angle);
}

ParameterSet<double> ParametersFromProto(const v1::ModelParameters& proto) {
  ParameterSet<double> p;
  p.eye_latency = proto.eye_latency_frames();
  p.eye_saccade_duration = proto.eye_saccade_duration_frames();
  p.eye_vor_duration = proto.eye_vor_duration_frames();
  p.eye_saccade_angle = proto.eye_saccade_angle_deg();
  p.eye_vor_angle = proto.eye_vor_angle_deg();
  p.head_latency = proto.head_latency_frames();
  p.head_movement_duration = proto.head_movement_duration_frames();
  p.head_movement_angle = proto.head_movement_angle_deg();
  return p;
}

}  // namespace

SynthesisMode ModeFromProto(int proto_mode) {
  switch (proto_mode) {
    case v1::SYNTHESIS_MODE_UNSPECIFIED:
    case v1::SYNTHESIS_MODE_GAZE_LOCKED:
      return SynthesisMode::kGazeLocked;
    case v1::SYNTHESIS_MODE_PAPER:
      return SynthesisMode::kPaper;
    case v1::SYNTHESIS_MODE_NATURAL:
      return SynthesisMode::kNatural;
  }
  // No proto value is left that names a mode, whatever numbers the model's
  // enumerators have; the model refuses the number it gets (a scoped enum
  // holds any int).
  return static_cast<SynthesisMode>(proto_mode);
}

absl::Status ModeError(int proto_mode) {
  return WithField(
      absl::InvalidArgumentError(absl::StrCat(
          "mode must be SYNTHESIS_MODE_UNSPECIFIED (0, served as GAZE_LOCKED), "
          "SYNTHESIS_MODE_GAZE_LOCKED (1), SYNTHESIS_MODE_PAPER (2) or "
          "SYNTHESIS_MODE_NATURAL (3); got ",
          proto_mode)),
      kModeField);
}

absl::Status InWireTerms(absl::Status status, int proto_mode) {
  if (!status.ok() && InvalidField(status) == kModeField) {
    return ModeError(proto_mode);
  }
  return status;
}

v1::SynthesisMode ModeToProto(SynthesisMode mode) {
  switch (mode) {
    case SynthesisMode::kPaper:
      return v1::SYNTHESIS_MODE_PAPER;
    case SynthesisMode::kNatural:
      return v1::SYNTHESIS_MODE_NATURAL;
    case SynthesisMode::kGazeLocked:
      break;
  }
  return v1::SYNTHESIS_MODE_GAZE_LOCKED;
}

GazeRequest ToModel(const v1::GazeRequest& proto) {
  GazeRequest request;
  request.angle_deg = proto.angle_deg();
  request.display_time_s = proto.display_time_s();
  request.fps = proto.fps();
  request.mode = ModeFromProto(proto.mode());
  return request;
}

absl::StatusOr<GazeRequest> RequestFromProto(const v1::GazeRequest& proto) {
  GazeRequest request = ToModel(proto);
  if (absl::Status s = ValidateGazeRequest(request); !s.ok()) {
    return InWireTerms(std::move(s), proto.mode());
  }
  return request;
}

v1::GazeRequest RequestToProto(const GazeRequest& request,
                               uint32_t start_frame) {
  v1::GazeRequest proto;
  proto.set_angle_deg(request.angle_deg);
  proto.set_display_time_s(request.display_time_s);
  proto.set_fps(request.fps);
  proto.set_mode(ModeToProto(request.mode));
  proto.set_start_frame(start_frame);
  return proto;
}

v1::GazeRequest RequestToProto(const GazeRequest& request, uint32_t start_frame,
                               const std::string& model) {
  v1::GazeRequest proto = RequestToProto(request, start_frame);
  proto.set_model(model);
  return proto;
}

std::string ModelFromProto(const v1::GazeRequest& proto) {
  return proto.model().empty() ? std::string(kBuiltinModelName) : proto.model();
}

void FrameToProto(const Frame& frame, v1::HeadEyeFrame* proto) {
  proto->set_index(frame.index);
  proto->set_time_s(frame.time_s);
  proto->set_head_yaw_deg(frame.head_yaw_deg);
  proto->set_eye_yaw_deg(frame.eye_yaw_deg);
  proto->set_gaze_yaw_deg(frame.gaze_yaw_deg);
  proto->set_eye_phase(EyePhaseToProto(frame.eye_phase));
  proto->set_head_phase(HeadPhaseToProto(frame.head_phase));
  proto->set_head_pitch_deg(frame.head_pitch_deg);
  proto->set_eye_pitch_deg(frame.eye_pitch_deg);
  proto->set_gaze_pitch_deg(frame.gaze_pitch_deg);
  proto->set_eyelid_closure(frame.eyelid_closure);
  proto->set_target_index(frame.target_index);
  proto->set_left_eye_yaw_deg(frame.left_eye_yaw_deg);
  proto->set_right_eye_yaw_deg(frame.right_eye_yaw_deg);
  proto->set_left_eye_pitch_deg(frame.left_eye_pitch_deg);
  proto->set_right_eye_pitch_deg(frame.right_eye_pitch_deg);
  proto->set_target_yaw_deg(frame.target_yaw_deg);
  proto->set_target_pitch_deg(frame.target_pitch_deg);
  proto->set_fixation_distance_m(frame.fixation_distance_m);
  proto->set_upper_lid_deg(frame.upper_lid_deg);
}

absl::StatusOr<Frame> FrameFromProto(const v1::HeadEyeFrame& proto) {
  Frame frame;
  frame.index = proto.index();
  frame.time_s = proto.time_s();
  frame.head_yaw_deg = proto.head_yaw_deg();
  frame.eye_yaw_deg = proto.eye_yaw_deg();
  frame.gaze_yaw_deg = proto.gaze_yaw_deg();
  frame.head_pitch_deg = proto.head_pitch_deg();
  frame.eye_pitch_deg = proto.eye_pitch_deg();
  frame.gaze_pitch_deg = proto.gaze_pitch_deg();
  frame.eyelid_closure = proto.eyelid_closure();
  frame.target_index = proto.target_index();
  frame.left_eye_yaw_deg = proto.left_eye_yaw_deg();
  frame.right_eye_yaw_deg = proto.right_eye_yaw_deg();
  frame.left_eye_pitch_deg = proto.left_eye_pitch_deg();
  frame.right_eye_pitch_deg = proto.right_eye_pitch_deg();
  frame.target_yaw_deg = proto.target_yaw_deg();
  frame.target_pitch_deg = proto.target_pitch_deg();
  frame.fixation_distance_m = proto.fixation_distance_m();
  frame.upper_lid_deg = proto.upper_lid_deg();
  switch (proto.eye_phase()) {
    case v1::EYE_PHASE_LATENCY:
      frame.eye_phase = EyePhase::kLatency;
      break;
    case v1::EYE_PHASE_SACCADE:
      frame.eye_phase = EyePhase::kSaccade;
      break;
    case v1::EYE_PHASE_VOR:
      frame.eye_phase = EyePhase::kVor;
      break;
    case v1::EYE_PHASE_FIXATION:
      frame.eye_phase = EyePhase::kFixation;
      break;
    default:
      return absl::DataLossError(
          absl::StrCat("frame ", proto.index(), ": eye_phase ",
                       static_cast<int>(proto.eye_phase()),
                       " is not a phase (expected 1..4)"));
  }
  switch (proto.head_phase()) {
    case v1::HEAD_PHASE_LATENCY:
      frame.head_phase = HeadPhase::kLatency;
      break;
    case v1::HEAD_PHASE_MOVEMENT:
      frame.head_phase = HeadPhase::kMovement;
      break;
    case v1::HEAD_PHASE_HOLD:
      frame.head_phase = HeadPhase::kHold;
      break;
    default:
      return absl::DataLossError(
          absl::StrCat("frame ", proto.index(), ": head_phase ",
                       static_cast<int>(proto.head_phase()),
                       " is not a phase (expected 1..3)"));
  }
  return frame;
}

namespace {

Vec3 ToModel(const v1::Vec3& proto) {
  return {proto.x_m(), proto.y_m(), proto.z_m()};
}

void Vec3ToProto(const Vec3& v, v1::Vec3* proto) {
  proto->set_x_m(v.x_m);
  proto->set_y_m(v.y_m);
  proto->set_z_m(v.z_m);
}

}  // namespace

GazeScript ToModel(const v1::GazeScript& proto) {
  GazeScript script;
  script.targets.reserve(proto.targets_size());
  for (const v1::GazeTarget& t : proto.targets()) {
    GazeTarget target;
    target.onset_s = t.onset_s();
    target.yaw_deg = t.yaw_deg();
    target.pitch_deg = t.pitch_deg();
    target.display_time_s = t.display_time_s();
    if (t.has_position()) target.position = ToModel(t.position());
    target.path.reserve(t.path_size());
    for (const v1::TargetKey& k : t.path()) {
      TargetKey key;
      key.time_s = k.time_s();
      key.yaw_deg = k.yaw_deg();
      key.pitch_deg = k.pitch_deg();
      if (k.has_position()) key.position = ToModel(k.position());
      target.path.push_back(key);
    }
    script.targets.push_back(std::move(target));
  }
  script.start.head_yaw_deg = proto.start().head_yaw_deg();
  script.start.head_pitch_deg = proto.start().head_pitch_deg();
  script.start.eye_yaw_deg = proto.start().eye_yaw_deg();
  script.start.eye_pitch_deg = proto.start().eye_pitch_deg();
  script.fps = proto.fps();
  script.mode = ModeFromProto(proto.mode());
  script.end_time_s = proto.end_time_s();
  script.blinks = proto.blinks();
  script.seed = proto.seed();
  script.rig.interocular_m = proto.rig().interocular_m();
  if (proto.rig().has_eye_midpoint()) {
    script.rig.eye_midpoint = ToModel(proto.rig().eye_midpoint());
  }
  const v1::Life& life = proto.life();
  script.life.microsaccades = life.microsaccades();
  script.life.lids_follow_gaze = life.lids_follow_gaze();
  script.life.blink_eye_dip = life.blink_eye_dip();
  script.life.corrective_saccades = life.corrective_saccades();
  script.life.variability = life.variability();
  script.blink_rate_per_min = proto.blink_rate_per_min();
  return script;
}

absl::StatusOr<GazeScript> ScriptFromProto(const v1::GazeScript& proto,
                                           const ModelTables& tables) {
  GazeScript script = ToModel(proto);
  if (absl::Status s = ValidateGazeScript(script, tables); !s.ok()) {
    return InWireTerms(std::move(s), proto.mode());
  }
  if (absl::Status s = CheckFramesPerChunk(proto.frames_per_chunk()); !s.ok()) {
    return s;
  }
  return script;
}

v1::GazeScript ScriptToProto(const GazeScript& script, uint32_t start_frame,
                             uint32_t frames_per_chunk,
                             const std::string& model) {
  v1::GazeScript proto;
  for (const GazeTarget& t : script.targets) {
    v1::GazeTarget* target = proto.add_targets();
    target->set_onset_s(t.onset_s);
    target->set_yaw_deg(t.yaw_deg);
    target->set_pitch_deg(t.pitch_deg);
    target->set_display_time_s(t.display_time_s);
    if (t.position) Vec3ToProto(*t.position, target->mutable_position());
    for (const TargetKey& k : t.path) {
      v1::TargetKey* key = target->add_path();
      key->set_time_s(k.time_s);
      key->set_yaw_deg(k.yaw_deg);
      key->set_pitch_deg(k.pitch_deg);
      if (k.position) Vec3ToProto(*k.position, key->mutable_position());
    }
  }
  v1::GazePose* start = proto.mutable_start();
  start->set_head_yaw_deg(script.start.head_yaw_deg);
  start->set_head_pitch_deg(script.start.head_pitch_deg);
  start->set_eye_yaw_deg(script.start.eye_yaw_deg);
  start->set_eye_pitch_deg(script.start.eye_pitch_deg);
  proto.set_fps(script.fps);
  proto.set_mode(ModeToProto(script.mode));
  proto.set_end_time_s(script.end_time_s);
  proto.set_start_frame(start_frame);
  proto.set_model(model);
  proto.set_blinks(script.blinks);
  proto.set_seed(script.seed);
  proto.set_frames_per_chunk(frames_per_chunk);
  if (script.rig.interocular_m != 0.0 || script.rig.eye_midpoint) {
    v1::Rig* rig = proto.mutable_rig();
    rig->set_interocular_m(script.rig.interocular_m);
    if (script.rig.eye_midpoint) {
      Vec3ToProto(*script.rig.eye_midpoint, rig->mutable_eye_midpoint());
    }
  }
  const Life& life = script.life;
  if (life.microsaccades || life.lids_follow_gaze || life.blink_eye_dip ||
      life.corrective_saccades || life.variability) {
    v1::Life* out = proto.mutable_life();
    out->set_microsaccades(life.microsaccades);
    out->set_lids_follow_gaze(life.lids_follow_gaze);
    out->set_blink_eye_dip(life.blink_eye_dip);
    out->set_corrective_saccades(life.corrective_saccades);
    out->set_variability(life.variability);
  }
  proto.set_blink_rate_per_min(script.blink_rate_per_min);
  return proto;
}

absl::Status CheckFramesPerChunk(uint32_t frames_per_chunk) {
  if (frames_per_chunk <= kMaxFramesPerChunk) return absl::OkStatus();
  return WithField(absl::InvalidArgumentError(absl::StrCat(
                       "frames_per_chunk must be 0 (the server's default) or "
                       "in [1, ",
                       kMaxFramesPerChunk, "]; got ", frames_per_chunk)),
                   kFramesPerChunkField);
}

void FramesToChunk(absl::Span<const Frame> frames, v1::FrameChunk* chunk) {
  chunk->clear_frames();
  chunk->mutable_frames()->Reserve(static_cast<int>(frames.size()));
  for (const Frame& frame : frames) FrameToProto(frame, chunk->add_frames());
}

void PlanToProto(const GazePlan& plan, v1::GazePlan* proto) {
  proto->set_mode(ModeToProto(plan.request.mode));
  proto->set_angle_deg(plan.request.angle_deg);
  proto->set_requested_display_time_s(plan.request.display_time_s);
  proto->set_model_display_time_s(plan.model_display_time_s);
  proto->set_display_time_clamped(plan.model_display_time_s !=
                                  plan.request.display_time_s);
  proto->set_fps(plan.request.fps);
  proto->set_frame_count(plan.frame_count);
  proto->set_end_time_s(plan.end_time_s);
  PartToProto(plan.eye_latency, false, proto->mutable_eye_latency());
  PartToProto(plan.eye_saccade, true, proto->mutable_eye_saccade());
  PartToProto(plan.eye_vor, true, proto->mutable_eye_vor());
  PartToProto(plan.head_latency, false, proto->mutable_head_latency());
  PartToProto(plan.head_movement, true, proto->mutable_head_movement());
  proto->set_eye_paper_end_s(plan.eye_paper_end_s);
  proto->set_head_share(plan.head_share);
  proto->set_oculomotor_range_deg(plan.oculomotor_range_deg);
  ParametersToProto(plan.parameters, proto->mutable_parameters());
  proto->set_table_fps(plan.table_fps);
  if (plan.request.mode == SynthesisMode::kNatural) {
    const NaturalPlan& n = plan.natural;
    v1::NaturalProfile* natural = proto->mutable_natural();
    PartToProto(n.desired_gaze, false, natural->mutable_desired_gaze());
    natural->set_saccade_skew(n.saccade_skew);
    natural->set_desired_gaze_peak_velocity_deg_s(
        n.desired_gaze_peak_velocity_deg_s);
    natural->set_head_peak_velocity_deg_s(n.head_peak_velocity_deg_s);
    natural->set_soft_limit_width_deg(n.soft_limit_width_deg);
    natural->set_soft_limit_release_deg(n.soft_limit_release_deg);
    natural->set_final_gaze_deg(n.final_gaze_deg);
  }
}

absl::StatusOr<GazePlan> PlanFromProto(const v1::GazePlan& proto) {
  GazePlan plan;
  switch (proto.mode()) {
    case v1::SYNTHESIS_MODE_GAZE_LOCKED:
      plan.request.mode = SynthesisMode::kGazeLocked;
      break;
    case v1::SYNTHESIS_MODE_PAPER:
      plan.request.mode = SynthesisMode::kPaper;
      break;
    case v1::SYNTHESIS_MODE_NATURAL:
      plan.request.mode = SynthesisMode::kNatural;
      break;
    default:
      return absl::DataLossError(absl::StrCat(
          "plan: mode ", static_cast<int>(proto.mode()),
          " is not a mode served (expected GAZE_LOCKED, PAPER or NATURAL)"));
  }
  plan.request.angle_deg = proto.angle_deg();
  plan.request.display_time_s = proto.requested_display_time_s();
  plan.request.fps = proto.fps();
  // Derived exactly as MakeGazePlan does (model-spec D2).
  plan.abs_angle_deg = std::fabs(plan.request.angle_deg) + 0.0;
  plan.sign = plan.request.angle_deg > 0
                  ? 1.0
                  : (plan.request.angle_deg < 0 ? -1.0 : 0.0);
  plan.model_display_time_s = proto.model_display_time_s();
  plan.parameters = ParametersFromProto(proto.parameters());
  plan.eye_latency = PartFromProto(proto.eye_latency());
  plan.eye_saccade = PartFromProto(proto.eye_saccade());
  plan.eye_vor = PartFromProto(proto.eye_vor());
  plan.head_latency = PartFromProto(proto.head_latency());
  plan.head_movement = PartFromProto(proto.head_movement());
  plan.eye_paper_end_s = proto.eye_paper_end_s();
  plan.head_share = proto.head_share();
  plan.oculomotor_range_deg = proto.oculomotor_range_deg();
  plan.table_fps = proto.table_fps();
  plan.end_time_s = proto.end_time_s();
  plan.frame_count = proto.frame_count();
  if (proto.has_natural()) {
    const v1::NaturalProfile& n = proto.natural();
    plan.natural.desired_gaze = PartFromProto(n.desired_gaze());
    plan.natural.saccade_skew = n.saccade_skew();
    plan.natural.desired_gaze_peak_velocity_deg_s =
        n.desired_gaze_peak_velocity_deg_s();
    plan.natural.head_peak_velocity_deg_s = n.head_peak_velocity_deg_s();
    plan.natural.soft_limit_width_deg = n.soft_limit_width_deg();
    plan.natural.soft_limit_release_deg = n.soft_limit_release_deg();
    plan.natural.final_gaze_deg = n.final_gaze_deg();
  }
  return plan;
}

grpc::Status ToGrpcStatus(const absl::Status& status) {
  if (status.ok()) return grpc::Status::OK;
  return grpc::Status(static_cast<grpc::StatusCode>(status.code()),
                      std::string(status.message()));
}

absl::Status FromGrpcStatus(
    const grpc::Status& status,
    const std::multimap<grpc::string_ref, grpc::string_ref>&
        trailing_metadata) {
  if (status.ok()) return absl::OkStatus();
  absl::Status result(static_cast<absl::StatusCode>(status.error_code()),
                      status.error_message());
  auto field = trailing_metadata.find(kFieldMetadataKey);
  if (field != trailing_metadata.end()) {
    result = WithField(std::move(result),
                       std::string(field->second.data(), field->second.size()));
  }
  return result;
}

}  // namespace headeye::wire
