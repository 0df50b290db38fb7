// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// What headeye-server does with the bytes of a SynthesizeScript request,
// without the network: parse as headeye.v1.GazeScript, validate
// (wire::ScriptFromProto), plan (MakeScriptPlan), check start_frame
// (CheckScriptStartFrame), then evaluate a bounded sample of the frames and
// send a few chunks through the wire. Besides the sanitizers' checks, it
// traps when:
//  - validation disagrees with the contract's ranges, checked here on their
//    own (docs/scripts.md, "Validation"): a script it accepts has a field out
//    of range, or a refusal is not INVALID_ARGUMENT, or names a path (in its
//    payload and its message) other than the first offence in the
//    contract's order (the frame cap N <= 3,600,001 and frames_per_chunk
//    included);
//  - a valid script does not plan, or CheckScriptStartFrame disagrees with
//    start_frame < N (OUT_OF_RANGE otherwise);
//  - a frame breaks what script.h, frame.h, pitch.h and behaviour-spec
//    section 2 promise: its index and time i / fps (to the bit), every value
//    finite, gaze = head + eye per axis, eyelid_closure in [0, 1] (0 without
//    blinks), the eye inside the oculomotor ellipse in GAZE_LOCKED and
//    NATURAL, target_index the last onset at or before t (2.7), the start
//    pose held before the first onset (2.1), every pitch channel exactly +0
//    for a yaw-only script (2.5);
//  - EvaluateScriptFrame, EvaluateScriptAt and EvaluateScriptFrames
//    (chunked, from start_frame and around every onset) disagree in any bit,
//    or a chunk's bytes (wire::EncodeFrameChunk) differ from protobuf's
//    serialization of wire::FramesToChunk or do not read back to the frames.
// Each input costs at most kMaxTargets targets to plan and about 200 frames
// to evaluate, whatever N, so the fuzzer explores scripts, not long clips.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "fuzz/model_checks.h"
#include "google/protobuf/stubs/logging.h"
#include "headeye/model/clip.h"
#include "headeye/model/frame.h"
#include "headeye/model/request.h"
#include "headeye/model/script.h"
#include "headeye/model/tables.h"
#include "headeye/v1/headeye.pb.h"
#include "model/internal/pitch.h"
#include "proto/wire.h"

