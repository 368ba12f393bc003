// Velocity Hedgehog bench: 1e6-sample build time (2 threads), the LP route on a timed subset
// extrapolated to the same work, and the comparison with the published hedgehog
// (phi_gamma_velos_naive.npy of [MT], fact sheet section 5).
//
//   bench_hedgehog [--samples N] [--repeats R] [--lp-samples M] [--reference FILE]
//
// Matching (proposals) per query instead, with a config's robot, BRT and cached hedgehog (default
// builder parameters), over the plan bench's targets (the first 200 of experiment_range.hpp's
// TargetStream with seed 1): thread CPU time of match() ("lazy": the fixed base's best-first
// search, what the plugin runs), the reference that evaluates every table entry in table order
// (reference::match_table_order) and the per-query reference (reference::match_direct, one pass),
// median and p99, ratios in the same run; and whether match() and table order agree bit for bit.
//
//   bench_hedgehog --match configs/panda_ball.yaml [--repeats R] [--lazy-only]
//   (--lazy-only: match() alone, e.g. under a profiler)
//
// Dump (for bit-for-bit comparisons of matcher versions): every field of every candidate (hex
// floats) and the no-candidate reason, match() ("lazy 1") and the table-order reference
// ("lazy 0"), for the 200 plan-bench targets and 300 seeded targets outside the experiment range
// (many infeasible), 16 and 64 candidates.
//
//   bench_hedgehog --dump configs/panda_ball.yaml out.txt
#include <glpk.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <ctime>
#include <random>

#include "reference/matcher/matcher_reference.hpp"
#include "throwkit/config.hpp"
#include "throwkit/error.hpp"
#include "throwkit/flight_model.hpp"
#include "throwkit/robot_model.hpp"
#include "throwkit/setup.hpp"
#include "throwkit_apps/experiment_range.hpp"
#include "throwkit_hedgehog/hedgehog.hpp"
#include "throwkit_hedgehog/matcher.hpp"
#include "throwkit_hedgehog/zonotope.hpp"

using namespace throwkit;
using namespace throwkit::hedgehog;
using Clock = std::chrono::steady_clock;

namespace {

double lp_speed(const Eigen::Matrix<double, 3, Eigen::Dynamic>& G, const Eigen::VectorXd& lim,
                const Eigen::Vector3d& u) {
  const int m = static_cast<int>(G.cols());
  glp_prob* lp = glp_create_prob();
  glp_set_obj_dir(lp, GLP_MAX);
  glp_add_rows(lp, 3);
  for (int r = 1; r <= 3; ++r) glp_set_row_bnds(lp, r, GLP_FX, 0.0, 0.0);
  glp_add_cols(lp, m + 1);
  for (int k = 1; k <= m; ++k) glp_set_col_bnds(lp, k, GLP_DB, -lim[k - 1], lim[k - 1]);
  glp_set_col_bnds(lp, m + 1, GLP_LO, 0.0, 0.0);
  glp_set_obj_coef(lp, m + 1, 1.0);
  int ia[64], ja[64];
  double ar[64];
  int nz = 0;
  for (int r = 0; r < 3; ++r) {
    for (int k = 0; k < m; ++k) ++nz, ia[nz] = r + 1, ja[nz] = k + 1, ar[nz] = G(r, k);
    ++nz, ia[nz] = r + 1, ja[nz] = m + 1, ar[nz] = -u[r];
  }
  glp_load_matrix(lp, nz, ia, ja, ar);
  glp_smcp parm;
  glp_init_smcp(&parm);
  parm.msg_lev = GLP_MSG_OFF;
  glp_simplex(lp, &parm);
  double s = glp_get_obj_val(lp);
  glp_delete_prob(lp);
  return s;
}

double cpu_seconds() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return ru.ru_utime.tv_sec + ru.ru_stime.tv_sec + 1e-6 * (ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}
double pct(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(p * (v.size() - 1) + 0.5))];
}

double thread_cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return 1e3 * static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_nsec);
}

