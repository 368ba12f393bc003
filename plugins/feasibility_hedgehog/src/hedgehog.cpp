// Velocity Hedgehog builder, cache and .npy reader (see hedgehog.hpp).
#include "throwkit_hedgehog/hedgehog.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <exception>
#include <fstream>
#include <iostream>
#include <limits>
#include <thread>

#include "throwkit/cache.hpp"
#include "throwkit/error.hpp"
#include "throwkit/input_file.hpp"
#include "throwkit/progress.hpp"
#include "throwkit/robot_model.hpp"
#include "throwkit/yaml_reader.hpp"
#include "throwkit_hedgehog/zonotope.hpp"

namespace throwkit::hedgehog {
namespace {

constexpr double kDeg = M_PI / 180.0;

int count(double lo, double hi, double step) {
  return static_cast<int>(std::floor((hi - lo) / step + 1e-9)) + 1;
}

// Counter-based uniform numbers: sample i, joint j -> [0, 1). Independent of thread layout.
inline std::uint64_t splitmix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}
inline double uniform01(std::uint64_t seed, std::uint64_t i, int j) {
  std::uint64_t h = splitmix(splitmix(seed * 0x100000001b3ULL + i) + static_cast<std::uint64_t>(j));
  return static_cast<double>(h >> 11) * (1.0 / 9007199254740992.0);
}

struct Layout {
  std::vector<int> sampled;
  Eigen::VectorXd fixed;  // values of every joint when not sampled
  bool equivariant = false;
};

Layout layout_of(const RobotModel& model) {
  const int n = model.dof();
  Layout L;
  L.fixed.resize(n);
  for (int j = 0; j < n; ++j) {
    double lo = model.limits.q_min[j], hi = model.limits.q_max[j];
    L.fixed[j] = (lo <= 0 && 0 <= hi) ? 0.0 : 0.5 * (lo + hi);
  }
  // Joint 1 rotates about the vertical axis through the base origin?
  const Body& b0 = model.bodies.front();
  Eigen::Vector3d a = b0.parent_to_joint.linear() * b0.axis;
  Eigen::Vector3d o = b0.parent_to_joint.translation();
  L.equivariant = a.cross(Eigen::Vector3d::UnitZ()).norm() < 1e-9 && o.head<2>().norm() < 1e-9;
  // Which joints move the tool position: a non-negligible Jacobian column at some configuration.
  RobotWorkspace ws(model);
  Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, n);
  std::vector<double> colmax(n, 0.0);
  double scale = 0;
  for (int trial = 0; trial < 16; ++trial) {
    Eigen::VectorXd q(n);
    for (int j = 0; j < n; ++j)
      q[j] = model.limits.q_min[j] +
             uniform01(977, trial, j) * (model.limits.q_max[j] - model.limits.q_min[j]);
    jacobian(model, ws, q, J);
    for (int j = 0; j < n; ++j) {
      colmax[j] = std::max(colmax[j], J.col(j).head<3>().norm());
      scale = std::max(scale, colmax[j]);
    }
  }
  for (int j = 0; j < n; ++j) {
    if (j == 0 && L.equivariant) continue;
    if (colmax[j] > 1e-9 * scale) L.sampled.push_back(j);
  }
  return L;
}

struct Best {
  double speed = -1;
  double uncapped = 0;
  std::uint64_t sample = 0;
};

}  // namespace

int HedgehogParams::nz() const { return count(z_min, z_max, z_step); }
int HedgehogParams::nphi() const { return count(phi_min, phi_max, phi_step); }
int HedgehogParams::ngamma() const { return count(gamma_min, gamma_max, gamma_step); }

void HedgehogParams::validate(const std::string& where) const {
  auto bad = [&](const std::string& key, const std::string& msg) {
    throw Error(where + ": " + key + ": " + msg);
  };
  if (samples < 1) bad("samples", "must be >= 1");
  if (!(sigma_min >= 0) || !std::isfinite(sigma_min)) bad("sigma_min", "must be finite and >= 0 (m/rad)");
  if (!(z_step > 0) || !(z_max >= z_min)) bad("z_range/z_step", "need z_min <= z_max and z_step > 0 (m)");
  if (!(phi_step > 0) || !(phi_max >= phi_min) || phi_min < -M_PI - 1e-12 || phi_max > M_PI + 1e-12)
    bad("phi_range_deg/phi_step_deg", "need -180 <= phi_min <= phi_max <= 180 and step > 0");
  if (!(gamma_step > 0) || !(gamma_max >= gamma_min) || gamma_min < -M_PI / 2 || gamma_max > M_PI / 2)
    bad("gamma_range_deg/gamma_step_deg", "need -90 <= gamma_min <= gamma_max <= 90 and step > 0");
  if (!(reach_bin > 0)) bad("reach_bin", "must be > 0 (m)");
  if (z_halfwidth > 0 && z_halfwidth > 2 * z_step)
    bad("z_bin_halfwidth", "must be <= 2 z_step (m)");
  if (threads < 0) bad("threads", "must be >= 0");
  if (static_cast<long long>(nz()) * nphi() * ngamma() > 10'000'000) bad("grid", "too many cells");
}

