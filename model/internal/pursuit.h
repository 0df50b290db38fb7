// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// Moving targets (paths, NATURAL only), private to the model library and
// its tests: smooth pursuit with catch-up saccades and the head following,
// planned once per path target and read by frames in O(log K)
// (docs/scripts.md, "Moving targets").
//
// A path target's shift is NATURAL's shift toward the path's first key;
// on top of its desired gaze and head the pursuit adds, from the onset:
//  - a smooth part P(t): the eye's velocity follows the target's angular
//    velocity seen kPursuitLatencyS earlier, times a gain that falls with
//    speed, limited to kPursuitMaxDegS, through a first-order lag of
//    kPursuitLagS (its velocity is continuous, so P is C1);
//  - catch-up saccades: where the eye would not cross the target soon
//    (the eye-crossing time outside [kCrossMinS, kCrossMaxS]) a saccade on
//    NATURAL's main sequence, added to P, aims at where the target will be
//    kCatchUpLeadS after it lands;
//  - the head's following: its share of the target's change of direction
//    through a lag of its own, C1.
// P and the head's part are integrated at planning time and stored as
// knots every kPursuitKnotS (position and velocity, cubic Hermite between
// them, so C1); the saccades as a sorted list, each knot naming the last
// one started by its time. A frame finds its knot by division and its
// saccade from the knot's; its key (for the target's direction) by binary
// search: O(log K) whatever the path's length.

#ifndef HEADEYE_MODEL_INTERNAL_PURSUIT_H_
#define HEADEYE_MODEL_INTERNAL_PURSUIT_H_

#include <vector>

#include "absl/functional/function_ref.h"
#include "headeye/model/script.h"
#include "model/internal/space.h"

namespace headeye::internal {

// Smooth pursuit's latency after a change of the target's motion (100-150
// ms: Lisberger et al. 1987), its velocity lag, its velocity limit, and
// the gain: kPursuitGainSlow up to kPursuitGainKneeDegS, falling linearly
// to kPursuitGainAt80 at 80 deg/s and on, to kPursuitGainFloor at most
// (steady-state gains near 0.9-1 up to 30 deg/s, falling above: Lisberger
// et al. 1987; Meyer, Lasker and Robinson 1985).
inline constexpr double kPursuitLatencyS = 0.1;
inline constexpr double kPursuitLagS = 0.025;
inline constexpr double kPursuitMaxDegS = 100.0;
inline constexpr double kPursuitGainSlow = 0.97;
inline constexpr double kPursuitGainKneeDegS = 20.0;
inline constexpr double kPursuitGainAt80 = 0.8;
inline constexpr double kPursuitGainFloor = 0.5;
// Catch-up saccades (de Brouwer et al. 2002): the eye-crossing time
// window in which pursuit alone closes the error, the smallest error that
// starts one, the shortest time between two, and how far ahead they aim.
inline constexpr double kCrossMinS = 0.04;
inline constexpr double kCrossMaxS = 0.18;
inline constexpr double kCatchUpMinErrorDeg = 0.5;
inline constexpr double kCatchUpRefractoryS = 0.15;
inline constexpr double kCatchUpLeadS = 0.1;
// The head's following: latency and velocity lag, seconds.
inline constexpr double kHeadFollowLatencyS = 0.1;
inline constexpr double kHeadFollowLagS = 0.15;
// Knot spacing and the integration step, seconds; how long after the
// path's last key the pursuit is still planned (then held).
inline constexpr double kPursuitKnotS = 0.01;
// Its inverse: frames find their knot with a multiplication.
inline constexpr double kPerPursuitKnotS = 100.0;
inline constexpr double kPursuitStepS = 0.001;
inline constexpr double kPursuitSettleS = 1.5;

// The pursuit gain at a target speed (deg/s).
double PursuitGain(double speed_deg_s);

struct PursuitKnot {
  double g[2];   // Smooth part of the gaze, degrees (yaw, pitch).
  double gv[2];  // Its velocity, deg/s.
  double h[2];   // The head's following part, degrees.
  double hv[2];
  // The last catch-up saccade starting at or before the knot's time (-1:
  // none). Saccades start more than a knot apart, so a frame finds its
  // own from its knot's in one step.
  int saccade;
};

struct CatchUpSaccade {
  double start_s = 0.0;  // From the onset.
  double end_s = 0.0;
  double skew = 0.5;
  double amplitude[2] = {0, 0};
  double before[2] = {0, 0};  // The sum of the earlier saccades.
};

struct PursuitPlan {
  bool enabled = false;
  bool points = false;  // Point keys (else angle keys).
  Vec3 midpoint;        // The eye midpoint at the onset.
  std::vector<double> key_times;
  std::vector<Direction> key_directions;  // From the onset's midpoint.
  std::vector<Vec3> key_points;           // When points.
  std::vector<PursuitKnot> knots;         // At i * kPursuitKnotS.
  std::vector<double> saccade_starts;
  std::vector<CatchUpSaccade> saccades;
  double saccade_total[2] = {0, 0};
  // From here on nothing of the pursuit moves (knots end, saccades done).
  double still_s = 0.0;
};

// The pursuit's additions at tau (from the onset): gaze and head, with
// their velocities and accelerations when `rates`; in_saccade inside a
// catch-up saccade.
struct PursuitOffsets {
  double g[2] = {0, 0}, gv[2] = {0, 0}, ga[2] = {0, 0};
  double h[2] = {0, 0}, hv[2] = {0, 0}, ha[2] = {0, 0};
  bool in_saccade = false;
};
PursuitOffsets PursuitAt(const PursuitPlan& plan, double tau, bool rates);

// PursuitAt's positions only, added to gaze[2] and head[2] (the same
// bits); returns in_saccade. What a frame needs, without the rates.
bool AddPursuitPositions(const PursuitPlan& plan, double tau, double gaze[2],
                         double head[2]);

// The target at tau: its direction from the onset's midpoint, and its
// point (points only).
Direction PathDirectionAt(const PursuitPlan& plan, double tau);
Vec3 PathPointAt(const PursuitPlan& plan, double tau);

// Plans target `t`'s pursuit (t.path non-empty) from the onset, where the
// eye midpoint is `midpoint`, over [0, horizon_s): `shift_gaze(tau, g)`
// gives the shift's own desired gaze, `landing_s` when it lands (no
// catch-up saccade before), `head_share` the head's shares (yaw, pitch).
PursuitPlan PlanPursuit(const GazeTarget& t, const Vec3& midpoint,
                        const double head_share[2], double landing_s,
                        double horizon_s,
                        absl::FunctionRef<void(double, double*)> shift_gaze);

}  // namespace headeye::internal

#endif  // HEADEYE_MODEL_INTERNAL_PURSUIT_H_
