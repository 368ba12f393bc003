// throwkit-make-tracks: writes SYNTHETIC tracked throws made in MuJoCo (mujoco_tracks.hpp) as a
// tracks CSV for `throwkit fit-flight`.
#include <CLI/CLI.hpp>
#include <iostream>
#include <sstream>

#include "mujoco_tracks.hpp"
#include "throwkit/error.hpp"

int main(int argc, char** argv) {
  using namespace throwkit::learning;
  MujocoTrackOptions o;
  std::string out;
  double wind_x = 0, wind_y = 0;
  CLI::App app("Write SYNTHETIC tracked throws of a sphere flown in MuJoCo's fluid model (not measured data)");
  app.add_option("--out", out, "Output CSV (throw,t,x,y,z)")->required();
  app.add_option("--throws", o.throws, "Number of throws (default 20)")->check(CLI::Range(1, 10000));
  app.add_option("--seed", o.seed, "Random seed (default 1)");
  app.add_option("--mass", o.mass, "kg (default 0.100, objects/ball.yaml)");
  app.add_option("--diameter", o.diameter, "m (default 0.060, objects/ball.yaml)");
  app.add_option("--drag-coefficient", o.drag_coefficient, "True C_d in the simulator (default 0.611 = 1.3 x 0.47)");
  app.add_option("--wind-x", wind_x, "Wind x (m/s, default 0)");
  app.add_option("--wind-y", wind_y, "Wind y (m/s, default 0)");
  app.add_option("--rate", o.rate, "Tracker rate (Hz, default 120; assumed)")->check(CLI::Range(1.0, 10000.0));
  app.add_option("--noise", o.noise, "Per-axis Gaussian noise std (m, default 0.002; assumed)")->check(CLI::Range(0.0, 1.0));
  app.add_option("--outliers", o.outlier_fraction, "Share of samples with a 5-20 cm gross error (default 0.01)")
      ->check(CLI::Range(0.0, 0.5));
  CLI11_PARSE(app, argc, argv);
  o.wind = {wind_x, wind_y};
  try {
    const auto tracks = simulate_tracks_mujoco(o);
    std::ostringstream cmd;
    cmd << "throwkit-make-tracks";
    for (int i = 1; i < argc; ++i) cmd << " " << argv[i];
    std::ostringstream c1, c2, c3;
    c1 << "SYNTHETIC tracks (not measured): a sphere (mass " << o.mass << " kg, diameter " << o.diameter
       << " m) flown in MuJoCo's ellipsoid fluid model, true C_d " << o.drag_coefficient << ", air density " << o.air_density
       << " kg/m^3, wind (" << o.wind.x() << ", " << o.wind.y() << ") m/s.";
    c2 << "Tracker ASSUMED: " << o.rate << " Hz, Gaussian noise " << o.noise << " m per axis, " << o.outlier_fraction
       << " of the samples with a 5-20 cm gross error. Metres, seconds, world frame, z up.";
    c3 << "Made by: " << cmd.str();
    write_tracks_csv(out, tracks, {c1.str(), c2.str(), c3.str()});
    std::cout << "wrote " << tracks.size() << " synthetic throws to " << out << "\n";
  } catch (const throwkit::Error& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