HedgehogParams read_hedgehog_params(const YamlReader& y) {
  HedgehogParams p;
  p.samples = y.get_int("samples", p.samples, 1, 2'000'000'000);
  p.seed = y.get_int("seed", static_cast<int>(p.seed), 0, std::numeric_limits<int>::max());
  p.sigma_min = y.get_double_in("sigma_min", p.sigma_min, 0.0, 10.0);
  if (y.has("z_range")) {
    auto r = y.get_doubles("z_range", 2);
    p.z_min = r[0], p.z_max = r[1];
  }
  p.z_step = y.get_double_in("z_step", p.z_step, 1e-4, 10.0);
  if (y.has("phi_range_deg")) {
    auto r = y.get_doubles("phi_range_deg", 2);
    p.phi_min = r[0] * kDeg, p.phi_max = r[1] * kDeg;
  }
  p.phi_step = y.get_double_in("phi_step_deg", p.phi_step / kDeg, 0.01, 360.0) * kDeg;
  if (y.has("gamma_range_deg")) {
    auto r = y.get_doubles("gamma_range_deg", 2);
    p.gamma_min = r[0] * kDeg, p.gamma_max = r[1] * kDeg;
  }
  p.gamma_step = y.get_double_in("gamma_step_deg", p.gamma_step / kDeg, 0.01, 180.0) * kDeg;
  p.z_halfwidth = y.get_double_in("z_bin_halfwidth", p.z_halfwidth, -1.0, 10.0);
  p.cartesian_cap = y.get_bool("cartesian_cap", p.cartesian_cap);
  p.reach_bin = y.get_double_in("reach_bin", p.reach_bin, 1e-3, 10.0);
  p.threads = y.get_int("threads", p.threads, 0, 256);
  p.validate(y.file());
  return p;
}

Eigen::VectorXd hedgehog_sample(const RobotModel& model, const HedgehogParams& P,
                                std::uint64_t i) {
  const Layout L = layout_of(model);
  Eigen::VectorXd q = L.fixed;
  for (int j : L.sampled)
    q[j] = model.limits.q_min[j] + uniform01(static_cast<std::uint64_t>(P.seed), i, j) *
                                       (model.limits.q_max[j] - model.limits.q_min[j]);
  return q;
}

Eigen::Vector3d cell_direction(double theta, double phi, double gamma) {
  return {std::cos(gamma) * std::cos(theta + phi), std::cos(gamma) * std::sin(theta + phi),
          std::sin(gamma)};
}

std::span<const HedgehogEntry> Hedgehog::cell(int index) const {
  if (index < 0 || index + 1 >= static_cast<int>(offsets_.size())) return {};
  return {entries_.data() + offsets_[index], entries_.data() + offsets_[index + 1]};
}

double Hedgehog::v_max(int index) const {
  auto c = cell(index);
  return c.empty() ? 0.0 : c.front().speed;
}

int Hedgehog::filled() const {
  int f = 0;
  for (size_t i = 0; i + 1 < offsets_.size(); ++i) f += offsets_[i + 1] > offsets_[i];
  return f;
}

namespace {

constexpr int kMaxReachBins = 100000;
constexpr double kMaxTableEntries = 5e7;

// What every stage of the build reads: the grid sizes, the cell directions, the joints sampled.
struct BuildGrid {
  const RobotModel& model;
  const HedgehogParams& P;
  const Layout L;
  const int n, nz, nphi, ng, ndir, ncells;
  int nreach = 0;   // reach bins up to an upper bound of the reach (sum of link offsets)
  double cap = 0;   // Cartesian speed cap (m/s; inf: none)
  double hw = 0;    // height bin half-width (m)
  Eigen::Matrix<double, 3, Eigen::Dynamic> U0;  // cell directions at azimuth 0 (3 x ndir)
  Eigen::VectorXd qdmax;

  BuildGrid(const RobotModel& m, const HedgehogParams& p)
      : model(m), P(p), L(layout_of(m)), n(m.dof()), nz(p.nz()), nphi(p.nphi()), ng(p.ngamma()),
        ndir(nphi * ng), ncells(nz * ndir) {
    double reach_bound = model.tool_offset.translation().norm();
    for (const auto& b : model.bodies) reach_bound += b.parent_to_joint.translation().norm();
    // bounded work and memory: the reach bins and the per-thread tables (kMaxTableEntries x 24 B)
    const double bins = std::ceil(reach_bound / P.reach_bin) + 1;
    if (!std::isfinite(bins) || bins > kMaxReachBins)
      throw Error("hedgehog: robot '" + m.name + "': the reach bound (sum of joint origins and tool offset) " +
                  std::to_string(reach_bound) + " m over reach_bin " + std::to_string(P.reach_bin) +
                  " m needs more than " + std::to_string(kMaxReachBins) +
                  " reach bins; check the URDF's joint origins");
    nreach = static_cast<int>(bins);
    if (static_cast<double>(ncells) * nreach > kMaxTableEntries)
      throw Error("hedgehog: " + std::to_string(ncells) + " cells x " + std::to_string(nreach) +
                  " reach bins exceed the " + std::to_string(static_cast<long long>(kMaxTableEntries)) +
                  " table entries a build may use; coarsen z_step, phi_step, gamma_step or reach_bin");
    cap = (P.cartesian_cap && model.cartesian.max_speed > 0) ? model.cartesian.max_speed
                                                             : std::numeric_limits<double>::infinity();
    U0.resize(3, ndir);
    for (int ip = 0; ip < nphi; ++ip)
      for (int ig = 0; ig < ng; ++ig) U0.col(ip * ng + ig) = cell_direction(0, P.phi_at(ip), P.gamma_at(ig));
    qdmax = model.limits.qd_max;
    hw = P.halfwidth();
  }

  // Configuration of sample i (counter-based: independent of the thread layout).
  void sample_q(std::uint64_t i, Eigen::VectorXd& q) const {
    q = L.fixed;
    for (int j : L.sampled)
      q[j] = model.limits.q_min[j] +
             uniform01(static_cast<std::uint64_t>(P.seed), i, j) * (model.limits.q_max[j] - model.limits.q_min[j]);
  }
};

// Shared by the sampling threads: the next chunk to take, and the counts for the stats.
struct SampleCounts {
  std::atomic<std::int64_t> in_range{0}, singular{0};
  std::atomic<std::uint64_t> next{0};
};

// One sampling thread: takes chunks of samples until none is left and keeps, per (height level,
// direction, reach bin), the fastest sample (ties: the lowest sample index) in its own table.
void sample_worker(const BuildGrid& g, std::vector<Best>& table, SampleCounts& counts, Progress* progress) {
  const HedgehogParams& P = g.P;
  const int n = g.n, nz = g.nz, ndir = g.ndir, nreach = g.nreach;
  const double hw = g.hw;
  const std::uint64_t N = static_cast<std::uint64_t>(P.samples);
  constexpr std::uint64_t kChunk = 4096;
  table.assign(static_cast<size_t>(g.ncells) * nreach, Best{});
  RobotWorkspace ws(g.model);
  Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, n);
  Eigen::VectorXd q(n);
  Eigen::Matrix<double, 3, Eigen::Dynamic> Jv(3, n);
  FacetSet fs;
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic> proj(FacetSet::kMaxFacets, ndir);
  std::int64_t my_in = 0, my_sing = 0;
  for (;;) {
    std::uint64_t begin = counts.next.fetch_add(kChunk);
    if (begin >= N) break;
    std::uint64_t end = std::min(N, begin + kChunk);
    for (std::uint64_t i = begin; i < end; ++i) {
      g.sample_q(i, q);
      jacobian(g.model, ws, q, J);
      const Eigen::Vector3d p = ws.tool.translation();
      if (!p.allFinite() || !J.allFinite())
        throw Error("hedgehog: robot '" + g.model.name + "': sample " + std::to_string(i) +
                    " gives a tool position or Jacobian that is not finite; check the joint limits and the URDF");
      int lo = static_cast<int>(std::ceil((p.z() - hw - P.z_min) / P.z_step - 1e-12));
      int hi = static_cast<int>(std::floor((p.z() + hw - P.z_min) / P.z_step + 1e-12));
      lo = std::max(lo, 0), hi = std::min(hi, nz - 1);
      bool any = false;
      for (int l = lo; l <= hi; ++l) any |= std::abs(p.z() - P.z_at(l)) <= hw;
      if (!any) continue;
      ++my_in;
      Jv = J.topRows<3>();
      Eigen::Matrix3d JJt = Jv * Jv.transpose();
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
      es.computeDirect(JJt, Eigen::EigenvaluesOnly);
      if (std::sqrt(std::max(0.0, es.eigenvalues()[0])) < P.sigma_min) {
        ++my_sing;
        continue;
      }
      fs.build(Jv, g.qdmax);
      const double theta = std::atan2(p.y(), p.x());
      const double reach = p.head<2>().norm();
      const int rb = std::min(nreach - 1, static_cast<int>(reach / P.reach_bin));
      // m . R_z(theta) u0 = (R_z(theta)^T m) . u0: rotate the facet normals instead.
      Eigen::Matrix3d Rz = Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      const int nf = static_cast<int>(fs.m.rows());
      auto P_ = proj.topRows(nf);
      P_.noalias() = (fs.m * Rz) * g.U0;
      for (int d = 0; d < ndir; ++d) {
        double mx = P_.col(d).cwiseAbs().maxCoeff();
        double s_unc = mx > 0 ? 1.0 / mx : 0.0;
        double s = std::min(s_unc, g.cap);
        for (int l = lo; l <= hi; ++l) {
          if (std::abs(p.z() - P.z_at(l)) > hw) continue;
          Best& b = table[(static_cast<size_t>(l) * ndir + d) * nreach + rb];
          if (s > b.speed || (s == b.speed && i < b.sample)) b = {s, s_unc, i};
        }
      }
    }
    if (progress) progress->add(end - begin);
  }
  counts.in_range += my_in;
  counts.singular += my_sing;
}

// The per-thread tables merged into the first (fastest; ties: the lowest sample index).
std::vector<Best>& merge_tables(std::vector<std::vector<Best>>& tables) {
  auto& merged = tables[0];
  for (size_t t = 1; t < tables.size(); ++t)
    for (size_t k = 0; k < merged.size(); ++k) {
      const Best& b = tables[t][k];
      Best& m = merged[k];
      if (b.speed > m.speed || (b.speed == m.speed && b.speed >= 0 && b.sample < m.sample)) m = b;
    }
  return merged;
}

// The hedgehog's cells from the merged table: per cell the Pareto set over (speed, reach) of its
// reach bins' samples, fastest first, with their configurations.
struct Cells {
  std::vector<std::uint32_t> offsets;  // cells + 1
  std::vector<HedgehogEntry> entries;
  std::vector<double> qs;              // n per entry
};
Cells pareto_cells(const BuildGrid& g, const std::vector<Best>& merged) {
  const int n = g.n, nreach = g.nreach;
  Cells out;
  out.offsets.assign(g.ncells + 1, 0);
  RobotWorkspace ws(g.model);
  Eigen::VectorXd q(n);
  std::vector<HedgehogEntry> cand;
  for (int c = 0; c < g.ncells; ++c) {
    cand.clear();
    for (int r = 0; r < nreach; ++r) {
      const Best& b = merged[static_cast<size_t>(c) * nreach + r];
      if (b.speed < 0) continue;
      g.sample_q(b.sample, q);
      const Eigen::Vector3d p = forward_kinematics(g.model, ws, q).translation();
      HedgehogEntry e;
      e.speed = b.speed;
      e.uncapped = b.uncapped;
      e.reach = p.head<2>().norm();
      e.height = p.z();
      e.azimuth = std::atan2(p.y(), p.x());
      e.q_index = static_cast<std::uint32_t>(b.sample & 0xffffffffu);  // temporarily: sample
      cand.push_back(e);
    }
    // Pareto filter over (speed, reach): drop an entry if another is at least as fast and
    // reaches at least as far (strictly better in one).
    std::vector<HedgehogEntry> keep;
    for (size_t a = 0; a < cand.size(); ++a) {
      bool dominated = false;
      for (size_t b = 0; b < cand.size() && !dominated; ++b) {
        if (a == b) continue;
        dominated = cand[b].speed >= cand[a].speed && cand[b].reach >= cand[a].reach &&
                    (cand[b].speed > cand[a].speed || cand[b].reach > cand[a].reach);
      }
      if (!dominated) keep.push_back(cand[a]);
    }
    std::sort(keep.begin(), keep.end(), [](const HedgehogEntry& x, const HedgehogEntry& y) {
      return x.speed > y.speed || (x.speed == y.speed && x.reach > y.reach);
    });
    for (auto& e : keep) {
      std::uint64_t sample = e.q_index;
      g.sample_q(sample, q);
      e.q_index = static_cast<std::uint32_t>(out.qs.size() / n);
      out.qs.insert(out.qs.end(), q.data(), q.data() + n);
      out.entries.push_back(e);
    }
    out.offsets[c + 1] = static_cast<std::uint32_t>(out.entries.size());
  }
  return out;
}

}  // namespace

