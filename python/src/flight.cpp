// Flight models written in Python (issue 16, Deliver 3), and the library's flight models seen from
// Python.
//
// throwkit.FlightModel (python/throwkit/__init__.py) is a plain Python base class. A subclass is
// registered under a "flight/<name>" alias with register_flight_model: the registry gets an
// in-process factory (PluginRegistry::register_factory) that instantiates the class and wraps the
// instance in PyFlight, a throwkit::FlightModel whose hooks call the instance's methods. So the
// planner, the BRT and every check see an ordinary FlightModel behind the usual checked public
// methods. Without a `propagate` method the flight is integrated here with Boost.Odeint's
// Dormand-Prince 5(4) (the stepper flight/drag uses, same default tolerances 1e-12), calling the
// Python acceleration at every stage.
//
// GIL: every hook takes the GIL for its whole call (one acquisition per propagate / sample /
// time_to_height, not per derivative); the bindings release it around planning and building, so
// any thread may fly a Python model. A Python exception in the model becomes throwkit::Error
// "<alias>: <method>: <Python message>" (throwkit.Error on the Python side). PyFlight and the
// factory hold Python references and drop them with the GIL held.
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <array>
#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <memory>
#include <string>
#include <vector>
#include <yaml-cpp/yaml.h>

#include "py_plan.hpp"
#include "throwkit/environment.hpp"
#include "throwkit/error.hpp"
#include "throwkit/flight_model.hpp"
#include "throwkit/object_model.hpp"
#include "throwkit/registry.hpp"
#include "throwkit/setup.hpp"
#include "throwkit/yaml_reader.hpp"

namespace py = pybind11;

namespace throwkit::python {
namespace {

namespace odeint = boost::numeric::odeint;
using State = std::array<double, 6>;
using Stepper = odeint::runge_kutta_dopri5<State>;
constexpr long kMaxSteps = 100000;  // integrator steps per call, as flight/drag

/// A Python reference that is dropped with the GIL held, from whichever thread releases it.
struct PyRef {
  py::object obj;
  explicit PyRef(py::object o) : obj(std::move(o)) {}
  PyRef(const PyRef&) = delete;
  PyRef& operator=(const PyRef&) = delete;
  ~PyRef() {
    if (!Py_IsInitialized()) {  // interpreter gone: leak rather than touch it
      obj.release();
      return;
    }
    py::gil_scoped_acquire gil;
    obj = py::object();
  }
};

/// The params of plugins.flight, as the Python model's configure() sees them (valid during it).
class FlightParams {
 public:
  explicit FlightParams(const YamlReader* r) : r_(r) {}
  void close() { r_ = nullptr; }
  bool has(const std::string& key) const { return reader().has(key); }
  py::object get(const std::string& key, const py::object& def) const {
    if (!reader().has(key)) {
      if (def.is_none()) reader().fail(key, "is required by this Python flight model");
      return def;
    }
    return convert(reader().raw(key), key);
  }
  [[noreturn]] void fail(const std::string& key, const std::string& msg) const { reader().fail(key, msg); }

 private:
  const YamlReader& reader() const {
    if (!r_) throw Error("FlightParams: used after configure() returned (keep the values, not the params)");
    return *r_;
  }
  py::object convert(const YAML::Node& n, const std::string& key) const {
    if (n.IsSequence()) {
      py::list out;
      for (const auto& e : n) out.append(convert(e, key));
      return out;
    }
    if (!n.IsScalar()) reader().fail(key, "must be a number, a string, a boolean or a list of them");
    const std::string text = n.Scalar();
    if (text == "true" || text == "false") return py::bool_(text == "true");
    try {
      return py::float_(n.as<double>());
    } catch (const YAML::Exception&) {
      return py::str(text);
    }
  }
  const YamlReader* r_;
};

Eigen::Vector3d to_vec3(const py::handle& h, const std::string& what) {
  Eigen::Vector3d v;
  try {
    v = h.cast<Eigen::Vector3d>();
  } catch (const py::cast_error&) {
    throw Error(what + " returned " + std::string(py::str(py::repr(h))) + "; expected 3 numbers");
  }
  return v;
}

/// A throwkit::FlightModel over an instance of a Python throwkit.FlightModel subclass.
class PyFlight : public FlightModel {
 public:
  PyFlight(py::object instance, std::string origin) : self_(std::move(instance)), origin_(std::move(origin)) {
    py::gil_scoped_acquire gil;
    const py::object& s = self_.obj;
    caps_.closed_form = !py::getattr(s, "propagate", py::none()).is_none();
    caps_.drag = py::getattr(s, "drag", py::bool_(false)).cast<bool>();
    caps_.planar = py::getattr(s, "planar", py::bool_(true)).cast<bool>();
    caps_.backward = py::getattr(s, "backward", py::bool_(true)).cast<bool>();
  }

