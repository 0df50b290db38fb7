// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// `headeye plot`: PNG renders decoded with cairo's own PNG reader are the
// size the layout says, not blank, and have each curve's colour exactly
// where its data points fall (and not where they do not); SVG output is an
// SVG document; --compare-modes draws the three modes side by side;
// --velocity adds a velocity row; clips with pitch, blinks and several
// targets (gaze scripts) get a pitch row, a lid strip and target marks;
// bad --out values are usage errors that leave no file.

#include "headeye/plot/plot.h"

#include <cairo.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "client/cli/cli.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/support/export_cases.h"

namespace headeye::testing {
namespace {

using plot::AxisRange;
using plot::PanelGeometry;
using plot::PlotClip;
using plot::PlotImageFormat;
using plot::PlotLayout;
using plot::PlotOptions;
using plot::Rgb;
using ::testing::HasSubstr;

// A decoded PNG.
class Image {
 public:
  static std::unique_ptr<Image> Load(const std::string& path) {
    cairo_surface_t* s = cairo_image_surface_create_from_png(path.c_str());
    if (cairo_surface_status(s) != CAIRO_STATUS_SUCCESS) {
      cairo_surface_destroy(s);
      return nullptr;
    }
    return std::unique_ptr<Image>(new Image(s));
  }
  ~Image() { cairo_surface_destroy(surface_); }

  int width() const { return cairo_image_surface_get_width(surface_); }
  int height() const { return cairo_image_surface_get_height(surface_); }
  Rgb At(int x, int y) const {
    const unsigned char* row = cairo_image_surface_get_data(surface_) +
                               y * cairo_image_surface_get_stride(surface_);
    // Opaque ARGB32 in native byte order (the plot paints a white ground).
    const uint32_t p = reinterpret_cast<const uint32_t*>(row)[x];
    return {static_cast<uint8_t>(p >> 16), static_cast<uint8_t>(p >> 8),
            static_cast<uint8_t>(p)};
  }
  uint8_t Alpha(int x, int y) const {
    const unsigned char* row = cairo_image_surface_get_data(surface_) +
                               y * cairo_image_surface_get_stride(surface_);
    return static_cast<uint8_t>(reinterpret_cast<const uint32_t*>(row)[x] >>
                                24);
  }

 private:
  explicit Image(cairo_surface_t* s) : surface_(s) { cairo_surface_flush(s); }
  cairo_surface_t* surface_;
};

bool Same(Rgb a, Rgb b) { return a.r == b.r && a.g == b.g && a.b == b.b; }

std::string Describe(Rgb c) {
  return "rgb(" + std::to_string(c.r) + "," + std::to_string(c.g) + "," +
         std::to_string(c.b) + ")";
}

// The pixel containing the data point (t, yaw) has exactly `colour`: a
// curve 2.5 px wide covers that whole pixel, however the point falls in it.
::testing::AssertionResult CurveAt(const Image& image, const PanelGeometry& g,
                                   double t, double yaw, Rgb colour) {
  const int x = static_cast<int>(std::floor(g.XForTime(t)));
  const int y = static_cast<int>(std::floor(g.YForYaw(yaw)));
  const Rgb got = image.At(x, y);
  if (Same(got, colour)) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "pixel (" << x << ", " << y << ") for t=" << t << " s, yaw=" << yaw
         << " deg is " << Describe(got) << ", expected " << Describe(colour);
}

// No curve colour within `radius` pixels of the data point's column at yaw.
::testing::AssertionResult NoCurveAt(const Image& image, const PanelGeometry& g,
                                     double t, double yaw, int radius) {
  const int x = static_cast<int>(std::floor(g.XForTime(t)));
  const int y0 = static_cast<int>(std::floor(g.YForYaw(yaw)));
  for (int y = y0 - radius; y <= y0 + radius; ++y) {
    const Rgb got = image.At(x, y);
    for (Rgb c : {plot::kHeadColour, plot::kEyeColour, plot::kGazeColour}) {
      if (Same(got, c)) {
        return ::testing::AssertionFailure()
               << "curve colour " << Describe(c) << " at (" << x << ", " << y
               << ") near yaw " << yaw;
      }
    }
  }
  return ::testing::AssertionSuccess();
}

// The image is not blank: it has many colours and a sane share of ink.
void ExpectNotBlank(const Image& image) {
  std::set<uint32_t> colours;
  int64_t ink = 0;
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < image.width(); ++x) {
      const Rgb c = image.At(x, y);
      colours.insert(c.r << 16 | c.g << 8 | c.b);
      if (!Same(c, {255, 255, 255})) ++ink;
      ASSERT_EQ(image.Alpha(x, y), 255);
    }
  }
  const double share =
      static_cast<double>(ink) / (image.width() * image.height());
  EXPECT_GT(colours.size(), 50u);
  EXPECT_GT(share, 0.05);
  EXPECT_LT(share, 0.8);
}