std::shared_ptr<Hedgehog> Hedgehog::build(const RobotModel& model, const HedgehogParams& P,
                                          Progress* progress) {
  P.validate("hedgehog parameters");
  const auto t0 = std::chrono::steady_clock::now();
  const int n = model.dof();
  if (n > kMaxGenerators) throw Error("hedgehog: robot '" + model.name + "' has too many joints");
  const BuildGrid g(model, P);

  int nthreads = P.threads > 0 ? P.threads : static_cast<int>(std::thread::hardware_concurrency());
  nthreads = std::max(1, std::min(nthreads, 64));
  std::vector<std::vector<Best>> tables(nthreads);
  SampleCounts counts;
  // A failing thread records its exception and stops the others (no chunk left); the first is
  // rethrown here once every thread has joined.
  std::vector<std::exception_ptr> failures(static_cast<size_t>(nthreads));
  auto work = [&](int t) {
    try {
      sample_worker(g, tables[static_cast<size_t>(t)], counts, progress);
    } catch (...) {
      failures[static_cast<size_t>(t)] = std::current_exception();
      counts.next.store(std::numeric_limits<std::uint64_t>::max() / 2);
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < nthreads; ++t) pool.emplace_back(work, t);
  work(0);
  for (auto& th : pool) th.join();
  for (const auto& f : failures)
    if (f) std::rethrow_exception(f);
  if (progress) progress->finish();

  Cells cells = pareto_cells(g, merge_tables(tables));
  auto hh = std::make_shared<Hedgehog>();
  hh->params_ = P;
  hh->dof_ = n;
  hh->sampled_ = g.L.sampled;
  hh->joint1_equivariant_ = g.L.equivariant;
  hh->offsets_ = std::move(cells.offsets);
  hh->entries_ = std::move(cells.entries);
  hh->qs_ = std::move(cells.qs);
  hh->stats_.samples = P.samples;
  hh->stats_.in_range = counts.in_range;
  hh->stats_.singular = counts.singular;
  hh->stats_.cells = g.ncells;
  hh->stats_.filled = hh->filled();
  hh->stats_.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return hh;
}

// ---- serialisation and cache -----------------------------------------------------------------

std::vector<char> Hedgehog::serialize() const {
  ByteWriter w;
  w.put(params_);  // plain data (no pointers)
  w.put(static_cast<std::int32_t>(dof_));
  w.put(static_cast<std::uint8_t>(joint1_equivariant_));
  w.put(static_cast<std::uint32_t>(sampled_.size()));
  for (int j : sampled_) w.put(static_cast<std::int32_t>(j));
  w.put(static_cast<std::uint64_t>(offsets_.size()));
  w.put_bytes(offsets_.data(), offsets_.size() * sizeof(std::uint32_t));
  w.put(static_cast<std::uint64_t>(entries_.size()));
  w.put_bytes(entries_.data(), entries_.size() * sizeof(HedgehogEntry));
  w.put(static_cast<std::uint64_t>(qs_.size()));
  w.put_bytes(qs_.data(), qs_.size() * sizeof(double));
  w.put(stats_.samples), w.put(stats_.in_range), w.put(stats_.singular), w.put(stats_.seconds);
  return std::move(w.buf);
}

std::shared_ptr<Hedgehog> Hedgehog::deserialize(const std::vector<char>& payload) {
  ByteReader r(payload);
  auto hh = std::make_shared<Hedgehog>();
  hh->params_ = r.get<HedgehogParams>();
  hh->dof_ = r.get<std::int32_t>();
  hh->joint1_equivariant_ = r.get<std::uint8_t>() != 0;
  std::uint32_t ns = r.get<std::uint32_t>();
  if (ns > 64 || hh->dof_ < 1 || hh->dof_ > kMaxGenerators) throw Error("hedgehog payload: bad header");
  for (std::uint32_t k = 0; k < ns; ++k) hh->sampled_.push_back(r.get<std::int32_t>());
  hh->params_.validate("hedgehog payload");
  std::uint64_t no = r.get<std::uint64_t>();
  if (no != static_cast<std::uint64_t>(hh->params_.cells()) + 1) throw Error("hedgehog payload: bad cell count");
  hh->offsets_.resize(no);
  r.get_bytes(hh->offsets_.data(), no * sizeof(std::uint32_t));
  std::uint64_t ne = r.get<std::uint64_t>();
  if (ne > payload.size()) throw Error("hedgehog payload: bad entry count");
  hh->entries_.resize(ne);
  r.get_bytes(hh->entries_.data(), ne * sizeof(HedgehogEntry));
  std::uint64_t nq = r.get<std::uint64_t>();
  if (nq != ne * hh->dof_) throw Error("hedgehog payload: bad configuration count");
  hh->qs_.resize(nq);
  r.get_bytes(hh->qs_.data(), nq * sizeof(double));
  hh->stats_.samples = r.get<std::int64_t>();
  hh->stats_.in_range = r.get<std::int64_t>();
  hh->stats_.singular = r.get<std::int64_t>();
  hh->stats_.seconds = r.get<double>();
  if (!r.at_end()) throw Error("hedgehog payload: trailing bytes");
  for (size_t c = 0; c + 1 < no; ++c)
    if (hh->offsets_[c] > hh->offsets_[c + 1] || hh->offsets_[c + 1] > ne)
      throw Error("hedgehog payload: bad offsets");
  for (const auto& e : hh->entries_) {
    if (static_cast<std::uint64_t>(e.q_index) >= ne) throw Error("hedgehog payload: bad q index");
    // contents, not only the checksum: a NaN or negative speed would change every proposal
    if (!(std::isfinite(e.speed) && e.speed >= 0 && std::isfinite(e.uncapped) && e.uncapped >= e.speed * (1 - 1e-12) &&
          std::isfinite(e.reach) && e.reach >= 0 && std::isfinite(e.height) && std::isfinite(e.azimuth)))
      throw Error("hedgehog payload: an entry is not finite or out of range");
  }
  for (double q : hh->qs_)
    if (!std::isfinite(q)) throw Error("hedgehog payload: a configuration is not finite");
  hh->stats_.cells = hh->params_.cells();
  hh->stats_.filled = hh->filled();
  return hh;
}

std::string hedgehog_cache_key(const RobotModel& model, const HedgehogParams& P) {
  Hasher h;
  h.add(std::string("hedgehog")).add(static_cast<std::int64_t>(kHedgehogFormatVersion));
  h.add(static_cast<std::int64_t>(model.dof()));
  auto add_iso = [&](const Eigen::Isometry3d& T) { h.add(T.matrix().data(), 16 * sizeof(double)); };
  for (const auto& b : model.bodies) {
    add_iso(b.parent_to_joint);
    h.add(b.axis.data(), 3 * sizeof(double));
  }
  add_iso(model.tool_offset);
  h.add(model.limits.q_min.data(), model.dof() * sizeof(double));
  h.add(model.limits.q_max.data(), model.dof() * sizeof(double));
  h.add(model.limits.qd_max.data(), model.dof() * sizeof(double));
  h.add(P.cartesian_cap ? model.cartesian.max_speed : -1.0);
  h.add(static_cast<std::int64_t>(P.samples)).add(P.seed).add(P.sigma_min);
  h.add(P.z_min).add(P.z_max).add(P.z_step).add(P.phi_min).add(P.phi_max).add(P.phi_step);
  h.add(P.gamma_min).add(P.gamma_max).add(P.gamma_step).add(P.halfwidth()).add(P.reach_bin);
  h.add(static_cast<std::int64_t>(P.cartesian_cap));
  return h.hex();
}

std::shared_ptr<const Hedgehog> build_or_load_hedgehog(const RobotModel& model,
                                                       const HedgehogParams& params,
                                                       const std::string& cache_dir,
                                                       bool progress) {
  const std::string key = hedgehog_cache_key(model, params);
  std::string path;
  if (!cache_dir.empty()) {
    path = cache_path(cache_dir, "hedgehog", key);
    CacheRead rd = cache_read(path, "hedgehog", kHedgehogFormatVersion, key);
    if (rd.hit) {
      try {
        auto hh = Hedgehog::deserialize(rd.payload);
        if (hh->dof() == model.dof()) {
          hh->mutable_stats().from_cache = true;
          hh->mutable_stats().cache_key = key;
          return hh;
        }
        std::cerr << "throwkit: warning: hedgehog cache " << path << " has the wrong robot; rebuilding\n";
      } catch (const Error& e) {
        std::cerr << "throwkit: warning: hedgehog cache " << path << " unreadable (" << e.what()
                  << "); rebuilding\n";
      }
    } else if (rd.reason != "missing") {
      std::cerr << "throwkit: warning: hedgehog cache " << path << ": " << rd.reason << "; rebuilding\n";
    }
  }
  Progress bar("velocity hedgehog", static_cast<std::size_t>(params.samples), progress);
  auto hh = Hedgehog::build(model, params, &bar);
  hh->mutable_stats().cache_key = key;
  if (!path.empty()) {
    // a cache that cannot be written (read-only folder, disk full, a directory in the way) costs
    // the next run a rebuild, not this one its plan: warn and keep the hedgehog in memory
    try {
      cache_write(path, "hedgehog", kHedgehogFormatVersion, key, hh->serialize());
    } catch (const Error& e) {
      std::cerr << "throwkit: warning: could not cache the hedgehog: " << e.what() << "\n";
    }
  }
  return hh;
}

std::vector<double> read_npy_f64(const std::string& file, std::vector<std::size_t>& shape) {
  const std::string all = read_input_file(file, kMaxTableBytes, ".npy");
  std::size_t pos = 0;
  auto take = [&](std::size_t n, const char* what) {
    if (all.size() - pos < n) throw Error(file + ": truncated .npy " + what);
    const char* p = all.data() + pos;
    pos += n;
    return p;
  };
  const char* magic = take(8, "header");
  if (std::memcmp(magic, "\x93NUMPY", 6) != 0) throw Error(file + ": not a .npy file (bad magic)");
  std::uint32_t hlen = 0;
  if (magic[6] == 1) {
    const auto* b = reinterpret_cast<const unsigned char*>(take(2, "header"));
    hlen = b[0] | (b[1] << 8);
  } else {
    const auto* b = reinterpret_cast<const unsigned char*>(take(4, "header"));
    hlen = b[0] | (b[1] << 8) | (b[2] << 16) | (static_cast<std::uint32_t>(b[3]) << 24);
  }
  const std::string header(take(hlen, "header"), hlen);
  if (header.find("'descr': '<f8'") == std::string::npos)
    throw Error(file + ": only little-endian float64 ('<f8') .npy files are supported");
  if (header.find("'fortran_order': False") == std::string::npos)
    throw Error(file + ": Fortran-order .npy files are not supported");
  auto a = header.find("'shape': (");
  auto b = a == std::string::npos ? a : header.find(')', a);
  if (a == std::string::npos || b == std::string::npos) throw Error(file + ": no shape in .npy header");
  std::string dims = header.substr(a + 10, b - a - 10);
  shape.clear();
  // the shape must describe exactly the data the file holds (no allocation from the header alone)
  const std::size_t values = (all.size() - pos) / sizeof(double);
  std::size_t total = 1, at = 0;
  while (at < dims.size()) {
    while (at < dims.size() && (dims[at] == ' ' || dims[at] == ',')) ++at;
    if (at >= dims.size()) break;
    std::size_t used = 0, d = 0;
    try {
      d = std::stoull(dims.substr(at), &used);
    } catch (const std::exception&) {
      throw Error(file + ": bad shape in .npy header: " + quote_for_message(dims));
    }
    if (d != 0 && total > values / d) throw Error(file + ": .npy shape " + quote_for_message(dims) + " exceeds the data");
    shape.push_back(d);
    total *= d;
    at += used;
  }
  if (total > values) throw Error(file + ": truncated .npy data");
  std::vector<double> data(total);
  std::memcpy(data.data(), all.data() + pos, total * sizeof(double));
  return data;
}

}  // namespace throwkit::hedgehog
