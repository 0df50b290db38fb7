// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// End to end: the built `headeye` binary (HEADEYE_CLI_PATH), run as a
// separate process with `synth --local`. Its CSV and JSONL parse back to
// exactly the library's frames (shortest round-trip numbers, compared with
// ==); --out writes the file and nothing else; bad input exits 2 with one
// stderr line naming the flag and its range; --help documents every flag.

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "headeye/model/frame.h"
#include "headeye/model/numbers.h"
#include "headeye/model/plan.h"
#include "headeye/model/request.h"
#include "tests/support/programs.h"
#include "tests/support/subprocess.h"
#include "tests/support/temp_dir.h"

namespace headeye {
namespace {

using ::headeye::testing::RunHeadeye;
using ::headeye::testing::SplitLines;
using ::headeye::testing::SubprocessResult;
using ::testing::HasSubstr;

// The CSV header of the frame format, written out here rather than taken
// from the export library, so a change to it fails this test.
constexpr char kHeader[] =
    "index,time_s,head_yaw_deg,eye_yaw_deg,gaze_yaw_deg,eye_phase,head_phase";

struct CliRequest {
  double angle, display_time, fps;
  SynthesisMode mode;
};

std::string ModeFlag(SynthesisMode mode) {
  return mode == SynthesisMode::kPaper ? "paper" : "gaze_locked";
}

// The synth arguments for `r`; numbers in shortest round-trip form, so the
// binary parses exactly the doubles the test evaluates.
std::vector<std::string> SynthArgs(const CliRequest& r) {
  return {"synth",
          "--local",
          "--angle=" + FormatShortest(r.angle),
          "--display-time=" + FormatShortest(r.display_time),
          "--fps=" + FormatShortest(r.fps),
          "--mode=" + ModeFlag(r.mode)};
}

std::vector<Frame> LibraryFrames(const CliRequest& r) {
  GazeRequest request;
  request.angle_deg = r.angle;
  request.display_time_s = r.display_time;
  request.fps = r.fps;
  request.mode = r.mode;
  absl::StatusOr<GazePlan> plan = MakeGazePlan(request);
  EXPECT_TRUE(plan.ok()) << plan.status();
  std::vector<Frame> frames;
  if (!plan.ok()) return frames;
  for (uint32_t i = 0; i < plan->frame_count; ++i) {
    frames.push_back(EvaluateFrame(*plan, i));
  }
  return frames;
}

// A double written by the CLI: the whole field must parse.
::testing::AssertionResult ParseDouble(const std::string& text, double* out) {
  if (text.empty()) return ::testing::AssertionFailure() << "empty number";
  char* end = nullptr;
  *out = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size()) {
    return ::testing::AssertionFailure() << "not a number: '" << text << "'";
  }
  return ::testing::AssertionSuccess();
}

std::vector<std::string> SplitCommas(const std::string& line) {
  std::vector<std::string> fields;
  size_t begin = 0;
  for (;;) {
    const size_t comma = line.find(',', begin);
    fields.push_back(line.substr(begin, comma - begin));
    if (comma == std::string::npos) return fields;
    begin = comma + 1;
  }
}

// Checks that the CSV text is the header and then exactly `expected`, every
// number equal to the bit.
void ExpectCsvEquals(const std::string& csv,
                     const std::vector<Frame>& expected) {
  const std::vector<std::string> lines = SplitLines(csv);
  ASSERT_FALSE(lines.empty());
  ASSERT_FALSE(csv.empty());
  EXPECT_EQ(csv.back(), '\n');
  EXPECT_EQ(lines[0], kHeader);
  ASSERT_EQ(lines.size(), expected.size() + 1);
  for (size_t k = 0; k < expected.size(); ++k) {
    const Frame& e = expected[k];
    const std::vector<std::string> f = SplitCommas(lines[k + 1]);
    ASSERT_EQ(f.size(), 7u) << lines[k + 1];
    EXPECT_EQ(f[0], std::to_string(e.index));
    double time = 0, head = 0, eye = 0, gaze = 0;
    ASSERT_TRUE(ParseDouble(f[1], &time));
    ASSERT_TRUE(ParseDouble(f[2], &head));
    ASSERT_TRUE(ParseDouble(f[3], &eye));
    ASSERT_TRUE(ParseDouble(f[4], &gaze));
    ASSERT_EQ(time, e.time_s) << lines[k + 1];
    ASSERT_EQ(head, e.head_yaw_deg) << lines[k + 1];
    ASSERT_EQ(eye, e.eye_yaw_deg) << lines[k + 1];
    ASSERT_EQ(gaze, e.gaze_yaw_deg) << lines[k + 1];
    ASSERT_EQ(f[5], EyePhaseName(e.eye_phase)) << lines[k + 1];
    ASSERT_EQ(f[6], HeadPhaseName(e.head_phase)) << lines[k + 1];
  }
}

// The value of "key" in one flat JSON object line, as text.
::testing::AssertionResult JsonField(const std::string& line,
                                     const std::string& key,
                                     std::string* value) {
  const std::string quoted = "\"" + key + "\":";
  const size_t at = line.find(quoted);
  if (at == std::string::npos) {
    return ::testing::AssertionFailure() << "no " << key << " in " << line;
  }
  const size_t begin = at + quoted.size();
  size_t end = line.find_first_of(",}", begin);
  if (end == std::string::npos) end = line.size();
  *value = line.substr(begin, end - begin);
  return ::testing::AssertionSuccess();
}

void ExpectJsonlEquals(const std::string& jsonl,
                       const std::vector<Frame>& expected) {
  const std::vector<std::string> lines = SplitLines(jsonl);
  ASSERT_EQ(lines.size(), expected.size());
  for (size_t k = 0; k < expected.size(); ++k) {
    const std::string& line = lines[k];
    const Frame& e = expected[k];
    ASSERT_TRUE(line.size() > 2 && line.front() == '{' && line.back() == '}')
        << line;
    std::string v;
    ASSERT_TRUE(JsonField(line, "index", &v));
    EXPECT_EQ(v, std::to_string(e.index));
    const std::pair<const char*, double> numbers[] = {
        {"time_s", e.time_s},
        {"head_yaw_deg", e.head_yaw_deg},
        {"eye_yaw_deg", e.eye_yaw_deg},
        {"gaze_yaw_deg", e.gaze_yaw_deg}};
    for (const auto& [key, want] : numbers) {
      ASSERT_TRUE(JsonField(line, key, &v));
      double got = 0;
      ASSERT_TRUE(ParseDouble(v, &got)) << key;
      ASSERT_EQ(got, want) << key << " in " << line;
    }
    ASSERT_TRUE(JsonField(line, "eye_phase", &v));
    EXPECT_EQ(v, "\"" + std::string(EyePhaseName(e.eye_phase)) + "\"");
    ASSERT_TRUE(JsonField(line, "head_phase", &v));
    EXPECT_EQ(v, "\"" + std::string(HeadPhaseName(e.head_phase)) + "\"");
  }
}

const CliRequest kRequests[] = {
    {55, 2.0, 30, SynthesisMode::kPaper},  // Figure 9.
    {55, 2.0, 30, SynthesisMode::kGazeLocked},
    {-55, 2.0, 60, SynthesisMode::kGazeLocked},
    {0, 1.0, 24, SynthesisMode::kPaper},
    {90, 0.5, 1000, SynthesisMode::kGazeLocked},
    {-90, 0.2, 120, SynthesisMode::kPaper},
    {12.345, 3.7, 29.97, SynthesisMode::kGazeLocked},
    {-0.1, 1.3, 60, SynthesisMode::kPaper},
};

TEST(CliSynthTest, CsvParsesBackToTheLibrarysFrames) {
  for (const CliRequest& r : kRequests) {
    SCOPED_TRACE(FormatShortest(r.angle) + " deg, " +
                 FormatShortest(r.display_time) + " s, " +
                 FormatShortest(r.fps) + " fps, " + ModeFlag(r.mode));
    const SubprocessResult run = RunHeadeye(SynthArgs(r));
    ASSERT_EQ(run.exit_code, 0) << run.Describe();
    EXPECT_EQ(run.stderr_text, "");
    ExpectCsvEquals(run.stdout_text, LibraryFrames(r));
  }
}

TEST(CliSynthTest, JsonlParsesBackToTheLibrarysFrames) {
  for (const CliRequest& r : kRequests) {
    SCOPED_TRACE(FormatShortest(r.angle) + " deg, " + ModeFlag(r.mode));
    std::vector<std::string> args = SynthArgs(r);
    args.push_back("--format=jsonl");
    const SubprocessResult run = RunHeadeye(args);
    ASSERT_EQ(run.exit_code, 0) << run.Describe();
    EXPECT_EQ(run.stderr_text, "");
    ExpectJsonlEquals(run.stdout_text, LibraryFrames(r));
  }
}

TEST(CliSynthTest, DefaultModeIsGazeLockedAndFlagsTakeSpaces) {
  // "--angle 55" (separate value) and no --mode: GAZE_LOCKED.
  const SubprocessResult run =
      RunHeadeye({"synth", "--local", "--angle", "55", "--display-time", "2",
                  "--fps", "30"});
  ASSERT_EQ(run.exit_code, 0) << run.Describe();
  ExpectCsvEquals(run.stdout_text,
                  LibraryFrames({55, 2.0, 30, SynthesisMode::kGazeLocked}));
  // The mode is case-insensitive.
  const SubprocessResult upper =
      RunHeadeye({"synth", "--local", "--angle=55", "--display-time=2",
                  "--fps=30", "--mode=PAPER"});
  ASSERT_EQ(upper.exit_code, 0) << upper.Describe();
  ExpectCsvEquals(upper.stdout_text,
                  LibraryFrames({55, 2.0, 30, SynthesisMode::kPaper}));
}

TEST(CliSynthTest, LongestClipStreamsCompletely) {
  // 60 s at 1000 fps: 60001 frames (several MB through the pipe).
  const CliRequest r = {-33.3, 60, 1000, SynthesisMode::kGazeLocked};
  const SubprocessResult run = RunHeadeye(SynthArgs(r));
  ASSERT_EQ(run.exit_code, 0) << run.Describe();
  ExpectCsvEquals(run.stdout_text, LibraryFrames(r));
}

TEST(CliSynthTest, StartFrameGivesTheSuffix) {
  const CliRequest r = {55, 2.0, 30, SynthesisMode::kPaper};
  const std::vector<Frame> all = LibraryFrames(r);
  for (uint32_t start : {1u, 30u, 60u}) {
    std::vector<std::string> args = SynthArgs(r);
    args.push_back("--start-frame=" + std::to_string(start));
    const SubprocessResult run = RunHeadeye(args);
    ASSERT_EQ(run.exit_code, 0) << run.Describe();
    ExpectCsvEquals(run.stdout_text,
                    std::vector<Frame>(all.begin() + start, all.end()));
  }
  // N = 61: frame 61 does not exist.
  std::vector<std::string> args = SynthArgs(r);
  args.push_back("--start-frame=61");
  const SubprocessResult run = RunHeadeye(args);
  EXPECT_EQ(run.exit_code, 2) << run.Describe();
  EXPECT_EQ(run.term_signal, 0);
  const std::vector<std::string> lines = SplitLines(run.stderr_text);
  ASSERT_EQ(lines.size(), 1u) << run.stderr_text;
  EXPECT_THAT(lines[0], HasSubstr("--start-frame"));
  EXPECT_THAT(lines[0], HasSubstr("N = 61"));
  EXPECT_EQ(run.stdout_text.find("LATENCY"), std::string::npos);
}

// --- --out ------------------------------------------------------------------

class CliOutTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(temp_.ok());
    dir_ = temp_.path();
  }

  std::vector<std::string> DirEntries() const {
    std::vector<std::string> names;
    for (const auto& e : std::filesystem::directory_iterator(dir_)) {
      names.push_back(e.path().filename().string());
    }
    std::sort(names.begin(), names.end());
    return names;
  }

  static std::string ReadFile(const std::filesystem::path& path) {
    return testing::ReadFile(path.string());
  }

  testing::TempDir temp_;
  std::filesystem::path dir_;
};

