// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// Targets in space: the rig's geometry, the checks of points, paths and
// the rig, and the per-eye corrections (model/internal/space.h).

#include "model/internal/space.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "absl/strings/cord.h"
#include "absl/strings/str_cat.h"
#include "headeye/model/limits.h"
#include "headeye/model/numbers.h"
#include "headeye/model/request.h"
#include "model/internal/profiles.h"
#include "model/internal/pursuit.h"

namespace headeye::internal {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegPerRad = 180.0 / kPi;
constexpr double kRadPerDeg = kPi / 180.0;

absl::Status Invalid(const std::string& path, const std::string& message) {
  absl::Status status = absl::InvalidArgumentError(message);
  status.SetPayload(kFieldPayloadUrl, absl::Cord(path));
  return status;
}

constexpr const FieldLimit& Limit(std::string_view name) {
  return *FindLimit(kGazeScriptLimits, name);
}

std::string VecText(const Vec3& v) {
  return absl::StrCat("(", FormatShortest(v.x_m), ", ", FormatShortest(v.y_m),
                      ", ", FormatShortest(v.z_m), ")");
}

// A point (a target's position or a path key's): finite coordinates, at
// least kMinPointDistanceM from the eye midpoint at rest, and seen from it
// inside the targets' yaw and pitch ranges.
absl::Status ValidatePoint(const Vec3& p, const RigGeometry& rig,
                           const std::string& path) {
  const FieldLimit& coordinate = Limit("targets[k].position.x_m");
  for (const auto& [axis, value] :
       {std::pair{"x_m", p.x_m}, std::pair{"y_m", p.y_m},
        std::pair{"z_m", p.z_m}}) {
    if (!WithinLimit(coordinate, value)) {
      return Invalid(
          path,
          absl::StrCat(path, ".", axis, " must be a finite number in ",
                       RangeText(coordinate), "; got ", FormatShortest(value)));
    }
  }
  const Vec3& m = rig.eye_midpoint;
  const double distance =
      std::hypot(p.x_m - m.x_m, p.y_m - m.y_m, p.z_m - m.z_m);
  if (!(distance >= kMinPointDistanceM)) {
    return Invalid(path, absl::StrCat(path, " must be at least ",
                                      FormatShortest(kMinPointDistanceM),
                                      " metres from the eye midpoint at rest ",
                                      VecText(m), "; got ", VecText(p), ", ",
                                      FormatShortest(distance), " m from it"));
  }
  const Direction d = DirectionFrom(m, p);
  if (!(std::fabs(d.yaw_deg) <= kMaxAbsAngleDeg &&
        std::fabs(d.pitch_deg) <= kMaxAbsPitchDeg)) {
    return Invalid(
        path,
        absl::StrCat(path, " must lie, seen from the eye midpoint at rest ",
                     VecText(m), ", within yaw [-",
                     FormatShortest(kMaxAbsAngleDeg), ", ",
                     FormatShortest(kMaxAbsAngleDeg), "] and pitch [-",
                     FormatShortest(kMaxAbsPitchDeg), ", ",
                     FormatShortest(kMaxAbsPitchDeg), "] degrees; got ",
                     VecText(p), ", yaw ", FormatShortest(d.yaw_deg),
                     ", pitch ", FormatShortest(d.pitch_deg)));
  }
  return absl::OkStatus();
}

double Smooth(double tau, double start, double end) {
  if (!(end > start)) return tau >= end ? 1.0 : 0.0;
  return MinimumJerk((tau - start) / (end - start));
}

// The current target's complete terms (conjugate and disjunctive, per
// channel) for point p planned toward `planned`, at a head pose.
void CompleteTerms(const RigGeometry& rig, const Vec3& p,
                   const Direction& planned, bool conjugate, double yaw,
                   double pitch, double conj[2], double dif[4],
                   Fixation* fixation) {
  const Fixation f = FixationAt(rig, p, yaw, pitch);
  conj[0] = conjugate ? f.cyclopean.yaw_deg - planned.yaw_deg : 0.0;
  conj[1] = conjugate ? f.cyclopean.pitch_deg - planned.pitch_deg : 0.0;
  dif[0] = f.left.yaw_deg - f.cyclopean.yaw_deg;
  dif[1] = f.left.pitch_deg - f.cyclopean.pitch_deg;
  dif[2] = f.right.yaw_deg - f.cyclopean.yaw_deg;
  dif[3] = f.right.pitch_deg - f.cyclopean.pitch_deg;
  if (fixation != nullptr) *fixation = f;
}

// The previous target's complete correction at a head pose: what its eyes
// had once its blends were done.
void PreviousComplete(const SpacePlan& plan, const SpaceShift& s, double yaw,
                      double pitch, double out[4]) {
  if (!s.previous_point) {
    for (int i = 0; i < 4; ++i) out[i] = 0.0;
    return;
  }
  double conj[2], dif[4];
  CompleteTerms(plan.rig, s.previous_p, s.previous_planned, s.conjugate, yaw,
                pitch, conj, dif, nullptr);
  out[0] = conj[0] + dif[0];
  out[1] = conj[1] + dif[1];
  out[2] = conj[0] + dif[2];
  out[3] = conj[1] + dif[3];
}

// SpaceCorrections without the cache of the still part.
void Corrections(const SpacePlan& plan, const SpaceShift& s, double tau,
                 double yaw, double pitch, double out[4], Fixation* fixation) {
  const double wc = Smooth(tau, s.conj_start_s, s.conj_end_s);
  const double wv =
      s.vergence_end_s > s.vergence_start_s
          ? VergenceProfile((tau - s.vergence_start_s) /
                            (s.vergence_end_s - s.vergence_start_s))
          : (tau >= s.vergence_end_s ? 1.0 : 0.0);
  double conj[2] = {0, 0}, dif[4] = {0, 0, 0, 0};
  if (s.point && s.path != nullptr) {
    CompleteTerms(plan.rig, PathPointAt(*s.path, tau),
                  PathDirectionAt(*s.path, tau), s.conjugate, yaw, pitch, conj,
                  dif, fixation);
  } else if (s.point) {
    CompleteTerms(plan.rig, s.p, s.planned, s.conjugate, yaw, pitch, conj, dif,
                  fixation);
  }
  double pconj[2] = {0, 0}, pdif[4] = {0, 0, 0, 0};
  if (s.previous_point && (wc < 1.0 || wv < 1.0)) {
    CompleteTerms(plan.rig, s.previous_p, s.previous_planned, s.conjugate, yaw,
                  pitch, pconj, pdif, nullptr);
  }
  for (int i = 0; i < 4; ++i) {
    const int axis = i & 1;
    out[i] = ((1.0 - wc) * pconj[axis] + wc * conj[axis]) +
             ((1.0 - wv) * pdif[i] + wv * dif[i]);
  }
  if (s.residual && tau < kResidualFadeS) {
    const double fade = 1.0 - MinimumJerk(tau / kResidualFadeS);
    for (int i = 0; i < 4; ++i) {
      out[i] += (s.residual_deg[i] + s.residual_deg_s[i] * tau) * fade;
    }
  }
}

// The tabulated channels at tau in [0, still_s): cubic Hermite between the
// knots around it.
__attribute__((always_inline)) inline void HermiteAt(const SpaceShift& s,
                                                     double tau, double* v) {
  const double x = std::max(tau, 0.0) / s.knot_s;
  const size_t last = s.knots.size() - 1;
  const size_t i = std::min(static_cast<size_t>(x), last - 1);
  const double u = x - static_cast<double>(i);
  const SpaceKnot& a = s.knots[i];
  const SpaceKnot& b = s.knots[i + 1];
  const double u2 = u * u, u3 = u2 * u;
  const double h00 = 2 * u3 - 3 * u2 + 1, h10 = (u3 - 2 * u2 + u) * s.knot_s;
  const double h01 = -2 * u3 + 3 * u2, h11 = (u3 - u2) * s.knot_s;
  for (int c = 0; c < kSpaceChannels; ++c) {
    v[c] =
        h00 * a.value[c] + h10 * a.rate[c] + h01 * b.value[c] + h11 * b.rate[c];
  }
}

}  // namespace

