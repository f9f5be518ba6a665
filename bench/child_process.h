#pragma once
// Runs a command as a child process and measures its wall time and peak resident memory
// (from wait4's rusage), for benchmarks that measure whole jobs as a user runs them.

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <string>
#include <vector>

namespace sss::bench {

struct ChildMeasurement {
  double wall_s = 0.0;
  double peak_rss_mib = 0.0;
  int exit_code = -1;
};

// stdout of the child goes to `stdout_path` (or /dev/null when empty).
inline ChildMeasurement RunChild(const std::vector<std::string>& argv, const std::string& stdout_path = "") {
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid == 0) {
    const int fd = stdout_path.empty() ? ::open("/dev/null", O_WRONLY)
                                       : ::open(stdout_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) dup2(fd, STDOUT_FILENO);
    execv(args[0], args.data());
    _exit(127);
  }
  int status = 0;
  rusage usage{};
  wait4(pid, &status, 0, &usage);
  ChildMeasurement m;
  m.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  m.peak_rss_mib = usage.ru_maxrss / 1024.0;  // Linux reports KiB
  m.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return m;
}

}  // namespace sss::bench
