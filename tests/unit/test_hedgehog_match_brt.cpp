// The matcher's fast path with a BRT against the exact path, by dense sampling with fixed seeds:
//  - Brt::required_speed_core gives the same status, speed, flight time and landing velocity as
//    Brt::required_speed, bit for bit;
//  - Brt::speed_lower_bounds equals the single-patch Brt::speed_lower_bound, and is a lower bound
//    of every InTube required_speed in its patch (the property the matcher's rejection rests on);
//  - Brt::landing_possible is 1 for every patch with an InTube required_speed sample (the matcher
//    sets the bound to +inf where it is 0);
//  - the table form with speed bounds (prepare_match with the BRT) returns the same candidates and
//    the same reason as the table form without them, and the same candidates as the per-query
//    reference form (reference::match_direct, full required_speed, no bounds);
//  - match()'s fixed-base search (exact aim and BRT look-up only for entries whose margin bound
//    can still make the hand-over, best-first) returns bit for bit the candidates (q, qd, release,
//    landing, margin, order, count) and the reason of the reference that evaluates every entry in
//    table order (reference::match_table_order), over 200 seeded targets in the D4.5 experiment
//    range and 60 outside it, with 16 and 64 candidates, with and without the BRT.
// Failing inputs are printed.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "brt_test_util.hpp"
#include "reference/matcher/matcher_reference.hpp"
#include "throwkit/robot_model.hpp"
#include "throwkit_apps/experiment_range.hpp"
#include "throwkit_hedgehog/hedgehog.hpp"
#include "throwkit_hedgehog/matcher.hpp"

