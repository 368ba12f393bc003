// bench_mpc: the trajectory/mpc solver against the jerk-limited generator on a seeded random set
// of high-speed throw requests for the Panda (configs/panda_ball.yaml: ball 0.1 kg payload [D4.5],
// table at z = 0 with 2 cm clearance).
//
// For every request: the jerk-limited (OTG) trajectory with its braking tail, judged by
// throwkit::verify (kinematics, torque with payload, Cartesian speed) and the height sweep; a
// "scaled OTG" baseline (acceleration and jerk limits scaled by 0.9, 0.8, ..., 0.1 until the
// trajectory passes); and the MPC. Prints: how often the OTG violates (and what), the MPC solve
// time (median, p99) where it optimised, the OTG time in the same run, the duration change
// against the OTG and against the scaled OTG, and which requests only the MPC reaches.
//
//   bench_mpc [--count 200] [--seed 7] [--intervals 12] [--forced 40] [--list]
//             [--ftol F] [--xtol X] [--maxeval M]   (NLopt settings; defaults: mpc::Options)
// Times are thread CPU time (the machine is shared with other jobs).
// --forced K also times the MPC with always_optimize on the first K requests whose OTG is valid.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "throwkit_mpc/mpc.hpp"
#include "throwkit_otg/otg_trajectory.hpp"
#include "throwkit_mpc/throw_state_sampler.hpp"
#include "throwkit/config.hpp"
#include "throwkit/object_model.hpp"
#include "throwkit/progress.hpp"
#include "throwkit/robot_model.hpp"
#include "throwkit/verifier.hpp"

using namespace throwkit;

namespace {
// Thread CPU time: the machine is shared, so wall-clock times would include waiting for a core.
double now() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}
double pct(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(p * (v.size() - 1) + 0.5));
  return v[k];
}
std::string csv(const Eigen::VectorXd& v) {
  std::string s;
  char b[32];
  for (int i = 0; i < v.size(); ++i) {
    std::snprintf(b, sizeof b, "%s%.4f", i ? "," : "", v[i]);
    s += b;
  }
  return s;
}
}  // namespace

