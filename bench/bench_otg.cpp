// 7-DoF jerk-limited OTG calculation time over seeded random inputs (non-zero start and target
// velocities/accelerations, limits scaled e^[-2,2]). Own main: prints median, p99 and worst, and
// as a baseline in the same run the 7-DoF braking-only computation (closed form).
//   build/bench/bench_otg [count]   (default 20000)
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

using namespace throwkit::otg;

int main(int argc, char** argv) {
  const int count = argc > 1 ? std::atoi(argv[1]) : 20000;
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
  return failures ? 1 : 0;
}
