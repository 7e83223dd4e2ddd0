// SPDX-License-Identifier: BSD-3-Clause
// Running out of memory for real: the mpcal binary as a child process under an
// address-space limit (RLIMIT_AS), asked for the largest position set it accepts
// (fibonacci:1000000, ~80 MB for the bound). The message must say what was being
// done and with which key, not only "std::bad_alloc". Not under AddressSanitizer,
// whose shadow memory needs terabytes of address space.
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <filesystem>
#include <string>
#include <vector>

#include "tests/experiments/commands/mpcal_binary.h"
#include "tests/experiments/test_files.h"
#include "tests/under_asan.h"

namespace mpcal::experiments::testing {
namespace {

TEST(OutOfMemory, TheMessageSaysWhatWasBeingDoneAndWithWhichKey) {
#ifdef MPCAL_UNDER_ASAN
  GTEST_SKIP() << "AddressSanitizer reserves more address space than any limit";
#else
  const TempDir dir = FreshTempDir("out_of_memory");
  std::filesystem::create_directories(dir.path());
  const std::string config =
      std::string(MPCAL_SOURCE_DIR) + "/experiments/configs/table1.yaml";
  const std::string err = (dir / "stderr").string();
  const auto crlb = [&](const std::string& positions) {
    return std::vector<std::string>{
        MPCAL_BINARY, "crlb",      config, "--set", "positions=" + positions,
        "--out",      dir.string()};
  };
  // 50 MB: the program and the Table 1 bound fit (checked first, so the limit is
  // not simply too small to start), a million positions do not.
  constexpr rlim_t kLimit = 50u << 20;
  ASSERT_EQ(RunWithLimit(crlb("cube26"), RLIMIT_AS, kLimit, err), 0) << ReadFile(err);
  EXPECT_EQ(RunWithLimit(crlb("fibonacci:1000000"), RLIMIT_AS, kLimit, err), 1);
  const std::string message = ReadFile(err);
  EXPECT_EQ(message.rfind("mpcal: error: out of memory while ", 0), 0) << message;
  EXPECT_NE(message.find("fibonacci:1000000"), std::string::npos) << message;
  EXPECT_NE(message.find("the inputs are too large for this machine"), std::string::npos)
      << message;
#endif
}

}  // namespace
}  // namespace mpcal::experiments::testing