// The plan and frames [start_frame, N) of `c`, straight from the model.
PlotClip Curves(const ExportCase& c) {
  PlotClip curves;
  absl::StatusOr<GazePlan> plan = MakeGazePlan(c.Request());
  EXPECT_TRUE(plan.ok()) << plan.status();
  if (!plan.ok()) return curves;
  curves.description = plot::DescribeShift(*plan);
  for (uint32_t i = c.start_frame; i < plan->frame_count; ++i) {
    curves.frames.push_back(EvaluateFrame(*plan, i));
  }
  return curves;
}

const ExportCase kPaper55 = {"paper", 55, 2.0, 30, SynthesisMode::kPaper, 0};
const ExportCase kLocked55 = {"locked", 55, 2.0, 30, SynthesisMode::kGazeLocked,
                              0};
const ExportCase kNatural55 = {"natural", 55, 2.0, 120, SynthesisMode::kNatural,
                               0};

// The paper's case, at 30 fps: after 1.6 s every curve holds its end value.
constexpr double kHoldTimeS = 1.8;

void ExpectPaperCurves(const Image& image, const PanelGeometry& g,
                       const PlotClip& curves) {
  const Frame& last = curves.frames.back();
  EXPECT_TRUE(
      CurveAt(image, g, kHoldTimeS, last.head_yaw_deg, plot::kHeadColour));
  EXPECT_TRUE(
      CurveAt(image, g, kHoldTimeS, last.eye_yaw_deg, plot::kEyeColour));
  EXPECT_TRUE(
      CurveAt(image, g, kHoldTimeS, last.gaze_yaw_deg, plot::kGazeColour));
  // Between the curves there is none.
  EXPECT_TRUE(NoCurveAt(image, g, kHoldTimeS,
                        (last.head_yaw_deg + last.gaze_yaw_deg) / 2, 3));
  EXPECT_TRUE(NoCurveAt(image, g, kHoldTimeS, last.eye_yaw_deg / 2, 3));
  // Moving parts: at frame times (the polyline's vertices) where the three
  // curves are far apart.
  for (uint32_t i : {27u, 33u, 40u}) {
    const Frame& f = curves.frames[i];
    EXPECT_TRUE(CurveAt(image, g, f.time_s, f.head_yaw_deg, plot::kHeadColour))
        << "frame " << i;
    EXPECT_TRUE(CurveAt(image, g, f.time_s, f.gaze_yaw_deg, plot::kGazeColour))
        << "frame " << i;
  }
  // Before the eye moves all three are 0 and gaze is drawn last.
  EXPECT_TRUE(CurveAt(image, g, 0.2, 0.0, plot::kGazeColour));
}

class PlotRenderTest : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_TRUE(dir_.ok()); }

  std::unique_ptr<Image> Render(const std::vector<PlotClip>& panels,
                                const PlotOptions& options) {
    const std::string path = dir_.File("plot.png");
    std::ofstream out(path, std::ios::binary);
    EXPECT_TRUE(
        plot::RenderPlot(panels, options, PlotImageFormat::kPng, &out).ok());
    out.close();
    return Image::Load(path);
  }

  TempDir dir_;
};

TEST_F(PlotRenderTest, CurvesLieWhereTheDataSaysWithFixedRanges) {
  const PlotClip curves = Curves(kPaper55);
  PlotOptions options;
  options.title = "fixed ranges";
  options.time_range_s = AxisRange{0.0, 2.5};
  options.yaw_range_deg = AxisRange{-20.0, 70.0};
  const absl::StatusOr<PlotLayout> layout = plot::LayoutPlot({curves}, options);
  ASSERT_TRUE(layout.ok());
  const PanelGeometry& g = layout->panels[0];
  EXPECT_EQ(g.time_s.max, 2.5);
  EXPECT_EQ(g.yaw_deg.min, -20.0);
  // The mapping is linear over the data area.
  EXPECT_DOUBLE_EQ(g.XForTime(0), g.left_px);
  EXPECT_DOUBLE_EQ(g.XForTime(2.5), g.left_px + g.width_px);
  EXPECT_DOUBLE_EQ(g.YForYaw(70), g.top_px);
  EXPECT_DOUBLE_EQ(g.YForYaw(-20), g.top_px + g.height_px);

  const auto image = Render({curves}, options);
  ASSERT_NE(image, nullptr);
  EXPECT_EQ(image->width(), layout->width_px);
  EXPECT_EQ(image->height(), layout->height_px);
  ExpectNotBlank(*image);
  ExpectPaperCurves(*image, g, curves);
  // The clip ends at 2.0 s: nothing is drawn after it.
  EXPECT_TRUE(NoCurveAt(*image, g, 2.2, curves.frames.back().head_yaw_deg, 3));
}

