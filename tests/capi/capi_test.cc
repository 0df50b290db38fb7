// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// The C API (headeye/c/headeye.h), linked as the shared library a C or C#
// caller loads: first its invalid-input matrix (every bad argument gives
// NULL or -1 and an error naming it, never an abort), then its values
// against headeye::Clip bit for bit over scripts, modes, models and
// chunkings, then the per-thread error.
//
// This program links the model but none of headeye's protobuf libraries:
// libheadeye_c carries its own copy of the generated messages, and
// protobuf refuses to register the same .proto file twice in a process.

#include <algorithm>
#include <condition_variable>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <mutex>
#include <ostream>
#include <string>
#include <thread>
#include <vector>

#include "absl/strings/str_replace.h"
#include "absl/types/span.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "headeye/c/headeye.h"
#include "headeye/model/clip.h"
#include "headeye/model/frame.h"
#include "headeye/model/script.h"
#include "headeye/model/tables.h"

namespace headeye {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

// A valid script: two targets, 60 fps.
constexpr char kGoodScript[] = R"({
  "fps": 60,
  "targets": [
    {"onset_s": 0.25, "yaw_deg": 30, "pitch_deg": 10},
    {"onset_s": 1.5, "yaw_deg": -20, "pitch_deg": -5}
  ]
})";

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

std::string PaperModelJson() {
  return ReadFile(std::string(HEADEYE_SOURCE_DIR) + "/models/paper.json");
}

// ---------------------------------------------------------------------------
// Invalid input: headeye_clip_from_json.

struct BadScript {
  const char* name;
  const char* script_json;  // nullptr: NULL.
  std::string model_json;   // "": NULL.
  const char* error_prefix;
};

void PrintTo(const BadScript& c, std::ostream* os) { *os << c.name; }

class BadScriptTest : public ::testing::TestWithParam<BadScript> {};

TEST_P(BadScriptTest, GivesNullAndAnErrorNamingTheField) {
  const BadScript& c = GetParam();
  headeye_clip* clip = headeye_clip_from_json(
      c.script_json, c.model_json.empty() ? nullptr : c.model_json.c_str());
  EXPECT_EQ(clip, nullptr);
  EXPECT_THAT(headeye_last_error(), StartsWith(c.error_prefix));
  headeye_clip_free(clip);
}

std::string PaperModelWith(const std::string& from, const std::string& to) {
  std::string json = PaperModelJson();
  EXPECT_NE(json.find(from), std::string::npos) << from;
  return absl::StrReplaceAll(json, {{from, to}});
}

