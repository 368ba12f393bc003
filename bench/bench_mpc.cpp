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

struct Args {
  int count = 200, intervals = 12, forced = 40;
  unsigned seed = 7;
  bool list = false;
  double ftol = -1, xtol = -1;
  int maxeval = -1;
};

/// Command line (see the header); exits with 2 on a bad argument.
Args parse_args(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    auto next = [&] {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "%s needs a value\n", argv[i]);
        std::exit(2);
      }
      return argv[++i];
    };
    if (!std::strcmp(argv[i], "--count")) a.count = std::atoi(next());
    else if (!std::strcmp(argv[i], "--seed")) a.seed = static_cast<unsigned>(std::atoi(next()));
    else if (!std::strcmp(argv[i], "--intervals")) a.intervals = std::atoi(next());
    else if (!std::strcmp(argv[i], "--forced")) a.forced = std::atoi(next());
    else if (!std::strcmp(argv[i], "--list")) a.list = true;
    else if (!std::strcmp(argv[i], "--ftol")) a.ftol = std::atof(next());
    else if (!std::strcmp(argv[i], "--xtol")) a.xtol = std::atof(next());
    else if (!std::strcmp(argv[i], "--maxeval")) a.maxeval = std::atoi(next());
    else {
      std::fprintf(stderr, "unknown argument %s (see the header of bench/bench_mpc.cpp)\n", argv[i]);
      std::exit(2);
    }
  }
  return a;
}

/// What the run counts and times.
struct Tally {
  std::vector<double> t_otg, t_mpc_opt, t_mpc_trivial, ratio_otg, ratio_scaled, t_forced, ratio_forced;
  std::map<std::string, int> otg_why;
  int otg_valid = 0, otg_kin_fail = 0, repaired = 0, repair_fail = 0, only_mpc = 0, scaled_ok = 0,
      mpc_longer_than_valid = 0, forced_done = 0, mpc_verify_disagree = 0;
  std::vector<std::string> only_list;
};

void report(const Args& a, const Tally& t) {
  std::printf("bench_mpc: %d seeded random Panda throw requests (seed %u), N = %d intervals\n", a.count,
              a.seed, a.intervals);
  std::printf("OTG (jerk-limited) calc time: median %.1f us, p99 %.1f us\n", 1e6 * pct(t.t_otg, 0.5),
              1e6 * pct(t.t_otg, 0.99));
  std::printf("OTG valid (kinematics + torque + Cartesian + height): %d / %d; violations:", t.otg_valid, a.count);
  for (auto& [k, v] : t.otg_why) std::printf(" %s %d", k.c_str(), v);
  std::printf("\n");
  std::printf("MPC where the OTG is valid (returns the warm start, checks only): median %.2f ms, p99 %.2f ms (%zu)\n",
              1e3 * pct(t.t_mpc_trivial, 0.5), 1e3 * pct(t.t_mpc_trivial, 0.99), t.t_mpc_trivial.size());
  std::printf("MPC solve time where it optimised: median %.2f ms, p99 %.2f ms, max %.2f ms (%zu solves); "
              "ratio median MPC / median OTG = %.0f\n",
              1e3 * pct(t.t_mpc_opt, 0.5), 1e3 * pct(t.t_mpc_opt, 0.99), 1e3 * pct(t.t_mpc_opt, 1.0),
              t.t_mpc_opt.size(), pct(t.t_mpc_opt, 0.5) / std::max(1e-12, pct(t.t_otg, 0.5)));
  std::printf("OTG invalid: %d; MPC repaired %d, failed %d; scaled-OTG baseline valid %d\n",
              a.count - t.otg_valid, t.repaired, t.repair_fail, t.scaled_ok);
  std::printf("duration MPC / OTG (repaired): median %.3f, min %.3f, max %.3f\n", pct(t.ratio_otg, 0.5),
              pct(t.ratio_otg, 0.0), pct(t.ratio_otg, 1.0));
  std::printf("duration MPC / scaled OTG (both valid): median %.3f, min %.3f, max %.3f (%zu)\n",
              pct(t.ratio_scaled, 0.5), pct(t.ratio_scaled, 0.0), pct(t.ratio_scaled, 1.0), t.ratio_scaled.size());
  std::printf("only the MPC reaches within torque/Cartesian/height limits: %d / %d\n", t.only_mpc, a.count);
  for (auto& s : t.only_list) std::printf("%s\n", s.c_str());
  std::printf("forced optimisation on valid OTG requests: %zu, solve median %.2f ms, p99 %.2f ms; "
              "grid MPC / OTG duration median %.3f (>= 1 expected: the OTG is time-optimal)\n",
              t.t_forced.size(), 1e3 * pct(t.t_forced, 0.5), 1e3 * pct(t.t_forced, 0.99), pct(t.ratio_forced, 0.5));
  std::printf("consistency: MPC ok but independent re-check fails: %d; MPC longer than a valid OTG: %d\n",
              t.mpc_verify_disagree, t.mpc_longer_than_valid);
}

}  // namespace

