// `throwkit fit-flight --tracks TRACKS.csv --object O.yaml [--out FITTED.yaml] [--json] ...`
//   Fits the object's flight model (drag coefficient; a horizontal wind where the data support
//   it) to tracked throws by nonlinear least squares (throwkit_apps/flight_fit.hpp), reports its
//   uncertainty, the rejected samples and the held-out landing error before and after, and
//   writes an object YAML with the fitted C_d that flight/drag reads.
#include <iomanip>
#include <memory>

#include "command.hpp"
#include "throwkit/format.hpp"
#include "throwkit/object_model.hpp"
#include "throwkit_apps/flight_fit.hpp"
#include "throwkit_apps/flight_tracks.hpp"

namespace throwkit::cli {
namespace {

struct Options {
  std::string tracks, object, out;
  bool json = false, no_wind = false;
  learning::FlightFitOptions fit;
};

nlohmann::json to_json(const Options& o, const learning::FlightFitResult& r) {
  nlohmann::json hold = nlohmann::json::array();
  for (const auto& h : r.holdout) hold.push_back({{"throw", h.id}, {"before", h.error_before}, {"after", h.error_after}});
  auto nan_null = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); };
  return {{"schema_version", kOutputSchemaVersion},
          {"tracks", o.tracks},
          {"object", o.object},
          {"table_drag_coefficient", o.fit.table_drag_coefficient},
          {"drag_coefficient", r.drag_coefficient},
          {"drag_coefficient_std", r.drag_coefficient_std},
          {"drag_constant", r.drag_constant},
          {"wind", {{"fitted", r.wind_fitted}, {"x", r.wind.x()}, {"y", r.wind.y()}, {"x_std", r.wind_std.x()}, {"y_std", r.wind_std.y()}}},
          {"model_selection",
           {{"criterion", "BIC"}, {"bic_drag", r.bic_drag}, {"bic_wind", nan_null(r.bic_wind)}, {"margin", o.fit.wind_bic_margin}}},
          {"residual_rms", r.residual_rms},
          {"noise_sigma_robust", r.noise_sigma_robust},
          {"throws", {{"fit", r.tracks_fit}, {"holdout", int(r.holdout.size())}}},
          {"samples", {{"fit", r.samples_fit}, {"rejected", r.samples_rejected}}},
          {"holdout_landing_error",
           {{"before", nan_null(r.holdout_error_before)}, {"after", nan_null(r.holdout_error_after)}, {"per_throw", hold}}},
          {"converged", r.converged},
          {"out", o.out.empty() ? nlohmann::json() : nlohmann::json(o.out)}};
}

void print_text(const Options& o, const learning::FlightFitResult& r) {
  std::cout << "flight fit of " << o.object << " from " << o.tracks << " (" << r.tracks_fit << " throws fitted, "
            << r.holdout.size() << " held out)\n"
            << "  drag_coefficient " << fmt_fixed(r.drag_coefficient, 4) << " +- " << fmt_fixed(r.drag_coefficient_std, 4)
            << " (table " << fmt_fixed(o.fit.table_drag_coefficient, 4) << ")\n";
  if (r.wind_fitted)
    std::cout << "  wind (" << fmt_fixed(r.wind.x(), 3) << " +- " << fmt_fixed(r.wind_std.x(), 3) << ", " << fmt_fixed(r.wind.y(), 3)
              << " +- " << fmt_fixed(r.wind_std.y(), 3) << ") m/s (BIC " << fmt_fixed(r.bic_wind, 1) << " vs "
              << fmt_fixed(r.bic_drag, 1) << " without)\n";
  else if (std::isfinite(r.bic_wind))
    std::cout << "  no wind: BIC with wind " << fmt_fixed(r.bic_wind, 1) << " vs " << fmt_fixed(r.bic_drag, 1)
              << " without (needs a decrease above " << fmt_fixed(o.fit.wind_bic_margin, 1) << ")\n";
  std::cout << "  residual RMS " << fmt_fixed(1000 * r.residual_rms, 2) << " mm per coordinate; " << r.samples_rejected << " of "
            << r.samples_fit << " samples rejected as outliers (gate " << fmt_fixed(o.fit.gate_sigma, 1) << " x "
            << fmt_fixed(1000 * r.noise_sigma_robust, 2) << " mm)\n";
  if (!r.holdout.empty())
    std::cout << "  held-out landing error (mean of " << r.holdout.size() << "): before " << fmt_fixed(1000 * r.holdout_error_before, 1)
              << " mm (table C_d), after " << fmt_fixed(1000 * r.holdout_error_after, 1) << " mm (fitted)\n";
  if (!r.converged) std::cout << "  warning: the solver did not report convergence: " << r.solver_report << "\n";
  if (!o.out.empty()) std::cout << "  wrote " << o.out << "\n";
}

