// Writes an object YAML with the fitted drag coefficient (flight_fit.hpp).
#include <cmath>
#include <sstream>

#include "text_io.hpp"
#include "throwkit/error.hpp"
#include "throwkit/format.hpp"
#include "throwkit/input_file.hpp"
#include "throwkit/object_model.hpp"
#include "throwkit_apps/flight_fit.hpp"

namespace throwkit::learning {

void write_fitted_object(const std::string& object_file, const std::string& out_file, const FlightFitResult& fit,
                         const std::string& tracks_file) {
  if (!std::isfinite(fit.drag_coefficient) || fit.drag_coefficient < 0 || fit.drag_coefficient > 10)
    throw Error("fit-flight: the fitted drag coefficient " + detail::num(fit.drag_coefficient) +
                " is outside [0, 10], which an object YAML cannot hold; " + out_file + " is not written");
  load_object_model(object_file);  // the source must be a valid object
  const std::string text = read_input_file(object_file, kMaxYamlBytes, "object YAML");
  std::stringstream in(text);
  std::ostringstream out;
  out << "# Flight model fitted by `throwkit fit-flight --tracks " << tracks_file << " --object " << object_file << "`:\n"
      << "#   drag_coefficient " << fmt_decimal(fit.drag_coefficient, 6) << " +- " << fmt_decimal(fit.drag_coefficient_std, 6)
      << " (1 sigma), residual RMS " << fmt_decimal(fit.residual_rms, 6) << " m over " << fit.samples_fit - fit.samples_rejected
      << " samples of " << fit.tracks_fit << " throws, " << fit.samples_rejected << " rejected as outliers\n";
  if (fit.wind_fitted)
    out << "#   wind (" << fmt_decimal(fit.wind.x(), 4) << ", " << fmt_decimal(fit.wind.y(), 4)
        << ") m/s fitted; flight/drag has no wind term, so the planner does not use it\n";
  std::string line;
  int replaced = 0;
  while (std::getline(in, line)) {
    if (line.rfind("drag_coefficient:", 0) == 0) {
      out << "drag_coefficient: " << fmt_decimal(fit.drag_coefficient, 6) << "   # fitted (was: "
          << line.substr(std::string("drag_coefficient:").size()) << ")\n";
      ++replaced;
    } else {
      out << line << "\n";
    }
  }
  if (replaced != 1)
    throw Error(object_file + ": expected one top-level line 'drag_coefficient: ...' to replace, found " + std::to_string(replaced) +
                "; " + out_file + " is not written");
  detail::write_text_atomic(out_file, out.str());
  const ObjectModel check = load_object_model(out_file);
  if (std::abs(check.drag_coefficient - fit.drag_coefficient) > 1e-6)
    throw Error(out_file + ": written, but it reads back drag_coefficient " + detail::num(check.drag_coefficient) +
                " instead of " + detail::num(fit.drag_coefficient));
}

}  // namespace throwkit::learning