namespace {

using headeye::Clip;
using headeye::Frame;
using headeye::fuzz::Check;
using headeye::fuzz::kEllipseSlack;
using headeye::fuzz::SameBits;
using headeye::fuzz::SameFrame;

// Scripts with more targets than this (and at most the contract's 10,000)
// are skipped: planning is O(K) and a NATURAL shift costs a bisection, so a
// few hundred targets would make the fuzzer a benchmark. Larger counts are
// still read for the `targets` bound.
constexpr int kMaxTargets = 48;
// Targets whose onsets get a window of frames checked.
constexpr size_t kOnsetWindows = 12;
// Frames in the chunked run from start_frame, and spread evenly over N.
constexpr uint32_t kRunFrames = 96;
constexpr uint32_t kStrideSamples = 8;
// The server's chunk size for frames_per_chunk = 0 (server/service.h).
constexpr uint32_t kServerDefaultChunk = 256;
bool InClosed(double v, double lo, double hi) {
  return std::isfinite(v) && v >= lo && v <= hi;
}

std::string TargetPath(int k, const char* field) {
  return "targets[" + std::to_string(k) + "]." + field;
}

// The first offence of `proto` in the contract's order, from the ranges
// alone: "" when every field is in range. The frame cap is checked here only
// where end_time_s sets the length (the targets' implied length needs the
// plan); ScriptFromProto may then still refuse with "fps".
std::string FirstOffence(const headeye::v1::GazeScript& proto,
                         const headeye::ModelTables& tables) {
  const int n = proto.targets_size();
  if (n < 1 || n > static_cast<int>(headeye::kMaxScriptTargets)) {
    return "targets";
  }
  for (int k = 0; k < n; ++k) {
    const headeye::v1::GazeTarget& t = proto.targets(k);
    if (!(std::isfinite(t.onset_s()) && t.onset_s() >= 0) ||
        (k > 0 && !(t.onset_s() > proto.targets(k - 1).onset_s()))) {
      return TargetPath(k, "onset_s");
    }
    if (!InClosed(t.yaw_deg(), -90, 90)) return TargetPath(k, "yaw_deg");
    if (!InClosed(t.pitch_deg(), -60, 60)) return TargetPath(k, "pitch_deg");
    if (!InClosed(t.display_time_s(), 0, 60)) {
      return TargetPath(k, "display_time_s");
    }
  }
  const headeye::v1::GazePose& p = proto.start();
  if (!InClosed(p.head_yaw_deg(), -90, 90)) return "start.head_yaw_deg";
  if (!InClosed(p.head_pitch_deg(), -60, 60)) return "start.head_pitch_deg";
  const headeye::OculomotorRange range = headeye::OculomotorRangeOf(tables);
  if (!InClosed(p.eye_yaw_deg(), -range.yaw_deg, range.yaw_deg)) {
    return "start.eye_yaw_deg";
  }
  if (!InClosed(p.eye_pitch_deg(), -range.pitch_deg, range.pitch_deg)) {
    return "start.eye_pitch_deg";
  }
  if (headeye::OculomotorRadius(range, p.eye_yaw_deg(), p.eye_pitch_deg()) >
      1.0) {
    return "start.eye_yaw_deg";
  }
  if (!(std::isfinite(proto.fps()) && proto.fps() > 0 && proto.fps() <= 1000)) {
    return "fps";
  }
  if (proto.mode() < 0 || proto.mode() > 3) return "mode";
  const double end = proto.end_time_s();
  if (!InClosed(end, 0, 3600)) return "end_time_s";
  if (end > 0 &&
      !(std::ceil(end * proto.fps() - 1e-9) + 1 <= headeye::kMaxScriptFrames)) {
    return "end_time_s";
  }
  return "";
}

bool ThirdRoundFieldSet(const headeye::v1::GazeScript& proto,
                        const std::string& field) {
  if (field.rfind("rig.", 0) == 0) return proto.has_rig();
  if (field == "life") return proto.has_life();
  if (field == "blink_rate_per_min") return proto.blink_rate_per_min() != 0;
  if (field.rfind("targets[", 0) != 0) return false;
  const size_t close = field.find(']');
  if (close == std::string::npos) return false;
  const std::string rest = field.substr(close + 1);
  if (rest.rfind(".position", 0) != 0 && rest.rfind(".path", 0) != 0) {
    return false;
  }
  const int k = std::atoi(field.c_str() + 8);
  if (k < 0 || k >= proto.targets_size()) return false;
  const headeye::v1::GazeTarget& t = proto.targets(k);
  return t.has_position() || t.path_size() > 0;
}

void CheckRefusal(const headeye::v1::GazeScript& proto,
                  const absl::Status& status, const std::string& expected) {
  Check(status.code() == absl::StatusCode::kInvalidArgument);
  const std::string field = headeye::InvalidField(status);
  Check(!field.empty());
  Check(std::string(status.message()).find(field) != std::string::npos);
  if (field == expected) return;
  // The third round's fields (points, paths, the rig, life, the blink rate)
  // have their own oracle in the model's tests; here a refusal naming one
  // must name a field the input sets.
  if (ThirdRoundFieldSet(proto, field)) return;
  // Not an offence of the ranges: the frame cap on the targets' implied
  // length (fps), then the transport's frames_per_chunk.
  Check(expected.empty());
  Check((field == "fps" && proto.end_time_s() == 0) ||
        (field == "frames_per_chunk" &&
         proto.frames_per_chunk() > headeye::wire::kMaxFramesPerChunk));
}

// The last target whose onset is at or before t, 0 before the first.
uint32_t TargetAt(const headeye::GazeScript& script, double t) {
  const auto after =
      std::upper_bound(script.targets.begin(), script.targets.end(), t,
                       [](double time, const headeye::GazeTarget& target) {
                         return time < target.onset_s;
                       });
  const auto k = after - script.targets.begin();
  return k == 0 ? 0 : static_cast<uint32_t>(k - 1);
}

struct Expect {
  const Clip* clip;
  const headeye::GazeScript* script;
  headeye::OculomotorRange range;
  bool yaw_only;     // Every target and start pitch is 0.
  bool eye_bounded;  // GAZE_LOCKED or NATURAL: the eye inside the ellipse.
};

// One frame against everything the model promises about it.
void CheckFrame(const Expect& e, const Frame& f, uint32_t index) {
  const headeye::GazeScript& script = *e.script;
  Check(f.index == index);
  Check(SameBits(f.time_s, static_cast<double>(index) / script.fps));
  for (double v : {f.head_yaw_deg, f.eye_yaw_deg, f.gaze_yaw_deg,
                   f.head_pitch_deg, f.eye_pitch_deg, f.gaze_pitch_deg}) {
    Check(std::isfinite(v));
  }
  Check(f.gaze_yaw_deg == f.head_yaw_deg + f.eye_yaw_deg);
  Check(f.gaze_pitch_deg == f.head_pitch_deg + f.eye_pitch_deg);
  Check(f.eyelid_closure >= 0.0 && f.eyelid_closure <= 1.0);
  if (!script.blinks) Check(SameBits(f.eyelid_closure, 0.0));
  Check(f.eye_phase >= headeye::EyePhase::kLatency &&
        f.eye_phase <= headeye::EyePhase::kFixation);
  Check(f.head_phase >= headeye::HeadPhase::kLatency &&
        f.head_phase <= headeye::HeadPhase::kHold);
  if (e.eye_bounded) {
    const headeye::OculomotorRange& range = e.range;
    if (f.eye_pitch_deg == 0) {
      Check(std::fabs(f.eye_yaw_deg) <= range.yaw_deg);
    } else {
      Check(headeye::OculomotorRadius(range, f.eye_yaw_deg, f.eye_pitch_deg) <=
            1.0 + kEllipseSlack);
    }
  }
  if (e.yaw_only) {
    Check(SameBits(f.head_pitch_deg, 0.0) && SameBits(f.eye_pitch_deg, 0.0) &&
          SameBits(f.gaze_pitch_deg, 0.0));
  }
  Check(f.target_index == TargetAt(script, f.time_s));
  if (f.time_s < script.targets.front().onset_s) {
    const headeye::GazePose& p = script.start;
    Check(f.head_yaw_deg == p.head_yaw_deg &&
          f.head_pitch_deg == p.head_pitch_deg &&
          f.eye_yaw_deg == p.eye_yaw_deg && f.eye_pitch_deg == p.eye_pitch_deg);
    Check(f.eye_phase == headeye::EyePhase::kFixation &&
          f.head_phase == headeye::HeadPhase::kHold);
  }
}

// Frame `index` on its own, checked, and the same by EvaluateScriptAt.
Frame Single(const Expect& e, uint32_t index) {
  const Frame f = e.clip->EvaluateFrame(index);
  CheckFrame(e, f, index);
  Frame at = e.clip->EvaluateAt(f.time_s);
  Check(at.index == 0);
  at.index = index;
  Check(SameFrame(at, f));
  return f;
}

// Frames [first, first + count) as one EvaluateScriptFrames run, each the
// same bits as on its own.
void Run(const Expect& e, uint32_t first, uint32_t count,
         std::vector<Frame>* frames) {
  frames->assign(count, Frame());
  e.clip->Evaluate(first, absl::MakeSpan(*frames));
  for (uint32_t i = 0; i < count; ++i) {
    Check(SameFrame((*frames)[i], Single(e, first + i)));
  }
}

// A chunk through the wire as the server sends it and a client reads it.
void CheckWire(absl::Span<const Frame> frames) {
  std::string bytes;
  headeye::wire::AppendFrameChunkBytes(frames, &bytes);
  std::string encoded(headeye::wire::MaxFrameChunkBytes(frames.size()), '\0');
  encoded.resize(headeye::wire::EncodeFrameChunk(frames, encoded.data()));
  Check(encoded == bytes);
  headeye::v1::FrameChunk chunk;
  headeye::wire::FramesToChunk(frames, &chunk);
  Check(chunk.SerializeAsString() == bytes);
  headeye::v1::FrameChunk read;
  Check(read.ParseFromString(bytes) &&
        read.frames_size() == static_cast<int>(frames.size()));
  for (int i = 0; i < read.frames_size(); ++i) {
    const absl::StatusOr<Frame> back =
        headeye::wire::FrameFromProto(read.frames(i));
    Check(back.ok() && SameFrame(*back, frames[i]));
  }
}

}  // namespace

