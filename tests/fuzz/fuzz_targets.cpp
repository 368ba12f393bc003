// The fuzz targets of fuzz_targets.hpp.
#include "fuzz_targets.hpp"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "throwkit/brt.hpp"
#include "throwkit/cache.hpp"
#include "throwkit/config.hpp"
#include "throwkit/error.hpp"
#include "throwkit/object_model.hpp"
#include "throwkit/planner.hpp"
#include "throwkit/registry.hpp"
#include "throwkit/robot_model.hpp"
#include "throwkit/yaml_reader.hpp"
#include "throwkit_hedgehog/hedgehog.hpp"

namespace throwkit::fuzz {
namespace fs = std::filesystem;
namespace hh = throwkit::hedgehog;

namespace {
const std::string kSrc = THROWKIT_SOURCE_DIR;
const std::string kPandaUrdf = kSrc + "/robots/panda/panda.urdf";
const std::string kPandaLimits = kSrc + "/robots/panda/panda.limits.yaml";

bool finite(const Eigen::Ref<const Eigen::MatrixXd>& m) { return m.allFinite(); }

// "" when a loaded robot model is usable: sizes, finite ordered limits, finite FK/J/RNEA.
std::string robot_problem(const RobotModel& m) {
  const int n = m.dof();
  if (n < 1) return "robot model with no joint";
  const auto& L = m.limits;
  for (const Eigen::VectorXd* v : {&L.q_min, &L.q_max, &L.qd_max, &L.qdd_max, &L.qddd_max, &L.tau_max})
    if (v->size() != n) return "a limit vector does not have dof() entries";
  if (!finite(L.q_min) || !finite(L.q_max) || !finite(L.qd_max) || !finite(L.qdd_max) || !finite(L.qddd_max) ||
      !finite(L.tau_max))
    return "a joint limit is not finite";
  if ((L.q_min.array() > L.q_max.array()).any()) return "q_min above q_max";
  if ((L.qd_max.array() <= 0).any() || (L.qdd_max.array() <= 0).any() || (L.tau_max.array() <= 0).any())
    return "a velocity, acceleration or torque limit is not positive";
  for (const Body& b : m.bodies) {
    if (!(std::isfinite(b.mass) && b.mass >= 0)) return "body " + b.link + ": mass not finite or negative";
    if (!b.parent_to_joint.matrix().allFinite() || !b.com.allFinite() || !b.inertia.allFinite())
      return "body " + b.link + ": origin, CoM or inertia not finite";
    if (std::abs(b.axis.norm() - 1) > 1e-9) return "body " + b.link + ": joint axis not a unit vector";
  }
  RobotWorkspace ws(m);
  const Eigen::VectorXd q = 0.5 * (L.q_min + L.q_max), qd = 0.5 * L.qd_max, qdd = 0.5 * L.qdd_max;
  const Eigen::Isometry3d T = forward_kinematics(m, ws, q);
  if (!T.matrix().allFinite()) return "forward kinematics not finite";
  Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, n);
  jacobian(m, ws, q, J);
  if (!J.allFinite()) return "Jacobian not finite";
  Eigen::VectorXd tau(n);
  inverse_dynamics(m, ws, q, qd, qdd, tau, 0.1);
  if (!tau.allFinite()) return "inverse dynamics not finite";
  return "";
}

std::string object_problem(const ObjectModel& o) {
  if (!(std::isfinite(o.mass) && o.mass > 0)) return "object mass not finite and positive";
  if (!o.size.allFinite() || (o.size.array() <= 0).any()) return "object size not finite and positive";
  if (!(std::isfinite(o.drag_coefficient) && o.drag_coefficient >= 0 && std::isfinite(o.reference_area) &&
        o.reference_area >= 0))
    return "drag coefficient or reference area not finite and non-negative";
  if (!o.grasp.matrix().allFinite()) return "grasp not finite";
  if (!(o.release_delay_min <= o.release_delay_nominal && o.release_delay_nominal <= o.release_delay_max &&
        o.release_delay_min >= 0 && std::isfinite(o.release_delay_max)))
    return "release delay window not ordered and finite";
  return "";
}

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size()))
    s.replace(at, from.size(), to);
  return s;
}

// BRT usable: contents valid and queries over a grid of offsets answer with finite numbers.
std::string brt_problem(const Brt& b) {
  const std::string c = b.content_problem();
  if (!c.empty()) return "deserialised BRT with invalid contents: " + c;
  for (const BrtState& s : b.states())
    if (!(std::isfinite(s.r) && std::isfinite(s.z) && std::isfinite(s.rd) && std::isfinite(s.zd)))
      return "BRT state not finite";
  for (double r : {-2.0, -1.0, -0.5, 0.0})
    for (double z : {-1.0, -0.3, 0.0, 0.4, 1.0})
      for (double g : {0.2, 0.5, 0.8, 1.1}) {
        const RequiredSpeed q = b.required_speed(r, z, g);
        if (q.in_tube() && !(std::isfinite(q.speed) && q.speed > 0 && std::isfinite(q.flight_time)))
          return "required_speed in tube with a non-finite speed or time";
        const double lb = b.speed_lower_bound(0.1, 1.0, b.index_nz() / 2, g);
        if (std::isnan(lb)) return "speed_lower_bound is NaN";
        (void)b.bin_at(z, g).size();
      }
  double lbs[8];
  std::uint8_t ok[8];
  b.speed_lower_bounds(0.25, 8, 0, 0.6, lbs);
  b.landing_possible(0.25, 8, 0, 0.6, ok);
  for (double v : lbs)
    if (std::isnan(v)) return "speed_lower_bounds gives NaN";
  return "";
}

