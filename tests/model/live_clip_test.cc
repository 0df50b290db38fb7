// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// LiveClip (live.h): the invalid-input matrix (what Make and Append refuse,
// naming the field, and that a refused Append changes nothing), then the
// equivalence live sessions rest on (behaviour-spec 6.1): a clip grown one
// target at a time gives, bit for bit, the frames of Clip::Make on the
// script it amounts to, and the frames before each appended onset are those
// it had before the Append, in every mode, blinks on and off.

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "absl/strings/cord.h"
#include "gtest/gtest.h"
#include "headeye/model/clip.h"
#include "headeye/model/frame.h"
#include "headeye/model/live.h"
#include "headeye/model/request.h"
#include "headeye/model/script.h"
#include "tests/model/script_test_util.h"
#include "tests/support/same_bits.h"

namespace headeye {
namespace {

using ::headeye::testing::FramesIdentical;
using ::headeye::testing::RandomScript;

std::string FieldOf(const absl::Status& s) {
  const auto field = s.GetPayload(kFieldPayloadUrl);
  return field ? std::string(*field) : "";
}

GazeScript Base() {
  GazeScript s;
  s.fps = 30.0;
  s.mode = SynthesisMode::kNatural;
  s.blinks = true;
  s.seed = 7;
  return s;
}

TEST(LiveClipInvalidTest, MakeNamesTheField) {
  GazeScript s = Base();
  s.fps = 0.0;
  absl::StatusOr<LiveClip> clip = LiveClip::Make(s);
  ASSERT_FALSE(clip.ok());
  EXPECT_EQ(clip.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(FieldOf(clip.status()), "fps");

  s = Base();
  s.end_time_s = 3600.5;
  clip = LiveClip::Make(s);
  ASSERT_FALSE(clip.ok());
  EXPECT_EQ(FieldOf(clip.status()), "end_time_s");

  s = Base();
  s.targets = {{0.5, 10.0, 0.0, 0.0}, {0.4, 10.0, 0.0, 0.0}};
  clip = LiveClip::Make(s);
  ASSERT_FALSE(clip.ok());
  EXPECT_EQ(FieldOf(clip.status()), "targets[1].onset_s");
}

TEST(LiveClipInvalidTest, RefusedAppendChangesNothing) {
  absl::StatusOr<LiveClip> clip = LiveClip::Make(Base());
  ASSERT_TRUE(clip.ok()) << clip.status();
  ASSERT_TRUE(clip->Append({1.0, 20.0, 5.0, 0.0}).ok());
  const Frame before = clip->EvaluateFrame(60);
  struct Case {
    GazeTarget target;
    const char* field;
  };
  for (const Case& c : {
           Case{{1.0, 10.0, 0.0, 0.0}, "targets[1].onset_s"},  // not after
           Case{{0.5, 10.0, 0.0, 0.0}, "targets[1].onset_s"},
           Case{{-1.0, 10.0, 0.0, 0.0}, "targets[1].onset_s"},
           Case{{1.5, 91.0, 0.0, 0.0}, "targets[1].yaw_deg"},
           Case{{1.5, 0.0, -61.0, 0.0}, "targets[1].pitch_deg"},
           Case{{1.5, 0.0, 0.0, 61.0}, "targets[1].display_time_s"},
           Case{{1.5, std::nan(""), 0.0, 0.0}, "targets[1].yaw_deg"},
       }) {
    const absl::Status s = clip->Append(c.target);
    EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument) << c.field;
    EXPECT_EQ(FieldOf(s), c.field);
    EXPECT_EQ(clip->target_count(), 1u);
    EXPECT_TRUE(FramesIdentical(before, clip->EvaluateFrame(60)));
  }
  // Still usable: the next valid target is targets[1].
  EXPECT_TRUE(clip->Append({1.5, -20.0, 0.0, 0.0}).ok());
  EXPECT_EQ(clip->target_count(), 2u);
}

TEST(LiveClipTest, EmptyHoldsTheStartPoseForAnHour) {
  GazeScript s = Base();
  s.blinks = false;
  s.start = {.head_yaw_deg = 10.0, .eye_yaw_deg = -5.0};
  absl::StatusOr<LiveClip> clip = LiveClip::Make(s);
  ASSERT_TRUE(clip.ok()) << clip.status();
  EXPECT_EQ(clip->frame_count(), 108001u);  // 3600 s at 30 fps, and frame 0.
  EXPECT_EQ(clip->end_time_s(), 3600.0);
  for (uint32_t i : {0u, 1u, 5000u, 108000u}) {
    const Frame f = clip->EvaluateFrame(i);
    EXPECT_EQ(f.head_yaw_deg, 10.0);
    EXPECT_EQ(f.eye_yaw_deg, -5.0);
    EXPECT_EQ(f.eye_phase, EyePhase::kFixation);
  }
}

TEST(LiveClipTest, DisplayTimeZeroIsTwoSeconds) {
  absl::StatusOr<LiveClip> clip = LiveClip::Make(Base());
  ASSERT_TRUE(clip.ok());
  ASSERT_TRUE(clip->Append({0.0, 30.0, 0.0, 0.0}).ok());
  ASSERT_TRUE(clip->Append({0.5, -30.0, 0.0, 0.0}).ok());
  EXPECT_EQ(clip->script().targets[0].display_time_s, 2.0);
  EXPECT_EQ(clip->script().targets[1].display_time_s, 2.0);
  EXPECT_EQ(clip->script().end_time_s, 3600.0);
}

// Grows random scripts target by target; checks each Append kept the
// frames before its onset and that the end result is Clip::Make's.
void ExpectGrownEqualsMade(const GazeScript& script) {
  GazeScript base = script;
  base.targets.clear();
  absl::StatusOr<LiveClip> live = LiveClip::Make(base);
  ASSERT_TRUE(live.ok()) << live.status();
  const double fps = script.fps;
  const double last = script.targets.back().onset_s;
  const uint32_t n = static_cast<uint32_t>(
      std::min<double>(live->frame_count(), std::ceil((last + 4.0) * fps)));
  std::vector<Frame> seen(n);
  live->Evaluate(0, absl::MakeSpan(seen));
  for (const GazeTarget& t : script.targets) {
    ASSERT_TRUE(live->Append(t).ok());
    std::vector<Frame> now(n);
    live->Evaluate(0, absl::MakeSpan(now));
    for (uint32_t i = 0; i < n && now[i].time_s < t.onset_s; ++i) {
      ASSERT_TRUE(FramesIdentical(seen[i], now[i]))
          << "appending the target at " << t.onset_s;
    }
    seen = std::move(now);
  }
  absl::StatusOr<Clip> made = Clip::Make(live->script());
  ASSERT_TRUE(made.ok()) << made.status();
  ASSERT_EQ(made->frame_count(), live->frame_count());
  std::vector<Frame> expected(n);
  made->Evaluate(0, absl::MakeSpan(expected));
  for (uint32_t i = 0; i < n; ++i) {
    ASSERT_TRUE(FramesIdentical(expected[i], seen[i]));
  }
  // And far out, frame by frame.
  for (uint32_t i : {n, n + 1000, live->frame_count() - 1}) {
    if (i >= live->frame_count()) continue;
    ASSERT_TRUE(
        FramesIdentical(made->EvaluateFrame(i), live->EvaluateFrame(i)));
  }
}

TEST(LiveClipTest, GrownTargetByTargetEqualsTheScriptMadeAtOnce) {
  for (SynthesisMode mode : {SynthesisMode::kNatural, SynthesisMode::kPaper,
                             SynthesisMode::kGazeLocked}) {
    for (bool blinks : {true, false}) {
      for (uint64_t seed = 1; seed <= 6; ++seed) {
        GazeScript s = RandomScript(seed * 104729 + blinks, 15, 0.03, 2.0,
                                    /*pitch=*/seed % 2 == 1, mode, 30.0);
        s.blinks = blinks;
        s.seed = seed;
        ExpectGrownEqualsMade(s);
        if (HasFatalFailure()) return;
      }
    }
  }
}

// Targets in space: points and a path of points among angle targets.
TEST(LiveClipTest, PointsAndPathsGrownEqualTheScriptMadeAtOnce) {
  for (SynthesisMode mode :
       {SynthesisMode::kNatural, SynthesisMode::kGazeLocked,
        SynthesisMode::kPaper}) {
    GazeScript s;
    s.fps = 60.0;
    s.mode = mode;
    s.blinks = true;
    s.seed = 3;
    s.targets = {{0.2, 20.0, 0.0, 1.0}};
    GazeTarget point{.onset_s = 0.9, .display_time_s = 1.0};
    point.position = Vec3{0.3, 0.1, 0.8};
    s.targets.push_back(point);
    s.targets.push_back({1.7, -30.0, 10.0, 1.0});
    GazeTarget near{.onset_s = 2.4, .display_time_s = 1.0};
    near.position = Vec3{-0.1, 0.0, 0.35};
    s.targets.push_back(near);
    if (mode == SynthesisMode::kNatural) {
      GazeTarget path{.onset_s = 3.2, .display_time_s = 1.5};
      path.path = {{.time_s = 0.0, .position = Vec3{0.5, 0.1, 1.0}},
                   {.time_s = 1.0, .position = Vec3{-0.5, 0.1, 1.0}}};
      s.targets.push_back(path);
    }
    SCOPED_TRACE(static_cast<int>(mode));
    ExpectGrownEqualsMade(s);
    if (HasFatalFailure()) return;
  }
}

}  // namespace
}  // namespace headeye
