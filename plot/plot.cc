// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0

#include "headeye/plot/plot.h"

#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <utility>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "headeye/model/numbers.h"
#include "plot/behaviour_marks.h"

namespace headeye::plot {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Layout, pixels. One panel's data area is kDataWidth x kDataHeight; the
// left margin holds the yaw tick labels and axis label, the right column
// the legend, the bottom the time ticks, time label and the phase strips.
constexpr double kDataWidth = 700;
constexpr double kDataHeight = 360;
constexpr double kLeftMargin = 84;
constexpr double kPanelGap = 90;
constexpr double kLegendWidth = 225;
constexpr double kTitleHeight = 46;
constexpr double kSubtitleHeight = 26;
constexpr double kTickLabelBaseline = 20;  // Below the data area.
constexpr double kTimeLabelBaseline = 44;
constexpr double kStripTop = 56;
constexpr double kStripHeight = 16;
constexpr double kStripGap = 4;
constexpr double kBottomMargin = 14;
// Rows under the yaw row: pitch and velocity, with room above each for the
// tick labels of the row before.
constexpr double kPitchHeight = 240;
constexpr double kVelocityHeight = 240;
constexpr double kRowGap = 34;
constexpr double kLidStripHeight = 28;
constexpr double kOnsetTickPx = 10;

// Shaded bands and strips: a colour laid over white at kBandAlpha, the same
// in the data area and in the strips so the legend matches both.
constexpr double kBandAlpha = 0.22;
constexpr Rgb kSaccadeBand = {214, 39, 40};
constexpr Rgb kVorBand = {148, 103, 189};
constexpr Rgb kHeadMovementBand = {23, 190, 207};
constexpr Rgb kQuietBand = {150, 150, 150};  // Latency, fixation, hold.
constexpr Rgb kFrameColour = {0, 0, 0};
constexpr Rgb kGridColour = {225, 225, 225};

constexpr char kFont[] = "DejaVu Sans";

void SetColour(cairo_t* cr, Rgb c, double alpha = 1.0) {
  cairo_set_source_rgba(cr, c.r / 255.0, c.g / 255.0, c.b / 255.0, alpha);
}

// A round tick distance (1, 2 or 5 times a power of ten) giving about
// `count` ticks over `span`.
double NiceStep(double span, double count) {
  const double raw = span / count;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  const double norm = raw / magnitude;
  const double factor = norm < 1.5 ? 1 : norm < 3 ? 2 : norm < 7 ? 5 : 10;
  return factor * magnitude;
}

// Decimals that show every multiple of `step` exactly (step = 1, 2 or 5
// times a power of ten).
int DecimalsFor(double step) {
  return std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
}

std::string TickLabel(double value, double step) {
  std::string text = absl::StrFormat("%.*f", DecimalsFor(step), value);
  if (text.front() == '-' &&
      text.find_first_not_of("-0.") == std::string::npos) {
    text.erase(0, 1);  // "-0" reads as a different tick from "0".
  }
  return text;
}

// Text at (x, y) with `align` 0 = left, 0.5 = centred, 1 = right edge at x;
// y is the baseline.
void DrawText(cairo_t* cr, const std::string& text, double x, double y,
              double size, double align = 0.0, bool bold = false) {
  cairo_select_font_face(
      cr, kFont, CAIRO_FONT_SLANT_NORMAL,
      bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
  cairo_text_extents_t extents;
  cairo_text_extents(cr, text.c_str(), &extents);
  cairo_move_to(cr, x - align * extents.x_advance, y);
  cairo_show_text(cr, text.c_str());
}

double TextWidth(cairo_t* cr, const std::string& text, double size) {
  cairo_select_font_face(cr, kFont, CAIRO_FONT_SLANT_NORMAL,
                         CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
  cairo_text_extents_t extents;
  cairo_text_extents(cr, text.c_str(), &extents);
  return extents.x_advance;
}

struct Interval {
  double start_s;
  double end_s;
  Rgb colour;
  const char* name;
};

std::vector<Interval> EyeIntervals(const GazePlan& plan, double end_s) {
  const double fixation_start =
      std::max(plan.eye_saccade.end_s, plan.eye_vor.end_s);
  return {{0.0, plan.eye_saccade.start_s, kQuietBand, "latency"},
          {plan.eye_saccade.start_s, plan.eye_saccade.end_s, kSaccadeBand,
           "saccade"},
          {plan.eye_vor.start_s, plan.eye_vor.end_s, kVorBand, "VOR"},
          {fixation_start, end_s, kQuietBand, "fixation"}};
}

std::vector<Interval> HeadIntervals(const GazePlan& plan, double end_s) {
  return {{0.0, plan.head_movement.start_s, kQuietBand, "latency"},
          {plan.head_movement.start_s, plan.head_movement.end_s,
           kHeadMovementBand, "movement"},
          {plan.head_movement.end_s, end_s, kQuietBand, "hold"}};
}

Interval EyeBand(EyePhase phase) {
  switch (phase) {
    case EyePhase::kSaccade:
      return {0, 0, kSaccadeBand, "saccade"};
    case EyePhase::kVor:
      return {0, 0, kVorBand, "VOR"};
    case EyePhase::kFixation:
      return {0, 0, kQuietBand, "fixation"};
    case EyePhase::kLatency:
      break;
  }
  return {0, 0, kQuietBand, "latency"};
}

Interval HeadBand(HeadPhase phase) {
  switch (phase) {
    case HeadPhase::kMovement:
      return {0, 0, kHeadMovementBand, "movement"};
    case HeadPhase::kHold:
      return {0, 0, kQuietBand, "hold"};
    case HeadPhase::kLatency:
      break;
  }
  return {0, 0, kQuietBand, "latency"};
}

// Runs of one phase in the frames: [first frame's time, next run's first
// frame's time), the last run to `end_s`.
template <typename Phase>
std::vector<Interval> RunsOf(const std::vector<Frame>& frames,
                             Phase Frame::*member, Interval (*band)(Phase),
                             double end_s) {
  std::vector<Interval> out;
  for (size_t i = 0; i < frames.size(); ++i) {
    if (i > 0 && frames[i].*member == frames[i - 1].*member) continue;
    if (!out.empty()) out.back().end_s = frames[i].time_s;
    Interval in = band(frames[i].*member);
    in.start_s = frames[i].time_s;
    in.end_s = end_s;
    out.push_back(in);
  }
  return out;
}

std::vector<Interval> EyeIntervalsOf(const PlotClip& c, double end_s) {
  const std::optional<GazePlan>& plan = c.description.plan;
  if (plan.has_value()) return EyeIntervals(*plan, end_s);
  return RunsOf(c.frames, &Frame::eye_phase, &EyeBand, end_s);
}

std::vector<Interval> HeadIntervalsOf(const PlotClip& c, double end_s) {
  const std::optional<GazePlan>& plan = c.description.plan;
  if (plan.has_value()) return HeadIntervals(*plan, end_s);
  return RunsOf(c.frames, &Frame::head_phase, &HeadBand, end_s);
}

// Fills [x(start), x(end)) x [top, top + height) for each interval inside
// the panel's time range, labelling it when `label` and the name fits.
void DrawIntervals(cairo_t* cr, const PanelGeometry& g,
                   const std::vector<Interval>& intervals, double top,
                   double height, bool label) {
  const double left = g.left_px;
  const double right = g.left_px + g.width_px;
  for (const Interval& in : intervals) {
    const double x0 = std::clamp(g.XForTime(in.start_s), left, right);
    const double x1 = std::clamp(g.XForTime(in.end_s), left, right);
    if (x1 - x0 <= 0) continue;
    SetColour(cr, in.colour, kBandAlpha);
    cairo_rectangle(cr, x0, top, x1 - x0, height);
    cairo_fill(cr);
    if (label && TextWidth(cr, in.name, 10) + 4 <= x1 - x0) {
      SetColour(cr, kFrameColour);
      DrawText(cr, in.name, (x0 + x1) / 2, top + height - 4, 10, 0.5);
    }
  }
}

void DrawPolyline(cairo_t* cr, const PanelGeometry& g,
                  const std::vector<Frame>& frames,
                  const std::vector<double>& values, Rgb colour, bool dashed) {
  SetColour(cr, colour);
  cairo_set_line_width(cr, kCurveWidthPx);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr, dashed ? CAIRO_LINE_CAP_BUTT : CAIRO_LINE_CAP_ROUND);
  const double dashes[] = {7.0, 4.0};
  cairo_set_dash(cr, dashed ? dashes : nullptr, dashed ? 2 : 0, 0);
  for (size_t i = 0; i < frames.size(); ++i) {
    const double x = g.XForTime(frames[i].time_s);
    const double y = g.YForYaw(values[i]);
    if (i == 0) {
      cairo_move_to(cr, x, y);
    } else {
      cairo_line_to(cr, x, y);
    }
  }
  if (frames.size() == 1) cairo_rel_line_to(cr, 0, 0);  // A dot.
  cairo_stroke(cr);
  cairo_set_dash(cr, nullptr, 0, 0);
}

std::vector<double> Values(const std::vector<Frame>& frames,
                           double Frame::*member) {
  std::vector<double> out;
  out.reserve(frames.size());
  for (const Frame& f : frames) out.push_back(f.*member);
  return out;
}

// Grid, ticks, tick labels and the value axis label of one row.
void DrawAxes(cairo_t* cr, const PanelGeometry& g, const std::string& label,
              bool time_label) {
  const double left = g.left_px;
  const double top = g.top_px;
  const double right = left + g.width_px;
  const double bottom = top + g.height_px;
  cairo_set_line_width(cr, 1.0);
  cairo_set_dash(cr, nullptr, 0, 0);
  const double t_first = std::ceil(g.time_s.min / g.tick_step_s - 1e-9);
  const double t_last = std::floor(g.time_s.max / g.tick_step_s + 1e-9);
  const double y_first = std::ceil(g.yaw_deg.min / g.tick_step_deg - 1e-9);
  const double y_last = std::floor(g.yaw_deg.max / g.tick_step_deg + 1e-9);
  SetColour(cr, kGridColour);
  for (double k = t_first; k <= t_last; ++k) {
    const double x = std::round(g.XForTime(k * g.tick_step_s)) + 0.5;
    cairo_move_to(cr, x, top);
    cairo_line_to(cr, x, bottom);
  }
  for (double k = y_first; k <= y_last; ++k) {
    const double y = std::round(g.YForYaw(k * g.tick_step_deg)) + 0.5;
    cairo_move_to(cr, left, y);
    cairo_line_to(cr, right, y);
  }
  cairo_stroke(cr);

  SetColour(cr, kFrameColour);
  for (double k = t_first; k <= t_last; ++k) {
    const double t = k * g.tick_step_s;
    const double x = std::round(g.XForTime(t)) + 0.5;
    cairo_move_to(cr, x, bottom);
    cairo_line_to(cr, x, bottom + 5);
    DrawText(cr, TickLabel(t, g.tick_step_s), x, bottom + kTickLabelBaseline,
             12, 0.5);
  }
  for (double k = y_first; k <= y_last; ++k) {
    const double d = k * g.tick_step_deg;
    const double y = std::round(g.YForYaw(d)) + 0.5;
    cairo_move_to(cr, left - 5, y);
    cairo_line_to(cr, left, y);
    DrawText(cr, TickLabel(d, g.tick_step_deg), left - 8, y + 4, 12, 1.0);
  }
  cairo_stroke(cr);
  if (time_label) {
    DrawText(cr, "time (s)", (left + right) / 2, bottom + kTimeLabelBaseline,
             13, 0.5);
  }
  cairo_save(cr);
  cairo_translate(cr, left - 56, (top + bottom) / 2);
  cairo_rotate(cr, -kPi / 2);
  DrawText(cr, label, 0, 0, 13, 0.5);
  cairo_restore(cr);
}

void DrawFrame(cairo_t* cr, const PanelGeometry& g) {
  SetColour(cr, kFrameColour);
  cairo_set_line_width(cr, 1.0);
  cairo_set_dash(cr, nullptr, 0, 0);
  cairo_rectangle(cr, g.left_px + 0.5, g.top_px + 0.5, g.width_px - 1,
                  g.height_px - 1);
  cairo_stroke(cr);
}

void ClipTo(cairo_t* cr, const PanelGeometry& g) {
  cairo_save(cr);
  cairo_rectangle(cr, g.left_px, g.top_px, g.width_px, g.height_px);
  cairo_clip(cr);
}

// Target levels, dashed per segment (onset to the next onset), and where
// the description marks onsets the ticks, labelled in the yaw row.
void DrawTargets(cairo_t* cr, const PanelGeometry& g, const PlotClip& c,
                 bool pitch_row, bool with_pitch) {
  const std::vector<PlotTarget>& targets = c.description.targets;
  const bool marks = c.description.mark_onsets;
  const double right = g.left_px + g.width_px;
  const double dashes[] = {8.0, 5.0};
  for (size_t k = 0; k < targets.size(); ++k) {
    const double x0 = std::max(g.left_px, g.XForTime(targets[k].onset_s));
    const double x1 = k + 1 < targets.size()
                          ? std::min(right, g.XForTime(targets[k + 1].onset_s))
                          : right;
    const double level = pitch_row ? targets[k].pitch_deg : targets[k].yaw_deg;
    SetColour(cr, kTargetColour);
    if (!targets[k].in_space) {
      cairo_set_line_width(cr, 1.5);
      cairo_set_dash(cr, dashes, 2, 0);
      cairo_move_to(cr, marks ? x0 : g.left_px, g.YForYaw(level));
      cairo_line_to(cr, x1, g.YForYaw(level));
      cairo_stroke(cr);
      cairo_set_dash(cr, nullptr, 0, 0);
    }
    if (!marks) continue;
    const double x = std::round(g.XForTime(targets[k].onset_s)) + 0.5;
    cairo_set_line_width(cr, 1.5);
    cairo_move_to(cr, x, g.top_px);
    cairo_line_to(cr, x, g.top_px + kOnsetTickPx);
    cairo_stroke(cr);
    if (!pitch_row && targets[k].in_space) {
      DrawText(cr, absl::StrCat(k + 1, ": track"), x + 3,
               g.top_px + kOnsetTickPx + 2, 10);
    } else if (!pitch_row) {
      std::string text =
          absl::StrCat(k + 1, ": ", FormatShortest(targets[k].yaw_deg));
      if (with_pitch) {
        absl::StrAppend(&text, ", ", FormatShortest(targets[k].pitch_deg));
      }
      DrawText(cr, text, x + 3, g.top_px + kOnsetTickPx + 2, 10);
    }
  }
}

bool HasTrack(const PlotClip& c);

bool HasPitch(const PlotClip& c) {
  for (const Frame& f : c.frames) {
    if (f.head_pitch_deg != 0 || f.eye_pitch_deg != 0 ||
        f.gaze_pitch_deg != 0) {
      return true;
    }
  }
  for (const PlotTarget& t : c.description.targets) {
    if (t.pitch_deg != 0) return true;
  }
  for (const Frame& f : c.frames) {
    if (f.upper_lid_deg != 0) return true;
    if (f.left_eye_pitch_deg != f.right_eye_pitch_deg) return true;
  }
  if (HasTrack(c)) {
    for (const Frame& f : c.frames) {
      if (f.target_pitch_deg != 0) return true;
    }
  }
  return false;
}

// Whether the clip has a target in space, whose track is drawn.
bool HasTrack(const PlotClip& c) {
  for (const PlotTarget& t : c.description.targets) {
    if (t.in_space) return true;
  }
  return false;
}

// Whether the eyes' yaws (or pitches) differ in some frame.
bool EyesApart(const PlotClip& c, bool pitch) {
  for (const Frame& f : c.frames) {
    if (pitch ? f.left_eye_pitch_deg != f.right_eye_pitch_deg
              : f.left_eye_yaw_deg != f.right_eye_yaw_deg) {
      return true;
    }
  }
  return false;
}

bool HasUpperLid(const PlotClip& c) {
  for (const Frame& f : c.frames) {
    if (f.upper_lid_deg != 0) return true;
  }
  return false;
}

// The frames' target direction, drawn dotted from the first onset on (the
// direction is 0 before it).
void DrawTrack(cairo_t* cr, const PanelGeometry& g, const PlotClip& c,
               double Frame::*member) {
  std::vector<Frame> frames;
  std::vector<double> values;
  const double onset = c.description.targets.empty()
                           ? 0.0
                           : c.description.targets.front().onset_s;
  for (const Frame& f : c.frames) {
    if (f.time_s < onset) continue;
    frames.push_back(f);
    values.push_back(f.*member);
  }
  if (frames.empty()) return;
  SetColour(cr, kTrackColour);
  cairo_set_line_width(cr, 1.5);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  const double dots[] = {0.5, 4.0};
  cairo_set_dash(cr, dots, 2, 0);
  for (size_t i = 0; i < frames.size(); ++i) {
    const double x = g.XForTime(frames[i].time_s);
    const double y = g.YForYaw(values[i]);
    if (i == 0) {
      cairo_move_to(cr, x, y);
    } else {
      cairo_line_to(cr, x, y);
    }
  }
  cairo_stroke(cr);
  cairo_set_dash(cr, nullptr, 0, 0);
}

// One eye's curve, thinner than the mean eye's (drawn over it) so both
// stay visible.
constexpr double kEyeCurveWidthPx = 2.0;
void DrawEye(cairo_t* cr, const PanelGeometry& g, const PlotClip& c,
             double Frame::*member, Rgb colour) {
  SetColour(cr, colour);
  cairo_set_line_width(cr, kEyeCurveWidthPx);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  for (size_t i = 0; i < c.frames.size(); ++i) {
    const double x = g.XForTime(c.frames[i].time_s);
    const double y = g.YForYaw(c.frames[i].*member);
    if (i == 0) {
      cairo_move_to(cr, x, y);
    } else {
      cairo_line_to(cr, x, y);
    }
  }
  cairo_stroke(cr);
}

bool HasLids(const PlotClip& c) {
  for (const Frame& f : c.frames) {
    if (f.eyelid_closure > 0) return true;
  }
  return false;
}

void DrawPanel(cairo_t* cr, const PlotLayout& layout, size_t column,
               const PlotClip& curves, const std::string& subtitle) {
  const PanelGeometry& g = layout.panels[column];
  const bool pitch = !layout.pitch_panels.empty();
  const bool velocity = !layout.velocity_panels.empty();
  const double left = g.left_px;
  const double right = left + g.width_px;

  if (!subtitle.empty()) {
    SetColour(cr, kFrameColour);
    DrawText(cr, subtitle, (left + right) / 2, g.top_px - 10, 15, 0.5, true);
  }
  const double end_s = g.time_s.max;
  std::vector<Interval> eye_bands;
  for (const Interval& in : EyeIntervalsOf(curves, end_s)) {
    if (in.colour.r != kQuietBand.r) eye_bands.push_back(in);
  }

  struct Row {
    const PanelGeometry* g;
    const char* label;
    bool pitch_row;
  };
  std::vector<Row> rows = {{&g, "yaw (deg)", false}};
  if (pitch)
    rows.push_back({&layout.pitch_panels[column], "pitch (deg)", true});
  for (size_t r = 0; r < rows.size(); ++r) {
    const PanelGeometry& row = *rows[r].g;
    DrawAxes(cr, row, rows[r].label, !velocity && r + 1 == rows.size());
    ClipTo(cr, row);
    DrawIntervals(cr, row, eye_bands, row.top_px, row.height_px, false);
    internal::DrawBehaviourMarks(cr, row, curves.description, r == 0);
    DrawTargets(cr, row, curves, rows[r].pitch_row, pitch);
    if (rows[r].pitch_row) {
      if (HasUpperLid(curves)) {
        DrawPolyline(cr, row, curves.frames,
                     Values(curves.frames, &Frame::upper_lid_deg),
                     kUpperLidColour, true);
      }
      if (EyesApart(curves, true)) {
        DrawEye(cr, row, curves, &Frame::left_eye_pitch_deg, kLeftEyeColour);
        DrawEye(cr, row, curves, &Frame::right_eye_pitch_deg, kRightEyeColour);
      }
      DrawPolyline(cr, row, curves.frames,
                   Values(curves.frames, &Frame::head_pitch_deg), kHeadColour,
                   false);
      DrawPolyline(cr, row, curves.frames,
                   Values(curves.frames, &Frame::eye_pitch_deg), kEyeColour,
                   false);
      DrawPolyline(cr, row, curves.frames,
                   Values(curves.frames, &Frame::gaze_pitch_deg), kGazeColour,
                   false);
      if (HasTrack(curves)) {
        DrawTrack(cr, row, curves, &Frame::target_pitch_deg);
      }
    } else {
      if (EyesApart(curves, false)) {
        DrawEye(cr, row, curves, &Frame::left_eye_yaw_deg, kLeftEyeColour);
        DrawEye(cr, row, curves, &Frame::right_eye_yaw_deg, kRightEyeColour);
      }
      DrawPolyline(cr, row, curves.frames,
                   Values(curves.frames, &Frame::head_yaw_deg), kHeadColour,
                   false);
      DrawPolyline(cr, row, curves.frames,
                   Values(curves.frames, &Frame::eye_yaw_deg), kEyeColour,
                   false);
      DrawPolyline(cr, row, curves.frames,
                   Values(curves.frames, &Frame::gaze_yaw_deg), kGazeColour,
                   false);
      if (HasTrack(curves)) DrawTrack(cr, row, curves, &Frame::target_yaw_deg);
    }
    cairo_restore(cr);
    DrawFrame(cr, row);
  }

  if (velocity) {
    const PanelGeometry& v = layout.velocity_panels[column];
    DrawAxes(cr, v, "velocity (deg/s)", true);
    ClipTo(cr, v);
    DrawIntervals(cr, v, eye_bands, v.top_px, v.height_px, false);
    SetColour(cr, kTargetColour);
    cairo_set_line_width(cr, 1.0);
    cairo_move_to(cr, left, std::round(v.YForYaw(0)) + 0.5);
    cairo_line_to(cr, right, std::round(v.YForYaw(0)) + 0.5);
    cairo_stroke(cr);
    // Pitch first (dashed), so the yaw curves lie on top where they meet.
    if (pitch) {
      DrawPolyline(cr, v, curves.frames,
                   Velocity(curves.frames, &Frame::head_pitch_deg), kHeadColour,
                   true);
      DrawPolyline(cr, v, curves.frames,
                   Velocity(curves.frames, &Frame::eye_pitch_deg), kEyeColour,
                   true);
      DrawPolyline(cr, v, curves.frames,
                   Velocity(curves.frames, &Frame::gaze_pitch_deg), kGazeColour,
                   true);
    }
    DrawPolyline(cr, v, curves.frames,
                 Velocity(curves.frames, &Frame::head_yaw_deg), kHeadColour,
                 false);
    DrawPolyline(cr, v, curves.frames,
                 Velocity(curves.frames, &Frame::eye_yaw_deg), kEyeColour,
                 false);
    DrawPolyline(cr, v, curves.frames,
                 Velocity(curves.frames, &Frame::gaze_yaw_deg), kGazeColour,
                 false);
    cairo_restore(cr);
    DrawFrame(cr, v);
  }

  // Phase strips (and the lid strip) under the last row.
  DrawIntervals(cr, g, EyeIntervalsOf(curves, end_s), layout.eye_strip_top_px,
                kStripHeight, true);
  DrawIntervals(cr, g, HeadIntervalsOf(curves, end_s), layout.head_strip_top_px,
                kStripHeight, true);
  SetColour(cr, kFrameColour);
  DrawText(cr, "eye", left - 6, layout.eye_strip_top_px + kStripHeight - 4, 11,
           1.0);
  DrawText(cr, "head", left - 6, layout.head_strip_top_px + kStripHeight - 4,
           11, 1.0);
  if (layout.lid_strip_height_px > 0) {
    const double top = layout.lid_strip_top_px;
    const double h = layout.lid_strip_height_px;
    SetColour(cr, kQuietBand, kBandAlpha);
    cairo_rectangle(cr, left, top, g.width_px, h);
    cairo_fill(cr);
    cairo_save(cr);
    cairo_rectangle(cr, left, top, g.width_px, h);
    cairo_clip(cr);
    SetColour(cr, kLidColour);
    cairo_move_to(cr, g.XForTime(curves.frames.front().time_s), top + h);
    for (const Frame& f : curves.frames) {
      cairo_line_to(cr, g.XForTime(f.time_s), top + h * (1 - f.eyelid_closure));
    }
    cairo_line_to(cr, g.XForTime(curves.frames.back().time_s), top + h);
    cairo_close_path(cr);
    cairo_fill(cr);
    cairo_restore(cr);
    SetColour(cr, kFrameColour);
    DrawText(cr, "lids", left - 6, top + h - 4, 11, 1.0);
  }
}

// What the legend lists beyond the curves every plot has.
struct LegendExtras {
  bool levels = true;  // Some target is an angle, drawn as a dashed level.
  bool track = false;
  bool eyes = false;
  bool upper_lid = false;
};

void DrawLegend(cairo_t* cr, double x, double y, bool pitch_velocity, bool lids,
                const LegendExtras& extras = {}) {
  struct LineEntry {
    Rgb colour;
    bool dashed;
    const char* text;
  };
  const LineEntry lines[] = {
      {kHeadColour, false, "head yaw"},
      {kEyeColour, false, "eye yaw (in the head)"},
      {kGazeColour, false, "gaze yaw (head + eye)"},
      {kTargetColour, true, "target angle"},
  };
  // (The rows' own axis labels say which is yaw, pitch or velocity; in the
  // velocity row pitch is dashed.)
  const double row = 22;
  for (const LineEntry& e : lines) {
    if (e.dashed && !extras.levels) continue;
    SetColour(cr, e.colour);
    cairo_set_line_width(cr, e.dashed ? 1.5 : kCurveWidthPx);
    const double dashes[] = {8.0, 5.0};
    cairo_set_dash(cr, e.dashed ? dashes : nullptr, e.dashed ? 2 : 0, 0);
    cairo_move_to(cr, x, y - 4);
    cairo_line_to(cr, x + 28, y - 4);
    cairo_stroke(cr);
    SetColour(cr, kFrameColour);
    DrawText(cr, e.text, x + 36, y, 12);
    y += row;
  }
  cairo_set_dash(cr, nullptr, 0, 0);
  struct Extra {
    bool shown;
    Rgb colour;
    double width;
    std::vector<double> dashes;
    const char* text;
  };
  const Extra extra[] = {
      {extras.track, kTrackColour, 1.5, {0.5, 4.0}, "target's track"},
      {extras.eyes, kLeftEyeColour, kEyeCurveWidthPx, {}, "left eye"},
      {extras.eyes, kRightEyeColour, kEyeCurveWidthPx, {}, "right eye"},
      {extras.upper_lid,
       kUpperLidColour,
       kCurveWidthPx,
       {7.0, 4.0},
       "upper lid (pitch row)"},
  };
  for (const Extra& e : extra) {
    if (!e.shown) continue;
    SetColour(cr, e.colour);
    cairo_set_line_width(cr, e.width);
    cairo_set_line_cap(
        cr, e.dashes.empty() ? CAIRO_LINE_CAP_BUTT : CAIRO_LINE_CAP_ROUND);
    cairo_set_dash(cr, e.dashes.empty() ? nullptr : e.dashes.data(),
                   static_cast<int>(e.dashes.size()), 0);
    cairo_move_to(cr, x, y - 4);
    cairo_line_to(cr, x + 28, y - 4);
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0);
    SetColour(cr, kFrameColour);
    DrawText(cr, e.text, x + 36, y, 12);
    y += row;
  }
  y += 6;
  const std::pair<Rgb, const char*> bands[] = {
      {kSaccadeBand, "eye saccade"},
      {kVorBand, "eye VOR (eye turns back)"},
      {kHeadMovementBand, "head movement"},
      {kQuietBand, "latency / fixation / hold"},
  };
  for (const auto& [colour, text] : bands) {
    SetColour(cr, colour, kBandAlpha);
    cairo_rectangle(cr, x, y - 12, 28, 14);
    cairo_fill(cr);
    SetColour(cr, kFrameColour);
    DrawText(cr, text, x + 36, y, 12);
    y += row;
  }
  if (lids) {
    SetColour(cr, kLidColour);
    cairo_rectangle(cr, x, y - 12, 28, 14);
    cairo_fill(cr);
    SetColour(cr, kFrameColour);
    DrawText(cr, "eyelid closure (0 to 1)", x + 36, y, 12);
    y += row;
  }
  if (pitch_velocity) {
    y += 6;
    SetColour(cr, kFrameColour);
    DrawText(cr, "velocity row: yaw solid,", x, y, 12);
    DrawText(cr, "pitch dashed", x, y + 16, 12);
  }
}

cairo_status_t WriteToStream(void* closure, const unsigned char* data,
                             unsigned int length) {
  auto* out = static_cast<std::ostream*>(closure);
  out->write(reinterpret_cast<const char*>(data),
             static_cast<std::streamsize>(length));
  return *out ? CAIRO_STATUS_SUCCESS : CAIRO_STATUS_WRITE_ERROR;
}

struct SurfaceDeleter {
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};
struct ContextDeleter {
  void operator()(cairo_t* cr) const { cairo_destroy(cr); }
};

absl::Status CairoError(const char* what, cairo_status_t status) {
  return absl::InternalError(
      absl::StrCat("plot: ", what, ": ", cairo_status_to_string(status)));
}

std::string SubtitleFor(const PlotClip& clip) {
  if (!clip.description.label.empty()) return clip.description.label;
  return absl::StrCat(std::string(SynthesisModeName(clip.description.mode)),
                      " mode");
}

// A span of round ticks around [lo, hi] with a little room, and its step.
AxisRange RoundRange(double lo, double hi, double* step) {
  if (hi - lo < 1e-9) {  // No motion at all.
    lo -= 1.0;
    hi += 1.0;
  }
  const double pad = 0.04 * (hi - lo);
  *step = NiceStep(hi - lo + 2 * pad, 6);
  return {std::floor((lo - pad) / *step) * *step,
          std::ceil((hi + pad) / *step) * *step};
}

}  // namespace