TEST_F(CliOutTest, WritesTheFileAndNothingElse) {
  for (const char* format : {"csv", "jsonl"}) {
    SCOPED_TRACE(format);
    const CliRequest r = {55, 2.0, 60, SynthesisMode::kGazeLocked};
    const std::filesystem::path out = dir_ / (std::string("clip.") + format);
    std::vector<std::string> args = SynthArgs(r);
    args.push_back(std::string("--format=") + format);
    const SubprocessResult to_stdout = RunHeadeye(args);
    args.push_back("--out=" + out.string());
    const SubprocessResult to_file = RunHeadeye(args);
    ASSERT_EQ(to_file.exit_code, 0) << to_file.Describe();
    EXPECT_EQ(to_file.stdout_text, "");
    EXPECT_EQ(to_file.stderr_text, "");
    ASSERT_TRUE(std::filesystem::exists(out));
    // The same bytes as on standard output.
    EXPECT_EQ(ReadFile(out), to_stdout.stdout_text);
    if (std::string(format) == "csv") {
      ExpectCsvEquals(ReadFile(out), LibraryFrames(r));
    } else {
      ExpectJsonlEquals(ReadFile(out), LibraryFrames(r));
    }
  }
  // Only the two outputs: no temporary file left behind.
  EXPECT_EQ(DirEntries(), (std::vector<std::string>{"clip.csv", "clip.jsonl"}));
}

