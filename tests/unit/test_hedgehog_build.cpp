// The Velocity Hedgehog builder against a brute-force oracle over the same samples (general
// zonotope routine, per-sample FK/Jacobian, no facet table, no rotation trick), plus the Pareto
// set, thread determinism, serialisation and the cache.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "throwkit/cache.hpp"
#include "throwkit/error.hpp"
#include "throwkit/progress.hpp"
#include "throwkit/robot_model.hpp"
#include "throwkit_hedgehog/hedgehog.hpp"
#include "throwkit_hedgehog/zonotope.hpp"

namespace {
using namespace throwkit;
using namespace throwkit::hedgehog;

const RobotModel& panda() {
  static RobotModel m = load_robot_model(THROWKIT_SOURCE_DIR "/robots/panda/panda.urdf",
                                         THROWKIT_SOURCE_DIR "/robots/panda/panda.limits.yaml");
  return m;
}

HedgehogParams small_params(bool cap) {
  HedgehogParams p;
  p.samples = 4000;
  p.cartesian_cap = cap;
  p.threads = 2;
  return p;
}

TEST(HedgehogBuild, SamplesTheShoulderToWristJointsOfThePanda) {
  auto hh = Hedgehog::build(panda(), small_params(false));
  EXPECT_TRUE(hh->joint1_equivariant());
  // Joint 1 is covered by the phi equivariance, joint 7 does not move the tool point.
  EXPECT_EQ(hh->sampled_joints(), (std::vector<int>{1, 2, 3, 4, 5}));
  EXPECT_EQ(hh->params().cells(), 23 * 13 * 11);
}

TEST(HedgehogBuild, MatchesBruteForceOverTheSameSamples) {
  for (bool cap : {false, true}) {
    const HedgehogParams P = small_params(cap);
    auto hh = Hedgehog::build(panda(), P);
    const RobotModel& m = panda();
    RobotWorkspace ws(m);
    Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, m.dof());
    const double capv = cap ? m.cartesian.max_speed : INFINITY;
    std::vector<double> best(P.cells(), 0.0), best_reach(P.cells(), 0.0);
    std::vector<char> hit(P.cells(), 0);
    for (int i = 0; i < P.samples; ++i) {
      Eigen::VectorXd q = hedgehog_sample(m, P, i);
      jacobian(m, ws, q, J);
      Eigen::Vector3d p = ws.tool.translation();
      Eigen::Matrix<double, 3, Eigen::Dynamic> Jv = J.topRows<3>();
      Eigen::JacobiSVD<Eigen::MatrixXd> svd(Jv);
      if (svd.singularValues()[2] < P.sigma_min) continue;
      for (int iz = 0; iz < P.nz(); ++iz) {
        if (std::abs(p.z() - P.z_at(iz)) > P.halfwidth()) continue;
        for (int ip = 0; ip < P.nphi(); ++ip)
          for (int ig = 0; ig < P.ngamma(); ++ig) {
            Eigen::Vector3d u = cell_direction(std::atan2(p.y(), p.x()), P.phi_at(ip), P.gamma_at(ig));
            double s = std::min(capv, max_speed(Jv, m.limits.qd_max, u));
            int c = hh->cell_index(iz, ip, ig);
            best[c] = std::max(best[c], s);
            best_reach[c] = std::max(best_reach[c], p.head<2>().norm());
            hit[c] = 1;
          }
      }
    }
    int filled = 0;
    for (int c = 0; c < P.cells(); ++c) {
      auto cell = hh->cell(c);
      ASSERT_EQ(!cell.empty(), hit[c] != 0) << "cell " << c << " cap " << cap;
      if (cell.empty()) continue;
      ++filled;
      ASSERT_NEAR(cell.front().speed, best[c], 1e-12 * best[c]) << "cell " << c << " cap " << cap;
      // The furthest-reaching sample of the cell is represented to within one reach bin.
      double rmax = 0;
      for (const auto& e : cell) rmax = std::max(rmax, e.reach);
      EXPECT_GE(rmax, best_reach[c] - P.reach_bin - 1e-12) << "cell " << c;
      for (size_t a = 0; a < cell.size(); ++a) {
        const auto& e = cell[a];
        Eigen::VectorXd q = hh->q(e);
        for (int j = 0; j < m.dof(); ++j) {
          ASSERT_GE(q[j], m.limits.q_min[j]);
          ASSERT_LE(q[j], m.limits.q_max[j]);
        }
        jacobian(m, ws, q, J);
        Eigen::Vector3d p = ws.tool.translation();
        EXPECT_NEAR(e.height, p.z(), 1e-12);
        EXPECT_NEAR(e.reach, p.head<2>().norm(), 1e-12);
        int iz = c / (P.nphi() * P.ngamma()), ip = (c / P.ngamma()) % P.nphi(), ig = c % P.ngamma();
        EXPECT_LE(std::abs(p.z() - P.z_at(iz)), P.halfwidth() + 1e-12);
        Eigen::Vector3d u = cell_direction(std::atan2(p.y(), p.x()), P.phi_at(ip), P.gamma_at(ig));
        EXPECT_NEAR(e.speed, std::min(capv, max_speed(J.topRows<3>(), m.limits.qd_max, u)), 1e-12);
        if (a > 0) {  // Pareto: sorted by speed, so each later entry must reach further
          EXPECT_LE(e.speed, cell[a - 1].speed);
          for (size_t b = 0; b < a; ++b) EXPECT_GT(e.reach, cell[b].reach) << "dominated entry";
        }
      }
    }
    EXPECT_EQ(filled, hh->filled());
    std::printf("cap %d: %d of %d cells filled from %d samples\n", cap, filled, P.cells(), P.samples);
  }
}