double PanelGeometry::XForTime(double time_s_value) const {
  return left_px +
         (time_s_value - time_s.min) / (time_s.max - time_s.min) * width_px;
}

double PanelGeometry::YForYaw(double yaw_deg_value) const {
  return top_px + (yaw_deg.max - yaw_deg_value) / (yaw_deg.max - yaw_deg.min) *
                      height_px;
}

absl::StatusOr<PlotImageFormat> PlotFormatForPath(const std::string& path) {
  const std::string lower = absl::AsciiStrToLower(path);
  if (absl::EndsWith(lower, ".svg") && lower.size() > 4) {
    return PlotImageFormat::kSvg;
  }
  if (absl::EndsWith(lower, ".png") && lower.size() > 4) {
    return PlotImageFormat::kPng;
  }
  return absl::InvalidArgumentError(
      absl::StrCat("the plot file must end in .svg or .png; got '", path, "'"));
}

std::string PlotTitle(const GazeRequest& request, bool with_mode) {
  std::string title = absl::StrCat(
      "Gaze shift to ", FormatShortest(request.angle_deg),
      " deg, display time ", FormatShortest(request.display_time_s), " s, ",
      FormatShortest(request.fps), " fps");
  if (with_mode) {
    absl::StrAppend(&title, ", ", std::string(SynthesisModeName(request.mode)),
                    " mode");
  }
  return title;
}