TEST_F(CliOutTest, ReplacesAnExistingFile) {
  const std::filesystem::path out = dir_ / "clip.csv";
  { std::ofstream(out) << "old contents that are longer than nothing\n"; }
  const CliRequest r = {10, 0.5, 30, SynthesisMode::kPaper};
  std::vector<std::string> args = SynthArgs(r);
  args.push_back("--out=" + out.string());
  const SubprocessResult run = RunHeadeye(args);
  ASSERT_EQ(run.exit_code, 0) << run.Describe();
  ExpectCsvEquals(ReadFile(out), LibraryFrames(r));
  EXPECT_EQ(DirEntries(), std::vector<std::string>{"clip.csv"});
}

TEST_F(CliOutTest, BadInputLeavesNoFile) {
  const std::filesystem::path out = dir_ / "clip.csv";
  for (const std::vector<std::string>& bad :
       {std::vector<std::string>{"--fps=0"},
        std::vector<std::string>{"--format=xml"},
        std::vector<std::string>{"--start-frame=100000"}}) {
    std::vector<std::string> args =
        SynthArgs({55, 2.0, 30, SynthesisMode::kPaper});
    args.insert(args.end(), bad.begin(), bad.end());
    args.push_back("--out=" + out.string());
    const SubprocessResult run = RunHeadeye(args);
    EXPECT_NE(run.exit_code, 0) << bad[0];
    EXPECT_EQ(run.term_signal, 0) << bad[0];
    EXPECT_EQ(SplitLines(run.stderr_text).size(), 1u) << run.stderr_text;
    EXPECT_TRUE(DirEntries().empty()) << bad[0];
  }
}

