// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// headeye::plot: head, eye and gaze yaw against time, drawn with cairo
// (SVG or PNG), in the manner of the paper's figures 4 and 5: the target
// angle as a dashed line, the eye's saccade and VOR as shaded bands, and a
// strip per curve (eye, head) naming each phase under the time axis.
// Several panels (one per mode for --compare-modes) share the yaw axis so
// they compare at a glance. Each panel is a column of rows on one time
// axis: yaw; pitch (when any frame or target has a nonzero pitch);
// velocity (PlotOptions::velocity); then the phase strips and, when any
// frame blinks, a strip of the eyelid closure. A clip of many targets (a
// gaze script) marks each target's onset and level; a target in space (a
// point or a path) is drawn as its track, the frames' target direction,
// against the gaze. Where the two eyes' angles differ each is drawn too,
// and where the lids follow the eyes upper_lid_deg is in the pitch row.
//
// The layout is a pure function (LayoutPlot) so tests can find where a data
// point lands in the image and check the pixel there.

#ifndef HEADEYE_PLOT_PLOT_H_
#define HEADEYE_PLOT_PLOT_H_

#include <cstdint>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "headeye/model/frame.h"
#include "headeye/model/plan.h"
#include "headeye/model/request.h"
#include "headeye/model/script.h"

namespace headeye::plot {

enum class PlotImageFormat { kSvg, kPng };

// The image format named by the extension of `path` (".svg" or ".png", any
// case). INVALID_ARGUMENT for anything else.
absl::StatusOr<PlotImageFormat> PlotFormatForPath(const std::string& path);

// One target of a clip: when it appears and where it is.
struct PlotTarget {
  double onset_s = 0.0;    // Clip time, seconds.
  double yaw_deg = 0.0;    // Body frame, + left.
  double pitch_deg = 0.0;  // Body frame, + up.
  // A point or a path: its direction is the frames' target_yaw_deg and
  // target_pitch_deg (drawn as the target's track), not a level.
  bool in_space = false;
};

// A stretch of clip time, seconds, start_s < end_s.
struct PlotSpan {
  double start_s = 0.0;
  double end_s = 0.0;
};
// A labelled instant of clip time ("speaking" at a turn's start).
struct PlotMark {
  double time_s = 0.0;
  std::string label;
};

// What a clip is, for drawing it beside its frames: one description for a
// single shift and a gaze script alike (DescribeShift, DescribeScript).
struct ClipDescription {
  // The targets in onset order; each one's level is drawn dashed from its
  // onset to the next one's (yaw in the yaw row, pitch in the pitch row).
  std::vector<PlotTarget> targets;
  // Whether each onset gets a tick labelled "k: yaw[, pitch]" (k from 1),
  // as a script's targets do; false draws the one target of a single
  // shift as a level from the panel's left edge, without a tick.
  bool mark_onsets = false;
  SynthesisMode mode = SynthesisMode::kGazeLocked;
  // The clip's end, seconds; the time axis reaches at least this and the
  // last frame. 0: the last frame's time.
  double end_time_s = 0.0;
  // The panel's subtitle: drawn when there are several panels or any
  // panel has one; empty: "<MODE> mode".
  std::string label;
  // A single shift's plan, whose exact times place the phase bands; unset,
  // the bands follow the frames' eye_phase and head_phase (each run of one
  // phase from its first frame to the next run's first).
  std::optional<GazePlan> plan;
  // A behaviour's marks (plot/behaviour_marks.cc): stretches of time shaded
  // behind the curves (the gaze on a partner's face) and labelled vertical
  // lines (turns); empty for plain clips.
  std::vector<PlotSpan> shaded = {};
  std::vector<PlotMark> marks = {};
};

// The description of the single shift `plan` describes: its one target
// at onset 0, its mode and end, its plan.
ClipDescription DescribeShift(const GazePlan& plan);

// The description of `script`: its targets with marked onsets, its mode
// and end, the subtitle "<MODE> mode[, blinks]".
ClipDescription DescribeScript(const GazeScript& script);

// One panel (a column): a clip's frames and its description.
struct PlotClip {
  std::vector<Frame> frames;  // Increasing time, at least one.
  ClipDescription description;
};

// Deprecated: the earlier panel type, kept for code written against it;
// RenderPlot converts it with ToPlotClip. New code uses PlotClip.
struct PlotCurves {
  std::optional<GazePlan> plan;  // Set: DescribeShift(plan).
  std::vector<Frame> frames;
  // Given (with no plan): the targets with marked onsets.
  std::vector<PlotTarget> targets = {};
  std::string label = {};
};

// `curves` as a PlotClip: DescribeShift of its plan when it has one; its
// targets, when given, with marked onsets; its label.
PlotClip ToPlotClip(const PlotCurves& curves);

// Angular velocity of `member` (a yaw or pitch field), deg/s, one value per
// frame: central differences (x[i+1] - x[i-1]) / (t[i+1] - t[i-1]) inside,
// one-sided differences at the ends, 0 for a single frame.
std::vector<double> Velocity(const std::vector<Frame>& frames,
                             double Frame::*member);

// "Gaze shift to 55 deg, display time 2 s, 30 fps, PAPER mode"; without
// the mode (for side-by-side modes) when `with_mode` is false.
std::string PlotTitle(const GazeRequest& request, bool with_mode);

struct AxisRange {
  double min = 0.0;
  double max = 1.0;  // > min.
};

struct PlotOptions {
  std::string title;  // Top line of the image.
  // Axis ranges; unset, they are chosen to hold every panel's data: time
  // [0, the longest clip's end], yaw a span of round ticks around every
  // curve, the target and 0. Both must have max > min when set.
  std::optional<AxisRange> time_range_s;
  std::optional<AxisRange> yaw_range_deg;
  // --velocity: a row under each panel's position rows with the velocity
  // (Velocity) of head, eye and gaze in deg/s, yaw solid and pitch dashed;
  // its range is shared by the panels and holds 0.
  bool velocity = false;
};

// Where one row's data area lies in the image (pixels from the top-left
// corner, y down) and the data ranges it shows. `yaw_deg` is the value
// axis: yaw in the yaw row, pitch (deg) in the pitch row, deg/s in the
// velocity row.
struct PanelGeometry {
  double left_px = 0.0;
  double top_px = 0.0;
  double width_px = 0.0;
  double height_px = 0.0;
  AxisRange time_s;
  AxisRange yaw_deg;
  double tick_step_s = 0.0;    // Distance between labelled time ticks.
  double tick_step_deg = 0.0;  // Distance between labelled yaw ticks.

