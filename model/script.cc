// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// Gaze scripts: validation, planning (the pose at every onset, once) and
// frames by index.

#include "headeye/model/script.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "absl/strings/cord.h"
#include "absl/strings/str_cat.h"
#include "headeye/model/limits.h"
#include "headeye/model/numbers.h"
#include "model/internal/blinks.h"
#include "model/internal/check.h"
#include "model/internal/pitch.h"
#include "model/internal/profiles.h"
#include "model/internal/script_plan.h"
#include "model/internal/sorted_lookup.h"
#include "model/internal/space.h"

namespace headeye {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

absl::Status FieldStatus(absl::Status status, const std::string& path) {
  status.SetPayload(kFieldPayloadUrl, absl::Cord(path));
  return status;
}

// The rows ValidateFields checks; a missing name does not compile.
constexpr const FieldLimit& ScriptLimit(std::string_view name) {
  return *FindLimit(kGazeScriptLimits, name);
}
constexpr const FieldLimit& kTargetsLimit = ScriptLimit(kTargetsField);
constexpr const FieldLimit& kOnsetLimit = ScriptLimit("targets[k].onset_s");
constexpr const FieldLimit& kYawLimit = ScriptLimit("targets[k].yaw_deg");
constexpr const FieldLimit& kPitchLimit = ScriptLimit("targets[k].pitch_deg");
constexpr const FieldLimit& kTargetDisplayTimeLimit =
    ScriptLimit("targets[k].display_time_s");
constexpr const FieldLimit& kStartHeadYawLimit =
    ScriptLimit(kStartHeadYawField);
constexpr const FieldLimit& kStartHeadPitchLimit =
    ScriptLimit(kStartHeadPitchField);
constexpr const FieldLimit& kStartEyeYawLimit = ScriptLimit(kStartEyeYawField);
constexpr const FieldLimit& kStartEyePitchLimit =
    ScriptLimit(kStartEyePitchField);
constexpr const FieldLimit& kScriptFpsLimit = ScriptLimit(kFpsField);
constexpr const FieldLimit& kEndTimeLimit = ScriptLimit(kEndTimeField);
constexpr const FieldLimit& kFramesPerChunkLimit =
    ScriptLimit(kFramesPerChunkField);

}  // namespace

namespace internal {

absl::Status ValidateScriptTarget(const GazeScript& script, size_t k) {
  const GazeTarget& t = script.targets[k];
  if (absl::Status s =
          CheckField(kOnsetLimit, TargetFieldPath(k, kOnsetField), t.onset_s);
      !s.ok()) {
    return s;
  }
  if (k > 0 && !(t.onset_s > script.targets[k - 1].onset_s)) {
    const std::string path = TargetFieldPath(k, kOnsetField);
    return FieldStatus(
        absl::InvalidArgumentError(absl::StrCat(
            path, " must be greater than ", TargetFieldPath(k - 1, kOnsetField),
            " (onsets strictly increasing); got ", FormatShortest(t.onset_s),
            " after ", FormatShortest(script.targets[k - 1].onset_s))),
        path);
  }
  for (const auto& [limit, field, value] :
       {std::tuple{&kYawLimit, kYawField, t.yaw_deg},
        std::tuple{&kPitchLimit, kPitchField, t.pitch_deg},
        std::tuple{&kTargetDisplayTimeLimit, kDisplayTimeField,
                   t.display_time_s}}) {
    if (absl::Status s = CheckField(*limit, TargetFieldPath(k, field), value);
        !s.ok()) {
      return s;
    }
  }
  return absl::OkStatus();
}

}  // namespace internal

