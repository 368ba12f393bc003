// flight/drag: projectile motion with quadratic air drag,
//
//   a = -g e_z - k |v| v,   k = rho C_d A / (2 m),
//
// integrated with Boost.Odeint's error-controlled Dormand-Prince 5(4) stepper (runge_kutta_dopri5
// with dense output), forwards or backwards in time. The acceleration lies in span(v, e_z), so the
// motion stays in the vertical plane of the initial velocity, and drag only removes energy
// (d/dt (|v|^2/2 + g z) = -k |v|^3 <= 0).
//
// Parameters (all optional; defaults from the object YAML and the config's environment):
//   mass: 0.1               # kg, > 0            (default: object mass)
//   drag_coefficient: 0.47  # C_d, >= 0          (default: object drag_coefficient)
//   reference_area: 2.83e-3 # m^2, >= 0          (default: object reference_area)
//   air_density: 1.204      # kg/m^3, >= 0       (default: config air.density)
//   gravity: 9.81           # m/s^2, > 0         (default: environment gravity)
//   abs_tol: 1e-12          # integrator absolute tolerance (m, m/s), in (0, 1e-3]
//   rel_tol: 1e-12          # integrator relative tolerance, in (0, 1e-3]
//
// Work is bounded: a drag constant k above 1000 1/m (terminal speed below 0.1 m/s, e.g. a 1e-12 kg
// object: k = 8e8 1/m, whose BRT took hours) is refused at configure; one call (propagate,
// sample, time_to_height) takes at most kMaxSteps integrator steps, else it throws
// throwkit::Error naming the drag constant.
#include <array>
#include <mutex>
#include <thread>
#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <sstream>
#include <string>
#include <throwkit/error.hpp>
#include <throwkit/flight_model.hpp>
#include <throwkit/object_model.hpp>
#include <throwkit/register_plugin.hpp>
#include <throwkit/yaml_reader.hpp>

namespace {

namespace odeint = boost::numeric::odeint;
using State = std::array<double, 6>;  // x y z vx vy vz; fixed size: no allocation per step
using Stepper = odeint::runge_kutta_dopri5<State>;

constexpr double kMaxDrag = 1000.0;  // 1/m: largest drag constant k accepted
constexpr long kMaxSteps = 100000;  // integrator steps (accepted or rejected) per call; a smooth 1 s flight takes ~10^2-10^3

class DragFlight : public throwkit::FlightModel {
 public:
  void configure(const throwkit::PluginContext& ctx, const throwkit::YamlReader& params) override {
    const throwkit::ObjectModel* obj = ctx.object;
    auto read = [&](const char* key, std::optional<double> def, double lo, bool lo_open,
                    const char* unit) {
      double v = 0;
      if (params.has(key)) {
        v = params.get_double(key);
      } else if (def) {
        v = *def;
      } else {
        params.fail(key, std::string("is required (") + unit +
                             "): no object in the context provides a default");
      }
      const bool bad = !std::isfinite(v) || (lo_open ? !(v > lo) : !(v >= lo));
      if (bad)
        params.fail(key, "= " + std::to_string(v) + " is not physical: expected a finite value " +
                             (lo_open ? "> " : ">= ") + std::to_string(lo) + " " + unit +
                             (params.has(key) ? "" : " (default taken from the object/config)"));
      return v;
    };
    auto opt = [](bool has, double v) { return has ? std::optional<double>(v) : std::nullopt; };
    mass_ = read("mass", opt(obj, obj ? obj->mass : 0), 0.0, true, "kg");
    cd_ = read("drag_coefficient", opt(obj, obj ? obj->drag_coefficient : 0), 0.0, false, "");
    area_ = read("reference_area", opt(obj, obj ? obj->reference_area : 0), 0.0, false, "m^2");
    rho_ = read("air_density", opt(ctx.env, ctx.env ? ctx.env->air_density : 1.204), 0.0, false,
                "kg/m^3");
    g_ = read("gravity", opt(ctx.env, ctx.env ? ctx.env->gravity : 9.81), 0.0, true, "m/s^2");
    abs_tol_ = params.get_double_in("abs_tol", 1e-12, 1e-16, 1e-3);
    rel_tol_ = params.get_double_in("rel_tol", 1e-12, 1e-16, 1e-3);
    params.finish();
    k_ = rho_ * cd_ * area_ / (2.0 * mass_);
    // new parameters: what was kept belongs to the old ones
    std::lock_guard<std::mutex> lock(crossing_mutex_);
    for (LastCrossing& c : crossings_) c.valid = false;
    // An explicit integrator needs steps of about 1 / (k |v|): a flight of T s at v m/s takes
    // ~k v T steps. Above kMaxDrag (terminal speed sqrt(g / k) below ~0.1 m/s: a feather, not a
    // throwable object) the BRT's thousands of flights would take hours; refuse it here.
    auto num = [](double v) {
      std::ostringstream os;
      os << v;
      return os.str();
    };
    if (k_ > kMaxDrag)
      params.fail("mass", "the drag constant k = rho C_d A / (2 m) = " + num(k_) + " 1/m (mass " + num(mass_) +
                              " kg) is above " + num(kMaxDrag) + " 1/m: terminal speed " + num(std::sqrt(g_ / k_)) +
                              " m/s; such an object cannot be thrown, and integrating its flight would take about k |v| t "
                              "steps (check mass, drag_coefficient, reference_area)");
  }

