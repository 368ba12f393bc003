// Calls one function of each installed library (the link fails if a library is missing or does
// not define it) and prints where the running libthrowkit found its data.
#include <iostream>
#include <throwkit/error.hpp>
#include <throwkit/install_paths.hpp>
#include <throwkit_apps/experiment_range.hpp>
#include <throwkit_apps/sequence.hpp>
#include <throwkit_apps/sim_trials.hpp>

int main() {
  const auto& loc = throwkit::install_location();
  std::cout << "library " << loc.library << "\nplugins " << loc.plugin_dir << "\ndata " << loc.data_dir << "\n";
  throwkit::experiments::PerturbationModel m;
  const auto p = m.sample(1, 0);  // libthrowkit_experiments
  if (!(p.mass_scale > 0)) return 1;
  try {
    throwkit::load_sequence_poses("/nonexistent/poses.yaml", 7);  // libthrowkit_sequence
    return 1;
  } catch (const throwkit::Error& e) {
    std::cout << "sequence library: " << e.what() << "\n";
  }
  return 0;
}