std::string hedgehog_problem(const hh::Hedgehog& h) {
  const int cells = h.params().cells();
  if (h.dof() < 1) return "hedgehog without joints";
  for (int j : h.sampled_joints())
    if (j < 0 || j >= h.dof()) return "sampled joint index " + std::to_string(j) + " outside 0.." + std::to_string(h.dof() - 1);
  for (int c = 0; c < cells; ++c) {
    if (!std::isfinite(h.v_max(c))) return "cell speed not finite";
    for (const auto& e : h.cell(c))
      if (!h.q(e).allFinite()) return "configuration not finite";
  }
  return "";
}

struct Header {  // offsets in a cache file (cache.hpp's layout); ok = false when unparseable
  bool ok = false;
  std::size_t size_at = 0, payload_at = 0;
};
Header parse_header(const std::string& b) {
  Header h;
  auto u32 = [&](std::size_t at) {
    std::uint32_t v;
    std::memcpy(&v, b.data() + at, 4);
    return v;
  };
  if (b.size() < 16) return h;
  const std::size_t k = u32(12);
  if (k > 64 || b.size() < 20 + k) return h;
  const std::size_t m = u32(16 + k);
  if (m > 256 || b.size() < 36 + k + m) return h;
  h.ok = true;
  h.size_at = 20 + k + m;
  h.payload_at = 36 + k + m;
  return h;
}
}  // namespace

std::string fuzz_config(const std::string& path, const std::string& bytes) {
  {
    std::ofstream o(path, std::ios::binary | std::ios::trunc);
    const std::string text = replace_all(bytes, "@SRC@", kSrc);
    o.write(text.data(), static_cast<std::streamsize>(text.size()));
  }
  const Config c = load_config(path);
  (void)load_planner_options(c);
  const RobotModel robot = load_robot_model(c.robot_urdf, c.robot_limits, c.tool_link);
  std::string p = robot_problem(robot);
  if (!p.empty()) return "config's robot: " + p;
  const ObjectModel object = load_object_model(c.object_file);
  p = object_problem(object);
  if (!p.empty()) return "config's object: " + p;
  const BrtParams bp = load_brt_params(YamlReader(c.brt, c.file, "brt"), object, c.env);
  bp.validate("fuzz");
  for (const PluginSpec& s : c.feasibility)
    if (s.alias == "feasibility/hedgehog" && s.params) {
      YamlReader r = plugin_params(s, c.file);
      hh::read_hedgehog_params(r).validate(s.where);
    }
  if (!c.env.box.size.allFinite() || !(c.env.box_depth > 0)) return "target box size not finite or depth not positive";
  return "";
}

std::string fuzz_urdf(const std::string& path, const std::string&) {
  return robot_problem(load_robot_model(path, kPandaLimits));
}

std::string fuzz_limits(const std::string& path, const std::string&) {
  return robot_problem(load_robot_model(kPandaUrdf, path));
}

std::string fuzz_object(const std::string& path, const std::string&) {
  return object_problem(load_object_model(path));
}

std::string fuzz_cache(const std::string& path, const std::string&) {
  bool any_hit = false;
  std::string reasons;
  {
    const CacheRead rd = cache_read(path, "brt", kBrtFormatVersion, "fuzz");
    if (rd.hit) {
      any_hit = true;
      const std::string p = brt_problem(*Brt::deserialize(rd.payload));
      if (!p.empty()) return p;
    } else if (rd.reason.empty()) {
      return "BRT cache miss without a reason";
    } else {
      reasons += "brt: " + rd.reason;
    }
  }
  {
    const CacheRead rd = cache_read(path, "hedgehog", hh::kHedgehogFormatVersion, "fuzz");
    if (rd.hit) {
      any_hit = true;
      const std::string p = hedgehog_problem(*hh::Hedgehog::deserialize(rd.payload));
      if (!p.empty()) return p;
    } else if (rd.reason.empty()) {
      return "hedgehog cache miss without a reason";
    } else {
      reasons += "; hedgehog: " + rd.reason;
    }
  }
  if (!any_hit) throw Error("cache miss (" + reasons + ")");
  return "";
}

