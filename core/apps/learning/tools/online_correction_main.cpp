// throwkit-online-correction: writes the SYNTHETIC online-correction run (online_correction.hpp)
// as CSV: throw, target, landing error without and with the correction.
#include <CLI/CLI.hpp>
#include <fstream>
#include <iostream>

#include "online_correction.hpp"
#include "throwkit/error.hpp"

int main(int argc, char** argv) {
  throwkit::learning::OnlineCorrectionOptions o;
  std::string out;
  CLI::App app("SYNTHETIC: throws planned with a wrong C_d, flown in MuJoCo, with and without online landing correction");
  app.add_option("--out", out, "Output CSV")->required();
  app.add_option("--throws", o.throws, "Throws (default 20)")->check(CLI::Range(1, 1000));
  app.add_option("--seed", o.seed, "Seed (default 1)");
  app.add_option("--noise", o.landing_noise, "Landing observation noise (m, default 0.005; assumed)");
  app.add_option("--model-cd", o.model_drag_coefficient, "Planner's C_d (default 0.47)");
  app.add_option("--true-cd", o.true_drag_coefficient, "Simulator's C_d (default 0.611)");
  app.add_option("--delay-error", o.delay_error, "True minus planned release delay (s, default 0.03)");
  CLI11_PARSE(app, argc, argv);
  try {
    const auto r = throwkit::learning::simulate_online_correction(o);
    std::ofstream f(out);
    f << "# SYNTHETIC: ball planned with C_d " << o.model_drag_coefficient << ", flown in MuJoCo with C_d "
      << o.true_drag_coefficient << ", release " << o.delay_error << " s later than planned; landing observed with " << o.landing_noise << " m noise (assumed); seed " << o.seed << "\n"
      << "throw,target_x,target_y,error_plain_m,error_corrected_m\n";
    for (size_t i = 0; i < r.size(); ++i)
      f << i + 1 << "," << r[i].target.x() << "," << r[i].target.y() << "," << r[i].error_plain << "," << r[i].error_corrected << "\n";
    if (!f) throw throwkit::Error("cannot write " + out);
    std::cout << "wrote " << r.size() << " throws to " << out << "\n";
  } catch (const throwkit::Error& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