// Protobuf logs every string field with invalid UTF-8 it parses; the
// fuzzer makes millions of them.
extern "C" int LLVMFuzzerInitialize(int*, char***) {
  google::protobuf::SetLogHandler(nullptr);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  headeye::v1::GazeScript proto;
  if (!proto.ParseFromArray(data, static_cast<int>(size))) return 0;
  const int n = proto.targets_size();
  if (n > kMaxTargets && n <= static_cast<int>(headeye::kMaxScriptTargets)) {
    return 0;
  }
  const headeye::ModelTables& tables = headeye::DefaultModelTables();
  const std::string expected = FirstOffence(proto, tables);
  const absl::StatusOr<headeye::GazeScript> script =
      headeye::wire::ScriptFromProto(proto, tables);
  if (!script.ok()) {
    CheckRefusal(proto, script.status(), expected);
    return 0;
  }
  Check(expected.empty() &&
        proto.frames_per_chunk() <= headeye::wire::kMaxFramesPerChunk);

  const absl::StatusOr<Clip> plan = Clip::Make(*script, tables);
  Check(plan.ok());
  const uint32_t count = plan->frame_count();
  Check(count >= 1 && count <= headeye::kMaxScriptFrames);
  Check(plan->mode() == script->mode && plan->fps() == script->fps);
  if (script->end_time_s > 0) Check(plan->end_time_s() == script->end_time_s);
  Check(static_cast<double>(count) ==
        std::ceil(plan->end_time_s() * script->fps - 1e-9) + 1);

  const uint32_t start = proto.start_frame();
  const absl::Status start_ok = plan->CheckStartFrame(start);
  Check(start_ok.ok() == (start < count));
  if (!start_ok.ok()) {
    Check(start_ok.code() == absl::StatusCode::kOutOfRange &&
          headeye::InvalidField(start_ok) == "start_frame");
    return 0;
  }

  Expect e;
  e.clip = &*plan;
  e.script = &*script;
  e.range = headeye::OculomotorRangeOf(tables);
  e.yaw_only =
      script->start.head_pitch_deg == 0 && script->start.eye_pitch_deg == 0 &&
      std::all_of(
          script->targets.begin(), script->targets.end(),
          [](const headeye::GazeTarget& t) { return t.pitch_deg == 0; });
  e.eye_bounded = script->mode != headeye::SynthesisMode::kPaper;

  // The stream from start_frame: chunks of frames_per_chunk (the server's
  // default for 0), the first kRunFrames frames of it, each chunk also
  // through the wire.
  std::vector<Frame> frames;
  const uint32_t chunk = proto.frames_per_chunk() == 0
                             ? kServerDefaultChunk
                             : proto.frames_per_chunk();
  const uint32_t run_end =
      count - start > kRunFrames ? start + kRunFrames : count;
  for (uint32_t first = start; first < run_end;) {
    const uint32_t length = std::min(chunk, run_end - first);
    Run(e, first, length, &frames);
    CheckWire(frames);
    first += length;
  }

  // The clip's ends, an even spread, and a few frames around onsets.
  Run(e, 0, std::min<uint32_t>(count, 2), &frames);
  Run(e, count - std::min<uint32_t>(count, 3), std::min<uint32_t>(count, 3),
      &frames);
  for (uint32_t s = 1; s < kStrideSamples; ++s) {
    Single(e, static_cast<uint32_t>(static_cast<uint64_t>(count - 1) * s /
                                    kStrideSamples));
  }
  const size_t targets = script->targets.size();
  for (size_t w = 0; w < std::min(targets, kOnsetWindows + 1); ++w) {
    // The first kOnsetWindows targets, and the last.
    const size_t k = w < kOnsetWindows ? w : targets - 1;
    const double at = std::floor(script->targets[k].onset_s * script->fps);
    if (!(at < count)) continue;
    const uint32_t i = static_cast<uint32_t>(at);
    const uint32_t first = i >= 2 ? i - 2 : 0;
    Run(e, first, std::min<uint32_t>(count - first, 5), &frames);
  }
  return 0;
}
