// The CLI's count, step and value arguments are range-checked (issue 24's "silent acceptance"
// cases): each bad value exits 1 with a message naming the option and the allowed range, before
// any work starts; output that cannot be written is an error, not a success.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "cli_util.hpp"

namespace {
using throwkit::test::run;
const std::string kCli = THROWKIT_CLI;
const std::string kSrc = THROWKIT_SOURCE_DIR;
const std::string kBall = kSrc + "/configs/panda_ball.yaml";

struct BadArgs {
  std::string args;    ///< after the program name
  std::string option;  ///< must appear in the message
};

TEST(CliArgs, OutOfRangeCountsStepsAndValuesExitOneNamingTheOption) {
  const std::string q = "0,-0.3,0,-2.2,0,2.0,0.785";
  const std::vector<BadArgs> cases = {
      {"plan --config " + kBall + " --target ''", "--target"},
      {"plan --config " + kBall + " --state ''", "--state"},
      {"simulate --config " + kBall + " --target ''", "--target"},
      {"bench plan --config " + kBall + " --targets 0", "--targets"},
      {"bench plan --config " + kBall + " --targets -1", "--targets"},
      {"bench plan --config " + kBall + " --targets 2e9", "--targets"},
      {"bench plan --config " + kBall + " --replan-steps 0", "--replan-steps"},
      {"build hedgehog --config " + kBall + " --samples 0", "--samples"},
      {"trajectory --config " + kBall + " --from " + q + " --to " + q + " --dt 1e-12", "--dt"},
      {"trajectory --config " + kBall + " --from " + q + " --to " + q + " --dt nan", "--dt"},
      {"make-throw-log --out /tmp/throwkit_never_written.csv --speed-noise nan", "--speed-noise"},
      {"make-throw-log --out /tmp/throwkit_never_written.csv --distance-noise inf", "--distance-noise"},
  };
  for (const BadArgs& c : cases) {
    int code = -1;
    const std::string out = run(kCli + " " + c.args, code);
    EXPECT_EQ(code, 1) << c.args << "\n" << out;
    EXPECT_NE(out.find(c.option), std::string::npos) << c.args << "\n" << out;
  }
  EXPECT_FALSE(std::filesystem::exists("/tmp/throwkit_never_written.csv"));
}

TEST(CliArgs, ValidValuesAtTheBoundsAreAccepted) {
  int code = -1;
  const std::string q = "0,-0.3,0,-2.2,0,2.0,0.785", q2 = "0.2,-0.3,0,-2.2,0,2.0,0.785";
  const std::string out =
      run(kCli + " trajectory --config " + kBall + " --from " + q + " --to " + q2 + " --dt 1e-4 --json", code);
  EXPECT_EQ(code, 0) << out;
}

TEST(CliArgs, UnwritableStandardOutputIsAnError) {
  if (!std::filesystem::exists("/dev/full")) GTEST_SKIP() << "no /dev/full on this system";
  int code = -1;
  // the plan itself succeeds; only its output cannot be written
  const std::string out = run("(" + kCli + " plan --config " + kBall + " --json > /dev/full)", code);
  EXPECT_EQ(code, 1) << out;
  EXPECT_NE(out.find("standard output"), std::string::npos) << out;
}

TEST(CliArgs, ADirectoryGivenAsTheTargetsFileIsNamed) {
  int code = -1;
  const std::string dir = std::filesystem::temp_directory_path().string();
  const std::string out = run(kCli + " plan --config " + kBall + " --targets " + dir, code);
  EXPECT_EQ(code, 1) << out;
  EXPECT_NE(out.find(dir), std::string::npos) << out;
  EXPECT_NE(out.find("directory"), std::string::npos) << out;
}

}  // namespace
