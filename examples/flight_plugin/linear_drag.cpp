// Example flight plugin "flight/example_linear_drag": air drag linearised at a reference speed,
//   a = -g e_z - k v,   k = rho C_d A v_ref / (2 m),
// (the quadratic law rho C_d A |v| v / (2 m) with |v| frozen at v_ref), which has a closed form:
//   v(t) = (v0 + g/k e_z) e^{-kt} - g/k e_z,
//   p(t) = p0 - (g/k) t e_z + (v0 + g/k e_z)(1 - e^{-kt})/k.
// It shows the whole plugin-author path: parameters read strictly with physical ranges, defaults
// from the object and the environment, capabilities declared, registration under an alias.
// Parameters: mass (kg), drag_coefficient, reference_area (m^2), air_density (kg/m^3),
// reference_speed (m/s, default 3).
#include <cmath>
#include <limits>
#include <throwkit/flight_model.hpp>
#include <throwkit/object_model.hpp>
#include <throwkit/register_plugin.hpp>

namespace {
class LinearDrag : public throwkit::FlightModel {
 public:
  void configure(const throwkit::PluginContext& ctx, const throwkit::YamlReader& params) override {
    const double inf = std::numeric_limits<double>::infinity();
    const double m = params.get_double_in("mass", ctx.object ? ctx.object->mass : 0.1, 1e-9, inf);
    const double cd = params.get_double_in("drag_coefficient", ctx.object ? ctx.object->drag_coefficient : 0.47, 0, inf);
    const double a = params.get_double_in("reference_area", ctx.object ? ctx.object->reference_area : 2.8e-3, 0, inf);
    const double rho = params.get_double_in("air_density", ctx.env ? ctx.env->air_density : 1.204, 0, inf);
    const double vref = params.get_double_in("reference_speed", 3.0, 0, inf);
    g_ = ctx.env ? ctx.env->gravity : 9.81;
    k_ = rho * cd * a * vref / (2 * m);
    params.finish();
  }
  throwkit::FlightCapabilities capabilities() const override {
    return {.closed_form = true, .backward = true, .drag = true, .planar = true};
  }

 private:
  Eigen::Vector3d do_acceleration(const throwkit::ObjectState& s) const override {
    return Eigen::Vector3d(0, 0, -g_) - k_ * s.v;
  }
  throwkit::ObjectState do_propagate(const throwkit::ObjectState& s, double t) const override {
    const Eigen::Vector3d ez = Eigen::Vector3d::UnitZ();
    if (k_ * std::abs(t) < 1e-9) return {s.p + s.v * t - 0.5 * g_ * t * t * ez, s.v - g_ * t * ez};
    const double e = std::exp(-k_ * t);
    const Eigen::Vector3d c = s.v + (g_ / k_) * ez;
    return {s.p - (g_ / k_) * t * ez + c * (1 - e) / k_, c * e - (g_ / k_) * ez};
  }
  double k_ = 0, g_ = 9.81;
};
}  // namespace

THROWKIT_REGISTER_PLUGIN(LinearDrag, throwkit::FlightModel, "flight/example_linear_drag")
