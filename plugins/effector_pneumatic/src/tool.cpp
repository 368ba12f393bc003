// Pneumatic tool parameters: YAML reading, invariants, voltage map, the object on the cup (see
// throwkit_pneumatic/tool.hpp).
#include "throwkit_pneumatic/tool.hpp"

#include <cmath>
#include <sstream>

#include "throwkit/config.hpp"
#include "throwkit/error.hpp"
#include "throwkit/setup.hpp"
#include "throwkit/yaml_reader.hpp"

namespace throwkit {

namespace {
std::string num(double v, int prec = 3) {
  std::ostringstream os;
  os.precision(prec);
  os << std::fixed << v;
  return os.str();
}
}  // namespace

double PneumaticTool::voltage_for(double p) const {
  if (!std::isfinite(p) || p < 0 || p > max_pressure_bar)
    throw Error("pneumatic tool '" + name + "': pressure " + num(p) + " bar is outside [0, " +
                num(max_pressure_bar, 1) + "] bar");
  return voltage_min + (voltage_max - voltage_min) * p / max_pressure_bar;
}

void PneumaticTool::validate(const std::string& where) const {
  auto fail = [&](const std::string& m) { throw Error(where + ": " + m); };
  if (!(cup_area > 0) || !std::isfinite(cup_area)) fail("cup area " + std::to_string(cup_area) + " m^2 must be > 0");
  if (!(efficiency > 0 && efficiency <= 1)) fail("efficiency " + std::to_string(efficiency) + " must be in (0, 1]");
  if (!(max_pressure_bar > 0) || !std::isfinite(max_pressure_bar))
    fail("max_pressure_bar " + std::to_string(max_pressure_bar) + " must be > 0");
  if (!std::isfinite(voltage_min) || !std::isfinite(voltage_max) || voltage_min == voltage_max)
    fail("voltage_range [" + std::to_string(voltage_min) + ", " + std::to_string(voltage_max) +
         "] must be two different finite voltages");
  if (!(valve_ms_min > 0 && valve_ms_min <= valve_ms_max) || !std::isfinite(valve_ms_max))
    fail("valve_ms_range [" + std::to_string(valve_ms_min) + ", " + std::to_string(valve_ms_max) +
         "] must satisfy 0 < min <= max");
  if (!(valve_ms_nominal >= valve_ms_min && valve_ms_nominal <= valve_ms_max))
    fail("valve_ms_nominal " + std::to_string(valve_ms_nominal) + " must lie in valve_ms_range");
  if (!(length >= 0 && length < 2)) fail("length " + std::to_string(length) + " m must be in [0, 2)");
  if (!(0 <= delay_min && delay_min <= delay_nominal && delay_nominal <= delay_max && delay_max <= 2))
    fail("valve_delay must satisfy 0 <= min <= nominal <= max <= 2 s (got " + std::to_string(delay_min) +
         ", " + std::to_string(delay_nominal) + ", " + std::to_string(delay_max) + ")");
}

PneumaticTool read_pneumatic_tool(const YamlReader& r) {
  PneumaticTool t;
  t.file = r.file();
  t.name = r.get_string("name", t.name);
  if (r.has("cup_diameter") && r.has("cup_area"))
    r.fail("cup_area", "give cup_diameter or cup_area, not both");
  if (r.has("cup_diameter")) {
    const double d = r.get_double_in("cup_diameter", 0.04, 1e-4, 1.0);
    t.cup_area = M_PI * d * d / 4;
  } else {
    t.cup_area = r.get_double_in("cup_area", t.cup_area, 1e-8, 1.0);
  }
  t.efficiency = r.get_double_in("efficiency", t.efficiency, 1e-9, 1.0);
  t.max_pressure_bar = r.get_double_in("max_pressure_bar", t.max_pressure_bar, 1e-3, 1000);
  const auto vr = r.get_doubles("voltage_range", {t.voltage_min, t.voltage_max}, 2);
  t.voltage_min = vr[0];
  t.voltage_max = vr[1];
  const auto vm = r.get_doubles("valve_ms_range", {t.valve_ms_min, t.valve_ms_max}, 2);
  t.valve_ms_min = vm[0];
  t.valve_ms_max = vm[1];
  t.valve_ms_nominal = r.get_double_in("valve_ms_nominal", t.valve_ms_nominal, 0, 1e5);
  t.length = r.get_double_in("length", t.length, 0, 2);
  if (r.has("valve_delay")) {
    YamlReader d = r.child("valve_delay");
    t.delay_nominal = d.get_double_in("nominal", t.delay_nominal, 0, 2);
    t.delay_min = d.get_double_in("min", t.delay_min, 0, 2);
    t.delay_max = d.get_double_in("max", t.delay_max, 0, 2);
    d.finish();
  }
  r.finish();
  t.validate(r.file());
  return t;
}

PneumaticTool load_pneumatic_tool(const std::string& file) {
  return read_pneumatic_tool(YamlReader::load_file(file));
}

PneumaticTool default_pneumatic_tool() {
  PneumaticTool t;
  t.validate("effector/pneumatic default tool");
  return t;
}

PneumaticTool pneumatic_tool_of(const Setup& setup) {
  if (!setup.effector || !setup.effector->capabilities().static_release)
    throw Error(setup.config.file + ": plugins.effector '" + (setup.effector ? setup.effector->alias() : std::string()) +
                "' is not the pneumatic tool (effector/pneumatic, static_release)");
  const YamlReader params = plugin_params(setup.config.effector, setup.config.file);
  if (params.has("tool")) return load_pneumatic_tool(params.get_path("tool"));
  return default_pneumatic_tool();
}

ObjectModel pneumatic_object(const ObjectModel& object, const PneumaticTool& tool) {
  ObjectModel o = object;
  o.grasp = Eigen::Translation3d(0, 0, tool.length) * object.grasp;
  return o;
}

}  // namespace throwkit
