// The mounting surface (the table the arm stands on) against the target box and against the
// object's flight (issue 24): a target box that intersects the surface is an invalid query with a
// reason naming the surface, and a release whose flight passes through the surface on its way to
// the opening is rejected by the landing check, whatever the landing point. The geometry here is
// recomputed independently (closed-form ballistic flight, the configs' table extents).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "cli_util.hpp"
#include "throwkit/config.hpp"
#include "throwkit/environment.hpp"
#include "throwkit/error.hpp"
#include "throwkit/planner.hpp"

using namespace throwkit;

namespace {
const std::string kSrc = THROWKIT_SOURCE_DIR;

struct Fixture {
  std::shared_ptr<Setup> setup;
  std::unique_ptr<Planner> planner;
  explicit Fixture(const std::string& cfg) {
    Config c = load_config(kSrc + "/" + cfg);
    setup = make_setup(c, SetupOptions{.progress = false});
    planner = std::make_unique<Planner>(setup, load_planner_options(c));
  }
};

Fixture& ball() {
  static Fixture f("configs/panda_ball.yaml");
  return f;
}

// Closed-form point of a gravity-only flight at time t.
Eigen::Vector3d ballistic(const Eigen::Vector3d& p, const Eigen::Vector3d& v, double t, double g = 9.81) {
  return p + v * t - Eigen::Vector3d(0, 0, 0.5 * g * t * t);
}
}  // namespace

// The case: the box opening at (0.25, 0.25, -0.3) stands inside the 0.6 x 0.6 m table
// (x, y in [-0.3, 0.3], z in [-0.8, 0]); before, panda_ball and panda_box returned feasible.
TEST(MountingSurface, TargetBoxInsideTheTableIsAnInvalidQuery) {
  for (const char* cfg : {"configs/panda_ball.yaml", "configs/panda_box.yaml"}) {
    SCOPED_TRACE(cfg);
    Fixture f(cfg);
    const ThrowPlan p = f.planner->plan(f.planner->make_query({0.25, 0.25, -0.3}));
    EXPECT_FALSE(p.feasible);
    EXPECT_EQ(p.status, PlanStatus::invalid_query);
    EXPECT_NE(p.reason.find("mounting surface"), std::string::npos) << p.reason;
    EXPECT_EQ(p.trajectory.duration(), 0.0);
  }
}

// The box test itself against hand-worked cases: the table's top face at z = 0, sides at +-0.3 m.
TEST(MountingSurface, TargetBoxIntersectionCases) {
  const Environment& env = ball().setup->config.env;
  TargetBox b = env.box;  // 0.33 x 0.23 opening, yaw 0
  const double depth = env.box_depth;  // 0.15
  auto hits = [&](Eigen::Vector3d c, double yaw = 0) {
    b.center = c;
    b.yaw = yaw;
    return !target_box_conflict(env.mounting, b, depth).empty();
  };
  EXPECT_TRUE(hits({0.25, 0.25, -0.3}));
  EXPECT_TRUE(hits({0.0, 0.0, -0.5}));          // wholly inside
  EXPECT_TRUE(hits({0.45, 0.0, -0.2}));         // x from 0.285: 1.5 cm into the side
  EXPECT_FALSE(hits({0.47, 0.0, -0.2}));        // x from 0.305: clear of the side
  EXPECT_FALSE(hits({0.0, 0.0, 0.15}));         // standing on the table top (bottom at z = 0)
  EXPECT_TRUE(hits({0.0, 0.0, 0.14}));          // 1 cm into the top
  EXPECT_FALSE(hits({0.0, 0.0, -0.95}));        // wholly below the table's bottom face (z = -0.8)
  EXPECT_FALSE(hits({0.9, 0.3, -0.2}));         // the config's default target
  // yawed 90 degrees: the 0.33 m side along y, x half-extent 0.115
  EXPECT_FALSE(hits({0.42, 0.0, -0.2}, M_PI / 2));
  EXPECT_TRUE(hits({0.40, 0.0, -0.2}, M_PI / 2));
  // yawed 45 degrees beyond the corner (0.3, 0.3), its long side along the diagonal: the
  // bounding boxes overlap (x half-extent (0.165 + 0.115) / sqrt(2) = 0.198) but along the
  // diagonal the box reaches only 0.165 m from its centre
  const double s2 = std::sqrt(2.0);
  EXPECT_FALSE(hits({0.3 + 0.175 / s2, 0.3 + 0.175 / s2, -0.2}, M_PI / 4));
  EXPECT_TRUE(hits({0.3 + 0.155 / s2, 0.3 + 0.155 / s2, -0.2}, M_PI / 4));
  // a plane surface at z = 0: a box standing on it is fine, one reaching below it is not
  MountingSurface plane;
  plane.type = MountingSurface::Type::Plane;
  plane.height = 0.0;
  b.yaw = 0;
  b.center = {0.9, 0, 0.15};
  EXPECT_TRUE(target_box_conflict(plane, b, depth).empty());
  b.center = {0.9, 0, 0.1};
  const std::string why = target_box_conflict(plane, b, depth);
  EXPECT_NE(why.find("mounting surface"), std::string::npos) << why;
}

