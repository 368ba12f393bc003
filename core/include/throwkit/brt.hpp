#pragma once
// Backward Reachable Tube (BRT): the set of release states from which the object, flying under a
// FlightModel, lands in the target box (D4.5 section 2.2.1; Liu, Nayak, Billard, IROS 2022).
//
// ## Plane convention
//
// The throwing plane is the vertical plane through the release point E and the target B (the
// centre of the box opening). A plane state x = (r, z, rd, zd) is:
//   r  - horizontal coordinate along the direction from E towards B, with the ORIGIN AT THE TARGET.
//        Release states therefore have r <= 0 (r = -horizontal distance from E to B), landing
//        states have r near 0. The object flies towards +r.
//   z  - height of the object's centre relative to the box opening: z = z_E - z_B. z > 0 when the
//        release point is above the box opening.
//   rd - horizontal speed towards the box (rd > 0 for every BRT state).
//   zd - vertical speed, positive upwards.
//   pitch gamma = atan2(zd, rd); speed = hypot(rd, zd).
// In 3-D the plane state maps to ObjectState p = (r, 0, z), v = (rd, 0, zd) (to_object_state);
// flight models are invariant under horizontal rotation and translation, so this is general.
// This is the convention of the public mobile-throwing BRT data ("target at the origin, r <= 0").
//
// ## Landing set
//
// Landing states lie in the plane of the box opening (z = 0):
//   - position r_l in [-a, a], a = min(box.size)/2 - object.half_size() - opening_margin: the box
//     opening along its shorter side (the throw azimuth relative to the box is unknown when the
//     BRT is built), shrunk so the object clears the rim;
//   - landing speed |v| in [speed_min, speed_max];
//   - descent angle theta = atan2(-zd, rd) in [theta_min(r_l), max_descent], where
//     theta_min(r_l) = atan(entry_depth / (a - r_l)): the object, having passed over the near wall
//     into the opening at r_l, must descend entry_depth (default: the box depth) before it
//     reaches the far wall (the straight continuation is conservative: gravity only steepens it).
// The landing samples form a grid positions x speeds x angles (default 6 x 18 x 20 = 2160); the
// angle grid of each position spans [theta_min(r_l), max_descent]. Positions whose theta_min
// exceeds max_descent are not sampled (the grid ends at a - entry_depth / tan(max_descent)).
//
// ## Build
//
// Every landing sample is integrated backwards for `horizon` seconds (D4.5: 1 s) and sampled
// every `dt`; states with |rd| > max_rdot or |zd| > max_zdot (D4.5: 5 m/s) are dropped. The states
// are grouped into (height, pitch) bins, sorted by speed within a bin (the matcher's enumeration),
// and a speed index over (z, gamma) is built from forward flights (required_speed()).
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "throwkit/types.hpp"

namespace throwkit {

class FlightModel;
class YamlReader;
class Progress;
struct ObjectModel;
struct Environment;

/// Landing target set X_l in the plane of the box opening (see the header comment).
struct LandingSet {
  double half_opening = 0.085;  ///< a (m): landing positions r_l in [-a, a]
  double entry_depth = 0.15;    ///< depth (m) to reach before the far wall
  double speed_min = 1.0, speed_max = 7.0;  ///< landing speed range (m/s)
  double max_descent = 1.4835298641951802;  ///< largest descent angle (rad), default 85 deg
  int positions = 6, speeds = 18, angles = 20;  ///< grid of landing samples