TEST_F(CliOutTest, UnwritablePathIsAnErrorNamingOut) {
  const std::filesystem::path out = dir_ / "no" / "such" / "dir" / "clip.csv";
  std::vector<std::string> args =
      SynthArgs({55, 2.0, 30, SynthesisMode::kPaper});
  args.push_back("--out=" + out.string());
  const SubprocessResult run = RunHeadeye(args);
  EXPECT_EQ(run.exit_code, 1) << run.Describe();
  const std::vector<std::string> lines = SplitLines(run.stderr_text);
  ASSERT_EQ(lines.size(), 1u) << run.stderr_text;
  EXPECT_THAT(lines[0], HasSubstr("--out"));
  EXPECT_EQ(run.stdout_text, "");
}

// --- Bad input
// ----------------------------------------------------------------

struct BadFlag {
  const char* flag;   // "--angle"
  const char* value;  // nullptr: leave the flag out.
  const char* range;  // What the error line must state.
  const char* label;
};

class CliBadInputTest : public ::testing::TestWithParam<BadFlag> {};

TEST_P(CliBadInputTest, ExitsTwoWithOneLineNamingFlagAndRange) {
  const BadFlag& bad = GetParam();
  // A valid request, then the flag under test replaced or removed.
  std::vector<std::string> args = {"synth", "--local"};
  const std::pair<std::string, std::string> valid[] = {
      {"--angle", "55"}, {"--display-time", "2"}, {"--fps", "30"}};
  for (const auto& [flag, value] : valid) {
    if (flag != bad.flag) {
      args.push_back(flag + "=" + value);
    } else if (bad.value != nullptr) {
      args.push_back(flag + "=" + bad.value);
    }
  }
  if (std::string(bad.flag) == "--mode") {
    args.push_back(std::string("--mode=") + bad.value);
  }
  const SubprocessResult run = RunHeadeye(args);
  ASSERT_TRUE(run.started()) << run.Describe();
  EXPECT_FALSE(run.timed_out);
  EXPECT_EQ(run.term_signal, 0);
  EXPECT_EQ(run.exit_code, 2) << run.Describe();
  EXPECT_EQ(run.stdout_text, "");
  const std::vector<std::string> lines = SplitLines(run.stderr_text);
  ASSERT_EQ(lines.size(), 1u) << run.stderr_text;
  EXPECT_THAT(lines[0], HasSubstr(bad.flag));
  EXPECT_THAT(lines[0], HasSubstr(bad.range));
}

