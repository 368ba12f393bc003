// Pneumatic hand-tool: parameters, physics launch model, generic inverse, throw log I/O and the
// synthetic log (see pneumatic.hpp).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>

#include "throwkit/config.hpp"
#include "throwkit/error.hpp"
#include "throwkit_pneumatic/pneumatic.hpp"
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
constexpr double kPaPerBar = 1e5;
}  // namespace

// ------------------------------------------------------------------------------------ tool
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

PneumaticTool pneumatic_tool_of(const Setup& setup) {
  if (!setup.effector || !setup.effector->capabilities().static_release)
    throw Error(setup.config.file + ": plugins.effector '" + (setup.effector ? setup.effector->alias() : std::string()) +
                "' is not the pneumatic tool (effector/pneumatic, static_release)");
  const YamlReader params = plugin_params(setup.config.effector, setup.config.file);
  if (params.has("tool")) return load_pneumatic_tool(params.get_path("tool"));
  PneumaticTool t;
  t.validate("effector/pneumatic default tool");
  return t;
}

ObjectModel pneumatic_object(const ObjectModel& object, const PneumaticTool& tool) {
  ObjectModel o = object;
  o.grasp = Eigen::Translation3d(0, 0, tool.length) * object.grasp;
  return o;
}

// ---------------------------------------------------------------------------- launch models
LaunchModel::~LaunchModel() = default;
PneumaticEffector::~PneumaticEffector() = default;

ReleaseCommand PneumaticEffector::push_command(double release_time, const ThrowCandidate& candidate,
                                               double valve_ms) const {
  if (!std::isfinite(release_time) || release_time < 0)
    throw Error("effector plugin '" + alias() + "': release time " + std::to_string(release_time) +
                " must be finite and >= 0");
  const PneumaticTool& t = tool();
  if (!std::isfinite(valve_ms) || valve_ms < t.valve_ms_min || valve_ms > t.valve_ms_max)
    throw Error("effector plugin '" + alias() + "': valve time " + num(valve_ms, 1) +
                " ms is outside the tool's valve_ms_range [" + num(t.valve_ms_min, 1) + ", " +
                num(t.valve_ms_max, 1) + "] (" + (t.file.empty() ? "defaults" : t.file) + ")");
  return do_push_command(release_time, candidate, valve_ms);
}

PressureSolution LaunchModel::pressure_for(double speed, const LaunchConditions& c,
                                           double max_bar) const {
  PressureSolution s;
  if (!std::isfinite(speed) || speed < 0)
    throw Error("launch model '" + name() + "': exit speed " + std::to_string(speed) +
                " m/s must be finite and >= 0");
  const double hi_scan = 3 * max_bar;
  const int n = 600;
  double p_prev = 0, f_prev = exit_speed(0, c) - speed;
  if (f_prev > 0) {
    // Slower than the model's speed at 0 bar: extrapolate linearly with the slope at 0.
    const double slope = (exit_speed(0.01 * max_bar, c) - exit_speed(0, c)) / (0.01 * max_bar);
    s.pressure_bar = slope > 0 ? -f_prev / slope : -INFINITY;
    s.reason = "exit speed " + num(speed) + " m/s is below the " + name() + " launch model's " +
               num(speed + f_prev) + " m/s at 0 bar: it would need " + num(s.pressure_bar, 2) +
               " bar (< 0)";
    return s;
  }
  for (int i = 1; i <= n; ++i) {
    const double p = hi_scan * i / n;
    const double f = exit_speed(p, c) - speed;
    if (f >= 0) {
      double lo = p_prev, hi = p;
      for (int k = 0; k < 60; ++k) {
        const double mid = 0.5 * (lo + hi);
        (exit_speed(mid, c) - speed >= 0 ? hi : lo) = mid;
      }
      s.pressure_bar = 0.5 * (lo + hi);
      break;
    }
    p_prev = p;
    f_prev = f;
    if (i == n) {
      s.pressure_bar = INFINITY;
      s.reason = "exit speed " + num(speed) + " m/s is beyond the " + name() + " launch model even at " +
                 num(hi_scan, 1) + " bar (tool maximum " + num(max_bar, 1) + " bar)";
      return s;
    }
  }
  if (s.pressure_bar > max_bar) {
    s.reason = "exit speed " + num(speed) + " m/s needs " + num(s.pressure_bar, 2) + " bar, above the tool's " +
               num(max_bar, 1) + " bar (valve " + num(c.valve_s * 1e3, 1) + " ms, " + name() + " model)";
    return s;
  }
  s.in_range = true;
  return s;
}

double PhysicsLaunchModel::exit_speed(double p, const LaunchConditions& c) const {
  if (!(c.mass > 0) || !(c.valve_s >= 0)) throw Error("physics launch model: mass must be > 0 and valve time >= 0");
  return p * kPaPerBar * area_ * c.valve_s * eff_ / c.mass;
}

