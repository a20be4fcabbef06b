// Tests that run commands as a user would: a shell command line, its exit status and its
// standard output and error together.
#pragma once

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>
#include <utility>

namespace explora::testing {

struct CommandOutput {
  int status = -1;   // exit status; -1 when it did not exit normally
  std::string text;  // stdout and stderr together
};

inline CommandOutput run_shell(const std::string& command) {
  CommandOutput out;
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (!pipe) return out;
  std::array<char, 4096> buf;
  while (std::size_t n = fread(buf.data(), 1, buf.size(), pipe)) out.text.append(buf.data(), n);
  const int status = pclose(pipe);
  out.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return out;
}

/// The exit status of `command` (-1 when it did not exit normally); its output into `output`.
inline int shell(const std::string& command, std::string* output = nullptr) {
  CommandOutput out = run_shell(command);
  if (output) *output = std::move(out.text);
  return out.status;
}

}  // namespace explora::testing