TEST_F(PlotRenderTest, AutomaticRangesHoldEveryCurveAndTheTarget) {
  const PlotClip paper = Curves(kPaper55);
  const ExportCase negative = {"neg", -70, 0.5, 60, SynthesisMode::kPaper, 0};
  const PlotClip other = Curves(negative);
  const absl::StatusOr<PlotLayout> layout =
      plot::LayoutPlot({paper, other}, PlotOptions{});
  ASSERT_TRUE(layout.ok());
  ASSERT_EQ(layout->panels.size(), 2u);
  const PanelGeometry& a = layout->panels[0];
  const PanelGeometry& b = layout->panels[1];
  // Shared axes, side by side, the same size.
  EXPECT_EQ(a.yaw_deg.min, b.yaw_deg.min);
  EXPECT_EQ(a.yaw_deg.max, b.yaw_deg.max);
  EXPECT_EQ(a.time_s.max, b.time_s.max);
  EXPECT_EQ(a.top_px, b.top_px);
  EXPECT_GT(b.left_px, a.left_px + a.width_px);
  EXPECT_EQ(a.width_px, b.width_px);
  EXPECT_LE(a.yaw_deg.min, -70.0);
  EXPECT_GE(a.yaw_deg.max, 55.0);
  EXPECT_EQ(a.time_s.min, 0.0);
  EXPECT_GE(a.time_s.max, std::max(paper.description.plan->end_time_s,
                                   other.description.plan->end_time_s));
  for (const PlotClip* c : {&paper, &other}) {
    for (const Frame& f : c->frames) {
      for (double v : {f.head_yaw_deg, f.eye_yaw_deg, f.gaze_yaw_deg}) {
        ASSERT_GT(v, a.yaw_deg.min);
        ASSERT_LT(v, a.yaw_deg.max);
      }
    }
  }
  // Ticks are round numbers.
  EXPECT_EQ(std::fmod(a.yaw_deg.min, a.tick_step_deg), 0.0);
}

TEST_F(PlotRenderTest, ZeroTargetStillHasARange) {
  const ExportCase zero = {"zero", 0, 1.0, 30, SynthesisMode::kGazeLocked, 0};
  const absl::StatusOr<PlotLayout> layout =
      plot::LayoutPlot({Curves(zero)}, PlotOptions{});
  ASSERT_TRUE(layout.ok());
  EXPECT_LT(layout->panels[0].yaw_deg.min, 0.0);
  EXPECT_GT(layout->panels[0].yaw_deg.max, 0.0);
}

TEST_F(PlotRenderTest, RejectsBadLayouts) {
  EXPECT_EQ(plot::LayoutPlot({}, PlotOptions{}).status().code(),
            absl::StatusCode::kInvalidArgument);
  PlotClip empty = Curves(kPaper55);
  empty.frames.clear();
  EXPECT_EQ(plot::LayoutPlot({empty}, PlotOptions{}).status().code(),
            absl::StatusCode::kInvalidArgument);
  PlotOptions inverted;
  inverted.yaw_range_deg = AxisRange{10, 10};
  EXPECT_EQ(plot::LayoutPlot({Curves(kPaper55)}, inverted).status().code(),
            absl::StatusCode::kInvalidArgument);
  PlotOptions nan_range;
  nan_range.time_range_s = AxisRange{0, std::nan("")};
  EXPECT_EQ(plot::LayoutPlot({Curves(kPaper55)}, nan_range).status().code(),
            absl::StatusCode::kInvalidArgument);
}

TEST(PlotVelocityTest, CentralDifferencesInsideOneSidedAtTheEnds) {
  // x = 10 t^2 at t = 0, 0.1, 0.2, 0.3: central differences of a parabola
  // are its exact derivative 20 t; the ends take the one-sided slopes.
  std::vector<Frame> frames(4);
  for (int i = 0; i < 4; ++i) {
    frames[i].time_s = 0.1 * i;
    frames[i].head_pitch_deg = 10 * frames[i].time_s * frames[i].time_s;
  }
  const std::vector<double> v = plot::Velocity(frames, &Frame::head_pitch_deg);
  ASSERT_EQ(v.size(), 4u);
  EXPECT_NEAR(v[0], 1.0, 1e-12);  // (0.1 - 0) / 0.1.
  EXPECT_NEAR(v[1], 2.0, 1e-12);
  EXPECT_NEAR(v[2], 4.0, 1e-12);
  EXPECT_NEAR(v[3], 5.0, 1e-12);  // (0.9 - 0.4) / 0.1.
  EXPECT_EQ(plot::Velocity({frames[0]}, &Frame::head_yaw_deg),
            std::vector<double>{0.0});
  EXPECT_TRUE(plot::Velocity({}, &Frame::head_yaw_deg).empty());
}

