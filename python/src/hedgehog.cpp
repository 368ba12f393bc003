// setup.hedgehog(): the proposing feasibility plugin's precomputed table (the Velocity Hedgehog) as
// numpy arrays, through the interface-level FeasibilityChecker::table() (the bindings, like the
// core, do not include plugin headers). And setup.tool_position(q), the library's forward
// kinematics, for checking the table.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <string>

#include "py_plan.hpp"
#include "throwkit/error.hpp"
#include "throwkit/feasibility.hpp"
#include "throwkit/robot_model.hpp"
#include "throwkit/setup.hpp"

namespace py = pybind11;

namespace throwkit::python {
namespace {

py::array_t<double> owned(const std::vector<double>& v, std::vector<py::ssize_t> shape) {
  py::array_t<double> a(shape);
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

struct PyTable {
  std::shared_ptr<const FeasibilityTable> t;
  std::string source;  // the plugin's alias
};

}  // namespace

void bind_hedgehog(py::module_& m, py::class_<Setup, std::shared_ptr<Setup>>& setup) {
  py::class_<PyTable>(m, "HedgehogTable",
                      "The Velocity Hedgehog of the setup's proposer: grid axes z (m), phi, gamma (rad); per cell "
                      "max_speed (m/s, 0: empty cell) and the configuration q reaching it (NaN: empty; joint 1 "
                      "at 0 when the robot is symmetric about it). Arrays are copies")
      .def_property_readonly("name", [](const PyTable& p) { return p.t->name; })
      .def_property_readonly("source", [](const PyTable& p) { return p.source; })
      .def_property_readonly("axis_names", [](const PyTable& p) { return p.t->axis_names; })
      .def_property_readonly("z", [](const PyTable& p) { return owned(p.t->axes.at(0), {static_cast<py::ssize_t>(p.t->axes.at(0).size())}); })
      .def_property_readonly("phi", [](const PyTable& p) { return owned(p.t->axes.at(1), {static_cast<py::ssize_t>(p.t->axes.at(1).size())}); })
      .def_property_readonly("gamma", [](const PyTable& p) { return owned(p.t->axes.at(2), {static_cast<py::ssize_t>(p.t->axes.at(2).size())}); })
      .def_property_readonly("max_speed", [](const PyTable& p) {
        std::vector<py::ssize_t> shape;
        for (const auto& a : p.t->axes) shape.push_back(static_cast<py::ssize_t>(a.size()));
        return owned(p.t->value, shape);
      })
      .def_property_readonly("q", [](const PyTable& p) {
        std::vector<py::ssize_t> shape;
        for (const auto& a : p.t->axes) shape.push_back(static_cast<py::ssize_t>(a.size()));
        shape.push_back(p.t->dof);
        return owned(p.t->q, shape);
      })
      .def("__repr__", [](const PyTable& p) {
        std::string dims;
        for (std::size_t k = 0; k < p.t->axes.size(); ++k)
          dims += (k ? " x " : "") + std::to_string(p.t->axes[k].size()) + " " + p.t->axis_names.at(k);
        return "<throwkit.HedgehogTable " + p.t->name + " " + dims + " from " + p.source + ">";
      });

  setup.def("hedgehog", [](const std::shared_ptr<Setup>& s) {
    for (const auto& f : s->feasibility)
      if (auto t = f->table()) {
        if (t->axes.size() != 3 || t->axis_names.size() != 3)
          throw Error("Setup.hedgehog: the table of " + f->alias() + " has " + std::to_string(t->axes.size()) +
                      " axes, not z, phi, gamma");
        return PyTable{t, f->alias()};
      }
    throw Error("Setup.hedgehog: no feasibility plugin of " + s->config.file +
                " has a precomputed table (plugins.feasibility needs feasibility/hedgehog)");
  }, "The Velocity Hedgehog table of the setup's proposing feasibility plugin");

  setup.def("tool_position", [](const std::shared_ptr<Setup>& s, const Eigen::VectorXd& q) {
    if (q.size() != s->robot.dof())
      throw Error("Setup.tool_position: q has " + std::to_string(q.size()) + " entries, the arm " +
                  std::to_string(s->robot.dof()));
    RobotWorkspace ws(s->robot);
    return Eigen::Vector3d(forward_kinematics(s->robot, ws, q).translation());
  }, py::arg("q"), "Tool frame origin (m, arm base frame) at arm joint positions q (forward kinematics)");
}

}  // namespace throwkit::python
