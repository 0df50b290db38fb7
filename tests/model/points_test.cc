// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// Point targets and vergence (behaviour-spec 4.1, 4.2, 4.4), checked with
// the contract's geometry written out again here (rotation matrices, not
// the model's formulas): each eye's line of sight on a static point once
// landed while the head still turns, near and far, in yaw and pitch, in
// GAZE_LOCKED and NATURAL; the vergence's sign and size, its speed and
// profile; PAPER's cyclopean curves kept; C1 in NATURAL; determinism and
// chunk and start_frame invariance; scripts without points unchanged.

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "absl/types/span.h"
#include "gtest/gtest.h"
#include "headeye/model/clip.h"
#include "headeye/model/frame.h"
#include "headeye/model/script.h"
#include "model/internal/script_plan.h"
#include "tests/model/script_test_util.h"
#include "tests/support/same_bits.h"

namespace headeye {
namespace {

using ::headeye::testing::ScriptDataOf;

constexpr double kPi = 3.14159265358979323846;
constexpr double kRad = kPi / 180.0;

struct V3 {
  double x, y, z;
};
V3 Sub(V3 a, V3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
double Dot(V3 a, V3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
double Len(V3 a) { return std::sqrt(Dot(a, a)); }

// R = Ry(yaw) * Rx(-pitch) applied to v, as two matrix products.
V3 Rotate(double yaw_deg, double pitch_deg, V3 v) {
  const double a = -pitch_deg * kRad;
  const double rx[3][3] = {
      {1, 0, 0}, {0, std::cos(a), -std::sin(a)}, {0, std::sin(a), std::cos(a)}};
  const double b = yaw_deg * kRad;
  const double ry[3][3] = {
      {std::cos(b), 0, std::sin(b)}, {0, 1, 0}, {-std::sin(b), 0, std::cos(b)}};
  const double in[3] = {v.x, v.y, v.z};
  double mid[3], out[3];
  for (int i = 0; i < 3; ++i) {
    mid[i] = 0;
    for (int j = 0; j < 3; ++j) mid[i] += rx[i][j] * in[j];
  }
  for (int i = 0; i < 3; ++i) {
    out[i] = 0;
    for (int j = 0; j < 3; ++j) out[i] += ry[i][j] * mid[j];
  }
  return {out[0], out[1], out[2]};
}

V3 D(double yaw_deg, double pitch_deg) {
  return {std::sin(yaw_deg * kRad) * std::cos(pitch_deg * kRad),
          std::sin(pitch_deg * kRad),
          std::cos(yaw_deg * kRad) * std::cos(pitch_deg * kRad)};
}

struct Geometry {
  double interocular = 0.063;
  V3 midpoint = {0.0, 0.10, 0.09};
};

V3 EyeCentre(const Geometry& g, const Frame& f, bool left) {
  const double h = (left ? 0.5 : -0.5) * g.interocular;
  return Rotate(f.head_yaw_deg, f.head_pitch_deg,
                {g.midpoint.x + h, g.midpoint.y, g.midpoint.z});
}

// The angle, degrees, between an eye's line of sight and its direction to p.
double SightError(const Geometry& g, const Frame& f, bool left, V3 p) {
  const V3 sight = left ? D(f.head_yaw_deg + f.left_eye_yaw_deg,
                            f.head_pitch_deg + f.left_eye_pitch_deg)
                        : D(f.head_yaw_deg + f.right_eye_yaw_deg,
                            f.head_pitch_deg + f.right_eye_pitch_deg);
  const V3 to = Sub(p, EyeCentre(g, f, left));
  const double c = std::clamp(Dot(sight, to) / Len(to), -1.0, 1.0);
  return std::acos(c) / kRad;
}

// The vergence a perfect fixation of p has at frame f's head pose.
double GeometricVergence(const Geometry& g, const Frame& f, V3 p) {
  const V3 l = Sub(p, EyeCentre(g, f, true));
  const V3 r = Sub(p, EyeCentre(g, f, false));
  return (std::atan2(l.x, l.z) - std::atan2(r.x, r.z)) / kRad;
}

Vec3 ToVec3(V3 v) { return {v.x, v.y, v.z}; }

GazeScript PointScript(SynthesisMode mode, V3 p, double fps = 1000.0) {
  GazeScript s;
  s.fps = fps;
  s.mode = mode;
  // The head starts turned away, so it still moves after the eyes land.
  s.start = {-20.0, -10.0, 0.0, 0.0};
  s.targets.push_back({.onset_s = 0.0, .yaw_deg = -10.0, .pitch_deg = -5.0});
  s.targets.push_back({.onset_s = 0.5, .position = ToVec3(p)});
  s.end_time_s = 3.0;
  return s;
}

struct PointCase {
  const char* label;
  V3 p;
};
// Near (0.3-0.5 m) and far (3-5 m), in yaw and in pitch, each within the
// eyes' reach from the head's starting pose.
const PointCase kPoints[] = {
    {"near_yaw", {0.15, 0.1, 0.4}},    {"near_pitch", {0.0, 0.25, 0.45}},
    {"near_down", {-0.1, -0.1, 0.45}}, {"far_yaw", {1.8, 0.2, 3.0}},
    {"far_pitch", {0.3, 1.8, 3.5}},    {"far_left", {-2.0, -0.5, 4.0}},
    {"ahead_0p3", {0.0, 0.1, 0.39}},   {"ahead_5", {0.0, 0.1, 5.09}},
};

// Whether both eyes are inside their range (the ellipse 50 by 40 deg of
// the default tables), where landing is defined; in NATURAL inside the soft
// limit's band (its inner edge at 0.9 of the range), where the limit
// leaves the eye alone.
bool EyesInRange(const Frame& f, SynthesisMode mode) {
  const double inside = mode == SynthesisMode::kNatural ? 0.9 : 0.999;
  const auto radius = [](double yaw, double pitch) {
    return std::hypot(yaw / 50.0, pitch / 40.0);
  };
  return radius(f.left_eye_yaw_deg, f.left_eye_pitch_deg) < inside &&
         radius(f.right_eye_yaw_deg, f.right_eye_pitch_deg) < inside;
}

// 4.1: from the landing on, each eye within 0.05 deg of the point, in every
// frame, while the head is still moving for a good part of it.
TEST(PointsTest, EachEyeFixatesOnceLandedWhileTheHeadTurns) {
  for (SynthesisMode mode :
       {SynthesisMode::kGazeLocked, SynthesisMode::kNatural}) {
    for (const PointCase& c : kPoints) {
      const GazeScript s = PointScript(mode, c.p);
      const internal::ScriptPlanData plan = ScriptDataOf(s);
      std::vector<Frame> frames(plan.frame_count);
      EvaluateScriptFrames(plan, 0, absl::MakeSpan(frames));
      const Geometry g;
      bool landed = false;
      int moving = 0, checked = 0;
      double worst = 0.0;
      for (const Frame& f : frames) {
        if (f.target_index != 1) continue;
        if (!landed && f.time_s > 0.5 && f.eye_phase != EyePhase::kLatency &&
            f.eye_phase != EyePhase::kSaccade) {
          landed = true;
        }
        if (!landed || !EyesInRange(f, mode)) continue;
        ++checked;
        moving += f.head_phase == HeadPhase::kMovement;
        worst = std::max(
            {worst, SightError(g, f, true, c.p), SightError(g, f, false, c.p)});
      }
      EXPECT_TRUE(landed) << c.label;
      EXPECT_GT(moving, 50) << c.label << " mode " << static_cast<int>(mode);
      EXPECT_GT(checked, 1000) << c.label;
      EXPECT_LT(worst, 0.05) << c.label << " mode " << static_cast<int>(mode);
    }
  }
}

// Each eye is limited to the range on its own (GAZE_LOCKED's clamp,
// NATURAL's soft limit), not the uncorrected mean: a near point high up,
// whose planned direction (from the midpoint at the onset) would put the
// model's eye past the range while the corrected eyes are inside it, is
// fixated once landed wherever both eyes are inside.
bool Landing(const Frame& f) {
  return f.eye_phase == EyePhase::kLatency || f.eye_phase == EyePhase::kSaccade;
}

TEST(PointsTest, EachEyeLimitedOnItsOwn) {
  const V3 p = {0.0, 0.3, 0.4};
  for (SynthesisMode mode :
       {SynthesisMode::kGazeLocked, SynthesisMode::kNatural}) {
    GazeScript s = PointScript(mode, p);
    s.start = {-30.0, -10.0, 0.0, 0.0};
    s.targets[0].yaw_deg = -20.0;
    s.targets[0].pitch_deg = 5.0;
    const internal::ScriptPlanData plan = ScriptDataOf(s);
    std::vector<Frame> frames(plan.frame_count);
    EvaluateScriptFrames(plan, 0, absl::MakeSpan(frames));
    const Geometry g;
    // NATURAL's soft limit bends the eye inside its band, 0.1 of the range
    // wide: fixation is exact inside the band's inner edge.
    const double inside = mode == SynthesisMode::kNatural ? 0.9 : 0.999;
    const auto radius = [](double yaw, double pitch) {
      return std::hypot(yaw / 50.0, pitch / 40.0);
    };
    double worst = 0.0;
    int checked = 0;
    for (const Frame& f : frames) {
      if (f.target_index != 1 || Landing(f)) continue;
      if (radius(f.left_eye_yaw_deg, f.left_eye_pitch_deg) >= inside ||
          radius(f.right_eye_yaw_deg, f.right_eye_pitch_deg) >= inside) {
        continue;
      }
      ++checked;
      worst = std::max(
          {worst, SightError(g, f, true, p), SightError(g, f, false, p)});
    }
    EXPECT_GT(checked, 1000) << static_cast<int>(mode);
    EXPECT_LT(worst, 0.05) << static_cast<int>(mode);
  }
}

// The VOR's gain exceeds 1 for a near point: while the head turns, the eye
// counter-rotates faster than the head (Viirre et al. 1986).
TEST(PointsTest, ReflexGainAboveOneNear) {
  const V3 p = {0.0, 0.1, 0.35};
  const GazeScript s = PointScript(SynthesisMode::kGazeLocked, p);
  const internal::ScriptPlanData plan = ScriptDataOf(s);
  std::vector<Frame> frames(plan.frame_count);
  EvaluateScriptFrames(plan, 0, absl::MakeSpan(frames));
  double head = 0.0, eye = 0.0;
  for (size_t i = 1; i < frames.size(); ++i) {
    const Frame& f = frames[i];
    if (f.target_index != 1 || f.eye_phase != EyePhase::kVor) continue;
    head += f.head_yaw_deg - frames[i - 1].head_yaw_deg;
    eye += f.eye_yaw_deg - frames[i - 1].eye_yaw_deg;
  }
  ASSERT_GT(head, 1.0);
  EXPECT_GT(-eye / head, 1.05);
}

// 4.2: converged (negative) on a near point, by the geometry's amount, and
// 0 for an angle target; the frame's target fields from the midpoint.
TEST(PointsTest, VergenceSignAndSizeFromTheGeometry) {
  const Geometry g;
  for (const PointCase& c : kPoints) {
    const GazeScript s = PointScript(SynthesisMode::kNatural, c.p);
    const internal::ScriptPlanData plan = ScriptDataOf(s);
    const Frame f = EvaluateScriptAt(plan, 2.9);
    const double vergence = f.left_eye_yaw_deg - f.right_eye_yaw_deg;
    EXPECT_LT(vergence, 0.0) << c.label;
    EXPECT_NEAR(vergence, GeometricVergence(g, f, c.p), 1e-6) << c.label;
    EXPECT_NEAR(f.eye_yaw_deg, (f.left_eye_yaw_deg + f.right_eye_yaw_deg) / 2,
                1e-12);
    EXPECT_NEAR(f.gaze_yaw_deg, f.head_yaw_deg + f.eye_yaw_deg, 1e-12);
    const V3 mid = Rotate(f.head_yaw_deg, f.head_pitch_deg, g.midpoint);
    const V3 to = Sub(c.p, mid);
    EXPECT_NEAR(f.fixation_distance_m, Len(to), 1e-9) << c.label;
    EXPECT_NEAR(f.target_yaw_deg, std::atan2(to.x, to.z) / kRad, 1e-9);
    EXPECT_NEAR(f.target_pitch_deg,
                std::atan2(to.y, std::hypot(to.x, to.z)) / kRad, 1e-9);
    // Before the point's onset: the angle target, at infinity.
    const Frame before = EvaluateScriptAt(plan, 0.45);
    EXPECT_EQ(before.left_eye_yaw_deg, before.right_eye_yaw_deg);
    EXPECT_EQ(before.fixation_distance_m, 0.0);
  }
  // A near point at 0.4 m straight ahead, the head at rest:
  // 2 atan(0.0315 / 0.4).
  GazeScript s = PointScript(SynthesisMode::kGazeLocked, {0.0, 0.1, 0.49});
  s.start = {};
  s.targets[0].yaw_deg = 0.0;
  s.targets[0].pitch_deg = 0.0;
  const Frame f = EvaluateScriptAt(ScriptDataOf(s), 2.9);
  EXPECT_NEAR(f.left_eye_yaw_deg - f.right_eye_yaw_deg,
              -2 * std::atan(0.0315 / 0.4) / kRad, 1e-6);
}

// 4.2: from far to a point 0.15 m (alone: a change of depth only, straight
// ahead) or 0.3 m from the eyes (with a saccade and the head turning
// toward it) and back, in every mode, with the widest eyes: the vergence
// never moves
// faster than 100 deg/s, starts no earlier than the shift and is done
// within 400 ms of its saccade (200-500 ms alone).
TEST(PointsTest, VergenceSpeedAndDuration) {
  for (SynthesisMode mode : {SynthesisMode::kGazeLocked, SynthesisMode::kPaper,
                             SynthesisMode::kNatural}) {
    for (bool alone : {false, true}) {
      GazeScript s;
      s.fps = 1000.0;
      s.mode = mode;
      s.rig.interocular_m = 0.08;
      s.targets.push_back({.onset_s = 0.0, .position = Vec3{0.0, 0.1, 5.0}});
      s.targets.push_back(
          {.onset_s = 1.0,
           .position = alone ? Vec3{0.0, 0.1, 0.24} : Vec3{0.1, 0.0, 0.35}});
      s.targets.push_back({.onset_s = 2.0, .yaw_deg = alone ? 0.0 : 30.0});
      s.end_time_s = 3.0;
      const internal::ScriptPlanData plan = ScriptDataOf(s);
      std::vector<Frame> frames(plan.frame_count);
      EvaluateScriptFrames(plan, 0, absl::MakeSpan(frames));
      // The vergence's start (first change after the onset) and end (from
      // when on it is the geometry's, within 0.01 deg, up to the next onset).
      const Geometry g{0.08, {0.0, 0.10, 0.09}};
      const V3 p = {s.targets[1].position->x_m, s.targets[1].position->y_m,
                    s.targets[1].position->z_m};
      double peak = 0.0, start = -1.0, end = -1.0;
      const double at_onset =
          frames[1000].left_eye_yaw_deg - frames[1000].right_eye_yaw_deg;
      for (size_t i = 1; i < frames.size(); ++i) {
        const Frame& f = frames[i];
        const double v0 =
            frames[i - 1].left_eye_yaw_deg - frames[i - 1].right_eye_yaw_deg;
        const double v1 = f.left_eye_yaw_deg - f.right_eye_yaw_deg;
        peak = std::max(peak, std::fabs(v1 - v0) * s.fps);
        if (f.time_s <= 1.0 || f.time_s >= 2.0) continue;
        if (start < 0 && std::fabs(v1 - at_onset) > 0.01) start = f.time_s;
        const bool on = std::fabs(v1 - GeometricVergence(g, f, p)) < 0.01;
        if (!on) end = -1.0;
        if (on && end < 0) end = f.time_s;
      }
      const std::string what = std::string(alone ? "alone" : "with saccade") +
                               " mode " + std::to_string(int(mode));
      EXPECT_LT(peak, 100.0) << what;
      ASSERT_GT(start, 1.0) << what;
      ASSERT_GT(end, start) << what;
      if (alone) {
        EXPECT_GE(end - start, 0.2 - 0.002) << what;
        EXPECT_LE(end - start, 0.5) << what;
      } else {
        EXPECT_LE(end - start, 0.4) << what;
      }
      // Back at infinity after the angle target.
      EXPECT_EQ(frames.back().left_eye_yaw_deg, frames.back().right_eye_yaw_deg)
          << what;
    }
  }
}

// 4.1: PAPER keeps the paper's cyclopean curves; only vergence is added.
TEST(PointsTest, PaperKeepsItsCyclopeanCurves) {
  const V3 p = {0.2, 0.0, 0.5};
  GazeScript s = PointScript(SynthesisMode::kPaper, p);
  const internal::ScriptPlanData plan = ScriptDataOf(s);
  // The same script with the point's planned direction as an angle.
  GazeScript angles = s;
  angles.targets[1].position.reset();
  angles.targets[1].yaw_deg = plan.shifts[1].target.yaw_deg;
  angles.targets[1].pitch_deg = plan.shifts[1].target.pitch_deg;
  const internal::ScriptPlanData reference = ScriptDataOf(angles);
  for (double t = 0.5; t < 3.0; t += 0.01) {
    const Frame a = EvaluateScriptAt(plan, t);
    const Frame b = EvaluateScriptAt(reference, t);
    EXPECT_NEAR(a.eye_yaw_deg, b.eye_yaw_deg, 1e-9) << t;
    EXPECT_NEAR(a.eye_pitch_deg, b.eye_pitch_deg, 1e-9) << t;
    EXPECT_EQ(a.head_yaw_deg, b.head_yaw_deg) << t;
  }
  const Frame end = EvaluateScriptAt(plan, 2.9);
  EXPECT_LT(end.left_eye_yaw_deg - end.right_eye_yaw_deg, -5.0);
}

// 4.4: NATURAL stays C1 with points, every 10 us through retargets in
// flight between near and far points and angles: no channel (per eye
// included) accelerates faster than 200,000 deg/s^2 (a velocity step of
// 2 deg/s between two samples 10 us apart would).
TEST(PointsTest, NaturalStaysC1) {
  GazeScript s;
  s.fps = 1000.0;
  s.mode = SynthesisMode::kNatural;
  s.targets = {{.onset_s = 0.0, .position = Vec3{0.3, 0.1, 0.4}},
               {.onset_s = 0.08, .position = Vec3{-2.0, 0.5, 3.0}},
               {.onset_s = 0.6, .yaw_deg = 40.0, .pitch_deg = -10.0},
               {.onset_s = 0.65, .position = Vec3{0.0, 0.2, 0.3}},
               {.onset_s = 1.2, .position = Vec3{0.0, 0.15, 0.5}},
               {.onset_s = 2.2, .yaw_deg = -30.0}};
  s.end_time_s = 3.0;
  const internal::ScriptPlanData plan = ScriptDataOf(s);
  const double dt = 1e-5;
  const auto channels = [](const Frame& f) {
    return std::vector<double>{f.left_eye_yaw_deg,  f.left_eye_pitch_deg,
                               f.right_eye_yaw_deg, f.right_eye_pitch_deg,
                               f.head_yaw_deg,      f.gaze_yaw_deg};
  };
  std::vector<double> a = channels(EvaluateScriptAt(plan, 0.0));
  std::vector<double> b = channels(EvaluateScriptAt(plan, dt));
  double worst = 0.0;
  for (double t = 2 * dt; t <= plan.end_time_s; t += dt) {
    const std::vector<double> c = channels(EvaluateScriptAt(plan, t));
    for (size_t i = 0; i < c.size(); ++i) {
      const double acc = std::fabs(c[i] - 2 * b[i] + a[i]) / (dt * dt);
      worst = std::max(worst, acc);
      ASSERT_LE(acc, 200000.0) << "channel " << i << " at " << t - dt;
    }
    a = b;
    b = c;
  }
  EXPECT_GT(worst, 1000.0);  // It did move.
}

// 4.4: the same frames whatever the chunking or the first frame, and the
// same plan twice.
TEST(PointsTest, ChunkAndStartFrameInvariant) {
  GazeScript s;
  s.fps = 120.0;
  s.mode = SynthesisMode::kNatural;
  s.blinks = true;
  s.seed = 3;
  s.targets = {{.onset_s = 0.1, .position = Vec3{0.3, 0.1, 0.4}},
               {.onset_s = 0.9, .yaw_deg = 40.0},
               {.onset_s = 1.0, .position = Vec3{-1.0, 0.0, 2.0}}};
  s.end_time_s = 4.0;
  const absl::StatusOr<Clip> clip = Clip::Make(s);
  ASSERT_TRUE(clip.ok()) << clip.status();
  const absl::StatusOr<Clip> again = Clip::Make(s);
  ASSERT_TRUE(again.ok());
  std::vector<Frame> whole(clip->frame_count());
  clip->Evaluate(0, absl::MakeSpan(whole));
  for (uint32_t chunk : {1u, 7u, 64u}) {
    for (uint32_t first = 0; first < whole.size(); first += chunk) {
      const uint32_t n = std::min<uint32_t>(
          chunk, static_cast<uint32_t>(whole.size()) - first);
      std::vector<Frame> part(n);
      again->Evaluate(first, absl::MakeSpan(part));
      for (uint32_t i = 0; i < n; ++i) {
        ASSERT_TRUE(::headeye::testing::SameFrame(part[i], whole[first + i]))
            << "chunk " << chunk << " frame " << first + i;
      }
    }
  }
  for (uint32_t i = 0; i < whole.size(); i += 13) {
    ASSERT_TRUE(::headeye::testing::SameFrame(clip->EvaluateFrame(i), whole[i]))
        << i;
  }
}

// A single point at onset 0 is not the single shift's fast path (whose
// target would be the angle 0): it fixates the point.
TEST(PointsTest, OneTargetPointScript) {
  GazeScript s;
  s.fps = 60.0;
  s.mode = SynthesisMode::kGazeLocked;
  s.targets = {{.onset_s = 0.0, .position = Vec3{1.0, 0.1, 1.09}}};
  const absl::StatusOr<Clip> clip = Clip::Make(s);
  ASSERT_TRUE(clip.ok());
  const Frame last = clip->EvaluateFrame(clip->frame_count() - 1);
  EXPECT_NEAR(last.gaze_yaw_deg, 45.0, 3.0);
  EXPECT_LT(SightError(Geometry(), last, true, {1.0, 0.1, 1.09}), 0.05);
}

}  // namespace
}  // namespace headeye