  /// Smallest admissible descent angle (rad) for a landing at r_l.
  double min_descent(double r_l) const;
  /// Largest landing position that still admits a descent angle <= max_descent.
  double max_position() const;
  /// Number of landing samples (positions * speeds * angles).
  int count() const { return positions * speeds * angles; }
  /// Landing sample i in [0, count()): z = 0, r = r_l, (rd, zd) from speed and descent angle.
  PlaneState sample(int i) const;
  /// Whether a landing state (at z = 0) lies in the set. Tolerances widen the set: position (m),
  /// speed (m/s), angle (rad).
  bool contains(const PlaneState& landing, double tol_pos = 0, double tol_speed = 0,
                double tol_angle = 0) const;
  /// Checks the invariants; throws throwkit::Error naming `where`.
  void validate(const std::string& where) const;
};

/// Binning for the matcher's enumeration: bin centres z_min + i*z_step, gamma_min + j*gamma_step,
/// each bin spanning +- step/2 around its centre.
struct BrtBinning {
  double z_min = -1.5, z_max = 3.0, z_step = 0.05;           ///< m
  double gamma_min = -0.5235987755982988;                     ///< rad (-30 deg)
  double gamma_max = 1.4835298641951802;                      ///< rad (85 deg)
  double gamma_step = 0.08726646259971647;                    ///< rad (5 deg)
  int nz() const;
  int ngamma() const;
  /// Bin index of a height / pitch, or -1 when outside the binned range.
  int z_bin(double z) const;
  int gamma_bin(double gamma) const;
  double z_center(int i) const { return z_min + i * z_step; }
  double gamma_center(int j) const { return gamma_min + j * gamma_step; }
};

/// Grid of the required-speed index: heights z, pitches gamma and a speed grid per (z, gamma).
struct BrtIndexGrid {
  double z_min = -1.5, z_max = 3.0, z_step = 0.05;            ///< m
  double gamma_min = -0.5235987755982988;                     ///< rad (-30 deg)
  double gamma_max = 1.5271630954950384;                      ///< rad (87.5 deg)
  double gamma_step = 0.04363323129985824;                    ///< rad (2.5 deg)
  double speed_min = 0.1, speed_max = 7.1, speed_step = 0.05; ///< release speeds (m/s)
  double dt = 0.005;  ///< sampling step of the forward flights (s); Hermite-interpolated
  int nz() const;
  int ngamma() const;
  int nspeed() const;
};

struct BrtParams {
  LandingSet landing;
  double horizon = 1.0;   ///< backward integration time (s), D4.5: 1 s
  double dt = 0.02;       ///< sampling step along each backward trajectory (s)
  double max_rdot = 5.0;  ///< keep states with |rd| <= max_rdot (m/s), D4.5: 5
  double max_zdot = 5.0;  ///< keep states with |zd| <= max_zdot (m/s), D4.5: 5
  BrtBinning bins;
  BrtIndexGrid index;
  /// The object the landing set was made for (name, shape, mass, size, C_d, A); part of the cache
  /// key. Filled by load_brt_params.
  std::string object_description;
  void validate(const std::string& where) const;
};

/// Reads the config's `brt:` section strictly (unknown keys are errors). The landing set defaults
/// follow the object (half size) and environment (box size and depth):
///
///   brt:
///     horizon: 1.0           # s
///     dt: 0.02               # s
///     max_rdot: 5.0          # m/s
///     max_zdot: 5.0          # m/s
///     landing: {positions: 6, speeds: 18, angles: 20, speed_range: [1.0, 7.0],
///               max_descent_deg: 85, entry_depth: (box depth), opening_margin: 0.0}
///     bins:  {z_range: [-1.5, 3.0], z_step: 0.05, gamma_range_deg: [-30, 85], gamma_step_deg: 5}
///     index: {z_range: [-1.5, 3.0], z_step: 0.05, gamma_range_deg: [-30, 87.5],
///             gamma_step_deg: 2.5, speed_range: [0.1, 7.1], speed_step: 0.05, dt: 0.005}
BrtParams load_brt_params(const YamlReader& reader, const ObjectModel& object,
                          const Environment& env);

/// One BRT state with derived quantities.
struct BrtState {
  double r, z, rd, zd;  ///< plane state (see the convention above)
  double speed;         ///< hypot(rd, zd)
  double gamma;         ///< atan2(zd, rd)
  double time_to_land;  ///< flight time from this state to its landing sample (s), >= 0
  std::int32_t landing; ///< index of its landing sample in params().landing
  PlaneState plane() const { return {r, z, rd, zd}; }
};

/// Result of Brt::required_speed.
struct RequiredSpeed {
  enum class Status : std::uint8_t {
    InTube,          ///< a speed exists; fields are set
    OutsideIndex,    ///< (z, gamma) outside the index grid
    Unreachable,     ///< no indexed speed lands at the target from this offset and pitch
    OutsideLanding,  ///< it lands at the target, but with a landing velocity outside the set
    TooFast,         ///< the required release velocity exceeds max_rdot / max_zdot
    TooLong,         ///< the flight takes longer than the horizon
  };
  Status status = Status::OutsideIndex;
  double speed = 0;        ///< release speed that lands at the centre of the opening (m/s)
  double speed_min = 0;    ///< release speed that lands at r_l = -a (near edge of the opening)
  double speed_max = 0;    ///< release speed that lands at r_l = +a (far edge); may be inf if unknown
  double flight_time = 0;  ///< flight time to the opening at `speed` (s)
  double landing_rd = 0, landing_zd = 0;  ///< landing velocity at `speed` (m/s)
  bool in_tube() const { return status == Status::InTube; }
  explicit operator bool() const { return in_tube(); }
  static const char* status_name(Status s);
};

class Brt {
 public:
  /// Builds the BRT for a flight model. `progress` may be null.
  static std::shared_ptr<Brt> build(const FlightModel& flight, const BrtParams& params,
                                    Progress* progress = nullptr);

