// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// Moving targets: smooth pursuit, catch-up saccades and the head's
// following, planned once (model/internal/pursuit.h).

#include "model/internal/pursuit.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <utility>

#include "model/internal/profiles.h"

namespace headeye::internal {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// The key segment holding tau: the last key at or before it (0 before the
// first), and the fraction along to the next (0 past the last).
struct Segment {
  size_t j;
  double u;
};
Segment SegmentAt(const PursuitPlan& plan, double tau) {
  const std::vector<double>& times = plan.key_times;
  const auto it = std::upper_bound(times.begin(), times.end(), tau);
  if (it == times.begin()) return {0, 0.0};
  const size_t j = static_cast<size_t>(it - times.begin()) - 1;
  if (j + 1 >= times.size()) return {j, 0.0};
  return {j, (tau - times[j]) / (times[j + 1] - times[j])};
}

// Lag of `v` toward `command` over one step, exactly for a constant
// command: returns the position change.
double LagStep(double command, double step, double lag, double* v) {
  const double a = std::exp(-step / lag);
  const double dp = command * step + (*v - command) * lag * (1.0 - a);
  *v = command + (*v - command) * a;
  return dp;
}

}  // namespace

double PursuitGain(double speed_deg_s) {
  if (speed_deg_s <= kPursuitGainKneeDegS) return kPursuitGainSlow;
  const double slope =
      (kPursuitGainSlow - kPursuitGainAt80) / (80.0 - kPursuitGainKneeDegS);
  return std::max(
      kPursuitGainFloor,
      kPursuitGainSlow - slope * (speed_deg_s - kPursuitGainKneeDegS));
}

Vec3 PathPointAt(const PursuitPlan& plan, double tau) {
  const Segment s = SegmentAt(plan, tau);
  const Vec3& a = plan.key_points[s.j];
  if (s.u == 0.0) return a;
  const Vec3& b = plan.key_points[s.j + 1];
  return {a.x_m + (b.x_m - a.x_m) * s.u, a.y_m + (b.y_m - a.y_m) * s.u,
          a.z_m + (b.z_m - a.z_m) * s.u};
}

Direction PathDirectionAt(const PursuitPlan& plan, double tau) {
  if (plan.points) return DirectionFrom(plan.midpoint, PathPointAt(plan, tau));
  const Segment s = SegmentAt(plan, tau);
  const Direction& a = plan.key_directions[s.j];
  if (s.u == 0.0) return a;
  const Direction& b = plan.key_directions[s.j + 1];
  return {a.yaw_deg + (b.yaw_deg - a.yaw_deg) * s.u,
          a.pitch_deg + (b.pitch_deg - a.pitch_deg) * s.u};
}