void run(Options& o) {
  const ObjectModel obj = load_object_model(o.object);
  o.fit.mass = obj.mass;
  o.fit.reference_area = obj.reference_area;
  o.fit.table_drag_coefficient = obj.drag_coefficient;
  o.fit.try_wind = !o.no_wind;
  const auto tracks = learning::read_tracks_csv(o.tracks);
  const auto r = learning::fit_flight(tracks, o.fit);
  if (!o.out.empty()) learning::write_fitted_object(o.object, o.out, r, o.tracks);
  if (o.json)
    print_json(rounded(to_json(o, r)));
  else
    print_text(o, r);
}

const CommandRegistration reg(61, [](CLI::App& app) {
  auto o = std::make_shared<Options>();
  auto* c = app.add_subcommand("fit-flight",
                               "Fit an object's flight model (drag coefficient, wind where supported) to tracked throws");
  c->add_option("--tracks", o->tracks,
                "Tracks CSV: header with columns throw,t,x,y,z (metres, seconds, world frame, z up), one row per sample. "
                "Also accepted: the columns in any order, extra columns (ignored), '#' comment lines and blank lines, "
                "any throw id without commas, times starting anywhere (each throw starts at its first sample)")
      ->required()
      ->check(CLI::ExistingFile);
  c->add_option("--object", o->object, "Object YAML (mass, reference_area; its drag_coefficient is the start value)")
      ->required()
      ->check(CLI::ExistingFile);
  c->add_option("--out", o->out, "Write the object YAML with the fitted drag_coefficient here (flight/drag reads it)");
  c->add_option("--holdout", o->fit.holdout_fraction, "Share of throws held out for the landing check (default 0.25)")
      ->check(finite_in(0.0, 0.9));
  c->add_option("--seed", o->fit.seed, "Seed of the held-out split (default 1)");
  c->add_option("--predict-from", o->fit.predict_fraction,
                "Share of a held-out track used to estimate its release state (default 0.4)")
      ->check(finite_in(0.01, 1.0));
  c->add_option("--huber-scale", o->fit.huber_scale, "Robust loss scale of the first fit (m, default 0.01)")
      ->check(finite_in(1e-6, 10.0));
  c->add_option("--gate-sigma", o->fit.gate_sigma, "Reject samples beyond this many robust sigmas (default 5)")
      ->check(finite_in(1.0, 1000.0));
  c->add_flag("--no-wind", o->no_wind, "Do not try a wind term");
  c->add_option("--wind-bic-margin", o->fit.wind_bic_margin, "BIC decrease that keeps the wind term (default 10)")
      ->check(finite_in(0.0, 1e9));
  c->add_option("--air-density", o->fit.air_density, "kg/m^3 (default 1.204)")->check(finite_in(1e-6, 100.0));
  c->add_option("--gravity", o->fit.gravity, "m/s^2 (default 9.81)")->check(finite_in(0.1, 100.0));
  c->add_flag("--json", o->json, "Print JSON");
  c->callback([o] { run(*o); });
});

}  // namespace
}  // namespace throwkit::cli