PressureSolution PhysicsLaunchModel::pressure_for(double speed, const LaunchConditions& c,
                                                  double max_bar) const {
  if (!std::isfinite(speed) || speed < 0)
    throw Error("launch model 'physics': exit speed " + std::to_string(speed) + " m/s must be finite and >= 0");
  if (!(c.mass > 0) || !(c.valve_s > 0))
    throw Error("physics launch model: mass (" + std::to_string(c.mass) + " kg) and valve time (" +
                std::to_string(c.valve_s) + " s) must be > 0");
  PressureSolution s;
  s.pressure_bar = speed * c.mass / (kPaPerBar * area_ * c.valve_s * eff_);
  if (s.pressure_bar > max_bar) {
    s.reason = "exit speed " + num(speed) + " m/s of a " + num(c.mass * 1e3, 0) + " g object needs " +
               num(s.pressure_bar, 2) + " bar, above the tool's " + num(max_bar, 1) + " bar (valve " +
               num(c.valve_s * 1e3, 1) + " ms, physics model)";
    return s;
  }
  s.in_range = true;
  return s;
}

// ------------------------------------------------------------------------------ throw log
namespace {
std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  for (char ch : line) {
    if (ch == ',') {
      out.push_back(cur);
      cur.clear();
    } else if (ch != '\r') {
      cur += ch;
    }
  }
  out.push_back(cur);
  for (auto& s : out) {
    const auto b = s.find_first_not_of(" \t"), e = s.find_last_not_of(" \t");
    s = b == std::string::npos ? "" : s.substr(b, e - b + 1);
  }
  return out;
}
}  // namespace

