// Runs a shell command for the end-to-end tests and keeps its exit status and its output
// (stdout and stderr together).
#pragma once
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace lumiflow::testing {

struct ShellResult {
  int status;          // the exit status; -1 when the command did not exit normally
  std::string output;  // stdout and stderr
};

inline ShellResult shell(const std::string& cmd) {
  FILE* pipe = ::popen((cmd + " 2>&1").c_str(), "r");
  if (!pipe) return {-1, "popen failed: " + cmd};
  std::string out;
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), buf.size(), pipe)) out += buf.data();
  const int status = ::pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

}  // namespace lumiflow::testing