namespace {

absl::Status ValidateFields(const GazeScript& script,
                            const OculomotorRange& range,
                            double oculomotor_range_deg) {
  const size_t k_count = script.targets.size();
  if (absl::Status s = CheckField(kTargetsLimit, kTargetsField,
                                  static_cast<double>(k_count));
      !s.ok()) {
    return s;
  }
  for (size_t k = 0; k < k_count; ++k) {
    if (absl::Status s = internal::ValidateScriptTarget(script, k); !s.ok()) {
      return s;
    }
  }

  const GazePose& p = script.start;
  for (const auto& [limit, value] :
       {std::pair{&kStartHeadYawLimit, p.head_yaw_deg},
        std::pair{&kStartHeadPitchLimit, p.head_pitch_deg},
        std::pair{&kStartEyeYawLimit, p.eye_yaw_deg},
        std::pair{&kStartEyePitchLimit, p.eye_pitch_deg}}) {
    if (absl::Status s =
            CheckField(*limit, limit->wire_name, value, oculomotor_range_deg);
        !s.ok()) {
      return s;
    }
  }
  if (OculomotorRadius(range, p.eye_yaw_deg, p.eye_pitch_deg) > 1.0) {
    return FieldStatus(absl::InvalidArgumentError(absl::StrCat(
                           kStartEyeYawField, " and ", kStartEyePitchField,
                           " must lie inside the oculomotor range, (yaw / ",
                           FormatShortest(range.yaw_deg), ")^2 + (pitch / ",
                           FormatShortest(range.pitch_deg),
                           ")^2 <= 1; got yaw ", FormatShortest(p.eye_yaw_deg),
                           ", pitch ", FormatShortest(p.eye_pitch_deg))),
                       kStartEyeYawField);
  }

  if (absl::Status s = CheckField(kScriptFpsLimit, kFpsField, script.fps);
      !s.ok()) {
    return s;
  }
  if (absl::Status s = ValidateSynthesisMode(script.mode); !s.ok()) return s;
  if (absl::Status s =
          CheckField(kEndTimeLimit, kEndTimeField, script.end_time_s);
      !s.ok()) {
    return s;
  }
  // Targets in space (model/internal/space.h), after the rig they need.
  if (absl::Status s = internal::ValidateRig(script.rig); !s.ok()) return s;
  const internal::RigGeometry rig = internal::RigGeometryOf(script.rig);
  size_t path_keys = 0;
  for (size_t k = 0; k < k_count; ++k) {
    if (absl::Status s =
            internal::ValidateTargetInSpace(script, k, rig, &path_keys);
        !s.ok()) {
      return s;
    }
  }
  return absl::OkStatus();
}

// Where a part is at local time t and P(t) there (model-spec sections 4 and
// D7), computed exactly as frame.cc does for a single shift so that a
// one-target script reproduces it to the bit: 0 before, g inside, 1 after;
// `where` 0, 1, 2.
struct Located {
  double progress;
  int where;
};
inline Located Locate(const PartPlan& part, double t) {
  if (t < part.start_s) return {0.0, 0};
  if (t < part.end_s) {
    return {Shape((t - part.start_s) / part.duration_s, part.shape), 1};
  }
  return {1.0, 2};
}

// --- NATURAL: continuing the motion in flight ---------------------------

// The state a NATURAL shift continues from: head and desired gaze per axis
// (0 yaw, 1 pitch) with velocity and acceleration, the soft limit's width
// and its rate, and how long the head's and the desired gaze's motion still
// had to run.
struct Motion {
  double head[2] = {0, 0}, head_v[2] = {0, 0}, head_a[2] = {0, 0};
  double gaze[2] = {0, 0}, gaze_v[2] = {0, 0}, gaze_a[2] = {0, 0};
  double width = 0.0, width_v = 0.0;
  double head_remaining_s = 0.0, gaze_remaining_s = 0.0;
};

// At rest in `pose`: the desired gaze is the gaze.
Motion RestMotion(const GazePose& pose) {
  Motion m;
  m.head[0] = pose.head_yaw_deg;
  m.head[1] = pose.head_pitch_deg;
  m.gaze[0] = pose.head_yaw_deg + pose.eye_yaw_deg;
  m.gaze[1] = pose.head_pitch_deg + pose.eye_pitch_deg;
  return m;
}

// |(a, b)|, exactly |a| when b is 0 (and |b| when a is 0).
double Norm2(double a, double b) {
  if (b == 0.0) return std::fabs(a);
  if (a == 0.0) return std::fabs(b);
  return std::hypot(a, b);
}

// A part's progress P at tau, with its time derivatives: 0 before, the
// profile inside its half-open interval, 1 after; `where` 0, 1, 2. The
// position is computed exactly as the single shift's NATURAL does.
struct Progress {
  double p, v, a;
  int where;
};
inline Progress HeadProgress(const PartPlan& part, double tau, bool rates) {
  if (tau < part.start_s) return {0.0, 0.0, 0.0, 0};
  if (tau < part.end_s) {
    const double u = (tau - part.start_s) / part.duration_s;
    if (!rates) return {MinimumJerk(u), 0.0, 0.0, 1};
    return {MinimumJerk(u), MinimumJerkVelocity(u) / part.duration_s,
            MinimumJerkAcceleration(u) / (part.duration_s * part.duration_s),
            1};
  }
  return {1.0, 0.0, 0.0, 2};
}
inline Progress GazeProgress(const PartPlan& part, double skew, double tau,
                             bool rates) {
  if (tau < part.start_s) return {0.0, 0.0, 0.0, 0};
  if (tau < part.end_s) {
    const double u = (tau - part.start_s) / part.duration_s;
    if (!rates) return {SkewedMinimumJerk(u, skew), 0.0, 0.0, 1};
    return {SkewedMinimumJerk(u, skew),
            SkewedMinimumJerkVelocity(u, skew) / part.duration_s,
            SkewedMinimumJerkAcceleration(u, skew) /
                (part.duration_s * part.duration_s),
            1};
  }
  return {1.0, 0.0, 0.0, 2};
}

// The braking's position at tau (its end from T on).
inline double BrakeAt(const Quintic& q, double end, double brake_s,
                      double tau) {
  return tau < brake_s ? q.Position(tau) : end;
}

// The travel still to go, degrees: the single shift's
// (|dH| - |dH| P_h) + (|dG| - |dG| P_g), plus each braking's
// travel * (1 - MinimumJerk(tau / T)).
inline double TravelLeft(const NaturalShiftPlan& n, double p_head,
                         double p_gaze, double tau) {
  double r = (n.head_change_norm_deg - n.head_change_norm_deg * p_head) +
             (n.gaze_change_norm_deg - n.gaze_change_norm_deg * p_gaze);
  if (n.head_braking) {
    r += n.head_brake_travel_deg * (1.0 - MinimumJerk(tau / n.head_brake_s));
  }
  if (n.gaze_braking) {
    r += n.gaze_brake_travel_deg * (1.0 - MinimumJerk(tau / n.gaze_brake_s));
  }
  return r;
}

// The width the previous shift left, carried on at its rate, within
// [0, w0].
inline double HeldWidth(const NaturalShiftPlan& n, double tau) {
  return std::clamp(n.width_start_deg + n.width_rate_deg_s * tau, 0.0,
                    n.width_full_deg);
}

// The soft limit's half-width at tau.
inline double WidthAt(const NaturalShiftPlan& n, double travel, double tau) {
  const double w =
      SoftLimitWidth(travel, n.width_full_deg, n.width_release_deg);
  if (!n.width_blend || !(tau < n.width_blend_s)) return w;
  const double beta = MinimumJerk(tau / n.width_blend_s);
  // A convex combination of two widths in [0, w0]; min() keeps a rounding
  // from passing w0.
  return std::min((1.0 - beta) * HeldWidth(n, tau) + beta * w,
                  n.width_full_deg);
}

// Head, desired gaze (per axis) and width at tau; head_where for the
// head's phase.
// The width is computed only on demand (WidthOf): most frames have the eye
// well inside its range, where any width leaves it unchanged.
struct NaturalPositions {
  double head[2], gaze[2];
  double tau, p_head, p_gaze;
  int head_where;
  bool pursuit_saccade;  // Inside a path's catch-up saccade.
};
inline NaturalPositions NaturalPositionsAt(const ShiftPlan& s, double tau) {
  const NaturalShiftPlan& n = s.natural;
  const Progress ph = HeadProgress(s.head_movement, tau, false);
  const Progress pg = GazeProgress(n.desired_gaze, n.saccade_skew, tau, false);
  NaturalPositions out;
  for (int c = 0; c < 2; ++c) {
    const double qh = n.head_braking
                          ? BrakeAt(n.head_brake[c], n.head_brake_end_deg[c],
                                    n.head_brake_s, tau)
                          : n.head_brake_end_deg[c];
    const double qg = n.gaze_braking
                          ? BrakeAt(n.gaze_brake[c], n.gaze_brake_end_deg[c],
                                    n.gaze_brake_s, tau)
                          : n.gaze_brake_end_deg[c];
    out.head[c] = qh + n.head_change_deg[c] * ph.p;
    out.gaze[c] = qg + n.gaze_change_deg[c] * pg.p;
  }
  out.pursuit_saccade = false;
  if (s.pursuit != nullptr) {
    out.pursuit_saccade =
        internal::AddPursuitPositions(*s.pursuit, tau, out.gaze, out.head);
  }
  out.tau = tau;
  out.p_head = ph.p;
  out.p_gaze = pg.p;
  out.head_where = tau >= n.head_motion_end_s ? 2
                   : (ph.where >= 1 || (n.head_braking && tau < n.head_brake_s))
                       ? 1
                       : 0;
  return out;
}

// The soft limit's half-width at those positions, in [0, w0].
inline double WidthOf(const NaturalShiftPlan& n, const NaturalPositions& pos) {
  return WidthAt(n, TravelLeft(n, pos.p_head, pos.p_gaze, pos.tau), pos.tau);
}

// The motion at tau, for the next shift to continue from. Positions are
// NaturalPositionsAt's, to the bit.
Motion NaturalMotionAt(const ShiftPlan& s, double tau) {
  const NaturalShiftPlan& n = s.natural;
  const NaturalPositions pos = NaturalPositionsAt(s, tau);
  const Progress ph = HeadProgress(s.head_movement, tau, true);
  const Progress pg = GazeProgress(n.desired_gaze, n.saccade_skew, tau, true);
  Motion m;
  for (int c = 0; c < 2; ++c) {
    m.head[c] = pos.head[c];
    m.gaze[c] = pos.gaze[c];
    m.head_v[c] = n.head_change_deg[c] * ph.v;
    m.head_a[c] = n.head_change_deg[c] * ph.a;
    m.gaze_v[c] = n.gaze_change_deg[c] * pg.v;
    m.gaze_a[c] = n.gaze_change_deg[c] * pg.a;
    if (n.head_braking && tau < n.head_brake_s) {
      m.head_v[c] += n.head_brake[c].Velocity(tau);
      m.head_a[c] += n.head_brake[c].Acceleration(tau);
    }
    if (n.gaze_braking && tau < n.gaze_brake_s) {
      m.gaze_v[c] += n.gaze_brake[c].Velocity(tau);
      m.gaze_a[c] += n.gaze_brake[c].Acceleration(tau);
    }
  }
  // d(width)/dtau: w = w0 R / (R + R0), dw/dR = w0 R0 / (R + R0)^2.
  const double travel = TravelLeft(n, ph.p, pg.p, tau);
  double travel_v =
      -(n.head_change_norm_deg * ph.v + n.gaze_change_norm_deg * pg.v);
  if (n.head_braking && tau < n.head_brake_s) {
    travel_v -= n.head_brake_travel_deg *
                MinimumJerkVelocity(tau / n.head_brake_s) / n.head_brake_s;
  }
  if (n.gaze_braking && tau < n.gaze_brake_s) {
    travel_v -= n.gaze_brake_travel_deg *
                MinimumJerkVelocity(tau / n.gaze_brake_s) / n.gaze_brake_s;
  }
  const double denominator = travel + n.width_release_deg;
  const double travel_width =
      SoftLimitWidth(travel, n.width_full_deg, n.width_release_deg);
  double width_v = denominator > 0 ? n.width_full_deg * n.width_release_deg /
                                         (denominator * denominator) * travel_v
                                   : 0.0;
  if (n.width_blend && tau < n.width_blend_s) {
    const double x = tau / n.width_blend_s;
    const double beta = MinimumJerk(x);
    const double beta_v = MinimumJerkVelocity(x) / n.width_blend_s;
    const double held = HeldWidth(n, tau);
    const double unclamped = n.width_start_deg + n.width_rate_deg_s * tau;
    const double held_v = (unclamped > 0.0 && unclamped < n.width_full_deg)
                              ? n.width_rate_deg_s
                              : 0.0;
    width_v =
        (1.0 - beta) * held_v + beta * width_v + beta_v * (travel_width - held);
  }
  m.width = WidthOf(n, pos);
  m.width_v = width_v;
  m.head_remaining_s = std::max(0.0, n.head_motion_end_s - tau);
  m.gaze_remaining_s = std::max(0.0, n.gaze_motion_end_s - tau);
  if (s.pursuit != nullptr) {
    const internal::PursuitOffsets p =
        internal::PursuitAt(*s.pursuit, tau, true);
    for (int c = 0; c < 2; ++c) {
      m.head_v[c] += p.hv[c];
      m.head_a[c] += p.ha[c];
      m.gaze_v[c] += p.gv[c];
      m.gaze_a[c] += p.ga[c];
    }
  }
  return m;
}

// The eye's demand G* - H through the soft limit, at positions `pos`.
// Inside the band's inner edge for the widest band (w0) the soft limit is
// the identity for every width, so the width is not needed there; the
// result is the same to the bit as computing it.
inline void NaturalEye(const NaturalShiftPlan& n, const NaturalPositions& pos,
                       const OculomotorRange& range, double* eye_yaw,
                       double* eye_pitch) {
  *eye_yaw = pos.gaze[0] - pos.head[0];
  *eye_pitch = pos.gaze[1] - pos.head[1];
  if (InsideSoftLimitBand(range, n.width_full_deg, *eye_yaw, *eye_pitch)) {
    return;
  }
  SoftLimitToOculomotorRange(range, WidthOf(n, pos), eye_yaw, eye_pitch);
}

// Plans the NATURAL part of shift *s, whose common fields and parts (from
// the single shift `g` at its amplitude and display time) are set, from the
// motion `prev` at its onset.
void PlanNaturalShift(const GazePlan& g, const Motion& prev,
                      const OculomotorRange& range, ShiftPlan* s) {
  NaturalShiftPlan& n = s->natural;
  n.desired_gaze = g.natural.desired_gaze;
  n.saccade_skew = g.natural.saccade_skew;
  n.width_full_deg = g.natural.soft_limit_width_deg;
  n.width_release_deg = g.natural.soft_limit_release_deg;
  const double target[2] = {s->target.yaw_deg, s->target.pitch_deg};
  const double share[2] = {s->head_share, s->head_share_pitch};

  // The previous motion braked to rest at its jerk-optimal free end.
  n.head_braking = prev.head_v[0] != 0.0 || prev.head_v[1] != 0.0 ||
                   prev.head_a[0] != 0.0 || prev.head_a[1] != 0.0;
  n.gaze_braking = prev.gaze_v[0] != 0.0 || prev.gaze_v[1] != 0.0 ||
                   prev.gaze_a[0] != 0.0 || prev.gaze_a[1] != 0.0;
  n.head_brake_s =
      n.head_braking ? std::clamp(prev.head_remaining_s, kNaturalHeadBrakeMinS,
                                  kNaturalHeadBrakeMaxS)
                     : 0.0;
  n.gaze_brake_s =
      n.gaze_braking ? std::clamp(prev.gaze_remaining_s, kNaturalGazeBrakeMinS,
                                  kNaturalGazeBrakeMaxS)
                     : 0.0;
  for (int c = 0; c < 2; ++c) {
    if (n.head_braking) {
      const double t = n.head_brake_s;
      n.head_brake_end_deg[c] = prev.head[c] + prev.head_v[c] * t / 2.0 +
                                prev.head_a[c] * t * t / 12.0;
      n.head_brake[c] =
          MinimumJerkFromState(prev.head[c], prev.head_v[c], prev.head_a[c],
                               n.head_brake_end_deg[c], t);
    } else {
      n.head_brake_end_deg[c] = prev.head[c];
    }
    if (n.gaze_braking) {
      const double t = n.gaze_brake_s;
      n.gaze_brake_end_deg[c] = prev.gaze[c] + prev.gaze_v[c] * t / 2.0 +
                                prev.gaze_a[c] * t * t / 12.0;
      n.gaze_brake[c] =
          MinimumJerkFromState(prev.gaze[c], prev.gaze_v[c], prev.gaze_a[c],
                               n.gaze_brake_end_deg[c], t);
    } else {
      n.gaze_brake_end_deg[c] = prev.gaze[c];
    }
    // Behaviour-spec 2.3: the head ends at h0 + r (target - h0) per axis.
    const double head_end =
        prev.head[c] + share[c] * (target[c] - prev.head[c]);
    n.head_change_deg[c] = head_end - n.head_brake_end_deg[c];
    n.gaze_change_deg[c] = target[c] - n.gaze_brake_end_deg[c];
  }
  // From rest the head's change is r * (target - h0) exactly, as the
  // single shift's s r A.
  if (!n.head_braking) {
    for (int c = 0; c < 2; ++c) {
      n.head_change_deg[c] = share[c] * (target[c] - prev.head[c]);
    }
  }
  n.head_change_norm_deg = Norm2(n.head_change_deg[0], n.head_change_deg[1]);
  n.gaze_change_norm_deg = Norm2(n.gaze_change_deg[0], n.gaze_change_deg[1]);
  // The main sequence for the desired gaze's own travel, which from a pose
  // off rest can exceed the tables' 90 degrees (up to 230): the same
  // duration as the single shift's when it is A, and peak velocities below
  // (15/8) / (1.15 * 2.2 ms/deg) = 741 deg/s at any amplitude.
  if (n.gaze_change_norm_deg != s->table_amplitude_deg) {
    const double duration = kNaturalSaccadeDurationScale *
                            MainSequenceDurationS(n.gaze_change_norm_deg);
    n.desired_gaze.duration_s = duration;
    n.desired_gaze.end_s = n.desired_gaze.start_s + duration;
    n.saccade_skew = SaccadeSkew(duration);
  }
  n.head_brake_travel_deg = Norm2(n.head_brake_end_deg[0] - prev.head[0],
                                  n.head_brake_end_deg[1] - prev.head[1]);
  n.gaze_brake_travel_deg = Norm2(n.gaze_brake_end_deg[0] - prev.gaze[0],
                                  n.gaze_brake_end_deg[1] - prev.gaze[1]);
  n.gaze_motion_end_s =
      std::max(n.desired_gaze.end_s, n.gaze_braking ? n.gaze_brake_s : 0.0);
  n.head_motion_end_s =
      std::max(s->head_movement.end_s, n.head_braking ? n.head_brake_s : 0.0);

  // Near the limit at the onset the width must continue from its previous
  // value (elsewhere the eye is the demand itself under any width).
  n.width_blend =
      !InsideSoftLimitBand(range, n.width_full_deg, prev.gaze[0] - prev.head[0],
                           prev.gaze[1] - prev.head[1]);
  n.width_start_deg = prev.width;
  n.width_rate_deg_s = prev.width_v;
  // From rest the blend ends by the first movement's onset, so a saccade
  // that starts near the limit meets the full band.
  n.width_blend_s = kNaturalWidthBlendS;
  if (!n.head_braking && !n.gaze_braking) {
    const double first =
        std::min(n.desired_gaze.start_s, s->head_movement.start_s);
    if (first > 0.0) n.width_blend_s = std::min(n.width_blend_s, first);
  }

  // The landing time, as the single shift finds it: the first time from the
  // desired gaze's end on at which the eye is inside the band (the gaze on
  // G* from then on), by bisection with the frames' arithmetic; the head's
  // stop if never.
  const auto in_band = [&](double tau) {
    const NaturalPositions pos = NaturalPositionsAt(*s, tau);
    return InsideSoftLimitBand(range, WidthOf(n, pos),
                               pos.gaze[0] - pos.head[0],
                               pos.gaze[1] - pos.head[1]);
  };
  const double gaze_end = n.gaze_motion_end_s;
  double landing;
  if (in_band(gaze_end)) {
    landing = gaze_end;
  } else if (const double head_stop = std::max(gaze_end, n.head_motion_end_s);
             !in_band(head_stop)) {
    landing = head_stop;
  } else {
    double lo = n.head_braking ? gaze_end
                               : std::max(gaze_end, s->head_movement.start_s);
    double hi = head_stop;
    while (true) {
      const double mid = lo + (hi - lo) / 2;
      if (!(mid > lo && mid < hi)) break;
      (in_band(mid) ? hi : lo) = mid;
    }
    landing = hi;
  }
  // The phases' parts: SACCADE from the eye's onset (at once if a saccade
  // is still in flight) to the landing, VOR while the head still moves.
  s->eye_saccade.start_s = n.gaze_braking ? 0.0 : n.desired_gaze.start_s;
  s->eye_saccade.end_s = landing;
  s->eye_saccade.duration_s = landing - s->eye_saccade.start_s;
  s->eye_vor.start_s = landing;
  s->eye_vor.end_s = std::max(landing, n.head_motion_end_s);
  s->eye_vor.duration_s = s->eye_vor.end_s - landing;
}

void EvaluateNaturalShift(const ShiftPlan& s, const OculomotorRange& range,
                          double tau, Frame* f, double* free_eye) {
  const NaturalPositions pos = NaturalPositionsAt(s, tau);
  double eye_yaw, eye_pitch;
  NaturalEye(s.natural, pos, range, &eye_yaw, &eye_pitch);
  if (free_eye != nullptr) {
    // The demand and the soft limit's widths, for each eye's own limit;
    // free_eye[2] holds the largest correction on entry. An eye within it
    // of the demand stays inside the band's inner edge, where the normalised
    // radius is 1 - w0 / OMR, when the demand's radius plus the correction
    // over the smaller semi-axis is below that.
    const double margin = free_eye[2];
    free_eye[0] = pos.gaze[0] - pos.head[0];
    free_eye[1] = pos.gaze[1] - pos.head[1];
    if (OculomotorRadius(range, free_eye[0], free_eye[1]) +
            margin / std::min(range.yaw_deg, range.pitch_deg) <
        1.0 - s.natural.width_full_deg / range.yaw_deg) {
      free_eye[2] = 2.0;
    } else {
      free_eye[2] = 1.0;
      free_eye[3] = s.natural.width_full_deg;
      free_eye[4] = WidthOf(s.natural, pos);
    }
  }
  f->head_yaw_deg = pos.head[0] + 0.0;
  f->eye_yaw_deg = eye_yaw + 0.0;
  f->gaze_yaw_deg = pos.head[0] + eye_yaw + 0.0;
  f->head_pitch_deg = pos.head[1] + 0.0;
  f->eye_pitch_deg = eye_pitch + 0.0;
  f->gaze_pitch_deg = pos.head[1] + eye_pitch + 0.0;
  f->eye_phase = tau < s.eye_saccade.start_s ? EyePhase::kLatency
                 : tau < s.eye_saccade.end_s ? EyePhase::kSaccade
                 : pos.pursuit_saccade       ? EyePhase::kSaccade
                 : tau < s.eye_vor.end_s     ? EyePhase::kVor
                                             : EyePhase::kFixation;
  f->head_phase = pos.head_where == 0   ? HeadPhase::kLatency
                  : pos.head_where == 1 ? HeadPhase::kMovement
                                        : HeadPhase::kHold;
}

// Shift `s` at local time tau = t - onset_s: head, eye, gaze (yaw, pitch)
// and phases into *f. Nothing else of *f is touched. A non-null free_eye
// (5 values) receives the eye before the range's limit, for point targets
// to limit each eye after its correction: yaw, pitch, then 0 for
// GAZE_LOCKED's clamp, or 1 and the soft limit's full and current width for
// NATURAL's.
void EvaluateShift(const ShiftPlan& s, SynthesisMode mode,
                   const OculomotorRange& range, double tau, Frame* f,
                   double* free_eye = nullptr) {
  if (mode == SynthesisMode::kNatural) {
    EvaluateNaturalShift(s, range, tau, f, free_eye);
    return;
  }
  const Located head_part = Locate(s.head_movement, tau);
  const Located saccade = Locate(s.eye_saccade, tau);
  const double head_yaw_change = s.head_yaw_deg * head_part.progress;
  const double head_pitch_change = s.head_pitch_deg * head_part.progress;
  const double head_yaw = s.start.head_yaw_deg + head_yaw_change;
  const double head_pitch = s.start.head_pitch_deg + head_pitch_change;
  double eye_yaw;
  double eye_pitch;
  if (mode == SynthesisMode::kPaper) {
    // The paper's eye curve along Delta, added to the eye at onset.
    const Located vor = Locate(s.eye_vor, tau);
    eye_yaw = s.start.eye_yaw_deg + (s.eye_saccade_yaw_deg * saccade.progress +
                                     s.eye_vor_yaw_deg * vor.progress);
    eye_pitch =
        s.start.eye_pitch_deg + (s.eye_saccade_pitch_deg * saccade.progress +
                                 s.eye_vor_pitch_deg * vor.progress);
  } else {
    // GAZE_LOCKED. Desired gaze minus head: (g0 + Delta P_s) - (h0 + dH P_h),
    // written as e0 + (Delta P_s - dH P_h) so that it is the eye at onset
    // exactly at tau = 0 and the single shift's G* - H from rest; then
    // within the range.
    eye_yaw = s.start.eye_yaw_deg +
              (s.eye_saccade_yaw_deg * saccade.progress - head_yaw_change);
    eye_pitch =
        s.start.eye_pitch_deg +
        (s.eye_saccade_pitch_deg * saccade.progress - head_pitch_change);
    if (free_eye != nullptr) {
      // As NATURAL's above, for the clamp at the ellipse.
      const double margin = free_eye[2];
      free_eye[0] = eye_yaw;
      free_eye[1] = eye_pitch;
      free_eye[2] =
          OculomotorRadius(range, eye_yaw, eye_pitch) +
                      margin / std::min(range.yaw_deg, range.pitch_deg) <
                  1.0
              ? 2.0
              : 0.0;
    }
    ClampToOculomotorRange(range, &eye_yaw, &eye_pitch);
  }
  // + 0.0 turns a -0 into 0, as frame.cc does.
  f->head_yaw_deg = head_yaw + 0.0;
  f->eye_yaw_deg = eye_yaw + 0.0;
  f->gaze_yaw_deg = head_yaw + eye_yaw + 0.0;
  f->head_pitch_deg = head_pitch + 0.0;
  f->eye_pitch_deg = eye_pitch + 0.0;
  f->gaze_pitch_deg = head_pitch + eye_pitch + 0.0;
  if (saccade.where < 2) {
    f->eye_phase = saccade.where == 0 ? EyePhase::kLatency : EyePhase::kSaccade;
  } else {
    f->eye_phase = tau < s.eye_vor.end_s ? EyePhase::kVor : EyePhase::kFixation;
  }
  f->head_phase = head_part.where == 0   ? HeadPhase::kLatency
                  : head_part.where == 1 ? HeadPhase::kMovement
                                         : HeadPhase::kHold;
}

GazePose PoseOf(const Frame& f) {
  GazePose p;
  p.head_yaw_deg = f.head_yaw_deg;
  p.head_pitch_deg = f.head_pitch_deg;
  p.eye_yaw_deg = f.eye_yaw_deg;
  p.eye_pitch_deg = f.eye_pitch_deg;
  return p;
}

// Plans shift k from the pose at its onset. INVALID_ARGUMENT, naming the
// target, only for tables whose durations make the shift longer than any
// frame count (MakeGazePlan's error).
absl::StatusOr<ShiftPlan> PlanShift(const GazeScript& script, size_t k,
                                    const GazeTarget& target,
                                    const GazePose& pose, const Motion& motion,
                                    const OculomotorRange& range,
                                    const ModelTables& tables) {
  const bool last = k + 1 == script.targets.size();
  ShiftPlan s;
  s.onset_s = target.onset_s;
  s.target = target;
  s.display_time_s = target.display_time_s > 0 ? target.display_time_s
                     : last                    ? kLastTargetDisplayTimeS
                            : script.targets[k + 1].onset_s - target.onset_s;
  s.start = pose;

  const double gaze_yaw = pose.head_yaw_deg + pose.eye_yaw_deg;
  const double gaze_pitch = pose.head_pitch_deg + pose.eye_pitch_deg;
  s.delta_yaw_deg = target.yaw_deg - gaze_yaw;
  s.delta_pitch_deg = target.pitch_deg - gaze_pitch;
  // |Delta| exactly |delta_yaw| when the shift is horizontal (and so the
  // single shift's A for a one-target script).
  s.amplitude_deg = s.delta_pitch_deg == 0 ? std::fabs(s.delta_yaw_deg)
                    : s.delta_yaw_deg == 0
                        ? std::fabs(s.delta_pitch_deg)
                        : std::hypot(s.delta_yaw_deg, s.delta_pitch_deg);
  s.table_amplitude_deg = std::min(s.amplitude_deg, kMaxTableAmplitudeDeg);
  if (s.amplitude_deg > 0) {
    s.direction_yaw = s.delta_yaw_deg / s.amplitude_deg;
    s.direction_pitch = s.delta_pitch_deg / s.amplitude_deg;
  }

  // The single shift at (A_k, T_k), for its parameters and timeline. T_k
  // above the request bound of 60 s (a display time of 0 with a long wait
  // for the next onset) gives the same parameters at 60 for any tables whose
  // rows end at or below 60 s (the paper's end at 2.0); the clip length
  // below uses T_k itself.
  GazeRequest r;
  r.angle_deg = s.table_amplitude_deg;
  r.display_time_s = std::min(s.display_time_s, kMaxDisplayTimeS);
  r.fps = script.fps;
  r.mode = script.mode;
  const absl::StatusOr<GazePlan> made = MakeGazePlan(r, tables);
  // Every field of r is in range for a pose the tables keep finite, so
  // only tables that ValidateModelTables accepts but whose numbers are
  // absurd fail here (found by fuzz/tables_fuzzer): durations that make the
  // shift more than 2^32 frames long (finite but huge, or a tiny
  // table_fps), or angles that overflow the pose at this onset to infinity
  // (and A_k to NaN).
  if (!made.ok()) {
    return absl::InvalidArgumentError(absl::StrCat(
        kTargetsField, "[", k, "]: the model's tables cannot plan this shift: ",
        made.status().message()));
  }
  const GazePlan& g = *made;
  s.model_display_time_s = g.model_display_time_s;
  s.head_share = g.head_share;
  s.head_share_pitch = kVerticalHeadShareRatio * g.head_share;
  s.eye_saccade = g.eye_saccade;
  s.eye_vor = g.eye_vor;
  s.head_movement = g.head_movement;
  const double shift_end = s.display_time_s <= kMaxDisplayTimeS
                               ? g.end_time_s
                               : std::max({s.display_time_s, g.eye_paper_end_s,
                                           g.head_movement.end_s});
  s.end_s = s.onset_s + shift_end;

  switch (script.mode) {
    case SynthesisMode::kPaper: {
      const ParameterSet<double>& p = g.parameters;
      s.eye_saccade_yaw_deg = s.direction_yaw * p.eye_saccade_angle;
      s.eye_saccade_pitch_deg = s.direction_pitch * p.eye_saccade_angle;
      s.eye_vor_yaw_deg = -(s.direction_yaw * p.eye_vor_angle);
      s.eye_vor_pitch_deg = -(s.direction_pitch * p.eye_vor_angle);
      s.head_yaw_deg = s.direction_yaw * p.head_movement_angle;
      s.head_pitch_deg = s.direction_pitch * p.head_movement_angle;
      break;
    }
    case SynthesisMode::kGazeLocked:
    case SynthesisMode::kNatural:
      s.eye_saccade_yaw_deg = s.delta_yaw_deg;
      s.eye_saccade_pitch_deg = s.delta_pitch_deg;
      s.head_yaw_deg = s.head_share * (target.yaw_deg - pose.head_yaw_deg);
      s.head_pitch_deg =
          s.head_share_pitch * (target.pitch_deg - pose.head_pitch_deg);
      break;
  }
  if (script.mode == SynthesisMode::kNatural) {
    PlanNaturalShift(g, motion, range, &s);
  }
  return s;
}

// Where the previous frame of a run landed (hints only: see
// sorted_lookup.h).
struct ScriptCursor {
  size_t shift = 0;
  BlinkCursor blinks;
};

// The frame at clip time t, index left for the caller; the eyelid's
// closure only if `lids` (EvaluateScriptFrames fills it per run).
inline void EvaluateScript(const internal::ScriptPlanData& plan, double t,
                           Frame* f, ScriptCursor* cursor, bool lids = true) {
  f->time_s = t;
  const std::ptrdiff_t k = internal::LastAtOrBefore(
      plan.onsets_s, t, cursor->shift, [](double onset) { return onset; });
  if (k < 0) {
    // Behaviour-spec 2.1: the start pose, held.
    const GazePose& p = plan.script.start;
    f->head_yaw_deg = p.head_yaw_deg + 0.0;
    f->eye_yaw_deg = p.eye_yaw_deg + 0.0;
    f->gaze_yaw_deg = p.head_yaw_deg + p.eye_yaw_deg + 0.0;
    f->head_pitch_deg = p.head_pitch_deg + 0.0;
    f->eye_pitch_deg = p.eye_pitch_deg + 0.0;
    f->gaze_pitch_deg = p.head_pitch_deg + p.eye_pitch_deg + 0.0;
    f->eye_phase = EyePhase::kFixation;
    f->head_phase = HeadPhase::kHold;
    f->target_index = 0;
  } else {
    cursor->shift = static_cast<size_t>(k);
    const ShiftPlan& s = plan.shifts[cursor->shift];
    const bool clamp_eyes =
        plan.space.enabled && plan.script.mode != SynthesisMode::kPaper;
    double free_eye[5];
    if (clamp_eyes) {
      free_eye[2] = plan.space.shifts[cursor->shift].max_correction_deg;
    }
    EvaluateShift(s, plan.script.mode, plan.oculomotor_range, t - s.onset_s, f,
                  clamp_eyes ? free_eye : nullptr);
    f->target_index = static_cast<uint32_t>(k);
    f->target_yaw_deg = s.target.yaw_deg + 0.0;
    f->target_pitch_deg = s.target.pitch_deg + 0.0;
    // An angle path's current key (a point path's fields are ApplySpace's).
    if (s.pursuit != nullptr && !s.pursuit->points) {
      const internal::Direction d =
          internal::PathDirectionAt(*s.pursuit, t - s.onset_s);
      f->target_yaw_deg = d.yaw_deg + 0.0;
      f->target_pitch_deg = d.pitch_deg + 0.0;
    }
    if (plan.space.enabled) {
      internal::ApplySpace(plan.space, plan.space.shifts[cursor->shift],
                           t - s.onset_s, s.eye_saccade.end_s, f,
                           clamp_eyes ? free_eye : nullptr,
                           &plan.oculomotor_range);
      if (lids) {
        f->eyelid_closure = EyelidClosureAt(plan.blinks, t, &cursor->blinks);
      }
      return;
    }
  }
  // Targets at infinity: both eyes turn alike.
  f->left_eye_yaw_deg = f->eye_yaw_deg;
  f->right_eye_yaw_deg = f->eye_yaw_deg;
  f->left_eye_pitch_deg = f->eye_pitch_deg;
  f->right_eye_pitch_deg = f->eye_pitch_deg;
  if (lids) {
    f->eyelid_closure = EyelidClosureAt(plan.blinks, t, &cursor->blinks);
  }
}

// Plans path target k's pursuit (pursuit.h) on its shift *s, just planned
// toward the path's first key from the eye midpoint `midpoint`, and makes
// the shift last until the pursuit has settled.
void AttachPursuit(const GazeScript& script, size_t k, const Vec3& midpoint,
                   ShiftPlan* s) {
  const GazeTarget& t = script.targets[k];
  const double horizon = k + 1 < script.targets.size()
                             ? script.targets[k + 1].onset_s - t.onset_s
                         : script.end_time_s > 0
                             ? script.end_time_s - t.onset_s
                             : t.path.back().time_s + internal::kPursuitSettleS;
  const double share[2] = {s->head_share, s->head_share_pitch};
  s->pursuit = std::make_shared<const internal::PursuitPlan>(
      internal::PlanPursuit(t, midpoint, share, s->eye_saccade.end_s, horizon,
                            [&](double tau, double* g) {
                              const NaturalPositions pos =
                                  NaturalPositionsAt(*s, tau);
                              g[0] = pos.gaze[0];
                              g[1] = pos.gaze[1];
                            }));
  s->end_s = std::max(s->end_s, s->onset_s + s->pursuit->still_s);
}

// Plans the per-eye corrections of shift k, just planned (space.h).
void PlanSpace(SynthesisMode mode, const OculomotorRange& range, size_t k,
               internal::ScriptPlanData* plan) {
  const ShiftPlan& s = plan->shifts[k];
  const auto head_of = [&](const ShiftPlan& shift, double t) {
    Frame f;
    EvaluateShift(shift, mode, range, t - shift.onset_s, &f);
    return internal::HeadPose{f.head_yaw_deg, f.head_pitch_deg};
  };
  internal::SpaceShiftInput in;
  in.target = &plan->script.targets[k];
  in.planned = {s.target.yaw_deg, s.target.pitch_deg};
  in.onset_s = s.onset_s;
  in.amplitude_deg = s.amplitude_deg;
  in.saccade_start_s = s.eye_saccade.start_s;
  in.saccade_end_s = s.eye_saccade.end_s;
  in.head_stop_s = mode == SynthesisMode::kNatural ? s.natural.head_motion_end_s
                                                   : s.head_movement.end_s;
  in.conjugate = mode != SynthesisMode::kPaper;
  in.path = s.pursuit;
  if (s.pursuit != nullptr) {
    in.head_stop_s = std::max(in.head_stop_s, s.pursuit->still_s);
  }
  const ShiftPlan* previous = k > 0 ? &plan->shifts[k - 1] : nullptr;
  plan->space.shifts.push_back(internal::PlanSpaceShift(
      plan->space, in, k > 0 ? &plan->space.shifts[k - 1] : nullptr,
      previous != nullptr ? previous->onset_s : 0.0,
      [&](double t) { return head_of(s, t); },
      [&](double t) { return head_of(*previous, t); }));
}

}  // namespace