  FlightCapabilities capabilities() const override { return caps_; }

  void configure(const PluginContext& ctx, const YamlReader& params) override {
    abs_tol_ = params.get_double_in("abs_tol", 1e-12, 1e-16, 1e-3);
    rel_tol_ = params.get_double_in("rel_tol", 1e-12, 1e-16, 1e-3);
    {
      py::gil_scoped_acquire gil;
      py::dict context;
      if (ctx.object) {
        context["mass"] = ctx.object->mass;
        context["drag_coefficient"] = ctx.object->drag_coefficient;
        context["reference_area"] = ctx.object->reference_area;
      }
      if (ctx.env) {
        context["air_density"] = ctx.env->air_density;
        context["gravity"] = ctx.env->gravity;
      }
      context["config_file"] = ctx.config_file;
      FlightParams p(&params);
      py::object handle = py::cast(&p, py::return_value_policy::reference);
      try {
        guarded("configure", [&] { self_.obj.attr("configure")(handle, context); });
      } catch (...) {
        p.close();
        throw;
      }
      p.close();
    }
    params.finish();
  }

 private:
  /// Runs f (GIL held) turning a Python exception into throwkit::Error naming the model.
  template <class F>
  auto guarded(const char* method, F&& f) const -> decltype(f()) {
    try {
      return f();
    } catch (py::error_already_set& e) {
      if (e.matches(PyExc_KeyboardInterrupt)) throw Error(name() + ": " + method + ": interrupted (KeyboardInterrupt)");
      // A throwkit.Error (params.fail, a library call) already names what is wrong: pass it on.
      if (e.matches(py::module_::import("throwkit._throwkit").attr("Error")))
        throw Error(py::str(e.value()).cast<std::string>());
      throw Error(name() + ": " + method + ": " + e.what());
    } catch (const py::cast_error& e) {
      throw Error(name() + ": " + method + ": " + e.what());
    }
  }
  std::string name() const { return (alias().empty() ? std::string("python flight model") : alias()) + " (" + origin_ + ")"; }

  Eigen::Vector3d call_acceleration(const Eigen::Vector3d& p, const Eigen::Vector3d& v) const {
    return guarded("acceleration", [&] {
      const py::object r = self_.obj.attr("acceleration")(ObjectState{p, v});
      const Eigen::Vector3d a = to_vec3(r, name() + ": acceleration");
      if (!a.allFinite()) throw Error(name() + ": acceleration returned a non-finite value");
      return a;
    });
  }
  ObjectState call_propagate(const ObjectState& s, double t) const {
    return guarded("propagate", [&] {
      const py::object r = self_.obj.attr("propagate")(s, t);
      const ObjectState o = r.cast<ObjectState>();
      if (!o.p.allFinite() || !o.v.allFinite()) throw Error(name() + ": propagate returned a non-finite state");
      return o;
    });
  }
  /// First descending crossing of height z by the closed form: bracketed every 10 ms, then bisected.
  double closed_time_to_height(const ObjectState& s, double z, double t_max) const {
    double t_prev = 0, z_prev = s.p.z();
    while (t_prev < t_max) {
      const double t1 = std::min(t_prev + 0.01, t_max);
      const double z1 = call_propagate(s, t1).p.z();
      if (z_prev > z && z1 <= z) {
        double lo = t_prev, hi = t1;
        for (int it = 0; it < 200 && hi - lo > 1e-14 * std::max(1.0, hi); ++it) {
          const double mid = 0.5 * (lo + hi);
          (call_propagate(s, mid).p.z() > z ? lo : hi) = mid;
        }
        return 0.5 * (lo + hi);
      }
      t_prev = t1;
      z_prev = z1;
    }
    return -1.0;
  }
  void rhs(const State& x, State& dxdt) const {
    const Eigen::Vector3d a = call_acceleration({x[0], x[1], x[2]}, {x[3], x[4], x[5]});
    dxdt = {x[3], x[4], x[5], a.x(), a.y(), a.z()};
  }
  auto system() const {
    return [this](const State& x, State& dxdt, double) { rhs(x, dxdt); };
  }
  static State pack(const ObjectState& s) { return {s.p.x(), s.p.y(), s.p.z(), s.v.x(), s.v.y(), s.v.z()}; }
  static ObjectState unpack(const State& x) { return {{x[0], x[1], x[2]}, {x[3], x[4], x[5]}}; }
  void count_step(long& steps, double t_span) const {
    if (++steps <= kMaxSteps)
      return;
    throw Error(name() + ": more than " + std::to_string(kMaxSteps) + " integration steps for a " +
                std::to_string(std::abs(t_span)) + " s flight: the acceleration is too stiff for abs_tol " +
                std::to_string(abs_tol_) + ", rel_tol " + std::to_string(rel_tol_));
  }

