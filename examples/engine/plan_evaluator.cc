// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// The reference plan evaluator: docs/model-spec.md sections 4 and 5 on the
// parts of a GazePlan.

#include "plan_evaluator.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace headeye::engine {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Where t lies relative to a part, and the part's progress there.
enum class Where { kBefore, kInside, kAfter };
struct Progress {
  Where where;
  double value;  // P(t) of model-spec section 4: 0, g(u) or 1.
};

// g(u; a, b) = e^(a (u - 1)) * sin(pi u / 2)^b (model-spec D4).
double ShapeAt(double u, const Shape& shape) {
  return std::exp(shape.a * (u - 1.0)) *
         std::pow(std::sin(kPi * u / 2.0), shape.b);
}

// The part is half-open (D7): t == end_s is already after it. A part with
// duration 0 has start_s == end_s, so no t is inside it and it is a step at
// start_s (D5), without a division by 0.
Progress ProgressAt(const Part& part, double t) {
  if (t < part.start_s) return {Where::kBefore, 0.0};
  if (t < part.end_s) {
    return {Where::kInside,
            ShapeAt((t - part.start_s) / part.duration_s, part.shape)};
  }
  return {Where::kAfter, 1.0};
}

std::string Number(double value) {
  std::ostringstream out;
  out.precision(17);
  out << value;
  return out.str();
}

bool Finite(double value) { return std::isfinite(value); }

// "" or the first problem of one part.
std::string CheckPart(const Part& part, const char* name, bool moving) {
  const std::string field = name;
  if (!Finite(part.start_s) || part.start_s < 0) {
    return field + ".start_s must be a finite number >= 0 seconds; got " +
           Number(part.start_s);
  }
  if (!Finite(part.duration_s) || part.duration_s < 0) {
    return field + ".duration_s must be a finite number >= 0 seconds; got " +
           Number(part.duration_s);
  }
  if (!Finite(part.end_s) || part.end_s < part.start_s) {
    return field + ".end_s must be a finite number >= start_s (" +
           Number(part.start_s) + ") seconds; got " + Number(part.end_s);
  }
  if (part.duration_s == 0 && part.end_s != part.start_s) {
    return field + ".end_s must equal start_s (" + Number(part.start_s) +
           ") for a part of duration 0; got " + Number(part.end_s);
  }
  if (!Finite(part.amplitude_deg)) {
    return field + ".amplitude_deg must be a finite number of degrees; got " +
           Number(part.amplitude_deg);
  }
  if (moving) {
    if (!Finite(part.shape.a)) {
      return field + ".shape.a must be a finite number; got " +
             Number(part.shape.a);
    }
    if (!Finite(part.shape.b) || part.shape.b <= 0) {
      return field + ".shape.b must be a finite number > 0; got " +
             Number(part.shape.b);
    }
  }
  return "";
}

}  // namespace

bool PlanModeFromName(std::string_view name, PlanMode* mode) {
  if (name == "SYNTHESIS_MODE_GAZE_LOCKED") {
    *mode = PlanMode::kGazeLocked;
    return true;
  }
  if (name == "SYNTHESIS_MODE_PAPER") {
    *mode = PlanMode::kPaper;
    return true;
  }
  return false;
}

bool PlanModeFromNumber(int number, PlanMode* mode) {
  switch (number) {
    case 1:
      *mode = PlanMode::kGazeLocked;
      return true;
    case 2:
      *mode = PlanMode::kPaper;
      return true;
    default:
      return false;
  }
}