bool same_bits(const ProposalResult& a, const ProposalResult& b) {
  if (a.reason != b.reason || a.candidates.size() != b.candidates.size()) return false;
  for (size_t k = 0; k < a.candidates.size(); ++k) {
    const ThrowCandidate &x = a.candidates[k], &y = b.candidates[k];
    if (x.q != y.q || x.qd != y.qd || x.release_position != y.release_position ||
        x.release_velocity != y.release_velocity || x.predicted_landing != y.predicted_landing ||
        x.speed_margin != y.speed_margin || x.phi != y.phi || x.gamma != y.gamma)
      return false;
  }
  return true;
}

int bench_match(const std::string& config, int repeats, bool lazy_only) {
  auto setup = make_setup(load_config(config), SetupOptions{.load_feasibility = false, .progress = false});
  const RobotModel& m = setup->robot;
  if (!setup->brt) throw Error("bench_hedgehog --match " + config + ": the config builds no BRT");
  auto hh = build_or_load_hedgehog(m, HedgehogParams{}, setup->config.cache_dir, true);
  const MatcherParams mp;
  auto table = prepare_match(*hh, m, mp, setup->brt.get());
  MatchWorkspace ws;
  experiments::TargetStream targets(1);  // the plan bench's targets
  std::vector<ThrowQuery> queries;
  for (int i = 0; i < 200; ++i) {
    ThrowQuery q;
    q.box.center = targets.next_position();
    q.current = JointState::zeros(m.total_dof());
    queries.push_back(q);
  }
  std::vector<double> t_lazy, t_ordered, t_direct;
  int differ = 0, with_candidates = 0;
  if (lazy_only) {  // for a profiler: the default form alone
    for (int rep = 0; rep < repeats; ++rep)
      for (const ThrowQuery& q : queries) {
        double t0 = thread_cpu_ms();
        ProposalResult a = match(*hh, *table, m, *setup->flight, setup->brt.get(), mp, q, "bench", ws);
        t_lazy.push_back(thread_cpu_ms() - t0);
        with_candidates += !a.candidates.empty();
      }
    std::printf("lazy only, %s: median %.4f p99 %.4f thread CPU ms (%d passes of 200 targets)\n", config.c_str(),
                median(t_lazy), pct(t_lazy, 0.99), repeats);
    return 0;
  }
  for (int rep = 0; rep < repeats; ++rep)
    for (const ThrowQuery& q : queries) {  // interleaved: the forms see the same machine load
      double t0 = thread_cpu_ms();
      ProposalResult a = match(*hh, *table, m, *setup->flight, setup->brt.get(), mp, q, "bench", ws);
      double t1 = thread_cpu_ms();
      ProposalResult b = reference::match_table_order(*hh, *table, m, *setup->flight, setup->brt.get(), mp, q, "bench");
      double t2 = thread_cpu_ms();
      t_lazy.push_back(t1 - t0);
      t_ordered.push_back(t2 - t1);
      if (rep == 0) {
        differ += !same_bits(a, b);
        with_candidates += !a.candidates.empty();
        const double t3 = thread_cpu_ms();
        reference::match_direct(*hh, m, *setup->flight, setup->brt.get(), mp, q, "bench");
        t_direct.push_back(thread_cpu_ms() - t3);
      }
    }
  std::printf("matching per query, %s, %zu entries, 200 targets (%d with candidates), thread CPU ms:\n",
              config.c_str(), table->status.size(), with_candidates);
  std::printf("  lazy (default)       median %.4f  p99 %.4f  (%d passes)\n", median(t_lazy), pct(t_lazy, 0.99),
              repeats);
  std::printf("  table order          median %.4f  p99 %.4f  (%d passes)  lazy speed-up %.2fx median, %.2fx p99\n",
              median(t_ordered), pct(t_ordered, 0.99), repeats, median(t_ordered) / median(t_lazy),
              pct(t_ordered, 0.99) / pct(t_lazy, 0.99));
  std::printf("  per query (direct)   median %.4f  p99 %.4f  (1 pass)   lazy speed-up %.1fx median\n",
              median(t_direct), pct(t_direct, 0.99), median(t_direct) / median(t_lazy));
  std::printf("  lazy vs table order: %d of 200 targets differ (candidates or reason, bit for bit)\n", differ);
  return differ == 0 ? 0 : 3;
}