std::vector<ThrowLogRow> read_throw_log(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw Error("throw log " + file + ": cannot open (check the path; --log expects a CSV file)");
  const std::vector<std::string> required = {"object", "pressure_bar", "valve_ms", "tool_height_m",
                                             "tool_pitch_deg"};
  std::map<std::string, int> col;
  std::vector<ThrowLogRow> rows;
  std::string line;
  int ln = 0;
  size_t ncols = 0;
  while (std::getline(in, line)) {
    ++ln;
    if (line.empty() || line[0] == '#' || line.find_first_not_of(" \t\r") == std::string::npos) continue;
    auto cells = split_csv(line);
    if (col.empty()) {
      for (size_t i = 0; i < cells.size(); ++i) {
        if (col.count(cells[i])) throw Error(file + ":" + std::to_string(ln) + ": column '" + cells[i] + "' appears twice");
        col[cells[i]] = static_cast<int>(i);
      }
      for (const auto& r : required)
        if (!col.count(r))
          throw Error(file + ":" + std::to_string(ln) + ": header lacks column '" + r +
                      "' (expected object,pressure_bar,valve_ms,tool_height_m,tool_pitch_deg,"
                      "distance_m,exit_speed_mps)");
      if (!col.count("distance_m") && !col.count("exit_speed_mps"))
        throw Error(file + ":" + std::to_string(ln) + ": header needs a distance_m or exit_speed_mps column");
      for (const auto& [name, i] : col) {
        (void)i;
        if (std::find(required.begin(), required.end(), name) == required.end() && name != "distance_m" &&
            name != "exit_speed_mps")
          throw Error(file + ":" + std::to_string(ln) + ": unknown column '" + name + "'");
      }
      ncols = cells.size();
      continue;
    }
    if (cells.size() != ncols)
      throw Error(file + ":" + std::to_string(ln) + ": " + std::to_string(cells.size()) + " cells, header has " +
                  std::to_string(ncols));
    ThrowLogRow r;
    r.line = ln;
    auto number = [&](const std::string& c, bool optional) {
      auto it = col.find(c);
      if (it == col.end()) return std::numeric_limits<double>::quiet_NaN();
      const std::string& s = cells[it->second];
      if (s.empty()) {
        if (optional) return std::numeric_limits<double>::quiet_NaN();
        throw Error(file + ":" + std::to_string(ln) + ": column " + c + " is empty");
      }
      size_t used = 0;
      double v = 0;
      try {
        v = std::stod(s, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != s.size() || !std::isfinite(v))
        throw Error(file + ":" + std::to_string(ln) + ": column " + c + " = '" + s + "' is not a finite number");
      return v;
    };
    r.object = cells[col["object"]];
    if (r.object.empty()) throw Error(file + ":" + std::to_string(ln) + ": column object is empty");
    r.pressure_bar = number("pressure_bar", false);
    r.valve_ms = number("valve_ms", false);
    r.tool_height = number("tool_height_m", false);
    r.tool_pitch_deg = number("tool_pitch_deg", false);
    r.distance = number("distance_m", true);
    r.exit_speed = number("exit_speed_mps", true);
    if (r.pressure_bar < 0 || r.valve_ms <= 0)
      throw Error(file + ":" + std::to_string(ln) + ": pressure_bar must be >= 0 and valve_ms > 0");
    rows.push_back(r);
  }
  if (col.empty()) throw Error("throw log " + file + ": no header line");
  return rows;
}

void write_throw_log(const std::string& file, const std::vector<ThrowLogRow>& rows,
                     const std::vector<std::string>& comments) {
  const std::string tmp = file + ".tmp";
  {
    std::ofstream out(tmp);
    if (!out) throw Error("cannot write throw log " + file);
    for (const auto& c : comments) out << "# " << c << "\n";
    out << "object,pressure_bar,valve_ms,tool_height_m,tool_pitch_deg,distance_m,exit_speed_mps\n";
    out.setf(std::ios::fixed);
    out.precision(6);
    for (const auto& r : rows) {
      out << r.object << "," << r.pressure_bar << "," << r.valve_ms << "," << r.tool_height << ","
          << r.tool_pitch_deg << ",";
      if (std::isfinite(r.distance)) out << r.distance;
      out << ",";
      if (std::isfinite(r.exit_speed)) out << r.exit_speed;
      out << "\n";
    }
    if (!out) throw Error("cannot write throw log " + file);
  }
  std::filesystem::rename(tmp, file);
}

double drag_flight_distance(double h, double v, double pitch, double mass, double cd, double area,
                            double rho, double g, double dt) {
  const double k = rho * cd * area / (2 * mass);
  double x = 0, z = h, vx = v * std::cos(pitch), vz = v * std::sin(pitch);
  auto acc = [&](double ax_vx, double ax_vz, double& ax, double& az) {
    const double s = std::hypot(ax_vx, ax_vz);
    ax = -k * s * ax_vx;
    az = -g - k * s * ax_vz;
  };
  for (int i = 0; i < 1000000; ++i) {
    double a1x, a1z, a2x, a2z, a3x, a3z, a4x, a4z;
    acc(vx, vz, a1x, a1z);
    acc(vx + 0.5 * dt * a1x, vz + 0.5 * dt * a1z, a2x, a2z);
    acc(vx + 0.5 * dt * a2x, vz + 0.5 * dt * a2z, a3x, a3z);
    acc(vx + dt * a3x, vz + dt * a3z, a4x, a4z);
    const double nx = x + dt / 6 * (vx + 2 * (vx + 0.5 * dt * a1x) + 2 * (vx + 0.5 * dt * a2x) + (vx + dt * a3x));
    const double nz = z + dt / 6 * (vz + 2 * (vz + 0.5 * dt * a1z) + 2 * (vz + 0.5 * dt * a2z) + (vz + dt * a3z));
    const double nvx = vx + dt / 6 * (a1x + 2 * a2x + 2 * a3x + a4x);
    const double nvz = vz + dt / 6 * (a1z + 2 * a2z + 2 * a3z + a4z);
    if (nz <= 0 && nvz < 0) return x + (nx - x) * (z / (z - nz));
    x = nx;
    z = nz;
    vx = nvx;
    vz = nvz;
  }
  return NAN;
}

std::vector<ThrowLogRow> synthesize_throw_log(const PneumaticTool& tool, const std::vector<ObjectModel>& objects,
                                              const SyntheticLogOptions& o) {
  std::mt19937 rng(o.seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> n01(0, 1);
  const PhysicsLaunchModel phys(tool);
  std::vector<ThrowLogRow> rows;
  for (const auto& obj : objects) {
    for (int i = 0; i < o.rows_per_object; ++i) {
      ThrowLogRow r;
      r.object = obj.name;
      auto draw = [&](double lo, double hi, double step) { return std::round((lo + (hi - lo) * u(rng)) / step) * step; };
      r.pressure_bar = draw(o.pressure_min, o.pressure_max, 0.01);
      r.valve_ms = draw(o.valve_ms_min, o.valve_ms_max, 1.0);
      r.tool_height = draw(o.height_min, o.height_max, 0.005);
      r.tool_pitch_deg = draw(o.pitch_deg_min, o.pitch_deg_max, 0.5);
      LaunchConditions c{r.valve_ms * 1e-3, r.tool_height, r.tool_pitch_deg * M_PI / 180, obj.mass};
      const double v_true = phys.exit_speed(r.pressure_bar, c);
      const double d_true = drag_flight_distance(r.tool_height, v_true, c.tool_pitch, obj.mass, obj.drag_coefficient,
                                                 obj.reference_area, o.air_density, o.gravity);
      r.exit_speed = v_true + o.speed_noise * n01(rng);
      r.distance = d_true + o.distance_noise * n01(rng);
      rows.push_back(r);
    }
  }
  return rows;
}

}  // namespace throwkit