INSTANTIATE_TEST_SUITE_P(
    Flags, CliBadInputTest,
    ::testing::Values(
        BadFlag{"--angle", "nan", "[-90, 90]", "angle_nan"},
        BadFlag{"--angle", "inf", "[-90, 90]", "angle_inf"},
        BadFlag{"--angle", "-inf", "[-90, 90]", "angle_neg_inf"},
        BadFlag{"--angle", "90.000000000000014", "[-90, 90]", "angle_past_90"},
        BadFlag{"--angle", "-91", "[-90, 90]", "angle_m91"},
        BadFlag{"--angle", nullptr, "[-90, 90]", "angle_missing"},
        BadFlag{"--display-time", "nan", "(0, 60]", "display_time_nan"},
        BadFlag{"--display-time", "inf", "(0, 60]", "display_time_inf"},
        BadFlag{"--display-time", "-inf", "(0, 60]", "display_time_neg_inf"},
        BadFlag{"--display-time", "0", "(0, 60]", "display_time_0"},
        BadFlag{"--display-time", "-1", "(0, 60]", "display_time_m1"},
        BadFlag{"--display-time", "60.000000000000007", "(0, 60]",
                "display_time_past_60"},
        BadFlag{"--display-time", nullptr, "(0, 60]", "display_time_missing"},
        BadFlag{"--fps", "nan", "(0, 1000]", "fps_nan"},
        BadFlag{"--fps", "inf", "(0, 1000]", "fps_inf"},
        BadFlag{"--fps", "-inf", "(0, 1000]", "fps_neg_inf"},
        BadFlag{"--fps", "0", "(0, 1000]", "fps_0"},
        BadFlag{"--fps", "-30", "(0, 1000]", "fps_m30"},
        BadFlag{"--fps", "1000.0000000000001", "(0, 1000]", "fps_past_1000"},
        BadFlag{"--fps", nullptr, "(0, 1000]", "fps_missing"},
        BadFlag{"--mode", "fast", "gaze_locked, paper or natural",
                "mode_unknown"},
        BadFlag{"--mode", "", "gaze_locked, paper or natural", "mode_empty"}),
    [](const ::testing::TestParamInfo<BadFlag>& info) {
      return std::string(info.param.label);
    });

