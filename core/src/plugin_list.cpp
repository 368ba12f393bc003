#include "throwkit/plugin_list.hpp"

#include <exception>

#include "throwkit/end_effector.hpp"
#include "throwkit/feasibility.hpp"
#include "throwkit/flight_model.hpp"
#include "throwkit/simulator.hpp"
#include "throwkit/trajectory.hpp"

namespace throwkit {

nlohmann::json plugin_capabilities_json(const PluginInfo& info) {
  auto& reg = PluginRegistry::instance();
  nlohmann::json j = nlohmann::json::object();
  if (info.kind == "flight") {
    auto c = reg.create<FlightModel>(info.alias)->capabilities();
    j = {{"closed_form", c.closed_form}, {"backward", c.backward}, {"drag", c.drag}, {"planar", c.planar}};
  } else if (info.kind == "feasibility") {
    auto c = reg.create<FeasibilityChecker>(info.alias)->capabilities();
    j = {{"proposes", c.proposes}, {"checks", c.checks}, {"mobile_base", c.mobile_base}};
  } else if (info.kind == "trajectory") {
    auto c = reg.create<TrajectoryGenerator>(info.alias)->capabilities();
    j = {{"time_optimal", c.time_optimal}, {"torque_limits", c.torque_limits},
         {"height_constraint", c.height_constraint}, {"mobile_base", c.mobile_base}, {"braking", c.braking}};
  } else if (info.kind == "effector") {
    auto c = reg.create<EndEffector>(info.alias)->capabilities();
    j = {{"moving_release", c.moving_release}, {"static_release", c.static_release}, {"delay_window", c.delay_window}};
  } else if (info.kind == "sim") {
    auto c = reg.create<Simulator>(info.alias)->capabilities();
    j = {{"finger_release", c.finger_release}, {"pneumatic_release", c.pneumatic_release},
         {"perturbations", c.perturbations}};
  }
  return j;
}

nlohmann::json plugin_list_json() {
  nlohmann::json out = nlohmann::json::array();
  for (const PluginInfo& p : PluginRegistry::instance().plugins()) {
    nlohmann::json cap;
    try {
      cap = plugin_capabilities_json(p);
    } catch (const std::exception& e) {
      cap = {{"error", e.what()}};
    }
    out.push_back({{"alias", p.alias}, {"kind", p.kind}, {"library", p.library},
                   {"class", p.class_name}, {"capabilities", cap}});
  }
  return out;
}

}  // namespace throwkit
