// Throw log CSV reading and writing, the synthetic log and its drag flight (see
// throwkit_pneumatic/throw_log.hpp).
#include "throwkit_pneumatic/throw_log.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>

#include "throwkit/error.hpp"
#include "throwkit/input_file.hpp"
#include "throwkit_pneumatic/launch_model.hpp"

namespace throwkit {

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
  std::istringstream in(read_input_file(file, kMaxTableBytes, "throw log (CSV)"));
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
