// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// Clip (clip.h), the one type a single shift and a script are made as: the
// invalid-input matrix through Clip::Make and Clip::MakeShift (every field,
// its path and its message), the limits tables, then values: a single
// shift made either way and through the deprecated GazePlan functions gives
// the same bits, the one-target fast path gives the general script path's
// bits, any chunking or starting frame gives the same frames, and a copied
// clip evaluated from several threads at once gives them too.

#include "headeye/model/clip.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <string>
#include <thread>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "headeye/model/frame.h"
#include "headeye/model/limits.h"
#include "headeye/model/plan.h"
#include "headeye/model/request.h"
#include "headeye/model/script.h"
#include "headeye/model/version.h"
#include "model/internal/script_plan.h"
#include "tests/model/script_test_util.h"
#include "tests/support/same_bits.h"

namespace headeye {
namespace {

using ::headeye::testing::FramesIdentical;
using ::headeye::testing::RandomScript;
using ::headeye::testing::ScriptDataOf;

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr SynthesisMode kModes[] = {
    SynthesisMode::kGazeLocked, SynthesisMode::kPaper, SynthesisMode::kNatural};

GazeRequest Request(double angle, double display_time, double fps,
                    SynthesisMode mode = SynthesisMode::kGazeLocked) {
  GazeRequest r;
  r.angle_deg = angle;
  r.display_time_s = display_time;
  r.fps = fps;
  r.mode = mode;
  return r;
}

// Three targets, the middle one oblique, from an off-centre pose.
GazeScript ThreeTargets() {
  GazeScript s;
  s.fps = 60.0;
  s.targets = {
      {0.1, 30.0, 0.0, 0.0}, {0.9, -20.0, 15.0, 0.5}, {1.6, 45.0, -10.0, 0.0}};
  s.start = {5.0, -3.0, 2.0, 1.0};
  return s;
}

// All frames of a clip in one call.
std::vector<Frame> AllFrames(const Clip& clip) {
  std::vector<Frame> frames(clip.frame_count());
  clip.Evaluate(0, absl::MakeSpan(frames));
  return frames;
}

struct FieldCase {
  std::string name;
  std::string path;
  std::string message;
};

void ExpectFieldError(const absl::Status& status, const FieldCase& c) {
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument) << c.name;
  EXPECT_EQ(InvalidField(status), c.path) << c.name;
  EXPECT_EQ(std::string(status.message()), c.message) << c.name;
}

// --- Invalid input: MakeShift ------------------------------------------------

TEST(ClipInvalidTest, MakeShiftNamesEveryField) {
  struct Case {
    GazeRequest request;
    FieldCase want;
  };
  const Case cases[] = {
      {Request(kNan, 1, 60),
       {"angle nan", "angle_deg",
        "angle_deg must be a finite number in [-90, 90] degrees; got nan"}},
      {Request(kInf, 1, 60),
       {"angle inf", "angle_deg",
        "angle_deg must be a finite number in [-90, 90] degrees; got inf"}},
      {Request(-90.5, 1, 60),
       {"angle low", "angle_deg",
        "angle_deg must be a finite number in [-90, 90] degrees; got -90.5"}},
      {Request(std::nextafter(90.0, 91.0), 1, 60),
       {"angle high", "angle_deg",
        "angle_deg must be a finite number in [-90, 90] degrees; got "
        "90.00000000000001"}},
      {Request(30, kNan, 60),
       {"display nan", "display_time_s",
        "display_time_s must be a finite number in (0, 60] seconds; got nan"}},
      {Request(30, 0.0, 60),
       {"display 0", "display_time_s",
        "display_time_s must be a finite number in (0, 60] seconds; got 0"}},
      {Request(30, 60.5, 60),
       {"display high", "display_time_s",
        "display_time_s must be a finite number in (0, 60] seconds; got "
        "60.5"}},
      {Request(30, 1, -kInf),
       {"fps -inf", "fps",
        "fps must be a finite number in (0, 1000] Hz; got -inf"}},
      {Request(30, 1, 0.0),
       {"fps 0", "fps", "fps must be a finite number in (0, 1000] Hz; got 0"}},
      {Request(30, 1, 1000.5),
       {"fps high", "fps",
        "fps must be a finite number in (0, 1000] Hz; got 1000.5"}},
      {Request(30, 1, 60, static_cast<SynthesisMode>(0)),
       {"mode 0", "mode", "mode must be GAZE_LOCKED, PAPER or NATURAL; got 0"}},
      {Request(30, 1, 60, static_cast<SynthesisMode>(4)),
       {"mode 4", "mode", "mode must be GAZE_LOCKED, PAPER or NATURAL; got 4"}},
  };
  for (const Case& c : cases) {
    ExpectFieldError(Clip::MakeShift(c.request).status(), c.want);
    // The same error through a one-target script, whose fields are the
    // target's: the angle is targets[0].yaw_deg and a display time of 0
    // means "the default" there, so only the others compare.
    if (c.want.path == "fps" || c.want.path == "mode") {
      ExpectFieldError(Clip::Make(SingleShift(c.request)).status(), c.want);
    }
  }
}

TEST(ClipInvalidTest, MakeShiftRefusesInvalidTables) {
  ModelTables tables = DefaultModelTables();
  tables.table_fps = kNan;
  const absl::StatusOr<Clip> clip = Clip::MakeShift(Request(30, 1, 60), tables);
  EXPECT_EQ(clip.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(clip.status(), ValidateModelTables(tables));
  EXPECT_EQ(Clip::Make(SingleShift(Request(30, 1, 60)), tables).status(),
            ValidateModelTables(tables));
}

// --- Invalid input: Make -----------------------------------------------------

// Every script field, through a one-target script (the fast path's
// candidate) where the field exists there and through a three-target one:
// the same path and message either way.
TEST(ClipInvalidTest, MakeNamesEveryFieldWithItsPath) {
  struct Case {
    void (*mutate)(GazeScript*, size_t k);
    FieldCase want;  // "%k" in path and message is the target's index.
    bool per_target;
  };
  const Case cases[] = {
      {[](GazeScript* s, size_t) { s->targets.clear(); },
       {"no targets", "targets", "targets must hold 1 to 10000 targets; got 0"},
       false},
      {[](GazeScript* s, size_t) { s->targets.resize(10001); },
       {"too many", "targets",
        "targets must hold 1 to 10000 targets; got 10001"},
       false},
      {[](GazeScript* s, size_t k) { s->targets[k].onset_s = kNan; },
       {"onset nan", "targets[%k].onset_s",
        "targets[%k].onset_s must be a finite number in >= 0 seconds; got "
        "nan"},
       true},
      {[](GazeScript* s, size_t k) { s->targets[k].onset_s = -kInf; },
       {"onset -inf", "targets[%k].onset_s",
        "targets[%k].onset_s must be a finite number in >= 0 seconds; got "
        "-inf"},
       true},
      {[](GazeScript* s, size_t k) { s->targets[k].yaw_deg = kInf; },
       {"yaw inf", "targets[%k].yaw_deg",
        "targets[%k].yaw_deg must be a finite number in [-90, 90] degrees; "
        "got inf"},
       true},
      {[](GazeScript* s, size_t k) { s->targets[k].yaw_deg = -91; },
       {"yaw low", "targets[%k].yaw_deg",
        "targets[%k].yaw_deg must be a finite number in [-90, 90] degrees; "
        "got -91"},
       true},
      {[](GazeScript* s, size_t k) { s->targets[k].pitch_deg = kNan; },
       {"pitch nan", "targets[%k].pitch_deg",
        "targets[%k].pitch_deg must be a finite number in [-60, 60] degrees; "
        "got nan"},
       true},
      {[](GazeScript* s, size_t k) { s->targets[k].pitch_deg = 60.5; },
       {"pitch high", "targets[%k].pitch_deg",
        "targets[%k].pitch_deg must be a finite number in [-60, 60] degrees; "
        "got 60.5"},
       true},
      {[](GazeScript* s, size_t k) { s->targets[k].display_time_s = -0.5; },
       {"display low", "targets[%k].display_time_s",
        "targets[%k].display_time_s must be a finite number in [0, 60] "
        "seconds (0 = until the next onset); got -0.5"},
       true},
      {[](GazeScript* s, size_t k) { s->targets[k].display_time_s = kInf; },
       {"display inf", "targets[%k].display_time_s",
        "targets[%k].display_time_s must be a finite number in [0, 60] "
        "seconds (0 = until the next onset); got inf"},
       true},
      {[](GazeScript* s, size_t) { s->start.head_yaw_deg = kNan; },
       {"head yaw nan", "start.head_yaw_deg",
        "start.head_yaw_deg must be a finite number in [-90, 90] degrees; got "
        "nan"},
       false},
      {[](GazeScript* s, size_t) { s->start.head_pitch_deg = -61; },
       {"head pitch low", "start.head_pitch_deg",
        "start.head_pitch_deg must be a finite number in [-60, 60] degrees; "
        "got -61"},
       false},
      {[](GazeScript* s, size_t) { s->start.eye_yaw_deg = 50.5; },
       {"eye yaw high", "start.eye_yaw_deg",
        "start.eye_yaw_deg must be a finite number in [-50, 50] degrees (the "
        "oculomotor range); got 50.5"},
       false},
      {[](GazeScript* s, size_t) { s->start.eye_pitch_deg = -kInf; },
       {"eye pitch -inf", "start.eye_pitch_deg",
        "start.eye_pitch_deg must be a finite number in [-40, 40] degrees "
        "(the oculomotor range); got -inf"},
       false},
      {[](GazeScript* s, size_t) {
         s->start.eye_yaw_deg = 40;
         s->start.eye_pitch_deg = 30;
       },
       {"eye outside the ellipse", "start.eye_yaw_deg",
        "start.eye_yaw_deg and start.eye_pitch_deg must lie inside the "
        "oculomotor range, (yaw / 50)^2 + (pitch / 40)^2 <= 1; got yaw 40, "
        "pitch 30"},
       false},
      {[](GazeScript* s, size_t) { s->fps = kNan; },
       {"fps nan", "fps",
        "fps must be a finite number in (0, 1000] Hz; got nan"},
       false},
      {[](GazeScript* s, size_t) { s->fps = 1001; },
       {"fps high", "fps",
        "fps must be a finite number in (0, 1000] Hz; got 1001"},
       false},
      {[](GazeScript* s, size_t) { s->mode = static_cast<SynthesisMode>(7); },
       {"mode 7", "mode", "mode must be GAZE_LOCKED, PAPER or NATURAL; got 7"},
       false},
      {[](GazeScript* s, size_t) { s->end_time_s = -1; },
       {"end low", "end_time_s",
        "end_time_s must be 0 (the end the targets imply) or a finite number "
        "in (0, 3600] seconds; got -1"},
       false},
      {[](GazeScript* s, size_t) { s->end_time_s = kNan; },
       {"end nan", "end_time_s",
        "end_time_s must be 0 (the end the targets imply) or a finite number "
        "in (0, 3600] seconds; got nan"},
       false},
      {[](GazeScript* s, size_t) { s->end_time_s = 3600.5; },
       {"end high", "end_time_s",
        "end_time_s must be 0 (the end the targets imply) or a finite number "
        "in (0, 3600] seconds; got 3600.5"},
       false},
  };
  const auto with_k = [](std::string text, size_t k) {
    for (size_t at; (at = text.find("%k")) != std::string::npos;) {
      text.replace(at, 2, std::to_string(k));
    }
    return text;
  };
  GazeScript one;
  one.fps = 60.0;
  one.targets = {{0.0, 30.0, 0.0, 0.0}};
  for (const Case& c : cases) {
    for (const GazeScript& base : {one, ThreeTargets()}) {
      for (size_t k : {size_t{0}, base.targets.size() - 1}) {
        if (!c.per_target && k > 0) continue;
        GazeScript s = base;
        c.mutate(&s, k);
        const FieldCase want = {c.want.name + " k=" + std::to_string(k),
                                with_k(c.want.path, k),
                                with_k(c.want.message, k)};
        ExpectFieldError(Clip::Make(s).status(), want);
        ExpectFieldError(ValidateGazeScript(s), want);
      }
    }
  }
}

TEST(ClipInvalidTest, OnsetsMustIncrease) {
  GazeScript s = ThreeTargets();
  s.targets[2].onset_s = s.targets[1].onset_s;
  ExpectFieldError(
      Clip::Make(s).status(),
      {"equal onsets", "targets[2].onset_s",
       "targets[2].onset_s must be greater than targets[1].onset_s (onsets "
       "strictly increasing); got 0.9 after 0.9"});
}

TEST(ClipInvalidTest, FramesPerChunk) {
  EXPECT_TRUE(ValidateFramesPerChunk(0).ok());
  EXPECT_TRUE(ValidateFramesPerChunk(1).ok());
  EXPECT_TRUE(ValidateFramesPerChunk(kMaxFramesPerChunk).ok());
  ExpectFieldError(ValidateFramesPerChunk(kMaxFramesPerChunk + 1),
                   {"4097", "frames_per_chunk",
                    "frames_per_chunk must be 0 (the server's choice) or in "
                    "1 .. 4096; got 4097"});
}

TEST(ClipInvalidTest, StartFrameNamesN) {
  const absl::StatusOr<Clip> shift = Clip::MakeShift(Request(30, 1, 60));
  ASSERT_TRUE(shift.ok());
  const uint32_t n = shift->frame_count();
  EXPECT_TRUE(shift->CheckStartFrame(n - 1).ok());
  absl::Status status = shift->CheckStartFrame(n);
  EXPECT_EQ(status.code(), absl::StatusCode::kOutOfRange);
  EXPECT_EQ(InvalidField(status), "start_frame");
  EXPECT_EQ(std::string(status.message()),
            "start_frame must be less than the clip's frame count N = " +
                std::to_string(n) + " (frames 0.." + std::to_string(n - 1) +
                "); got " + std::to_string(n));
  EXPECT_EQ(status, CheckStartFrame(*shift->plan(), n));

  // A script's message names the script, on the fast path too.
  const absl::StatusOr<Clip> one = Clip::Make(SingleShift(Request(30, 1, 60)));
  ASSERT_TRUE(one.ok());
  status = one->CheckStartFrame(n);
  EXPECT_EQ(std::string(status.message()),
            "start_frame must be less than the script's frame count N = " +
                std::to_string(n) + " (frames 0.." + std::to_string(n - 1) +
                "); got " + std::to_string(n));
  EXPECT_EQ(status, internal::CheckScriptStartFrame(n, n));
  EXPECT_EQ(one->CheckStartFrame(UINT32_MAX).code(),
            absl::StatusCode::kOutOfRange);
}

// Out-of-range indices are programming errors, stopped in every build.
TEST(ClipDeathTest, PreconditionsAreChecked) {
  const absl::StatusOr<Clip> clip = Clip::MakeShift(Request(30, 1, 60));
  ASSERT_TRUE(clip.ok());
  const uint32_t n = clip->frame_count();
  std::vector<Frame> two(2);
  EXPECT_DEATH(clip->EvaluateFrame(n), "precondition");
  EXPECT_DEATH(clip->Evaluate(n - 1, absl::MakeSpan(two)), "precondition");
  EXPECT_DEATH(clip->Evaluate(n + 1, absl::Span<Frame>()), "precondition");
  EXPECT_DEATH(EvaluateFrame(*clip->plan(), n), "precondition");
  EXPECT_DEATH(EvaluateFrames(*clip->plan(), n - 1, absl::MakeSpan(two)),
               "precondition");
  const ScriptPlan empty;
  EXPECT_DEATH(EvaluateScriptFrame(empty, 0), "precondition");
  // Frames up to the end are fine, and an empty run at the end too.
  clip->Evaluate(n - 2, absl::MakeSpan(two));
  clip->Evaluate(n, absl::Span<Frame>());
}

// --- The limits tables -------------------------------------------------------

TEST(LimitsTest, EveryRowReadsAsItsMessageSays) {
  EXPECT_EQ(RangeText(*FindLimit(kGazeRequestLimits, kAngleField)),
            "[-90, 90] degrees");
  EXPECT_EQ(RangeText(*FindLimit(kGazeRequestLimits, kDisplayTimeField)),
            "(0, 60] seconds");
  EXPECT_EQ(RangeText(*FindLimit(kGazeRequestLimits, kFpsField)),
            "(0, 1000] Hz");
  EXPECT_EQ(RangeText(*FindLimit(kGazeScriptLimits, "targets[k].onset_s")),
            ">= 0 seconds");
  EXPECT_EQ(RangeText(*FindLimit(kGazeScriptLimits, kStartEyePitchField), 50),
            "[-40, 40] degrees (the oculomotor range)");
  EXPECT_EQ(RangeText(*FindLimit(kGazeScriptLimits, kStartEyeYawField), 30),
            "[-30, 30] degrees (the oculomotor range)");
  EXPECT_EQ(FindLimit(kGazeScriptLimits, "no_such_field"), nullptr);
  // Each table names each field once, and every request field the CLI
  // takes has the CLI's flag.
  for (const auto& table : {absl::MakeConstSpan(kGazeRequestLimits),
                            absl::MakeConstSpan(kGazeScriptLimits)}) {
    for (size_t i = 0; i < table.size(); ++i) {
      for (size_t j = i + 1; j < table.size(); ++j) {
        EXPECT_NE(std::string(table[i].wire_name), table[j].wire_name);
      }
    }
  }
  for (const FieldLimit& row : kGazeRequestLimits) {
    ASSERT_NE(row.cli_flag, nullptr) << row.wire_name;
    EXPECT_EQ(std::string(row.cli_flag).substr(0, 2), "--");
  }
  // The bounds behave as written: closed and open ends, zero_means.
  const FieldLimit& end = *FindLimit(kGazeScriptLimits, kEndTimeField);
  EXPECT_TRUE(WithinLimit(end, 0.0));
  EXPECT_TRUE(WithinLimit(end, 3600.0));
  EXPECT_FALSE(WithinLimit(end, std::nextafter(3600.0, 4000.0)));
  EXPECT_FALSE(WithinLimit(end, -0.5));
  const FieldLimit& fps = *FindLimit(kGazeRequestLimits, kFpsField);
  EXPECT_FALSE(WithinLimit(fps, 0.0));
  EXPECT_TRUE(WithinLimit(fps, std::numeric_limits<double>::denorm_min()));
  EXPECT_TRUE(WithinLimit(fps, 1000.0));
  const FieldLimit& chunk = *FindLimit(kGazeScriptLimits, kFramesPerChunkField);
  EXPECT_FALSE(WithinLimit(chunk, 1.5));
}

TEST(VersionTest, TheStringIsTheNumbers) {
  EXPECT_EQ(std::string(kVersion), std::to_string(HEADEYE_VERSION_MAJOR) + "." +
                                       std::to_string(HEADEYE_VERSION_MINOR) +
                                       "." +
                                       std::to_string(HEADEYE_VERSION_PATCH));
}

// --- Values ------------------------------------------------------------------

// A single shift three ways: Clip::Make(SingleShift(r)), Clip::MakeShift(r)
// and the deprecated MakeGazePlan + EvaluateFrames, over modes, angles
// (both signs, 0, the bound), display times (below, inside and above the
// rows, the bound) and rates (non-integer, the bound).
TEST(ClipValuesTest, SingleShiftThreeWaysSameBits) {
  int clips = 0;
  for (SynthesisMode mode : kModes) {
    for (double angle : {-90.0, -42.5, -5.0, 0.0, 0.7, 33.0, 55.0, 90.0}) {
      for (double display : {0.3, 1.0, 1.77, 2.0, 7.5}) {
        for (double fps : {29.97, 60.0, 1000.0}) {
          const GazeRequest r = Request(angle, display, fps, mode);
          const absl::StatusOr<Clip> made = Clip::Make(SingleShift(r));
          const absl::StatusOr<Clip> shift = Clip::MakeShift(r);
          const absl::StatusOr<GazePlan> plan = MakeGazePlan(r);
          ASSERT_TRUE(made.ok() && shift.ok() && plan.ok());
          ASSERT_EQ(made->frame_count(), plan->frame_count);
          ASSERT_EQ(shift->frame_count(), plan->frame_count);
          ASSERT_EQ(made->end_time_s(), plan->end_time_s);
          ASSERT_EQ(shift->end_time_s(), plan->end_time_s);
          EXPECT_EQ(made->mode(), mode);
          EXPECT_EQ(made->fps(), fps);
          std::vector<Frame> old(plan->frame_count);
          EvaluateFrames(*plan, 0, absl::MakeSpan(old));
          const std::vector<Frame> a = AllFrames(*made);
          const std::vector<Frame> b = AllFrames(*shift);
          for (uint32_t i = 0; i < plan->frame_count; ++i) {
            ASSERT_TRUE(FramesIdentical(a[i], old[i]))
                << angle << " " << display << " " << fps;
            ASSERT_TRUE(FramesIdentical(b[i], old[i]))
                << angle << " " << display << " " << fps;
          }
          ++clips;
        }
      }
    }
  }
  EXPECT_EQ(clips, 3 * 8 * 5 * 3);
}

// The one-target scripts the fast path serves, against the general script
// path's plan of the same script: frames, EvaluateAt between frames and
// before the onset, N and t_end.
TEST(ClipValuesTest, FastPathIsTheGeneralScriptPath) {
  for (SynthesisMode mode : kModes) {
    for (double yaw : {-90.0, -17.0, 0.0, 2.5, 48.0, 90.0}) {
      for (double display : {0.0, 0.4, 1.25, 60.0}) {
        GazeScript s;
        s.fps = display == 60.0 ? 30.0 : 250.0;
        s.mode = mode;
        s.targets = {{0.0, yaw, 0.0, display}};
        const absl::StatusOr<Clip> clip = Clip::Make(s);
        ASSERT_TRUE(clip.ok()) << clip.status();
        const internal::ScriptPlanData general = ScriptDataOf(s);
        ASSERT_EQ(clip->frame_count(), general.frame_count);
        ASSERT_EQ(clip->end_time_s(), general.end_time_s);
        EXPECT_EQ(clip->plan(), nullptr);  // A script has no GazePlan view.
        EXPECT_EQ(clip->channels(),
                  (ChannelSet{.pitch = true, .eyelid = true, .target = true}));
        std::vector<Frame> want(general.frame_count);
        EvaluateScriptFrames(general, 0, absl::MakeSpan(want));
        const std::vector<Frame> got = AllFrames(*clip);
        for (uint32_t i = 0; i < general.frame_count; ++i) {
          ASSERT_TRUE(FramesIdentical(got[i], want[i]))
              << SynthesisModeName(mode) << " yaw " << yaw << " T " << display;
          ASSERT_TRUE(FramesIdentical(clip->EvaluateFrame(i), want[i]));
        }
        for (double t : {-1.0, -1e-9, 0.0, 0.0123, 0.3333, 1.0, 100.0}) {
          ASSERT_TRUE(FramesIdentical(clip->EvaluateAt(t),
                                      EvaluateScriptAt(general, t)))
              << t;
        }
      }
    }
  }
}

// Scripts off the fast path (several targets, pitch, a start pose, blinks,
// an end of their own): the clip is the general path.
TEST(ClipValuesTest, ScriptsAreTheGeneralPath) {
  for (SynthesisMode mode : kModes) {
    for (uint64_t seed : {1u, 2u, 3u}) {
      GazeScript s = RandomScript(seed, 6, 0.05, 0.9, seed != 2, mode, 120.0);
      s.blinks = seed != 1;
      s.seed = seed;
      if (seed == 3) s.end_time_s = 9.5;
      const absl::StatusOr<Clip> clip = Clip::Make(s);
      ASSERT_TRUE(clip.ok()) << clip.status();
      const internal::ScriptPlanData general = ScriptDataOf(s);
      ASSERT_EQ(clip->frame_count(), general.frame_count);
      std::vector<Frame> want(general.frame_count);
      EvaluateScriptFrames(general, 0, absl::MakeSpan(want));
      const std::vector<Frame> got = AllFrames(*clip);
      // And the deprecated ScriptPlan wrappers give the same frames.
      const absl::StatusOr<ScriptPlan> old = MakeScriptPlan(s);
      ASSERT_TRUE(old.ok());
      ASSERT_EQ(old->frame_count, general.frame_count);
      ASSERT_EQ(old->end_time_s, general.end_time_s);
      std::vector<Frame> wrapped(old->frame_count);
      EvaluateScriptFrames(*old, 0, absl::MakeSpan(wrapped));
      for (uint32_t i = 0; i < general.frame_count; ++i) {
        ASSERT_TRUE(FramesIdentical(got[i], want[i])) << seed;
        ASSERT_TRUE(FramesIdentical(wrapped[i], want[i])) << seed;
      }
      ASSERT_TRUE(FramesIdentical(EvaluateScriptFrame(*old, 7), want[7]));
      ASSERT_TRUE(FramesIdentical(EvaluateScriptAt(*old, 0.77),
                                  EvaluateScriptAt(general, 0.77)));
    }
  }
}

// Any chunking and any starting frame: the same frames as one call.
TEST(ClipValuesTest, ChunkingAndStartFrameDoNotMatter) {
  std::vector<Clip> clips;
  clips.push_back(
      *Clip::MakeShift(Request(-61, 1.3, 240, SynthesisMode::kNatural)));
  GazeScript s =
      RandomScript(9, 8, 0.03, 0.6, true, SynthesisMode::kNatural, 500.0);
  s.blinks = true;
  s.seed = 77;
  clips.push_back(*Clip::Make(s));
  s.mode = SynthesisMode::kPaper;
  clips.push_back(*Clip::Make(s));
  for (const Clip& clip : clips) {
    const std::vector<Frame> whole = AllFrames(clip);
    const uint32_t n = clip.frame_count();
    for (uint32_t chunk : {1u, 7u, 333u, 4096u}) {
      for (uint32_t start : {0u, 1u, n / 3, n - 1}) {
        std::vector<Frame> buffer(chunk);
        for (uint32_t first = start; first < n; first += chunk) {
          const uint32_t count = std::min(chunk, n - first);
          clip.Evaluate(first, absl::MakeSpan(buffer.data(), count));
          for (uint32_t j = 0; j < count; ++j) {
            ASSERT_TRUE(FramesIdentical(buffer[j], whole[first + j]))
                << "chunk " << chunk << " start " << start;
          }
        }
      }
    }
    for (uint32_t i = 0; i < n; i += 97) {
      ASSERT_TRUE(FramesIdentical(clip.EvaluateFrame(i), whole[i]));
    }
  }
}

// A clip is immutable and shares its plan: copies evaluated on several
// threads at once, each in its own chunking, give the same frames.
TEST(ClipValuesTest, CopiesEvaluateFromManyThreads) {
  GazeScript s =
      RandomScript(4, 12, 0.05, 0.8, true, SynthesisMode::kNatural, 1000.0);
  s.blinks = true;
  s.seed = 5;
  const absl::StatusOr<Clip> original = Clip::Make(s);
  ASSERT_TRUE(original.ok());
  const std::vector<Frame> whole = AllFrames(*original);
  std::atomic<int> mismatches{0};
  std::vector<std::thread> threads;
  for (uint32_t t = 0; t < 4; ++t) {
    threads.emplace_back([&whole, &mismatches, t, copy = *original] {
      const uint32_t chunk = 64 + 61 * t;
      std::vector<Frame> buffer(chunk);
      for (int round = 0; round < 3; ++round) {
        for (uint32_t first = t; first < copy.frame_count(); first += chunk) {
          const uint32_t count = std::min(chunk, copy.frame_count() - first);
          copy.Evaluate(first, absl::MakeSpan(buffer.data(), count));
          for (uint32_t j = 0; j < count; ++j) {
            if (!testing::SameFrame(buffer[j], whole[first + j])) ++mismatches;
          }
        }
      }
    });
  }
  for (std::thread& thread : threads) thread.join();
  EXPECT_EQ(mismatches.load(), 0);
}

TEST(ClipValuesTest, ChannelsAndPlanView) {
  const absl::StatusOr<Clip> shift = Clip::MakeShift(Request(30, 1, 60));
  ASSERT_TRUE(shift.ok());
  EXPECT_EQ(shift->channels(), ChannelSet{});
  EXPECT_FALSE(shift->channels().script());
  ASSERT_NE(shift->plan(), nullptr);
  EXPECT_EQ(shift->plan()->frame_count, shift->frame_count());
  EXPECT_EQ(shift->plan()->request.angle_deg, 30.0);
  const absl::StatusOr<Clip> script = Clip::Make(ThreeTargets());
  ASSERT_TRUE(script.ok());
  EXPECT_TRUE(script->channels().script());
  EXPECT_EQ(script->plan(), nullptr);
  // A copy shares the plan: the same view.
  const Clip copy = *shift;
  EXPECT_EQ(copy.plan(), shift->plan());
}

}  // namespace
}  // namespace headeye
