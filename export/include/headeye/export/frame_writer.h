// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// Output formats for a clip. Text formats stream (one frame in, one line
// out, nothing held); container formats that need the whole clip (glTF,
// BVH) buffer it and write on Finish.

#ifndef HEADEYE_EXPORT_FRAME_WRITER_H_
#define HEADEYE_EXPORT_FRAME_WRITER_H_

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "headeye/export/named_rig.h"
#include "headeye/model/clip.h"
#include "headeye/model/frame.h"
#include "headeye/model/request.h"

namespace headeye::exporter {

// What a writer must know about a clip before its first frame. A clip is
// any run of consecutive frames at one frame rate: one gaze shift (a
// GazeRequest, ClipInfoFor) or a gaze script of many targets.
struct ClipInfo {
  // Frame rate, Hz, in (0, 1000]: frame i is keyed at i / fps seconds.
  double fps = 0.0;
  // Index of the first frame the writer will get (--start-frame); the
  // buffered writers (glTF, BVH) reject a clip that starts elsewhere.
  uint32_t first_frame = 0;
  // The Frame fields the file carries beyond the seven of a single shift:
  // the clip's Clip::channels(), decided up front because a text writer
  // streams and cannot look ahead. Every gaze script has all three, whether
  // or not its pitches and lids happen to be zero, so a script's files
  // always have the same columns; a single shift (horizontal, no blinks,
  // one target) has none and keeps the 7-column CSV and JSONL and the
  // three-node rig. pitch adds head_pitch_deg, eye_pitch_deg and
  // gaze_pitch_deg to CSV and JSONL (glTF and BVH rotate by the pitch in
  // any case: 0 for a single shift); eyelid adds eyelid_closure, and the
  // two lid joints to glTF and BVH; target adds target_index; eyes adds
  // the four per-eye angles and turns each eye joint by its own; aim adds
  // target_yaw_deg, target_pitch_deg, fixation_distance_m; upper_lid adds
  // upper_lid_deg and lifts the lid joints by it. docs/export.md.
  ChannelSet channels;
  // The synthesis mode, recorded in the glTF file's asset.extras.
  SynthesisMode mode = SynthesisMode::kGazeLocked;
  // For a single shift, the request, recorded in asset.extras
  // (headeye_request); unset for scripts (asset.extras.headeye_clip).
  std::optional<GazeRequest> request;
};

// The ClipInfo of a single gaze shift: request.fps, no channels beyond the
// seven (Clip::MakeShift's channel set).
ClipInfo ClipInfoFor(const GazeRequest& request, uint32_t first_frame = 0);

// INVALID_ARGUMENT unless info.fps is finite and in (0, 1000].
absl::Status ValidateClipInfo(const ClipInfo& info);

class FrameWriter {
 public:
  virtual ~FrameWriter() = default;

  // Called once before the first frame. INVALID_ARGUMENT for a bad
  // ClipInfo (ValidateClipInfo), FAILED_PRECONDITION when called twice.
  virtual absl::Status Begin(const ClipInfo& info) = 0;
  // Begin(ClipInfoFor(request, first_frame)), for one gaze shift.
  absl::Status Begin(const GazeRequest& request, uint32_t first_frame = 0) {
    return Begin(ClipInfoFor(request, first_frame));
  }
  // Called once per frame, in index order.
  virtual absl::Status Write(const Frame& frame) = 0;
  // Called once after the last frame; flushes everything to the stream.
  virtual absl::Status Finish() = 0;
};

// The ARKit blendshape export's ranges (arkit-csv): the eye angle, degrees,
// at which each look weight reaches 1. The defaults are near the human
// oculomotor range (docs/export.md gives the sources).
struct ArkitRanges {
  double out_deg = 45.0;   // --arkit-out-deg: abduction (away from the nose).
  double in_deg = 45.0;    // --arkit-in-deg: adduction (toward the nose).
  double up_deg = 30.0;    // --arkit-up-deg: elevation (and the lids' lift).
  double down_deg = 45.0;  // --arkit-down-deg: depression.
};
// The ranges' bounds, degrees: each in (0, kMaxArkitRangeDeg].
inline constexpr double kMaxArkitRangeDeg = 90.0;

// INVALID_ARGUMENT, naming the flag (--arkit-out-deg ...) and the range,
// unless every range is finite and in (0, 90].
absl::Status ValidateArkitRanges(const ArkitRanges& ranges);

// What the formats need beyond the clip.
struct WriterOptions {
  ArkitRanges arkit;
  // The rig of glTF, GLB, BVH and VRMA; unset = the format's own (headeye
  // for glTF, GLB and BVH, vrm for VRMA). Other formats ignore it.
  std::optional<NamedRig> rig;
};

// The formats MakeFrameWriter knows, in the order --help lists them.
const std::vector<std::string>& FrameFormats();

// True for formats whose output is binary (must go to a file, not a tty).
bool IsBinaryFormat(std::string_view format);

// A writer for `format` ("csv", "jsonl", ...) onto `out`, which must outlive
// it. INVALID_ARGUMENT naming the known formats for any other name.
absl::StatusOr<std::unique_ptr<FrameWriter>> MakeFrameWriter(
    std::string_view format, std::ostream* out,
    const WriterOptions& options = {});

// Whether `format` takes --rig (gltf, glb, bvh, vrma).
bool TakesRig(std::string_view format);

// One CSV line for `frame` (without the newline): index, time_s, the three
// yaws in shortest round-trip form, then the phase names; then, as
// `channels` has them, the three pitches, eyelid_closure (shortest form)
// and target_index. Exposed for tests.
void AppendCsvRow(const Frame& frame, std::string* out,
                  ChannelSet channels = {});
inline constexpr char kCsvHeader[] =
    "index,time_s,head_yaw_deg,eye_yaw_deg,gaze_yaw_deg,eye_phase,head_phase";
// The columns a script's channel set (all three) appends to kCsvHeader (and
// the JSONL keys it appends, in this order): the pitch channel's three, the
// eyelid's one and the target's one.
inline constexpr char kCsvScriptColumns[] =
    "head_pitch_deg,eye_pitch_deg,gaze_pitch_deg,eyelid_closure,target_index";
// The columns the eyes, aim and upper-lid channels append, in this order,
// after the script's (and the JSONL keys likewise).
inline constexpr char kCsvEyeColumns[] =
    "left_eye_yaw_deg,right_eye_yaw_deg,left_eye_pitch_deg,right_eye_pitch_deg";
inline constexpr char kCsvAimColumns[] =
    "target_yaw_deg,target_pitch_deg,fixation_distance_m";
inline constexpr char kCsvUpperLidColumn[] = "upper_lid_deg";
// The CSV header for `channels`: kCsvHeader, then each channel's columns.
std::string CsvHeader(ChannelSet channels);

// arkit-csv (docs/export.md): the header, and one row for `frame` (without
// the newline): time_s, the 14 eye weights, headYaw, headPitch, headRoll.
std::string ArkitCsvHeader();
void AppendArkitRow(const Frame& frame, const ArkitRanges& ranges,
                    std::string* out);
// The 14 eye weights of `frame` in the header's order, each in [0, 1].
std::array<double, 14> ArkitEyeWeights(const Frame& frame,
                                       const ArkitRanges& ranges);

}  // namespace headeye::exporter

#endif  // HEADEYE_EXPORT_FRAME_WRITER_H_