INSTANTIATE_TEST_SUITE_P(
    Matrix, BadScriptTest,
    ::testing::Values(
        BadScript{"null_script", nullptr, "", "script_json: NULL"},
        BadScript{"empty_text", "", "",
                  "script_json: not JSON: 1:1: (top level): expected a JSON "
                  "object"},
        BadScript{"not_json", "{\"fps\": 60,", "",
                  "script_json: not JSON: 1:12: (top level): expected a "
                  "double-quoted key"},
        BadScript{"key_twice", R"({"fps": 30, "fps": 60, "targets": [{}]})", "",
                  "fps: "},
        BadScript{"both_spellings",
                  R"({"fps": 60, "targets": [{"yawDeg": 30, "yaw_deg": -30}]})",
                  "", "targets[0].yaw_deg: "},
        BadScript{"trailing_comma", R"({"fps": 60, "targets": [{}],})", "",
                  "script_json: not JSON: 1:"},
        BadScript{"unknown_field", R"({"fps": 60, "targetz": []})", "",
                  "targetz: unknown field"},
        BadScript{"wrong_type", R"({"fps": "fast", "targets": []})", "",
                  "fps: "},
        BadScript{"no_targets", R"({"fps": 60})", "", "targets"},
        BadScript{"yaw_out_of_range",
                  R"({"fps": 60, "targets": [{"yaw_deg": 100}]})", "",
                  "targets[0].yaw_deg must be"},
        BadScript{"pitch_out_of_range",
                  R"({"fps": 60, "targets": [{"pitchDeg": -61}]})", "",
                  "targets[0].pitch_deg must be"},
        BadScript{"onsets_not_increasing",
                  R"({"fps": 60, "targets": [{"onset_s": 1},
                      {"onset_s": 1}]})",
                  "", "targets[1].onset_s"},
        BadScript{"start_eye_outside_range",
                  R"({"fps": 60, "targets": [{}],
                      "start": {"eye_yaw_deg": 51}})",
                  "", "start.eye_yaw_deg"},
        BadScript{"fps_zero", R"({"targets": [{}]})", "", "fps"},
        BadScript{"mode_unknown", R"({"fps": 60, "targets": [{}], "mode": 9})",
                  "", "mode"},
        BadScript{"end_time_too_long",
                  R"({"fps": 60, "targets": [{}], "end_time_s": 3601})", "",
                  "end_time_s"},
        BadScript{"frames_per_chunk_too_big",
                  R"({"fps": 60, "targets": [{}], "frames_per_chunk": 5000})",
                  "", "frames_per_chunk"},
        BadScript{"model_name_without_model",
                  R"({"fps": 60, "targets": [{}], "model": "calibrated"})", "",
                  "model: the script asks for model \"calibrated\""},
        BadScript{"model_not_json", kGoodScript, "{\"rows\": [",
                  "model_json: not a valid model file"},
        BadScript{"model_field_out_of_range", kGoodScript,
                  PaperModelWith("\"oculomotor_range_deg\": 50",
                                 "\"oculomotor_range_deg\": -1"),
                  "model_json: oculomotor_range_deg"},
        BadScript{"model_name_disagrees",
                  R"({"fps": 60, "targets": [{}], "model": "other"})",
                  PaperModelJson(), "model: the script asks for model"}),
    [](const ::testing::TestParamInfo<BadScript>& info) {
      return std::string(info.param.name);
    });

// ---------------------------------------------------------------------------
// Invalid input: frame count, evaluate, free.

class EvaluateArgumentsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    clip_ = headeye_clip_from_json(kGoodScript, nullptr);
    ASSERT_NE(clip_, nullptr) << headeye_last_error();
    n_ = headeye_clip_frame_count(clip_);
    ASSERT_GT(n_, 2u);
    sentinel_.time_s = -12345.0;
  }
  void TearDown() override { headeye_clip_free(clip_); }

  // Evaluates into a two-frame buffer of sentinels; the buffer must come
  // back untouched when the call fails.
  int EvaluateExpectingNoWrite(const headeye_clip* clip, uint32_t first,
                               uint32_t count) {
    headeye_frame out[2];
    std::memcpy(&out[0], &sentinel_, sizeof(out[0]));
    std::memcpy(&out[1], &sentinel_, sizeof(out[1]));
    const int rc = headeye_clip_evaluate(clip, first, count, out);
    EXPECT_EQ(std::memcmp(&out[0], &sentinel_, sizeof(out[0])), 0);
    EXPECT_EQ(std::memcmp(&out[1], &sentinel_, sizeof(out[1])), 0);
    return rc;
  }

  headeye_clip* clip_ = nullptr;
  uint32_t n_ = 0;
  headeye_frame sentinel_{};
};

TEST_F(EvaluateArgumentsTest, NullClip) {
  EXPECT_EQ(EvaluateExpectingNoWrite(nullptr, 0, 1), -1);
  EXPECT_STREQ(headeye_last_error(), "clip: NULL");
  EXPECT_EQ(headeye_clip_frame_count(nullptr), 0u);
  EXPECT_STREQ(headeye_last_error(), "clip: NULL");
}

TEST_F(EvaluateArgumentsTest, NullOut) {
  EXPECT_EQ(headeye_clip_evaluate(clip_, 0, 1, nullptr), -1);
  EXPECT_THAT(headeye_last_error(), StartsWith("out: NULL"));
}

TEST_F(EvaluateArgumentsTest, FirstPastTheEnd) {
  EXPECT_EQ(EvaluateExpectingNoWrite(clip_, n_, 1), -1);
  EXPECT_THAT(headeye_last_error(), StartsWith("first: "));
  EXPECT_EQ(EvaluateExpectingNoWrite(clip_, UINT32_MAX, UINT32_MAX), -1);
  EXPECT_THAT(headeye_last_error(), StartsWith("first: "));
}