  const BrtParams& params() const { return params_; }
  const LandingSet& landing() const { return params_.landing; }

  /// All states, ordered by (z bin, gamma bin, speed); states outside the bins come last.
  std::span<const BrtState> states() const { return states_; }
  std::size_t size() const { return states_.size(); }

  /// (b) States in bin (iz, ig) of params().bins, sorted by increasing speed. Empty when the indices
  /// are out of range.
  std::span<const BrtState> bin(int iz, int ig) const;
  /// States of the bins containing height z and pitch gamma (empty when outside).
  std::span<const BrtState> bin_at(double z, double gamma) const;

  /// (a) The release speed needed from offset (r, z) at pitch gamma (rad) to land at the centre
  /// of the opening, interpolated over the (z, gamma) index grid: the landing distance is inverted
  /// per grid node (linear between indexed speeds), then 1/v^2 is interpolated linearly in z and
  /// with a cubic (quadratic, linear near unreachable nodes) in gamma. Accuracy (tests): 3e-4
  /// relative against the gravity closed form; flown forward it lands within 0.1 mm of the centre
  /// for gamma in 20..70 deg. Allocation-free. status != InTube means "not in tube".
  RequiredSpeed required_speed(double r, double z, double gamma) const;
  /// required_speed() without the opening-edge speeds (speed_min and speed_max are left 0): the
  /// same status, speed, flight_time and landing velocity, bit for bit (tests), with a third of
  /// the node inversions. The matcher's per-entry test.
  RequiredSpeed required_speed_core(double r, double z, double gamma) const;
  /// A lower bound on required_speed(-d, z, gamma).speed over a patch: every d in [d_lo, d_hi]
  /// and every z whose index cell is iz (z in [z_min + iz z_step, z_min + (iz+1) z_step], the
  /// cell required_speed interpolates in), for this exact gamma, whenever that query is InTube.
  /// +inf when no query of the patch can be InTube through the interpolation. From the node
  /// speeds at the patch's distance ends (each node's speed is increasing in d) and the signs of
  /// the interpolation weights; a test checks it against dense sampling of required_speed.
  double speed_lower_bound(double d_lo, double d_hi, int iz, double gamma) const;
  /// speed_lower_bound for the distance bins [k dd - 1e-9, (k + 1) dd + 1e-9], k = 0..nd-1, at
  /// once (out[k]); about the cost of nd / 20 single calls.
  void speed_lower_bounds(double dd, int nd, int iz, double gamma, double* out) const;
  /// For the same patches as speed_lower_bounds (distance bins k = 0..nd-1 of width dd, z cell iz,
  /// this gamma): out[k] = 0 when no query of the patch can land with a velocity in the landing
  /// set (so none is InTube), else 1. From the ranges of the node landing velocities the
  /// interpolation mixes (speed indices reached over the patch's distances, both z rows, the signs
  /// of the gamma weights); a test checks it against dense sampling of required_speed.
  void landing_possible(double dd, int nd, int iz, double gamma, std::uint8_t* out) const;
  int index_nz() const { return nz_; }  ///< params().index.nz(), cached

