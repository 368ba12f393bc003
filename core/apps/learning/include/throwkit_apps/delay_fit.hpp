#pragma once
// The release (finger-opening) delay from data (issue 22, item 3 of the issue; item 2 of the
// brief): the delay between the "open" command and the object leaving the gripper, estimated
// per throw, and the object's delay window written from their distribution.
//
// Two CSV forms, told apart by their header (columns in any order, '#' comments, extra columns
// ignored; seconds and metres, world frame, z up):
//   gripper timestamps:  throw,t_command,t_open              delay = t_open - t_command
//   observed landings:   throw,px,py,pz,vx,vy,vz,land_x,land_y,land_z  [,ax,ay,az]
//     (p, v, a): the object's centre and its velocity and acceleration (default 0) at the
//     commanded release time, i.e. the planned release state; (land_x, land_y, land_z): where it
//     was observed to land. The object leaves at the unknown delay d with p + v d + a d^2 / 2
//     and v + a d, then flies with quadratic drag (the object's C_d); d is the value in
//     [0, max_delay] whose predicted landing at land_z is nearest to the observed one (dense
//     scan, then golden-section refinement). The delay is only as well determined as the landing
//     moves with it: each throw reports that sensitivity (m/s); a throw whose later release
//     moves the release point forward as much as the slower velocity shortens the flight has
//     sensitivity near 0 and an undetermined delay.
// The window is [q_lo, q_hi], the empirical quantiles (linear interpolation) at
// (1 - coverage) / 2 and (1 + coverage) / 2; nominal is the median.
#include <string>
#include <vector>

namespace throwkit::learning {

struct DelayFitOptions {
  double mass = 0, reference_area = 0, drag_coefficient = 0;  ///< object (landings form only)
  double air_density = 1.204, gravity = 9.81;
  double coverage = 0.95;   ///< share of delays inside the window, (0, 1)
  double max_delay = 0.5;   ///< s, search range of the landings form, (0, 2]
};

struct DelaySample {
  std::string id;
  int line = 0;
  double delay = 0;           ///< s
  double landing_residual = 0;  ///< m, landings form: distance of the best predicted landing (0 for timestamps)
  /// m/s, landings form: how fast the predicted landing moves with the delay at the estimate; a
  /// landing error e gives a delay error of about e / sensitivity (0 for timestamps)
  double sensitivity = 0;
};

struct DelayFitResult {
  std::string form;  ///< "timestamps" or "landings"
  std::vector<DelaySample> samples;
  double mean = 0, std = 0, median = 0, min = 0, max = 0;  ///< s, of the per-throw delays
  double window_min = 0, window_max = 0;                    ///< s, the coverage quantiles
  double coverage = 0;
};

/// Reads the CSV and estimates the delays. Throws throwkit::Error naming file, line and column
/// for malformed input (missing columns, non-finite values, a negative timestamp delay, fewer
/// than 3 throws), and naming the throw when its landing cannot be reached with any delay.
DelayFitResult fit_delay(const std::string& csv, const DelayFitOptions& options);

/// Writes `object_file` with its release_delay line replaced by {nominal: median, min:
/// window_min, max: window_max} to out_file (atomically) and checks it loads.
void write_delay_object(const std::string& object_file, const std::string& out_file, const DelayFitResult& fit,
                        const std::string& csv);

}  // namespace throwkit::learning
