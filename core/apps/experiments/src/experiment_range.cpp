#include "throwkit_apps/experiment_range.hpp"

namespace throwkit::experiments {

RangeTarget indexed_target(const ExperimentRange& range, std::uint64_t seed, int index) {
  std::seed_seq seq{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                    static_cast<std::uint32_t>(index), 0x7ab1e1u};
  std::mt19937_64 rng(seq);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double ud = u(rng), ua = u(rng), uh = u(rng);
  return range.at(ud, ua, uh);
}

}  // namespace throwkit::experiments