  /// Bounds of the stored states: min and max of r, z, rd, zd.
  PlaneState lower() const { return lo_; }
  PlaneState upper() const { return hi_; }
  /// Wall time of the build (s): all of it, and the part spent on the states (backward flights
  /// and binning) without the speed index.
  double build_seconds() const { return build_seconds_; }
  double states_seconds() const { return states_seconds_; }

  /// The cache key the BRT was stored under ("" when built without the cache).
  const std::string& key() const { return key_; }

  /// Serialisation for the cache (payload only; the cache adds header and checksum).
  std::vector<char> serialize() const;
  /// Throws throwkit::Error on a malformed payload.
  static std::shared_ptr<Brt> deserialize(const std::vector<char>& payload);
  /// What makes the contents invalid, "" when valid: a state or index node that is not finite or
  /// out of range (velocity beyond max_rdot/max_zdot, time outside the horizon, landing sample
  /// that does not exist). Checked after build() and by deserialize() (a payload with a valid
  /// checksum may still hold NaN).
  std::string content_problem() const;

 private:
  friend std::shared_ptr<const Brt> build_or_load_brt(const FlightModel&, const BrtParams&,
                                                      const std::string&, bool);
  void finalize();  // sort/bin states, compute bounds
  struct Node {     // index node data per (z, gamma, speed)
    float d, t, lrd, lzd;  // landing distance, flight time, landing velocity; d = NaN: no landing
  };
  double node_speed(int iz, int ig, double dist, int* seg) const;
  // For each node of the gamma stencil (rows iz, iz+1; columns ig-1..ig+2: slot row*4 + c) and
  // each distance bin k (width dd) that the node's landing distances reach: f(slot, nodes, m0,
  // m1, lo, hi, k), [lo, hi] the speed indices an inversion within the bin lies between (used by
  // speed_lower_bounds and landing_possible; defined in brt.cpp).
  template <class F>
  void for_stencil_bins(double dd, int nd, int iz, int ig, F&& f) const;
  RequiredSpeed query(double r, double z, double gamma, bool edges) const;

  BrtParams params_;
  std::vector<BrtState> states_;
  std::vector<std::uint32_t> bin_offsets_;  // nz*ngamma+1 offsets into states_
  std::vector<Node> index_;                 // nz * ngamma * nspeed
  std::vector<std::int32_t> runs_;          // per (z, gamma) node: first and last valid speed
  void index_runs();
  // Per node: kBuckets equal slices of its run's landing distances, each with the last speed
  // index whose distance lies at or below the slice's start (search start of the inversion).
  static constexpr int kBuckets = 32;
  std::vector<std::uint16_t> bucket_start_;  // nodes * kBuckets
  std::vector<float> bucket_scale_;          // per node: kBuckets / (d(m1) - d(m0)), 0 if m1 == m0
  int nz_ = 0, ng_ = 0, nv_ = 0;             // index grid sizes (cached)
  PlaneState lo_, hi_;
  double build_seconds_ = 0, states_seconds_ = 0;
  std::string key_;
};

/// 3-D state of a plane state: p = (r, 0, z), v = (rd, 0, zd).
ObjectState to_object_state(const PlaneState& s);
/// Plane state of a 3-D release (position p, velocity v) towards target t (box opening centre).
/// `lateral` (optional) receives the velocity component across the plane (m/s).
PlaneState to_plane_state(const Eigen::Vector3d& p, const Eigen::Vector3d& v,
                          const Eigen::Vector3d& target, double* lateral = nullptr);

/// Cache format version of the BRT payload (part of the key and the header).
inline constexpr std::uint32_t kBrtFormatVersion = 1;

/// Cache key over every input: flight alias and a fingerprint of its behaviour (propagations of
/// fixed probe states, so any parameter change shows), the BRT parameters and the format version.
std::string brt_cache_key(const FlightModel& flight, const BrtParams& params);

/// Loads the BRT from `cache_dir` when a valid file exists, otherwise builds and writes it. A
/// missing file is built silently; a corrupt, truncated or stale one is rebuilt with a warning on
/// stderr. An empty cache_dir disables the cache.
std::shared_ptr<const Brt> build_or_load_brt(const FlightModel& flight, const BrtParams& params,
                                             const std::string& cache_dir, bool progress);

}  // namespace throwkit