TEST_F(PlotRenderTest, VelocityRowsSitUnderEachPanelOnTheSameTimeAxis) {
  const PlotClip locked = Curves(kLocked55);
  const PlotClip paper = Curves(kPaper55);
  const PlotClip natural = Curves(kNatural55);
  const absl::StatusOr<PlotLayout> plain =
      plot::LayoutPlot({locked, paper, natural}, PlotOptions{});
  PlotOptions options;
  options.velocity = true;
  const absl::StatusOr<PlotLayout> layout =
      plot::LayoutPlot({locked, paper, natural}, options);
  ASSERT_TRUE(plain.ok());
  ASSERT_TRUE(layout.ok());
  EXPECT_EQ(plain->panels.size(), 3u);
  EXPECT_TRUE(plain->velocity_panels.empty());
  EXPECT_TRUE(plain->pitch_panels.empty());  // Single shifts: yaw only.
  EXPECT_EQ(plain->lid_strip_height_px, 0.0);
  ASSERT_EQ(layout->velocity_panels.size(), 3u);
  EXPECT_GT(layout->height_px, plain->height_px);
  for (size_t i = 0; i < 3; ++i) {
    const PanelGeometry& p = layout->panels[i];
    const PanelGeometry& v = layout->velocity_panels[i];
    EXPECT_EQ(v.left_px, p.left_px);
    EXPECT_EQ(v.width_px, p.width_px);
    EXPECT_EQ(v.time_s.min, p.time_s.min);
    EXPECT_EQ(v.time_s.max, p.time_s.max);
    EXPECT_GT(v.top_px, p.top_px + p.height_px);
    EXPECT_LT(v.top_px + v.height_px, layout->eye_strip_top_px);
    EXPECT_LT(v.yaw_deg.min, 0.0);  // Holds 0 and the PAPER eye's return.
  }
  // The velocity range holds every velocity of every panel.
  for (const PlotClip* c : {&locked, &paper, &natural}) {
    for (double Frame::*m :
         {&Frame::head_yaw_deg, &Frame::eye_yaw_deg, &Frame::gaze_yaw_deg}) {
      for (double v : plot::Velocity(c->frames, m)) {
        ASSERT_GT(v, layout->velocity_panels[0].yaw_deg.min);
        ASSERT_LT(v, layout->velocity_panels[0].yaw_deg.max);
      }
    }
  }
}

// The index of the largest value and the number of strict local maxima
// above `floor` (a smooth single-peaked profile has exactly one).
std::pair<size_t, int> Peaks(const std::vector<double>& v, double floor) {
  size_t best = 0;
  int peaks = 0;
  for (size_t i = 0; i < v.size(); ++i) {
    if (v[i] > v[best]) best = i;
    if (i > 0 && i + 1 < v.size() && v[i] > floor && v[i] > v[i - 1] &&
        v[i] >= v[i + 1]) {
      ++peaks;
    }
  }
  return {best, peaks};
}

TEST_F(PlotRenderTest, NaturalVelocityHasOneSmoothPeakPerPartWhereDrawn) {
  const PlotClip natural = Curves(kNatural55);
  PlotOptions options;
  options.velocity = true;
  const absl::StatusOr<PlotLayout> layout =
      plot::LayoutPlot({natural}, options);
  ASSERT_TRUE(layout.ok());
  const auto image = Render({natural}, options);
  ASSERT_NE(image, nullptr);
  const PanelGeometry& v = layout->velocity_panels[0];
  const std::vector<double> head =
      plot::Velocity(natural.frames, &Frame::head_yaw_deg);
  const std::vector<double> gaze =
      plot::Velocity(natural.frames, &Frame::gaze_yaw_deg);
  const std::vector<double> eye =
      plot::Velocity(natural.frames, &Frame::eye_yaw_deg);
  const auto [head_peak, head_peaks] = Peaks(head, 1.0);
  const auto [gaze_peak, gaze_peaks] = Peaks(gaze, 1.0);
  // One peak per part: the head's minimum-jerk turn and the eye's saccade.
  // (The gaze has a second, small rise after the saccade: 55 deg is beyond
  // the eye's range, so the head carries the gaze the rest of the way.)
  EXPECT_EQ(head_peaks, 1);
  EXPECT_EQ(Peaks(eye, 1.0).second, 1);
  EXPECT_EQ(Peaks(eye, 1.0).first, gaze_peak);
  EXPECT_GE(gaze_peaks, 1);
  // A +55 deg shift: both peaks positive, the gaze's (the saccade) first
  // and several times faster than the head's.
  EXPECT_GT(head[head_peak], 20.0);
  EXPECT_GT(gaze[gaze_peak], 3 * head[head_peak]);
  EXPECT_LT(gaze_peak, head_peak);
  const Frame& hf = natural.frames[head_peak];
  const Frame& gf = natural.frames[gaze_peak];
  EXPECT_TRUE(
      CurveAt(*image, v, hf.time_s, head[head_peak], plot::kHeadColour));
  EXPECT_TRUE(
      CurveAt(*image, v, gf.time_s, gaze[gaze_peak], plot::kGazeColour));
  // Before the saccade nothing moves: every curve is on 0, gaze on top.
  EXPECT_TRUE(CurveAt(*image, v, 0.1, 0.0, plot::kGazeColour));
  // Above the head's peak, at its time, there is no head curve.
  EXPECT_TRUE(NoCurveAt(*image, v, hf.time_s, head[head_peak] + 60, 2));
}