template <bool rates>
__attribute__((always_inline)) inline PursuitOffsets PursuitAtT(
    const PursuitPlan& plan, double tau) {
  PursuitOffsets out;
  if (!(tau > 0.0) || plan.knots.empty()) return out;
  // The smooth parts: cubic Hermite between the knots around tau.
  const double x = tau * kPerPursuitKnotS;
  const size_t last = plan.knots.size() - 1;
  if (x >= static_cast<double>(last)) {
    const PursuitKnot& k = plan.knots[last];
    for (int c = 0; c < 2; ++c) {
      out.g[c] = k.g[c];
      out.h[c] = k.h[c];
      if constexpr (rates) {
        out.gv[c] = k.gv[c];
        out.hv[c] = k.hv[c];
      }
    }
  } else {
    const size_t i = static_cast<size_t>(x);
    const double s = x - static_cast<double>(i);
    const PursuitKnot& a = plan.knots[i];
    const PursuitKnot& b = plan.knots[i + 1];
    const double dt = kPursuitKnotS;
    const double s2 = s * s, s3 = s2 * s;
    const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s;
    const double h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
    const double d00 = (6 * s2 - 6 * s) / dt, d10 = 3 * s2 - 4 * s + 1;
    const double d01 = (-6 * s2 + 6 * s) / dt, d11 = 3 * s2 - 2 * s;
    const double a00 = (12 * s - 6) / (dt * dt), a10 = (6 * s - 4) / dt;
    const double a01 = (-12 * s + 6) / (dt * dt), a11 = (6 * s - 2) / dt;
    for (int c = 0; c < 2; ++c) {
      out.g[c] =
          h00 * a.g[c] + h10 * dt * a.gv[c] + h01 * b.g[c] + h11 * dt * b.gv[c];
      out.h[c] =
          h00 * a.h[c] + h10 * dt * a.hv[c] + h01 * b.h[c] + h11 * dt * b.hv[c];
      if constexpr (rates) {
        out.gv[c] = d00 * a.g[c] + d10 * a.gv[c] + d01 * b.g[c] + d11 * b.gv[c];
        out.hv[c] = d00 * a.h[c] + d10 * a.hv[c] + d01 * b.h[c] + d11 * b.hv[c];
        out.ga[c] = a00 * a.g[c] + a10 * a.gv[c] + a01 * b.g[c] + a11 * b.gv[c];
        out.ha[c] = a00 * a.h[c] + a10 * a.hv[c] + a01 * b.h[c] + a11 * b.hv[c];
      }
    }
  }
  // The catch-up saccades, added to the gaze: the knot's last one, or the
  // next if it has started since.
  if (plan.saccades.empty()) return out;
  const size_t knot = std::min(static_cast<size_t>(x), last);
  long j = plan.knots[knot].saccade;
  if (j + 1 < static_cast<long>(plan.saccades.size()) &&
      plan.saccade_starts[static_cast<size_t>(j + 1)] <= tau) {
    ++j;
  }
  if (j >= 0) {
    const CatchUpSaccade& q = plan.saccades[static_cast<size_t>(j)];
    if (tau < q.end_s) {
      const double d = q.end_s - q.start_s;
      const double u = (tau - q.start_s) / d;
      const double p = SkewedMinimumJerk(u, q.skew);
      out.in_saccade = true;
      for (int c = 0; c < 2; ++c) {
        out.g[c] += q.before[c] + q.amplitude[c] * p;
        if constexpr (rates) {
          out.gv[c] +=
              q.amplitude[c] * SkewedMinimumJerkVelocity(u, q.skew) / d;
          out.ga[c] += q.amplitude[c] *
                       SkewedMinimumJerkAcceleration(u, q.skew) / (d * d);
        }
      }
    } else {
      for (int c = 0; c < 2; ++c) out.g[c] += q.before[c] + q.amplitude[c];
    }
  }
  return out;
}

PursuitOffsets PursuitAt(const PursuitPlan& plan, double tau, bool rates) {
  return rates ? PursuitAtT<true>(plan, tau) : PursuitAtT<false>(plan, tau);
}

bool AddPursuitPositions(const PursuitPlan& plan, double tau, double gaze[2],
                         double head[2]) {
  if (!(tau > 0.0) || plan.knots.empty()) {
    // PursuitAt's zeros, added.
    for (int c = 0; c < 2; ++c) {
      gaze[c] += 0.0;
      head[c] += 0.0;
    }
    return false;
  }
  const PursuitOffsets p = PursuitAtT<false>(plan, tau);
  for (int c = 0; c < 2; ++c) {
    gaze[c] += p.g[c];
    head[c] += p.h[c];
  }
  return p.in_saccade;
}