  Eigen::Vector3d do_acceleration(const ObjectState& s) const override {
    py::gil_scoped_acquire gil;
    return call_acceleration(s.p, s.v);
  }

  ObjectState do_propagate(const ObjectState& s, double t) const override {
    py::gil_scoped_acquire gil;
    if (caps_.closed_form) return call_propagate(s, t);
    State x = pack(s);
    double h = t > 0 ? std::min(0.01, t) : std::max(-0.01, t);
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

  void do_sample(const ObjectState& s, double dt, int steps, std::vector<ObjectState>& out) const override {
    py::gil_scoped_acquire gil;
    if (caps_.closed_form) {
      for (int k = 0; k <= steps; ++k) out[k] = k == 0 ? s : call_propagate(s, k * dt);
      return;
    }
    auto stepper = odeint::make_dense_output(abs_tol_, rel_tol_, Stepper());
    stepper.initialize(pack(s), 0.0, dt > 0 ? std::min(0.01, dt) : std::max(-0.01, dt));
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

  double do_time_to_height(const ObjectState& s, double z, double t_max) const override {
    py::gil_scoped_acquire gil;
    if (caps_.closed_form) return closed_time_to_height(s, z, t_max);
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
      if (z_prev > z && x[2] <= z) {  // descending crossing inside the step: bisect on dense output
        double lo = stepper.previous_time(), hi = t1;
        for (int it = 0; it < 200 && hi - lo > 1e-14 * std::max(1.0, hi); ++it) {
          const double mid = 0.5 * (lo + hi);
          stepper.calc_state(mid, x);
          (x[2] > z ? lo : hi) = mid;
        }
        return 0.5 * (lo + hi);
      }
      z_prev = x[2];
    }
    return -1.0;
  }

  PyRef self_;
  std::string origin_;
  FlightCapabilities caps_;
  double abs_tol_ = 1e-12, rel_tol_ = 1e-12;
};

std::string origin_of(const py::object& cls) {
  return "python:" + py::str(py::getattr(cls, "__module__", py::str("?"))).cast<std::string>() + "." +
         py::str(py::getattr(cls, "__qualname__", py::str("?"))).cast<std::string>();
}

void register_flight_model(const std::string& alias, const py::object& cls, bool replace) {
  if (!PyType_Check(cls.ptr())) throw Error("register_flight_model('" + alias + "'): expected a class, got " +
                                            std::string(py::str(py::repr(cls))));
  const py::object base = py::module_::import("throwkit").attr("FlightModel");
  if (!PyObject_IsSubclass(cls.ptr(), base.ptr()))
    throw Error("register_flight_model('" + alias + "'): " + std::string(py::str(py::repr(cls))) +
                " does not derive from throwkit.FlightModel");
  const std::string origin = origin_of(cls);
  auto ref = std::make_shared<PyRef>(cls);
  std::function<std::shared_ptr<FlightModel>()> factory = [ref, origin]() -> std::shared_ptr<FlightModel> {
    py::gil_scoped_acquire gil;
    py::object inst;
    try {
      inst = ref->obj();
    } catch (py::error_already_set& e) {
      throw Error("cannot instantiate the Python flight model " + origin + ": " + e.what());
    }
    return std::make_shared<PyFlight>(std::move(inst), origin);
  };
  py::gil_scoped_release nogil;  // the registry lock is never taken with the GIL held
  PluginRegistry::instance().register_factory<FlightModel>(alias, std::move(factory), origin, replace);
}

/// A configured flight model (C++ plugin or registered Python class) through the library's checked
/// FlightModel interface (finite inputs, directions of time, ...).
struct FlightHandle {
  std::shared_ptr<const FlightModel> f;
  std::shared_ptr<const Setup> keep;  // the context's robot/object/env outlive the model
};

FlightHandle make_flight_model(const std::string& alias, const std::shared_ptr<Setup>& setup, const py::object& params) {
  if (!setup) throw Error("make_flight_model: setup is None");
  YAML::Node node(YAML::NodeType::Map);
  if (!params.is_none()) {
    const std::string text = py::module_::import("json").attr("dumps")(params).cast<std::string>();
    node = YAML::Load(text);  // JSON is YAML
  }
  py::gil_scoped_release nogil;
  auto f = PluginRegistry::instance().create<FlightModel>(alias);
  f->configure(setup->ctx, YamlReader(node, "make_flight_model(" + alias + ")", "params"));
  return {f, setup};
}

Eigen::MatrixXd sample_rows(const FlightHandle& h, const ObjectState& s, double dt, int steps) {
  std::vector<ObjectState> out;
  {
    py::gil_scoped_release nogil;
    h.f->sample(s, dt, steps, out);
  }
  Eigen::MatrixXd m(static_cast<Eigen::Index>(out.size()), 6);
  for (std::size_t k = 0; k < out.size(); ++k) {
    m.block<1, 3>(static_cast<Eigen::Index>(k), 0) = out[k].p.transpose();
    m.block<1, 3>(static_cast<Eigen::Index>(k), 3) = out[k].v.transpose();
  }
  return m;
}

}  // namespace

void bind_flight(py::module_& m, py::class_<Setup, std::shared_ptr<Setup>>& setup) {
  py::class_<ObjectState>(m, "ObjectState", "Free-flight state of the object's centre: p (m), v (m/s), world frame")
      .def(py::init([](const Eigen::Vector3d& p, const Eigen::Vector3d& v) { return ObjectState{p, v}; }),
           py::arg("p"), py::arg("v"))
      .def_readwrite("p", &ObjectState::p)
      .def_readwrite("v", &ObjectState::v)
      .def("__repr__", [](const ObjectState& s) {
        return "ObjectState(p=[" + std::to_string(s.p.x()) + ", " + std::to_string(s.p.y()) + ", " +
               std::to_string(s.p.z()) + "], v=[" + std::to_string(s.v.x()) + ", " + std::to_string(s.v.y()) + ", " +
               std::to_string(s.v.z()) + "])";
      });

  py::class_<FlightParams>(m, "FlightParams", "The params of plugins.flight during FlightModel.configure")
      .def("has", &FlightParams::has, py::arg("key"))
      .def("get", &FlightParams::get, py::arg("key"), py::arg("default") = py::none(),
           "The value of key (float, bool, str or list); without default a missing key raises throwkit.Error. "
           "Keys never read are errors after configure returns.")
      .def("fail", &FlightParams::fail, py::arg("key"), py::arg("message"),
           "Raises throwkit.Error naming the config file and the key");

  py::class_<FlightHandle>(m, "FlightPlugin",
                           "A configured flight model (C++ plugin or registered Python class), used through the "
                           "library's checked FlightModel interface; every call releases the GIL")
      .def_property_readonly("alias", [](const FlightHandle& h) { return h.f->alias(); })
      .def_property_readonly("capabilities", [](const FlightHandle& h) {
        const FlightCapabilities c = h.f->capabilities();
        py::dict d;
        d["closed_form"] = c.closed_form;
        d["backward"] = c.backward;
        d["drag"] = c.drag;
        d["planar"] = c.planar;
        return d;
      })
      .def("acceleration", [](const FlightHandle& h, const ObjectState& s) {
        py::gil_scoped_release nogil;
        return h.f->acceleration(s);
      }, py::arg("state"))
      .def("propagate", [](const FlightHandle& h, const ObjectState& s, double dt) {
        py::gil_scoped_release nogil;
        return h.f->propagate(s, dt);
      }, py::arg("state"), py::arg("dt"))
      .def("sample", &sample_rows, py::arg("state"), py::arg("dt"), py::arg("steps"),
           "States at k dt, k = 0..steps, as a (steps + 1, 6) array of x, y, z, vx, vy, vz")
      .def("time_to_height", [](const FlightHandle& h, const ObjectState& s, double z, double t_max) {
        py::gil_scoped_release nogil;
        return h.f->time_to_height(s, z, t_max);
      }, py::arg("state"), py::arg("z"), py::arg("t_max") = 5.0);

  m.def("_register_flight_model", &register_flight_model, py::arg("alias"), py::arg("cls"), py::arg("replace") = false);
  m.def("unregister_flight_model", [](const std::string& alias) {
    py::gil_scoped_release nogil;
    return PluginRegistry::instance().unregister_factory(alias);
  }, py::arg("alias"), "Removes an alias added by register_flight_model (False when there is none)");
  m.def("make_flight_model", &make_flight_model, py::arg("alias"), py::arg("setup"), py::arg("params") = py::none(),
        "Creates the flight model `alias` and configures it with the setup's object and environment and `params` "
        "(a dict, as plugins.flight.params)");
  setup.def_property_readonly("flight", [](const std::shared_ptr<Setup>& s) {
    if (!s->flight) throw Error("Setup.flight: " + s->config.file + " configures no flight model");
    return FlightHandle{s->flight, s};
  }, "The setup's configured flight model");
}

}  // namespace throwkit::python