TEST(CliBadInputTest, BoundsThemselvesAreAccepted) {
  // Each bound of the contract's ranges is inside it: the clip is written
  // whole, every frame the library's.
  for (const CliRequest& r :
       {CliRequest{-90, 60, 1, SynthesisMode::kGazeLocked},
        CliRequest{90, 1e-9, 1000, SynthesisMode::kGazeLocked}}) {
    SCOPED_TRACE(::testing::Message()
                 << r.angle << " " << r.display_time << " " << r.fps);
    const SubprocessResult run = RunHeadeye(SynthArgs(r));
    ASSERT_EQ(run.exit_code, 0) << run.Describe();
    EXPECT_EQ(run.stderr_text, "");
    ExpectCsvEquals(run.stdout_text, LibraryFrames(r));
  }
}

TEST(CliBadInputTest, UnknownFormatNamesTheFormats) {
  std::vector<std::string> args =
      SynthArgs({55, 2.0, 30, SynthesisMode::kPaper});
  args.push_back("--format=xml");
  const SubprocessResult run = RunHeadeye(args);
  EXPECT_EQ(run.exit_code, 2) << run.Describe();
  const std::vector<std::string> lines = SplitLines(run.stderr_text);
  ASSERT_EQ(lines.size(), 1u) << run.stderr_text;
  EXPECT_THAT(lines[0], HasSubstr("--format"));
  EXPECT_THAT(lines[0], HasSubstr("csv"));
  EXPECT_THAT(lines[0], HasSubstr("jsonl"));
  EXPECT_EQ(run.stdout_text, "");
}

TEST(CliBadInputTest, NoOrUnknownCommand) {
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{},
        std::vector<std::string>{"dance", "--local", "--angle=1",
                                 "--display-time=1", "--fps=30"}}) {
    const SubprocessResult run = RunHeadeye(args);
    EXPECT_EQ(run.exit_code, 2) << run.Describe();
    EXPECT_EQ(SplitLines(run.stderr_text).size(), 1u) << run.stderr_text;
    EXPECT_EQ(run.stdout_text, "");
  }
}

// Bad flags exit 2 as --help promises, with one line naming the flag: an
// unknown name, a value absl cannot parse, a flag without its value.
TEST(CliBadInputTest, UnknownOrUnparsableFlagsExitTwo) {
  struct Case {
    std::vector<std::string> args;
    const char* line;
  };
  for (const Case& c : {
           Case{{"--angel=30"}, "headeye: --angel: unknown flag"},
           Case{{"--angel", "30"}, "headeye: --angel: unknown flag"},
           Case{{"--nolocall"}, "headeye: --nolocall: unknown flag"},
           Case{{"--max-retries=many"}, "headeye: --max-retries: "},
           Case{{"--deadline=soon"}, "headeye: --deadline: "},
           Case{{"--local=maybe"}, "headeye: --local: "},
           Case{{"--out"}, "headeye: --out: needs a value"},
       }) {
    std::vector<std::string> args = {"synth", "--local", "--angle=1",
                                     "--display-time=1", "--fps=30"};
    args.insert(args.end(), c.args.begin(), c.args.end());
    const SubprocessResult run = RunHeadeye(args);
    EXPECT_EQ(run.exit_code, 2) << run.Describe();
    const std::vector<std::string> lines = SplitLines(run.stderr_text);
    ASSERT_EQ(lines.size(), 1u) << run.stderr_text;
    EXPECT_THAT(lines[0], ::testing::StartsWith(c.line));
    EXPECT_EQ(run.stdout_text, "");
  }
  // The usual spellings still parse: --nolocal, --flag value, -flag.
  const SubprocessResult run =
      RunHeadeye({"synth", "--nolocal", "--local", "-angle", "-30",
                  "--display-time", "1", "--fps=30"});
  EXPECT_TRUE(run.ok()) << run.Describe();
}

// --- --help
// -------------------------------------------------------------------

