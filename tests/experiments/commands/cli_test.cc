// SPDX-License-Identifier: BSD-3-Clause
// The command line as the manifest records it: every argument one shell word that
// pastes back as it was given.
#include "experiments/commands/cli.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace mpcal::experiments::testing {
namespace {

TEST(ShellQuote, SafeWordsStayAsTheyAre) {
  for (const char* word : {"run", "experiments/configs/table1.yaml", "--trials", "--set",
                           "gyroscope.turntable_rate_dps=60", "-1.5e-3", "user@host:path",
                           "100%", "a,b+c", "fibonacci:40"}) {
    EXPECT_EQ(ShellQuote(word), word);
  }
}

TEST(ShellQuote, AnythingElseIsSingleQuoted) {
  EXPECT_EQ(ShellQuote(""), "''");
  EXPECT_EQ(ShellQuote("two words"), "'two words'");
  EXPECT_EQ(ShellQuote("$HOME"), "'$HOME'");
  EXPECT_EQ(ShellQuote("positions=[[1,0,0],[0,1,0]]"), "'positions=[[1,0,0],[0,1,0]]'");
  EXPECT_EQ(ShellQuote("a\"b"), "'a\"b'");
  EXPECT_EQ(ShellQuote("*.csv"), "'*.csv'");
  EXPECT_EQ(ShellQuote("a;rm"), "'a;rm'");
  EXPECT_EQ(ShellQuote("`x`"), "'`x`'");
  EXPECT_EQ(ShellQuote("~"), "'~'");
  EXPECT_EQ(ShellQuote("a\\b"), "'a\\b'");
  EXPECT_EQ(ShellQuote("line\nend"), "'line\nend'");
  EXPECT_EQ(ShellQuote("tab\there"), "'tab\there'");
}

// A ' cannot appear inside single quotes: it closes them, is escaped, and reopens.
TEST(ShellQuote, ASingleQuoteInside) {
  EXPECT_EQ(ShellQuote("it's"), "'it'\\''s'");
  EXPECT_EQ(ShellQuote("'"), "''\\'''");
  EXPECT_EQ(ShellQuote("''"), "''\\'''\\'''");
}

TEST(CommandLine, NamesTheProgramMpcalAndQuotesEveryArgument) {
  std::vector<std::string> args = {"/build/release/experiments/mpcal",
                                   "run",
                                   "my study.yaml",
                                   "--set",
                                   "positions=[[1,0,0]]",
                                   "--out",
                                   "out/it's",
                                   ""};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  EXPECT_EQ(CommandLine(static_cast<int>(argv.size()), argv.data()),
            "mpcal run 'my study.yaml' --set 'positions=[[1,0,0]]' --out 'out/it'\\''s' "
            "''");
  EXPECT_EQ(CommandLine(1, argv.data()), "mpcal");
}

}  // namespace
}  // namespace mpcal::experiments::testing