  // Pixel coordinates of a data point (may fall outside the data area).
  double XForTime(double time_s) const;
  double YForYaw(double yaw_deg) const;
};

struct PlotLayout {
  int width_px = 0;
  int height_px = 0;
  std::vector<PanelGeometry> panels;  // Yaw rows, left to right, one per
                                      // PlotClip.
  // Pitch rows (same x as panels), or empty when every pitch is 0.
  std::vector<PanelGeometry> pitch_panels;
  // Velocity rows, or empty without PlotOptions::velocity.
  std::vector<PanelGeometry> velocity_panels;
  // The strips under the last row, pixels from the top: the eye's and
  // head's phases, and the eyelid closure (0 at its bottom, 1 at its top;
  // lid_strip_height_px 0 when no frame has a closure above 0).
  double eye_strip_top_px = 0.0;
  double head_strip_top_px = 0.0;
  double lid_strip_top_px = 0.0;
  double lid_strip_height_px = 0.0;
};

// The layout RenderPlot uses for these panels and options.
// INVALID_ARGUMENT for no panels, a panel without frames or an empty range.
absl::StatusOr<PlotLayout> LayoutPlot(const std::vector<PlotClip>& panels,
                                      const PlotOptions& options);

// Colours of the drawing, 0-255 per channel; curves are drawn opaque, so a
// pixel on a curve's centre line has exactly its colour.
struct Rgb {
  uint8_t r = 0;
  uint8_t g = 0;
  uint8_t b = 0;
};
inline constexpr Rgb kHeadColour = {31, 119, 180};  // Blue.
inline constexpr Rgb kEyeColour = {255, 127, 14};   // Orange.
inline constexpr Rgb kGazeColour = {44, 160, 44};   // Green.
inline constexpr Rgb kTargetColour = {90, 90, 90};  // Dark grey, dashed.
inline constexpr Rgb kLidColour = {140, 86, 75};    // Brown, the closure.
// The target's track (clips with points or paths), dotted, and each eye's
// angle where the two differ (vergence), thin.
inline constexpr Rgb kTrackColour = {0, 0, 0};
inline constexpr Rgb kLeftEyeColour = {214, 39, 40};     // Red.
inline constexpr Rgb kRightEyeColour = {148, 103, 189};  // Purple.
// upper_lid_deg in the pitch row, dashed, where a frame has it.
inline constexpr Rgb kUpperLidColour = kLidColour;
inline constexpr double kCurveWidthPx = 2.5;
// ClipDescription's shaded spans (translucent) and marks.
inline constexpr Rgb kShadedColour = {44, 160, 44};  // Green.
inline constexpr Rgb kMarkColour = {30, 30, 30};     // Near black.

// Draws the panels and writes the image to `out` (binary for PNG). Errors:
// those of LayoutPlot; INTERNAL if cairo fails; DATA_LOSS if the stream does.
absl::Status RenderPlot(const std::vector<PlotClip>& panels,
                        const PlotOptions& options, PlotImageFormat format,
                        std::ostream* out);
// Deprecated: RenderPlot of each panel's ToPlotClip.
absl::Status RenderPlot(const std::vector<PlotCurves>& panels,
                        const PlotOptions& options, PlotImageFormat format,
                        std::ostream* out);

}  // namespace headeye::plot

#endif  // HEADEYE_PLOT_PLOT_H_
