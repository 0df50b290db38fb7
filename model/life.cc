// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0

#include "model/internal/life.h"

#include <algorithm>
#include <cmath>

#include "model/internal/blinks.h"
#include "model/internal/profiles.h"

namespace headeye::internal {
namespace {

constexpr double kTwoPi = 6.28318530717958647692;

// The draws of a fixation's slot m (m = 0 the first drift, m >= 1
// microsaccade m).
enum MicrosaccadeDraw : uint64_t {
  kStart = 0,
  kAnchorRadius = 1,
  kAnchorAngle = 2,
  kDriftSpeed = 3,
  kDriftAngle = 4,
};

double MicroDraw(uint64_t seed, uint64_t k, uint64_t m, uint64_t draw) {
  return LifeUniform(seed, LifeStream::kMicrosaccades, (k << 32) + m, draw);
}

MicroSlot AnchorAndDrift(uint64_t seed, uint64_t k, uint64_t m) {
  MicroSlot s;
  if (m > 0) {
    const double r = kMicrosaccadeAnchorDeg *
                     std::sqrt(MicroDraw(seed, k, m, kAnchorRadius));
    const double a = kTwoPi * MicroDraw(seed, k, m, kAnchorAngle);
    s.anchor[0] = r * std::cos(a);
    s.anchor[1] = r * std::sin(a);
  }
  const double speed = kDriftMinDegS + (kDriftMaxDegS - kDriftMinDegS) *
                                           MicroDraw(seed, k, m, kDriftSpeed);
  const double b = kTwoPi * MicroDraw(seed, k, m, kDriftAngle);
  s.velocity[0] = speed * std::cos(b);
  s.velocity[1] = speed * std::sin(b);
  return s;
}

MicroSlot SlotOfImpl(uint64_t seed, uint64_t k, uint64_t m,
                     double fixation_start_s) {
  MicroSlot s = AnchorAndDrift(seed, k, m);
  if (m == 0) {
    s.end_s = fixation_start_s;
    return s;
  }
  const MicroSlot before = AnchorAndDrift(seed, k, m - 1);
  s.start_s = fixation_start_s +
              kMicrosaccadeSlotS * (static_cast<double>(m - 1) +
                                    0.5 * MicroDraw(seed, k, m, kStart));
  s.duration_s = SmallSaccadeDurationS(std::hypot(
      s.anchor[0] - before.anchor[0], s.anchor[1] - before.anchor[1]));
  s.end_s = s.start_s + s.duration_s;
  s.skew = SaccadeSkew(s.duration_s);
  return s;
}

// Drift m at clip time t: position, velocity, acceleration per axis.
FixationalMotion DriftAt(const MicroSlot& s, uint64_t m, double t) {
  FixationalMotion d;
  const double x = t - s.end_s;
  for (int c = 0; c < 2; ++c) {
    if (m == 0) {
      // Ramping in from rest: v (x - T (1 - e^(-x / T))).
      const double e = std::exp(-x / kDriftRampS);
      d.p[c] = s.velocity[c] * (x - kDriftRampS * (1.0 - e));
      d.v[c] = s.velocity[c] * (1.0 - e);
      d.a[c] = s.velocity[c] * e / kDriftRampS;
    } else {
      d.p[c] = s.anchor[c] + s.velocity[c] * x;
      d.v[c] = s.velocity[c];
    }
  }
  return d;
}

}  // namespace

double LifeUniform(uint64_t seed, LifeStream stream, uint64_t key,
                   uint64_t draw) {
  const uint64_t stream_seed =
      seed ^ (kLifeSalt * (static_cast<uint64_t>(stream) + 1));
  return UnitIntervalOf(SplitMix64Output(stream_seed, 64 * key + draw + 1));
}

double LatencyFactor(uint64_t seed, uint64_t k) {
  double sum = 0.0;
  for (uint64_t d = 0; d < 4; ++d) {
    sum += LifeUniform(seed, LifeStream::kVariability, k, d);
  }
  // Irwin-Hall of four: mean 2, variance 1/3.
  const double z = (sum - 2.0) * std::sqrt(3.0);
  return 1.0 + kLatencyCv * z;
}

double AmplitudeFactor(uint64_t seed, uint64_t k) {
  const double u = LifeUniform(seed, LifeStream::kVariability, k, 4);
  return 1.0 + kAmplitudeVariation * (2.0 * u - 1.0);
}

double UndershootFraction(uint64_t seed, uint64_t k) {
  return kUndershootMin + (kUndershootMax - kUndershootMin) *
                              LifeUniform(seed, LifeStream::kCorrective, k, 0);
}

double CorrectionLandingS(uint64_t seed, uint64_t k) {
  return kCorrectionLandMinS +
         (kCorrectionLandMaxS - kCorrectionLandMinS) *
             LifeUniform(seed, LifeStream::kCorrective, k, 1);
}

double SmallSaccadeDurationS(double amplitude_deg) {
  const double a = amplitude_deg;
  const double main = kNaturalSaccadeDurationScale * MainSequenceDurationS(a);
  // (15/8) A / D = V(A); V(A) / A tends to 700 / 14 as A -> 0.
  const double v = MainSequencePeakVelocityDegS(a);
  const double by_velocity = v > 0 ? (15.0 / 8.0) * a / v
                                   : (15.0 / 8.0) *
                                         kMainSequenceVelocityScaleDeg /
                                         kMainSequencePeakVelocityDegS;
  return main > by_velocity ? main : by_velocity;
}

MicroSlot MicroSlotOf(uint64_t seed, uint64_t k, uint64_t m,
                      double fixation_start_s) {
  return SlotOfImpl(seed, k, m, fixation_start_s);
}

std::vector<MicroSlot> MicroSlotsUntil(uint64_t seed, uint64_t k,
                                       double fixation_start_s,
                                       double until_s) {
  std::vector<MicroSlot> slots;
  if (!(until_s > fixation_start_s)) return slots;
  for (uint64_t m = 0; m < kMaxMicroSlots; ++m) {
    slots.push_back(SlotOfImpl(seed, k, m, fixation_start_s));
    if (m > 0 && !(slots.back().start_s < until_s)) break;
  }
  return slots;
}

FixationalMotion FixationalMotionOf(const MicroSlot& before,
                                    const MicroSlot& at, uint64_t m, double t) {
  const FixationalMotion now = DriftAt(at, m, t);
  if (m == 0 || !(t < at.end_s)) return now;
  // During microsaccade m: (1 - P) drift_(m-1) + P drift_m.
  const FixationalMotion was = DriftAt(before, m - 1, t);
  const double u = (t - at.start_s) / at.duration_s;
  const double p = SkewedMinimumJerk(u, at.skew);
  const double pv = SkewedMinimumJerkVelocity(u, at.skew) / at.duration_s;
  const double pa = SkewedMinimumJerkAcceleration(u, at.skew) /
                    (at.duration_s * at.duration_s);
  FixationalMotion out;
  for (int i = 0; i < 2; ++i) {
    const double gap = now.p[i] - was.p[i];
    const double gap_v = now.v[i] - was.v[i];
    out.p[i] = was.p[i] + p * gap;
    out.v[i] = was.v[i] + pv * gap + p * gap_v;
    out.a[i] =
        was.a[i] + pa * gap + 2.0 * pv * gap_v + p * (now.a[i] - was.a[i]);
  }
  return out;
}

uint64_t MicroSlotCandidate(double fixation_start_s, double t) {
  const double c = std::floor((t - fixation_start_s) / kMicrosaccadeSlotS);
  return c < static_cast<double>(kMaxMicroSlots - 1)
             ? static_cast<uint64_t>(c) + 1
             : kMaxMicroSlots - 1;
}

FixationalMotion FixationalMotionAt(uint64_t seed, uint64_t k,
                                    double fixation_start_s, double t) {
  if (!(t > fixation_start_s)) return {};
  uint64_t m = MicroSlotCandidate(fixation_start_s, t);
  MicroSlot at = SlotOfImpl(seed, k, m, fixation_start_s);
  if (t < at.start_s) {
    --m;
    at = SlotOfImpl(seed, k, m, fixation_start_s);
  }
  const MicroSlot before =
      m > 0 ? SlotOfImpl(seed, k, m - 1, fixation_start_s) : at;
  return FixationalMotionOf(before, at, m, t);
}

FixationalMotion FixationalMotionAt(const std::vector<MicroSlot>& slots,
                                    uint64_t seed, uint64_t k,
                                    double fixation_start_s, double t) {
  if (!(t > fixation_start_s)) return {};
  uint64_t m = MicroSlotCandidate(fixation_start_s, t);
  if (!(m < slots.size())) {
    return FixationalMotionAt(seed, k, fixation_start_s, t);
  }
  if (t < slots[m].start_s) --m;
  return FixationalMotionOf(slots[m > 0 ? m - 1 : 0], slots[m], m, t);
}

std::vector<Microsaccade> MicrosaccadesBetween(uint64_t seed, uint64_t k,
                                               double fixation_start_s,
                                               double from_s, double to_s) {
  std::vector<Microsaccade> out;
  const double first = std::max(
      0.0, std::floor((from_s - fixation_start_s) / kMicrosaccadeSlotS));
  for (uint64_t m = static_cast<uint64_t>(first) + 1;; ++m) {
    const MicroSlot s = SlotOfImpl(seed, k, m, fixation_start_s);
    if (s.start_s >= to_s) break;
    if (s.start_s < from_s) continue;
    const FixationalMotion a =
        FixationalMotionAt(seed, k, fixation_start_s, s.start_s);
    const FixationalMotion b =
        FixationalMotionAt(seed, k, fixation_start_s, s.end_s);
    out.push_back({s.start_s, s.duration_s,
                   std::hypot(b.p[0] - a.p[0], b.p[1] - a.p[1])});
  }
  return out;
}

void ApplyBlinkDip(double closure, Frame* f) {
  const double down = kBlinkDipDownDeg * closure;
  const double nasal = kBlinkDipNasalDeg * closure;
  f->eye_pitch_deg -= down;
  f->left_eye_pitch_deg -= down;
  f->right_eye_pitch_deg -= down;
  f->left_eye_yaw_deg -= nasal;
  f->right_eye_yaw_deg += nasal;
  f->gaze_pitch_deg = f->head_pitch_deg + f->eye_pitch_deg + 0.0;
}

}  // namespace headeye::internal
