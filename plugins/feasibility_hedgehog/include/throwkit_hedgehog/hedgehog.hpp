#pragma once
// The Velocity Hedgehog (VH): per cell (release height z, yaw offset phi, pitch gamma) the largest
// tool speed the arm reaches along that direction within its joint velocity limits, and the
// configurations reaching it (D4.5 section 2.3.1, Algorithm 1; Liu et al., IROS 2022 [MT]).
//
// Directions. For a tool position p (base frame) with azimuth theta = atan2(p_y, p_x), the cell
// direction is u(phi, gamma) = (cos g cos(theta + phi), cos g sin(theta + phi), sin g): phi is the
// horizontal offset of the velocity from the base->release azimuth, gamma its elevation (fact sheet
// section 5, [MT]). Both are invariant under a rotation of joint 1 about the vertical base axis,
// so for such a robot joint 1 is not sampled (held at 0) and is chosen later to aim.
//
// Speeds are exact (zonotope closed form, zonotope.hpp), not LP approximations. Each cell keeps a
// small Pareto set over (speed, horizontal reach of the tool): the fastest configuration is rarely
// the one reaching furthest, and the matcher can trade one for the other.
//
// Thread-safety: a built or loaded Hedgehog is only read (its const methods are safe from several
// threads); build() runs params.threads threads of its own.
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace throwkit {
struct RobotModel;
class YamlReader;
class Progress;
}  // namespace throwkit

namespace throwkit::hedgehog {

/// Builder parameters (YAML keys in brackets; angles in the YAML end in _deg).
struct HedgehogParams {
  int samples = 1000000;            ///< [samples] joint configurations drawn (D4.5: 1e6)
  std::int64_t seed = 1;            ///< [seed] of the counter-based sampler
  double sigma_min = 0.1;           ///< [sigma_min] drop configurations whose position Jacobian's
                                    ///< smallest singular value is below this (m/rad) ([MT]: 0.1)
  double z_min = 0.0, z_max = 1.1, z_step = 0.05;  ///< [z_range, z_step] m, D4.5
  double phi_min = -1.5707963267948966, phi_max = 1.5707963267948966;  ///< [phi_range_deg] -90..90
  double phi_step = 0.2617993877991494;                                 ///< [phi_step_deg] 15
  double gamma_min = 0.3490658503988659, gamma_max = 1.2217304763960306;  ///< [gamma_range_deg]
  double gamma_step = 0.08726646259971647;                                ///< [gamma_step_deg] 5
  double z_halfwidth = -1;          ///< [z_bin_halfwidth] m; <= 0: z_step / 2 (nearest level)
  bool cartesian_cap = true;        ///< [cartesian_cap] cap speeds at RobotModel::cartesian.max_speed
  double reach_bin = 0.1;           ///< [reach_bin] m, width of the reach bins of the Pareto set
  int threads = 0;                  ///< [threads] 0: hardware concurrency

  int nz() const;
  int nphi() const;
  int ngamma() const;
  int cells() const { return nz() * nphi() * ngamma(); }
  double z_at(int i) const { return z_min + i * z_step; }
  double phi_at(int i) const { return phi_min + i * phi_step; }
  double gamma_at(int i) const { return gamma_min + i * gamma_step; }
  double halfwidth() const { return z_halfwidth > 0 ? z_halfwidth : 0.5 * z_step; }
  /// Checks invariants; throws throwkit::Error naming `where`.
  void validate(const std::string& where) const;
};

/// Reads the builder keys from `reader` (does not call finish(): the plugin reads more keys).
HedgehogParams read_hedgehog_params(const YamlReader& reader);

/// One configuration of a cell's Pareto set.
struct HedgehogEntry {
  double speed = 0;    ///< max tool speed along the cell direction (m/s), capped if configured
  double uncapped = 0; ///< the same without the Cartesian cap (m/s)
  double reach = 0;    ///< horizontal distance of the tool from the base axis (m)
  double height = 0;   ///< tool height (m); within the cell's z bin
  double azimuth = 0;  ///< atan2(p_y, p_x) of the tool (rad)
  std::uint32_t q_index = 0;  ///< into Hedgehog::q()
};

struct HedgehogStats {
  std::int64_t samples = 0, in_range = 0, singular = 0;  ///< drawn, inside a z bin, dropped
  int cells = 0, filled = 0;
  double seconds = 0;
  bool from_cache = false;
  std::string cache_key;
};

class Hedgehog {
 public:
  /// Samples configurations and fills the table. `progress` may be null. Thread-parallel.
  static std::shared_ptr<Hedgehog> build(const RobotModel& model, const HedgehogParams& params,
                                         Progress* progress = nullptr);

  const HedgehogParams& params() const { return params_; }
  int dof() const { return dof_; }
  int cell_index(int iz, int iphi, int igamma) const {
    return (iz * params_.nphi() + iphi) * params_.ngamma() + igamma;
  }
  /// Pareto set of a cell, fastest first (empty: no sample reached the cell's height).
  std::span<const HedgehogEntry> cell(int index) const;
  std::span<const HedgehogEntry> cell(int iz, int iphi, int igamma) const {
    return cell(cell_index(iz, iphi, igamma));
  }
  /// Fastest speed of a cell (0 when empty).
  double v_max(int index) const;
  /// Joint configuration of an entry (dof() values; joint 1 at 0 when it is equivariant).
  Eigen::Map<const Eigen::VectorXd> q(const HedgehogEntry& e) const {
    return Eigen::Map<const Eigen::VectorXd>(qs_.data() + e.q_index * dof_, dof_);
  }
  /// Joints that were sampled (the others are held fixed) and whether joint 1 is equivariant.
  const std::vector<int>& sampled_joints() const { return sampled_; }
  bool joint1_equivariant() const { return joint1_equivariant_; }
  const HedgehogStats& stats() const { return stats_; }
  HedgehogStats& mutable_stats() { return stats_; }
  int filled() const;

  std::vector<char> serialize() const;
  static std::shared_ptr<Hedgehog> deserialize(const std::vector<char>& payload);

 private:
  HedgehogParams params_;
  int dof_ = 0;
  std::vector<int> sampled_;
  bool joint1_equivariant_ = false;
  std::vector<std::uint32_t> offsets_;  // cells + 1
  std::vector<HedgehogEntry> entries_;
  std::vector<double> qs_;
  HedgehogStats stats_;
};

inline constexpr std::uint32_t kHedgehogFormatVersion = 1;

/// Cache key over the kinematics and limits of the model and every builder parameter.
std::string hedgehog_cache_key(const RobotModel& model, const HedgehogParams& params);

/// Loads from the cache when a valid file exists, else builds and writes it (a corrupt or stale
/// file is rebuilt with a warning on stderr). Empty cache_dir: no cache.
std::shared_ptr<const Hedgehog> build_or_load_hedgehog(const RobotModel& model,
                                                       const HedgehogParams& params,
                                                       const std::string& cache_dir, bool progress);

/// Sample i of the builder's counter-based sampler (for tests: brute-force oracles).
Eigen::VectorXd hedgehog_sample(const RobotModel& model, const HedgehogParams& params,
                                std::uint64_t i);

/// Unit direction of a cell for a tool at azimuth theta.
Eigen::Vector3d cell_direction(double theta, double phi, double gamma);

/// Reads a little-endian float64 C-order .npy file (for comparing with the published hedgehog).
/// Throws throwkit::Error naming the file on anything else.
std::vector<double> read_npy_f64(const std::string& file, std::vector<std::size_t>& shape);

}  // namespace throwkit::hedgehog
