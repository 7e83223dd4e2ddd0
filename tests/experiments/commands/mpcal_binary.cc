// SPDX-License-Identifier: BSD-3-Clause
#include "tests/experiments/commands/mpcal_binary.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>

#include "tests/experiments/test_files.h"

extern char** environ;

namespace mpcal::experiments::testing {

pid_t StartMpcalBinary(std::vector<std::string> args, const std::filesystem::path& cwd,
                       const std::filesystem::path& err) {
  args.insert(args.begin(), MPCAL_BINARY);
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, err.empty() ? "/dev/null" : err.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0600);
  if (!cwd.empty()) posix_spawn_file_actions_addchdir_np(&actions, cwd.c_str());
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  return rc == 0 ? pid : -1;
}

MpcalOutcome RunMpcalBinary(std::vector<std::string> args,
                            const std::filesystem::path& cwd) {
  static std::atomic<int> runs{0};
  const std::filesystem::path err =
      std::filesystem::temp_directory_path() /
      ("mpcal_stderr_" + std::to_string(::getpid()) + "_" + std::to_string(runs++));
  MpcalOutcome o;
  const pid_t pid = StartMpcalBinary(std::move(args), cwd, err);
  if (pid < 0) return o;
  int status = 0;
  waitpid(pid, &status, 0);
  o.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  o.error = ReadFile(err);
  std::filesystem::remove(err);
  return o;
}

int RunWithLimit(std::vector<std::string> args, int resource, rlim_t limit,
                 const std::filesystem::path& err) {
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    const rlimit bound{limit, limit};
    const int out = open("/dev/null", O_WRONLY);
    const int error = open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    if (signal(SIGXFSZ, SIG_IGN) == SIG_ERR || out < 0 || error < 0 ||
        dup2(out, STDOUT_FILENO) < 0 || dup2(error, STDERR_FILENO) < 0 ||
        setrlimit(resource, &bound) != 0) {
      _exit(99);
    }
    execv(argv[0], argv.data());
    _exit(98);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

}  // namespace mpcal::experiments::testing