namespace {
using namespace throwkit;
using namespace throwkit::hedgehog;

const RobotModel& panda() {
  static RobotModel m = load_robot_model(THROWKIT_SOURCE_DIR "/robots/panda/panda.urdf",
                                         THROWKIT_SOURCE_DIR "/robots/panda/panda.limits.yaml");
  return m;
}

const test::BuiltBrt& gravity_brt() { return test::built_brt("flight/gravity", "ball"); }

bool same_bits(double a, double b) { return (std::isnan(a) && std::isnan(b)) || a == b; }

TEST(BrtFastQuery, CoreEqualsFull) {
  const Brt& brt = *gravity_brt().brt;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> R(-4.5, 0.2), Z(-1.6, 3.1), G(-0.6, 1.6);
  int in_tube = 0;
  for (int i = 0; i < 200000; ++i) {
    const double r = R(rng), z = Z(rng), g = G(rng);
    const RequiredSpeed a = brt.required_speed(r, z, g), b = brt.required_speed_core(r, z, g);
    ASSERT_EQ(a.status, b.status) << "r=" << r << " z=" << z << " gamma=" << g;
    ASSERT_TRUE(same_bits(a.speed, b.speed) && same_bits(a.flight_time, b.flight_time) &&
                same_bits(a.landing_rd, b.landing_rd) && same_bits(a.landing_zd, b.landing_zd))
        << "r=" << r << " z=" << z << " gamma=" << g << ": " << a.speed << " vs " << b.speed;
    in_tube += a.in_tube();
  }
  std::printf("in tube: %d of 200000\n", in_tube);
  EXPECT_GT(in_tube, 10000);
}

TEST(BrtFastQuery, SpeedLowerBoundHoldsOnDenseSamples) {
  const Brt& brt = *gravity_brt().brt;
  const BrtIndexGrid& g = brt.params().index;
  const double dd = 0.01;
  const int nd = 400;
  std::vector<double> row(nd);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  int checked = 0, tight = 0;
  double worst_gap = 0;  // largest (speed - bound) / speed seen among bins with finite bounds
  // Hedgehog pitches (20..70 deg by 5) and random ones; every z cell the matcher meets and more.
  std::vector<double> gammas;
  for (int k = 0; k <= 10; ++k) gammas.push_back((20.0 + 5 * k) * M_PI / 180);
  for (int k = 0; k < 6; ++k) gammas.push_back(-0.5 + 2.0 * U(rng));
  for (int iz = 20; iz < brt.index_nz() - 1; iz += 3)
    for (double gamma : gammas) {
      brt.speed_lower_bounds(dd, nd, iz, gamma, row.data());
      for (int k = 0; k < nd; k += 7) {
        const double single = brt.speed_lower_bound(k * dd - 1e-9, (k + 1) * dd + 1e-9, iz, gamma);
        ASSERT_TRUE(same_bits(single, row[k])) << "iz=" << iz << " gamma=" << gamma << " bin " << k
                                               << ": batch " << row[k] << " single " << single;
      }
      for (int k = 0; k < nd; ++k) {
        for (int s = 0; s < 6; ++s) {
          // corners and interior points of the patch
          // (the matcher takes both cells' bounds within 1e-7 of a cell boundary, so the z
          // corners stay 1e-6 inside the cell)
          const double fd = s < 2 ? s : U(rng);
          const double fz = s == 0 || s == 2 ? 1e-6 : (s == 1 || s == 3 ? 1 - 1e-6 : U(rng));
          const double d = (k + fd) * dd;
          const double z = g.z_min + (iz + fz) * g.z_step;
          const RequiredSpeed rs = brt.required_speed(-d, z, gamma);
          if (!rs.in_tube()) continue;
          ++checked;
          ASSERT_LE(row[k], rs.speed) << "bound above the required speed: d=" << d << " z=" << z
                                      << " gamma=" << gamma << " iz=" << iz << " bin " << k;
          worst_gap = std::max(worst_gap, (rs.speed - row[k]) / rs.speed);
          tight += rs.speed - row[k] < 0.05 * rs.speed;
        }
      }
    }
  std::printf("checked %d in-tube samples; %d within 5%% of their bound; largest gap %.3f\n", checked,
              tight, worst_gap);
  EXPECT_GT(checked, 10000);
  EXPECT_GT(tight, checked / 2);  // a bound of 0 everywhere would pass the inequality, not this
}

TEST(BrtFastQuery, LandingPossibleHoldsOnDenseSamples) {
  // Brt::landing_possible says 0 only for patches where no required_speed query is InTube; the
  // matcher's bound is +inf there. Dense samples of every patch (corners and interior points).
  const Brt& brt = *gravity_brt().brt;
  const BrtIndexGrid& g = brt.params().index;
  const double dd = 0.01;
  const int nd = 400;
  std::vector<std::uint8_t> flag(nd);
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  std::vector<double> gammas;
  for (int k = 0; k <= 10; ++k) gammas.push_back((20.0 + 5 * k) * M_PI / 180);
  for (int k = 0; k < 6; ++k) gammas.push_back(-0.5 + 2.0 * U(rng));
  long in_tube = 0, impossible_bins = 0, bins = 0, sampled_in_impossible = 0;
  for (int iz = 20; iz < brt.index_nz() - 1; iz += 2)
    for (double gamma : gammas) {
      brt.landing_possible(dd, nd, iz, gamma, flag.data());
      for (int k = 0; k < nd; ++k) {
        ++bins;
        impossible_bins += !flag[k];
        for (int s = 0; s < 8; ++s) {
          const double fd = s < 2 ? s : U(rng);
          const double fz = s == 0 || s == 2 ? 1e-6 : (s == 1 || s == 3 ? 1 - 1e-6 : U(rng));
          const double d = (k + fd) * dd;
          const double z = g.z_min + (iz + fz) * g.z_step;
          const RequiredSpeed rs = brt.required_speed(-d, z, gamma);
          sampled_in_impossible += !flag[k];
          if (!rs.in_tube()) continue;
          ++in_tube;
          ASSERT_TRUE(flag[k]) << "InTube query in a patch said impossible: d=" << d << " z=" << z
                               << " gamma=" << gamma << " iz=" << iz << " bin " << k;
        }
      }
    }
  std::printf("%ld in-tube samples, all in possible patches; %ld of %ld patches impossible (%ld samples)\n",
              in_tube, impossible_bins, bins, sampled_in_impossible);
  EXPECT_GT(in_tube, 10000);
  EXPECT_GT(impossible_bins, bins / 10);  // all-1 flags would pass the inequality, not this
}

TEST(HedgehogMatchBrt, BoundsChangeNothing) {
  const RobotModel& m = panda();
  HedgehogParams P;
  P.samples = 20000;
  P.threads = 2;
  auto hh = Hedgehog::build(m, P);
  const auto& b = gravity_brt();
  const FlightModel& flight = *b.fx->flight;
  MatcherParams mp;
  auto plain = prepare_match(*hh, m, mp);
  auto bounded = prepare_match(*hh, m, mp, b.brt.get());
  ASSERT_FALSE(bounded->speed_lb.empty());
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> dist(0.3, 2.0), height(-0.5, 0.3), az(-M_PI, M_PI);
  int total = 0, empty = 0;
  for (int i = 0; i < 80; ++i) {
    const double r = dist(rng), z = height(rng), th = az(rng);
    ThrowQuery q;
    q.box.center = Eigen::Vector3d(r * std::cos(th), r * std::sin(th), z);
    q.current = JointState::zeros(m.total_dof());
    SCOPED_TRACE("target r=" + std::to_string(r) + " z=" + std::to_string(z) + " az=" + std::to_string(th));
    ProposalResult fast = match(*hh, *bounded, m, flight, b.brt.get(), mp, q, "t");
    ProposalResult slow = match(*hh, *plain, m, flight, b.brt.get(), mp, q, "t");
    ProposalResult direct = reference::match_direct(*hh, m, flight, b.brt.get(), mp, q, "t");
    EXPECT_EQ(fast.reason, slow.reason);
    ASSERT_EQ(fast.candidates.size(), slow.candidates.size());
    ASSERT_EQ(fast.candidates.size(), direct.candidates.size()) << fast.reason << " | " << direct.reason;
    for (size_t k = 0; k < fast.candidates.size(); ++k) {
      const ThrowCandidate &a = fast.candidates[k], &c = slow.candidates[k], &d = direct.candidates[k];
      EXPECT_EQ(a.q, c.q) << "candidate " << k;
      EXPECT_EQ(a.qd, c.qd) << "candidate " << k;
      EXPECT_EQ(a.release_velocity, c.release_velocity) << "candidate " << k;
      EXPECT_EQ(a.speed_margin, c.speed_margin) << "candidate " << k;
      EXPECT_LT((a.q - d.q).cwiseAbs().maxCoeff(), 1e-9) << "candidate " << k;
      EXPECT_LT((a.release_velocity - d.release_velocity).norm(), 1e-6) << "candidate " << k;
    }
    total += static_cast<int>(fast.candidates.size());
    empty += fast.candidates.empty();
  }
  std::printf("candidates compared: %d, queries without candidates: %d of 80\n", total, empty);
  EXPECT_GT(total, 0);
  EXPECT_GT(empty, 0);  // the range reaches infeasible targets too (reasons compared)
}

void expect_same_bits(const ProposalResult& a, const ProposalResult& b) {
  EXPECT_EQ(a.reason, b.reason);
  ASSERT_EQ(a.candidates.size(), b.candidates.size()) << a.reason << " | " << b.reason;
  for (size_t k = 0; k < a.candidates.size(); ++k) {
    const ThrowCandidate &x = a.candidates[k], &y = b.candidates[k];
    SCOPED_TRACE("candidate " + std::to_string(k));
    EXPECT_EQ(x.q, y.q);
    EXPECT_EQ(x.qd, y.qd);
    EXPECT_EQ(x.phi, y.phi);
    EXPECT_EQ(x.gamma, y.gamma);
    EXPECT_EQ(x.release_position, y.release_position);
    EXPECT_EQ(x.release_velocity, y.release_velocity);
    EXPECT_EQ(x.predicted_landing, y.predicted_landing);
    EXPECT_EQ(x.speed_margin, y.speed_margin);
    EXPECT_EQ(x.base_pose.has_value(), y.base_pose.has_value());
    EXPECT_EQ(x.source, y.source);
  }
}

TEST(HedgehogMatchBrt, LazyEqualsExactOrder) {
  const RobotModel& m = panda();
  HedgehogParams P;
  P.samples = 20000;
  P.threads = 2;
  auto hh = Hedgehog::build(m, P);
  const auto& b = gravity_brt();
  const FlightModel& flight = *b.fx->flight;
  MatcherParams mp;
  auto table = prepare_match(*hh, m, mp, b.brt.get());
  ASSERT_FALSE(table->usable.empty());
  std::mt19937 rng(5);
  const experiments::ExperimentRange R;
  std::uniform_real_distribution<double> dist(R.distance_min, R.distance_max), height(R.height_min, R.height_max),
      az(-M_PI, M_PI);
  std::uniform_real_distribution<double> far_dist(0.0, 3.5), far_height(-1.2, 1.2);
  int total = 0, empty = 0;
  MatchWorkspace ws;  // reused across the targets: a warm workspace must not change a result
  for (int i = 0; i < 260; ++i) {
    const bool in_range = i < 200;
    const double r = in_range ? dist(rng) : far_dist(rng), z = in_range ? height(rng) : far_height(rng);
    const double th = az(rng);
    ThrowQuery q;
    q.box.center = Eigen::Vector3d(r * std::cos(th), r * std::sin(th), z);
    q.current = JointState::zeros(m.total_dof());
    const int nc = i % 3 == 2 ? 64 : 16;
    mp.max_candidates = nc;
    // every 13th target also without the BRT (the flight model alone finds the speeds)
    const Brt* brt = i % 13 == 0 ? nullptr : b.brt.get();
    SCOPED_TRACE("target " + std::to_string(i) + ": r=" + std::to_string(r) + " z=" + std::to_string(z) +
                 " az=" + std::to_string(th) + " max_candidates=" + std::to_string(nc) +
                 (brt ? "" : " no BRT"));
    const ProposalResult a = match(*hh, *table, m, flight, brt, mp, q, "t", ws);
    const ProposalResult c = reference::match_table_order(*hh, *table, m, flight, brt, mp, q, "t");
    expect_same_bits(a, c);
    if (HasFailure()) {
      std::printf("first failing target %d: (%.17g, %.17g, %.17g)\n", i, q.box.center.x(), q.box.center.y(),
                  q.box.center.z());
      return;
    }
    total += static_cast<int>(a.candidates.size());
    empty += a.candidates.empty();
  }
  std::printf("candidates compared: %d, queries without candidates (reasons compared): %d of 260\n", total,
              empty);
  EXPECT_GT(total, 1000);
  EXPECT_GT(empty, 10);
}

}  // namespace