PursuitPlan PlanPursuit(const GazeTarget& t, const Vec3& midpoint,
                        const double head_share[2], double landing_s,
                        double horizon_s,
                        absl::FunctionRef<void(double, double*)> shift_gaze) {
  PursuitPlan plan;
  plan.enabled = true;
  plan.midpoint = midpoint;
  plan.points = t.path.front().position.has_value();
  for (const TargetKey& key : t.path) {
    plan.key_times.push_back(key.time_s);
    if (plan.points) {
      plan.key_points.push_back(*key.position);
      plan.key_directions.push_back(DirectionFrom(midpoint, *key.position));
    } else {
      plan.key_directions.push_back({key.yaw_deg, key.pitch_deg});
    }
  }
  const double end =
      std::min(horizon_s, plan.key_times.back() + kPursuitSettleS);
  const double step = kPursuitStepS;
  const int per_knot =
      static_cast<int>(std::lround(kPursuitKnotS / kPursuitStepS));
  const size_t knots =
      static_cast<size_t>(std::ceil(std::max(end, 0.0) / kPursuitKnotS)) + 1;
  const auto target = [&](double tau) {
    return PathDirectionAt(plan, std::max(tau, 0.0));
  };
  // The target's velocity over the step ending at tau (0 before the onset).
  const auto velocity = [&](double tau, double v[2]) {
    if (tau <= 0.0) {
      v[0] = v[1] = 0.0;
      return;
    }
    const Direction a = target(tau - step), b = target(tau);
    v[0] = (b.yaw_deg - a.yaw_deg) / step;
    v[1] = (b.pitch_deg - a.pitch_deg) / step;
  };

  // The smooth parts, integrated step by step.
  plan.knots.reserve(knots);
  PursuitKnot k = {};
  k.saccade = -1;
  plan.knots.push_back(k);
  for (size_t n = 1; n < knots; ++n) {
    for (int i = 0; i < per_knot; ++i) {
      // The step [tau0, tau0 + step) with the commands seen a latency ago.
      const double tau0 = (static_cast<double>((n - 1) * per_knot + i)) * step;
      double v[2];
      velocity(tau0 + step - kPursuitLatencyS, v);
      const double speed = std::hypot(v[0], v[1]);
      double gain = PursuitGain(speed);
      if (gain * speed > kPursuitMaxDegS) gain = kPursuitMaxDegS / speed;
      double hv[2];
      velocity(tau0 + step - kHeadFollowLatencyS, hv);
      for (int c = 0; c < 2; ++c) {
        k.g[c] += LagStep(gain * v[c], step, kPursuitLagS, &k.gv[c]);
        k.h[c] +=
            LagStep(head_share[c] * hv[c], step, kHeadFollowLagS, &k.hv[c]);
      }
    }
    plan.knots.push_back(k);
  }

  // The catch-up saccades, on the smooth gaze as frames will read it (the
  // plan has no saccades until they are all decided).
  std::vector<double> starts;
  std::vector<CatchUpSaccade> saccades;
  double sum[2] = {0, 0};
  double allowed = landing_s;
  const auto base = [&](double tau, double g[2]) {
    shift_gaze(tau, g);
    const PursuitOffsets p = PursuitAt(plan, tau, false);
    g[0] += p.g[0];
    g[1] += p.g[1];
  };
  for (double tau = landing_s; tau < end; tau += step) {
    if (tau < allowed) continue;
    double g[2];
    base(tau, g);
    g[0] += sum[0];
    g[1] += sum[1];
    const Direction now = target(tau);
    const double pe[2] = {now.yaw_deg - g[0], now.pitch_deg - g[1]};
    const double error = std::hypot(pe[0], pe[1]);
    if (error < kCatchUpMinErrorDeg) continue;
    double tv[2];
    velocity(tau, tv);
    const PursuitOffsets p = PursuitAt(plan, tau, true);
    const double slip[2] = {tv[0] - p.gv[0], tv[1] - p.gv[1]};
    const double closing = -(pe[0] * slip[0] + pe[1] * slip[1]);
    const double crossing = closing > 0.0 ? error * error / closing : kInfinity;
    if (crossing >= kCrossMinS && crossing <= kCrossMaxS) continue;
    // Aim where the target, moving on as now, will be a lead after the
    // landing; the duration from the main sequence, twice refined.
    CatchUpSaccade q;
    q.start_s = tau;
    double amplitude = error, duration = 0.0;
    for (int iteration = 0; iteration < 3; ++iteration) {
      duration =
          kNaturalSaccadeDurationScale * MainSequenceDurationS(amplitude);
      const double aim = tau + duration + kCatchUpLeadS;
      double b[2];
      base(aim, b);
      for (int c = 0; c < 2; ++c) {
        const double predicted =
            (c == 0 ? now.yaw_deg : now.pitch_deg) + tv[c] * (aim - tau);
        q.amplitude[c] = predicted - b[c] - sum[c];
      }
      amplitude = std::hypot(q.amplitude[0], q.amplitude[1]);
    }
    q.end_s = tau + duration;
    q.skew = SaccadeSkew(duration);
    q.before[0] = sum[0];
    q.before[1] = sum[1];
    sum[0] += q.amplitude[0];
    sum[1] += q.amplitude[1];
    starts.push_back(q.start_s);
    saccades.push_back(q);
    allowed = q.end_s + kCatchUpRefractoryS;
  }
  plan.saccade_starts = std::move(starts);
  plan.saccades = std::move(saccades);
  // Each knot's last saccade started by its time (past the last knot,
  // every one has).
  long j = -1;
  for (size_t n = 0; n < plan.knots.size(); ++n) {
    const double tau = static_cast<double>(n) * kPursuitKnotS;
    while (j + 1 < static_cast<long>(plan.saccade_starts.size()) &&
           plan.saccade_starts[static_cast<size_t>(j + 1)] <= tau) {
      ++j;
    }
    plan.knots[n].saccade = static_cast<int>(j);
  }
  if (!plan.knots.empty()) {
    plan.knots.back().saccade = static_cast<int>(plan.saccades.size()) - 1;
  }
  plan.saccade_total[0] = sum[0];
  plan.saccade_total[1] = sum[1];
  plan.still_s =
      std::max(static_cast<double>(plan.knots.size() - 1) * kPursuitKnotS,
               plan.saccades.empty() ? 0.0 : plan.saccades.back().end_s);
  return plan;
}

}  // namespace headeye::internal