// A gaze script's panel: frames with pitch and blinks, described by the
// script (targets with marked onsets, no plan).
PlotClip ScriptCurves() {
  PlotClip curves;
  curves.frames = ScriptFrames();
  curves.description = plot::DescribeScript(ExportScript());
  curves.description.label = "script, NATURAL mode";
  return curves;
}

// The earlier panel type draws the same PNG bytes as the clip it converts
// to, for a shift (its plan) and a script (its targets).
TEST_F(PlotRenderTest, TheDeprecatedPanelTypeDrawsTheSameImage) {
  const PlotClip shift = Curves(kPaper55);
  plot::PlotCurves old_shift{*shift.description.plan, shift.frames};
  const PlotClip script = ScriptCurves();
  plot::PlotCurves old_script;
  old_script.frames = script.frames;
  old_script.targets = script.description.targets;
  old_script.label = script.description.label;
  for (const auto& [clip, curves] :
       {std::pair<const PlotClip&, const plot::PlotCurves&>{shift, old_shift},
        {script, old_script}}) {
    std::ostringstream a, b;
    ASSERT_TRUE(
        plot::RenderPlot({clip}, PlotOptions{}, PlotImageFormat::kPng, &a)
            .ok());
    ASSERT_TRUE(plot::RenderPlot(std::vector<plot::PlotCurves>{curves},
                                 PlotOptions{}, PlotImageFormat::kPng, &b)
                    .ok());
    EXPECT_GT(a.str().size(), 1000u);
    EXPECT_TRUE(a.str() == b.str());
  }
}

TEST_F(PlotRenderTest, ScriptsGetAPitchRowTargetMarksAndALidStrip) {
  const PlotClip script = ScriptCurves();
  PlotOptions options;
  options.title = "script";
  options.velocity = true;
  const absl::StatusOr<PlotLayout> layout = plot::LayoutPlot({script}, options);
  ASSERT_TRUE(layout.ok());
  ASSERT_EQ(layout->pitch_panels.size(), 1u);
  ASSERT_EQ(layout->velocity_panels.size(), 1u);
  const PanelGeometry& yaw = layout->panels[0];
  const PanelGeometry& pitch = layout->pitch_panels[0];
  const PanelGeometry& vel = layout->velocity_panels[0];
  EXPECT_GT(pitch.top_px, yaw.top_px + yaw.height_px);
  EXPECT_GT(vel.top_px, pitch.top_px + pitch.height_px);
  EXPECT_GT(layout->lid_strip_height_px, 0.0);
  EXPECT_GT(layout->lid_strip_top_px, layout->head_strip_top_px);
  EXPECT_LE(pitch.yaw_deg.min, -10.0);  // Holds every target's pitch.
  EXPECT_GE(pitch.yaw_deg.max, 20.0);

  const auto image = Render({script}, options);
  ASSERT_NE(image, nullptr);
  EXPECT_EQ(image->height(), layout->height_px);
  ExpectNotBlank(*image);
  // Target 2's level (pitch -10 deg, from 0.9 s to 1.7 s) is drawn dashed
  // in the target colour where no curve is: at 0.92 s the gaze has not left
  // the first target yet.
  bool level = false;
  for (double t = 0.905; t < 0.95 && !level; t += 0.002) {
    const int x = static_cast<int>(std::floor(pitch.XForTime(t)));
    const int y = static_cast<int>(std::floor(pitch.YForYaw(-10.0)));
    level = Same(image->At(x, y), plot::kTargetColour);
  }
  EXPECT_TRUE(level) << "no target level at pitch -10 after 0.9 s";
  // Each onset has a tick at the top of the yaw row.
  for (const plot::PlotTarget& t : script.description.targets) {
    const int x = static_cast<int>(std::floor(yaw.XForTime(t.onset_s)));
    const int y = static_cast<int>(yaw.top_px) + 4;
    EXPECT_TRUE(Same(image->At(x, y), plot::kTargetColour) ||
                Same(image->At(x + 1, y), plot::kTargetColour))
        << "no onset tick at " << t.onset_s << " s";
  }
  // The gaze holds the last target in both rows at the end.
  const Frame& last = script.frames.back();
  EXPECT_TRUE(CurveAt(*image, yaw, last.time_s - 0.05, last.gaze_yaw_deg,
                      plot::kGazeColour));
  EXPECT_TRUE(CurveAt(*image, pitch, last.time_s - 0.05, last.gaze_pitch_deg,
                      plot::kGazeColour));
  // The lid strip is filled to the closure: at the most closed frame the
  // strip is lid-coloured just above its bottom.
  size_t closed = 0;
  for (size_t i = 0; i < script.frames.size(); ++i) {
    if (script.frames[i].eyelid_closure >
        script.frames[closed].eyelid_closure) {
      closed = i;
    }
  }
  ASSERT_GT(script.frames[closed].eyelid_closure, 0.5);
  const int x =
      static_cast<int>(std::floor(yaw.XForTime(script.frames[closed].time_s)));
  const int bottom =
      static_cast<int>(layout->lid_strip_top_px + layout->lid_strip_height_px) -
      3;
  EXPECT_TRUE(Same(image->At(x, bottom), plot::kLidColour));
  // With the lids open (time 0) the strip is not lid-coloured.
  const int x0 = static_cast<int>(std::floor(yaw.XForTime(0.02)));
  EXPECT_FALSE(Same(image->At(x0, bottom), plot::kLidColour));
}