  throwkit::FlightCapabilities capabilities() const override {
    return {.closed_form = false, .backward = true, .drag = true, .planar = true};
  }

 private:
  void rhs(const State& x, State& dxdt) const {
    const double vx = x[3], vy = x[4], vz = x[5];
    const double c = k_ * std::sqrt(vx * vx + vy * vy + vz * vz);
    dxdt[0] = vx;
    dxdt[1] = vy;
    dxdt[2] = vz;
    dxdt[3] = -c * vx;
    dxdt[4] = -c * vy;
    dxdt[5] = -g_ - c * vz;
  }

  static State pack(const throwkit::ObjectState& s) {
    return {s.p.x(), s.p.y(), s.p.z(), s.v.x(), s.v.y(), s.v.z()};
  }
  static throwkit::ObjectState unpack(const State& x) {
    throwkit::ObjectState s;
    s.p = {x[0], x[1], x[2]};
    s.v = {x[3], x[4], x[5]};
    return s;
  }

  auto system() const {
    return [this](const State& x, State& dxdt, double) { rhs(x, dxdt); };
  }

  Eigen::Vector3d do_acceleration(const throwkit::ObjectState& s) const override {
    State d;
    rhs(pack(s), d);
    return {d[3], d[4], d[5]};
  }

  // Throws when a call has taken kMaxSteps steps (`steps`: that call's count so far).
  void count_step(long& steps, double t_span) const {
    if (++steps <= kMaxSteps) return;
    throw throwkit::Error(
        alias() + ": more than " + std::to_string(kMaxSteps) + " integration steps for a " +
        std::to_string(std::abs(t_span)) + " s flight: the drag is too stiff to integrate (k = rho C_d A / (2 m) = " +
        std::to_string(k_) + " 1/m with mass " + std::to_string(mass_) + " kg, C_d " + std::to_string(cd_) + ", A " +
        std::to_string(area_) + " m^2); check the object's mass, drag_coefficient and reference_area");
  }

  // The landing pattern of every caller (the matcher's shooting, the planner's landing check) is
  // time_to_height(s, z) then propagate(s, t) with the t it returned: time_to_height keeps the
  // state it found at t (dense output at the crossing, within the tolerance) and propagate of the
  // same s and t returns it instead of integrating the flight again. Per thread (the BRT and
  // hedgehog builds fly in parallel: one slot per calling thread, under a mutex held only to copy
  // a slot); any other call integrates as before.
  struct LastCrossing {
    bool valid = false;
    std::thread::id thread;
    State s0{}, xt{};
    double t = 0;
  };
  static constexpr int kCrossingSlots = 8;
  bool recall_crossing(const State& s0, double t, State& xt) const {
    const std::thread::id me = std::this_thread::get_id();
    std::lock_guard<std::mutex> lock(crossing_mutex_);
    for (const LastCrossing& c : crossings_)
      if (c.valid && c.thread == me) {
        if (c.t != t || c.s0 != s0) return false;
        xt = c.xt;
        return true;
      }
    return false;
  }
  void keep_crossing(const State& s0, double t, const State& xt) const {
    const std::thread::id me = std::this_thread::get_id();
    std::lock_guard<std::mutex> lock(crossing_mutex_);
    LastCrossing* slot = nullptr;
    for (LastCrossing& c : crossings_)
      if (c.valid && c.thread == me) slot = &c;
    if (!slot) slot = &crossings_[static_cast<std::size_t>(next_slot_++ % kCrossingSlots)];
    *slot = {true, me, s0, xt, t};
  }