std::string CheckPlan(const Plan& plan) {
  if (plan.mode != PlanMode::kGazeLocked && plan.mode != PlanMode::kPaper) {
    return "mode must be SYNTHESIS_MODE_GAZE_LOCKED or SYNTHESIS_MODE_PAPER";
  }
  if (!Finite(plan.fps) || plan.fps <= 0) {
    return "fps must be a finite number > 0 Hz; got " + Number(plan.fps);
  }
  if (plan.frame_count == 0) return "frame_count must be >= 1; got 0";
  if (!Finite(plan.end_time_s) || plan.end_time_s <= 0) {
    return "end_time_s must be a finite number > 0 seconds; got " +
           Number(plan.end_time_s);
  }
  const struct {
    const Part& part;
    const char* name;
    bool moving;
  } parts[] = {{plan.eye_latency, "eye_latency", false},
               {plan.eye_saccade, "eye_saccade", true},
               {plan.eye_vor, "eye_vor", true},
               {plan.head_latency, "head_latency", false},
               {plan.head_movement, "head_movement", true}};
  for (const auto& p : parts) {
    if (std::string why = CheckPart(p.part, p.name, p.moving); !why.empty()) {
      return why;
    }
  }
  if (plan.eye_vor.start_s < plan.eye_saccade.end_s) {
    return "eye_vor.start_s must be >= eye_saccade.end_s (" +
           Number(plan.eye_saccade.end_s) + ") seconds; got " +
           Number(plan.eye_vor.start_s);
  }
  if (!Finite(plan.head_share) || plan.head_share < 0 || plan.head_share > 1) {
    return "head_share must be a finite number in [0, 1]; got " +
           Number(plan.head_share);
  }
  if (plan.mode == PlanMode::kGazeLocked &&
      (!Finite(plan.oculomotor_range_deg) || plan.oculomotor_range_deg <= 0)) {
    return "oculomotor_range_deg must be a finite number > 0 degrees; got " +
           Number(plan.oculomotor_range_deg);
  }
  return "";
}

Pose Evaluate(const Plan& plan, double t) {
  const Progress head = ProgressAt(plan.head_movement, t);
  const Progress saccade = ProgressAt(plan.eye_saccade, t);
  const Progress vor = ProgressAt(plan.eye_vor, t);

  Pose pose;
  pose.head_yaw_deg = plan.head_movement.amplitude_deg * head.value;
  if (plan.mode == PlanMode::kPaper) {
    // Section 4: E = s theta^E_2 P_saccade - s theta^E_3 P_vor; the plan's
    // amplitudes carry the signs (eye_vor's is -s theta^E_3).
    pose.eye_yaw_deg = plan.eye_saccade.amplitude_deg * saccade.value +
                       plan.eye_vor.amplitude_deg * vor.value;
  } else {
    // Section 5: the desired gaze G* = s A P_saccade; the eye makes up the
    // difference to the head within the oculomotor range. min/max rather
    // than std::clamp, which is undefined for a range with lo > hi.
    const double desired_gaze = plan.eye_saccade.amplitude_deg * saccade.value;
    const double omr = plan.oculomotor_range_deg;
    pose.eye_yaw_deg =
        std::min(std::max(desired_gaze - pose.head_yaw_deg, -omr), omr);
  }
  pose.gaze_yaw_deg = pose.head_yaw_deg + pose.eye_yaw_deg;

  // Eye: LATENCY before the saccade, SACCADE inside it, VOR until the
  // plan's VOR part ends (PAPER: t_E4; GAZE_LOCKED: max(t_E3, t_H3)),
  // FIXATION after.
  if (saccade.where == Where::kBefore) {
    pose.eye_phase = EyePhase::kLatency;
  } else if (saccade.where == Where::kInside) {
    pose.eye_phase = EyePhase::kSaccade;
  } else if (t < plan.eye_vor.end_s) {
    pose.eye_phase = EyePhase::kVor;
  } else {
    pose.eye_phase = EyePhase::kFixation;
  }
  pose.head_phase = head.where == Where::kBefore   ? HeadPhase::kLatency
                    : head.where == Where::kInside ? HeadPhase::kMovement
                                                   : HeadPhase::kHold;
  return pose;
}

Pose EvaluateFrame(const Plan& plan, uint32_t index) {
  // index / fps, not index * (1 / fps): the frame times of model-spec D6
  // to the last bit, so frames on a part's boundary fall on the same side
  // as the server's.
  return Evaluate(plan, static_cast<double>(index) / plan.fps);
}

}  // namespace headeye::engine
