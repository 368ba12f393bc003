#pragma once
// What the binding files of the throwkit Python module share (python/src/*.cpp).
#include <pybind11/pybind11.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "throwkit/plan.hpp"

namespace throwkit::python {

/// A plan as Python sees it: the C++ result, its JSON (plan_json, made once) and the sampled arrays.
struct PyPlan {
  ThrowPlan plan;
  nlohmann::json json;
  std::vector<std::string> joint_names;
  Eigen::VectorXd t;
  Eigen::MatrixXd q, qd, qdd;      ///< N x dof (arm joints, then base x, y)
  Eigen::MatrixXd flight;          ///< M x 3 object centre from release to the box opening (m)
  Eigen::VectorXd flight_t;        ///< M times of `flight` (trajectory clock, s)
};

/// Adds throwkit.simulate and its result class (simulate.cpp).
void bind_simulate(pybind11::module_& m);

}  // namespace throwkit::python
