// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0

#include "headeye/model/frame.h"

#include <algorithm>
#include <cmath>

#include "model/internal/check.h"
#include "model/internal/natural.h"

namespace headeye {
namespace {

constexpr double kHalfPi = 1.57079632679489661923;

// g(u; a, b) = e^(a (u - 1)) sin(pi u / 2)^b of model-spec D4, computed as
// e^(a (u - 1) + b ln sin(pi u / 2)): one exp and one log instead of an exp
// and a pow (which is an exp and a log inside), about a third less time per
// moving part. The two agree to a few ulp of g (|g| <= 1.01), far below the
// contract's 1e-6 degrees. At u = 0, ln 0 = -inf and e^-inf = 0 = g(0); at
// u = 1, ln 1 = 0 and g = e^0 = 1 exactly. Shape() is the public spelling.
inline double ShapeOf(double u, double a, double b) {
  return std::exp(a * (u - 1.0) + b * std::log(std::sin(kHalfPi * u)));
}

// Where t lies relative to a part, and P(t; t0, d, a, b) of model-spec
// section 4 there: 0 before the part, g inside its half-open interval, 1
// after (D7). A zero-length part never satisfies t < end_s once
// t >= start_s, so it is a step (D5) with no division by 0. `where` is 0
// before, 1 inside, 2 after: the head's phase directly, and the eye's phase
// by part.
struct Located {
  double progress;
  int where;
};
inline Located Locate(const PartPlan& part, double t) {
  if (t < part.start_s) return {0.0, 0};
  if (t < part.end_s) {
    return {ShapeOf((t - part.start_s) / part.duration_s, part.shape.a,
                    part.shape.b),
            1};
  }
  return {1.0, 2};
}

// NATURAL (docs/model.md, "NATURAL"): head H = r A mj, desired gaze
// G* = A p(u; S), eye E = SoftLimit(G* - H, OMR, w), all as magnitudes and
// then given the target's sign, so X and -X are negated to the bit. Eye
// phases: LATENCY before t_E2, SACCADE until the gaze lands (t_land, the end
// of eye_saccade), VOR while the head still turns, FIXATION after.
__attribute__((always_inline)) inline void EvaluateNatural(const GazePlan& plan,
                                                           double t, Frame* f) {
  const internal::NaturalState st = internal::NaturalStateAt(plan, t);
  const double eye = internal::NaturalEye(plan, st);
  // + 0.0 turns a -0 (s = -1 times a zero magnitude) into 0.
  f->head_yaw_deg = plan.sign * st.head + 0.0;
  f->eye_yaw_deg = plan.sign * eye + 0.0;
  f->gaze_yaw_deg = f->head_yaw_deg + f->eye_yaw_deg + 0.0;
  f->eye_phase = t < plan.eye_saccade.start_s ? EyePhase::kLatency
                 : t < plan.eye_saccade.end_s ? EyePhase::kSaccade
                 : t < plan.eye_vor.end_s     ? EyePhase::kVor
                                              : EyePhase::kFixation;
  f->head_phase = st.head_where == 0   ? HeadPhase::kLatency
                  : st.head_where == 1 ? HeadPhase::kMovement
                                       : HeadPhase::kHold;
}

// PAPER and GAZE_LOCKED at time t. Each part is located once; its
// comparisons give both its value and the phase.
template <SynthesisMode kMode>
__attribute__((always_inline)) inline void EvaluateShapes(const GazePlan& plan,
                                                          double t, Frame* f) {
  const Located head_part = Locate(plan.head_movement, t);
  const Located saccade = Locate(plan.eye_saccade, t);
  const double head = plan.head_movement.amplitude_deg * head_part.progress;
  double eye;
  if constexpr (kMode == SynthesisMode::kPaper) {
    // E = s (theta^E_2 P_saccade - theta^E_3 P_vor); the VOR amplitude is
    // stored as -s theta^E_3, and multiplying by s = +-1 is exact.
    const Located vor = Locate(plan.eye_vor, t);
    eye = plan.eye_saccade.amplitude_deg * saccade.progress +
          plan.eye_vor.amplitude_deg * vor.progress;
  } else {
    // E = clamp(G* - H, -OMR, OMR), G* = s A P_saccade.
    const double desired_gaze =
        plan.eye_saccade.amplitude_deg * saccade.progress;
    eye = std::clamp(desired_gaze - head, -plan.oculomotor_range_deg,
                     plan.oculomotor_range_deg);
  }
  // + 0.0 turns a -0 (from a zero amplitude times a negative) into 0.
  f->head_yaw_deg = head + 0.0;
  f->eye_yaw_deg = eye + 0.0;
  f->gaze_yaw_deg = head + eye + 0.0;

  // LATENCY before t_E2, SACCADE in [t_E2, t_E3), VOR in [t_E3, end of the
  // mode's VOR part), FIXATION after; the VOR part starts at t_E3.
  if (saccade.where < 2) {
    f->eye_phase = saccade.where == 0 ? EyePhase::kLatency : EyePhase::kSaccade;
  } else {
    f->eye_phase =
        t < plan.eye_vor.end_s ? EyePhase::kVor : EyePhase::kFixation;
  }
  f->head_phase = head_part.where == 0   ? HeadPhase::kLatency
                  : head_part.where == 1 ? HeadPhase::kMovement
                                         : HeadPhase::kHold;
}

// One mode's frame at time t: the same arithmetic whether the mode is known
// at compile time (EvaluateFrames' loops) or chosen at run time (Evaluate),
// so both give the same bits.
template <SynthesisMode kMode>
__attribute__((always_inline)) inline void EvaluateMode(const GazePlan& plan,
                                                        double t, Frame* f) {
  f->time_s = t;
  if constexpr (kMode == SynthesisMode::kNatural) {
    EvaluateNatural(plan, t, f);
  } else {
    EvaluateShapes<kMode>(plan, t, f);
  }
  // A single shift's target is at infinity: both eyes turn alike.
  f->left_eye_yaw_deg = f->eye_yaw_deg;
  f->right_eye_yaw_deg = f->eye_yaw_deg;
  f->target_yaw_deg = plan.request.angle_deg + 0.0;
}

// The body of EvaluateAt and EvaluateFrame, inlined into both so that a
// frame costs one call.
__attribute__((always_inline)) inline void Evaluate(const GazePlan& plan,
                                                    double t, Frame* f) {
  switch (plan.request.mode) {
    case SynthesisMode::kNatural:
      return EvaluateMode<SynthesisMode::kNatural>(plan, t, f);
    case SynthesisMode::kPaper:
      return EvaluateMode<SynthesisMode::kPaper>(plan, t, f);
    case SynthesisMode::kGazeLocked:
      break;
  }
  EvaluateMode<SynthesisMode::kGazeLocked>(plan, t, f);
}

// Frames [first, first + count) of one mode into out. The mode is chosen
// once per call rather than per frame, and `out` is declared not to alias
// the plan, so the plan's numbers stay in registers across the loop instead
// of being reloaded after every frame's stores (what makes a batch cheaper
// per frame than EvaluateFrame, which pays a call and those reloads).
template <SynthesisMode kMode>
void EvaluateRange(const GazePlan& plan, uint32_t first, size_t count,
                   Frame* __restrict out) {
  const double fps = plan.request.fps;
  for (size_t k = 0; k < count; ++k) {
    const uint32_t index = first + static_cast<uint32_t>(k);
    Frame& f = out[k];
    f = Frame();
    f.index = index;
    EvaluateMode<kMode>(plan, static_cast<double>(index) / fps, &f);
  }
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
  return ShapeOf(u, shape.a, shape.b);
}

Frame EvaluateAt(const GazePlan& plan, double t) {
  Frame f;
  Evaluate(plan, t, &f);
  return f;
}

Frame EvaluateFrame(const GazePlan& plan, uint32_t index) {
  HEADEYE_CHECK(index < plan.frame_count);
  Frame f;
  f.index = index;
  // i / fps rather than i * (1 / fps): the spec's t_i, to the last bit.
  Evaluate(plan, static_cast<double>(index) / plan.request.fps, &f);
  return f;
}

void EvaluateFrames(const GazePlan& plan, uint32_t first,
                    absl::Span<Frame> out) {
  HEADEYE_CHECK(first <= plan.frame_count &&
                out.size() <= plan.frame_count - first);
  // The loops read the plan through a pointer declared not to alias `out`.
  HEADEYE_CHECK(out.empty() ||
                reinterpret_cast<const char*>(out.data() + out.size()) <=
                    reinterpret_cast<const char*>(&plan) ||
                reinterpret_cast<const char*>(out.data()) >=
                    reinterpret_cast<const char*>(&plan + 1));
  switch (plan.request.mode) {
    case SynthesisMode::kNatural:
      return EvaluateRange<SynthesisMode::kNatural>(plan, first, out.size(),
                                                    out.data());
    case SynthesisMode::kPaper:
      return EvaluateRange<SynthesisMode::kPaper>(plan, first, out.size(),
                                                  out.data());
    case SynthesisMode::kGazeLocked:
      break;
  }
  EvaluateRange<SynthesisMode::kGazeLocked>(plan, first, out.size(),
                                            out.data());
}

}  // namespace headeye