TEST_F(EvaluateArgumentsTest, FirstPlusCountPastTheEnd) {
  EXPECT_EQ(EvaluateExpectingNoWrite(clip_, n_ - 1, 2), -1);
  EXPECT_THAT(headeye_last_error(), StartsWith("count: "));
  EXPECT_THAT(headeye_last_error(), HasSubstr("expected count <= 1"));
}

TEST_F(EvaluateArgumentsTest, HugeCountDoesNotWrap) {
  // 1 + UINT32_MAX wraps to 0 in 32 bits; the check must not.
  EXPECT_EQ(EvaluateExpectingNoWrite(clip_, 1, UINT32_MAX), -1);
  EXPECT_THAT(headeye_last_error(), StartsWith("count: "));
  EXPECT_EQ(EvaluateExpectingNoWrite(clip_, 0, UINT32_MAX), -1);
  EXPECT_THAT(headeye_last_error(), StartsWith("count: "));
}

TEST_F(EvaluateArgumentsTest, CountZeroWritesNothing) {
  EXPECT_EQ(headeye_clip_evaluate(clip_, 0, 0, nullptr), 0);
  EXPECT_EQ(EvaluateExpectingNoWrite(clip_, n_, 0), 0);
  EXPECT_STREQ(headeye_last_error(), "");
  EXPECT_EQ(EvaluateExpectingNoWrite(clip_, n_ + 1, 0), -1);
  EXPECT_THAT(headeye_last_error(), StartsWith("first: "));
}

TEST_F(EvaluateArgumentsTest, SuccessClearsTheError) {
  EXPECT_EQ(headeye_clip_from_json(nullptr, nullptr), nullptr);
  EXPECT_STRNE(headeye_last_error(), "");
  headeye_frame frame;
  EXPECT_EQ(headeye_clip_evaluate(clip_, 0, 1, &frame), 0);
  EXPECT_STREQ(headeye_last_error(), "");
  headeye_clip_free(nullptr);
  EXPECT_STREQ(headeye_last_error(), "");
}

// ---------------------------------------------------------------------------
// Values.

uint64_t Bits(double x) {
  uint64_t b;
  std::memcpy(&b, &x, sizeof(b));
  return b;
}

// headeye.v1.EyePhase and HeadPhase numbers.
int32_t ProtoNumber(EyePhase phase) {
  switch (phase) {
    case EyePhase::kLatency:
      return 1;
    case EyePhase::kSaccade:
      return 2;
    case EyePhase::kVor:
      return 3;
    case EyePhase::kFixation:
      return 4;
  }
  return 0;
}
int32_t ProtoNumber(HeadPhase phase) {
  switch (phase) {
    case HeadPhase::kLatency:
      return 1;
    case HeadPhase::kMovement:
      return 2;
    case HeadPhase::kHold:
      return 3;
  }
  return 0;
}

