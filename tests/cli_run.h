// The `vilivo` program (VILIVO_CLI, set by tests/CMakeLists.txt) run as a user runs it, for the tests
// of the whole program: its exit code and everything it printed.
#pragma once

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace cli_testing {

struct CliRun {
  int exit_code;       // the exit status; -1000 - the signal when a signal ended it, -1 when it never ran
  std::string output;  // stdout and stderr
};

inline CliRun runCli(const std::string& args) {
  const std::string cmd = std::string(VILIVO_CLI) + " " + args + " 2>&1";
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (!pipe) return {-1, "popen failed: " + cmd};
  std::string out;
  std::array<char, 4096> buf;
  size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) out.append(buf.data(), n);
  const int status = ::pclose(pipe);
  if (WIFEXITED(status)) return {WEXITSTATUS(status), out};
  return {WIFSIGNALED(status) ? -1000 - WTERMSIG(status) : -1, out};
}

}  // namespace cli_testing