TEST(HedgehogBuild, DeterministicAcrossThreadCounts) {
  HedgehogParams P = small_params(true);
  P.threads = 1;
  auto a = Hedgehog::build(panda(), P);
  P.threads = 2;
  auto b = Hedgehog::build(panda(), P);
  for (int c = 0; c < P.cells(); ++c) {
    auto ca = a->cell(c), cb = b->cell(c);
    ASSERT_EQ(ca.size(), cb.size()) << "cell " << c;
    for (size_t k = 0; k < ca.size(); ++k) {
      EXPECT_EQ(ca[k].speed, cb[k].speed);
      EXPECT_EQ((a->q(ca[k]) - b->q(cb[k])).norm(), 0.0);
    }
  }
}

// The test above draws fewer samples than one work chunk (4096), so its second thread finds no
// chunk left and one thread does all the sampling. Here 10 chunks and a ragged last one are shared by 4
// threads reporting to one progress bar (the CLI's case): the same cells, configurations and
// counts as one thread. Under TSan (scripts/sanitize.sh thread) this is the build's race check.
TEST(HedgehogBuild, FourThreadsSharingChunksAgreeWithOne) {
  HedgehogParams P = small_params(true);
  P.samples = 10 * 4096 + 123;
  P.threads = 1;
  auto a = Hedgehog::build(panda(), P);
  P.threads = 4;
  Progress bar("hedgehog test (4 threads)", static_cast<std::size_t>(P.samples), true);
  auto b = Hedgehog::build(panda(), P, &bar);
  EXPECT_EQ(a->stats().in_range, b->stats().in_range);
  EXPECT_EQ(a->stats().singular, b->stats().singular);
  EXPECT_GT(a->stats().in_range, 4096) << "the samples should span several chunks";
  ASSERT_EQ(a->filled(), b->filled());
  for (int c = 0; c < P.cells(); ++c) {
    auto ca = a->cell(c), cb = b->cell(c);
    ASSERT_EQ(ca.size(), cb.size()) << "cell " << c;
    for (size_t k = 0; k < ca.size(); ++k) {
      EXPECT_EQ(ca[k].speed, cb[k].speed) << "cell " << c << " entry " << k;
      EXPECT_EQ((a->q(ca[k]) - b->q(cb[k])).norm(), 0.0) << "cell " << c << " entry " << k;
    }
  }
}

