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
#include "model/internal/coordination.h"
#include "model/internal/life.h"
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
constexpr const FieldLimit& kBlinkRateLimit = ScriptLimit(kBlinkRateField);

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
  if (script.mode != SynthesisMode::kNatural &&
      internal::AnyLife(script.life)) {
    return FieldStatus(
        absl::InvalidArgumentError(absl::StrCat(
            kLifeField, " is for mode NATURAL only (all switches off in ",
            std::string(SynthesisModeName(script.mode)), "); got a switch on")),
        kLifeField);
  }
  if (absl::Status s = CheckField(kBlinkRateLimit, kBlinkRateField,
                                  script.blink_rate_per_min);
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
  double p_correction = 0.0;  // A corrective saccade's progress (life).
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
  if (s.life.correcting) {
    const Progress pc =
        GazeProgress(s.life.correction, s.life.correction_skew, tau, false);
    for (int c = 0; c < 2; ++c) out.gaze[c] += s.life.correction_deg[c] * pc.p;
    out.p_correction = pc.p;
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
inline double WidthOf(const ShiftPlan& s, const NaturalPositions& pos) {
  const NaturalShiftPlan& n = s.natural;
  double travel = TravelLeft(n, pos.p_head, pos.p_gaze, pos.tau);
  if (s.life.correcting) {
    travel += s.life.correction_norm_deg -
              s.life.correction_norm_deg * pos.p_correction;
  }
  return WidthAt(n, travel, pos.tau);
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
  if (s.life.correcting) {
    const Progress pc =
        GazeProgress(s.life.correction, s.life.correction_skew, tau, true);
    for (int c = 0; c < 2; ++c) {
      m.gaze_v[c] += s.life.correction_deg[c] * pc.v;
      m.gaze_a[c] += s.life.correction_deg[c] * pc.a;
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
  m.width = WidthOf(s, pos);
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
inline void NaturalEye(const ShiftPlan& s, const NaturalPositions& pos,
                       const OculomotorRange& range, double* eye_yaw,
                       double* eye_pitch) {
  const NaturalShiftPlan& n = s.natural;
  *eye_yaw = pos.gaze[0] - pos.head[0];
  *eye_pitch = pos.gaze[1] - pos.head[1];
  if (InsideSoftLimitBand(range, n.width_full_deg, *eye_yaw, *eye_pitch)) {
    return;
  }
  SoftLimitToOculomotorRange(range, WidthOf(s, pos), eye_yaw, eye_pitch);
}

// The coordination of a shift from wherever it starts (docs/model.md,
// "Coordination"), as the single shift's: where the demand G* - H would
// leave the eye's identity band (or, starting beyond it, go further out),
// the head starts up to internal::kHeadLeadS before the eye and the desired
// gaze's saccade is stretched, by bisection, until it stays inside. The
// single shift's own coordination (already in *s from rest) passes the
// check unchanged: its bound is half the margin looser.
void CoordinateNaturalShift(const OculomotorRange& range, ShiftPlan* s) {
  constexpr int kSamples = 64;
  // Trial durations: d0 * kGrowth^k for k < kTrials (up to about 25 d0),
  // the first that fits refined by bisection against the one before. The
  // demand is not monotone in the duration (too slow a gaze lets the head
  // push the eye out the other side), hence the grid.
  constexpr double kGrowth = 1.05;
  constexpr int kTrials = 67;
  constexpr int kBisectionSteps = 12;
  NaturalShiftPlan& n = s->natural;
  PartPlan& head = s->head_movement;
  const auto radius_at = [&](double tau) {
    const NaturalPositions pos = NaturalPositionsAt(*s, tau);
    return OculomotorRadius(range, pos.gaze[0] - pos.head[0],
                            pos.gaze[1] - pos.head[1]);
  };
  const double bound =
      std::max(1.0 - (n.width_full_deg + internal::kCoordinationMarginDeg / 2) /
                         range.yaw_deg,
               radius_at(0.0));
  // After the desired gaze has stopped the demand target - H runs along a
  // straight line to the eye's (home) end, so its largest radius is at an
  // end: sampling up to the desired gaze's stop is enough. The largest
  // radius, or the first one found above the bound if `stop_above`.
  const auto worst = [&](bool stop_above) {
    double w = 0.0;
    for (int k = 1; k <= kSamples; ++k) {
      w = std::max(w, radius_at(n.gaze_motion_end_s * k / kSamples));
      if (stop_above && w > bound) break;
    }
    return w;
  };
  const auto fits = [&]() { return !(worst(true) > bound); };
  if (fits()) return;
  const auto set_duration = [&](double d) {
    n.desired_gaze.duration_s = d;
    n.desired_gaze.end_s = n.desired_gaze.start_s + d;
    n.gaze_motion_end_s =
        std::max(n.desired_gaze.end_s, n.gaze_braking ? n.gaze_brake_s : 0.0);
  };
  const auto set_onset = [&](double onset) {
    head.start_s = onset;
    head.end_s = head.start_s + head.duration_s;
    n.head_motion_end_s =
        std::max(head.end_s, n.head_braking ? n.head_brake_s : 0.0);
  };
  const double d0 = n.desired_gaze.duration_s;
  const double table_onset = head.start_s;
  const double lead_onset =
      std::min(table_onset,
               std::max(0.0, n.desired_gaze.start_s - internal::kHeadLeadS));
  // The head with the eye first, then at its table onset; for each the
  // shortest duration on the grid that fits.
  double best_worst = kInfinity, best_onset = table_onset, best_d = d0;
  for (const double onset : {lead_onset, table_onset}) {
    set_onset(onset);
    double previous = d0;
    for (int k = 0; k < kTrials; ++k) {
      const double d = k == 0 ? d0 : previous * kGrowth;
      set_duration(d);
      if (fits()) {
        double lo = previous, hi = d;
        for (int j = 0; k > 0 && j < kBisectionSteps; ++j) {
          const double mid = lo + (hi - lo) / 2;
          set_duration(mid);
          (fits() ? hi : lo) = mid;
        }
        set_duration(hi);
        return;
      }
      const double w = worst(false);
      if (w < best_worst) {
        best_worst = w;
        best_onset = onset;
        best_d = d;
      }
      previous = d;
    }
    if (lead_onset == table_onset) break;
  }
  // None fits (the pose leaves the eye no room): the least overshoot.
  set_onset(best_onset);
  set_duration(best_d);
}

// Plans the NATURAL part of shift *s, whose common fields and parts (from
// the single shift `g` at its amplitude and display time) are set, from the
// motion `prev` at its onset.
void PlanNaturalShift(const GazePlan& g, const Motion& prev,
                      const OculomotorRange& range, double aim_scale,
                      ShiftPlan* s) {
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
  // Behaviour-spec 2.3: the head ends at h0 + r (target - h0) per axis;
  // NATURAL turns it further where the eye would end outside its home
  // range (docs/model.md, "Coordination"), whatever the start pose.
  double head_end[2];
  for (int c = 0; c < 2; ++c) {
    head_end[c] = prev.head[c] + share[c] * (target[c] - prev.head[c]);
  }
  const bool home_clamped = internal::BringEyeHome(range, target, head_end);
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
    n.head_change_deg[c] = head_end[c] - n.head_brake_end_deg[c];
    n.gaze_change_deg[c] = target[c] - n.gaze_brake_end_deg[c];
    // Life: the primary saccade aims short or long of the target.
    if (aim_scale != 1.0) n.gaze_change_deg[c] *= aim_scale;
  }
  // From rest the head's change is r * (target - h0) exactly, as the
  // single shift's s r A.
  if (!n.head_braking && !home_clamped) {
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
  // Where the single shift stretched its saccade for the head
  // (coordination), this one is stretched in the same proportion.
  if (n.gaze_change_norm_deg != s->table_amplitude_deg) {
    const double stretch = g.natural.desired_gaze.duration_s /
                           (kNaturalSaccadeDurationScale *
                            MainSequenceDurationS(s->table_amplitude_deg));
    const double main_sequence = kNaturalSaccadeDurationScale *
                                 MainSequenceDurationS(n.gaze_change_norm_deg);
    const double duration = main_sequence * stretch;
    n.desired_gaze.duration_s = duration;
    n.desired_gaze.end_s = n.desired_gaze.start_s + duration;
    n.saccade_skew = SaccadeSkew(main_sequence);
  }
  n.head_brake_travel_deg = Norm2(n.head_brake_end_deg[0] - prev.head[0],
                                  n.head_brake_end_deg[1] - prev.head[1]);
  n.gaze_brake_travel_deg = Norm2(n.gaze_brake_end_deg[0] - prev.gaze[0],
                                  n.gaze_brake_end_deg[1] - prev.gaze[1]);
  n.gaze_motion_end_s =
      std::max(n.desired_gaze.end_s, n.gaze_braking ? n.gaze_brake_s : 0.0);
  n.head_motion_end_s =
      std::max(s->head_movement.end_s, n.head_braking ? n.head_brake_s : 0.0);
  CoordinateNaturalShift(range, s);
  // Life: the corrective saccade from where the primary lands to the
  // target, landing a draw's time after the primary's end.
  ShiftLifePlan& life = s->life;
  if (life.correcting) {
    for (int c = 0; c < 2; ++c) {
      life.correction_deg[c] =
          target[c] - (n.gaze_brake_end_deg[c] + n.gaze_change_deg[c]);
    }
    life.correction_norm_deg =
        Norm2(life.correction_deg[0], life.correction_deg[1]);
    const double d = internal::SmallSaccadeDurationS(life.correction_norm_deg);
    life.correction.duration_s = d;
    life.correction.end_s = n.desired_gaze.end_s + life.correction.end_s;
    life.correction.start_s = life.correction.end_s - d;
    life.correction_skew = SaccadeSkew(d);
    n.gaze_motion_end_s = std::max(n.gaze_motion_end_s, life.correction.end_s);
  }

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
    return InsideSoftLimitBand(range, WidthOf(*s, pos),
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

// Fills free_eye (EvaluateShift's) for the eye's demand (yaw, pitch), its
// margin in free_eye[2] on entry: an eye within the margin of the demand
// stays inside the band's inner edge (normalised radius 1 - w0 / OMR; the
// range itself in GAZE_LOCKED) when the demand's radius plus the margin
// over the smaller semi-axis is below it, and 2 says so; else GAZE_LOCKED's
// 0 (the clamp), or NATURAL's 1 with the widths, `width()` asked only then.
template <typename Width>
inline void SetFreeEye(SynthesisMode mode, const OculomotorRange& range,
                       const ShiftPlan& s, double yaw, double pitch,
                       Width width, double* free_eye) {
  const double margin = free_eye[2];
  free_eye[0] = yaw;
  free_eye[1] = pitch;
  const bool natural = mode == SynthesisMode::kNatural;
  if (InsideWithMargin(range, yaw, pitch, margin,
                       natural ? s.natural.width_full_deg : 0.0)) {
    free_eye[2] = 2.0;
  } else if (natural) {
    free_eye[2] = 1.0;
    free_eye[3] = s.natural.width_full_deg;
    free_eye[4] = width();
  } else {
    free_eye[2] = 0.0;
  }
}

void EvaluateNaturalShift(const ShiftPlan& s, const OculomotorRange& range,
                          double tau, Frame* f, double* free_eye) {
  const NaturalPositions pos = NaturalPositionsAt(s, tau);
  double eye_yaw, eye_pitch;
  NaturalEye(s, pos, range, &eye_yaw, &eye_pitch);
  if (free_eye != nullptr) {
    // The demand and the soft limit's widths, for each eye's own limit.
    SetFreeEye(
        SynthesisMode::kNatural, range, s, pos.gaze[0] - pos.head[0],
        pos.gaze[1] - pos.head[1], [&] { return WidthOf(s, pos); }, free_eye);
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
      SetFreeEye(
          mode, range, s, eye_yaw, eye_pitch, [] { return 0.0; }, free_eye);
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

// The time from which shift `s` has settled (ShiftPlan::settled_s): the end
// of every part EvaluateShift reads in `mode`.
double SettledTime(const ShiftPlan& s, SynthesisMode mode) {
  if (s.pursuit != nullptr) return kInfinity;
  double t =
      std::max({s.head_movement.end_s, s.eye_saccade.end_s, s.eye_vor.end_s});
  if (mode == SynthesisMode::kNatural) {
    const NaturalShiftPlan& n = s.natural;
    t = std::max(
        {t, n.desired_gaze.end_s, n.gaze_motion_end_s, n.head_motion_end_s});
    if (n.head_braking) t = std::max(t, n.head_brake_s);
    if (n.gaze_braking) t = std::max(t, n.gaze_brake_s);
    if (n.width_blend) t = std::max(t, n.width_blend_s);
    if (s.life.correcting) t = std::max(t, s.life.correction.end_s);
  }
  return t;
}

// Fills s->settled_* by evaluating it once where it settles.
void SettleShift(SynthesisMode mode, const OculomotorRange& range,
                 ShiftPlan* s) {
  s->settled_s = SettledTime(*s, mode);
  if (s->settled_s == kInfinity) return;
  // An infinite margin asks EvaluateShift for the demand and the widths.
  double free_eye[5] = {0.0, 0.0, kInfinity, 0.0, 0.0};
  EvaluateShift(*s, mode, range, s->settled_s, &s->settled, free_eye);
  s->settled_demand_deg[0] = free_eye[0];
  s->settled_demand_deg[1] = free_eye[1];
  s->settled_width_deg = free_eye[4];
}

// EvaluateShift, from the settled values once tau >= settled_s: the same
// bits.
inline void EvaluateSettling(const ShiftPlan& s, SynthesisMode mode,
                             const OculomotorRange& range, double tau, Frame* f,
                             double* free_eye) {
  if (!(tau >= s.settled_s)) {
    EvaluateShift(s, mode, range, tau, f, free_eye);
    return;
  }
  const Frame& c = s.settled;
  f->head_yaw_deg = c.head_yaw_deg;
  f->eye_yaw_deg = c.eye_yaw_deg;
  f->gaze_yaw_deg = c.gaze_yaw_deg;
  f->head_pitch_deg = c.head_pitch_deg;
  f->eye_pitch_deg = c.eye_pitch_deg;
  f->gaze_pitch_deg = c.gaze_pitch_deg;
  f->eye_phase = c.eye_phase;
  f->head_phase = c.head_phase;
  if (free_eye == nullptr) return;
  SetFreeEye(
      mode, range, s, s.settled_demand_deg[0], s.settled_demand_deg[1],
      [&] { return s.settled_width_deg; }, free_eye);
}

// The fixational offset (microsaccades, drift, and the handover of the
// previous shift's) of shift k at local time tau, with its velocity.
struct FixationalOffset {
  double p[2] = {0.0, 0.0}, v[2] = {0.0, 0.0};
};
inline FixationalOffset FixationalOffsetAt(uint64_t seed, const ShiftPlan& s,
                                           size_t k, double tau) {
  FixationalOffset o;
  const internal::FixationalMotion m = internal::FixationalMotionAt(
      s.life.micro_slots, seed, k, s.life.fixation_start_s, s.onset_s + tau);
  for (int c = 0; c < 2; ++c) {
    o.p[c] = m.p[c];
    o.v[c] = m.v[c];
  }
  // The handover, dropped once it is below 1e-15 of its velocity's degree
  // (40 time constants).
  const double* v0 = s.life.handover_v;
  if ((v0[0] != 0.0 || v0[1] != 0.0) && tau < 40.0 * internal::kLifeHandoverS) {
    const double fade = std::exp(-tau / internal::kLifeHandoverS);
    for (int c = 0; c < 2; ++c) {
      o.p[c] += v0[c] * tau * fade;
      o.v[c] += v0[c] * fade * (1.0 - tau / internal::kLifeHandoverS);
    }
  }
  return o;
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
  GazePlan g = *made;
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
    // Life (docs/model.md, "Life"): each draw keyed by k alone.
    const Life& life = script.life;
    double aim_scale = 1.0;
    if (life.variability) {
      // The eye's latency varies, the head's onset moving with it.
      const double t_e2 = g.natural.desired_gaze.start_s;
      const double delta =
          t_e2 * internal::LatencyFactor(script.seed, k) - t_e2;
      g.natural.desired_gaze.start_s = t_e2 + delta;
      g.natural.desired_gaze.end_s =
          g.natural.desired_gaze.start_s + g.natural.desired_gaze.duration_s;
      s.head_movement.start_s = std::max(0.0, s.head_movement.start_s + delta);
      s.head_movement.end_s =
          s.head_movement.start_s + s.head_movement.duration_s;
      aim_scale *= internal::AmplitudeFactor(script.seed, k);
    }
    if (life.corrective_saccades &&
        s.amplitude_deg > internal::kCorrectiveMinDeg) {
      aim_scale *= 1.0 - internal::UndershootFraction(script.seed, k);
      s.life.correcting = true;
      // PlanNaturalShift places it from the primary's end.
      s.life.correction.end_s = internal::CorrectionLandingS(script.seed, k);
    }
    PlanNaturalShift(g, motion, range, aim_scale, &s);
  }
  return s;
}

// The frame at clip time t, index left for the caller; the eyelid's
// closure only if `lids` (EvaluateScriptFrames fills it per run).
inline void EvaluateScript(const internal::ScriptPlanData& plan, double t,
                           Frame* f, internal::ScriptCursor* cursor,
                           bool lids = true) {
  f->time_s = t;
  bool per_eye = false;  // Set by the targets in space.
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
    const bool micro = plan.script.life.microsaccades;
    FixationalOffset o;
    if (micro) {
      o = FixationalOffsetAt(plan.script.seed, s, static_cast<size_t>(k),
                             t - s.onset_s);
    }
    double free_eye[5];
    if (clamp_eyes) {
      // Each eye's limit sees the fixational offset too: it widens the
      // margin within which the limit is skipped.
      free_eye[2] = plan.space.shifts[cursor->shift].max_correction_deg;
      if (micro) free_eye[2] += std::fabs(o.p[0]) + std::fabs(o.p[1]);
    }
    EvaluateSettling(s, plan.script.mode, plan.oculomotor_range, t - s.onset_s,
                     f, clamp_eyes ? free_eye : nullptr);
    if (micro) {
      f->eye_yaw_deg += o.p[0];
      f->eye_pitch_deg += o.p[1];
      f->gaze_yaw_deg = f->head_yaw_deg + f->eye_yaw_deg + 0.0;
      f->gaze_pitch_deg = f->head_pitch_deg + f->eye_pitch_deg + 0.0;
      if (clamp_eyes) {
        free_eye[0] += o.p[0];
        free_eye[1] += o.p[1];
      }
    }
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
      per_eye = true;
    }
  }
  if (!per_eye) {
    // Targets at infinity: both eyes turn alike.
    f->left_eye_yaw_deg = f->eye_yaw_deg;
    f->right_eye_yaw_deg = f->eye_yaw_deg;
    f->left_eye_pitch_deg = f->eye_pitch_deg;
    f->right_eye_pitch_deg = f->eye_pitch_deg;
  }
  const Life& life = plan.script.life;
  if (life.lids_follow_gaze) {
    f->upper_lid_deg = internal::UpperLidOf(f->eye_pitch_deg);
  }
  if (lids) {
    f->eyelid_closure = EyelidClosureAt(plan.blinks, t, &cursor->blinks);
    if (life.blink_eye_dip && f->eyelid_closure > 0.0) {
      internal::ApplyBlinkDip(f->eyelid_closure, f);
    }
  }
}

// Plans path target k's pursuit (pursuit.h) on its shift *s, just planned
// toward the path's first key from the eye midpoint `midpoint`, and makes
// the shift last until the pursuit has settled.
void AttachPursuit(const GazeScript& script, size_t k, const Vec3& midpoint,
                   ShiftPlan* s) {
  const GazeTarget& t = script.targets[k];
  // Planned as if no target followed (a later onset cuts the shift's frames,
  // not its plan), so that a live clip, which does not know the next onset,
  // plans it the same.
  const double horizon = script.end_time_s > 0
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
  const bool micro =
      script.mode == SynthesisMode::kNatural && script.life.microsaccades;
  double handover_v[2] = {0.0, 0.0};
  if (k > 0) {
    const ShiftPlan& previous = plan->shifts[k - 1];
    const double tau = script.targets[k].onset_s - previous.onset_s;
    Frame f;
    EvaluateShift(previous, script.mode, plan->oculomotor_range, tau, &f);
    pose = PoseOf(f);
    if (script.mode == SynthesisMode::kNatural) {
      motion = NaturalMotionAt(previous, tau);
    }
    if (micro) {
      // The fixational offset at this onset becomes part of the pose the
      // next shift starts from; its velocity fades out over the shift.
      const FixationalOffset o =
          FixationalOffsetAt(script.seed, previous, k - 1, tau);
      pose.eye_yaw_deg += o.p[0];
      pose.eye_pitch_deg += o.p[1];
      for (int c = 0; c < 2; ++c) {
        motion.gaze[c] += o.p[c];
        handover_v[c] = o.v[c];
      }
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
  if (micro) {
    shift->life.fixation_start_s = shift->onset_s + shift->eye_saccade.end_s +
                                   internal::kMicrosaccadeDelayS;
    shift->life.handover_v[0] = handover_v[0];
    shift->life.handover_v[1] = handover_v[1];
  }
  if (!target.path.empty()) {
    AttachPursuit(script, k, midpoint, &*shift);
  }
  SettleShift(script.mode, plan->oculomotor_range, &*shift);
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
  plan.blinks = MakeEmptyBlinkPlan(script.blinks, script.seed,
                                   script.blink_rate_per_min > 0
                                       ? script.blink_rate_per_min
                                       : kDefaultBlinkRatePerMin);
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
  // Each fixation's microsaccades are drawn once here for frames to read (a
  // cache: a frame past them draws the same bits itself).
  if (script.mode == SynthesisMode::kNatural && script.life.microsaccades) {
    for (size_t k = 0; k < k_count; ++k) {
      ShiftPlan& shift = plan.shifts[k];
      const double until =
          k + 1 < k_count ? plan.onsets_s[k + 1] : plan.end_time_s;
      shift.life.micro_slots = internal::MicroSlotsUntil(
          script.seed, k, shift.life.fixation_start_s, until);
    }
  }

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
                          absl::Span<Frame> out, ScriptCursor* cursor) {
  for (size_t i = 0; i < out.size(); ++i) {
    Frame& f = out[i];
    f = Frame();
    f.index = first + static_cast<uint32_t>(i);
    EvaluateScript(plan, static_cast<double>(f.index) / plan.script.fps, &f,
                   cursor);
  }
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
          // A frame inside two blinks is visited twice: the dip applies
          // once, to the frame as evaluated without it.
          if (f.time_s >= blink.start_s && f.eyelid_closure == 0.0) {
            f.eyelid_closure =
                EyelidClosureAt(plan.blinks, f.time_s, &cursor.blinks);
            if (plan.script.life.blink_eye_dip && f.eyelid_closure > 0.0) {
              internal::ApplyBlinkDip(f.eyelid_closure, &f);
            }
          }
        }
      });
}

}  // namespace internal
}  // namespace headeye
