// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// examples/game_loop against the real server (a free loopback port) and in
// process: 1,000 NPCs at 60 Hz on one live session, every NPC checked by
// the example itself against SynthesizeScript.

#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/support/programs.h"

namespace headeye::testing {
namespace {

using ::testing::HasSubstr;

TEST(GameLoopTest, ThousandNpcsOnOneSessionEqualSynthesizeScript) {
  ServerProcess server;
  ASSERT_TRUE(server.Start());
  SubprocessOptions options;
  options.timeout = std::chrono::seconds(240);
  const SubprocessResult r =
      RunSubprocess({HEADEYE_GAME_LOOP, "--target=" + server.target(),
                     "--npcs=1000", "--seconds=3"},
                    options);
  ASSERT_TRUE(r.ok()) << r.Describe();
  EXPECT_THAT(r.stdout_text, HasSubstr("1000 NPCs, 181 ticks at 60 Hz"));
  EXPECT_THAT(r.stdout_text, HasSubstr("checked equal SynthesizeScript"));
}

TEST(GameLoopTest, LocalToo) {
  SubprocessOptions options;
  options.timeout = std::chrono::seconds(120);
  const SubprocessResult r = RunSubprocess(
      {HEADEYE_GAME_LOOP, "--local", "--npcs=200", "--seconds=2"}, options);
  ASSERT_TRUE(r.ok()) << r.Describe();
  EXPECT_THAT(r.stdout_text, HasSubstr("200 NPCs, 121 ticks"));
}

}  // namespace
}  // namespace headeye::testing