// `c` is `f` to the bit, every field, with the proto's phase numbers.
::testing::AssertionResult SameFrame(const headeye_frame& c, const Frame& f) {
  const std::string at = "frame " + std::to_string(f.index);
  const struct {
    const char* name;
    double c, f;
  } doubles[] = {
      {"time_s", c.time_s, f.time_s},
      {"head_yaw_deg", c.head_yaw_deg, f.head_yaw_deg},
      {"eye_yaw_deg", c.eye_yaw_deg, f.eye_yaw_deg},
      {"gaze_yaw_deg", c.gaze_yaw_deg, f.gaze_yaw_deg},
      {"head_pitch_deg", c.head_pitch_deg, f.head_pitch_deg},
      {"eye_pitch_deg", c.eye_pitch_deg, f.eye_pitch_deg},
      {"gaze_pitch_deg", c.gaze_pitch_deg, f.gaze_pitch_deg},
      {"eyelid_closure", c.eyelid_closure, f.eyelid_closure},
      {"left_eye_yaw_deg", c.left_eye_yaw_deg, f.left_eye_yaw_deg},
      {"right_eye_yaw_deg", c.right_eye_yaw_deg, f.right_eye_yaw_deg},
      {"left_eye_pitch_deg", c.left_eye_pitch_deg, f.left_eye_pitch_deg},
      {"right_eye_pitch_deg", c.right_eye_pitch_deg, f.right_eye_pitch_deg},
      {"target_yaw_deg", c.target_yaw_deg, f.target_yaw_deg},
      {"target_pitch_deg", c.target_pitch_deg, f.target_pitch_deg},
      {"fixation_distance_m", c.fixation_distance_m, f.fixation_distance_m},
      {"upper_lid_deg", c.upper_lid_deg, f.upper_lid_deg},
  };
  for (const auto& d : doubles) {
    if (Bits(d.c) != Bits(d.f)) {
      return ::testing::AssertionFailure()
             << at << " " << d.name << ": " << d.c << " != " << d.f;
    }
  }
  if (c.index != f.index || c.target_index != f.target_index ||
      c.eye_phase != ProtoNumber(f.eye_phase) ||
      c.head_phase != ProtoNumber(f.head_phase)) {
    return ::testing::AssertionFailure()
           << at << ": index/target/phases " << c.index << "/" << c.target_index
           << "/" << c.eye_phase << "/" << c.head_phase << " != " << f.index
           << "/" << f.target_index << "/" << ProtoNumber(f.eye_phase) << "/"
           << ProtoNumber(f.head_phase);
  }
  return ::testing::AssertionSuccess();
}

// A script as JSON and as the model's struct, written out independently.
struct ScriptCase {
  const char* name;
  std::string json;  // Without "mode"; the test adds it.
  GazeScript script;
};

std::vector<ScriptCase> ScriptCases() {
  std::vector<ScriptCase> cases;
  {
    GazeScript s;
    s.fps = 60;
    s.targets = {{0.0, 30.0, 0.0, 0.0}};
    cases.push_back(
        {"one_shift", R"({"fps": 60, "targets": [{"yaw_deg": 30}]})", s});
  }
  {
    // examples/scripts/npc-look-around.json, lowerCamelCase names.
    GazeScript s;
    s.fps = 60;
    s.start.head_yaw_deg = 12;
    s.start.eye_yaw_deg = 8;
    s.targets = {{0.25, -35.0, 8.0, 1.5},
                 {1.75, 10.0, -4.0, 1.0},
                 {2.1, 50.0, 3.0, 2.0}};
    cases.push_back({"look_around",
                     R"({"fps": 60, "start": {"headYawDeg": 12, "eyeYawDeg": 8},
                         "targets": [
      {"onsetS": 0.25, "yawDeg": -35, "pitchDeg": 8, "displayTimeS": 1.5},
      {"onsetS": 1.75, "yawDeg": 10, "pitchDeg": -4, "displayTimeS": 1.0},
      {"onsetS": 2.1, "yawDeg": 50, "pitchDeg": 3, "displayTimeS": 2.0}]})",
                     s});
  }
  {
    // Blinks, a fixed end, an odd frame rate and a seed past 2^53.
    GazeScript s;
    s.fps = 29.97;
    s.end_time_s = 7.3;
    s.blinks = true;
    s.seed = 18446744073709551557u;
    s.start.head_pitch_deg = -10;
    s.start.eye_pitch_deg = 5;
    s.targets = {{0.1, -80.0, 20.0, 0.0},
                 {0.9, 75.0, -30.0, 0.0},
                 {1.3, 0.0, 60.0, 0.7},
                 {4.0, -5.5, -12.25, 0.0}};
    cases.push_back({"blinks",
                     R"({"fps": 29.97, "end_time_s": 7.3, "blinks": true,
                         "seed": "18446744073709551557",
                         "start": {"head_pitch_deg": -10, "eye_pitch_deg": 5},
                         "targets": [
      {"onset_s": 0.1, "yaw_deg": -80, "pitch_deg": 20},
      {"onset_s": 0.9, "yaw_deg": 75, "pitch_deg": -30},
      {"onset_s": 1.3, "yaw_deg": 0, "pitch_deg": 60, "display_time_s": 0.7},
      {"onset_s": 4.0, "yaw_deg": -5.5, "pitch_deg": -12.25}]})",
                     s});
  }
  return cases;
}

