#pragma once
// Throw logs of the pneumatic tool (CSV, one launch per row) and the synthetic log generator that
// stands in for measured throws.
#include <limits>
#include <string>
#include <vector>

#include "throwkit/object_model.hpp"
#include "throwkit_pneumatic/tool.hpp"

namespace throwkit {

/// One row of a throw log. Either target may be missing (NaN).
struct ThrowLogRow {
  std::string object;
  double pressure_bar = 0, valve_ms = 0, tool_height = 0, tool_pitch_deg = 0;
  double distance = std::numeric_limits<double>::quiet_NaN();    ///< m, horizontal, to the landing plane
  double exit_speed = std::numeric_limits<double>::quiet_NaN();  ///< m/s
  int line = 0;  ///< line in the file (for messages)
};

/// CSV with a header line naming the columns (any order):
///   object,pressure_bar,valve_ms,tool_height_m,tool_pitch_deg,distance_m,exit_speed_mps
/// Lines starting with '#' are comments; distance_m / exit_speed_mps may be absent or empty (at
/// least one column of the two must exist). Throws throwkit::Error naming file, line and column.
std::vector<ThrowLogRow> read_throw_log(const std::string& file);
/// Writes a log (atomically); `comments` become '#' lines before the header. Throws
/// throwkit::Error when the file cannot be written.
void write_throw_log(const std::string& file, const std::vector<ThrowLogRow>& rows,
                     const std::vector<std::string>& comments);

/// Synthetic log: the physics launch model plus Gaussian noise (seeded). Pressures, valve times,
/// heights and pitches are drawn uniformly in the given ranges; the distance is flown with
/// drag_flight_distance() from the cup height down to the landing plane (the object's centre at
/// the cup at release). The generator has its own flight physics on purpose: it stands in for
/// real throws, so the data does not depend on the planner's flight plugin.
struct SyntheticLogOptions {
  int rows_per_object = 120;
  unsigned seed = 7;
  double pressure_min = 2.0, pressure_max = 5.0;   ///< bar: D4.5 used 2..5 bar
  double valve_ms_min = 40, valve_ms_max = 100;
  double height_min = 0.3, height_max = 0.9;       ///< m
  double pitch_deg_min = 0, pitch_deg_max = 45;
  double speed_noise = 0.05;                       ///< m/s, std of the exit speed noise
  double distance_noise = 0.03;                    ///< m, std of the measured distance noise
  double air_density = 1.204, gravity = 9.81;      ///< kg/m^3, m/s^2
};
std::vector<ThrowLogRow> synthesize_throw_log(const PneumaticTool& tool,
                                              const std::vector<ObjectModel>& objects,
                                              const SyntheticLogOptions& opt);
/// Horizontal distance (m) flown from height h (m) above the landing plane at speed v (m/s) and
/// pitch (rad) under quadratic drag a = -g e_z - k|v|v, k = rho Cd A / (2m): RK4 at step dt (s),
/// the crossing interpolated linearly within the last step. NaN if it does not land in 1e6 steps.
double drag_flight_distance(double h, double v, double pitch, double mass, double cd, double area,
                            double air_density, double gravity, double dt = 1e-3);

}  // namespace throwkit
