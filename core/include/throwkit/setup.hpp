#pragma once
// Setup: everything a config describes, loaded and configured: robot, object, plugins, BRT.
// Offline data (BRT, hedgehog) is loaded once here and reused by every query (replanning).
#include <memory>
#include <vector>

#include "throwkit/config.hpp"
#include "throwkit/end_effector.hpp"
#include "throwkit/feasibility.hpp"
#include "throwkit/flight_model.hpp"
#include "throwkit/object_model.hpp"
#include "throwkit/plugin.hpp"
#include "throwkit/robot_model.hpp"
#include "throwkit/simulator.hpp"
#include "throwkit/trajectory.hpp"

namespace throwkit {

struct SetupOptions {
  bool load_plugins = true;   ///< false: robot and object only
  bool build_brt = true;      ///< build/load the BRT (needs the flight plugin)
  bool load_feasibility = true;  ///< configure the feasibility plugins (hedgehog builds its VH)
  bool progress = true;
};

/// Immutable once make_setup returns it, and shared by pointer (Planners keep a shared_ptr).
/// Not copyable: its plugin context points at its own robot, object and environment.
struct Setup {
  Setup() = default;
  Setup(const Setup&) = delete;
  Setup& operator=(const Setup&) = delete;

  Config config;
  RobotModel robot;
  ObjectModel object;
  PluginContext ctx;
  std::shared_ptr<FlightModel> flight;
  std::shared_ptr<const Brt> brt;
  std::vector<std::shared_ptr<FeasibilityChecker>> feasibility;
  std::shared_ptr<TrajectoryGenerator> trajectory;
  std::shared_ptr<EndEffector> effector;
  std::shared_ptr<Simulator> simulator;
};

/// Loads everything `config` describes (robot, object, plugins, offline data). Throws
/// throwkit::Error naming the file and key on bad input or a missing plugin.
std::shared_ptr<Setup> make_setup(const Config& config, const SetupOptions& opt = {});

/// Builds or loads the BRT for a setup's flight model and object (implemented with the BRT).
std::shared_ptr<const Brt> setup_brt(const Setup& setup, bool progress);

}  // namespace throwkit