struct ModeCase {
  const char* json;
  SynthesisMode mode;
};
constexpr ModeCase kModes[] = {
    {"SYNTHESIS_MODE_GAZE_LOCKED", SynthesisMode::kGazeLocked},
    {"SYNTHESIS_MODE_PAPER", SynthesisMode::kPaper},
    {"SYNTHESIS_MODE_NATURAL", SynthesisMode::kNatural},
};

std::string WithMode(const std::string& json, const char* mode) {
  // Every case's JSON opens with "{": the mode goes first.
  return std::string("{\"mode\": \"") + mode + "\", " + json.substr(1);
}

// headeye_clip_evaluate of [first, first + count) in chunks of `chunk`.
std::vector<headeye_frame> EvaluateInChunks(const headeye_clip* clip,
                                            uint32_t first, uint32_t count,
                                            uint32_t chunk) {
  std::vector<headeye_frame> out(count);
  for (uint32_t done = 0; done < count; done += chunk) {
    const uint32_t k = std::min(chunk, count - done);
    EXPECT_EQ(headeye_clip_evaluate(clip, first + done, k, &out[done]), 0)
        << headeye_last_error();
  }
  return out;
}

void ExpectClipMatches(const headeye_clip* c_clip, const Clip& clip,
                       const std::string& what) {
  ASSERT_EQ(headeye_clip_frame_count(c_clip), clip.frame_count()) << what;
  const uint32_t n = clip.frame_count();
  std::vector<Frame> expected(n);
  clip.Evaluate(0, absl::MakeSpan(expected));
  // Chunkings around the C API's own buffer size (128) and a start
  // mid-clip.
  for (uint32_t chunk : {n, 1u, 7u, 127u, 128u, 129u, 1000u}) {
    const std::vector<headeye_frame> got =
        EvaluateInChunks(c_clip, 0, n, chunk);
    for (uint32_t i = 0; i < n; ++i) {
      ASSERT_TRUE(SameFrame(got[i], expected[i]))
          << what << ", chunks of " << chunk;
    }
  }
  const uint32_t from = n / 3;
  const std::vector<headeye_frame> tail =
      EvaluateInChunks(c_clip, from, n - from, 50);
  for (uint32_t i = from; i < n; ++i) {
    ASSERT_TRUE(SameFrame(tail[i - from], expected[i])) << what << ", tail";
  }
}

TEST(CApiValuesTest, EqualClipEvaluateBitForBit) {
  for (const ScriptCase& c : ScriptCases()) {
    for (const ModeCase& m : kModes) {
      const std::string what = std::string(c.name) + " " + m.json;
      GazeScript script = c.script;
      script.mode = m.mode;
      absl::StatusOr<Clip> clip = Clip::Make(script);
      ASSERT_TRUE(clip.ok()) << what << ": " << clip.status();
      headeye_clip* c_clip =
          headeye_clip_from_json(WithMode(c.json, m.json).c_str(), nullptr);
      ASSERT_NE(c_clip, nullptr) << what << ": " << headeye_last_error();
      EXPECT_STREQ(headeye_last_error(), "");
      ExpectClipMatches(c_clip, *clip, what);
      headeye_clip_free(c_clip);
    }
  }
}

