// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// A second implementation of gaze scripts (behaviour-spec 2.1-2.7 with the
// project's vertical decisions of docs/scripts.md, "The vertical
// decisions"), written from the text on top of the reference single-shift
// model (reference_model.h) and sharing no code with model/: its own shift
// chain, its own oculomotor ellipse, recomputed on every call. The script
// suites compare the library's frames with it.

#ifndef HEADEYE_TESTS_MODEL_REFERENCE_SCRIPT_H_
#define HEADEYE_TESTS_MODEL_REFERENCE_SCRIPT_H_

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "tests/model/reference_model.h"

namespace headeye::testing::reference {

// The decisions under test (docs/scripts.md): the ellipse's vertical
// semi-axis is 0.8 of the horizontal 50 degrees, the head's vertical share
// 0.6 of its horizontal one.
inline constexpr double kOmrPitchDeg = 0.8 * kOmrDeg;
inline constexpr double kVerticalShare = 0.6;

struct Target {
  double onset, yaw, pitch, display_time;
};
struct Pose {
  double head_yaw = 0, head_pitch = 0, eye_yaw = 0, eye_pitch = 0;
};
struct ScriptSample {
  Pose pose;
  int eye_phase = 3, head_phase = 2;  // FIXATION, HOLD before the first.
  uint32_t target_index = 0;
};

// Pulls an eye direction outside the ellipse back onto it along its ray.
inline void ClampToEllipse(double* yaw, double* pitch) {
  if (*pitch == 0.0) {
    *yaw = std::min(std::max(*yaw, -kOmrDeg), kOmrDeg);
    return;
  }
  const double rho =
      std::sqrt((*yaw / kOmrDeg) * (*yaw / kOmrDeg) +
                (*pitch / kOmrPitchDeg) * (*pitch / kOmrPitchDeg));
  if (rho > 1.0) {
    *yaw /= rho;
    *pitch /= rho;
  }
}

// One shift from `start` towards `target` with display time T, `tau`
// seconds after its onset.
inline ScriptSample ShiftAt(const Pose& start, const Target& target, double t_k,
                            bool paper, double tau) {
  const double dy = target.yaw - (start.head_yaw + start.eye_yaw);
  const double dp = target.pitch - (start.head_pitch + start.eye_pitch);
  const double a = std::sqrt(dy * dy + dp * dp);
  const double a_tab = std::min(a, 90.0);
  const double uy = a > 0 ? dy / a : 0.0, up = a > 0 ? dp / a : 0.0;
  const Params p = ParamsAt(a_tab, std::min(t_k, 60.0));
  const Timeline tl = TimelineOf(p);
  const double p_sac = P(tau, tl.t_e2, tl.d_e2, kAE2, kBE2);
  const double p_vor = P(tau, tl.t_e3, tl.d_e3, kAE3, kBE3);
  const double p_head = P(tau, tl.t_h2, tl.d_h2, kAH2, kBH2);
  ScriptSample out;
  double vor_end;
  if (paper) {
    out.pose.head_yaw = start.head_yaw + uy * p.th_h2 * p_head;
    out.pose.head_pitch = start.head_pitch + up * p.th_h2 * p_head;
    const double eye = p.th_e2 * p_sac - p.th_e3 * p_vor;
    out.pose.eye_yaw = start.eye_yaw + uy * eye;
    out.pose.eye_pitch = start.eye_pitch + up * eye;
    vor_end = tl.t_e4;
  } else {
    const double r = HeadShare(p);
    out.pose.head_yaw =
        start.head_yaw + r * (target.yaw - start.head_yaw) * p_head;
    out.pose.head_pitch =
        start.head_pitch +
        kVerticalShare * r * (target.pitch - start.head_pitch) * p_head;
    double eye_yaw =
        start.head_yaw + start.eye_yaw + dy * p_sac - out.pose.head_yaw;
    double eye_pitch =
        start.head_pitch + start.eye_pitch + dp * p_sac - out.pose.head_pitch;
    ClampToEllipse(&eye_yaw, &eye_pitch);
    out.pose.eye_yaw = eye_yaw;
    out.pose.eye_pitch = eye_pitch;
    vor_end = std::max(tl.t_e3, tl.t_h3);
  }
  out.eye_phase = tau < tl.t_e2 ? 0 : tau < tl.t_e3 ? 1 : tau < vor_end ? 2 : 3;
  out.head_phase = tau < tl.t_h2 ? 0 : tau < tl.t_h3 ? 1 : 2;
  return out;
}

// The display time shift k uses: its own, or until the next onset, or 2 s.
inline double DisplayTimeOf(const std::vector<Target>& targets, size_t k) {
  if (targets[k].display_time > 0) return targets[k].display_time;
  return k + 1 < targets.size() ? targets[k + 1].onset - targets[k].onset : 2.0;
}

// The script's sample at clip time t, the chain recomputed from the start.
inline ScriptSample ScriptAt(const std::vector<Target>& targets,
                             const Pose& start, bool paper, double t) {
  ScriptSample out;
  out.pose = start;
  Pose pose = start;
  for (size_t k = 0; k < targets.size() && targets[k].onset <= t; ++k) {
    if (k > 0) {
      pose = ShiftAt(pose, targets[k - 1], DisplayTimeOf(targets, k - 1), paper,
                     targets[k].onset - targets[k - 1].onset)
                 .pose;
    }
    out = ShiftAt(pose, targets[k], DisplayTimeOf(targets, k), paper,
                  t - targets[k].onset);
    out.target_index = static_cast<uint32_t>(k);
  }
  return out;
}

// Behaviour-spec 2.6 for end_time_s = 0: the latest onset_k + t_end_k,
// whose amplitude depends on the pose at the onset.
inline double ImpliedEnd(const std::vector<Target>& targets, const Pose& start,
                         bool paper) {
  double end = 0.0;
  Pose pose = start;
  for (size_t k = 0; k < targets.size(); ++k) {
    if (k > 0) {
      pose = ShiftAt(pose, targets[k - 1], DisplayTimeOf(targets, k - 1), paper,
                     targets[k].onset - targets[k - 1].onset)
                 .pose;
    }
    const double dy = targets[k].yaw - (pose.head_yaw + pose.eye_yaw);
    const double dp = targets[k].pitch - (pose.head_pitch + pose.eye_pitch);
    const double a = std::min(std::sqrt(dy * dy + dp * dp), 90.0);
    const double t_k = DisplayTimeOf(targets, k);
    const Timeline tl = TimelineOf(ParamsAt(a, std::min(t_k, 60.0)));
    end = std::max(end, targets[k].onset + std::max({t_k, tl.t_e4, tl.t_h3}));
  }
  return end;
}

}  // namespace headeye::testing::reference

#endif  // HEADEYE_TESTS_MODEL_REFERENCE_SCRIPT_H_
