// Issue 7 acceptance, finger: over seeded targets across the D4.5 experiment range (box 0.6-1.3 m
// from the arm base, 0.05-0.3 m below it, any azimuth), every feasible delay-robust plan of the
// ball and the cardboard box
//   - reports a tolerated window covering the object's configured delay window
//     (command time + [release_delay min, max], objects/*.yaml), and
//   - really tolerates it: releases sampled across that window, taken from the trajectory's tool
//     state at those instants and flown forward with the config's own flight model (gravity for
//     the ball, drag for the box), all cross the opening height inside the opening shrunk by the
//     object's half size;
//   - is verified (every joint limit, torque, Cartesian speed cap) and passes the config's
//     checking plugins (FCL along the whole trajectory).
// It also requires the robust planner to be feasible for a large share of the range (the
// non-robust planner's share on the same targets is printed next to it): a gravity-following
// mode feasible only for a few targets would pass the per-plan checks vacuously. For the
// infeasible targets it prints how many candidates each stage rejected (plan.rejections).
// THROWKIT_ROBUST_TARGETS=N runs N targets per object instead of 40 (e.g. 200 for the report).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <map>
#include <random>
#include <sstream>

#include "throwkit/config.hpp"
#include "throwkit/planner.hpp"
#include "throwkit/verifier.hpp"

using namespace throwkit;

