// Table 1 in the simulator: the run of one config (see table1.hpp). Reports: table1_report.cpp.
#include "throwkit_apps/table1.hpp"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>

#include "throwkit/config.hpp"
#include "throwkit/error.hpp"
#include "throwkit/planner.hpp"
#include "throwkit/progress.hpp"
#include "throwkit/setup.hpp"
#include "throwkit_apps/sim_trials.hpp"

namespace throwkit::experiments {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

// The perturbation model of one feasible plan, reduced to the options' subset (the others off:
// the opening delay then stays at the plan's nominal one).
PerturbationModel model_for(const ThrowPlan& plan, const Setup& setup, const Table1Options& o) {
  PerturbationModel model =
      PerturbationModel::for_plan(plan, setup.object.release_delay_min, setup.object.release_delay_max);
  model.enabled = !o.nominal;
  if (!o.applies("delay")) model.delay_min = model.delay_max = plan.command.expected_delay;
  if (!o.applies("box")) model.box_sigma = 0;
  if (!o.applies("mass")) model.mass_rel = 0;
  if (!o.applies("drag")) model.drag_rel = 0;
  return model;
}

// Throws a feasible plan once in the simulator with perturbation draw i; fills t's simulated fields.
void simulate_throw(const Simulator& sim, const ThrowPlan& plan, const Setup& setup, const Table1Options& o, int i,
                    Table1Throw& t) {
  t.pert = model_for(plan, setup, o).sample(o.seed, i);
  const auto t0 = Clock::now();
  SimOutcome out;
  try {
    out = sim.simulate(plan, t.pert);
  } catch (const Error& e) {
    out.ok = false;
    out.reason = std::string("simulator error: ") + e.what();
  }
  t.sim_ms = ms_since(t0);
  t.simulated = true;
  t.sim_ok = out.ok;
  t.in_box = out.ok && out.in_box;
  t.landing_error = out.landing_error;
  t.max_tracking_error = out.max_tracking_error;
  t.reason = out.reason;
  t.box_size = plan.box.size;
  const Eigen::Vector3d true_centre = plan.box.center + t.pert.box_offset;
  const Eigen::Vector3d rel = out.landing - true_centre;
  const double c = std::cos(plan.box.yaw), s = std::sin(plan.box.yaw);
  t.landing_box = Eigen::Vector2d(c * rel.x() + s * rel.y(), -s * rel.x() + c * rel.y());
}

// Target i: drawn, planned, and thrown when feasible.
Table1Throw run_throw(const Planner& planner, const Simulator& sim, const Setup& setup, const Table1Row& row,
                      const Table1Options& o, int i) {
  const RangeTarget drawn = indexed_target(row.range, o.seed, i);
  Table1Throw t;
  t.distance = drawn.distance;
  t.height = drawn.height;
  t.target = drawn.position;
  ThrowPlan plan;
  const auto t0 = Clock::now();
  try {
    plan = planner.plan(planner.make_query(t.target));
  } catch (const Error& e) {
    t.planner_error = true;
    t.reason = std::string("planner error: ") + e.what();
  }
  t.plan_ms = ms_since(t0);
  if (!t.planner_error && !plan.feasible) {
    t.reason = plan.reason;
    t.failure_class = failure_class(plan);
  }
  t.feasible = !t.planner_error && plan.feasible;
  if (t.feasible) simulate_throw(sim, plan, setup, o, i, t);
  return t;
}

// Counts, the infeasible reasons' tally and the landing error statistics of the row's throws.
void summarise(Table1Row& res) {
  std::vector<double> errs;
  for (const auto& t : res.throws) {
    if (t.planner_error) {
      ++res.planner_errors;
      ++res.infeasible_reasons["planner_error"];
    } else if (!t.feasible) {
      ++res.infeasible;
      ++res.infeasible_reasons[t.failure_class];
    } else {
      ++res.feasible;
      ++res.simulated;
      if (!t.sim_ok) {
        ++res.unstable;
      } else {
        errs.push_back(t.landing_error);
        if (t.in_box) ++res.successes;
      }
    }
  }
  if (errs.empty()) return;
  double sum = 0, sq = 0;
  for (double e : errs) sum += e;
  res.err_mean = sum / errs.size();
  for (double e : errs) sq += (e - res.err_mean) * (e - res.err_mean);
  res.err_std = errs.size() > 1 ? std::sqrt(sq / (errs.size() - 1)) : 0.0;
  res.err_min = *std::min_element(errs.begin(), errs.end());
  res.err_max = *std::max_element(errs.begin(), errs.end());
}

}  // namespace

bool Table1Options::applies(const std::string& what) const {
  return perturb.empty() || std::find(perturb.begin(), perturb.end(), what) != perturb.end();
}

std::string failure_class(const ThrowPlan& plan) {
  std::string c(to_string(plan.status));
  // the rejection reason that dropped the most candidates, by its typed fields
  const RejectionCount* top = nullptr;
  for (const auto& r : plan.rejections)
    if (!top || r.count > top->count) top = &r;
  if (top) {
    c += " (" + std::string(to_string(top->first.stage));
    if (top->first.quantity != Quantity::none) c += ": " + std::string(to_string(top->first.quantity));
    if (top->first.part != MotionPart::none) c += " in the " + std::string(to_string(top->first.part));
    c += ")";
  }
  return c;
}

Table1Row run_table1_config(const std::string& file, const Table1Options& o) {
  Table1Row res;
  Config cfg = load_config(file);
  res.file = file;
  res.stem = fs::path(file).stem().string();
  res.effector = cfg.effector.alias;
  auto setup = make_setup(cfg, SetupOptions{.progress = o.progress});
  res.pneumatic = setup->effector && setup->effector->capabilities().static_release;
  res.object = setup->object.name;
  const std::shared_ptr<const Simulator> sim = simulator_for(*setup);
  Planner planner(setup, load_planner_options(cfg));
  res.robust = planner.options().robust;
  if (res.pneumatic) {
    if (!cfg.default_target)
      throw Error(file + ": a pneumatic config needs target_box.default_target for bench table1 (its distance "
                         "sets the throw distance)");
    const double d = cfg.default_target->head<2>().norm();
    res.range.distance_min = res.range.distance_max = d;
  }

  const auto t_start = Clock::now();
  Progress bar("table1 " + res.stem, static_cast<std::size_t>(o.throws), o.progress);
  for (int i = 0; i < o.throws; ++i) {
    res.throws.push_back(run_throw(planner, *sim, *setup, res, o, i));
    bar.add();
  }
  bar.finish();
  res.wall_s = std::chrono::duration<double>(Clock::now() - t_start).count();
  summarise(res);
  return res;
}

}  // namespace throwkit::experiments
