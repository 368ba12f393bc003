// setup.brt(): the setup's Backward Reachable Tube (brt.hpp) and its required_speed query.
#include <pybind11/pybind11.h>

#include <memory>

#include "py_plan.hpp"
#include "throwkit/brt.hpp"
#include "throwkit/error.hpp"
#include "throwkit/setup.hpp"
#include "throwkit/yaml_reader.hpp"

namespace py = pybind11;

namespace throwkit::python {

void bind_brt(py::module_& m, py::class_<Setup, std::shared_ptr<Setup>>& setup) {
  py::class_<RequiredSpeed>(m, "RequiredSpeed", "Result of Brt.required_speed (m/s, s)")
      .def_property_readonly("status", [](const RequiredSpeed& r) { return std::string(RequiredSpeed::status_name(r.status)); })
      .def_property_readonly("in_tube", &RequiredSpeed::in_tube)
      .def_readonly("speed", &RequiredSpeed::speed)
      .def_readonly("speed_min", &RequiredSpeed::speed_min)
      .def_readonly("speed_max", &RequiredSpeed::speed_max)
      .def_readonly("flight_time", &RequiredSpeed::flight_time)
      .def_readonly("landing_rd", &RequiredSpeed::landing_rd)
      .def_readonly("landing_zd", &RequiredSpeed::landing_zd);

  py::class_<Brt, std::shared_ptr<Brt>>(m, "Brt", "Backward Reachable Tube (plane convention: target at r = 0, r <= 0)")
      .def("__len__", &Brt::size)
      .def("required_speed", &Brt::required_speed, py::arg("r"), py::arg("z"), py::arg("gamma"),
           "Release speed from offset (r, z) (m; r <= 0, z above the opening) at pitch gamma (rad) that lands at the "
           "centre of the opening");

  m.def("build_brt", [](const std::shared_ptr<Setup>& s, bool cache, bool progress) {
    if (!s) throw Error("build_brt: setup is None");
    if (!s->flight) throw Error("build_brt: the setup " + s->config.file + " has no flight model");
    py::gil_scoped_release nogil;
    const BrtParams p = load_brt_params(YamlReader(s->config.brt, s->config.file, "brt"), s->object, s->config.env);
    return std::const_pointer_cast<Brt>(build_or_load_brt(*s->flight, p, cache ? s->config.cache_dir : std::string(), progress));
  }, py::arg("setup"), py::arg("cache") = true, py::arg("progress") = false,
        "Builds the setup's BRT anew (cache=False) or loads it from the cache (flying the setup's flight model)");

  setup.def("brt", [](const std::shared_ptr<Setup>& s) {
    std::shared_ptr<const Brt> b = s->brt;
    if (!b) {
      py::gil_scoped_release nogil;
      b = setup_brt(*s, false);
    }
    if (!b) throw Error("Setup.brt: the setup " + s->config.file + " has no BRT (brt section or flight plugin missing)");
    return std::const_pointer_cast<Brt>(b);  // read-only to Python: only const methods are bound
  }, "The setup's BRT (built or loaded from the cache when the setup did not load it)");
}

}  // namespace throwkit::python
