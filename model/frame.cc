// Copyright 2026 The headeye Authors.

#include "headeye/model/frame.h"

#include <algorithm>
#include <cmath>

namespace headeye {
namespace {

constexpr double kHalfPi = 1.57079632679489661923;

// P(t; t0, d, a, b) of model-spec section 4: 0 before the part, g inside
// its half-open interval, 1 after (D7). A zero-length part never satisfies
// t < end_s once t >= start_s, so it is a step (D5) with no division by 0.
inline double Progress(const PartPlan& part, double t) {
  if (t < part.start_s) return 0.0;
  if (t < part.end_s) return Shape((t - part.start_s) / part.duration_s, part.shape);
  return 1.0;
}

}  // namespace

std::string_view EyePhaseName(EyePhase phase) {
  switch (phase) {
    case EyePhase::kLatency:
      return "LATENCY";
    case EyePhase::kSaccade:
      return "SACCADE";
    case EyePhase::kVor:
      return "VOR";
    case EyePhase::kFixation:
      return "FIXATION";
  }
  return "UNKNOWN";
}

std::string_view HeadPhaseName(HeadPhase phase) {
  switch (phase) {
    case HeadPhase::kLatency:
      return "LATENCY";
    case HeadPhase::kMovement:
      return "MOVEMENT";
    case HeadPhase::kHold:
      return "HOLD";
  }
  return "UNKNOWN";
}

double Shape(double u, const ShapeConstants& shape) {
  return std::exp(shape.a * (u - 1.0)) * std::pow(std::sin(kHalfPi * u), shape.b);
}

Frame EvaluateAt(const GazePlan& plan, double t) {
  Frame f;
  f.time_s = t;
  const double head = plan.head_movement.amplitude_deg * Progress(plan.head_movement, t);
  double eye;
  if (plan.request.mode == SynthesisMode::kPaper) {
    // E = s (theta^E_2 P_saccade - theta^E_3 P_vor); the VOR amplitude is
    // stored as -s theta^E_3, and multiplying by s = +-1 is exact.
    eye = plan.eye_saccade.amplitude_deg * Progress(plan.eye_saccade, t) +
          plan.eye_vor.amplitude_deg * Progress(plan.eye_vor, t);
  } else {
    // E = clamp(G* - H, -OMR, OMR), G* = s A P_saccade.
    const double desired_gaze =
        plan.eye_saccade.amplitude_deg * Progress(plan.eye_saccade, t);
    eye = std::clamp(desired_gaze - head, -plan.oculomotor_range_deg,
                     plan.oculomotor_range_deg);
  }
  // + 0.0 turns a -0 (from a zero amplitude times a negative) into 0.
  f.head_yaw_deg = head + 0.0;
  f.eye_yaw_deg = eye + 0.0;
  f.gaze_yaw_deg = head + eye + 0.0;

  if (t < plan.eye_saccade.start_s) {
    f.eye_phase = EyePhase::kLatency;
  } else if (t < plan.eye_saccade.end_s) {
    f.eye_phase = EyePhase::kSaccade;
  } else if (t < plan.eye_vor.end_s) {
    f.eye_phase = EyePhase::kVor;
  } else {
    f.eye_phase = EyePhase::kFixation;
  }
  if (t < plan.head_movement.start_s) {
    f.head_phase = HeadPhase::kLatency;
  } else if (t < plan.head_movement.end_s) {
    f.head_phase = HeadPhase::kMovement;
  } else {
    f.head_phase = HeadPhase::kHold;
  }
  return f;
}

Frame EvaluateFrame(const GazePlan& plan, uint32_t index) {
  // i / fps rather than i * (1 / fps): the spec's t_i, to the last bit.
  Frame f = EvaluateAt(plan, static_cast<double>(index) / plan.request.fps);
  f.index = index;
  return f;
}

void EvaluateFrames(const GazePlan& plan, uint32_t first, absl::Span<Frame> out) {
  for (size_t k = 0; k < out.size(); ++k) {
    out[k] = EvaluateFrame(plan, first + static_cast<uint32_t>(k));
  }
}

}  // namespace headeye