RigGeometry RigGeometryOf(const Rig& rig) {
  RigGeometry g;
  g.half_interocular_m =
      (rig.interocular_m > 0 ? rig.interocular_m : kDefaultInterocularM) / 2;
  g.eye_midpoint = rig.eye_midpoint.value_or(kDefaultEyeMidpoint);
  return g;
}

Direction DirectionFrom(const Vec3& from, const Vec3& to) {
  const double dx = to.x_m - from.x_m;
  const double dy = to.y_m - from.y_m;
  const double dz = to.z_m - from.z_m;
  return {std::atan2(dx, dz) * kDegPerRad,
          std::atan2(dy, std::hypot(dx, dz)) * kDegPerRad};
}

Vec3 EyeMidpointAt(const RigGeometry& rig, double head_yaw_deg,
                   double head_pitch_deg) {
  const double cy = std::cos(head_yaw_deg * kRadPerDeg);
  const double sy = std::sin(head_yaw_deg * kRadPerDeg);
  const double cp = std::cos(head_pitch_deg * kRadPerDeg);
  const double sp = std::sin(head_pitch_deg * kRadPerDeg);
  const Vec3& m = rig.eye_midpoint;
  // Rx(-pitch), then Ry(yaw).
  const double y = m.y_m * cp + m.z_m * sp;
  const double z = -m.y_m * sp + m.z_m * cp;
  return {m.x_m * cy + z * sy, y, -m.x_m * sy + z * cy};
}

