// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0

#include "plot/behaviour_marks.h"

#include <algorithm>

namespace headeye::plot::internal {
namespace {

constexpr double kShadeAlpha = 0.28;
constexpr double kMarkWidthPx = 1.5;
constexpr double kLabelSizePx = 11.0;

void SetColour(cairo_t* cr, Rgb c, double alpha) {
  cairo_set_source_rgba(cr, c.r / 255.0, c.g / 255.0, c.b / 255.0, alpha);
}

}  // namespace

void DrawBehaviourMarks(cairo_t* cr, const PanelGeometry& row,
                        const ClipDescription& description, bool labels) {
  const double left = row.left_px;
  const double right = row.left_px + row.width_px;
  SetColour(cr, kShadedColour, kShadeAlpha);
  for (const PlotSpan& span : description.shaded) {
    const double x0 = std::clamp(row.XForTime(span.start_s), left, right);
    const double x1 = std::clamp(row.XForTime(span.end_s), left, right);
    if (x1 <= x0) continue;
    cairo_rectangle(cr, x0, row.top_px, x1 - x0, row.height_px);
  }
  cairo_fill(cr);
  SetColour(cr, kMarkColour, 1.0);
  cairo_set_line_width(cr, kMarkWidthPx);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL,
                         CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, kLabelSizePx);
  for (const PlotMark& mark : description.marks) {
    const double x = row.XForTime(mark.time_s);
    if (x < left || x > right) continue;
    cairo_move_to(cr, x, row.top_px);
    cairo_line_to(cr, x, row.top_px + row.height_px);
    cairo_stroke(cr);
    if (labels && !mark.label.empty()) {
      cairo_move_to(cr, x + 2, row.top_px + row.height_px - 4);
      cairo_show_text(cr, mark.label.c_str());
    }
  }
}

}  // namespace headeye::plot::internal