TEST(CliHelpTest, ExitsWithoutRunningAndMentionsEachFlag) {
  const SubprocessResult run = RunHeadeye({"--help"});
  ASSERT_TRUE(run.started()) << run.Describe();
  EXPECT_FALSE(run.timed_out);
  EXPECT_EQ(run.term_signal, 0);
  // Asking for help is not an error, and runs no command.
  EXPECT_EQ(run.exit_code, 0) << run.Describe();
  const std::string text = run.stdout_text + run.stderr_text;
  EXPECT_EQ(text.find("LATENCY,"), std::string::npos);  // No CSV rows.
  for (const char* flag :
       {"--angle", "--display-time", "--fps", "--mode", "--format", "--out",
        "--local", "--start-frame", "--target", "--deadline", "--max-retries",
        "--initial-backoff", "--compare-modes"}) {
    EXPECT_THAT(text, HasSubstr(flag));
  }
  EXPECT_THAT(text, HasSubstr("synth"));
}

// The command table's flag lists name real flags: every one a command
// lists under "flags:" is documented in the Flags section.
TEST(CliHelpTest, EveryCommandsFlagsAreRealFlags) {
  const SubprocessResult run = RunHeadeye({"--help"});
  ASSERT_EQ(run.exit_code, 0) << run.Describe();
  const std::vector<std::string> lines = SplitLines(run.stdout_text);
  std::vector<std::string> documented, listed;
  bool in_flags_section = false, in_list = false;
  for (const std::string& line : lines) {
    if (line.rfind("Flags", 0) == 0) in_flags_section = true;
    if (in_flags_section && line.rfind("  --", 0) == 0) {
      // "  --name (default ...)".
      documented.push_back(line.substr(2, line.find(' ', 2) - 2));
    }
    if (in_flags_section) continue;
    const size_t at = line.find("flags:");
    in_list = at != std::string::npos ||
              (in_list && line.rfind("             --", 0) == 0);
    if (!in_list) continue;
    std::istringstream words(at == std::string::npos ? line
                                                     : line.substr(at + 6));
    for (std::string word; words >> word;) listed.push_back(word);
  }
  EXPECT_GT(listed.size(), 60u);
  for (const std::string& flag : listed) {
    EXPECT_THAT(documented, ::testing::Contains(flag));
  }
}

// "--help documents every flag with its unit and range".
TEST(CliHelpTest, DocumentsUnitsAndRanges) {
  const SubprocessResult run = RunHeadeye({"--help"});
  const std::string text = run.stdout_text;
  EXPECT_THAT(text, HasSubstr("[-90, 90]"));
  EXPECT_THAT(text, HasSubstr("(0, 60]"));
  EXPECT_THAT(text, HasSubstr("(0, 1000]"));
  EXPECT_THAT(text, HasSubstr("degrees"));
  EXPECT_THAT(text, HasSubstr("seconds"));
  EXPECT_THAT(text, HasSubstr("Hz"));
}

// Text that is not a number gets the same one-line error, naming the flag
// and its range, as a number out of range: the CLI parses numbers itself.
TEST(CliBadInputTest, NonNumericValueNamesFlagAndRange) {
  struct Case {
    std::vector<std::string> args;
    const char* flag;
    const char* range;
  };
  for (const Case& c :
       {Case{{"--angle=abc", "--display-time=2", "--fps=30"},
             "--angle",
             "[-90, 90]"},
        Case{{"--angle=10", "--display-time=2s", "--fps=30"},
             "--display-time",
             "(0, 60]"},
        Case{
            {"--angle=10", "--display-time=2", "--fps="}, "--fps", "(0, 1000]"},
        Case{{"--angle=10", "--display-time=2", "--fps=30", "--start-frame=-1"},
             "--start-frame",
             "[0, N)"}}) {
    std::vector<std::string> args = {"synth", "--local"};
    args.insert(args.end(), c.args.begin(), c.args.end());
    const SubprocessResult run = RunHeadeye(args);
    EXPECT_EQ(run.exit_code, 2) << run.Describe();
    const std::vector<std::string> lines = SplitLines(run.stderr_text);
    ASSERT_EQ(lines.size(), 1u) << run.stderr_text;
    EXPECT_THAT(lines[0], HasSubstr(c.flag));
    EXPECT_THAT(lines[0], HasSubstr(c.range));
    EXPECT_EQ(run.stdout_text, "");
  }
}

}  // namespace
}  // namespace headeye
