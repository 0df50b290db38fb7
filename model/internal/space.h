// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// Targets in space, private to the model library and its tests: the rig's
// geometry (each eye's centre for a head pose), the direction of a point
// from a place, the checks of point targets, paths and the rig, and the
// per-eye plan that turns the model's cyclopean eye into two eyes that
// fixate a point (docs/scripts.md, "Points and vergence").
//
// The model's shift planning and its curves stay those of angle targets:
// a point's shift is planned toward the point's direction from the eye
// midpoint at the shift's onset pose. On top of those curves each eye gets
// a correction: a conjugate part (the point seen from where the midpoint
// is now, not where it was at the onset) blended in over the saccade, and
// a disjunctive part (vergence, half to each eye) blended in over its own
// C1 profile. Once both blends are done, head + eye is each eye's exact
// direction to the point whatever the head does. Scripts without points
// have no space plan and their frames are unchanged to the bit.

#ifndef HEADEYE_MODEL_INTERNAL_SPACE_H_
#define HEADEYE_MODEL_INTERNAL_SPACE_H_

#include <cstddef>
#include <memory>
#include <vector>

#include "absl/functional/function_ref.h"
#include "absl/status/status.h"
#include "headeye/model/frame.h"
#include "headeye/model/script.h"
#include "model/internal/pitch.h"

