// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// NATURAL's life between and around shifts (docs/model.md, "Life"): the
// switches of GazeScript.life and what they add to a script's frames. All
// randomness comes from GazeScript.seed through SplitMix64 (blinks.h), each
// draw its own counter-based output, so a frame stays a pure function of the
// plan and its time, and every draw depends only on the shift it belongs to
// (behaviour-spec 2.9: causal).

#ifndef HEADEYE_MODEL_INTERNAL_LIFE_H_
#define HEADEYE_MODEL_INTERNAL_LIFE_H_

#include <cstdint>
#include <vector>

#include "headeye/model/frame.h"
#include "headeye/model/script.h"

namespace headeye::internal {

// True when any switch of `life` is on.
inline bool AnyLife(const Life& life) {
  return life.microsaccades || life.lids_follow_gaze || life.blink_eye_dip ||
         life.corrective_saccades || life.variability;
}

// --- The draws
// ----------------------------------------------------------------
//
// LifeUniform(seed, stream, key, draw) =
//   UnitIntervalOf(SplitMix64Output(seed ^ (kLifeSalt * (stream + 1)),
//                                   64 * key + draw + 1)),
// a generator of its own per stream (the salt keeps the streams apart from
// the blinks', which use the seed itself), key the shift's index k (and for
// microsaccades the slot j: key = k * 2^32 + j), draw below 64.
inline constexpr uint64_t kLifeSalt = 0xD1B54A32D192ED03ULL;
enum class LifeStream : uint64_t {
  kVariability = 0,
  kCorrective = 1,
  kMicrosaccades = 2,
};
double LifeUniform(uint64_t seed, LifeStream stream, uint64_t key,
                   uint64_t draw);

// --- 5.10 variability
// -----------------------------------------------------------
//
// Each shift's eye latency is the table's times 1 + kLatencyCv * z, z an
// approximately standard normal from four uniforms (Irwin-Hall, scaled to
// unit variance; |z| <= 2 sqrt(3)); the head's onset moves by the same
// time (Zangemeister and Stark 1982; Fuller 1992: head latency covaries
// with the eye's). The saccade's amplitude varies by a factor in
// [1 - kAmplitudeVariation, 1 + kAmplitudeVariation] (the scatter of
// saccadic end points, a few percent: Kowler and Blaser 1995; van Beers
// 2007).
inline constexpr double kLatencyCv = 0.17;
inline constexpr double kAmplitudeVariation = 0.04;
double LatencyFactor(uint64_t seed, uint64_t k);
double AmplitudeFactor(uint64_t seed, uint64_t k);

// --- 5.9 corrective saccades
// -------------------------------------------------------
//
// Primary saccades above kCorrectiveMinDeg undershoot by a fraction in
// [kUndershootMin, kUndershootMax]; a corrective saccade to the target lands
// kCorrectionLandMinS..kCorrectionLandMaxS after the primary's end (Becker
// 1989: undershoot of about 10 %, corrections after 100-200 ms).
inline constexpr double kCorrectiveMinDeg = 10.0;
inline constexpr double kUndershootMin = 0.06;
inline constexpr double kUndershootMax = 0.14;
inline constexpr double kCorrectionLandMinS = 0.12;
inline constexpr double kCorrectionLandMaxS = 0.23;
double UndershootFraction(uint64_t seed, uint64_t k);
double CorrectionLandingS(uint64_t seed, uint64_t k);

// The duration NATURAL gives a saccade of amplitude_deg (> 0): the main
// sequence's 1.15 D(A), or longer where that would put the peak above
// Baloh's V(A) (the smallest saccades).
double SmallSaccadeDurationS(double amplitude_deg);

// --- 5.6 microsaccades and drift
// ------------------------------------------------------
//
// From kMicrosaccadeDelayS after a shift's saccade has ended until the
// next onset. Microsaccade j of the fixation (j >= 0) starts at
// F + S (j + u_j / 2), S = kMicrosaccadeSlotS, u_j a draw: 0.5-1.5 S apart,
// 1.25 a second. It carries the offset from the drift it interrupts to the
// drift that follows, which starts at the anchor A_j, a point drawn
// uniformly in the disc of radius kMicrosaccadeAnchorDeg around the target,
// and moves at V_j, drawn in direction and in speed in
// [kDriftMinDegS, kDriftMaxDegS]; before the first, the drift starts from
// the target with its velocity ramping in (C1). Blend during microsaccade
// j: (1 - P) drift_(j-1) + P drift_j, P the skewed minimum jerk over
// SmallSaccadeDurationS(|A_j - A_(j-1)|): C1 throughout, the offset never
// beyond kMicrosaccadeAnchorDeg + kDriftMaxDegS * 1.5 S (0.66 deg),
// amplitudes below 1 deg (Martinez-Conde et al. 2004; Rolfs 2009:
// 1-2 a second, a median near 0.3-0.5 deg, drift of a few arcmin a
// second).
inline constexpr double kMicrosaccadeDelayS = 0.2;
inline constexpr double kMicrosaccadeSlotS = 0.8;
inline constexpr double kMicrosaccadeAnchorDeg = 0.3;
inline constexpr double kDriftMinDegS = 0.05;
inline constexpr double kDriftMaxDegS = 0.3;
inline constexpr double kDriftRampS = 0.1;
// The time over which the offset's velocity at a new onset fades out
// (v0 tau e^(-tau / kLifeHandoverS)), seconds.
inline constexpr double kLifeHandoverS = 0.03;

// The fixational offset (yaw, pitch, degrees) with its velocity and
// acceleration at clip time t, for a fixation that started at F (clip
// time) in shift k.
struct FixationalMotion {
  double p[2] = {0, 0}, v[2] = {0, 0}, a[2] = {0, 0};
};
FixationalMotion FixationalMotionAt(uint64_t seed, uint64_t k,
                                    double fixation_start_s, double t);

// Slot m of a fixation (m = 0 the first drift, m >= 1 microsaccade m and the
// drift after it): its anchor and drift velocity, and the microsaccade's
// onset, end and duration (clip time) and skew.
struct MicroSlot {
  double anchor[2] = {0, 0};
  double velocity[2] = {0, 0};
  double start_s = 0.0;
  double end_s = 0.0;
  double duration_s = 0.0;
  double skew = 0.5;
};
// Slots from 2^32 - 1 on (beyond a century of fixation) hold nothing new.
inline constexpr uint64_t kMaxMicroSlots = 4294967295ULL;
MicroSlot MicroSlotOf(uint64_t seed, uint64_t k, uint64_t m,
                      double fixation_start_s);
// The slots 0, 1, ... of shift k's fixation up to the first microsaccade
// starting at or after until_s (empty if the fixation does not start before
// it): what frames read instead of drawing, at most until_s / 0.8 s + 2 of
// them.
std::vector<MicroSlot> MicroSlotsUntil(uint64_t seed, uint64_t k,
                                       double fixation_start_s, double until_s);
// FixationalMotionAt's bits from `slots` (MicroSlotsUntil's) where they
// cover t, drawing otherwise.
FixationalMotion FixationalMotionAt(const std::vector<MicroSlot>& slots,
                                    uint64_t seed, uint64_t k,
                                    double fixation_start_s, double t);
// The motion at t from slot m and the one before it (both `at` for m = 0).
FixationalMotion FixationalMotionOf(const MicroSlot& before,
                                    const MicroSlot& at, uint64_t m, double t);

// The microsaccades of a fixation (onsets and amplitudes) that start in
// [from_s, to_s), for tests.
struct Microsaccade {
  double start_s, duration_s, amplitude_deg;
};
std::vector<Microsaccade> MicrosaccadesBetween(uint64_t seed, uint64_t k,
                                               double fixation_start_s,
                                               double from_s, double to_s);

// --- 5.7 lids follow the gaze, 5.8 the blink's eye dip
// ------------------------------------
//
// upper_lid_deg = kLidDownGain * pitch below the horizon, kLidUpGain *
// pitch above (Becker and Fuchs 1988: the upper lid follows downward eye
// movements nearly one to one, upward ones less), a function of the eyes'
// pitch, so that its lid saccades start and end with the eyes' vertical
// saccades.
inline constexpr double kLidDownGain = 1.0;
inline constexpr double kLidUpGain = 0.7;
inline double UpperLidOf(double eye_pitch_deg) {
  return (eye_pitch_deg < 0 ? kLidDownGain : kLidUpGain) * eye_pitch_deg + 0.0;
}

// During a blink both eyes turn down by kBlinkDipDownDeg and towards the
// nose by kBlinkDipNasalDeg times the lids' closure (Collewijn, van der
// Steen and Steinman 1985; Riggs, Kelly, Manning and Moore 1987: a few
// degrees down and in, back as the lids open). +yaw is the character's
// left, so the left eye's nasal turn is -yaw and the right eye's +yaw; the
// mean eye (eye_yaw_deg) does not turn sideways.
inline constexpr double kBlinkDipDownDeg = 2.0;
inline constexpr double kBlinkDipNasalDeg = 1.0;
void ApplyBlinkDip(double closure, Frame* f);

}  // namespace headeye::internal

#endif  // HEADEYE_MODEL_INTERNAL_LIFE_H_
