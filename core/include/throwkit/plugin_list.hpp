#pragma once
// The loaded plugins as JSON: what `throwkit plugins --json` prints and throwkit.plugins() returns
// (one listing for every door: CLI, Python).
#include <nlohmann/json.hpp>

#include "throwkit/registry.hpp"

namespace throwkit {

/// The capabilities of one registered plugin as a JSON object, read from a fresh instance of it
/// (flight: closed_form, backward, drag, planar; feasibility: proposes, checks, mobile_base;
/// trajectory: time_optimal, torque_limits, height_constraint, mobile_base, braking; effector:
/// moving_release, static_release, delay_window; sim: finger_release, pneumatic_release,
/// perturbations). An empty object for another kind. Throws what instantiating the plugin throws.
nlohmann::json plugin_capabilities_json(const PluginInfo& info);

/// Every plugin loaded by the process-wide registry, in the registry's order: an array of
/// {alias, kind, library, class, capabilities}; a plugin that cannot be instantiated gets
/// capabilities {"error": message} instead of failing the listing.
nlohmann::json plugin_list_json();

}  // namespace throwkit
