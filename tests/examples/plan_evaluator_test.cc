// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// The reference plan evaluator (examples/engine) against the model library.
// Plans travel the way an engine receives them: the library's plan, as the
// server sends it (headeye.v1 GazePlan), printed as proto3 JSON and read
// back with a generic JSON parser into the evaluator's structs; then every
// frame, every part boundary (and the double just before it) and points
// between frames are compared with EvaluateAt / EvaluateFrame, in both
// modes, over a sweep of angles, display times and frame rates.

#include "plan_evaluator.h"

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

#include "google/protobuf/util/json_util.h"
#include "gtest/gtest.h"
#include "headeye/model/frame.h"
#include "headeye/model/plan.h"
#include "headeye/model/request.h"
#include "headeye/v1/headeye.pb.h"
#include "nlohmann/json.hpp"
#include "proto/wire.h"
#include "tests/support/tolerance.h"

namespace headeye::testing {
namespace {

using nlohmann::json;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// A proto3 JSON field by its lowerCamelCase name or its .proto name (a
// proto3 JSON parser accepts both); absent means the default, 0.
const json* Field(const json& object, const char* camel, const char* snake) {
  if (auto it = object.find(camel); it != object.end()) return &*it;
  if (auto it = object.find(snake); it != object.end()) return &*it;
  return nullptr;
}
double Number(const json& object, const char* camel, const char* snake) {
  const json* value = Field(object, camel, snake);
  return value == nullptr ? 0.0 : value->get<double>();
}

engine::Part PartFromJson(const json& plan, const char* camel,
                          const char* snake) {
  engine::Part part;
  const json* object = Field(plan, camel, snake);
  if (object == nullptr) return part;  // Every field 0.
  part.start_s = Number(*object, "startS", "start_s");
  part.duration_s = Number(*object, "durationS", "duration_s");
  part.end_s = Number(*object, "endS", "end_s");
  part.amplitude_deg = Number(*object, "amplitudeDeg", "amplitude_deg");
  if (const json* shape = Field(*object, "shape", "shape")) {
    part.shape.a = Number(*shape, "a", "a");
    part.shape.b = Number(*shape, "b", "b");
  }
  return part;
}

// What an engine does with the body of a Plan response printed as JSON.
::testing::AssertionResult PlanFromJson(const std::string& text,
                                        engine::Plan* plan) {
  const json object = json::parse(text);
  const json* mode = Field(object, "mode", "mode");
  if (mode == nullptr || !mode->is_string() ||
      !engine::PlanModeFromName(mode->get<std::string>(), &plan->mode)) {
    return ::testing::AssertionFailure() << "no usable mode in " << text;
  }
  plan->fps = Number(object, "fps", "fps");
  plan->frame_count = static_cast<uint32_t>(
      Field(object, "frameCount", "frame_count")->get<uint64_t>());
  plan->end_time_s = Number(object, "endTimeS", "end_time_s");
  plan->eye_latency = PartFromJson(object, "eyeLatency", "eye_latency");
  plan->eye_saccade = PartFromJson(object, "eyeSaccade", "eye_saccade");
  plan->eye_vor = PartFromJson(object, "eyeVor", "eye_vor");
  plan->head_latency = PartFromJson(object, "headLatency", "head_latency");
  plan->head_movement = PartFromJson(object, "headMovement", "head_movement");
  plan->head_share = Number(object, "headShare", "head_share");
  plan->oculomotor_range_deg =
      Number(object, "oculomotorRangeDeg", "oculomotor_range_deg");
  return ::testing::AssertionSuccess();
}

// The library's plan for `request`, through the wire and JSON.
::testing::AssertionResult EnginePlanOf(const GazePlan& model_plan,
                                        bool proto_names, engine::Plan* plan) {
  v1::GazePlan proto;
  wire::PlanToProto(model_plan, &proto);
  google::protobuf::util::JsonPrintOptions options;
  options.preserve_proto_field_names = proto_names;
  std::string text;
  if (!google::protobuf::util::MessageToJsonString(proto, &text, options)
           .ok()) {
    return ::testing::AssertionFailure() << "cannot print the plan as JSON";
  }
  return PlanFromJson(text, plan);
}

EyePhase ModelEyePhase(engine::EyePhase phase) {
  switch (phase) {
    case engine::EyePhase::kLatency:
      return EyePhase::kLatency;
    case engine::EyePhase::kSaccade:
      return EyePhase::kSaccade;
    case engine::EyePhase::kVor:
      return EyePhase::kVor;
    case engine::EyePhase::kFixation:
      return EyePhase::kFixation;
  }
  return EyePhase::kLatency;
}
HeadPhase ModelHeadPhase(engine::HeadPhase phase) {
  switch (phase) {
    case engine::HeadPhase::kLatency:
      return HeadPhase::kLatency;
    case engine::HeadPhase::kMovement:
      return HeadPhase::kMovement;
    case engine::HeadPhase::kHold:
      return HeadPhase::kHold;
  }
  return HeadPhase::kLatency;
}

// The evaluator's pose as a library Frame, so FramesNear can compare them.
Frame AsFrame(const engine::Pose& pose, uint32_t index, double time_s) {
  Frame f;
  f.index = index;
  f.time_s = time_s;
  f.head_yaw_deg = pose.head_yaw_deg;
  f.eye_yaw_deg = pose.eye_yaw_deg;
  f.gaze_yaw_deg = pose.gaze_yaw_deg;
  f.eye_phase = ModelEyePhase(pose.eye_phase);
  f.head_phase = ModelHeadPhase(pose.head_phase);
  return f;
}

// A plan that passes CheckPlan, written by hand: the figure-9 case in
// PAPER (model-spec section 4, worked example), amplitudes and times from
// the spec's numbers rather than the library.
engine::Plan Figure9PaperPlan() {
  engine::Plan plan;
  plan.mode = engine::PlanMode::kPaper;
  plan.fps = 30;
  plan.frame_count = 61;
  plan.end_time_s = 2.0;
  const double t_e2 = 14.32 / 30, t_e3 = t_e2 + 10.38 / 30,
               t_e4 = t_e3 + 20.55 / 30;
  const double t_h2 = 21.70 / 30, t_h3 = t_h2 + 23.08 / 30;
  plan.eye_latency = {0, t_e2, t_e2, 0, {}};
  plan.eye_saccade = {t_e2, 10.38 / 30, t_e3, 40.38, {1.21, 0.07}};
  plan.eye_vor = {t_e3, 20.55 / 30, t_e4, -19.72, {0.01, 0.39}};
  plan.head_latency = {0, t_h2, t_h2, 0, {}};
  plan.head_movement = {t_h2, 23.08 / 30, t_h3, 33.46, {-0.19, 1.08}};
  plan.head_share = 33.46 / 54.12;
  plan.oculomotor_range_deg = 50;
  return plan;
}

// --- Invalid input first. ---

TEST(PlanEvaluatorTest, ModesOutsideThePlansEvaluableOnesAreRefused) {
  engine::PlanMode mode = engine::PlanMode::kPaper;
  EXPECT_TRUE(engine::PlanModeFromName("SYNTHESIS_MODE_GAZE_LOCKED", &mode));
  EXPECT_EQ(mode, engine::PlanMode::kGazeLocked);
  EXPECT_TRUE(engine::PlanModeFromName("SYNTHESIS_MODE_PAPER", &mode));
  EXPECT_EQ(mode, engine::PlanMode::kPaper);
  for (const char* name :
       {"", "PAPER", "GAZE_LOCKED", "synthesis_mode_paper",
        "SYNTHESIS_MODE_UNSPECIFIED", "SYNTHESIS_MODE_NATURAL"}) {
    mode = engine::PlanMode::kPaper;
    EXPECT_FALSE(engine::PlanModeFromName(name, &mode)) << name;
    EXPECT_EQ(mode, engine::PlanMode::kPaper) << name;
  }
  EXPECT_TRUE(engine::PlanModeFromNumber(1, &mode));
  EXPECT_EQ(mode, engine::PlanMode::kGazeLocked);
  EXPECT_TRUE(engine::PlanModeFromNumber(2, &mode));
  EXPECT_EQ(mode, engine::PlanMode::kPaper);
  for (int number : {0, 3, -1, 4}) {
    EXPECT_FALSE(engine::PlanModeFromNumber(number, &mode)) << number;
    EXPECT_EQ(mode, engine::PlanMode::kPaper) << number;
  }
}

// The evaluator's mode is its own type: neither the model's SynthesisMode
// nor an int converts to it unseen, and its values are the wire's numbers.
static_assert(!std::is_convertible_v<SynthesisMode, engine::PlanMode>);
static_assert(!std::is_convertible_v<engine::PlanMode, SynthesisMode>);
static_assert(!std::is_convertible_v<int, engine::PlanMode>);
static_assert(static_cast<int>(engine::PlanMode::kGazeLocked) ==
              v1::SYNTHESIS_MODE_GAZE_LOCKED);
static_assert(static_cast<int>(engine::PlanMode::kPaper) ==
              v1::SYNTHESIS_MODE_PAPER);

TEST(PlanEvaluatorTest, CheckPlanNamesTheBadFieldAndItsRange) {
  ASSERT_EQ(engine::CheckPlan(Figure9PaperPlan()), "");
  struct Case {
    const char* what;
    void (*spoil)(engine::Plan*);
    const char* message_starts;
  };
  const Case cases[] = {
      {"fps 0", [](engine::Plan* p) { p->fps = 0; }, "fps must be"},
      {"fps NaN", [](engine::Plan* p) { p->fps = kNaN; }, "fps must be"},
      {"fps inf", [](engine::Plan* p) { p->fps = kInf; }, "fps must be"},
      {"no frames", [](engine::Plan* p) { p->frame_count = 0; },
       "frame_count must be"},
      {"end time 0", [](engine::Plan* p) { p->end_time_s = 0; },
       "end_time_s must be"},
      {"negative start", [](engine::Plan* p) { p->head_movement.start_s = -1; },
       "head_movement.start_s must be"},
      {"negative duration",
       [](engine::Plan* p) { p->eye_saccade.duration_s = -0.1; },
       "eye_saccade.duration_s must be"},
      {"end before start", [](engine::Plan* p) { p->eye_vor.end_s = 0.1; },
       "eye_vor.end_s must be"},
      {"empty part with an end",
       [](engine::Plan* p) { p->eye_latency.duration_s = 0; },
       "eye_latency.end_s must equal start_s"},
      {"NaN amplitude",
       [](engine::Plan* p) { p->head_movement.amplitude_deg = kNaN; },
       "head_movement.amplitude_deg must be"},
      {"b 0", [](engine::Plan* p) { p->eye_saccade.shape.b = 0; },
       "eye_saccade.shape.b must be a finite number > 0; got 0"},
      {"b negative", [](engine::Plan* p) { p->eye_vor.shape.b = -1; },
       "eye_vor.shape.b must be"},
      {"a inf", [](engine::Plan* p) { p->head_movement.shape.a = kInf; },
       "head_movement.shape.a must be"},
      {"VOR before the saccade ends",
       [](engine::Plan* p) { p->eye_vor.start_s = p->eye_saccade.start_s; },
       "eye_vor.start_s must be >= eye_saccade.end_s"},
      {"head share above 1", [](engine::Plan* p) { p->head_share = 1.5; },
       "head_share must be"},
      {"OMR 0 in GAZE_LOCKED",
       [](engine::Plan* p) {
         p->mode = engine::PlanMode::kGazeLocked;
         p->oculomotor_range_deg = 0;
       },
       "oculomotor_range_deg must be"},
  };
  for (const Case& c : cases) {
    engine::Plan plan = Figure9PaperPlan();
    c.spoil(&plan);
    const std::string why = engine::CheckPlan(plan);
    EXPECT_EQ(why.rfind(c.message_starts, 0), 0u)
        << c.what << ": got '" << why << "'";
  }
  // PAPER does not use the OMR.
  engine::Plan paper = Figure9PaperPlan();
  paper.oculomotor_range_deg = 0;
  EXPECT_EQ(engine::CheckPlan(paper), "");
}

// --- Values worked out from the spec. ---

TEST(PlanEvaluatorTest, Figure9PaperValuesFromTheSpec) {
  const engine::Plan plan = Figure9PaperPlan();
  // Before anything moves.
  engine::Pose pose = engine::Evaluate(plan, 0.0);
  EXPECT_EQ(pose.head_yaw_deg, 0.0);
  EXPECT_EQ(pose.eye_yaw_deg, 0.0);
  EXPECT_EQ(pose.eye_phase, engine::EyePhase::kLatency);
  EXPECT_EQ(pose.head_phase, engine::HeadPhase::kLatency);
  // The end values of section 4: eye 40.38 - 19.72, head 33.46, gaze 54.12.
  pose = engine::EvaluateFrame(plan, 60);
  EXPECT_TRUE(Near(pose.eye_yaw_deg, 20.66, 1e-12));
  EXPECT_TRUE(Near(pose.head_yaw_deg, 33.46, 1e-12));
  EXPECT_TRUE(Near(pose.gaze_yaw_deg, 54.12, 1e-12));
  EXPECT_EQ(pose.eye_phase, engine::EyePhase::kFixation);
  EXPECT_EQ(pose.head_phase, engine::HeadPhase::kHold);
  // Phase boundaries (D7: a boundary belongs to the later part).
  const double t_e3 = plan.eye_saccade.end_s;
  EXPECT_EQ(engine::Evaluate(plan, plan.eye_saccade.start_s).eye_phase,
            engine::EyePhase::kSaccade);
  EXPECT_EQ(engine::Evaluate(plan, std::nextafter(t_e3, 0.0)).eye_phase,
            engine::EyePhase::kSaccade);
  EXPECT_EQ(engine::Evaluate(plan, t_e3).eye_phase, engine::EyePhase::kVor);
  EXPECT_EQ(engine::Evaluate(plan, plan.eye_vor.end_s).eye_phase,
            engine::EyePhase::kFixation);
  EXPECT_EQ(engine::Evaluate(plan, plan.head_movement.start_s).head_phase,
            engine::HeadPhase::kMovement);
  EXPECT_EQ(engine::Evaluate(plan, plan.head_movement.end_s).head_phase,
            engine::HeadPhase::kHold);
  // The saccade has landed at t_E3: the eye is at theta^E_2 and its return
  // has not begun. Halfway through the head movement, g(0.5) of D4 with
  // a = -0.19, b = 1.08: e^(0.095) * (sqrt(2) / 2)^1.08.
  EXPECT_TRUE(Near(engine::Evaluate(plan, t_e3).eye_yaw_deg, 40.38, 1e-12));
  const double mid =
      plan.head_movement.start_s + plan.head_movement.duration_s / 2;
  EXPECT_TRUE(Near(engine::Evaluate(plan, mid).head_yaw_deg,
                   33.46 * std::exp(0.095) * std::pow(std::sqrt(0.5), 1.08),
                   1e-12));
}

TEST(PlanEvaluatorTest, GazeLockedHoldsTheGazeAndTheEyeRange) {
  // The figure-9 timing in GAZE_LOCKED (section 5), by hand: the desired
  // gaze runs to 55 along the saccade, the head to r * 55.
  engine::Plan plan = Figure9PaperPlan();
  plan.mode = engine::PlanMode::kGazeLocked;
  plan.eye_saccade.amplitude_deg = 55;
  plan.head_movement.amplitude_deg = plan.head_share * 55;
  plan.eye_vor.end_s = plan.head_movement.end_s;  // max(t_E3, t_H3) = t_H3.
  plan.eye_vor.duration_s = plan.eye_vor.end_s - plan.eye_vor.start_s;
  ASSERT_EQ(engine::CheckPlan(plan), "");
  for (uint32_t i = 0; i < plan.frame_count; ++i) {
    const engine::Pose pose = engine::EvaluateFrame(plan, i);
    EXPECT_LE(std::fabs(pose.eye_yaw_deg), 50.0) << i;
    if (i / plan.fps >= plan.eye_saccade.end_s) {
      EXPECT_TRUE(Near(pose.gaze_yaw_deg, 55.0, kLockDeg)) << i;
    }
  }
  EXPECT_TRUE(Near(engine::EvaluateFrame(plan, 60).head_yaw_deg,
                   55 * 33.46 / 54.12, 1e-12));
  // A range smaller than the saccade: the eye waits at the limit.
  plan.oculomotor_range_deg = 10;
  const engine::Pose held = engine::Evaluate(plan, plan.eye_saccade.end_s);
  EXPECT_EQ(held.eye_yaw_deg, 10.0);
  EXPECT_TRUE(Near(held.gaze_yaw_deg, held.head_yaw_deg + 10.0, 1e-12));
  EXPECT_EQ(held.eye_phase, engine::EyePhase::kVor);
}

// --- The sweep against the model library. ---

struct SweepCounts {
  int plans = 0;
  long samples = 0;
  long failures = 0;
};

void CompareOnePlan(const GazeRequest& request, bool proto_names,
                    SweepCounts* counts) {
  absl::StatusOr<GazePlan> model_plan = MakeGazePlan(request);
  ASSERT_TRUE(model_plan.ok()) << model_plan.status();
  engine::Plan plan;
  ASSERT_TRUE(EnginePlanOf(*model_plan, proto_names, &plan));
  ASSERT_EQ(engine::CheckPlan(plan), "");
  ASSERT_EQ(plan.frame_count, model_plan->frame_count);
  ++counts->plans;
  const std::string what = "X=" + std::to_string(request.angle_deg) +
                           " T=" + std::to_string(request.display_time_s) +
                           " fps=" + std::to_string(request.fps) + " " +
                           std::string(SynthesisModeName(request.mode));
  auto compare = [&](const Frame& want, const Frame& got) {
    ++counts->samples;
    ::testing::AssertionResult same = FramesNear(got, want, kLockDeg);
    if (!same && ++counts->failures <= 20) {
      ADD_FAILURE() << what << " t=" << want.time_s << ": " << same.message();
    }
  };
  // Every frame, by index.
  for (uint32_t i = 0; i < plan.frame_count; ++i) {
    compare(EvaluateFrame(*model_plan, i),
            AsFrame(engine::EvaluateFrame(plan, i), i, i / request.fps));
  }
  // Every boundary, the double just before it, and a point in between
  // frames, through EvaluateAt (time only; index 0).
  std::vector<double> times = {-1.0, 0.0, model_plan->end_time_s,
                               model_plan->end_time_s + 10};
  for (const PartPlan* part :
       {&model_plan->eye_latency, &model_plan->eye_saccade,
        &model_plan->eye_vor, &model_plan->head_latency,
        &model_plan->head_movement}) {
    for (double t : {part->start_s, part->end_s,
                     part->start_s + 0.37 * part->duration_s}) {
      times.push_back(t);
      times.push_back(std::nextafter(t, -kInf));
    }
  }
  for (double t : times) {
    compare(EvaluateAt(*model_plan, t),
            AsFrame(engine::Evaluate(plan, t), 0, t));
  }
}

TEST(PlanEvaluatorTest, EqualsTheModelLibraryOverASweep) {
  std::vector<double> angles = {0.0, 1e-6, -1e-6, 0.5, -0.5, 33.3, -47.25};
  for (double x = -90; x <= 90; x += 7.5) angles.push_back(x);
  const double display_times[] = {0.1,  0.5, 0.6, 0.75, 1.0,
                                  1.25, 1.5, 1.9, 2.0,  3.0};
  const double frame_rates[] = {24, 29.97, 30, 60, 144, 1000};
  SweepCounts counts;
  bool proto_names = false;
  for (SynthesisMode mode :
       {SynthesisMode::kPaper, SynthesisMode::kGazeLocked}) {
    for (double x : angles) {
      for (double t : display_times) {
        for (double fps : frame_rates) {
          GazeRequest request;
          request.angle_deg = x;
          request.display_time_s = t;
          request.fps = fps;
          request.mode = mode;
          // Both JSON spellings of the field names, alternately.
          proto_names = !proto_names;
          CompareOnePlan(request, proto_names, &counts);
          if (::testing::Test::HasFatalFailure()) return;
        }
      }
    }
  }
  EXPECT_EQ(counts.failures, 0) << "of " << counts.samples << " samples";
  // The sweep really ran: 2 modes x 32 angles x 10 display times x 6 rates.
  EXPECT_EQ(counts.plans, 2 * 32 * 10 * 6);
  EXPECT_GT(counts.samples, 1000000);
}

}  // namespace
}  // namespace headeye::testing
