// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// NATURAL's eye-head coordination (docs/model.md, "Coordination"): how far
// the head turns, when it starts and how long the gaze saccade lasts, so
// that the eye never has to wait at its limit for the head. Planning only;
// the frames evaluate the curves these numbers describe (natural.h,
// script.cc).

#ifndef HEADEYE_MODEL_INTERNAL_COORDINATION_H_
#define HEADEYE_MODEL_INTERNAL_COORDINATION_H_

#include "model/internal/pitch.h"

namespace headeye::internal {

// Shifts up to kSmallGlanceDeg stay in the eyes: the head's share is 0
// there and rises along minimum jerk to the paper's at kPaperShareFromDeg,
// the smallest amplitude the paper measured (Stahl 1999: an eye-only range
// of small gaze shifts in which the head does not take part).
inline constexpr double kSmallGlanceDeg = 5.0;
inline constexpr double kPaperShareFromDeg = 10.0;

// Where the head brings the eye home: once the head has stopped, the eye
// lies inside the ellipse of these fractions of the oculomotor range's
// semi-axes (0.8 * 50 = 40 deg yaw, 0.75 * 40 = 30 deg pitch with the
// paper's range), never near its limit (Guitton and Volle 1987: at the
// end of large gaze shifts the head carries the eye back towards centre).
inline constexpr double kEyeHomeYawFraction = 0.8;
inline constexpr double kEyeHomePitchFraction = 0.75;

// How far inside the identity band (OMR - w0) the planned demand G* - H
// stays, degrees: room for the sampled maximum's error.
inline constexpr double kCoordinationMarginDeg = 0.1;

// In shifts the eye cannot carry alone the head leads the eye by up to
// this, seconds (never before the target's onset): Zangemeister and
// Stark (1982) measured early head movements leading the eye by about
// 100 ms in large gaze shifts.
inline constexpr double kHeadLeadS = 0.1;

// The head share NATURAL uses for a shift of amplitude_deg (>= 0) whose
// table share is r in [0, 1]: r * MinimumJerk((A - 5) / 5), raised where
// needed so that the eye's final angle A (1 - share) is within the home
// range, (A - home_deg) / A; in [0, 1].
double NaturalHeadShare(double r, double amplitude_deg, double home_deg);

// The head's onset and the desired gaze's duration of a shift of
// amplitude_deg from rest, with the eye at 0: the gaze saccade starts at
// eye_onset_s along the skewed minimum-jerk profile (skew fixed) over
// at least main_sequence_s, the head turns head_end_deg along minimum jerk
// over head_duration_s from its table onset head_onset_s. Where the eye
// alone cannot follow (amplitude_deg > limit_deg, the eye's identity band)
// the head starts with the eye (or at its table onset, if that is earlier)
// and the saccade is the shortest at least main_sequence_s long whose
// demand G* - H stays within limit_deg - kCoordinationMarginDeg. Otherwise
// the table's onset and the main sequence, unchanged.
struct Coordination {
  double head_onset_s = 0.0;
  double gaze_duration_s = 0.0;
};
Coordination CoordinateShift(double amplitude_deg, double head_end_deg,
                             double eye_onset_s, double main_sequence_s,
                             double skew, double head_onset_s,
                             double head_duration_s, double limit_deg);

// Turns the head's end `head_end` (yaw, pitch, degrees) further towards
// `target` where the eye's final angle target - head_end would lie outside
// the home ellipse (semi-axes kEyeHome*Fraction of `range`'s): the eye's
// final angle is then scaled onto that ellipse. Returns whether it moved
// (not for an excess below 1e-9 of the radius, so that the single shift's
// own r A, rounded, stays as it is).
bool BringEyeHome(const OculomotorRange& range, const double target[2],
                  double head_end[2]);

}  // namespace headeye::internal

#endif  // HEADEYE_MODEL_INTERNAL_COORDINATION_H_