std::vector<double> Velocity(const std::vector<Frame>& frames,
                             double Frame::*member) {
  const size_t n = frames.size();
  std::vector<double> out(n, 0.0);
  if (n < 2) return out;
  auto slope = [&](size_t a, size_t b) {
    const double dt = frames[b].time_s - frames[a].time_s;
    return dt > 0 ? (frames[b].*member - frames[a].*member) / dt : 0.0;
  };
  out[0] = slope(0, 1);
  out[n - 1] = slope(n - 2, n - 1);
  for (size_t i = 1; i + 1 < n; ++i) out[i] = slope(i - 1, i + 1);
  return out;
}

ClipDescription DescribeShift(const GazePlan& plan) {
  ClipDescription description;
  description.targets = {PlotTarget{0.0, plan.request.angle_deg, 0.0}};
  description.mode = plan.request.mode;
  description.end_time_s = plan.end_time_s;
  description.plan = plan;
  return description;
}

ClipDescription DescribeScript(const GazeScript& script) {
  ClipDescription description;
  for (const GazeTarget& t : script.targets) {
    description.targets.push_back({t.onset_s, t.yaw_deg, t.pitch_deg,
                                   t.position.has_value() || !t.path.empty()});
  }
  description.mark_onsets = true;
  description.mode = script.mode;
  description.end_time_s = script.end_time_s;
  description.label = absl::StrCat(std::string(SynthesisModeName(script.mode)),
                                   " mode", script.blinks ? ", blinks" : "");
  return description;
}

