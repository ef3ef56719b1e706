#ifndef ZDEPTH_TESTS_CHILD_PROCESS_H_
#define ZDEPTH_TESTS_CHILD_PROCESS_H_

// The end-to-end tests' programs as child processes: start one with its output in a log
// file, wait for it (with a deadline, for programs that could hang), read what it wrote.

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>
#include <vector>

#include "src/nn/checkpoint.h"
#include "src/training/run_state.h"

namespace zdepth::testing {

struct Outcome {
  int code = -1;  // exit code, 128 + signal, or -1 if it did not end before its deadline
  std::string output;
};

inline std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// Starts program with args in a process group of its own, stdout and stderr to log.
inline pid_t Spawn(const std::string& program, const std::vector<std::string>& args, const std::string& log) {
  std::fflush(stdout);  // or the child's freopen writes the parent's buffered output again
  const pid_t pid = fork();
  if (pid == 0) {
    setpgid(0, 0);
    std::FILE* f = std::freopen(log.c_str(), "w", stdout);
    if (f == nullptr || dup2(fileno(stdout), 2) < 0) _exit(127);
    std::vector<char*> argv{const_cast<char*>(program.c_str())};
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(program.c_str(), argv.data());
    _exit(127);
  }
  return pid;
}

// Exit code (128 + signal if killed). With timeout_seconds > 0: -1 if the child did not end
// in time, after killing its whole process group.
inline int WaitFor(pid_t pid, double timeout_seconds = 0) {
  int status = 0;
  if (timeout_seconds <= 0) {
    waitpid(pid, &status, 0);
  } else {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_seconds);
    while (waitpid(pid, &status, WNOHANG) == 0) {
      if (std::chrono::steady_clock::now() > deadline) {
        kill(-pid, SIGKILL);
        waitpid(pid, &status, 0);
        return -1;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

inline Outcome RunProgram(const std::string& program, const std::vector<std::string>& args, const std::string& log,
                          double timeout_seconds = 0) {
  Outcome o;
  o.code = WaitFor(Spawn(program, args, log), timeout_seconds);
  o.output = ReadFile(log);
  return o;
}

// The run state's step of a training checkpoint; -1 if absent (or being renamed into place).
inline std::int64_t CheckpointStep(const std::string& path) {
  try {
    return DecodeRunRecord(nn::ReadCheckpointMetadata(path), path).state.step;
  } catch (const std::exception&) {
    return -1;
  }
}

}  // namespace zdepth::testing

#endif  // ZDEPTH_TESTS_CHILD_PROCESS_H_