TEST(PlotFormatTest, FromTheExtension) {
  EXPECT_EQ(*plot::PlotFormatForPath("a/b.svg"), PlotImageFormat::kSvg);
  EXPECT_EQ(*plot::PlotFormatForPath("B.PNG"), PlotImageFormat::kPng);
  for (const char* bad : {"plot.jpg", "png", ".png", "plot.svg.gz", ""}) {
    const auto f = plot::PlotFormatForPath(bad);
    EXPECT_EQ(f.status().code(), absl::StatusCode::kInvalidArgument) << bad;
    // The library names the problem, not a CLI flag (the CLI adds --out).
    EXPECT_THAT(
        std::string(f.status().message()),
        ::testing::StartsWith("the plot file must end in .svg or .png"));
  }
}

TEST(PlotTitleTest, NamesTheRequest) {
  EXPECT_EQ(plot::PlotTitle(kPaper55.Request(), true),
            "Gaze shift to 55 deg, display time 2 s, 30 fps, PAPER mode");
  EXPECT_EQ(plot::PlotTitle(kLocked55.Request(), false),
            "Gaze shift to 55 deg, display time 2 s, 30 fps");
}

// The real binary, as a user runs it.
class PlotCliTest : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_TRUE(dir_.ok()); }

  SubprocessResult Plot(const ExportCase& c, const std::string& out,
                        bool compare_modes = false, bool velocity = false) {
    std::vector<std::string> argv = {kHeadeyeBinary, "plot"};
    for (const std::string& flag : c.Flags()) argv.push_back(flag);
    if (!out.empty()) argv.push_back("--out=" + out);
    if (compare_modes) argv.push_back("--compare-modes");
    if (velocity) argv.push_back("--velocity");
    return RunTool(argv);
  }

  TempDir dir_;
};

TEST_F(PlotCliTest, PngOfThePaperCase) {
  const std::string path = dir_.File("paper.png");
  const SubprocessResult r = Plot(kPaper55, path);
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  EXPECT_EQ(r.stdout_text, "");
  const auto image = Image::Load(path);
  ASSERT_NE(image, nullptr);
  const PlotClip curves = Curves(kPaper55);
  const absl::StatusOr<PlotLayout> layout =
      plot::LayoutPlot({curves}, PlotOptions{});
  ASSERT_TRUE(layout.ok());
  EXPECT_EQ(image->width(), layout->width_px);
  EXPECT_EQ(image->height(), layout->height_px);
  EXPECT_EQ(image->width(), 1009);
  EXPECT_EQ(image->height(), 512);
  ExpectNotBlank(*image);
  ExpectPaperCurves(*image, layout->panels[0], curves);
}

TEST_F(PlotCliTest, CompareModesDrawsTheThreeModesSideBySide) {
  const std::string path = dir_.File("all.png");
  const SubprocessResult r =
      Plot(kLocked55, path, /*compare_modes=*/true, /*velocity=*/true);
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const auto image = Image::Load(path);
  ASSERT_NE(image, nullptr);
  const PlotClip locked = Curves(kLocked55);
  const PlotClip paper = Curves(kPaper55);
  ExportCase natural_case = kNatural55;
  natural_case.fps = kLocked55.fps;
  const PlotClip natural = Curves(natural_case);
  PlotOptions options;
  options.velocity = true;
  const absl::StatusOr<PlotLayout> layout =
      plot::LayoutPlot({locked, paper, natural}, options);
  ASSERT_EQ(layout->panels.size(), 3u);
  ASSERT_EQ(layout->velocity_panels.size(), 3u);
  ASSERT_TRUE(layout.ok());
  EXPECT_EQ(image->width(), layout->width_px);
  EXPECT_EQ(image->height(), layout->height_px);
  ExpectNotBlank(*image);
  // Left: GAZE_LOCKED, the gaze ends on the target exactly.
  const PanelGeometry& left = layout->panels[0];
  EXPECT_TRUE(CurveAt(*image, left, kHoldTimeS, 55.0, plot::kGazeColour));
  EXPECT_TRUE(CurveAt(*image, left, kHoldTimeS,
                      locked.frames.back().head_yaw_deg, plot::kHeadColour));
  // Middle: PAPER, the curves of the paper's case.
  ExpectPaperCurves(*image, layout->panels[1], paper);
  // Right: NATURAL, the gaze also ends on the target, the head where its
  // frames say.
  const PanelGeometry& right = layout->panels[2];
  EXPECT_TRUE(CurveAt(*image, right, kHoldTimeS, 55.0, plot::kGazeColour));
  EXPECT_TRUE(CurveAt(*image, right, kHoldTimeS,
                      natural.frames.back().head_yaw_deg, plot::kHeadColour));
  // The velocity rows: the head's peak in each mode where its frames put it.
  // (GAZE_LOCKED is left out: its gaze velocity crosses the head's there.)
  for (size_t i = 1; i < 3; ++i) {
    const PlotClip& c = i == 1 ? paper : natural;
    const std::vector<double> head =
        plot::Velocity(c.frames, &Frame::head_yaw_deg);
    const size_t peak = Peaks(head, 1.0).first;
    EXPECT_TRUE(CurveAt(*image, layout->velocity_panels[i],
                        c.frames[peak].time_s, head[peak], plot::kHeadColour))
        << "panel " << i;
  }
}