Fixation FixationAt(const RigGeometry& rig, const Vec3& p, double head_yaw_deg,
                    double head_pitch_deg) {
  const double cy = std::cos(head_yaw_deg * kRadPerDeg);
  const double sy = std::sin(head_yaw_deg * kRadPerDeg);
  const double cp = std::cos(head_pitch_deg * kRadPerDeg);
  const double sp = std::sin(head_pitch_deg * kRadPerDeg);
  const Vec3& m = rig.eye_midpoint;
  const double my = m.y_m * cp + m.z_m * sp;
  const double mz0 = -m.y_m * sp + m.z_m * cp;
  const Vec3 mid = {m.x_m * cy + mz0 * sy, my, -m.x_m * sy + mz0 * cy};
  // R * (h, 0, 0) = (h cos yaw, 0, -h sin yaw): the eyes' offset from the
  // midpoint does not depend on the pitch.
  const double ox = rig.half_interocular_m * cy;
  const double oz = -rig.half_interocular_m * sy;
  Fixation f;
  f.left = DirectionFrom({mid.x_m + ox, mid.y_m, mid.z_m + oz}, p);
  f.right = DirectionFrom({mid.x_m - ox, mid.y_m, mid.z_m - oz}, p);
  f.cyclopean = {(f.left.yaw_deg + f.right.yaw_deg) / 2,
                 (f.left.pitch_deg + f.right.pitch_deg) / 2};
  f.from_midpoint = DirectionFrom(mid, p);
  f.distance_m = std::hypot(p.x_m - mid.x_m, p.y_m - mid.y_m, p.z_m - mid.z_m);
  return f;
}

absl::Status ValidateRig(const Rig& rig) {
  if (absl::Status s = CheckField(Limit(kRigInterocularField),
                                  kRigInterocularField, rig.interocular_m);
      !s.ok()) {
    return s;
  }
  if (rig.eye_midpoint.has_value()) {
    const FieldLimit& limit = Limit(kRigEyeMidpointXField);
    for (const auto& [field, value] :
         {std::pair{kRigEyeMidpointXField, rig.eye_midpoint->x_m},
          std::pair{kRigEyeMidpointYField, rig.eye_midpoint->y_m},
          std::pair{kRigEyeMidpointZField, rig.eye_midpoint->z_m}}) {
      if (absl::Status s = CheckField(limit, field, value); !s.ok()) return s;
    }
  }
  return absl::OkStatus();
}