void fix_cache_checksum(std::string& b, std::mt19937_64& rng) {
  const Header h = parse_header(b);
  if (!h.ok) return;
  std::uint64_t n = b.size() - h.payload_at;
  if (std::uniform_int_distribution<int>(0, 3)(rng) != 0) std::memcpy(b.data() + h.size_at, &n, 8);
  std::memcpy(&n, b.data() + h.size_at, 8);
  if (n > b.size() - h.payload_at) return;
  const std::uint64_t sum = checksum64(b.data() + h.payload_at, n);
  std::memcpy(b.data() + h.size_at + 8, &sum, 8);
}

// ---- the cache corpus --------------------------------------------------------------------------

namespace {
std::string read_all(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
void write_all(const std::string& p, const std::string& b) {
  std::ofstream o(p, std::ios::binary | std::ios::trunc);
  o.write(b.data(), static_cast<std::streamsize>(b.size()));
}
// Sets the first 8-byte occurrence of `pattern` (size n) in the payload to NaN, recomputes the
// checksum (a payload whose checksum is valid but whose contents are not).
std::string with_nan(std::string file, const void* pattern, std::size_t n) {
  const Header h = parse_header(file);
  const std::string pat(static_cast<const char*>(pattern), n);
  const std::size_t at = file.find(pat, h.payload_at);
  if (!h.ok || at == std::string::npos) throw std::runtime_error("write_cache_corpus: pattern not found");
  const double nan = std::nan("");
  std::memcpy(file.data() + at, &nan, 8);
  std::mt19937_64 rng(0);
  std::uint64_t size;
  std::memcpy(&size, file.data() + h.size_at, 8);
  const std::uint64_t sum = checksum64(file.data() + h.payload_at, size);
  std::memcpy(file.data() + h.size_at + 8, &sum, 8);
  return file;
}
}  // namespace

void write_cache_corpus(const std::string& dir) {
  fs::create_directories(dir);
  const std::string tmp = (fs::path(dir) / "tmp.bin").string();
  // a tiny gravity BRT
  ObjectModel object = load_object_model(kSrc + "/objects/ball.yaml");
  Environment env;
  env.box.size = {0.33, 0.23};
  env.box_depth = 0.15;
  PluginContext ctx;
  ctx.object = &object;
  ctx.env = &env;
  ctx.config_file = "fuzz";
  auto flight = make_plugin<FlightModel>("flight/gravity", ctx, YamlReader(YAML::Load("{}"), "fuzz", "params"));
  const BrtParams bp = load_brt_params(
      YamlReader(YAML::Load("{horizon: 0.4, dt: 0.05, landing: {positions: 2, speeds: 3, angles: 3},"
                            " index: {z_range: [-0.5, 0.5], z_step: 0.25, gamma_range_deg: [20, 70],"
                            " gamma_step_deg: 10, speed_range: [0.5, 6.0], speed_step: 0.5}}"),
                 "fuzz", "brt"),
      object, env);
  auto brt = Brt::build(*flight, bp);
  cache_write(tmp, "brt", kBrtFormatVersion, "fuzz", brt->serialize());
  const std::string good_brt = read_all(tmp);
  write_all((fs::path(dir) / "good-brt.bin").string(), good_brt);
  write_all((fs::path(dir) / "bad-brt-truncated.bin").string(), good_brt.substr(0, good_brt.size() / 2));
  std::string corrupt = good_brt;
  corrupt[corrupt.size() - 7] = static_cast<char>(~corrupt[corrupt.size() - 7]);
  write_all((fs::path(dir) / "bad-brt-corrupt-byte.bin").string(), corrupt);
  const BrtState s0 = brt->states()[0];
  write_all((fs::path(dir) / "bad-brt-nan-state-valid-checksum.bin").string(), with_nan(good_brt, &s0, 4 * sizeof(double)));
  std::string version = good_brt;
  version[8] = 99;
  write_all((fs::path(dir) / "bad-brt-other-version.bin").string(), version);
  // a tiny hedgehog
  const RobotModel panda = load_robot_model(kPandaUrdf, kPandaLimits);
  hh::HedgehogParams P;
  P.samples = 300;
  P.z_step = 0.25;
  P.phi_step = M_PI / 4;
  P.gamma_step = 25 * M_PI / 180;
  P.threads = 1;
  auto h = hh::Hedgehog::build(panda, P);
  cache_write(tmp, "hedgehog", hh::kHedgehogFormatVersion, "fuzz", h->serialize());
  const std::string good_hh = read_all(tmp);
  write_all((fs::path(dir) / "good-hedgehog.bin").string(), good_hh);
  write_all((fs::path(dir) / "bad-hedgehog-truncated.bin").string(), good_hh.substr(0, good_hh.size() - 9));
  for (int c = 0; c < P.cells(); ++c)
    if (!h->cell(c).empty()) {
      const Eigen::VectorXd q = h->q(h->cell(c)[0]);
      write_all((fs::path(dir) / "bad-hedgehog-nan-q-valid-checksum.bin").string(),
                with_nan(good_hh, q.data(), q.size() * sizeof(double)));
      break;
    }
  fs::remove(tmp);
}

}  // namespace throwkit::fuzz
