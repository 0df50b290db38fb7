// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// The Node.js example client (examples/node: @grpc/grpc-js and
// @grpc/proto-loader from tools/node_modules, the .proto loaded at run time)
// against the real headeye-server on a free loopback port: its CSV is the
// model's frames exactly, written as the CLI writes numbers; its plan, its
// errors, its wait for a server that comes up late and its argument checks; and
// its number formatting against the CLI's std::to_chars over special and random
// doubles.

#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "absl/strings/numbers.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "headeye/model/frame.h"
#include "headeye/model/numbers.h"
#include "headeye/model/plan.h"
#include "nlohmann/json.hpp"
#include "tests/server/server_test_util.h"
#include "tests/support/temp_dir.h"

namespace headeye::testing {
namespace {

using ::testing::HasSubstr;
using ::testing::IsEmpty;
using ::testing::StartsWith;

constexpr char kHeader[] =
    "index,time_s,head_yaw_deg,eye_yaw_deg,gaze_yaw_deg,eye_phase,head_phase";

bool Executable(const std::string& path) {
  return !path.empty() && access(path.c_str(), X_OK) == 0;
}

// The node CMake found, or the first on PATH (node installed after the
// build was configured).
std::string NodeBinary() {
  if (Executable(HEADEYE_NODE_PATH)) return HEADEYE_NODE_PATH;
  const char* path = std::getenv("PATH");
  const std::vector<std::string> dirs =
      absl::StrSplit(path == nullptr ? "" : path, ':', absl::SkipEmpty());
  for (const std::string& dir : dirs) {
    if (Executable(dir + "/node")) return dir + "/node";
  }
  return "";
}

bool Exists(const std::string& path) { return access(path.c_str(), R_OK) == 0; }

class NodeClientTest : public SharedServerTest {
 protected:
  void SetUp() override {
    node_ = NodeBinary();
    ASSERT_FALSE(node_.empty())
        << "node is not installed (looked for '" << HEADEYE_NODE_PATH
        << "' and on PATH); scripts/setup.sh installs Node.js and npm";
    for (const char* package : {"@grpc/grpc-js", "@grpc/proto-loader"}) {
      ASSERT_TRUE(Exists(std::string(HEADEYE_NODE_MODULES) + "/" + package +
                         "/package.json"))
          << package << " is missing from " << HEADEYE_NODE_MODULES
          << "; run scripts/setup.sh (or `cd tools && npm ci`)";
    }
  }

  SubprocessResult RunClient(
      const std::vector<std::string>& args,
      const std::string& node_path = HEADEYE_NODE_MODULES) {
    std::vector<std::string> argv = {node_, HEADEYE_NODE_CLIENT};
    argv.insert(argv.end(), args.begin(), args.end());
    SubprocessOptions options;
    options.env["NODE_PATH"] = node_path;
    options.unset = {"HEADEYE_PROTO_DIR"};
    options.timeout = std::chrono::seconds(60);
    return RunSubprocess(argv, options);
  }

  // The request flags of a case, against the shared server.
  std::vector<std::string> Flags(double angle, double display_time, double fps,
                                 const std::string& mode,
                                 uint32_t start_frame) const {
    return {"--target",       server_->target(),
            "--angle",        FormatShortest(angle),
            "--display-time", FormatShortest(display_time),
            "--fps",          FormatShortest(fps),
            "--mode",         mode,
            "--start-frame",  std::to_string(start_frame)};
  }

