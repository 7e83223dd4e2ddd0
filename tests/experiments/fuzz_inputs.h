// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Replaying a fuzz target's inputs in the normal suite, under any compiler: the seed
// corpus (tests/fuzz/corpus/<target>/) and every input the fuzzer ever failed on
// (tests/fuzz/regressions/<target>/), through the target's own code and checks
// (tests/fuzz/*_checks.h, shared with the fuzzer), so both run the same code on the
// same bytes. Each input must give what the reader returns, keeping the target's
// promises, or the reader's own error; any other exception fails the test, a crash or
// hang fails the test run. The tests that use these are written inside
// mpcal::experiments (as mpcal::experiments::testing).

#include <gtest/gtest.h>

#include <exception>
#include <filesystem>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "estimators/base/config_error.h"
#include "tests/experiments/test_files.h"

namespace mpcal::experiments::testing {

// The inputs of the fuzz target `target` in tests/fuzz/<kind>/<target>/ for each of
// `kinds` ("corpus": the seeds, "regressions": every input it failed on), sorted; a
// README is not an input. Throws std::runtime_error for a missing folder.
std::vector<std::filesystem::path> FuzzInputs(
    std::string_view target,
    std::initializer_list<std::string_view> kinds = {"corpus", "regressions"});

// The name of a reader's error in the messages of ProblemOf.
template <typename Error>
inline constexpr std::string_view kErrorName = "the reader's error";
template <>
inline constexpr std::string_view kErrorName<ConfigError> = "ConfigError";
template <>
inline constexpr std::string_view kErrorName<std::invalid_argument> =
    "std::invalid_argument";

// What a reader made of one input: whether it returned, and what went wrong ("" when
// nothing did).
struct FuzzOutcome {
  bool accepted = false;
  std::string problem;
};

// Runs `check`, which reads one input and returns the target's checks of what the
// reader returned ("" or the broken promise). Throwing `Error`, the reader's answer
// to a bad input, is no problem; any other exception is.
template <typename Error = ConfigError>
FuzzOutcome OutcomeOf(const std::function<std::string()>& check) {
  try {
    return {.accepted = true, .problem = check()};
  } catch (const Error&) {
    return {};
  } catch (const std::exception& e) {
    return {.problem = "an exception other than " + std::string(kErrorName<Error>) +
                       ": " + e.what()};
  } catch (...) {
    return {.problem = "an exception not derived from std::exception"};
  }
}

// "" when `check` gives a value that keeps the target's promises or throws `Error`;
// else what went wrong (OutcomeOf).
template <typename Error = ConfigError>
std::string ProblemOf(const std::function<std::string()>& check) {
  return OutcomeOf<Error>(check).problem;
}

// Whether `read` returns (true) or throws `Error` (false); any other exception
// escapes to fail the test.
template <typename Error = ConfigError>
bool Accepts(const std::function<void()>& read) {
  try {
    read();
    return true;
  } catch (const Error&) {
    return false;
  }
}

// Calls `expect` with the bytes of every input of `target` (FuzzInputs), each under
// a trace naming its file, which must be readable. Asserts that there is an input: a
// missing corpus would replay nothing.
inline void ForEachFuzzInput(std::string_view target,
                             const std::function<void(const std::string&)>& expect) {
  const std::vector<std::filesystem::path> files = FuzzInputs(target);
  ASSERT_FALSE(files.empty()) << "no input replayed: the seed corpus is missing";
  for (const std::filesystem::path& file : files) {
    SCOPED_TRACE(file.string());
    EXPECT_TRUE(std::ifstream(file, std::ios::binary).is_open()) << "cannot read";
    expect(ReadFile(file));
  }
}

// Every input of `target` through `check` (the reader on one input's bytes, then
// the target's checks of what it returned): each must give no problem (OutcomeOf).
// Returns how many the reader accepted, for a test that needs one accepted.
template <typename Error = ConfigError>
int ReplayFuzzInputs(std::string_view target,
                     const std::function<std::string(const std::string&)>& check) {
  int accepted = 0;
  ForEachFuzzInput(target, [&](const std::string& bytes) {
    const FuzzOutcome outcome = OutcomeOf<Error>([&] { return check(bytes); });
    accepted += outcome.accepted ? 1 : 0;
    EXPECT_EQ(outcome.problem, "");
  });
  return accepted;
}

// How many of the seeds of `target` (its corpus alone) `read` accepts and rejects
// (Accepts).
struct SeedTally {
  int accepted = 0;
  int rejected = 0;
};
template <typename Error = ConfigError>
SeedTally TallySeeds(std::string_view target,
                     const std::function<void(const std::string&)>& read) {
  SeedTally tally;
  for (const std::filesystem::path& file : FuzzInputs(target, {"corpus"})) {
    const std::string bytes = ReadFile(file);
    ++(Accepts<Error>([&] { read(bytes); }) ? tally.accepted : tally.rejected);
  }
  return tally;
}

}  // namespace mpcal::experiments::testing
