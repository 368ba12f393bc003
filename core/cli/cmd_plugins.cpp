// `throwkit plugins [--json]`: every loaded plugin with its kind, library and capabilities.
#include "command.hpp"
#include "throwkit/end_effector.hpp"
#include "throwkit/feasibility.hpp"
#include "throwkit/flight_model.hpp"
#include "throwkit/format.hpp"
#include "throwkit/registry.hpp"
#include "throwkit/simulator.hpp"
#include "throwkit/trajectory.hpp"

namespace throwkit::cli {
namespace {

nlohmann::json capabilities_of(const PluginInfo& info) {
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

CommandRegistration reg_plugins(10, [](CLI::App& app) {
  auto* cmd = app.add_subcommand("plugins", "List the loaded plugins: alias, kind, library, capabilities");
  auto json = std::make_shared<bool>(false);
  cmd->add_flag("--json", *json, "Print JSON");
  cmd->callback([json] {
    auto& reg = PluginRegistry::instance();
    nlohmann::json out = nlohmann::json::array();
    for (const auto& p : reg.plugins()) {
      nlohmann::json cap;
      try {
        cap = capabilities_of(p);
      } catch (const std::exception& e) {
        cap = {{"error", e.what()}};
      }
      out.push_back({{"alias", p.alias}, {"kind", p.kind}, {"library", p.library},
                     {"class", p.class_name}, {"capabilities", cap}});
    }
    if (*json) {
      print_json({{"schema_version", kOutputSchemaVersion}, {"plugins", out}, {"errors", reg.errors()},
                  {"search_path", PluginRegistry::default_search_path()}});
    } else {
      for (const auto& p : out)
        std::cout << p["alias"].get<std::string>() << "  (" << p["kind"].get<std::string>() << ")  "
                  << p["library"].get<std::string>() << "\n    " << p["capabilities"].dump() << "\n";
      if (out.empty()) std::cout << "no plugins found\n";
      for (const auto& e : reg.errors()) std::cerr << "warning: " << e << "\n";
    }
  });
});

}  // namespace
}  // namespace throwkit::cli