absl::Status ValidateTargetInSpace(const GazeScript& script, size_t k,
                                   const RigGeometry& rig,
                                   size_t* script_keys) {
  const GazeTarget& t = script.targets[k];
  const std::string target = absl::StrCat(kTargetsField, "[", k, "]");
  const std::string position = absl::StrCat(target, ".", kPositionField);
  const std::string path = absl::StrCat(target, ".", kPathField);
  const bool angle = t.yaw_deg != 0.0 || t.pitch_deg != 0.0;
  if (!t.path.empty()) {
    if (angle || t.position.has_value()) {
      return Invalid(
          path, absl::StrCat(path, " must be the target's only direction: ",
                             target, ".yaw_deg, .pitch_deg and .position ",
                             "must be unset with a path; got ",
                             t.position.has_value() ? "a position" : "an angle",
                             " too"));
    }
  } else if (t.position.has_value()) {
    if (angle) {
      return Invalid(
          position,
          absl::StrCat(position, " and an angle are exclusive: ", target,
                       ".yaw_deg and .pitch_deg must be 0 with a position; "
                       "got yaw ",
                       FormatShortest(t.yaw_deg), ", pitch ",
                       FormatShortest(t.pitch_deg)));
    }
    return ValidatePoint(*t.position, rig, position);
  }
  if (t.path.empty()) return absl::OkStatus();

  if (script.mode != SynthesisMode::kNatural) {
    return Invalid(path, absl::StrCat(path,
                                      " (a moving target) needs mode NATURAL; "
                                      "got ",
                                      script.mode == SynthesisMode::kPaper
                                          ? "PAPER"
                                          : "GAZE_LOCKED"));
  }
  if (absl::Status s = CheckField(Limit("targets[k].path"), path,
                                  static_cast<double>(t.path.size()));
      !s.ok()) {
    return s;
  }
  *script_keys += t.path.size();
  if (*script_keys > kMaxScriptPathKeys) {
    return Invalid(path, absl::StrCat("a script's paths must hold at most ",
                                      kMaxScriptPathKeys, " keys in all; ",
                                      path, " brings them to ", *script_keys));
  }
  const FieldLimit& time = Limit("targets[k].path[j].time_s");
  const bool points = t.path[0].position.has_value();
  for (size_t j = 0; j < t.path.size(); ++j) {
    const TargetKey& key = t.path[j];
    const std::string key_path = absl::StrCat(path, "[", j, "]");
    const std::string time_path = absl::StrCat(key_path, ".", kTimeField);
    if (absl::Status s = CheckField(time, time_path, key.time_s); !s.ok()) {
      return s;
    }
    if (j == 0 && key.time_s != 0.0) {
      return Invalid(time_path, absl::StrCat(time_path,
                                             " must be 0 (a path starts at "
                                             "the target's onset); got ",
                                             FormatShortest(key.time_s)));
    }
    if (j > 0 && !(key.time_s > t.path[j - 1].time_s)) {
      return Invalid(
          time_path,
          absl::StrCat(time_path, " must be greater than ", path, "[", j - 1,
                       "].time_s (keys strictly increasing); got ",
                       FormatShortest(key.time_s), " after ",
                       FormatShortest(t.path[j - 1].time_s)));
    }
    if (key.position.has_value() != points) {
      return Invalid(
          path, absl::StrCat(path,
                             " must hold keys of one kind, all points "
                             "or all angles; ",
                             key_path, " is ",
                             key.position.has_value() ? "a point" : "an angle",
                             " after ", points ? "points" : "angles"));
    }
    if (points) {
      if (key.yaw_deg != 0.0 || key.pitch_deg != 0.0) {
        return Invalid(absl::StrCat(key_path, ".", kPositionField),
                       absl::StrCat(key_path,
                                    ".position and an angle are "
                                    "exclusive: yaw_deg and "
                                    "pitch_deg must be 0; got yaw ",
                                    FormatShortest(key.yaw_deg), ", pitch ",
                                    FormatShortest(key.pitch_deg)));
      }
      if (absl::Status s = ValidatePoint(
              *key.position, rig, absl::StrCat(key_path, ".", kPositionField));
          !s.ok()) {
        return s;
      }
    } else {
      for (const auto& [row, field, value] :
           {std::tuple{"targets[k].yaw_deg", kYawField, key.yaw_deg},
            std::tuple{"targets[k].pitch_deg", kPitchField, key.pitch_deg}}) {
        if (absl::Status s = CheckField(
                Limit(row), absl::StrCat(key_path, ".", field), value);
            !s.ok()) {
          return s;
        }
      }
    }
  }
  return absl::OkStatus();
}