namespace {
const std::string kSrc = THROWKIT_SOURCE_DIR;

struct Tally {
  int targets = 0, feasible = 0, covering = 0;
  std::map<std::string, std::pair<int, int>> stages;  // stage -> (candidates, targets)
};

std::vector<Eigen::Vector3d> experiment_targets(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> dist(0.6, 1.3), height(-0.3, -0.05), az(-M_PI, M_PI);
  std::vector<Eigen::Vector3d> out;
  for (int i = 0; i < n; ++i) {
    const double r = dist(rng), th = az(rng), z = height(rng);
    out.emplace_back(r * std::cos(th), r * std::sin(th), z);
  }
  return out;
}

std::string str(const Eigen::Vector3d& t) {
  char b[96];
  std::snprintf(b, sizeof b, "(%.4f, %.4f, %.4f)", t.x(), t.y(), t.z());
  return b;
}

Tally check_config(const std::string& cfg_name, const std::vector<Eigen::Vector3d>& targets) {
  Tally tally;
  Config cfg = load_config(kSrc + "/configs/" + cfg_name);
  auto setup = make_setup(cfg, SetupOptions{.progress = false});
  PlannerOptions opt = load_planner_options(cfg);
  EXPECT_TRUE(opt.robust) << cfg_name;
  Planner planner(setup, opt);
  RobotWorkspace ws(setup->robot);
  const ObjectModel& obj = setup->object;
  VerifyOptions vopt;
  vopt.payload_mass = obj.mass;
  for (const Eigen::Vector3d& target : targets) {
    ++tally.targets;
    const ThrowQuery query = planner.make_query(target);
    ThrowPlan p = planner.plan(query);
    if (!p.feasible) {
      for (const RejectionCount& r : p.rejections) {
        std::ostringstream kind;  // e.g. "trajectory planner/gravity_following [window] acceleration"
        kind << to_string(r.first.stage) << ' ' << r.first.source;
        if (r.first.part != MotionPart::none) kind << " [" << to_string(r.first.part) << ']';
        kind << ' ' << to_string(r.first.quantity);
        auto& e = tally.stages[kind.str()];
        e.first += r.count;
        e.second += 1;
      }
      if (p.rejections.empty()) tally.stages[std::string(to_string(p.status))].second += 1;
      continue;
    }
    ++tally.feasible;
    SCOPED_TRACE(cfg_name + " target " + str(target));
    EXPECT_TRUE(p.release.gravity_following);
    // the required window is the configured one: command time + [delay min, delay max]
    EXPECT_NEAR(p.release.required_begin, p.command.command_time + obj.release_delay_min, 1e-9);
    EXPECT_NEAR(p.release.required_end, p.command.command_time + obj.release_delay_max, 1e-9);
    const bool covers = p.release.window_begin <= p.release.required_begin + 1e-9 &&
                        p.release.window_end >= p.release.required_end - 1e-9;
    EXPECT_TRUE(covers) << "tolerated [" << p.release.window_begin << ", " << p.release.window_end
                        << "], required [" << p.release.required_begin << ", " << p.release.required_end << "]";
    tally.covering += covers;
    // verified: limits, torque, Cartesian cap; and the checking plugins (FCL)
    auto viol = verify(p.trajectory, setup->robot, vopt);
    EXPECT_FALSE(viol.has_value()) << (viol ? viol->message() : "");
    for (const auto& f : setup->feasibility) {
      if (!f->capabilities().checks) continue;
      CheckResult cr = f->check(query, p.candidate, &p.trajectory);
      EXPECT_TRUE(cr.ok) << f->alias() << ": " << cr.reason;
    }
    // releases across the configured window, flown with the config's flight model
    const double hx = 0.5 * p.box.size.x() - obj.half_size(), hy = 0.5 * p.box.size.y() - obj.half_size();
    for (int k = 0; k <= 25; ++k) {
      const double t = p.release.required_begin + (p.release.required_end - p.release.required_begin) * k / 25.0;
      Eigen::Vector3d pos, vel;
      release_state_at(*setup, ws, p.trajectory, t, pos, vel);
      const double tf = setup->flight->time_to_height({pos, vel}, target.z(), 10.0);
      EXPECT_GT(tf, 0) << "release at t = " << t << " never reaches the opening height";
      if (!(tf > 0)) continue;
      const Eigen::Vector3d land = setup->flight->propagate({pos, vel}, tf).p;
      // in the opening's frame (yawed about z)
      const double dx = land.x() - target.x(), dy = land.y() - target.y();
      const double cy = std::cos(p.box.yaw), sy = std::sin(p.box.yaw);
      EXPECT_LE(std::abs(cy * dx + sy * dy), hx + 1e-6) << "release at t = " << t << " lands at " << str(land);
      EXPECT_LE(std::abs(-sy * dx + cy * dy), hy + 1e-6) << "release at t = " << t << " lands at " << str(land);
    }
  }
  return tally;
}

int feasible_count(const std::string& cfg_name, const std::vector<Eigen::Vector3d>& targets) {
  Config cfg = load_config(kSrc + "/configs/" + cfg_name);
  auto setup = make_setup(cfg, SetupOptions{.progress = false});
  Planner planner(setup, load_planner_options(cfg));
  int n = 0;
  for (const auto& t : targets) n += planner.plan(planner.make_query(t)).feasible;
  return n;
}

void run(const std::string& robust_cfg, const std::string& plain_cfg, unsigned seed) {
  const char* env = std::getenv("THROWKIT_ROBUST_TARGETS");
  const auto targets = experiment_targets(env ? std::max(1, std::atoi(env)) : 40, seed);
  const Tally t = check_config(robust_cfg, targets);
  const int plain = feasible_count(plain_cfg, targets);
  std::printf("%s: %d of %d targets feasible, %d covering the configured window; %s: %d feasible\n",
              robust_cfg.c_str(), t.feasible, t.targets, t.covering, plain_cfg.c_str(), plain);
  for (const auto& [stage, e] : t.stages)
    std::printf("  infeasible: %-45s %5d candidates on %3d targets\n", stage.c_str(), e.first, e.second);
  EXPECT_EQ(t.covering, t.feasible);
  // the robust share stays near the non-robust one (measured 43 vs 42 of 60 seeded targets)
  EXPECT_GE(t.feasible, t.targets / 2);
  EXPECT_GE(t.feasible, plain * 3 / 4);
}
}  // namespace

TEST(RobustCoverage, BallOverTheExperimentRange) { run("panda_ball_robust.yaml", "panda_ball.yaml", 11); }

TEST(RobustCoverage, CardboardBoxOverTheExperimentRange) {
  run("panda_box_robust.yaml", "panda_box.yaml", 12);
}
