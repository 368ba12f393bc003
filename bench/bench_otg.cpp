// 7-DoF jerk-limited OTG calculation time over seeded random inputs (non-zero start and target
// velocities/accelerations, limits scaled e^[-2,2]). Own main: prints median, p99 and worst, and
// as a baseline in the same run the 7-DoF braking-only computation (closed form).
//   build/bench/bench_otg [count [soak]]   (defaults 20000 and 100000; the figure is soak
//                                            = 1000000)
// Also: rest-to-rest 7-DoF inputs (same limits, start and target at rest) timed the same way,
// and a soak over `soak` random 7-DoF inputs whose starts are drawn uniformly from |v| <= V,
// |a| <= A (so some overshoot the velocity limit whatever the jerk does: recovered, status
// start_outside_limits_recovered), every result checked by verify_output (the project's
// verifier).
// Targets: <= 20 us median, <= 200 us worst. Ruckig reports 19.8 us mean / 123 us worst
// on an i7-8700K (Berscheid & Kroeger, RSS 2021).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

#include "throwkit_otg/otg.hpp"
#include "throwkit_otg/otg_trajectory.hpp"

using namespace throwkit::otg;

int main(int argc, char** argv) {
  const int count = argc > 1 ? std::atoi(argv[1]) : 20000;
  const long soak = argc > 2 ? std::atol(argv[2]) : 100000;
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> U(-1, 1);
  struct In { State s[7], g[7]; Limits l[7]; };
  std::vector<In> ins(count);
  for (auto& in : ins)
    for (int i = 0; i < 7; ++i) {
      in.l[i] = {std::exp(2 * U(rng)), std::exp(2 * U(rng)), std::exp(2 * U(rng))};
      for (int t = 0; t < 2; ++t)
        for (;;) {
          State x{3 * U(rng), in.l[i].v * U(rng), in.l[i].a * U(rng)};
          if (std::abs(x.v + (t ? -1 : 1) * x.a * std::abs(x.a) / (2 * in.l[i].j)) <= in.l[i].v) {
            (t ? in.g[i] : in.s[i]) = x;
            break;
          }
        }
    }
  Otg otg;
  std::vector<double> us(count), base(count);
  int failures = 0;
  long searches = 0;
  for (int k = 0; k < count; ++k) {
    auto t0 = std::chrono::steady_clock::now();
    const auto& o = otg.calculate(7, ins[k].s, ins[k].g, ins[k].l);
    auto t1 = std::chrono::steady_clock::now();
    failures += o.status != Otg::Status::Ok;
    searches += o.searches;
    us[k] = std::chrono::duration<double, std::micro>(t1 - t0).count();
    Profile b;
    double sink = 0;
    t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < 7; ++i) {
      brake(ins[k].s[i], ins[k].l[i], b);
      sink += b.duration();
    }
    t1 = std::chrono::steady_clock::now();
    base[k] = std::chrono::duration<double, std::micro>(t1 - t0).count() + 0 * sink;
  }
  auto stats = [](std::vector<double> v, const char* name) {
    std::sort(v.begin(), v.end());
    double mean = 0;
    for (double x : v) mean += x;
    mean /= v.size();
    std::printf("%-28s median %8.2f us  mean %8.2f us  p99 %8.2f us  worst %8.2f us\n", name,
                v[v.size() / 2], mean, v[v.size() * 99 / 100], v.back());
    return v[v.size() / 2];
  };
  std::printf("bench_otg: %d random 7-DoF inputs, %d failures, %ld safety-net searches\n", count, failures,
              searches);
  const double m = stats(us, "jerk-limited OTG (7 DoF)");
  const double mb = stats(base, "baseline: 7x braking only");
  std::printf("median ratio OTG / braking baseline: %.1f\n", m / mb);
  // The single worst sample on a shared, loaded machine is usually a preemption. Two more
  // passes over all inputs (in order, so no input is re-timed with warm caches right after
  // itself); the per-input fastest of the three passes gives the calculation's own distribution.
  std::vector<double> best = us;
  for (int pass = 0; pass < 2; ++pass)
    for (int k = 0; k < count; ++k) {
      auto t0 = std::chrono::steady_clock::now();
      otg.calculate(7, ins[k].s, ins[k].g, ins[k].l);
      auto t1 = std::chrono::steady_clock::now();
      best[k] = std::min(best[k], std::chrono::duration<double, std::micro>(t1 - t0).count());
    }
  int worst_k = static_cast<int>(std::max_element(best.begin(), best.end()) - best.begin());
  stats(best, "OTG, fastest of 3 passes");
  std::printf("slowest input (fastest of 3 passes): %d\n", worst_k);

  // rest-to-rest: the same limits and positions, zero velocities and accelerations
  std::vector<double> rr(count);
  for (int k = 0; k < count; ++k) {
    In r = ins[k];
    for (int i = 0; i < 7; ++i) r.s[i].v = r.s[i].a = r.g[i].v = r.g[i].a = 0;
    double t_best = 1e300;
    for (int pass = 0; pass < 3; ++pass) {
      auto t0 = std::chrono::steady_clock::now();
      const auto& o = otg.calculate(7, r.s, r.g, r.l);
      auto t1 = std::chrono::steady_clock::now();
      failures += pass == 0 && o.status != Otg::Status::Ok;
      t_best = std::min(t_best, std::chrono::duration<double, std::micro>(t1 - t0).count());
    }
    rr[k] = t_best;
  }
  const double mrr = stats(rr, "rest-to-rest, fastest of 3");
  const double mg = stats(best, "general, fastest of 3");
  std::printf("medians: rest-to-rest %.2f us, general %.2f us (ratio general / rest-to-rest %.2f)\n", mrr,
              mg, mg / mrr);

  // soak: starts uniform in |v| <= V, |a| <= A (some outside the invariant set), every result
  // verified
  std::mt19937_64 rs(20261222);
  long s_long = 0, s_fail = 0, s_rec_inputs = 0, s_rec_dofs = 0, s_unsup = 0, s_unsync = 0, s_verified = 0;
  std::vector<double> rec_us;
  const long step = std::max(1L, soak / 20);
  for (long k = 0; k < soak; ++k) {
    In in;
    for (int i = 0; i < 7; ++i) {
      in.l[i] = {std::exp(2 * U(rs)), std::exp(2 * U(rs)), std::exp(2 * U(rs))};
      in.s[i] = {3 * U(rs), in.l[i].v * U(rs), in.l[i].a * U(rs)};
      for (;;) {
        State x{3 * U(rs), in.l[i].v * U(rs), in.l[i].a * U(rs)};
        if (std::abs(x.v - x.a * std::abs(x.a) / (2 * in.l[i].j)) <= in.l[i].v) {
          in.g[i] = x;
          break;
        }
      }
    }
    auto t0 = std::chrono::steady_clock::now();
    const auto& o = otg.calculate(7, in.s, in.g, in.l);
    auto t1 = std::chrono::steady_clock::now();
    if (o.status == Otg::Status::StartOutsideLimitsRecovered) {
      ++s_rec_inputs;
      s_rec_dofs += o.recovered;
      rec_us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    }
    if (!o.ok()) {
      (o.status == Otg::Status::NoProfile ? s_unsup : s_unsync)++;
      // a lower bound of the motion's duration: the DoFs' minimum times where computed, and for
      // the failing DoF its recovery plus the distance from its entry state at full speed
      const int f = std::max(o.failing_dof, 0);
      double tmax = 0;
      for (int i = 0; i < f; ++i) tmax = std::max(tmax, o.t_min[i]);
      if (o.status == Otg::Status::Unsynchronisable)
        for (int i = 0; i < 7; ++i) tmax = std::max(tmax, o.t_min[i]);
      Profile rp;
      recover(in.s[f], in.l[f], rp);
      const State e = rp.n ? rp.end() : in.s[f];
      tmax = std::max(tmax, rp.duration() + std::abs(e.p - in.g[f].p) / in.l[f].v);
      const bool long_motion = tmax > 1000;
      s_long += long_motion;
      if (!long_motion && s_fail - s_long < 10)
        std::printf("soak input %ld: status %s dof %d (recovery %.4g s): start (%.17g, %.17g, %.17g) target "
                    "(%.17g, %.17g, %.17g) limits (%.17g, %.17g, %.17g)\n",
                    k, to_string(o.status), f, o.recovery[f], in.s[f].p, in.s[f].v, in.s[f].a, in.g[f].p,
                    in.g[f].v, in.g[f].a, in.l[f].v, in.l[f].a, in.l[f].j);
      if (s_fail++ < 10)
        std::printf("soak input %ld: status %s dof %d (duration >= %.4g s)\n", k, to_string(o.status),
                    o.failing_dof, tmax);
      continue;
    }
    const std::string why = verify_output(o, in.s, in.g, in.l);
    if (!why.empty()) {
      if (s_fail++ < 5) std::printf("soak input %ld: %s\n", k, why.c_str());
      continue;
    }
    ++s_verified;
    if ((k + 1) % step == 0) std::fprintf(stderr, "\rsoak %ld / %ld", k + 1, soak);
  }
  std::fprintf(stderr, "\n");
  std::printf("soak: %ld random 7-DoF inputs (starts uniform in |v| <= V, |a| <= A): %ld verified, "
              "%ld failures (%ld no_profile, %ld unsynchronisable); %ld inputs (%.3f %%) with %ld DoFs "
              "recovered (%.3f %% of DoF starts)\n",
              soak, s_verified, s_fail, s_unsup, s_unsync, s_rec_inputs, 100.0 * s_rec_inputs / soak,
              s_rec_dofs, 100.0 * s_rec_dofs / (7.0 * soak));
  std::printf("soak failures whose motion lasts more than 1000 s (known limit, docs/otg_recovery.md): %ld\n", s_long);
  if (!rec_us.empty()) stats(rec_us, "recovered inputs (1 pass)");
  return failures || s_fail ? 1 : 0;
}