double VergenceProfile(double u) {
  constexpr double a = kVergenceRampFraction;
  constexpr double scale = 1.0 / (1.0 - a);
  if (u <= 0.0) return 0.0;
  if (u >= 1.0) return 1.0;
  const auto ramp = [](double x) {
    return (x / 2 - a / (2 * kPi) * std::sin(kPi * x / a)) * scale;
  };
  if (u < a) return ramp(u);
  if (u > 1.0 - a) return 1.0 - ramp(1.0 - u);
  return (a / 2 + (u - a)) * scale;
}

SpaceShift PlanSpaceShift(const SpacePlan& plan, const SpaceShiftInput& in,
                          const SpaceShift* previous, double previous_onset_s,
                          absl::FunctionRef<HeadPose(double)> head_now,
                          absl::FunctionRef<HeadPose(double)> head_before) {
  SpaceShift s;
  s.conjugate = in.conjugate;
  s.planned = in.planned;
  if (in.target->position.has_value()) {
    s.point = true;
    s.p = *in.target->position;
  }
  if (in.path != nullptr && in.path->points) {
    s.point = true;
    s.path = in.path;
    s.p = in.path->key_points.front();
  }
  const HeadPose h0 = head_now(in.onset_s);
  // The correction the eyes have at the onset, and the previous target.
  double now[4] = {0, 0, 0, 0};
  if (previous != nullptr) {
    s.previous_point = previous->point;
    s.previous_p = previous->p;
    s.previous_planned = previous->planned;
    if (previous->path != nullptr) {
      // Where the moving point was at this onset.
      s.previous_p =
          PathPointAt(*previous->path, in.onset_s - previous_onset_s);
      s.previous_planned =
          PathDirectionAt(*previous->path, in.onset_s - previous_onset_s);
    }
    const auto residual_at = [&](double t, double r[4]) {
      const HeadPose h = head_before(t);
      double actual[4], complete[4];
      SpaceCorrections(plan, *previous, t - previous_onset_s, h.yaw_deg,
                       h.pitch_deg, actual, nullptr);
      PreviousComplete(plan, s, h.yaw_deg, h.pitch_deg, complete);
      for (int i = 0; i < 4; ++i) r[i] = actual[i] - complete[i];
      for (int i = 0; i < 4; ++i) now[i] = actual[i];
    };
    if (in.onset_s - previous_onset_s < previous->still_s) {
      // Unfinished: carry the rest, with its rate (a backward difference),
      // so the eyes stay C1 through the onset.
      constexpr double kStepS = 1e-5;
      double before[4];
      residual_at(in.onset_s - kStepS, before);
      residual_at(in.onset_s, s.residual_deg);
      for (int i = 0; i < 4; ++i) {
        s.residual_deg_s[i] = (s.residual_deg[i] - before[i]) / kStepS;
        s.residual = s.residual || s.residual_deg[i] != 0.0 ||
                     s.residual_deg_s[i] != 0.0;
      }
    } else {
      residual_at(in.onset_s, s.residual_deg);
      for (int i = 0; i < 4; ++i) s.residual_deg[i] = 0.0;
    }
  }
  // The conjugate part lands with the saccade.
  s.conj_start_s = in.saccade_start_s;
  s.conj_end_s = std::max(in.saccade_start_s, in.saccade_end_s);
  // Vergence from its value at the onset to the target's there.
  // The target's vergence changes as the head turns (a near point's
  // distance to the eyes does): the larger change, to its value at the
  // onset pose or at the head's end, sets the duration.
  double change = 0.0;
  const double vergence_now = now[0] - now[2];
  if (s.point) {
    const HeadPose h1 = head_now(in.onset_s + in.head_stop_s);
    for (const HeadPose& h : {h0, h1}) {
      const Fixation f = FixationAt(plan.rig, s.p, h.yaw_deg, h.pitch_deg);
      change = std::max(
          change, std::fabs(f.left.yaw_deg - f.right.yaw_deg - vergence_now));
    }
  } else {
    change = std::fabs(vergence_now);
  }
  const double shortest = in.amplitude_deg < kDepthAloneAmplitudeDeg
                              ? kVergenceMinAloneS
                              : kVergenceMinWithSaccadeS;
  const double duration =
      change == 0.0 ? 0.0
                    : std::clamp(change / ((1.0 - kVergenceRampFraction) *
                                           kVergencePlanVelocityDegS),
                                 shortest, kVergenceMaxS);
  s.vergence_start_s = in.saccade_start_s;
  s.vergence_end_s = in.saccade_start_s + duration;

  s.still_s = std::max({in.head_stop_s, s.conj_end_s, s.vergence_end_s,
                        s.residual ? kResidualFadeS : 0.0});
  const HeadPose hs = head_now(in.onset_s + s.still_s);
  Corrections(plan, s, s.still_s, hs.yaw_deg, hs.pitch_deg, s.still,
              &s.still_fixation);
  // Nothing to tabulate where both targets are at infinity (the
  // corrections are 0 and cost nothing).
  if (s.still_s > 0.0 && (s.point || s.previous_point || s.residual)) {
    const auto exact = [&](double tau, double v[kSpaceChannels]) {
      tau = std::clamp(tau, 0.0, s.still_s);
      const HeadPose h = head_now(in.onset_s + tau);
      Fixation f;
      Corrections(plan, s, tau, h.yaw_deg, h.pitch_deg, v, &f);
      v[4] = f.from_midpoint.yaw_deg;
      v[5] = f.from_midpoint.pitch_deg;
      v[6] = f.distance_m;
    };
    const size_t m =
        static_cast<size_t>(std::ceil(s.still_s / kSpaceKnotS - 1e-9));
    const size_t count = std::max<size_t>(m, 1);
    s.knot_s = s.still_s / static_cast<double>(count);
    s.knots.resize(count + 1);
    constexpr double kStepS = 1e-5;
    for (size_t i = 0; i <= count; ++i) {
      const double tau =
          i == count ? s.still_s : static_cast<double>(i) * s.knot_s;
      SpaceKnot& k = s.knots[i];
      exact(tau, k.value);
      // One-sided at the ends (the rate at the onset from the right, at
      // still_s from the left).
      double lo[kSpaceChannels], hi[kSpaceChannels];
      const double a = i == 0 ? tau : tau - kStepS;
      const double b = i == count ? tau : tau + kStepS;
      exact(a, lo);
      exact(b, hi);
      for (int c = 0; c < kSpaceChannels; ++c) {
        k.rate[c] = (hi[c] - lo[c]) / (b - a);
      }
    }
  }
  const auto widest = [&](const double* c) {
    s.max_correction_deg =
        std::max({s.max_correction_deg, std::fabs(c[0]) + std::fabs(c[1]),
                  std::fabs(c[2]) + std::fabs(c[3])});
  };
  widest(s.still);
  for (const SpaceKnot& k : s.knots) widest(k.value);
  // Hermite between knots can pass them slightly; and the untabulated
  // corrections (angle targets both) are 0.
  s.max_correction_deg = 1.25 * s.max_correction_deg + 0.01;
  return s;
}

