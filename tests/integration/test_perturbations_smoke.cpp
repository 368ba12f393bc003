// Smoke test of `throwkit bench perturbations`: a few targets of the ball config; the outputs
// exist, every row's statistics are recomputed from its per-throw landing errors, the rows throw
// the same plans (same thrown count), the nominal row (no perturbation; the MuJoCo flight with
// fluid drag against the planner's gravity model) lands in the box, and bad input exits 1 naming
// the problem.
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

TEST(PerturbationsSmoke, RowsArePairedAndStatisticsAddUp) {
  namespace fs = std::filesystem;
  const fs::path out = fs::path(THROWKIT_BINARY_DIR) / "perturbations_smoke";
  fs::remove_all(out);
  int code = 0;
  const std::string log = run(std::string(THROWKIT_CLI) + " bench perturbations --configs " + kSrc +
                                  "/configs/panda_ball.yaml --targets 4 --seed 1 --out " + out.string() + " --json",
                              code);
  ASSERT_EQ(code, 0) << log;
  for (const char* f : {"perturbations.json", "perturbations.md", "panda_ball_perturbations.svg"})
    ASSERT_TRUE(fs::exists(out / f)) << f << "\n" << log;
  EXPECT_NE(slurp(out / "panda_ball_perturbations.svg").find("</svg>"), std::string::npos);
  const auto j = nlohmann::json::parse(slurp(out / "perturbations.json"));
  ASSERT_EQ(j["configs"].size(), 1u);
  const auto& c = j["configs"][0];
  const int feasible = c["feasible"];
  ASSERT_GT(feasible, 0) << "no feasible target among the first 4 of seed 1:\n" << log;
  const auto& rows = c["rows"];
  ASSERT_EQ(rows.size(), 6u);
  EXPECT_EQ(rows[0]["perturbation"], "nominal");
  EXPECT_EQ(rows[5]["perturbation"], "all");
  for (const auto& r : rows) {
    SCOPED_TRACE(r["perturbation"].get<std::string>());
    EXPECT_EQ(r["thrown"].get<int>(), feasible);
    const auto errs = r["landing_errors"].get<std::vector<double>>();
    ASSERT_EQ(static_cast<int>(errs.size()), feasible - r["unstable"].get<int>());
    double sum = 0, mx = 0;
    for (double e : errs) sum += e, mx = std::max(mx, e);
    EXPECT_NEAR(r["landing_error_mean"].get<double>(), sum / errs.size(), 1e-6);  // JSON numbers: 6 decimals
    EXPECT_NEAR(r["landing_error_max"].get<double>(), mx, 1e-12);
  }
  // Without perturbations the plan's throw lands in the box in the simulator.
  EXPECT_EQ(rows[0]["in_box"].get<int>(), feasible) << rows[0].dump();
  EXPECT_EQ(rows[0]["unstable"].get<int>(), 0);
}

TEST(PerturbationsSmoke, BadInputExitsOne) {
  int code = 0;
  std::string log = run(std::string(THROWKIT_CLI) + " bench perturbations --configs " + kSrc +
                            "/configs/panda_pneumatic_pollen.yaml --targets 1 --out /tmp/throwkit_pert_bad",
                        code);
  EXPECT_EQ(code, 1) << log;
  EXPECT_NE(log.find("panda_pneumatic_pollen.yaml"), std::string::npos) << log;
  log = run(std::string(THROWKIT_CLI) + " bench perturbations --targets 0", code);
  EXPECT_EQ(code, 1) << log;
  EXPECT_NE(log.find("--targets"), std::string::npos) << log;
}