  std::string node_;
  TempDir dir_;
};

struct StreamCase {
  double angle;
  double display_time;
  double fps;
  const char* mode_flag;
  SynthesisMode mode;
  uint32_t start_frame;
};

TEST_F(NodeClientTest, StreamsTheModelsFramesExactly) {
  const StreamCase cases[] = {
      {55, 2.0, 60, "paper", SynthesisMode::kPaper, 3},
      {55, 2.0, 60, "gaze_locked", SynthesisMode::kGazeLocked, 0},
      {-7.3, 0.75, 29.97, "gaze_locked", SynthesisMode::kGazeLocked, 0},
      {90, 0.3, 1000, "paper", SynthesisMode::kPaper, 17},
      {-33.3, 1.3, 144, "unspecified", SynthesisMode::kGazeLocked, 0},
      {0, 1.0, 30, "paper", SynthesisMode::kPaper, 0},
  };
  for (const StreamCase& c : cases) {
    SCOPED_TRACE(absl::StrFormat("X=%g T=%g fps=%g %s from %d", c.angle,
                                 c.display_time, c.fps, c.mode_flag,
                                 c.start_frame));
    const SubprocessResult result = RunClient(
        Flags(c.angle, c.display_time, c.fps, c.mode_flag, c.start_frame));
    ASSERT_TRUE(result.ok()) << result.Describe();
    GazeRequest request;
    request.angle_deg = c.angle;
    request.display_time_s = c.display_time;
    request.fps = c.fps;
    request.mode = c.mode;
    absl::StatusOr<GazePlan> plan = MakeGazePlan(request);
    ASSERT_TRUE(plan.ok()) << plan.status();
    const std::vector<std::string> lines = SplitLines(result.stdout_text);
    ASSERT_EQ(lines.size(), 1 + plan->frame_count - c.start_frame);
    EXPECT_EQ(lines[0], kHeader);
    int mismatches = 0;
    for (size_t k = 1; k < lines.size(); ++k) {
      const Frame want =
          EvaluateFrame(*plan, static_cast<uint32_t>(c.start_frame + k - 1));
      // The text the CLI writes for the same frame, cell for cell.
      const std::vector<std::string> expected = {
          std::to_string(want.index),
          FormatShortest(want.time_s),
          FormatShortest(want.head_yaw_deg),
          FormatShortest(want.eye_yaw_deg),
          FormatShortest(want.gaze_yaw_deg),
          std::string(EyePhaseName(want.eye_phase)),
          std::string(HeadPhaseName(want.head_phase))};
      const std::vector<std::string> cells = absl::StrSplit(lines[k], ',');
      if (cells != expected && ++mismatches <= 5) {
        ADD_FAILURE() << "line " << k << ": '" << lines[k] << "' but the CLI "
                      << "writes '" << absl::StrJoin(expected, ",") << "'";
      }
      // And the numbers read back to exactly the model's doubles.
      ASSERT_EQ(cells.size(), 7u) << lines[k];
      double head = 0, eye = 0, gaze = 0;
      ASSERT_TRUE(absl::SimpleAtod(cells[2], &head)) << cells[2];
      ASSERT_TRUE(absl::SimpleAtod(cells[3], &eye)) << cells[3];
      ASSERT_TRUE(absl::SimpleAtod(cells[4], &gaze)) << cells[4];
      EXPECT_EQ(head, want.head_yaw_deg);
      EXPECT_EQ(eye, want.eye_yaw_deg);
      EXPECT_EQ(gaze, want.gaze_yaw_deg);
    }
    EXPECT_EQ(mismatches, 0);
  }
}

TEST_F(NodeClientTest, PrintsThePlanAsJsonThatReadsBackExactly) {
  std::vector<std::string> flags = Flags(55, 3, 60, "paper", 0);
  flags.push_back("--plan");
  const SubprocessResult result = RunClient(flags);
  ASSERT_TRUE(result.ok()) << result.Describe();
  const nlohmann::json plan = nlohmann::json::parse(result.stdout_text);
  GazeRequest request;
  request.angle_deg = 55;
  request.display_time_s = 3;
  request.fps = 60;
  request.mode = SynthesisMode::kPaper;
  absl::StatusOr<GazePlan> want = MakeGazePlan(request);
  ASSERT_TRUE(want.ok());
  EXPECT_EQ(plan["mode"], "SYNTHESIS_MODE_PAPER");
  EXPECT_EQ(plan["display_time_clamped"], true);
  EXPECT_EQ(plan["model_display_time_s"].get<double>(), 2.0);
  EXPECT_EQ(plan["frame_count"].get<uint32_t>(), 181u);
  EXPECT_EQ(plan["end_time_s"].get<double>(), want->end_time_s);
  EXPECT_EQ(plan["head_share"].get<double>(), want->head_share);
  const std::pair<const char*, const PartPlan*> parts[] = {
      {"eye_latency", &want->eye_latency},
      {"eye_saccade", &want->eye_saccade},
      {"eye_vor", &want->eye_vor},
      {"head_latency", &want->head_latency},
      {"head_movement", &want->head_movement}};
  for (const auto& [name, part] : parts) {
    SCOPED_TRACE(name);
    const nlohmann::json& p = plan[name];
    EXPECT_EQ(p["start_s"].get<double>(), part->start_s);
    EXPECT_EQ(p["duration_s"].get<double>(), part->duration_s);
    EXPECT_EQ(p["end_s"].get<double>(), part->end_s);
    EXPECT_EQ(p["amplitude_deg"].get<double>(), part->amplitude_deg);
  }
  EXPECT_EQ(plan["eye_saccade"]["shape"]["b"].get<double>(), 0.07);
}

TEST_F(NodeClientTest, ReportsTheServersErrorWithItsCode) {
  const SubprocessResult angle =
      RunClient(Flags(120, 2.0, 60, "gaze_locked", 0));
  EXPECT_EQ(angle.exit_code, 1) << angle.Describe();
  EXPECT_THAT(angle.stderr_text,
              StartsWith("headeye_client: INVALID_ARGUMENT: angle_deg"));
  EXPECT_THAT(angle.stderr_text, HasSubstr("[-90, 90]"));
  EXPECT_THAT(angle.stdout_text, IsEmpty());

  // NaN is sent as it is, and the server names the field.
  std::vector<std::string> nan_fps = Flags(10, 2.0, 60, "paper", 0);
  nan_fps[7] = "nan";
  const SubprocessResult fps = RunClient(nan_fps);
  EXPECT_EQ(fps.exit_code, 1) << fps.Describe();
  EXPECT_THAT(fps.stderr_text,
              StartsWith("headeye_client: INVALID_ARGUMENT: fps"));

  const SubprocessResult start =
      RunClient(Flags(55, 2.0, 60, "gaze_locked", 121));
  EXPECT_EQ(start.exit_code, 1) << start.Describe();
  EXPECT_THAT(start.stderr_text,
              StartsWith("headeye_client: OUT_OF_RANGE: start_frame"));
  EXPECT_THAT(start.stderr_text, HasSubstr("N = 121"));
  EXPECT_THAT(start.stdout_text, IsEmpty());

  // Nothing listens on port 1 of the loopback address: the client waits
  // its deadline for a connection, then says so on one line.
  const SubprocessResult down =
      RunClient({"--target", "127.0.0.1:1", "--angle", "10", "--display-time",
                 "1", "--fps", "30", "--deadline", "1"});
  EXPECT_EQ(down.exit_code, 1) << down.Describe();
  EXPECT_EQ(down.stderr_text,
            "headeye_client: UNAVAILABLE: could not connect to 127.0.0.1:1 "
            "within the deadline of 1s\n");
}

// A server that comes up after the client started is waited for (within
// --deadline): the same CSV as the CLI's.
TEST_F(NodeClientTest, WaitsForAServerThatComesUpLate) {
  int port = 0;
  {
    ServerProcess probe;
    ASSERT_TRUE(probe.Start());
    port = probe.port();
  }
  const std::vector<std::string> request = {
      "--angle", "55", "--display-time", "2", "--fps", "60", "--mode", "paper"};
  std::vector<std::string> argv = {node_, HEADEYE_NODE_CLIENT, "--target",
                                   "127.0.0.1:" + std::to_string(port)};
  argv.insert(argv.end(), request.begin(), request.end());
  SubprocessOptions options;
  options.env["NODE_PATH"] = HEADEYE_NODE_MODULES;
  options.unset = {"HEADEYE_PROTO_DIR"};
  Subprocess client;
  ASSERT_TRUE(client.Start(argv, options)) << client.spawn_error();
  std::this_thread::sleep_for(std::chrono::milliseconds(1000));
  ServerProcess late;
  ASSERT_TRUE(late.Start({}, port));
  const SubprocessResult result = client.Wait(std::chrono::seconds(30));
  ASSERT_TRUE(result.ok()) << result.Describe();
  std::vector<std::string> local = {"synth", "--local"};
  local.insert(local.end(), request.begin(), request.end());
  const SubprocessResult cli = RunHeadeye(local);
  ASSERT_TRUE(cli.ok()) << cli.Describe();
  EXPECT_TRUE(result.stdout_text == cli.stdout_text)
      << "the Node client's CSV differs from the CLI's";
}

TEST_F(NodeClientTest, RejectsBadArgumentsWithExitStatusTwo) {
  const std::string target = server_->target();
  const std::vector<std::vector<std::string>> cases = {
      {"--target", target, "--display-time", "2", "--fps", "60"},
      {"--target", target, "--angle", "ten", "--display-time", "2", "--fps",
       "60"},
      {"--target", target, "--angle", "10", "--display-time", "2", "--fps",
       "60", "--mode", "natural-ish"},
      {"--target", target, "--angle", "10", "--display-time", "2", "--fps",
       "60", "--start-frame", "-1"},
      {"--target", target, "--angle", "10", "--display-time", "2", "--fps",
       "60", "--deadline", "0"},
      {"--target", target, "--angle", "10", "--display-time", "2", "--fps",
       "60", "--frobnicate"},
      {"--target", target, "--angle"},
      // TLS: a certificate without its key, a client certificate without
      // a CA, a CA file that cannot be read.
      {"--target", target, "--angle", "10", "--display-time", "2", "--fps",
       "60", "--tls-ca", "/dev/null", "--tls-cert", "/dev/null"},
      {"--target", target, "--angle", "10", "--display-time", "2", "--fps",
       "60", "--tls-cert", "/dev/null", "--tls-key", "/dev/null"},
      {"--target", target, "--angle", "10", "--display-time", "2", "--fps",
       "60", "--tls-ca", "/nonexistent/ca.pem"},
      // Scripts: a missing file, not JSON, an unknown field, a wrong type,
      // an unknown enum name, and --plan with a script.
      {"--target", target, "--script", "/nonexistent/script.json"},
      {"--target", target, "--script", dir_.File("not_json.json")},
      {"--target", target, "--script", dir_.File("unknown_field.json")},
      {"--target", target, "--script", dir_.File("wrong_type.json")},
      {"--target", target, "--script", dir_.File("unknown_mode.json")},
      {"--target", target, "--script", dir_.File("good.json"), "--plan"},
  };
  std::ofstream(dir_.File("not_json.json")) << "{targets: [";
  std::ofstream(dir_.File("unknown_field.json"))
      << R"({"targets": [{"onsetS": 0, "yawDeg": 10, "rollDeg": 3}]})";
  std::ofstream(dir_.File("wrong_type.json"))
      << R"({"targets": [{"onsetS": 0, "yawDeg": "left"}], "fps": 60})";
  std::ofstream(dir_.File("unknown_mode.json"))
      << R"({"targets": [{"yawDeg": 10}], "fps": 60, "mode": "LOOSE"})";
  std::ofstream(dir_.File("good.json"))
      << R"({"targets": [{"yawDeg": 10}], "fps": 60})";
  for (const std::vector<std::string>& args : cases) {
    const SubprocessResult r = RunClient(args);
    EXPECT_EQ(r.exit_code, 2)
        << absl::StrJoin(args, " ") << ": " << r.Describe();
    EXPECT_THAT(r.stderr_text, StartsWith("headeye_client: "));
    EXPECT_THAT(r.stdout_text, IsEmpty());
  }
}

TEST_F(NodeClientTest, MissingPackagesFailWithAClearMessage) {
  TempDir empty;
  const SubprocessResult r =
      RunClient(Flags(55, 2.0, 60, "paper", 0), empty.path());
  EXPECT_EQ(r.exit_code, 1) << r.Describe();
  EXPECT_THAT(r.stderr_text, StartsWith("headeye_client: cannot load "
                                        "@grpc/grpc-js"));
  EXPECT_THAT(r.stderr_text, HasSubstr("npm ci"));
  EXPECT_THAT(r.stdout_text, IsEmpty());
}

// formatShortest against the CLI's AppendShortest (std::to_chars), bit
// pattern by bit pattern: the layouts where JavaScript's own String()
// differs (exponents, integers, the fixed/scientific switch), the extremes,
// and random doubles over all magnitudes and over the service's ranges.
TEST_F(NodeClientTest, FormatsNumbersExactlyAsTheCli) {
  std::vector<double> values = {0.0,
                                -0.0,
                                55,
                                -33.46,
                                0.1,
                                1e-5,
                                1.5e-7,
                                0.0001,
                                0.001,
                                0.00012,
                                1000,
                                100000,
                                120000,
                                123456,
                                1234567,
                                1e15,
                                1e16,
                                1e21,
                                1e22,
                                1e23,
                                9007199254740993.0,
                                12345678901234567.0,
                                123456789012345680000.0,
                                std::ldexp(1.0, 60),
                                std::numeric_limits<double>::denorm_min(),
                                std::numeric_limits<double>::min(),
                                std::numeric_limits<double>::max(),
                                -std::numeric_limits<double>::max(),
                                1.0 / 3,
                                2.0 / 3,
                                54.12,
                                20.66,
                                std::numeric_limits<double>::quiet_NaN(),
                                std::numeric_limits<double>::infinity(),
                                -std::numeric_limits<double>::infinity()};
  std::mt19937_64 bits(20261212);
  std::uniform_real_distribution<double> angle(-90, 90);
  std::uniform_int_distribution<int> exponent(-30, 30);
  for (int i = 0; i < 20000; ++i) {
    uint64_t raw = bits();
    double any;
    std::memcpy(&any, &raw, sizeof any);
    values.push_back(any);
    values.push_back(angle(bits));
    values.push_back(angle(bits) * std::pow(10.0, exponent(bits)));
    values.push_back(static_cast<double>(i) / 29.97);
  }
  std::string input;
  for (double v : values) {
    uint64_t raw;
    std::memcpy(&raw, &v, sizeof raw);
    input += absl::StrFormat("%016x\n", raw);
  }
  SubprocessOptions options;
  options.stdin_data = input;
  const SubprocessResult r = RunSubprocess(
      {node_, HEADEYE_SHORTEST_HARNESS, HEADEYE_SHORTEST_MODULE}, options);
  ASSERT_TRUE(r.ok()) << r.Describe();
  const std::vector<std::string> lines = SplitLines(r.stdout_text);
  ASSERT_EQ(lines.size(), values.size());
  int mismatches = 0;
  for (size_t i = 0; i < values.size(); ++i) {
    const std::string want = FormatShortest(values[i]);
    if (lines[i] != want && ++mismatches <= 10) {
      ADD_FAILURE() << absl::StrFormat("%a", values[i]) << ": node '"
                    << lines[i] << "', CLI '" << want << "'";
    }
  }
  EXPECT_EQ(mismatches, 0) << "of " << values.size();
}

}  // namespace
}  // namespace headeye::testing
