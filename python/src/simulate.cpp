// throwkit.simulate: seeded simulation trials of a plan (throwkit_apps/sim_trials.hpp, the trials
// `throwkit simulate` runs), with per-trial landing points and success as numpy arrays.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <cstdint>
#include <memory>

#include "py_plan.hpp"
#include "throwkit/error.hpp"
#include "throwkit/setup.hpp"
#include "throwkit/status.hpp"
#include "throwkit_apps/sim_trials.hpp"

namespace py = pybind11;

namespace throwkit::python {
namespace {

struct SimResult {
  experiments::TrialSummary summary;
  std::string simulator;
  bool perturbations = true;
  std::uint64_t seed = 0;
};

SimResult simulate(const std::shared_ptr<Setup>& setup, const PyPlan& plan, int trials, std::uint64_t seed,
                   bool perturbations) {
  if (!setup) throw Error("simulate: setup is None");
  if (!plan.plan.feasible)
    throw Error("simulate: the plan is not feasible (status " + std::string(to_string(plan.plan.status)) +
                "); only a verified throw can be simulated");
  py::gil_scoped_release nogil;
  SimResult r;
  const std::shared_ptr<const Simulator> sim = experiments::simulator_for(*setup);
  experiments::PerturbationModel model = experiments::PerturbationModel::for_plan(
      plan.plan, setup->object.release_delay_min, setup->object.release_delay_max);
  model.enabled = perturbations;
  r.summary = experiments::run_trials(*sim, plan.plan, model, trials, seed, false);
  r.simulator = sim->alias();
  r.perturbations = perturbations;
  r.seed = seed;
  return r;
}

/// One row per trial of f(result) (e.g. the landing point), as an owned array.
template <int Cols, class F>
Eigen::Matrix<double, Eigen::Dynamic, Cols> per_trial(const SimResult& r, F f) {
  Eigen::Matrix<double, Eigen::Dynamic, Cols> out(static_cast<Eigen::Index>(r.summary.results.size()), Cols);
  for (std::size_t k = 0; k < r.summary.results.size(); ++k) out.row(static_cast<Eigen::Index>(k)) = f(r.summary.results[k]);
  return out;
}

}  // namespace

void bind_simulate(py::module_& m) {
  using Row3 = Eigen::RowVector3d;
  using Row1 = Eigen::Matrix<double, 1, 1>;
  py::class_<SimResult>(m, "SimulationResult", "Seeded simulation trials of one plan (arrays: one row per trial)")
      .def_property_readonly("trials", [](const SimResult& r) { return r.summary.trials; })
      .def_property_readonly("successes", [](const SimResult& r) { return r.summary.successes; })
      .def_property_readonly("success_rate", [](const SimResult& r) { return r.summary.success_rate; })
      .def_property_readonly("unstable", [](const SimResult& r) { return r.summary.failures_unstable; })
      .def_property_readonly("landing_error_mean", [](const SimResult& r) { return r.summary.landing_error_mean; })
      .def_property_readonly("landing_error_std", [](const SimResult& r) { return r.summary.landing_error_std; })
      .def_property_readonly("simulator", [](const SimResult& r) { return r.simulator; })
      .def_property_readonly("seed", [](const SimResult& r) { return r.seed; })
      .def_property_readonly("perturbations", [](const SimResult& r) { return r.perturbations; })
      .def_property_readonly("landing", [](const SimResult& r) {
        return per_trial<3>(r, [](const experiments::TrialResult& t) { return Row3(t.outcome.landing.transpose()); });
      })
      .def_property_readonly("rest", [](const SimResult& r) {
        return per_trial<3>(r, [](const experiments::TrialResult& t) { return Row3(t.outcome.rest.transpose()); });
      })
      .def_property_readonly("landing_error", [](const SimResult& r) {
        return Eigen::VectorXd(per_trial<1>(r, [](const experiments::TrialResult& t) { return Row1(t.outcome.landing_error); }));
      })
      .def_property_readonly("in_box", [](const SimResult& r) {
        std::vector<bool> v;
        for (const auto& t : r.summary.results) v.push_back(t.outcome.in_box);
        return py::array_t<bool>(py::cast(v));
      })
      .def_property_readonly("ok", [](const SimResult& r) {
        std::vector<bool> v;
        for (const auto& t : r.summary.results) v.push_back(t.outcome.ok);
        return py::array_t<bool>(py::cast(v));
      });

  m.def("simulate", &simulate, py::arg("setup"), py::arg("plan"), py::arg("trials") = 100, py::arg("seed") = 1,
        py::arg("perturbations") = true,
        "Runs `trials` seeded simulation trials of a feasible plan with the setup's simulator (the perturbations "
        "of `throwkit simulate`: opening delay, box position, mass, drag; perturbations=False: nominal)");
}

}  // namespace throwkit::python
