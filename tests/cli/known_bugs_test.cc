// Copyright 2026 The headeye Authors.
//
// What the issue asks of the CLI and the current client/main.cc does not do
// yet. ctest runs each of these expecting it to FAIL (WILL_FAIL in
// CMakeLists.txt), so the suite stays green while the bug is open and turns
// red the day it is fixed, as the reminder to move the test into
// cli_test.cc and drop its WILL_FAIL.

#include <string>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/cli/run_headeye.h"
#include "tests/support/subprocess.h"

namespace headeye {
namespace {

using ::headeye::testing::RunHeadeye;
using ::headeye::testing::SplitLines;
using ::headeye::testing::SubprocessResult;
using ::testing::HasSubstr;

// Not a number at all: absl's flag parser rejects it before the CLI sees it.
// The issue asks for one line naming the flag and its range, exit 2.
TEST(CliKnownBug, NonNumericValueNamesFlagAndRange) {
  const SubprocessResult run = RunHeadeye(
      {"synth", "--local", "--angle=abc", "--display-time=2", "--fps=30"});
  EXPECT_EQ(run.exit_code, 2) << run.Describe();
  const std::vector<std::string> lines = SplitLines(run.stderr_text);
  ASSERT_EQ(lines.size(), 1u) << run.stderr_text;
  EXPECT_THAT(lines[0], HasSubstr("angle"));
  EXPECT_THAT(lines[0], HasSubstr("[-90, 90]"));
}

// The issue: "--help documents every flag with its unit and range".
TEST(CliKnownBug, HelpDocumentsEveryFlagWithUnitAndRange) {
  const SubprocessResult run = RunHeadeye({"--help"});
  const std::string text = run.stdout_text + run.stderr_text;
  EXPECT_THAT(text, HasSubstr("--start-frame"));
  EXPECT_THAT(text, HasSubstr("[-90, 90]"));
  EXPECT_THAT(text, HasSubstr("(0, 60]"));
  EXPECT_THAT(text, HasSubstr("(0, 1000]"));
  EXPECT_THAT(text, HasSubstr("degrees"));
  EXPECT_THAT(text, HasSubstr("seconds"));
  EXPECT_THAT(text, HasSubstr("Hz"));
}

}  // namespace
}  // namespace headeye