TEST(HedgehogBuild, SerialisationAndCache) {
  const HedgehogParams P = small_params(true);
  auto hh = Hedgehog::build(panda(), P);
  auto back = Hedgehog::deserialize(hh->serialize());
  ASSERT_EQ(back->filled(), hh->filled());
  for (int c = 0; c < P.cells(); ++c) {
    ASSERT_EQ(back->cell(c).size(), hh->cell(c).size());
    for (size_t k = 0; k < hh->cell(c).size(); ++k)
      EXPECT_EQ((back->q(back->cell(c)[k]) - hh->q(hh->cell(c)[k])).norm(), 0.0);
  }
  std::vector<char> bad = hh->serialize();
  bad.resize(bad.size() / 2);
  EXPECT_THROW(Hedgehog::deserialize(bad), Error);

  const std::string dir = std::filesystem::temp_directory_path() / "throwkit_hh_cache_test";
  std::filesystem::remove_all(dir);
  auto first = build_or_load_hedgehog(panda(), P, dir, false);
  EXPECT_FALSE(first->stats().from_cache);
  auto second = build_or_load_hedgehog(panda(), P, dir, false);
  EXPECT_TRUE(second->stats().from_cache);
  EXPECT_EQ(second->filled(), first->filled());
  // Another parameter: another key.
  HedgehogParams P2 = P;
  P2.sigma_min = 0.05;
  EXPECT_NE(hedgehog_cache_key(panda(), P), hedgehog_cache_key(panda(), P2));
  // Corrupt the file: rebuilt, not trusted. The byte is inverted, not overwritten with a fixed
  // value (which it may already hold: the threaded build's entry order, and so the file, varies).
  std::string path = cache_path(dir, "hedgehog", hedgehog_cache_key(panda(), P));
  {
    std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
    f.seekg(-5, std::ios::end);
    const char byte = static_cast<char>(f.get());
    f.seekp(-5, std::ios::end);
    f.put(static_cast<char>(~byte));
  }
  auto third = build_or_load_hedgehog(panda(), P, dir, false);
  EXPECT_FALSE(third->stats().from_cache);
  std::filesystem::remove_all(dir);
}

// Issue 24: a model whose numbers overflow the build (a joint origin of 1e300, which the URDF
// loader now refuses, given here directly) is an Error from build(), not std::length_error
// escaping a worker thread (abort); a failure inside the sampling threads (non-finite joint
// limits: every sample's tool position is NaN) reaches the caller as the worker's Error, with
// several threads.
TEST(HedgehogBuild, ModelErrorsReachTheCallerFromEveryThread) {
  HedgehogParams P = small_params(false);
  RobotModel huge = panda();
  huge.bodies[0].parent_to_joint.translation().z() = 1e300;
  try {
    Hedgehog::build(huge, P);
    ADD_FAILURE() << "no error for a 1e300 m joint origin";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("reach"), std::string::npos) << e.what();
  }
  RobotModel nan_limits = panda();
  nan_limits.limits.q_max[1] = std::nan("");
  for (int threads : {1, 2, 4}) {
    P.threads = threads;
    try {
      Hedgehog::build(nan_limits, P);
      ADD_FAILURE() << "no error for NaN joint limits, threads " << threads;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("not finite"), std::string::npos) << e.what();
    }
  }
}

// Issue 24: a cache that cannot be written (its folder would have to be created under a regular
// file, which fails for root too) was fatal for the hedgehog after the whole build; it is a
// warning and the hedgehog is kept in memory, as for the BRT.
TEST(HedgehogBuild, UnwritableCacheWarnsAndKeepsTheHedgehog) {
  const std::string dir = std::filesystem::temp_directory_path() / ("throwkit_hh_ro_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/file") << "x";
  ::testing::internal::CaptureStderr();
  std::shared_ptr<const Hedgehog> hh;
  EXPECT_NO_THROW(hh = build_or_load_hedgehog(panda(), small_params(false), dir + "/file/sub", false));
  const std::string err = ::testing::internal::GetCapturedStderr();
  ASSERT_TRUE(hh);
  EXPECT_GT(hh->filled(), 0);
  EXPECT_NE(err.find("warning"), std::string::npos) << err;
  std::filesystem::remove_all(dir);
}

TEST(HedgehogBuild, RejectsBadParameters) {
  HedgehogParams P;
  P.z_step = 0;
  EXPECT_THROW(P.validate("test"), Error);
  P = HedgehogParams{};
  P.gamma_max = 2.0;
  EXPECT_THROW(P.validate("test"), Error);
  std::vector<std::size_t> shape;
  EXPECT_THROW(read_npy_f64("/nonexistent.npy", shape), Error);
}

}  // namespace
