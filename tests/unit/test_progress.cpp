// Progress bar output when stderr is not a terminal (logs, pipes): plain lines, no carriage
// returns. Under ctest stderr is a pipe or file; the test also redirects it to a file itself.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "throwkit/progress.hpp"

using namespace throwkit;

TEST(Progress, PlainLinesWhenStderrIsAFile) {
  namespace fs = std::filesystem;
  const fs::path file = fs::temp_directory_path() / ("throwkit_progress_" + std::to_string(::getpid()) + ".log");
  std::fflush(stderr);
  const int saved = ::dup(::fileno(stderr));
  ASSERT_GE(saved, 0);
  ASSERT_NE(std::freopen(file.c_str(), "w", stderr), nullptr);
  ASSERT_EQ(::isatty(::fileno(stderr)), 0);
  {
    Progress bar("unit work", 100000, true);
    for (int i = 0; i < 100000; ++i) bar.add();  // far faster than the 10 s line interval
    bar.finish();
    Progress quiet("silent", 10, false);
    for (int i = 0; i < 10; ++i) quiet.add();
  }
  std::fflush(stderr);
  ::dup2(saved, ::fileno(stderr));
  ::close(saved);
  std::ifstream in(file);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  fs::remove(file);
  EXPECT_EQ(text.find('\r'), std::string::npos) << text;
  EXPECT_NE(text.find("unit work: done 100000/100000"), std::string::npos) << text;
  EXPECT_EQ(text.find("silent"), std::string::npos) << text;
  // One final line and no redraw lines (the loop ran in far less than 10 s).
  int lines = 0;
  for (char c : text) lines += c == '\n';
  EXPECT_EQ(lines, 1) << text;
  EXPECT_EQ(text.back(), '\n');
}
