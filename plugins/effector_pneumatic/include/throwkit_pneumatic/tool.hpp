#pragma once
// The UNIPI pneumatic hand-tool of DARKO D4.5 section 3: the arm holds still and the object, held
// by a suction cup, is pushed out along the tool axis by reversing the airflow. The exit speed is
// set by the supply pressure (0..10 bar, set linearly by a 0..10 V command [D4.5 3.1]) and the
// opening time of the solenoid valve.
//
// Frames: the tool axis is the robot tool frame's +z (the Panda hand's approach axis). The suction
// cup face sits `length` metres along it from the tool frame origin; the object's centre is then at
// tool * Translation(0, 0, length) * object.grasp (see pneumatic_object()).
#include <string>

#include "throwkit/object_model.hpp"

namespace throwkit {

class YamlReader;
struct Setup;

/// Parameters of the pneumatic hand-tool. Values marked "assumed" are ours: D4.5 gives the pressure
/// range and the voltage map only (the hardware is in D2.1, which we do not have).
struct PneumaticTool {
  std::string name = "pneumatic_tool";
  std::string file;                 ///< YAML it was read from ("" for defaults)
  double cup_area = 1.2566370614359172e-3;  ///< suction-cup area (m^2); default: 40 mm cup (assumed)
  double efficiency = 0.01;         ///< share of p*A*t that becomes object momentum (assumed)
  double max_pressure_bar = 10.0;   ///< [D4.5 3.1]: 0..10 bar for the first prototype
  double voltage_min = 0.0, voltage_max = 10.0;  ///< command voltage at 0 and max pressure [D4.5 3.1]
  double valve_ms_min = 20, valve_ms_max = 100;  ///< accepted valve opening times (ms, assumed)
  double valve_ms_nominal = 60;     ///< valve time used first when planning (ms, assumed)
  double length = 0.15;             ///< tool frame origin -> cup face along the tool axis (m, assumed)
  double delay_nominal = 0.02, delay_min = 0.01, delay_max = 0.03;  ///< valve command -> launch (s, assumed)

  /// Command voltage for a pressure (linear map [D4.5 3.1]). Throws if outside [0, max_pressure_bar].
  double voltage_for(double pressure_bar) const;
  /// Throws throwkit::Error naming `where` when an invariant fails.
  void validate(const std::string& where) const;
};

/// Reads a tool YAML strictly (unknown keys and out-of-range values are throwkit::Errors naming
/// the file and key):
///   name: unipi_pneumatic_tool
///   cup_diameter: 0.040       # m (or cup_area: m^2, not both)
///   efficiency: 0.01          # (0, 1]
///   max_pressure_bar: 10      # > 0
///   voltage_range: [0, 10]    # V at 0 bar and at max_pressure_bar
///   valve_ms_range: [20, 100] # ms
///   valve_ms_nominal: 60      # ms, within the range
///   length: 0.15              # m, tool frame -> cup face along tool z, >= 0
///   valve_delay: {nominal: 0.02, min: 0.01, max: 0.03}   # s
PneumaticTool load_pneumatic_tool(const std::string& file);
PneumaticTool read_pneumatic_tool(const YamlReader& reader);
/// The built-in defaults (the values above), validated.
PneumaticTool default_pneumatic_tool();

/// The object as the robot's tool frame carries it when it sits on the tool's cup: grasp offset
/// moved `tool.length` further along tool z. Give this object to simulators and collision checkers.
ObjectModel pneumatic_object(const ObjectModel& object, const PneumaticTool& tool);

/// The tool of the setup's effector, read from the config's plugins.effector params as
/// effector/pneumatic reads them (params.tool, else the defaults). Throws throwkit::Error naming the
/// config when the setup's effector does not declare static_release, or when the tool YAML is bad.
PneumaticTool pneumatic_tool_of(const Setup& setup);

}  // namespace throwkit
