// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// The marks a behaviour adds to a panel (ClipDescription::shaded and
// ::marks), drawn by plot.cc into each value row. Private to the library.

#ifndef HEADEYE_PLOT_BEHAVIOUR_MARKS_H_
#define HEADEYE_PLOT_BEHAVIOUR_MARKS_H_

#include <cairo.h>

#include "headeye/plot/plot.h"

namespace headeye::plot::internal {

// Shades each of `description`'s spans over the row's full height and draws
// each mark as a vertical line, labelled at the row's top when `labels`.
// The caller has clipped to the row's data area.
void DrawBehaviourMarks(cairo_t* cr, const PanelGeometry& row,
                        const ClipDescription& description, bool labels);

}  // namespace headeye::plot::internal

#endif  // HEADEYE_PLOT_BEHAVIOUR_MARKS_H_
