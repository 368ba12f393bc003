#pragma once
// Shared by the tests that run the `throwkit` program: run a shell command and read a file.
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace throwkit::test {

/// Runs `cmd` with stderr merged into stdout; returns the output, sets `code` to the exit status.
inline std::string run(const std::string& cmd, int& code) {
  std::string out;
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  std::array<char, 4096> buf;
  while (p && fgets(buf.data(), buf.size(), p)) out += buf.data();
  code = p ? WEXITSTATUS(pclose(p)) : -1;
  return out;
}

/// The whole file as text ("" if it cannot be read).
inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

}  // namespace throwkit::test