PlotClip ToPlotClip(const PlotCurves& curves) {
  PlotClip clip;
  clip.frames = curves.frames;
  if (curves.plan.has_value()) clip.description = DescribeShift(*curves.plan);
  if (!curves.targets.empty() || !curves.plan.has_value()) {
    clip.description.targets = curves.targets;
    clip.description.mark_onsets = true;
  }
  clip.description.label = curves.label;
  return clip;
}

absl::StatusOr<PlotLayout> LayoutPlot(const std::vector<PlotClip>& panels,
                                      const PlotOptions& options) {
  if (panels.empty()) return absl::InvalidArgumentError("plot: no panels");
  double end_s = 0.0;
  double lo = 0.0, hi = 0.0;              // Yaw.
  double pitch_lo = 0.0, pitch_hi = 0.0;  // Pitch.
  double v_lo = 0.0, v_hi = 0.0;          // Velocity.
  bool pitch = false;
  bool lids = false;
  for (const PlotClip& p : panels) {
    if (p.frames.empty()) {
      return absl::InvalidArgumentError("plot: a panel has no frames");
    }
    pitch = pitch || HasPitch(p);
    lids = lids || HasLids(p);
    end_s = std::max(end_s, p.frames.back().time_s);
    end_s = std::max(end_s, p.description.end_time_s);
    for (const PlotTarget& t : p.description.targets) {
      lo = std::min(lo, t.yaw_deg);
      hi = std::max(hi, t.yaw_deg);
      pitch_lo = std::min(pitch_lo, t.pitch_deg);
      pitch_hi = std::max(pitch_hi, t.pitch_deg);
    }
    const bool track = HasTrack(p);
    const bool eyes = EyesApart(p, false) || EyesApart(p, true);
    for (const Frame& f : p.frames) {
      if (track) {
        lo = std::min(lo, f.target_yaw_deg);
        hi = std::max(hi, f.target_yaw_deg);
        pitch_lo = std::min(pitch_lo, f.target_pitch_deg);
        pitch_hi = std::max(pitch_hi, f.target_pitch_deg);
      }
      if (eyes) {
        lo = std::min({lo, f.left_eye_yaw_deg, f.right_eye_yaw_deg});
        hi = std::max({hi, f.left_eye_yaw_deg, f.right_eye_yaw_deg});
        pitch_lo =
            std::min({pitch_lo, f.left_eye_pitch_deg, f.right_eye_pitch_deg});
        pitch_hi =
            std::max({pitch_hi, f.left_eye_pitch_deg, f.right_eye_pitch_deg});
      }
      pitch_lo = std::min(pitch_lo, f.upper_lid_deg);
      pitch_hi = std::max(pitch_hi, f.upper_lid_deg);
      lo = std::min({lo, f.head_yaw_deg, f.eye_yaw_deg, f.gaze_yaw_deg});
      hi = std::max({hi, f.head_yaw_deg, f.eye_yaw_deg, f.gaze_yaw_deg});
      pitch_lo = std::min(
          {pitch_lo, f.head_pitch_deg, f.eye_pitch_deg, f.gaze_pitch_deg});
      pitch_hi = std::max(
          {pitch_hi, f.head_pitch_deg, f.eye_pitch_deg, f.gaze_pitch_deg});
    }
    if (options.velocity) {
      for (double Frame::*m : {&Frame::head_yaw_deg, &Frame::eye_yaw_deg,
                               &Frame::gaze_yaw_deg, &Frame::head_pitch_deg,
                               &Frame::eye_pitch_deg, &Frame::gaze_pitch_deg}) {
        for (double v : Velocity(p.frames, m)) {
          v_lo = std::min(v_lo, v);
          v_hi = std::max(v_hi, v);
        }
      }
    }
  }
  if (!(end_s > 0)) end_s = 1.0;
  AxisRange time{0.0, end_s};
  if (options.time_range_s.has_value()) time = *options.time_range_s;
  AxisRange yaw;
  double yaw_step = 0.0;
  if (options.yaw_range_deg.has_value()) {
    yaw = *options.yaw_range_deg;
  } else {
    yaw = RoundRange(lo, hi, &yaw_step);
  }
  const bool finite = std::isfinite(time.min) && std::isfinite(time.max) &&
                      std::isfinite(yaw.min) && std::isfinite(yaw.max) &&
                      std::isfinite(v_lo) && std::isfinite(v_hi);
  if (!finite || !(time.max > time.min) || !(yaw.max > yaw.min)) {
    return absl::InvalidArgumentError(
        "plot: axis ranges must be finite with max > min");
  }
  if (yaw_step == 0.0) yaw_step = NiceStep(yaw.max - yaw.min, 6);
  double pitch_step = 0.0, v_step = 0.0;
  const AxisRange pitch_range = RoundRange(pitch_lo, pitch_hi, &pitch_step);
  const AxisRange v_range = RoundRange(v_lo, v_hi, &v_step);

  PlotLayout layout;
  const double count = static_cast<double>(panels.size());
  bool subtitles = panels.size() > 1;
  for (const PlotClip& p : panels) {
    subtitles = subtitles || !p.description.label.empty();
  }
  const double top = kTitleHeight + (subtitles ? kSubtitleHeight : 0);
  layout.width_px = static_cast<int>(kLeftMargin + count * kDataWidth +
                                     (count - 1) * kPanelGap + kLegendWidth);
  double bottom = top + kDataHeight;
  const double pitch_top = bottom + kRowGap;
  if (pitch) bottom = pitch_top + kPitchHeight;
  const double velocity_top = bottom + kRowGap;
  if (options.velocity) bottom = velocity_top + kVelocityHeight;
  layout.eye_strip_top_px = bottom + kStripTop;
  layout.head_strip_top_px = layout.eye_strip_top_px + kStripHeight + kStripGap;
  double strips_end = layout.head_strip_top_px + kStripHeight;
  if (lids) {
    layout.lid_strip_top_px = strips_end + kStripGap;
    layout.lid_strip_height_px = kLidStripHeight;
    strips_end = layout.lid_strip_top_px + kLidStripHeight;
  }
  layout.height_px = static_cast<int>(strips_end + kBottomMargin);
  for (size_t i = 0; i < panels.size(); ++i) {
    PanelGeometry g;
    g.left_px = kLeftMargin + static_cast<double>(i) * (kDataWidth + kPanelGap);
    g.top_px = top;
    g.width_px = kDataWidth;
    g.height_px = kDataHeight;
    g.time_s = time;
    g.yaw_deg = yaw;
    g.tick_step_s = NiceStep(time.max - time.min, 8);
    g.tick_step_deg = yaw_step;
    layout.panels.push_back(g);
    if (pitch) {
      PanelGeometry p = g;
      p.top_px = pitch_top;
      p.height_px = kPitchHeight;
      p.yaw_deg = pitch_range;
      p.tick_step_deg = pitch_step;
      layout.pitch_panels.push_back(p);
    }
    if (options.velocity) {
      PanelGeometry v = g;
      v.top_px = velocity_top;
      v.height_px = kVelocityHeight;
      v.yaw_deg = v_range;
      v.tick_step_deg = v_step;
      layout.velocity_panels.push_back(v);
    }
  }
  return layout;
}

