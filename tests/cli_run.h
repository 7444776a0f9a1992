#pragma once
// Running the otvec binary from a test, as a user's shell would.

#include <sys/resource.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace otvec::test {

struct Outcome {
  int code;         //!< exit status (-1: killed by a signal)
  std::string out;  //!< stdout and stderr together
};

//! Runs the binary with `args` (a shell's words), after the environment settings `env`
//! ("NAME=value ...", may be empty).
inline Outcome run(const std::string& args, const std::string& env = "") {
  const std::string cmd = env + " " + std::string(OTVEC_BINARY) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) out.append(buf.data(), n);
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

//! The largest resident set of any child process waited for so far, MB.
inline double peak_child_megabytes() {
  rusage u{};
  getrusage(RUSAGE_CHILDREN, &u);
  return u.ru_maxrss / 1024.0;
}

} // namespace otvec::test