TEST(CApiValuesTest, ModelJsonIsTheModelTheClipUses) {
  const ScriptCase c = ScriptCases()[1];
  // The built-in model's file gives the built-in model's frames.
  const std::string paper = PaperModelJson();
  headeye_clip* with_paper =
      headeye_clip_from_json(c.json.c_str(), paper.c_str());
  ASSERT_NE(with_paper, nullptr) << headeye_last_error();
  ExpectClipMatches(with_paper, *Clip::Make(c.script), "paper.json");
  headeye_clip_free(with_paper);

  // Another model (a narrower oculomotor range and renamed) gives its own
  // frames, which differ, and a script may name it.
  const std::string narrow = absl::StrReplaceAll(
      paper, {{"\"oculomotor_range_deg\": 50", "\"oculomotor_range_deg\": 35"},
              {"\"name\": \"paper\"", "\"name\": \"narrow\""}});
  ModelTables narrow_tables = DefaultModelTables();
  narrow_tables.oculomotor_range_deg = 35;
  const std::string named =
      std::string("{\"model\": \"narrow\", ") + c.json.substr(1);
  headeye_clip* with_narrow =
      headeye_clip_from_json(named.c_str(), narrow.c_str());
  ASSERT_NE(with_narrow, nullptr) << headeye_last_error();
  absl::StatusOr<Clip> expected = Clip::Make(c.script, narrow_tables);
  ASSERT_TRUE(expected.ok()) << expected.status();
  ExpectClipMatches(with_narrow, *expected, "narrow model");
  std::vector<Frame> paper_frames(expected->frame_count());
  Clip::Make(c.script)->Evaluate(0, absl::MakeSpan(paper_frames));
  std::vector<headeye_frame> narrow_frames =
      EvaluateInChunks(with_narrow, 0, expected->frame_count(), 64);
  bool differs = false;
  for (size_t i = 0; i < paper_frames.size(); ++i) {
    differs |= narrow_frames[i].eye_yaw_deg != paper_frames[i].eye_yaw_deg;
  }
  EXPECT_TRUE(differs) << "the narrow model's frames equal the paper's";
  headeye_clip_free(with_narrow);
}

TEST(CApiValuesTest, ScriptStartFrameIsNotAnOffset) {
  // start_frame is the stream's; the C API indexes frames from 0 anyway.
  const ScriptCase c = ScriptCases()[0];
  headeye_clip* clip = headeye_clip_from_json(
      (std::string("{\"start_frame\": 10, ") + c.json.substr(1)).c_str(),
      nullptr);
  ASSERT_NE(clip, nullptr) << headeye_last_error();
  ExpectClipMatches(clip, *Clip::Make(c.script), "start_frame 10");
  headeye_clip_free(clip);
}

// ---------------------------------------------------------------------------
// Errors are per thread.

TEST(CApiThreadsTest, LastErrorIsThreadLocal) {
  std::mutex mu;
  std::condition_variable cv;
  int step = 0;
  auto wait_for = [&](int s) {
    std::unique_lock<std::mutex> lock(mu);
    cv.wait(lock, [&] { return step >= s; });
  };
  auto advance = [&](int s) {
    std::lock_guard<std::mutex> lock(mu);
    step = s;
    cv.notify_all();
  };
  std::string first_seen, first_after, second_seen;
  std::thread first([&] {
    EXPECT_EQ(headeye_clip_from_json(nullptr, nullptr), nullptr);
    first_seen = headeye_last_error();
    advance(1);
    wait_for(2);
    first_after = headeye_last_error();
  });
  std::thread second([&] {
    wait_for(1);
    EXPECT_EQ(headeye_clip_evaluate(nullptr, 0, 1, nullptr), -1);
    second_seen = headeye_last_error();
    advance(2);
  });
  first.join();
  second.join();
  EXPECT_THAT(first_seen, StartsWith("script_json: NULL"));
  EXPECT_EQ(first_after, first_seen) << "the other thread's error leaked";
  EXPECT_EQ(second_seen, "clip: NULL");
  // This thread made no failing call.
  EXPECT_STREQ(headeye_last_error(), "");
}

TEST(CApiThreadsTest, OneClipEvaluatedFromManyThreads) {
  headeye_clip* clip = headeye_clip_from_json(kGoodScript, nullptr);
  ASSERT_NE(clip, nullptr) << headeye_last_error();
  const uint32_t n = headeye_clip_frame_count(clip);
  const std::vector<headeye_frame> reference = EvaluateInChunks(clip, 0, n, n);
  std::vector<std::vector<headeye_frame>> got(4);
  std::vector<std::thread> threads;
  for (size_t t = 0; t < got.size(); ++t) {
    threads.emplace_back([&, t] {
      got[t] = EvaluateInChunks(clip, 0, n, static_cast<uint32_t>(t + 1));
    });
  }
  for (std::thread& t : threads) t.join();
  for (const std::vector<headeye_frame>& frames : got) {
    ASSERT_EQ(frames.size(), reference.size());
    EXPECT_EQ(
        std::memcmp(frames.data(), reference.data(), n * sizeof(headeye_frame)),
        0);
  }
  headeye_clip_free(clip);
}

}  // namespace
}  // namespace headeye