namespace headeye::internal {

struct PursuitPlan;

// The rig with its defaults applied: half the interocular distance and the
// eye midpoint at rest, metres.
struct RigGeometry {
  double half_interocular_m = kDefaultInterocularM / 2.0;
  Vec3 eye_midpoint = kDefaultEyeMidpoint;
};
RigGeometry RigGeometryOf(const Rig& rig);

// A direction, degrees, as the contract's d(yaw, pitch).
struct Direction {
  double yaw_deg = 0.0;
  double pitch_deg = 0.0;
};

// The direction of `to` seen from `from`: yaw = atan2(dx, dz), pitch =
// atan2(dy, hypot(dx, dz)).
Direction DirectionFrom(const Vec3& from, const Vec3& to);

// Where everything is for one head pose, seen toward point `p`: each eye's
// absolute direction to it (left, right), their mean (the cyclopean
// direction), the direction and distance from the eye midpoint.
struct Fixation {
  Direction left;
  Direction right;
  Direction cyclopean;
  Direction from_midpoint;
  double distance_m = 0.0;
};
Fixation FixationAt(const RigGeometry& rig, const Vec3& p, double head_yaw_deg,
                    double head_pitch_deg);

// The eye midpoint for a head pose: R * eye_midpoint with
// R = Ry(yaw) * Rx(-pitch).
Vec3 EyeMidpointAt(const RigGeometry& rig, double head_yaw_deg,
                   double head_pitch_deg);

// The checks of the rig (`rig.interocular_m`, `rig.eye_midpoint.<axis>`).
absl::Status ValidateRig(const Rig& rig);

// The checks of target k's position and path, after its angles:
// both an angle and a position (`targets[k].position`), a path with either
// (`targets[k].path`), a point too near the eye midpoint at rest or outside
// the yaw and pitch ranges from it, a path outside NATURAL, too many keys
// (this target's, or *script_keys, the running count over the script's),
// keys not starting at 0, not strictly increasing, past kMaxPathTimeS, of
// mixed kinds, or with angles out of range. `rig` is valid.
absl::Status ValidateTargetInSpace(const GazeScript& script, size_t k,
                                   const RigGeometry& rig, size_t* script_keys);

// Vergence's C1 profile on u in [0, 1]: raised-cosine ramps over the
// first and last kVergenceRampFraction of the movement and a constant
// velocity between, so its peak velocity is 1 / (1 - ramp) of the mean.
inline constexpr double kVergenceRampFraction = 0.1;
// The vergence's peak velocity it plans for, degrees per second (below the
// 100 deg/s of human vergence, Collewijn et al. 1995, with room for the
// change the head's turning brings to a near point's geometry), its longest
// duration with a saccade and its shortest for a change of depth alone.
inline constexpr double kVergencePlanVelocityDegS = 80.0;
inline constexpr double kVergenceMaxS = 0.4;
inline constexpr double kVergenceMinAloneS = 0.2;
inline constexpr double kVergenceMinWithSaccadeS = 0.02;
// A shift whose cyclopean amplitude is below this is a change of depth
// alone (no saccade worth the name), degrees.
inline constexpr double kDepthAloneAmplitudeDeg = 1.0;
// How long the rest of an unfinished correction takes to fade when a new
// target arrives mid-blend, seconds.
inline constexpr double kResidualFadeS = 0.1;

double VergenceProfile(double u);

// The corrections and the target's fields are a known function of time
// once the shift is planned (the head's curves are), so they are
// tabulated at planning: knots at most kSpaceKnotS apart over
// [0, still_s], the last exactly at still_s, each with its values and
// their time derivatives, read by cubic Hermite interpolation (C1, and
// within about 1e-4 deg of the exact geometry once landed; the tests
// check each eye to 0.05 deg). Frames then cost a division and a few
// multiply-adds instead of the trigonometry.
inline constexpr double kSpaceKnotS = 0.02;
inline constexpr int kSpaceChannels = 7;  // 4 corrections, yaw, pitch, m.
struct SpaceKnot {
  double value[kSpaceChannels];
  double rate[kSpaceChannels];
};

// The per-eye corrections of one shift, times from its onset.
struct SpaceShift {
  // The current and the previous target's point, when they are points
  // (the previous one is faded out over the blends).
  bool point = false;
  Vec3 p;
  bool previous_point = false;
  Vec3 previous_p;
  // The direction the model's shift was planned toward (the cyclopean
  // direction of the model's curves), and the previous shift's.
  Direction planned;
  Direction previous_planned;
  // Conjugate blend over [conj_start_s, conj_end_s) (minimum jerk), the
  // vergence blend over [vergence_start_s, vergence_end_s) (its profile).
  double conj_start_s = 0.0;
  double conj_end_s = 0.0;
  double vergence_start_s = 0.0;
  double vergence_end_s = 0.0;
  // A correction the previous shift had not finished at this onset, per
  // channel (left yaw, left pitch, right yaw, right pitch): its value and
  // velocity, faded out over kResidualFadeS.
  bool residual = false;
  double residual_deg[4] = {0, 0, 0, 0};
  double residual_deg_s[4] = {0, 0, 0, 0};
  // From `still_s` on nothing moves (the head has stopped and every blend
  // is done): the corrections are `still` (per channel), the target's
  // fields `still_fixation`.
  double still_s = 0.0;
  double still[4] = {0, 0, 0, 0};
  // The largest correction of either eye over the shift, |yaw| + |pitch|,
  // degrees: where the model's eye is further than this inside the range's
  // limit, neither corrected eye can reach it and the limit is skipped.
  double max_correction_deg = 0.0;
  Fixation still_fixation;
  // PAPER: the cyclopean direction stays the paper's (no conjugate part).
  bool conjugate = true;
  // A path of points: p and planned are the path's at each time.
  std::shared_ptr<const PursuitPlan> path;
  // The tabulation of [0, still_s): knots every knot_s; frames find theirs
  // by multiplying by per_knot_s = 1 / knot_s (a division is the slowest
  // step of a frame's read).
  double knot_s = 0.0;
  double per_knot_s = 0.0;
  std::vector<SpaceKnot> knots;
};

struct SpacePlan {
  bool enabled = false;  // Some target is a point.
  RigGeometry rig;
  std::vector<SpaceShift> shifts;  // One per target when enabled.
};

// A head pose, degrees.
struct HeadPose {
  double yaw_deg = 0.0;
  double pitch_deg = 0.0;
};

// What planning shift k's corrections needs from the model's plan of it.
struct SpaceShiftInput {
  const GazeTarget* target = nullptr;  // As given (position or angles).
  Direction planned;  // The direction the model's shift aims at.
  double onset_s = 0.0;
  double amplitude_deg = 0.0;    // The model's cyclopean amplitude.
  double saccade_start_s = 0.0;  // From onset: the eye's first motion,
  double saccade_end_s = 0.0;    // and its landing.
  double head_stop_s = 0.0;      // From onset: the head's last motion.
  bool conjugate = true;         // False in PAPER.
  // A path target's plan (null for a fixed one).
  std::shared_ptr<const PursuitPlan> path;
};

// Plans shift k's corrections from the previous shift's (nullptr for the
// first). `head_now(t)` is the model's head at clip time t under shift k,
// `head_before(t)` under the previous shift (t <= onset).
SpaceShift PlanSpaceShift(const SpacePlan& plan, const SpaceShiftInput& in,
                          const SpaceShift* previous, double previous_onset_s,
                          absl::FunctionRef<HeadPose(double)> head_now,
                          absl::FunctionRef<HeadPose(double)> head_before);

// The four corrections (left yaw, left pitch, right yaw, right pitch,
// degrees, added to the model's eye) at local time tau for head pose
// (head_yaw, head_pitch); `fixation` receives the current point's geometry
// when the target is a point.
void SpaceCorrections(const SpacePlan& plan, const SpaceShift& s, double tau,
                      double head_yaw_deg, double head_pitch_deg, double out[4],
                      Fixation* fixation);

// Applies shift `s`'s corrections to frame *f, whose head, eye and gaze
// are the model's cyclopean curves at local time tau: the per-eye fields,
// the eye and gaze as their means, the target's direction and distance.
// `saccade_end_s` is the shift's landing; the phase reads SACCADE until
// the vergence has landed too. With `free_eye` (the model's eye before its
// limit: yaw, pitch, then 0 for GAZE_LOCKED's clamp, 1 and the soft limit's
// full and current widths for NATURAL's, or 2 where no corrected eye can
// reach the limit) each eye is its
// correction added to it, then limited to `range` as the mode limits the
// eye, so the range bounds each eye rather than their uncorrected mean.
void ApplySpace(const SpacePlan& plan, const SpaceShift& s, double tau,
                double saccade_end_s, Frame* f, const double* free_eye,
                const OculomotorRange* range);

}  // namespace headeye::internal

#endif  // HEADEYE_MODEL_INTERNAL_SPACE_H_
