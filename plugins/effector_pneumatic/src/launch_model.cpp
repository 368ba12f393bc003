// Launch models: the generic inverse (scan + bisection) and the physics model's closed form (see
// throwkit_pneumatic/launch_model.hpp).
#include "throwkit_pneumatic/launch_model.hpp"

#include <cmath>
#include <sstream>

#include "throwkit/error.hpp"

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

LaunchModel::~LaunchModel() = default;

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

}  // namespace throwkit
