// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// PAPER mode against values worked out by hand from the spec's Tables 1-3
// and formulas (model-spec sections 2-4), not from the library: the paper's
// figure 9 case, the four table rows and the points halfway between them,
// clamping of the display time, X = 0 and X = +-90. The arithmetic is
// written next to each expected value so it can be checked on paper.

#include <cmath>
#include <vector>

#include "gtest/gtest.h"
#include "headeye/model/frame.h"
#include "headeye/model/plan.h"
#include "headeye/model/tables.h"
#include "model/internal/parameters.h"
#include "tests/model/model_test_util.h"
#include "tests/model/reference_model.h"
#include "tests/support/tolerance.h"

namespace headeye {
namespace {

using ::headeye::testing::HandG;
using ::headeye::testing::kLockDeg;
using ::headeye::testing::kPi;
using ::headeye::testing::MatchesReference;
using ::headeye::testing::Near;
using ::headeye::testing::PlanOf;
using ::headeye::testing::Request;
namespace ref = ::headeye::testing::reference;

constexpr SynthesisMode kPaper = SynthesisMode::kPaper;

// --- Figure 9: X = 55 degrees, T = 2.0 s -----------------------------------
//
// Row T = 2.0 of Tables 1 and 2 at A = 55:
//   T^E_1     = 0.06 * 55 + 11.02 =  3.30 + 11.02 = 14.32 frames
//   T^E_2     = 0.10 * 55 +  4.88 =  5.50 +  4.88 = 10.38 frames
//   T^E_3     = 0.01 * 55 + 20.00 =  0.55 + 20.00 = 20.55 frames
//   theta^E_2 = 0.24 * 55 + 27.18 = 13.20 + 27.18 = 40.38 degrees
//   theta^E_3 = -0.08 * 55 + 24.12 = -4.40 + 24.12 = 19.72 degrees
//   T^H_1     = 0.04 * 55 + 19.50 =  2.20 + 19.50 = 21.70 frames
//   T^H_2     = 0.18 * 55 + 13.18 =  9.90 + 13.18 = 23.08 frames
//   theta^H_2 = 0.58 * 55 +  1.56 = 31.90 +  1.56 = 33.46 degrees
// Times (D1, seconds = frames / 30; D6):
//   t_E2 = 14.32 / 30                 = 0.477333... s
//   t_E3 = (14.32 + 10.38) / 30 = 24.70 / 30 = 0.823333... s
//   t_E4 = (24.70 + 20.55) / 30 = 45.25 / 30 = 1.508333... s
//   t_H2 = 21.70 / 30                 = 0.723333... s
//   t_H3 = (21.70 + 23.08) / 30 = 44.78 / 30 = 1.492666... s
//   t_end = max(2.0, 1.508333, 1.492667) = 2.0 s
//   N(30 fps) = ceil(2.0 * 30 - 1e-9) + 1 = 60 + 1 = 61
// Final values: eye 40.38 - 19.72 = 20.66, head 33.46, gaze 54.12.

TEST(Figure9Test, Parameters) {
  const ParameterSet<double> p =
      EvaluateParameters(DefaultModelTables(), 55.0, 2.0);
  EXPECT_NEAR(p.eye_latency, 14.32, 1e-12);
  EXPECT_NEAR(p.eye_saccade_duration, 10.38, 1e-12);
  EXPECT_NEAR(p.eye_vor_duration, 20.55, 1e-12);
  EXPECT_NEAR(p.eye_saccade_angle, 40.38, 1e-12);
  EXPECT_NEAR(p.eye_vor_angle, 19.72, 1e-12);
  EXPECT_NEAR(p.head_latency, 21.70, 1e-12);
  EXPECT_NEAR(p.head_movement_duration, 23.08, 1e-12);
  EXPECT_NEAR(p.head_movement_angle, 33.46, 1e-12);
}

TEST(Figure9Test, TimelineAndLength) {
  const GazePlan plan = PlanOf(Request(55, 2.0, 30, kPaper));
  EXPECT_EQ(plan.model_display_time_s, 2.0);
  EXPECT_EQ(plan.abs_angle_deg, 55.0);
  EXPECT_EQ(plan.sign, 1.0);
  EXPECT_NEAR(plan.eye_saccade.start_s, 14.32 / 30, 1e-12);
  EXPECT_NEAR(plan.eye_saccade.duration_s, 10.38 / 30, 1e-12);
  EXPECT_NEAR(plan.eye_saccade.end_s, 24.70 / 30, 1e-12);
  EXPECT_NEAR(plan.eye_vor.start_s, 24.70 / 30, 1e-12);
  EXPECT_NEAR(plan.eye_vor.end_s, 45.25 / 30, 1e-12);
  EXPECT_NEAR(plan.eye_paper_end_s, 45.25 / 30, 1e-12);
  EXPECT_NEAR(plan.head_movement.start_s, 21.70 / 30, 1e-12);
  EXPECT_NEAR(plan.head_movement.end_s, 44.78 / 30, 1e-12);
  EXPECT_EQ(plan.end_time_s, 2.0);
  EXPECT_EQ(plan.frame_count, 61u);
  // Amplitudes, signed like X = +55.
  EXPECT_NEAR(plan.eye_saccade.amplitude_deg, 40.38, 1e-12);
  EXPECT_NEAR(plan.eye_vor.amplitude_deg, -19.72, 1e-12);
  EXPECT_NEAR(plan.head_movement.amplitude_deg, 33.46, 1e-12);

  // Other rates: N = ceil(2.0 fps - 1e-9) + 1.
  EXPECT_EQ(PlanOf(Request(55, 2.0, 60, kPaper)).frame_count, 121u);
  EXPECT_EQ(PlanOf(Request(55, 2.0, 24, kPaper)).frame_count, 49u);
  // 2.0 * 29.97 = 59.94 -> ceil 60 -> 61.
  EXPECT_EQ(PlanOf(Request(55, 2.0, 29.97, kPaper)).frame_count, 61u);
  EXPECT_EQ(PlanOf(Request(55, 2.0, 1000, kPaper)).frame_count, 2001u);
}

TEST(Figure9Test, FramesByHand) {
  const GazePlan plan = PlanOf(Request(55, 2.0, 30, kPaper));
  const double t_e2 = 14.32 / 30, d_e2 = 10.38 / 30;
  const double t_e3 = 24.70 / 30, d_e3 = 20.55 / 30;
  const double t_h2 = 21.70 / 30, d_h2 = 23.08 / 30;

  struct Expected {
    uint32_t index;
    double eye, head;
    EyePhase eye_phase;
    HeadPhase head_phase;
  };
  const Expected cases[] = {
      // Frame 14, t = 0.4667 < t_E2 = 0.4773: nothing has moved.
      {14, 0.0, 0.0, EyePhase::kLatency, HeadPhase::kLatency},
      // Frame 20, t = 0.666667, in the saccade:
      //   u = (0.666667 - 0.477333) / 0.346 = 0.5472061657
      //   sin(pi u / 2) = 0.7575485205, ^0.07 = 0.9807509372
      //   e^(1.21 (u - 1)) = 0.5781739295, g = 0.5670446232
      //   eye = 40.38 * 0.5670446232 = 22.8972618852
      {20, 40.38 * HandG((20.0 / 30 - t_e2) / d_e2, 1.21, 0.07), 0.0,
       EyePhase::kSaccade, HeadPhase::kLatency},
      // Frame 30, t = 1.0, in the VOR and the head movement:
      //   VOR: u = (1.0 - 0.823333) / 0.685 = 0.2579075426
      //        sin = 0.3941292525, ^0.39 = 0.6955031178,
      //        e^(0.01 (u - 1)) = 0.9926065425, g = 0.6903609450
      //   eye = 40.38 - 19.72 * 0.6903609450 = 26.7660821641
      //   head: u = (1.0 - 0.723333) / 0.769333 = 0.3596187175
      //        sin = 0.5353210164, ^1.08 = 0.5092176372,
      //        e^(-0.19 (u - 1)) = 1.1293841043, g = 0.5751023051
      //   head = 33.46 * 0.5751023051 = 19.2429231279
      {30, 40.38 - 19.72 * HandG((1.0 - t_e3) / d_e3, 0.01, 0.39),
       33.46 * HandG((1.0 - t_h2) / d_h2, -0.19, 1.08), EyePhase::kVor,
       HeadPhase::kMovement},
      // Frame 40, t = 1.333333:
      //   VOR u = 0.7445255474, g = 0.9657613445,
      //   eye = 40.38 - 19.72 * 0.9657613445 = 21.3351862858
      //   head u = 0.7928942808, g = 0.9813387464 (the head's shape
      //   overshoots 1 near u = 0.93 because a^H_2 < 0),
      //   head = 33.46 * 0.9813387464 = 32.8355944529
      {40, 40.38 - 19.72 * HandG((40.0 / 30 - t_e3) / d_e3, 0.01, 0.39),
       33.46 * HandG((40.0 / 30 - t_h2) / d_h2, -0.19, 1.08), EyePhase::kVor,
       HeadPhase::kMovement},
      // Frame 45, t = 1.5: head done (t_H3 = 1.4927), VOR u = 0.9878345499,
      //   g = 0.9998071514, eye = 40.38 - 19.72 * 0.9998071514 = 20.6638029735
      {45, 40.38 - 19.72 * HandG((1.5 - t_e3) / d_e3, 0.01, 0.39), 33.46,
       EyePhase::kVor, HeadPhase::kHold},
      // Frame 46, t = 1.533 >= t_E4 = 1.5083: everything holds.
      {46, 20.66, 33.46, EyePhase::kFixation, HeadPhase::kHold},
      {60, 20.66, 33.46, EyePhase::kFixation, HeadPhase::kHold},
  };
  // The literal results of the arithmetic above, to 1e-9 (ten digits).
  const double literal_eye[] = {0.0,           22.8972618852, 26.7660821641,
                                21.3351862858, 20.6638029735, 20.66,
                                20.66};
  const double literal_head[] = {0.0,   0.0,   19.2429231279, 32.8355944529,
                                 33.46, 33.46, 33.46};
  for (size_t k = 0; k < std::size(cases); ++k) {
    const Expected& e = cases[k];
    const Frame f = EvaluateFrame(plan, e.index);
    const std::string at = "frame " + std::to_string(e.index);
    EXPECT_EQ(f.index, e.index);
    EXPECT_EQ(f.time_s, e.index / 30.0);
    EXPECT_TRUE(Near(f.eye_yaw_deg, e.eye, 1e-12, at + " eye"));
    EXPECT_TRUE(Near(f.head_yaw_deg, e.head, 1e-12, at + " head"));
    EXPECT_TRUE(Near(f.gaze_yaw_deg, e.eye + e.head, 1e-12, at + " gaze"));
    EXPECT_TRUE(Near(e.eye, literal_eye[k], 1e-9, at + " hand eye"));
    EXPECT_TRUE(Near(e.head, literal_head[k], 1e-9, at + " hand head"));
    EXPECT_EQ(f.eye_phase, e.eye_phase) << at;
    EXPECT_EQ(f.head_phase, e.head_phase) << at;
  }
}

TEST(Figure9Test, FinalValues) {
  for (double fps : {24.0, 29.97, 30.0, 60.0, 120.0, 1000.0}) {
    const GazePlan plan = PlanOf(Request(55, 2.0, fps, kPaper));
    const Frame last = EvaluateFrame(plan, plan.frame_count - 1);
    EXPECT_NEAR(last.eye_yaw_deg, 20.66, 1e-9) << fps;
    EXPECT_NEAR(last.head_yaw_deg, 33.46, 1e-9) << fps;
    EXPECT_NEAR(last.gaze_yaw_deg, 54.12, 1e-9) << fps;
    EXPECT_EQ(last.eye_phase, EyePhase::kFixation);
    EXPECT_EQ(last.head_phase, HeadPhase::kHold);
    // The last frame reaches t_end = 2.0 (to within the 1e-9 of D6).
    EXPECT_GE(last.time_s, 2.0 - 1e-9 / fps) << fps;
  }
}

// --- The table rows and the halfway points ---------------------------------

// Table row `k` (0..3 for T = 0.5, 1.0, 1.5, 2.0) evaluated at A, from the
// test's own copy of the tables.
ParameterSet<double> RowAt(int k, double a) {
  const ref::Row& row = ref::kRows[k];
  double v[8];
  for (int p = 0; p < 8; ++p) v[p] = row.fit[p][0] * a + row.fit[p][1];
  return {v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7]};
}

void ExpectParamsNear(const ParameterSet<double>& actual,
                      const ParameterSet<double>& expected, double tolerance,
                      const std::string& what) {
  for (int p = 0; p < kParameterCount; ++p) {
    EXPECT_TRUE(Near(actual.*kParameterMembers<double>[p],
                     expected.*kParameterMembers<double>[p], tolerance,
                     what + " " + kParameterNames[p]));
  }
}

TEST(TableRowsTest, RowsAreTheTablesLines) {
  const double rows_t[] = {0.5, 1.0, 1.5, 2.0};
  for (int k = 0; k < 4; ++k) {
    for (double a : {0.0, 10.0, 33.3, 55.0, 90.0}) {
      ExpectParamsNear(
          EvaluateParameters(DefaultModelTables(), a, rows_t[k]), RowAt(k, a),
          1e-12, "T=" + std::to_string(rows_t[k]) + " A=" + std::to_string(a));
    }
  }
  // Spot checks by hand, A = 90:
  //   T = 0.5: theta^E_2 = 0.03 * 90 + 47.32 = 50.02; T^H_2 = -0.02 * 90 +
  //            15.54 = 13.74
  //   T = 1.0: theta^H_2 = 0.34 * 90 + 12.18 = 42.78
  //   T = 1.5: T^E_1 = 0.07 * 90 + 11.00 = 17.30
  const ModelTables& t = DefaultModelTables();
  EXPECT_NEAR(EvaluateParameters(t, 90, 0.5).eye_saccade_angle, 50.02, 1e-12);
  EXPECT_NEAR(EvaluateParameters(t, 90, 0.5).head_movement_duration, 13.74,
              1e-12);
  EXPECT_NEAR(EvaluateParameters(t, 90, 1.0).head_movement_angle, 42.78, 1e-12);
  EXPECT_NEAR(EvaluateParameters(t, 90, 1.5).eye_latency, 17.30, 1e-12);
}

TEST(TableRowsTest, HalfwayPointsAreExactlyHalfway) {
  // D3: w = (T - T_k) / 0.5 = 0.5 at T = 0.75, 1.25, 1.75.
  // By hand at A = 55, T = 0.75 (rows 0.5 and 1.0):
  //   T^E_1     = ((0.01 * 55 + 1.04) + (-0.01 * 55 + 8.54)) / 2
  //             = (1.59 + 7.99) / 2 = 4.79
  //   theta^E_2 = ((0.03 * 55 + 47.32) + (0.03 * 55 + 42.36)) / 2
  //             = (48.97 + 44.01) / 2 = 46.49
  //   theta^H_2 = ((0.08 * 55 + 16.40) + (0.34 * 55 + 12.18)) / 2
  //             = (20.80 + 30.88) / 2 = 25.84
  // T = 1.25: T^E_2 = (7.42 + 11.11) / 2 = 9.265; T = 1.75: theta^E_3 =
  // (16.57 + 19.72) / 2 = 18.145.
  const ModelTables& t = DefaultModelTables();
  const ParameterSet<double> p075 = EvaluateParameters(t, 55, 0.75);
  EXPECT_NEAR(p075.eye_latency, 4.79, 1e-12);
  EXPECT_NEAR(p075.eye_saccade_angle, 46.49, 1e-12);
  EXPECT_NEAR(p075.head_movement_angle, 25.84, 1e-12);
  EXPECT_NEAR(EvaluateParameters(t, 55, 1.25).eye_saccade_duration, 9.265,
              1e-12);
  EXPECT_NEAR(EvaluateParameters(t, 55, 1.75).eye_vor_angle, 18.145, 1e-12);

  const double mids[] = {0.75, 1.25, 1.75};
  for (int k = 0; k < 3; ++k) {
    for (double a : {0.0, 5.0, 12.345, 55.0, 77.7, 90.0}) {
      const ParameterSet<double> mid = EvaluateParameters(t, a, mids[k]);
      const ParameterSet<double> low = RowAt(k, a), high = RowAt(k + 1, a);
      for (int p = 0; p < kParameterCount; ++p) {
        const double lo = low.*kParameterMembers<double>[p];
        const double hi = high.*kParameterMembers<double>[p];
        // Halving is exact in binary, so "exactly halfway" holds to the bit.
        EXPECT_EQ(mid.*kParameterMembers<double>[p], (lo + hi) / 2)
            << "T=" << mids[k] << " A=" << a << " " << kParameterNames[p];
      }
    }
  }
}

// Whole clips at the rows and the halfway points equal the reference model
// (model-spec formulas, tests/model/reference_model.h) frame by frame.
TEST(TableRowsTest, ClipsAtRowsAndHalfwayPointsFollowTheFormulas) {
  for (double t : {0.5, 0.75, 1.0, 1.25, 1.5, 1.75, 2.0}) {
    for (double x : {-90.0, -55.0, 10.0, 55.0, 90.0}) {
      const GazePlan plan = PlanOf(Request(x, t, 30, kPaper));
      EXPECT_EQ(plan.model_display_time_s, t);
      EXPECT_EQ(plan.frame_count, ref::FrameCount(x, t, 30));
      for (uint32_t i = 0; i < plan.frame_count; ++i) {
        const Frame f = EvaluateFrame(plan, i);
        ASSERT_TRUE(MatchesReference(
            f, ref::Evaluate(x, t, true, f.time_s), kLockDeg,
            "T=" + std::to_string(t) + " X=" + std::to_string(x) + " frame " +
                std::to_string(i)));
      }
    }
  }
}

// --- Display time outside the rows (D3, D6) --------------------------------

TEST(ClampTest, ShortDisplayTimeUsesRowHalfSecond) {
  // T = 0.2 < 0.5: parameters of row 0.5. At A = 55 (by hand):
  //   T^E_1 = 1.59, T^E_2 = 5.03, T^E_3 = 10.88 -> t_E4 = 17.50 / 30 = 0.583333
  //   T^H_1 = 6.50, T^H_2 = 14.44             -> t_H3 = 20.94 / 30 = 0.698
  //   t_end = max(0.2, 0.583333, 0.698) = 0.698 s
  //   N(30) = ceil(20.94 - 1e-9) + 1 = 21 + 1 = 22
  const GazePlan short_plan = PlanOf(Request(55, 0.2, 30, kPaper));
  const GazePlan row_plan = PlanOf(Request(55, 0.5, 30, kPaper));
  EXPECT_EQ(short_plan.model_display_time_s, 0.5);
  ExpectParamsNear(short_plan.parameters, RowAt(0, 55), 1e-12, "T=0.2");
  EXPECT_NEAR(short_plan.end_time_s, 20.94 / 30, 1e-12);
  EXPECT_EQ(short_plan.frame_count, 22u);
  // The motion ends after T here, so the clip is the row's clip exactly.
  ASSERT_EQ(row_plan.frame_count, 22u);
  for (uint32_t i = 0; i < 22; ++i) {
    const Frame a = EvaluateFrame(short_plan, i),
                b = EvaluateFrame(row_plan, i);
    EXPECT_EQ(a.head_yaw_deg, b.head_yaw_deg) << i;
    EXPECT_EQ(a.eye_yaw_deg, b.eye_yaw_deg) << i;
    EXPECT_EQ(a.eye_phase, b.eye_phase) << i;
  }
  // Final values of row 0.5: eye 48.97 - 18.29 = 30.68, head 20.80.
  const Frame last = EvaluateFrame(short_plan, 21);
  EXPECT_NEAR(last.eye_yaw_deg, 30.68, 1e-9);
  EXPECT_NEAR(last.head_yaw_deg, 20.80, 1e-9);
}

TEST(ClampTest, LongDisplayTimeUsesRowTwoButKeepsItsLength) {
  // T = 5: parameters of row 2.0 (figure 9's), but t_end = max(5, 1.508,
  // 1.493) = 5 s (D6 uses the requested T): N(30) = 150 + 1 = 151.
  const GazePlan long_plan = PlanOf(Request(55, 5.0, 30, kPaper));
  const GazePlan row_plan = PlanOf(Request(55, 2.0, 30, kPaper));
  EXPECT_EQ(long_plan.model_display_time_s, 2.0);
  EXPECT_EQ(long_plan.request.display_time_s, 5.0);
  ExpectParamsNear(long_plan.parameters, RowAt(3, 55), 1e-12, "T=5");
  EXPECT_EQ(long_plan.end_time_s, 5.0);
  EXPECT_EQ(long_plan.frame_count, 151u);
  for (uint32_t i = 0; i < row_plan.frame_count; ++i) {
    const Frame a = EvaluateFrame(long_plan, i), b = EvaluateFrame(row_plan, i);
    EXPECT_EQ(a.gaze_yaw_deg, b.gaze_yaw_deg) << i;
  }
  for (uint32_t i = row_plan.frame_count; i < 151; ++i) {
    const Frame f = EvaluateFrame(long_plan, i);
    EXPECT_NEAR(f.eye_yaw_deg, 20.66, 1e-9) << i;
    EXPECT_NEAR(f.head_yaw_deg, 33.46, 1e-9) << i;
    EXPECT_EQ(f.eye_phase, EyePhase::kFixation);
  }
}

TEST(ClampTest, ClipLengthUsesRequestedTimeBetweenRowsToo) {
  // T = 3.7 at 30 fps: 3.7 * 30 = 111.00000000000001 in doubles; the 1e-9
  // of D6 keeps it from adding a frame: N = 111 + 1 = 112. At 29.97 fps:
  // 3.7 * 29.97 = 110.889 -> 111 + 1 = 112. At 1000 fps: 3700 + 1.
  EXPECT_EQ(PlanOf(Request(55, 3.7, 30, kPaper)).frame_count, 112u);
  EXPECT_EQ(PlanOf(Request(55, 3.7, 29.97, kPaper)).frame_count, 112u);
  EXPECT_EQ(PlanOf(Request(55, 3.7, 1000, kPaper)).frame_count, 3701u);
  // 60 s, the longest: 60 * 24 + 1.
  EXPECT_EQ(PlanOf(Request(55, 60, 24, kPaper)).frame_count, 1441u);
}

// --- X = 0 and X = +-90 -----------------------------------------------------

TEST(ZeroAngleTest, NoMotionSameTimingInBothModes) {
  // A = 0, row 2.0: the intercepts. t_E2 = 11.02 / 30 = 0.367333,
  // t_E3 = 15.90 / 30 = 0.53, t_E4 = 35.90 / 30 = 1.196667,
  // t_H2 = 19.50 / 30 = 0.65, t_H3 = 32.68 / 30 = 1.089333; t_end = 2.0,
  // N(30) = 61.
  for (SynthesisMode mode :
       {SynthesisMode::kPaper, SynthesisMode::kGazeLocked}) {
    for (double zero : {0.0, -0.0}) {
      const GazePlan plan = PlanOf(Request(zero, 2.0, 30, mode));
      EXPECT_EQ(plan.sign, 0.0);
      EXPECT_EQ(plan.frame_count, 61u);
      EXPECT_NEAR(plan.eye_saccade.start_s, 11.02 / 30, 1e-12);
      EXPECT_NEAR(plan.eye_saccade.end_s, 15.90 / 30, 1e-12);
      EXPECT_NEAR(plan.eye_paper_end_s, 35.90 / 30, 1e-12);
      EXPECT_NEAR(plan.head_movement.start_s, 19.50 / 30, 1e-12);
      EXPECT_NEAR(plan.head_movement.end_s, 32.68 / 30, 1e-12);
      for (uint32_t i = 0; i < plan.frame_count; ++i) {
        const Frame f = EvaluateFrame(plan, i);
        // Exactly zero, and +0 (no "-0" in the output).
        EXPECT_EQ(f.head_yaw_deg, 0.0) << i;
        EXPECT_EQ(f.eye_yaw_deg, 0.0) << i;
        EXPECT_EQ(f.gaze_yaw_deg, 0.0) << i;
        EXPECT_FALSE(std::signbit(f.head_yaw_deg) ||
                     std::signbit(f.eye_yaw_deg) ||
                     std::signbit(f.gaze_yaw_deg))
            << i;
        const ref::Sample s =
            ref::Evaluate(0.0, 2.0, mode == SynthesisMode::kPaper, f.time_s);
        EXPECT_EQ(static_cast<int>(f.eye_phase), s.eye_phase) << i;
        EXPECT_EQ(static_cast<int>(f.head_phase), s.head_phase) << i;
      }
      // Frame 12, t = 0.4: in the (motionless) saccade; frame 20, t = 0.667:
      // the eye's VOR and the head's movement.
      EXPECT_EQ(EvaluateFrame(plan, 12).eye_phase, EyePhase::kSaccade);
      EXPECT_EQ(EvaluateFrame(plan, 20).eye_phase, EyePhase::kVor);
      EXPECT_EQ(EvaluateFrame(plan, 20).head_phase, HeadPhase::kMovement);
    }
  }
}

TEST(ExtremeAngleTest, PlusMinusNinety) {
  // Row 2.0 at A = 90:
  //   theta^E_2 = 0.24 * 90 + 27.18 = 21.6 + 27.18 = 48.78
  //   theta^E_3 = -0.08 * 90 + 24.12 = -7.2 + 24.12 = 16.92
  //   theta^H_2 = 0.58 * 90 + 1.56 = 52.2 + 1.56 = 53.76
  //   final eye 48.78 - 16.92 = 31.86, head 53.76, gaze 85.62 (the paper's
  //   fit undershoots 90 here).
  //   T^E_1 = 16.42, T^E_2 = 13.88, T^E_3 = 20.90 -> t_E4 = 51.20 / 30
  //   T^H_1 = 23.10, T^H_2 = 29.38 -> t_H3 = 52.48 / 30 = 1.749333
  //   t_end = 2.0, N(60) = 121.
  for (double sign : {1.0, -1.0}) {
    const GazePlan plan = PlanOf(Request(sign * 90, 2.0, 60, kPaper));
    EXPECT_EQ(plan.frame_count, 121u);
    EXPECT_NEAR(plan.eye_paper_end_s, 51.20 / 30, 1e-12);
    EXPECT_NEAR(plan.head_movement.end_s, 52.48 / 30, 1e-12);
    const Frame last = EvaluateFrame(plan, 120);
    EXPECT_NEAR(last.eye_yaw_deg, sign * 31.86, 1e-9);
    EXPECT_NEAR(last.head_yaw_deg, sign * 53.76, 1e-9);
    EXPECT_NEAR(last.gaze_yaw_deg, sign * 85.62, 1e-9);
    // At t_E3 = 30.30 / 30 = 1.01 s the saccade has landed: eye = 48.78
    // (the VOR's g(0) = 0); the head is then at u = (1.01 - 0.77) / 0.979333.
    const Frame landed = EvaluateAt(plan, plan.eye_saccade.end_s);
    EXPECT_NEAR(landed.eye_yaw_deg, sign * 48.78, 1e-9);
    EXPECT_NEAR(
        landed.head_yaw_deg,
        sign * 53.76 *
            HandG((30.30 / 30 - 23.10 / 30) / (29.38 / 30), -0.19, 1.08),
        1e-9);
  }
}

TEST(ExtremeAngleTest, ShortDisplayTimeAtNinety) {
  // Row 0.5 at A = 90: theta^E_2 = 50.02 (the paper's eye passes 50 here;
  // PAPER mode keeps it), theta^E_3 = 17.94, theta^H_2 = 23.60.
  const GazePlan plan = PlanOf(Request(90, 0.5, 30, kPaper));
  const Frame landed = EvaluateAt(plan, plan.eye_saccade.end_s);
  EXPECT_NEAR(landed.eye_yaw_deg, 50.02, 1e-9);
  const Frame last = EvaluateFrame(plan, plan.frame_count - 1);
  EXPECT_NEAR(last.eye_yaw_deg, 50.02 - 17.94, 1e-9);
  EXPECT_NEAR(last.head_yaw_deg, 23.60, 1e-9);
}

TEST(KnownLimitTest, SmallTargetOvershootsInPaperMode) {
  // Model-spec section 4: X = 10, T = 0.5 ends with the gaze at 46 degrees:
  // (0.03 * 10 + 47.32) - (-0.01 * 10 + 18.84) + (0.08 * 10 + 16.40)
  // = 47.62 - 18.74 + 17.20 = 46.08.
  const GazePlan plan = PlanOf(Request(10, 0.5, 30, kPaper));
  EXPECT_NEAR(EvaluateFrame(plan, plan.frame_count - 1).gaze_yaw_deg, 46.08,
              1e-9);
}

}  // namespace
}  // namespace headeye