TEST_F(PlotCliTest, SvgIsAnSvgDocument) {
  const std::string path = dir_.File("plot.svg");
  const SubprocessResult r = Plot(kPaper55, path);
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const std::string svg = ReadFile(path);
  EXPECT_THAT(svg, ::testing::StartsWith("<?xml"));
  EXPECT_THAT(svg, HasSubstr("<svg"));
  EXPECT_THAT(svg, HasSubstr("width=\"1009px\""));
  EXPECT_THAT(svg, HasSubstr("</svg>"));
}

TEST_F(PlotCliTest, BadOutIsAUsageErrorAndLeavesNoFile) {
  SubprocessResult r = Plot(kPaper55, "");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.stderr_text,
            "headeye: --out: required for plot (FILE.svg or FILE.png)\n");
  const std::string jpg = dir_.File("plot.jpg");
  r = Plot(kPaper55, jpg);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.stderr_text, HasSubstr("--out: the plot file must end in .svg "
                                       "or .png; got '"));
  EXPECT_FALSE(std::filesystem::exists(jpg));
  r = Plot(kPaper55, dir_.File("no/such/dir/plot.png"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.stderr_text, HasSubstr("--out: cannot write"));
  ExportCase bad = kPaper55;
  bad.angle_deg = 120;
  r = Plot(bad, dir_.File("bad.png"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.stderr_text, HasSubstr("--angle"));
  EXPECT_FALSE(std::filesystem::exists(dir_.File("bad.png")));
}

// Through any Backend: a stream that breaks mid-clip fails the plot with
// the back end's status and leaves no image.
class BreakingBackend : public client::Client {
 public:
  absl::Status SynthesizeClip(const client::ClipSource& source,
                              uint32_t start_frame,
                              const client::FrameSink& sink) override {
    int sent = 0;
    return local_->SynthesizeClip(
        source, start_frame, [&](const Frame& f) -> absl::Status {
          if (sent++ == 5) {
            return absl::UnavailableError("server gone");
          }
          return sink(f);
        });
  }
  absl::StatusOr<GazePlan> Plan(const GazeRequest& request) override {
    ++plans;
    return local_->Plan(request);
  }
  int plans = 0;

 private:
  std::unique_ptr<client::Client> local_ = client::MakeLocalClient();
};

TEST(PlotBackendTest, ABrokenStreamFailsAndLeavesNoImage) {
  TempDir dir;
  ASSERT_TRUE(dir.ok());
  cli::CliOptions o;
  o.command = "plot";
  o.request.angle_deg = 30;
  o.request.display_time_s = 1.0;
  o.request.fps = 60;
  o.out = dir.File("plot.png");
  auto factory = [](const cli::CliOptions&, const cli::ModelChoice&)
      -> absl::StatusOr<std::unique_ptr<client::Client>> {
    return std::make_unique<BreakingBackend>();
  };
  std::ostringstream out, err;
  EXPECT_EQ(cli::RunCli(o, factory, out, err), cli::kExitFailure);
  EXPECT_EQ(err.str(), "headeye: UNAVAILABLE: server gone\n");
  EXPECT_TRUE(std::filesystem::is_empty(dir.File("")));
}

}  // namespace
}  // namespace headeye::testing

