// Child processes of the rths executable for the tests that kill, starve or fault it, and the
// progress-aimed hold of util/test_hooks.hpp (RTHS_TEST_HOLD): a test starts a child that holds
// at a chosen point of its progress, waits until it holds, and kills it there. No sleeps decide
// an outcome, so the tests hold on a slow machine and a fast one alike.
#pragma once

#include <catch2/catch.hpp>
#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "test_util.hpp"

namespace rths::test {

/// Starts `program ARGS...` with the environment additions `env` ("NAME=value"); standard output
/// goes to /dev/null, standard error to `stderr_file` when given. Returns its pid.
inline pid_t spawn_program(const std::string& program, const std::vector<std::string>& args,
                           const std::vector<std::string>& env = {}, rlim_t file_size_limit = RLIM_INFINITY,
                           const std::filesystem::path& stderr_file = {}) {
  const pid_t pid = fork();
  if (pid != 0) return pid;
  for (const auto& e : env) putenv(const_cast<char*>(e.c_str()));
  if (file_size_limit != RLIM_INFINITY) {
    signal(SIGXFSZ, SIG_IGN);  // writes past the limit then fail with EFBIG, as on a full disk
    const rlimit lim{file_size_limit, file_size_limit};
    setrlimit(RLIMIT_FSIZE, &lim);
  }
  const int devnull = open("/dev/null", O_WRONLY);
  dup2(devnull, STDOUT_FILENO);
  if (!stderr_file.empty()) {
    const int fd = open(stderr_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, STDERR_FILENO);
  }
  std::vector<char*> argv;
  argv.push_back(const_cast<char*>(program.c_str()));
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  execv(program.c_str(), argv.data());
  _exit(127);
}

/// Starts `rths ARGS...` (as spawn_program).
inline pid_t spawn(const std::vector<std::string>& args, const std::vector<std::string>& env = {},
                   rlim_t file_size_limit = RLIM_INFINITY, const std::filesystem::path& stderr_file = {}) {
  return spawn_program(RTHS_EXECUTABLE, args, env, file_size_limit, stderr_file);
}

/// Exit code, or minus the signal that ended it.
inline int wait_exit(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
}

/// Waits until the child `pid` holds (its notify file appears) or exits. Returns true when it
/// holds; on exit, stores its exit code in `exit_code` and returns false. The loop waits on the
/// child's progress; its bound (10 minutes) only turns a hang into a failure.
inline bool wait_for_hold(pid_t pid, const std::filesystem::path& notify, int* exit_code) {
  for (int i = 0; i < 600'000; ++i) {
    std::error_code ec;
    if (std::filesystem::exists(notify, ec)) return true;
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) {
      *exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
      return false;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  FAIL("child " << pid << " neither held nor exited within 10 minutes");
  return false;
}

/// The environment that makes a child hold at `point` and announce it in `notify`.
inline std::vector<std::string> hold_env(const std::string& point, const std::filesystem::path& notify) {
  return {"RTHS_TEST_HOLD=" + point, "RTHS_TEST_HOLD_NOTIFY=" + notify.string()};
}

}  // namespace rths::test