int main(int argc, char** argv) {
  const Args args = parse_args(argc, argv);
  const Config cfg = load_config(std::string(THROWKIT_SOURCE_DIR) + "/configs/panda_ball.yaml");
  const RobotModel robot = load_robot_model(cfg.robot_urdf, cfg.robot_limits, cfg.tool_link);
  const ObjectModel object = load_object_model(cfg.object_file);
  mpc::Problem prob;
  prob.robot = &robot;
  prob.payload_mass = object.mass;
  prob.min_height = cfg.env.mounting.height + cfg.env.mounting.clearance;
  const KinematicLimits lim = kinematic_limits(robot);
  mpc::Options opt;
  opt.intervals = args.intervals;
  if (args.ftol >= 0) opt.ftol_rel = args.ftol;
  if (args.xtol >= 0) opt.xtol_rel = args.xtol;
  if (args.maxeval > 0) opt.max_evaluations = args.maxeval;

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
  std::mt19937_64 rng(args.seed);
  Tally t;
  Progress bar("bench_mpc", static_cast<size_t>(args.count));
  for (int c = 0; c < args.count; ++c, bar.add()) {
    const TrajectoryRequest req = sampler.draw(rng);
    double t0 = now();
    TrajectoryResult o = otg::generate_jerk_limited(req, lim);
    t.t_otg.push_back(now() - t0);
    std::string why;
    const bool ov = o.ok && judge(o.trajectory, &why);
    if (!o.ok) {
      ++t.otg_kin_fail;
      why = "kinematic/position";
    }
    if (ov) ++t.otg_valid; else ++t.otg_why[why];
    mpc::Stats st;
    t0 = now();
    TrajectoryResult m = mpc::generate(prob, req, lim, opt, &st);
    const double tm = now() - t0;
    (st.optimized ? t.t_mpc_opt : t.t_mpc_trivial).push_back(tm);
    if (args.list && st.optimized)
      std::printf("  #%d mpc %s: %.1f ms, %d solves, %d evaluations, %.1f ms in callbacks, %d rows, nlopt %d\n", c,
                  m.ok ? "ok" : "failed", 1e3 * tm, st.solves, st.evaluations, 1e3 * st.callback_seconds,
                  st.constraints, st.nlopt_result);
    if (m.ok && !judge(m.trajectory, nullptr)) ++t.mpc_verify_disagree;
    if (ov && m.ok && m.trajectory.target_time() > o.trajectory.target_time() + 1e-12) ++t.mpc_longer_than_valid;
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
      if (scaled_T > 0) ++t.scaled_ok;
      if (m.ok) {
        ++t.repaired;
        if (o.trajectory.target_time() > 0) t.ratio_otg.push_back(m.trajectory.target_time() / o.trajectory.target_time());
        if (scaled_T > 0) t.ratio_scaled.push_back(m.trajectory.target_time() / scaled_T);
        else {
          ++t.only_mpc;
          t.only_list.push_back("  #" + std::to_string(c) + " q0 = [" + csv(req.start.q) + "] q = [" +
                                csv(req.target.q) + "] qd = [" + csv(req.target.qd) + "] (OTG: " +
                                why + ")");
        }
      } else {
        ++t.repair_fail;
        if (args.list) std::printf("  not repaired #%d: %s\n", c, m.reason.c_str());
      }
    } else if (t.forced_done < args.forced) {
      ++t.forced_done;
      mpc::Options fo = opt;
      fo.always_optimize = true;
      mpc::Stats fs;
      t0 = now();
      TrajectoryResult f = mpc::generate(prob, req, lim, fo, &fs);
      t.t_forced.push_back(now() - t0);
      if (fs.mpc_duration > 0) t.ratio_forced.push_back(fs.mpc_duration / o.trajectory.target_time());
    }
  }
  bar.finish();
  report(args, t);
  return 0;
}