int main(int argc, char** argv) {
  int count = 200, intervals = 12, forced = 40;
  unsigned seed = 7;
  bool list = false;
  double ftol = -1, xtol = -1;
  int maxeval = -1;
  for (int a = 1; a < argc; ++a) {
    auto next = [&] {
      if (a + 1 >= argc) {
        std::fprintf(stderr, "%s needs a value\n", argv[a]);
        std::exit(2);
      }
      return argv[++a];
    };
    if (!std::strcmp(argv[a], "--count")) count = std::atoi(next());
    else if (!std::strcmp(argv[a], "--seed")) seed = static_cast<unsigned>(std::atoi(next()));
    else if (!std::strcmp(argv[a], "--intervals")) intervals = std::atoi(next());
    else if (!std::strcmp(argv[a], "--forced")) forced = std::atoi(next());
    else if (!std::strcmp(argv[a], "--list")) list = true;
    else if (!std::strcmp(argv[a], "--ftol")) ftol = std::atof(next());
    else if (!std::strcmp(argv[a], "--xtol")) xtol = std::atof(next());
    else if (!std::strcmp(argv[a], "--maxeval")) maxeval = std::atoi(next());
    else {
      std::fprintf(stderr, "unknown argument %s (see the header of bench/bench_mpc.cpp)\n", argv[a]);
      return 2;
    }
  }
  const Config cfg = load_config(std::string(THROWKIT_SOURCE_DIR) + "/configs/panda_ball.yaml");
  const RobotModel robot = load_robot_model(cfg.robot_urdf, cfg.robot_limits, cfg.tool_link);
  const ObjectModel object = load_object_model(cfg.object_file);
  mpc::Problem prob;
  prob.robot = &robot;
  prob.payload_mass = object.mass;
  prob.min_height = cfg.env.mounting.height + cfg.env.mounting.clearance;
  const KinematicLimits lim = kinematic_limits(robot);
  mpc::Options opt;
  opt.intervals = intervals;
  if (ftol >= 0) opt.ftol_rel = ftol;
  if (xtol >= 0) opt.xtol_rel = xtol;
  if (maxeval > 0) opt.max_evaluations = maxeval;

  auto judge = [&](const Trajectory& t, std::string* why) {
    VerifyOptions vo;
    vo.payload_mass = prob.payload_mass;
    if (auto v = verify(t, robot, vo)) {
      if (why) *why = to_string(v->quantity);
      return false;
    }
    const std::string h = mpc::check_height(t, robot, prob.min_height, vo.dt);
    if (!h.empty()) {
      if (why) *why = "height";
      return false;
    }
    return true;
  };

  mpc::ThrowStateSampler sampler{robot, prob.payload_mass, prob.min_height};
  std::mt19937_64 rng(seed);
  std::vector<double> t_otg, t_mpc_opt, t_mpc_trivial, ratio_otg, ratio_scaled, t_forced, ratio_forced;
  std::map<std::string, int> otg_why;
  int otg_valid = 0, otg_kin_fail = 0, repaired = 0, repair_fail = 0, only_mpc = 0, scaled_ok = 0,
      mpc_longer_than_valid = 0, forced_done = 0, mpc_verify_disagree = 0;
  std::vector<std::string> only_list;
  Progress bar("bench_mpc", static_cast<size_t>(count));
  for (int c = 0; c < count; ++c, bar.add()) {
    const TrajectoryRequest req = sampler.draw(rng);
    double t0 = now();
    TrajectoryResult o = otg::generate_jerk_limited(req, lim);
    t_otg.push_back(now() - t0);
    std::string why;
    const bool ov = o.ok && judge(o.trajectory, &why);
    if (!o.ok) {
      ++otg_kin_fail;
      why = "kinematic/position";
    }
    if (ov) ++otg_valid; else ++otg_why[why];
    mpc::Stats st;
    t0 = now();
    TrajectoryResult m = mpc::generate(prob, req, lim, opt, &st);
    const double tm = now() - t0;
    (st.optimized ? t_mpc_opt : t_mpc_trivial).push_back(tm);
    if (list && st.optimized)
      std::printf("  #%d mpc %s: %.1f ms, %d solves, %d evaluations, %.1f ms in callbacks, %d rows, nlopt %d\n", c,
                  m.ok ? "ok" : "failed", 1e3 * tm, st.solves, st.evaluations, 1e3 * st.callback_seconds,
                  st.constraints, st.nlopt_result);
    if (m.ok && !judge(m.trajectory, nullptr)) ++mpc_verify_disagree;
    if (ov && m.ok && m.trajectory.target_time() > o.trajectory.target_time() + 1e-12) ++mpc_longer_than_valid;
    if (!ov) {
      // scaled OTG baseline
      double scaled_T = -1;
      for (double s = 0.9; s > 0.05; s -= 0.1) {
        otg::GenerateOptions go;
        go.acceleration_scale = go.jerk_scale = s;
        TrajectoryResult so = otg::generate_jerk_limited(req, lim, go);
        if (so.ok && judge(so.trajectory, nullptr)) {
          scaled_T = so.trajectory.target_time();
          break;
        }
      }
      if (scaled_T > 0) ++scaled_ok;
      if (m.ok) {
        ++repaired;
        if (o.trajectory.target_time() > 0) ratio_otg.push_back(m.trajectory.target_time() / o.trajectory.target_time());
        if (scaled_T > 0) ratio_scaled.push_back(m.trajectory.target_time() / scaled_T);
        else {
          ++only_mpc;
          only_list.push_back("  #" + std::to_string(c) + " q0 = [" + csv(req.start.q) + "] q = [" +
                              csv(req.target.q) + "] qd = [" + csv(req.target.qd) + "] (OTG: " +
                              why + ")");
        }
      } else {
        ++repair_fail;
        if (list) std::printf("  not repaired #%d: %s\n", c, m.reason.c_str());
      }
    } else if (forced_done < forced) {
      ++forced_done;
      mpc::Options fo = opt;
      fo.always_optimize = true;
      mpc::Stats fs;
      t0 = now();
      TrajectoryResult f = mpc::generate(prob, req, lim, fo, &fs);
      t_forced.push_back(now() - t0);
      if (fs.mpc_duration > 0) ratio_forced.push_back(fs.mpc_duration / o.trajectory.target_time());
    }
  }
  bar.finish();
  std::printf("bench_mpc: %d seeded random Panda throw requests (seed %u), N = %d intervals\n", count,
              seed, intervals);
  std::printf("OTG (jerk-limited) calc time: median %.1f us, p99 %.1f us\n", 1e6 * pct(t_otg, 0.5),
              1e6 * pct(t_otg, 0.99));
  std::printf("OTG valid (kinematics + torque + Cartesian + height): %d / %d; violations:", otg_valid, count);
  for (auto& [k, v] : otg_why) std::printf(" %s %d", k.c_str(), v);
  std::printf("\n");
  std::printf("MPC where the OTG is valid (returns the warm start, checks only): median %.2f ms, p99 %.2f ms (%zu)\n",
              1e3 * pct(t_mpc_trivial, 0.5), 1e3 * pct(t_mpc_trivial, 0.99), t_mpc_trivial.size());
  std::printf("MPC solve time where it optimised: median %.2f ms, p99 %.2f ms, max %.2f ms (%zu solves); "
              "ratio median MPC / median OTG = %.0f\n",
              1e3 * pct(t_mpc_opt, 0.5), 1e3 * pct(t_mpc_opt, 0.99), 1e3 * pct(t_mpc_opt, 1.0),
              t_mpc_opt.size(), pct(t_mpc_opt, 0.5) / std::max(1e-12, pct(t_otg, 0.5)));
  std::printf("OTG invalid: %d; MPC repaired %d, failed %d; scaled-OTG baseline valid %d\n",
              count - otg_valid, repaired, repair_fail, scaled_ok);
  std::printf("duration MPC / OTG (repaired): median %.3f, min %.3f, max %.3f\n", pct(ratio_otg, 0.5),
              pct(ratio_otg, 0.0), pct(ratio_otg, 1.0));
  std::printf("duration MPC / scaled OTG (both valid): median %.3f, min %.3f, max %.3f (%zu)\n",
              pct(ratio_scaled, 0.5), pct(ratio_scaled, 0.0), pct(ratio_scaled, 1.0), ratio_scaled.size());
  std::printf("only the MPC reaches within torque/Cartesian/height limits: %d / %d\n", only_mpc, count);
  for (auto& s : only_list) std::printf("%s\n", s.c_str());
  std::printf("forced optimisation on valid OTG requests: %zu, solve median %.2f ms, p99 %.2f ms; "
              "grid MPC / OTG duration median %.3f (>= 1 expected: the OTG is time-optimal)\n",
              t_forced.size(), 1e3 * pct(t_forced, 0.5), 1e3 * pct(t_forced, 0.99), pct(ratio_forced, 0.5));
  std::printf("consistency: MPC ok but independent re-check fails: %d; MPC longer than a valid OTG: %d\n",
              mpc_verify_disagree, mpc_longer_than_valid);
  return 0;
}