// A release above the table thrown forward and down: the closed-form flight falls onto the table
// top (z = 0 at t = 0.143 s, x = 0.064 m) and reaches the opening height -0.6 m at x = 0.5 m,
// inside a box standing clear of the table. The box rim check alone calls it in the box; with the
// surface it is rejected, with the time of contact.
TEST(MountingSurface, FlightThroughTheTableIsRejectedByTheLandingCheck) {
  const throwkit::Setup& s = *ball().setup;
  TargetBox box = s.config.env.box;
  box.center = {0.5, 0.0, -0.6};
  ASSERT_TRUE(target_box_conflict(s.config.env.mounting, box, s.config.env.box_depth).empty());
  const Eigen::Vector3d p(-0.2, 0.0, 0.1), v(1.85, 0.0, 0.0);
  // independent: where the flight crosses the table top and the opening height
  const double t_top = std::sqrt(2 * 0.1 / 9.81), t_open = std::sqrt(2 * 0.7 / 9.81);
  ASSERT_LT(std::abs(ballistic(p, v, t_top).x()), 0.3);
  ASSERT_NEAR(ballistic(p, v, t_open).x(), 0.5, 0.01);

  const LandingCheck rim = check_landing(*s.flight, s.object, box, p, v);
  EXPECT_TRUE(rim.in_box) << "margin " << rim.margin;
  EXPECT_TRUE(std::isnan(rim.surface_contact));

  const LandingCheck lc = check_landing(*s.flight, s.object, box, p, v, 0.0, &s.config.env.mounting);
  EXPECT_FALSE(lc.in_box);
  ASSERT_FALSE(std::isnan(lc.surface_contact));
  // the ball's lowest point (centre - radius) reaches z = 0 slightly before its centre does
  const double r = s.object.half_size();
  const double t_touch = std::sqrt(2 * (0.1 - r) / 9.81);
  EXPECT_NEAR(lc.surface_contact, t_touch, 0.01);

  // the same flight released higher clears the table edge: kept
  const Eigen::Vector3d p2(0.25, 0.0, 0.3), v2(0.6, 0.0, 0.0);
  box.center = ballistic(p2, v2, std::sqrt(2 * 0.9 / 9.81));
  box.center.z() = -0.6;
  const LandingCheck ok = check_landing(*s.flight, s.object, box, p2, v2, 0.0, &s.config.env.mounting);
  EXPECT_TRUE(std::isnan(ok.surface_contact));
  EXPECT_TRUE(ok.in_box) << ok.margin;
}

// Targets just beside the table and below its top: every plan's flight, flown by the closed form,
// stays clear of the table (its bounding sphere outside the table box), and every rejection by the
// surface is recorded as a landing rejection of its own quantity.
TEST(MountingSurface, PlansBesideTheTableFlyClearOfIt) {
  auto& f = ball();
  const MountingSurface& ms = f.setup->config.env.mounting;
  const double r = f.setup->object.half_size();
  int feasible = 0, surface_rejections = 0;
  for (double y : {-0.2, 0.0, 0.2})
    for (double z : {-0.3, -0.5, -0.65}) {
      const Eigen::Vector3d target(0.5, y, z);
      SCOPED_TRACE("target " + std::to_string(y) + ", " + std::to_string(z));
      const ThrowPlan p = f.planner->plan(f.planner->make_query(target));
      for (const RejectionCount& rc : p.rejections)
        if (rc.first.quantity == Quantity::mounting_surface) {
          ++surface_rejections;
          EXPECT_EQ(rc.first.stage, Stage::landing);
          EXPECT_NE(rc.first.detail.find("mounting surface"), std::string::npos) << rc.first.detail;
        }
      if (!p.feasible) continue;
      ++feasible;
      for (double t = 0; t < 2; t += 0.001) {
        const Eigen::Vector3d o = ballistic(p.release.position, p.release.velocity, t);
        if (o.z() < z) break;
        const Eigen::Vector3d d = (o - ms.box_center).cwiseAbs() - 0.5 * ms.box_size;
        const double dist = d.cwiseMax(0.0).norm() + std::min(d.maxCoeff(), 0.0);
        ASSERT_GT(dist, r - 0.003) << "flight touches the table at t = " << t;
      }
    }
  std::printf("feasible %d of 9, surface rejections %d\n", feasible, surface_rejections);
  EXPECT_GT(feasible, 0);
}

// The CLI: exit 2 with the status and the mounting surface named.
TEST(MountingSurface, CliExitsTwoForATargetInTheTable) {
  int code = 0;
  const std::string out = throwkit::test::run(std::string(THROWKIT_CLI) + " plan --config " + kSrc +
                                                  "/configs/panda_ball.yaml --target 0.25,0.25,-0.3",
                                              code);
  EXPECT_EQ(code, 2) << out;
  EXPECT_NE(out.find("invalid_query"), std::string::npos) << out;
  EXPECT_NE(out.find("mounting surface"), std::string::npos) << out;
}

// Issue 24: an absurd box opening (1e9 m) or target (1e7 m away) is a malformed query (an Error
// with the limit), not a plan that lands "in the box" anywhere.
TEST(PlannerQuery, AbsurdBoxOpeningAndTargetAreRefused) {
  auto& f = ball();
  ThrowQuery q = f.planner->make_query({0.9, 0.3, -0.2});
  q.box.size = {1e9, 0.23};
  try {
    f.planner->plan(q);
    ADD_FAILURE() << "no error for a 1e9 m opening";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("10.0] m"), std::string::npos) << e.what();
  }
  q = f.planner->make_query({1e7, 0.0, -0.2});
  EXPECT_THROW(f.planner->plan(q), Error);
  q = f.planner->make_query({0.9, 0.3, -0.2});
  q.box.size = {0.0, 0.23};
  EXPECT_THROW(f.planner->plan(q), Error);
}