std::string TargetFieldPath(size_t k, const char* field) {
  return absl::StrCat(kTargetsField, "[", k, "].", field);
}

absl::Status ValidateFramesPerChunk(uint32_t frames_per_chunk) {
  return CheckField(kFramesPerChunkLimit, kFramesPerChunkField,
                    static_cast<double>(frames_per_chunk));
}

absl::Status ValidateGazeScript(const GazeScript& script,
                                const ModelTables& tables) {
  return internal::PlanScript(script, tables).status();
}

namespace internal {

absl::Status ValidateScriptFields(const GazeScript& script,
                                  const ModelTables& tables) {
  if (absl::Status s = ValidateModelTables(tables); !s.ok()) return s;
  return ValidateFields(script, OculomotorRangeOf(tables),
                        tables.oculomotor_range_deg);
}

absl::Status AppendScriptShift(const ModelTables& tables,
                               ScriptPlanData* plan) {
  const GazeScript& script = plan->script;
  const size_t k = plan->shifts.size();
  HEADEYE_CHECK(k < script.targets.size());
  // Behaviour-spec 2.3/2.4: shift k starts from the pose shift k - 1 has at
  // onset_k, evaluated once here.
  // NATURAL carries the motion too (velocities, the soft limit's width).
  GazePose pose = script.start;
  Motion motion = RestMotion(pose);
  if (k > 0) {
    const ShiftPlan& previous = plan->shifts[k - 1];
    const double tau = script.targets[k].onset_s - previous.onset_s;
    Frame f;
    EvaluateShift(previous, script.mode, plan->oculomotor_range, tau, &f);
    pose = PoseOf(f);
    if (script.mode == SynthesisMode::kNatural) {
      motion = NaturalMotionAt(previous, tau);
    }
  }
  // A point's shift aims at its direction from the eye midpoint at this
  // pose (behaviour-spec 4.1).
  // A path's, at its first key's (behaviour-spec 4.3).
  GazeTarget target = script.targets[k];
  const Vec3 midpoint = internal::EyeMidpointAt(
      plan->space.rig, pose.head_yaw_deg, pose.head_pitch_deg);
  const std::optional<Vec3> point =
      !target.path.empty() ? target.path.front().position : target.position;
  if (point.has_value()) {
    const internal::Direction d = internal::DirectionFrom(midpoint, *point);
    target.yaw_deg = d.yaw_deg;
    target.pitch_deg = d.pitch_deg;
  } else if (!target.path.empty()) {
    target.yaw_deg = target.path.front().yaw_deg;
    target.pitch_deg = target.path.front().pitch_deg;
  }
  absl::StatusOr<ShiftPlan> shift = PlanShift(script, k, target, pose, motion,
                                              plan->oculomotor_range, tables);
  if (!shift.ok()) return shift.status();
  if (!target.path.empty()) {
    AttachPursuit(script, k, midpoint, &*shift);
  }
  plan->shifts.push_back(*std::move(shift));
  if (plan->space.enabled) {
    PlanSpace(script.mode, plan->oculomotor_range, k, plan);
  }
  plan->onsets_s.push_back(script.targets[k].onset_s);

  const ShiftPlan& s = plan->shifts.back();
  BlinkShift b;
  b.onset_s = s.onset_s;
  b.next_onset_s = kInfinity;  // AppendBlinkShift takes it from the next.
  const double head_start =
      s.natural.head_braking ? 0.0 : s.head_movement.start_s;
  b.first_motion_s = s.onset_s + std::min(s.eye_saccade.start_s, head_start);
  b.saccade_start_s = s.onset_s + s.eye_saccade.start_s;
  b.saccade_end_s = s.onset_s + s.eye_saccade.end_s;
  b.amplitude_deg = s.amplitude_deg;
  AppendBlinkShift(b, &plan->blinks);
  return absl::OkStatus();
}

absl::StatusOr<ScriptPlanData> PlanScript(const GazeScript& script,
                                          const ModelTables& tables) {
  if (absl::Status s = ValidateScriptFields(script, tables); !s.ok()) return s;
  const OculomotorRange range = OculomotorRangeOf(tables);

  ScriptPlanData plan;
  plan.script = script;
  plan.oculomotor_range = range;
  const size_t k_count = script.targets.size();
  plan.onsets_s.reserve(k_count);
  plan.shifts.reserve(k_count);

  plan.space.rig = internal::RigGeometryOf(script.rig);
  plan.space.enabled = std::any_of(
      script.targets.begin(), script.targets.end(), [](const GazeTarget& t) {
        return t.position.has_value() ||
               (!t.path.empty() && t.path.front().position.has_value());
      });
  if (plan.space.enabled) plan.space.shifts.reserve(k_count);
  plan.blinks = MakeEmptyBlinkPlan(script.blinks, script.seed);
  for (size_t k = 0; k < k_count; ++k) {
    if (absl::Status s = AppendScriptShift(tables, &plan); !s.ok()) return s;
  }
  double implied_end = 0.0;
  for (const ShiftPlan& shift : plan.shifts) {
    implied_end = std::max(implied_end, shift.end_s);
  }

  // Behaviour-spec 2.6.
  plan.end_time_s = script.end_time_s > 0 ? script.end_time_s : implied_end;
  const double frames = std::ceil(plan.end_time_s * script.fps - 1e-9) + 1.0;
  if (!(frames <= kMaxScriptFrames)) {
    const bool set = script.end_time_s > 0;
    return FieldStatus(
        absl::InvalidArgumentError(absl::StrCat(
            "the script would have N = ", FormatShortest(frames),
            " frames (t_end = ", FormatShortest(plan.end_time_s), " s",
            set ? "" : ", implied by the targets", ", at fps ",
            FormatShortest(script.fps), "); at most ", kMaxScriptFrames,
            " are allowed: lower ", set ? "end_time_s or fps" : "fps",
            set ? "" : " or set end_time_s")),
        set ? kEndTimeField : kFpsField);
  }
  plan.frame_count = static_cast<uint32_t>(frames);

  return plan;
}

absl::Status CheckScriptStartFrame(uint32_t frame_count, uint32_t start_frame) {
  if (start_frame < frame_count) return absl::OkStatus();
  return FieldStatus(
      absl::OutOfRangeError(absl::StrCat(
          "start_frame must be less than the script's frame count N = ",
          frame_count, " (frames 0..", frame_count - 1, "); got ",
          start_frame)),
      kStartFrameField);
}

Frame EvaluateScriptAt(const ScriptPlanData& plan, double t) {
  Frame f;
  ScriptCursor cursor;
  EvaluateScript(plan, t, &f, &cursor);
  return f;
}

Frame EvaluateScriptFrame(const ScriptPlanData& plan, uint32_t index) {
  Frame f;
  f.index = index;
  ScriptCursor cursor;
  // i / fps rather than i * (1 / fps): the spec's t_i, to the last bit.
  EvaluateScript(plan, static_cast<double>(index) / plan.script.fps, &f,
                 &cursor);
  return f;
}

void EvaluateScriptFrames(const ScriptPlanData& plan, uint32_t first,
                          absl::Span<Frame> out) {
  // One cursor along the run: each frame finds its shift and blink in O(1)
  // from the previous one's, with the same result as a fresh search.
  ScriptCursor cursor;
  for (size_t i = 0; i < out.size(); ++i) {
    Frame& f = out[i];
    f = Frame();
    f.index = first + static_cast<uint32_t>(i);
    EvaluateScript(plan, static_cast<double>(f.index) / plan.script.fps, &f,
                   &cursor, /*lids=*/false);
  }
  // The lids are open (closure 0, as Frame() left it) outside the blinks
  // that overlap the run, which are few (about one per 4 s): only the
  // frames inside one ask EyelidClosureAt, which gives them the same bits
  // as a frame evaluated alone. A frame inside two blinks is evaluated
  // twice, to the same value.
  if (!plan.blinks.enabled || out.empty()) return;
  const double fps = plan.script.fps;
  ForEachBlinkOverlapping(
      plan.blinks, out.front().time_s, out.back().time_s,
      [&](const Blink& blink) {
        // The first frame at or after the blink's start: from one before
        // floor(start * fps), whichever way that product rounds, on.
        const double before = std::floor(blink.start_s * fps) - 1.0;
        size_t i = before <= first ? 0 : static_cast<size_t>(before - first);
        for (; i < out.size() && out[i].time_s < blink.end_s; ++i) {
          Frame& f = out[i];
          if (f.time_s >= blink.start_s) {
            f.eyelid_closure =
                EyelidClosureAt(plan.blinks, f.time_s, &cursor.blinks);
          }
        }
      });
}

}  // namespace internal
}  // namespace headeye