absl::Status RenderPlot(const std::vector<PlotCurves>& panels,
                        const PlotOptions& options, PlotImageFormat format,
                        std::ostream* out) {
  std::vector<PlotClip> clips;
  for (const PlotCurves& curves : panels) clips.push_back(ToPlotClip(curves));
  return RenderPlot(clips, options, format, out);
}

absl::Status RenderPlot(const std::vector<PlotClip>& panels,
                        const PlotOptions& options, PlotImageFormat format,
                        std::ostream* out) {
  absl::StatusOr<PlotLayout> layout = LayoutPlot(panels, options);
  if (!layout.ok()) return layout.status();

  std::unique_ptr<cairo_surface_t, SurfaceDeleter> surface(
      format == PlotImageFormat::kPng
          ? cairo_image_surface_create(CAIRO_FORMAT_ARGB32, layout->width_px,
                                       layout->height_px)
          : cairo_svg_surface_create_for_stream(
                WriteToStream, out, layout->width_px, layout->height_px));
  if (cairo_status_t s = cairo_surface_status(surface.get());
      s != CAIRO_STATUS_SUCCESS) {
    return CairoError("creating the surface", s);
  }
  if (format == PlotImageFormat::kSvg) {
    // The same size as the PNG: one drawing unit is one CSS pixel (cairo's
    // default would be points, 4/3 larger in a browser).
    cairo_svg_surface_set_document_unit(surface.get(), CAIRO_SVG_UNIT_PX);
  }
  {
    std::unique_ptr<cairo_t, ContextDeleter> cr(cairo_create(surface.get()));
    cairo_set_source_rgb(cr.get(), 1, 1, 1);
    cairo_paint(cr.get());
    SetColour(cr.get(), kFrameColour);
    DrawText(cr.get(), options.title, layout->width_px / 2.0, 30, 17, 0.5,
             true);
    bool subtitles = panels.size() > 1;
    for (const PlotClip& p : panels) {
      subtitles = subtitles || !p.description.label.empty();
    }
    for (size_t i = 0; i < panels.size(); ++i) {
      DrawPanel(cr.get(), *layout, i, panels[i],
                subtitles ? SubtitleFor(panels[i]) : "");
    }
    const PanelGeometry& last = layout->panels.back();
    LegendExtras extras;
    bool any_target = false, any_level = false;
    for (const PlotClip& p : panels) {
      for (const PlotTarget& t : p.description.targets) {
        any_target = true;
        any_level = any_level || !t.in_space;
      }
      extras.track = extras.track || HasTrack(p);
      extras.eyes = extras.eyes || EyesApart(p, false) || EyesApart(p, true);
      extras.upper_lid = extras.upper_lid || HasUpperLid(p);
    }
    extras.levels = any_level || !any_target;
    DrawLegend(cr.get(), last.left_px + last.width_px + 20, last.top_px + 14,
               !layout->pitch_panels.empty() && options.velocity,
               layout->lid_strip_height_px > 0, extras);
    if (cairo_status_t s = cairo_status(cr.get()); s != CAIRO_STATUS_SUCCESS) {
      return CairoError("drawing", s);
    }
  }
  cairo_status_t written = CAIRO_STATUS_SUCCESS;
  if (format == PlotImageFormat::kPng) {
    written =
        cairo_surface_write_to_png_stream(surface.get(), WriteToStream, out);
  } else {
    cairo_surface_finish(surface.get());  // Flushes the SVG to the stream.
    written = cairo_surface_status(surface.get());
  }
  out->flush();
  if (written == CAIRO_STATUS_WRITE_ERROR || !*out) {
    return absl::DataLossError("writing the plot failed");
  }
  if (written != CAIRO_STATUS_SUCCESS) {
    return CairoError("writing the image", written);
  }
  return absl::OkStatus();
}

}  // namespace headeye::plot
