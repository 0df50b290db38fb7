// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// BVH (Biovision hierarchy) export of a clip: the rig of export_rig.h as a
// `head` root with position and rotation channels and `leftEye`, `rightEye`
// joints with end sites; rotation channels "Zrotation Xrotation Yrotation"
// carrying the yaw in Y; offsets in centimetres; Frame Time 1 / fps; one
// motion line per frame. docs/export.md describes the file.

#ifndef HEADEYE_EXPORT_BVH_WRITER_H_
#define HEADEYE_EXPORT_BVH_WRITER_H_

#include <memory>
#include <ostream>

#include "headeye/export/frame_writer.h"
#include "headeye/export/named_rig.h"

namespace headeye::exporter {

// Digits after the decimal point of every BVH number: angles are written to
// 1e-6 degrees (error <= 5e-7), far inside the 1e-3 the export promises,
// in plain fixed notation that every BVH reader parses.
inline constexpr int kBvhDecimals = 6;

// A writer that buffers every frame and writes the file to `out` (which
// must outlive it) on Finish. Frames must arrive with consecutive indices;
// the first may be any (--start-frame) and becomes the first motion line.
// Finish fails with FAILED_PRECONDITION for an empty clip and DATA_LOSS
// when the stream fails.
std::unique_ptr<FrameWriter> MakeBvhWriter(std::ostream* out);
// The same for `rig`: its bone names and offsets; the root is its neck when
// it takes a share of the head's rotation, else its head. Each joint's
// channels are the Y X Z Euler angles of rest * delta (the delta's own
// yaw, -pitch, 0 for an identity rest).
std::unique_ptr<FrameWriter> MakeBvhWriter(std::ostream* out,
                                           const NamedRig& rig);

}  // namespace headeye::exporter

#endif  // HEADEYE_EXPORT_BVH_WRITER_H_
