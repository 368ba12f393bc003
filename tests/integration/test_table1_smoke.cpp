// Smoke test of `throwkit bench table1`: a handful of throws for the ball config; the outputs
// exist, the per-throw records agree with the summary (counts add up, success rate and landing
// error statistics recomputed from the records), targets lie in the D4.5 experiment range, and bad
// input exits 1 with a message naming the option.
#include <gtest/gtest.h>

#include "cli_util.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

namespace {

const std::string kSrc = THROWKIT_SOURCE_DIR;

using throwkit::test::run;

using throwkit::test::slurp;

}  // namespace

TEST(Table1Smoke, OutputsExistAndCountsAddUp) {
  namespace fs = std::filesystem;
  const fs::path out = fs::path(THROWKIT_BINARY_DIR) / "table1_smoke";
  fs::remove_all(out);
  const int n = 6;
  int code = 0;
  const std::string log = run(std::string(THROWKIT_CLI) + " bench table1 --configs " + kSrc +
                                  "/configs/panda_ball.yaml --throws " + std::to_string(n) + " --seed 3 --out " +
                                  out.string() + " --json",
                              code);
  ASSERT_EQ(code, 0) << log;
  for (const char* f : {"table1.json", "table1.md", "panda_ball_scatter.svg", "panda_ball_map.svg"})
    ASSERT_TRUE(fs::exists(out / f)) << f << "\n" << log;
  const std::string md = slurp(out / "table1.md");
  EXPECT_NE(md.find("| panda_ball | ball |"), std::string::npos) << md;
  EXPECT_NE(md.find("88 %"), std::string::npos) << md;  // the D4.5 reference column
  EXPECT_NE(slurp(out / "panda_ball_scatter.svg").find("</svg>"), std::string::npos);

  const auto j = nlohmann::json::parse(slurp(out / "table1.json"));
  ASSERT_EQ(j["configs"].size(), 1u);
  const auto& c = j["configs"][0];
  EXPECT_EQ(c["object"], "ball");
  ASSERT_EQ(c["per_throw"].size(), static_cast<size_t>(n));
  const int feasible = c["feasible"], infeasible = c["infeasible"], errors = c["planner_errors"],
            simulated = c["simulated"], unstable = c["unstable"], successes = c["successes"];
  EXPECT_EQ(feasible + infeasible + errors, n);
  EXPECT_EQ(simulated, feasible);
  EXPECT_LE(successes + unstable, simulated);

  int f2 = 0, s2 = 0, u2 = 0, landed = 0;
  double sum = 0;
  for (const auto& t : c["per_throw"]) {
    const double x = t["target"][0], y = t["target"][1], z = t["target"][2], d = t["distance"];
    EXPECT_NEAR(std::hypot(x, y), d, 2e-6) << t.dump();
    EXPECT_GE(d, 0.6) << t.dump();
    EXPECT_LE(d, 1.3) << t.dump();
    EXPECT_GE(z, -0.3) << t.dump();
    EXPECT_LE(z, -0.05) << t.dump();
    if (!t["feasible"].get<bool>()) {
      EXPECT_FALSE(t["reason"].get<std::string>().empty()) << t.dump();
      EXPECT_FALSE(t["simulated"].get<bool>());
      continue;
    }
    ++f2;
    ASSERT_TRUE(t["simulated"].get<bool>()) << t.dump();
    const double delay = t["release_delay"], m = t["mass_scale"], dr = t["drag_scale"];
    EXPECT_GE(delay, 0.0) << t.dump();
    EXPECT_LE(delay, 0.2) << t.dump();
    EXPECT_NEAR(m, 1.0, 0.1 + 1e-12) << t.dump();
    EXPECT_NEAR(dr, 1.0, 0.2 + 1e-12) << t.dump();
    if (!t["sim_ok"].get<bool>()) {
      ++u2;
      continue;
    }
    ++landed;
    sum += t["landing_error"].get<double>();
    const double lx = t["landing_box_frame"][0], ly = t["landing_box_frame"][1];
    EXPECT_NEAR(std::hypot(lx, ly), t["landing_error"].get<double>(), 2e-6) << t.dump();
    if (t["in_box"].get<bool>()) ++s2;
  }
  EXPECT_EQ(f2, feasible);
  EXPECT_EQ(s2, successes);
  EXPECT_EQ(u2, unstable);
  if (simulated > 0) {
    EXPECT_NEAR(c["success_rate_simulated"].get<double>(), double(successes) / simulated, 1e-6);
  }
  EXPECT_NEAR(c["success_rate_all_targets"].get<double>(), double(successes) / n, 1e-6);
  if (landed > 0) {
    EXPECT_NEAR(c["landing_error_m"]["mean"].get<double>(), sum / landed, 1e-6);  // JSON numbers: 6 decimals
  }
}

TEST(Table1Smoke, BadInputFailsNamingIt) {
  int code = 0;
  std::string out = run(std::string(THROWKIT_CLI) + " bench table1 --throws 0 --out /tmp/throwkit_table1_bad", code);
  EXPECT_NE(code, 0) << out;  // CLI11's range check (its own exit code)
  EXPECT_NE(out.find("--throws"), std::string::npos) << out;
  out = run(std::string(THROWKIT_CLI) + " bench table1 --configs /nonexistent.yaml --throws 1 --out /tmp/throwkit_table1_bad",
            code);
  EXPECT_EQ(code, 1) << out;
  EXPECT_NE(out.find("/nonexistent.yaml"), std::string::npos) << out;
}
