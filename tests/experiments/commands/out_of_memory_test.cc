// SPDX-License-Identifier: BSD-3-Clause
// Running out of memory for real: the mpcal binary as a child process under an
// address-space limit (RLIMIT_AS), asked for the largest position set it accepts
// (fibonacci:1000000, ~80 MB for the bound). The message must say what was being
// done and with which key, not only "std::bad_alloc". Not under AddressSanitizer,
// whose shadow memory needs terabytes of address space.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include "tests/experiments/test_files.h"

#if defined(__SANITIZE_ADDRESS__)
#define MPCAL_UNDER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define MPCAL_UNDER_ASAN 1
#endif
#endif

namespace mpcal::experiments::testing {
namespace {

#ifndef MPCAL_UNDER_ASAN
// Runs `args` with its address space limited to `limit_bytes`, stderr to `err`;
// returns the exit status.
int RunLimited(std::vector<std::string> args, rlim_t limit_bytes,
               const std::string& err) {
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    const rlimit limit{limit_bytes, limit_bytes};
    const int out = open("/dev/null", O_WRONLY);
    const int error = open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    if (setrlimit(RLIMIT_AS, &limit) != 0 || out < 0 || error < 0 ||
        dup2(out, STDOUT_FILENO) < 0 || dup2(error, STDERR_FILENO) < 0) {
      _exit(99);
    }
    execv(argv[0], argv.data());
    _exit(98);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}
#endif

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
  ASSERT_EQ(RunLimited(crlb("cube26"), kLimit, err), 0) << ReadFile(err);
  EXPECT_EQ(RunLimited(crlb("fibonacci:1000000"), kLimit, err), 1);
  const std::string message = ReadFile(err);
  EXPECT_EQ(message.rfind("mpcal: error: out of memory while ", 0), 0) << message;
  EXPECT_NE(message.find("fibonacci:1000000"), std::string::npos) << message;
  EXPECT_NE(message.find("the inputs are too large for this machine"), std::string::npos)
      << message;
#endif
}

}  // namespace
}  // namespace mpcal::experiments::testing