void dump_vec(std::FILE* f, const char* name, const Eigen::VectorXd& v) {
  std::fprintf(f, " %s", name);
  for (Eigen::Index i = 0; i < v.size(); ++i) std::fprintf(f, " %a", v[i]);
}

int dump_match(const std::string& config, const std::string& file) {
  auto setup = make_setup(load_config(config), SetupOptions{.load_feasibility = false, .progress = false});
  const RobotModel& m = setup->robot;
  auto hh = build_or_load_hedgehog(m, HedgehogParams{}, setup->config.cache_dir, true);
  std::FILE* f = std::fopen(file.c_str(), "w");
  if (!f) throw Error("bench_hedgehog --dump: cannot write " + file);
  std::vector<Eigen::Vector3d> targets;
  {
    experiments::TargetStream plan_bench(1);  // the plan bench's targets
    for (int i = 0; i < 200; ++i) targets.push_back(plan_bench.next_position());
    std::mt19937 rng2(2);  // wider: near the base, far away, high and low (many infeasible)
    std::uniform_real_distribution<double> fdist(0.0, 3.5), fheight(-1.2, 1.2), az(-M_PI, M_PI);
    for (int i = 0; i < 300; ++i) {
      const double r = fdist(rng2), th = az(rng2);
      targets.emplace_back(r * std::cos(th), r * std::sin(th), fheight(rng2));
    }
  }
  MatchWorkspace ws;
  long ncand = 0, nempty = 0;
  for (int nc : {16, 64})
    for (int lazy_form = 1; lazy_form >= 0; --lazy_form) {
      MatcherParams mp;
      mp.max_candidates = nc;
      auto table = prepare_match(*hh, m, mp, setup->brt.get());
      for (std::size_t i = 0; i < targets.size(); ++i) {
        ThrowQuery q;
        q.box.center = targets[i];
        q.current = JointState::zeros(m.total_dof());
        const ProposalResult r =
            lazy_form == 1
                ? match(*hh, *table, m, *setup->flight, setup->brt.get(), mp, q, "dump", ws)
                : reference::match_table_order(*hh, *table, m, *setup->flight, setup->brt.get(), mp, q, "dump");
        std::fprintf(f, "target %zu nc %d lazy %d (%a %a %a): %zu candidates; reason: %s\n", i, nc, lazy_form,
                     targets[i].x(), targets[i].y(), targets[i].z(), r.candidates.size(), r.reason.c_str());
        ncand += static_cast<long>(r.candidates.size());
        nempty += r.candidates.empty();
        for (const ThrowCandidate& c : r.candidates) {
          dump_vec(f, "q", c.q);
          dump_vec(f, "qd", c.qd);
          dump_vec(f, "E", c.release_position);
          dump_vec(f, "v", c.release_velocity);
          dump_vec(f, "land", c.predicted_landing);
          std::fprintf(f, " margin %a phi %a gamma %a", c.speed_margin, c.phi, c.gamma);
          if (c.base_pose) dump_vec(f, "base", *c.base_pose);
          std::fprintf(f, " src %s\n", c.source.c_str());
        }
      }
    }
  std::fclose(f);
  std::printf("%s: %zu targets x 4 forms, %ld candidates, %ld results without candidates -> %s\n",
              config.c_str(), targets.size(), ncand, nempty, file.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]) == "--dump") {
      if (i + 2 >= argc) {
        std::fprintf(stderr, "--dump needs a config file and an output file\n");
        return 1;
      }
      try {
        return dump_match(argv[i + 1], argv[i + 2]);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "bench_hedgehog: %s\n", e.what());
        return 1;
      }
    }
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]) == "--match") {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "--match needs a config file\n");
        return 1;
      }
      int repeats = 5;
      bool lazy_only = false;
      for (int j = 1; j < argc; ++j) {
        if (j + 1 < argc && std::string(argv[j]) == "--repeats") repeats = std::stoi(argv[j + 1]);
        if (std::string(argv[j]) == "--lazy-only") lazy_only = true;
      }
      try {
        return bench_match(argv[i + 1], repeats, lazy_only);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "bench_hedgehog: %s\n", e.what());
        return 1;
      }
    }
  int samples = 1000000, repeats = 3, lp_samples = 300;
  std::string reference = THROWKIT_SOURCE_DIR "/../shared/reference/mobile-throwing/phi_gamma_velos_naive.npy";
  for (int i = 1; i + 1 < argc; i += 2) {
    std::string a = argv[i];
    if (a == "--samples") samples = std::stoi(argv[i + 1]);
    else if (a == "--repeats") repeats = std::stoi(argv[i + 1]);
    else if (a == "--lp-samples") lp_samples = std::stoi(argv[i + 1]);
    else if (a == "--reference") reference = argv[i + 1];
    else { std::fprintf(stderr, "unknown option %s\n", a.c_str()); return 1; }
  }
  RobotModel m = load_robot_model(THROWKIT_SOURCE_DIR "/robots/panda/panda.urdf",
                                  THROWKIT_SOURCE_DIR "/robots/panda/panda.limits.yaml");
  HedgehogParams P;
  P.samples = samples;
  P.threads = 2;
  P.cartesian_cap = false;

  // 1. Closed-form build, repeated.
  std::vector<double> times, cpu;
  std::shared_ptr<Hedgehog> hh;
  for (int r = 0; r < repeats; ++r) {
    auto t0 = Clock::now();
    double c0 = cpu_seconds();
    hh = Hedgehog::build(m, P);
    cpu.push_back(cpu_seconds() - c0);
    times.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
  }
  const auto& st = hh->stats();
  std::printf("closed-form build: %d samples, 2 threads: median %.3f s, max %.3f s over %d runs "
              "(%lld in a height bin, %lld near-singular dropped, %d/%d cells filled)\n",
              samples, median(times), *std::max_element(times.begin(), times.end()), repeats,
              static_cast<long long>(st.in_range), static_cast<long long>(st.singular), st.filled,
              st.cells);
  std::printf("  CPU time per build: median %.3f s (both threads together; wall time on 2 otherwise "
              "idle cores is about half of it; compare with the wall time to see machine load)\n",
              median(cpu));

  // 2. LP route (one GLPK LP per binned configuration and direction, single thread) on a subset,
  //    against the closed form on the same subset; both extrapolated per binned sample.
  RobotWorkspace ws(m);
  Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, m.dof());
  std::vector<double> t_lp, t_cf;
  const int ndir = P.nphi() * P.ngamma();
  int binned = 0;
  double worst = 0;
  for (int i = 0; binned < lp_samples && i < 100 * lp_samples; ++i) {
    Eigen::VectorXd q = hedgehog_sample(m, P, 7000000 + i);
    jacobian(m, ws, q, J);
    Eigen::Vector3d p = ws.tool.translation();
    if (p.z() < P.z_min - P.halfwidth() || p.z() > P.z_max + P.halfwidth()) continue;
    Eigen::Matrix<double, 3, Eigen::Dynamic> Jv = J.topRows<3>();
    ++binned;
    double th = std::atan2(p.y(), p.x());
    std::vector<double> s_lp(ndir), s_cf(ndir);
    auto t0 = Clock::now();
    for (int d = 0; d < ndir; ++d)
      s_lp[d] = lp_speed(Jv, m.limits.qd_max,
                         cell_direction(th, P.phi_at(d / P.ngamma()), P.gamma_at(d % P.ngamma())));
    auto t1 = Clock::now();
    FacetSet fs;
    fs.build(Jv, m.limits.qd_max);
    for (int d = 0; d < ndir; ++d)
      s_cf[d] = fs.speed(cell_direction(th, P.phi_at(d / P.ngamma()), P.gamma_at(d % P.ngamma())));
    auto t2 = Clock::now();
    t_lp.push_back(std::chrono::duration<double>(t1 - t0).count());
    t_cf.push_back(std::chrono::duration<double>(t2 - t1).count());
    for (int d = 0; d < ndir; ++d) worst = std::max(worst, std::abs(s_lp[d] - s_cf[d]) / s_lp[d]);
  }
  double lp_per = median(t_lp), cf_per = median(t_cf);
  double frac = static_cast<double>(st.in_range) / samples;
  double lp_total = lp_per * frac * samples / 2.0;  // if the LPs ran on 2 threads as well
  std::printf("LP route (GLPK simplex, %d directions per configuration), %d binned configurations: "
              "median %.3f ms, p99 %.3f ms per configuration; closed form (facet table) median "
              "%.2f us, p99 %.2f us; per-configuration ratio LP/closed form %.0fx; worst "
              "relative difference %.2g\n",
              ndir, binned, lp_per * 1e3, pct(t_lp, 0.99) * 1e3, cf_per * 1e6, pct(t_cf, 0.99) * 1e6,
              lp_per / cf_per, worst);
  std::printf("LP route extrapolated to %d samples (%.1f%% in a height bin) on 2 threads: %.0f s "
              "(%.2f h); closed-form build median %.3f s; ratio %.0fx\n",
              samples, 100 * frac, lp_total, lp_total / 3600, median(times), lp_total / median(times));

  // 3. The published hedgehog.
  if (!std::filesystem::exists(reference)) {
    std::printf("reference %s not found; comparison skipped\n", reference.c_str());
    return 0;
  }
  std::vector<std::size_t> shape;
  std::vector<double> ref = read_npy_f64(reference, shape);
  if (shape.size() != 3 || static_cast<int>(shape[0]) != P.nz() ||
      static_cast<int>(shape[1]) != P.nphi() || static_cast<int>(shape[2]) != P.ngamma()) {
    std::printf("reference shape does not match the grid; comparison skipped\n");
    return 0;
  }
  for (int mirror = 0; mirror < 2; ++mirror) {
    int ge = 0, lt = 0, empty_ours = 0, empty_ref = 0;
    double ratio_sum = 0, worst_ratio = INFINITY;
    std::vector<std::string> lows;
    for (int iz = 0; iz < P.nz(); ++iz)
      for (int ip = 0; ip < P.nphi(); ++ip)
        for (int ig = 0; ig < P.ngamma(); ++ig) {
          double r = ref[(iz * P.nphi() + ip) * P.ngamma() + ig];
          int jp = mirror ? P.nphi() - 1 - ip : ip;
          double o = hh->v_max(hh->cell_index(iz, jp, ig));
          if (r <= 0) { ++empty_ref; continue; }
          if (o <= 0) { ++empty_ours; ++lt; continue; }
          ratio_sum += o / r;
          worst_ratio = std::min(worst_ratio, o / r);
          if (o >= r) ++ge;
          else {
            ++lt;
            if (!mirror && lows.size() < 40) {
              char buf[160];
              std::snprintf(buf, sizeof buf, "  z %.2f phi %+.0f gamma %.0f: ours %.3f ref %.3f (%.1f%%)",
                            P.z_at(iz), P.phi_at(ip) * 180 / M_PI, P.gamma_at(ig) * 180 / M_PI, o, r,
                            100 * (o / r - 1));
              lows.push_back(buf);
            }
          }
        }
    std::printf("%s: ours >= reference in %d of %d cells, below in %d (%d empty in ours, %d empty in "
                "the reference); mean ratio ours/ref %.3f, worst %.3f\n",
                mirror ? "phi mirrored (-phi)" : "phi as in the reference", ge, ge + lt, lt,
                empty_ours, empty_ref, ratio_sum / std::max(1, ge + lt - empty_ours), worst_ratio);
    for (const auto& s : lows) std::printf("%s\n", s.c_str());
  }
  return 0;
}