namespace headeye::testing {
namespace {

// A pixel of exactly `colour` within `radius` pixels of the data point.
bool ColourNear(const Image& image, const PanelGeometry& g, double t,
                double value, Rgb colour, int radius) {
  const int x0 = static_cast<int>(std::floor(g.XForTime(t)));
  const int y0 = static_cast<int>(std::floor(g.YForYaw(value)));
  for (int x = x0 - radius; x <= x0 + radius; ++x) {
    for (int y = y0 - radius; y <= y0 + radius; ++y) {
      if (Same(image.At(x, y), colour)) return true;
    }
  }
  return false;
}

// A pixel darker than any curve colour near the point (the dotted track is
// black; its dots are too small to be pure black everywhere).
bool DarkNear(const Image& image, const PanelGeometry& g, double t,
              double value, int radius) {
  const int x0 = static_cast<int>(std::floor(g.XForTime(t)));
  const int y0 = static_cast<int>(std::floor(g.YForYaw(value)));
  for (int x = x0 - radius; x <= x0 + radius; ++x) {
    for (int y = y0 - radius; y <= y0 + radius; ++y) {
      const Rgb c = image.At(x, y);
      if (c.r < 90 && c.g < 90 && c.b < 90) return true;
    }
  }
  return false;
}

// Frames of a character converged on a point that moves from 30 to -30
// deg: the two eyes apart (left 20, right -20), the lids lifted 15 deg.
PlotClip ConvergedClip() {
  PlotClip clip;
  for (int i = 0; i <= 120; ++i) {
    Frame f;
    f.index = static_cast<uint32_t>(i);
    f.time_s = i / 60.0;
    f.left_eye_yaw_deg = 20.0;
    f.right_eye_yaw_deg = -20.0;
    f.left_eye_pitch_deg = -5.0;
    f.right_eye_pitch_deg = -5.0;
    f.eye_pitch_deg = -5.0;
    f.gaze_pitch_deg = -5.0;
    f.target_yaw_deg = 30.0 - 60.0 * i / 120.0;
    f.target_pitch_deg = -10.0;
    f.fixation_distance_m = 0.5;
    f.upper_lid_deg = 15.0;
    f.eye_phase = EyePhase::kFixation;
    f.head_phase = HeadPhase::kHold;
    clip.frames.push_back(f);
  }
  clip.description.targets = {{0.0, 0.0, 0.0, /*in_space=*/true}};
  clip.description.mark_onsets = true;
  clip.description.end_time_s = 2.0;
  return clip;
}

TEST_F(PlotRenderTest, TheTargetsTrackEachEyeAndTheLidsLiftAreDrawn) {
  const PlotClip clip = ConvergedClip();
  PlotOptions options;
  options.title = "point";
  const absl::StatusOr<PlotLayout> layout = plot::LayoutPlot({clip}, options);
  ASSERT_TRUE(layout.ok());
  ASSERT_EQ(layout->pitch_panels.size(), 1u);  // The lids' lift makes one.
  const PanelGeometry& yaw = layout->panels[0];
  const PanelGeometry& pitch = layout->pitch_panels[0];
  EXPECT_LE(yaw.yaw_deg.min, -30.0);  // The track's range is held.
  EXPECT_GE(yaw.yaw_deg.max, 30.0);
  EXPECT_GE(pitch.yaw_deg.max, 15.0);
  const auto image = Render({clip}, options);
  ASSERT_NE(image, nullptr);
  for (double t : {0.3, 0.9, 1.6}) {
    EXPECT_TRUE(ColourNear(*image, yaw, t, 20.0, plot::kLeftEyeColour, 1))
        << "left eye at " << t;
    EXPECT_TRUE(ColourNear(*image, yaw, t, -20.0, plot::kRightEyeColour, 1))
        << "right eye at " << t;
    // The mean eye (0) is drawn as before, between them.
    EXPECT_TRUE(CurveAt(*image, yaw, t, 0.0, plot::kGazeColour));
  }
  // The track, dotted, where the target is at each time (and nowhere on
  // the level 0 a target's dashed level would have been drawn at).
  int dark = 0;
  for (int i = 10; i <= 110; i += 5) {
    const Frame& f = clip.frames[i];
    dark += DarkNear(*image, yaw, f.time_s, f.target_yaw_deg, 2) ? 1 : 0;
  }
  EXPECT_GE(dark, 18) << "of 21 points on the track";
  EXPECT_FALSE(ColourNear(*image, yaw, 1.2, 10.0, plot::kTargetColour, 2));
  // The lids' lift in the pitch row, dashed.
  bool lid = false;
  for (double t = 0.2; t < 0.6 && !lid; t += 0.01) {
    lid = ColourNear(*image, pitch, t, 15.0, plot::kUpperLidColour, 1);
  }
  EXPECT_TRUE(lid);
  // The target's pitch track at -10.
  EXPECT_TRUE(DarkNear(*image, pitch, 1.0, -10.0, 3));
}

TEST_F(PlotRenderTest, ClipsWithoutThemDrawNoTrackNoEyesNoLift) {
  const PlotClip script = ScriptCurves();
  PlotOptions options;
  options.title = "script";
  const absl::StatusOr<PlotLayout> layout = plot::LayoutPlot({script}, options);
  ASSERT_TRUE(layout.ok());
  const auto image = Render({script}, options);
  ASSERT_NE(image, nullptr);
  const PanelGeometry& g = layout->panels[0];
  for (int x = static_cast<int>(g.left_px) + 2;
       x < static_cast<int>(g.left_px + g.width_px) - 2; ++x) {
    for (int y = static_cast<int>(g.top_px) + 2;
         y < static_cast<int>(g.top_px + g.height_px) - 2; ++y) {
      const Rgb c = image->At(x, y);
      ASSERT_FALSE(Same(c, plot::kLeftEyeColour) ||
                   Same(c, plot::kRightEyeColour))
          << x << "," << y;
    }
  }
}

}  // namespace
}  // namespace headeye::testing