  throwkit::ObjectState do_propagate(const throwkit::ObjectState& s, double t) const override {
    State x = pack(s);
    if (State xt; recall_crossing(x, t, xt)) return unpack(xt);
    double h = t > 0 ? std::min(0.01, t) : std::max(-0.01, t);
    // integrate_adaptive's loop (same steps), with the step count bounded
    auto stepper = odeint::make_controlled(abs_tol_, rel_tol_, Stepper());
    auto sys = system();
    double time = 0.0;
    long steps = 0;
    while (odeint::detail::less_with_sign(time, t, h)) {
      if (odeint::detail::less_with_sign(t, time + h, h)) h = t - time;
      while (stepper.try_step(sys, x, time, h) == odeint::fail) count_step(steps, t);
      count_step(steps, t);
    }
    return unpack(x);
  }

  void do_sample(const throwkit::ObjectState& s, double dt, int steps,
                 std::vector<throwkit::ObjectState>& out) const override {
    // Dense output: the stepper chooses its own steps; samples are interpolated at 5th order,
    // within the tolerance.
    auto stepper = odeint::make_dense_output(abs_tol_, rel_tol_, Stepper());
    const double h0 = dt > 0 ? std::min(0.01, dt) : std::max(-0.01, dt);
    stepper.initialize(pack(s), 0.0, h0);
    out[0] = s;
    State x;
    auto sys = system();
    long taken = 0;
    for (int k = 1; k <= steps; ++k) {
      const double tk = k * dt;
      while (dt > 0 ? stepper.current_time() < tk : stepper.current_time() > tk) {
        stepper.do_step(sys);
        count_step(taken, steps * dt);
      }
      stepper.calc_state(tk, x);
      out[k] = unpack(x);
    }
  }

  double do_time_to_height(const throwkit::ObjectState& s, double z, double t_max) const override {
    auto stepper = odeint::make_dense_output(abs_tol_, rel_tol_, Stepper());
    stepper.initialize(pack(s), 0.0, std::min(0.01, t_max));
    auto sys = system();
    State x;
    double z_prev = s.p.z();
    long taken = 0;
    while (stepper.current_time() < t_max) {
      stepper.do_step(sys);
      count_step(taken, t_max);
      const double t1 = std::min(stepper.current_time(), t_max);
      stepper.calc_state(t1, x);
      // Descending crossing inside the step (the step's own points bracket it; steps are short
      // compared with the time near an apex, so a dip above and below z within one step is not
      // expected at these tolerances).
      if (z_prev > z && x[2] <= z) {
        double lo = stepper.previous_time(), hi = t1;
        for (int it = 0; it < 200 && hi - lo > 1e-14 * std::max(1.0, hi); ++it) {
          const double mid = 0.5 * (lo + hi);
          stepper.calc_state(mid, x);
          (x[2] > z ? lo : hi) = mid;
        }
        const double tc = 0.5 * (lo + hi);
        State xt;
        stepper.calc_state(tc, xt);
        keep_crossing(pack(s), tc, xt);
        return tc;
      }
      z_prev = x[2];
    }
    return -1.0;
  }

  double mass_ = 1, cd_ = 0, area_ = 0, rho_ = 1.204, g_ = 9.81, k_ = 0;
  double abs_tol_ = 1e-12, rel_tol_ = 1e-12;
  mutable std::mutex crossing_mutex_;
  mutable std::array<LastCrossing, kCrossingSlots> crossings_{};
  mutable unsigned next_slot_ = 0;
};

}  // namespace

THROWKIT_REGISTER_PLUGIN(DragFlight, throwkit::FlightModel, "flight/drag")