void SpaceCorrections(const SpacePlan& plan, const SpaceShift& s, double tau,
                      double head_yaw_deg, double head_pitch_deg, double out[4],
                      Fixation* fixation) {
  if (tau >= s.still_s) {
    for (int i = 0; i < 4; ++i) out[i] = s.still[i];
    if (fixation != nullptr) *fixation = s.still_fixation;
    return;
  }
  if (!s.knots.empty()) {
    double v[kSpaceChannels];
    HermiteAt(s, tau, v);
    for (int c = 0; c < 4; ++c) out[c] = v[c];
    if (fixation != nullptr) {
      fixation->from_midpoint = {v[4], v[5]};
      fixation->distance_m = v[6];
    }
    return;
  }
  Fixation unused;
  Corrections(plan, s, tau, head_yaw_deg, head_pitch_deg, out,
              fixation != nullptr ? fixation : &unused);
}

void ApplySpace(const SpacePlan& plan, const SpaceShift& s, double tau,
                double saccade_end_s, Frame* f, const double* free_eye,
                const OculomotorRange* range) {
  // SpaceCorrections' values, read without the Fixation in between.
  double c[4];
  double target_yaw, target_pitch, distance;
  if (tau >= s.still_s) {
    for (int i = 0; i < 4; ++i) c[i] = s.still[i];
    target_yaw = s.still_fixation.from_midpoint.yaw_deg;
    target_pitch = s.still_fixation.from_midpoint.pitch_deg;
    distance = s.still_fixation.distance_m;
  } else if (!s.knots.empty()) {
    double v[kSpaceChannels];
    HermiteAt(s, tau, v);
    for (int i = 0; i < 4; ++i) c[i] = v[i];
    target_yaw = v[4];
    target_pitch = v[5];
    distance = v[6];
  } else if (!s.point && !s.previous_point && !s.residual) {
    // Both targets at infinity: Corrections' blends of zeros, +0 exactly.
    for (int i = 0; i < 4; ++i) c[i] = 0.0;
    target_yaw = target_pitch = distance = 0.0;  // Unused without a point.
  } else {
    Fixation fx;
    Corrections(plan, s, tau, f->head_yaw_deg, f->head_pitch_deg, c, &fx);
    target_yaw = fx.from_midpoint.yaw_deg;
    target_pitch = fx.from_midpoint.pitch_deg;
    distance = fx.distance_m;
  }
  const double eye_yaw = f->eye_yaw_deg;
  const double eye_pitch = f->eye_pitch_deg;
  if (free_eye != nullptr) {
    double ly = free_eye[0] + c[0], lp = free_eye[1] + c[1];
    double ry = free_eye[0] + c[2], rp = free_eye[1] + c[3];
    if (free_eye[2] == 2.0) {
      // Both eyes are well inside: the limit leaves them alone.
    } else if (free_eye[2] == 0.0) {
      ClampToOculomotorRange(*range, &ly, &lp);
      ClampToOculomotorRange(*range, &ry, &rp);
    } else {
      // NATURAL's C1 soft limit, as NaturalEye applies it to one eye.
      if (!InsideSoftLimitBand(*range, free_eye[3], ly, lp)) {
        SoftLimitToOculomotorRange(*range, free_eye[4], &ly, &lp);
      }
      if (!InsideSoftLimitBand(*range, free_eye[3], ry, rp)) {
        SoftLimitToOculomotorRange(*range, free_eye[4], &ry, &rp);
      }
    }
    f->left_eye_yaw_deg = ly + 0.0;
    f->left_eye_pitch_deg = lp + 0.0;
    f->right_eye_yaw_deg = ry + 0.0;
    f->right_eye_pitch_deg = rp + 0.0;
  } else {
    f->left_eye_yaw_deg = eye_yaw + c[0] + 0.0;
    f->left_eye_pitch_deg = eye_pitch + c[1] + 0.0;
    f->right_eye_yaw_deg = eye_yaw + c[2] + 0.0;
    f->right_eye_pitch_deg = eye_pitch + c[3] + 0.0;
  }
  f->eye_yaw_deg = (f->left_eye_yaw_deg + f->right_eye_yaw_deg) / 2 + 0.0;
  f->eye_pitch_deg = (f->left_eye_pitch_deg + f->right_eye_pitch_deg) / 2 + 0.0;
  f->gaze_yaw_deg = f->head_yaw_deg + f->eye_yaw_deg + 0.0;
  f->gaze_pitch_deg = f->head_pitch_deg + f->eye_pitch_deg + 0.0;
  if (s.point) {
    f->target_yaw_deg = target_yaw + 0.0;
    f->target_pitch_deg = target_pitch + 0.0;
    f->fixation_distance_m = distance;
  }
  // Landed once the vergence has too.
  if (tau >= saccade_end_s && tau < s.vergence_end_s &&
      (f->eye_phase == EyePhase::kVor || f->eye_phase == EyePhase::kFixation)) {
    f->eye_phase = EyePhase::kSaccade;
  }
}

}  // namespace headeye::internal
