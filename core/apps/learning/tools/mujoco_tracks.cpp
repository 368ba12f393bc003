// SYNTHETIC tracks from MuJoCo's fluid model (mujoco_tracks.hpp).
#include "mujoco_tracks.hpp"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <random>
#include <sstream>

#include "throwkit/error.hpp"

namespace throwkit::learning {

namespace {

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

// MuJoCo steps per tracker sample: the time step divides the sample interval, at most 0.5 ms.
int substeps(double dt) { return std::max(1, int(std::ceil(dt / 0.0005 - 1e-9))); }

std::string model_xml(const MujocoTrackOptions& o, double dt) {
  if (!(o.mass > 0) || !(o.diameter > 0) || !(o.drag_coefficient >= 0) || !(o.air_density > 0) || !(o.rate > 0))
    throw Error("make-tracks: mass, diameter, air density and rate must be > 0 and the drag coefficient >= 0");
  std::ostringstream x;
  x.precision(17);
  // fluidcoef: blunt drag, slender drag, angular drag, Kutta lift, Magnus lift (MuJoCo "Fluid
  // forces", ellipsoid model); blunt = C_d / 2 for a sphere (header).
  x << "<mujoco model=\"tracks\">\n"
    << "  <option timestep=\"" << dt / substeps(dt) << "\" integrator=\"RK4\" density=\"" << o.air_density << "\" viscosity=\"0\" wind=\""
    << o.wind.x() << " " << o.wind.y() << " 0\" gravity=\"0 0 " << -o.gravity << "\"/>\n"
    << "  <worldbody>\n    <body name=\"ball\" pos=\"0 0 1\">\n      <freejoint/>\n"
    << "      <geom type=\"sphere\" size=\"" << 0.5 * o.diameter << "\" mass=\"" << o.mass
    << "\" contype=\"0\" conaffinity=\"0\" fluidshape=\"ellipsoid\" fluidcoef=\"" << 0.5 * o.drag_coefficient
    << " 0 0 0 0\"/>\n    </body>\n  </worldbody>\n</mujoco>\n";
  return x.str();
}

ModelPtr compile(const std::string& xml) {
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const char* name = "tracks.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), name, int(xml.size())) != 0) throw Error("make-tracks: MuJoCo VFS full");
  const int idx = mj_findFileVFS(vfs.get(), name);
  std::memcpy(vfs->filedata[idx], xml.data(), xml.size());
  char err[1000] = "";
  ModelPtr m(mj_loadXML(name, vfs.get(), err, sizeof(err)));
  mj_deleteVFS(vfs.get());
  if (!m) throw Error(std::string("make-tracks: MuJoCo could not compile the track model: ") + err);
  return m;
}

// Runs one flight; calls sample(t, p) at multiples of dt until it returns false or t_max.
template <typename F>
void fly(const mjModel* m, const Eigen::Vector3d& p0, const Eigen::Vector3d& v0, double dt, double t_max, F sample) {
  DataPtr d(mj_makeData(m));
  for (int i = 0; i < 3; ++i) {
    d->qpos[i] = p0[i];
    d->qvel[i] = v0[i];
  }
  d->qpos[3] = 1;  // identity orientation, no spin
  mj_forward(m, d.get());
  const int n = substeps(dt);
  for (int k = 0; k * dt <= t_max; ++k) {
    if (k > 0)
      for (int i = 0; i < n; ++i) mj_step(m, d.get());
    if (!sample(k * dt, Eigen::Vector3d(d->qpos[0], d->qpos[1], d->qpos[2]))) return;
  }
}

}  // namespace

std::vector<Eigen::Vector3d> mujoco_flight(const MujocoTrackOptions& o, const Eigen::Vector3d& p0, const Eigen::Vector3d& v0,
                                           double dt, int steps, double stop_below) {
  const ModelPtr m = compile(model_xml(o, dt));
  std::vector<Eigen::Vector3d> out;
  fly(m.get(), p0, v0, dt, dt * (steps - 1) + 1e-9, [&](double, const Eigen::Vector3d& p) {
    out.push_back(p);
    return p.z() >= stop_below;
  });
  return out;
}

std::vector<Track> simulate_tracks_mujoco(const MujocoTrackOptions& o) {
  const ModelPtr m = compile(model_xml(o, 1.0 / o.rate));
  std::mt19937 rng(o.seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  std::normal_distribution<double> N(0.0, 1.0);
  const double pi = std::acos(-1.0);
  std::vector<Track> tracks;
  for (int i = 0; i < o.throws; ++i) {
    // Release near a Panda's workspace (D4.5 ranges: pitch 20-70 deg, yaw -90..90 deg).
    const Eigen::Vector3d p0(0.3 + 0.3 * U(rng), -0.2 + 0.4 * U(rng), 0.6 + 0.4 * U(rng));
    const double speed = o.speed_min + (o.speed_max - o.speed_min) * U(rng);
    const double pitch = (20 + 50 * U(rng)) * pi / 180, yaw = (-90 + 180 * U(rng)) * pi / 180;
    const Eigen::Vector3d v0 = speed * Eigen::Vector3d(std::cos(pitch) * std::cos(yaw), std::cos(pitch) * std::sin(yaw), std::sin(pitch));
    char id[16];
    std::snprintf(id, sizeof id, "T%02d", i + 1);
    Track tr{id, {}, {}, {}, 0};
    fly(m.get(), p0, v0, 1.0 / o.rate, 10.0, [&](double t, const Eigen::Vector3d& p) {
      if (p.z() < o.landing_height) return false;
      tr.t.push_back(t);
      tr.p.push_back(p);
      return true;
    });
    for (size_t j = 0; j < tr.p.size(); ++j) {
      Eigen::Vector3d& p = tr.p[j];
      p += o.noise * Eigen::Vector3d(N(rng), N(rng), N(rng));
      // (the last sample, the observed landing point, is kept free of gross errors)
      if (U(rng) < o.outlier_fraction && j + 1 < tr.p.size()) {  // a marker swap: 5-20 cm off in a random direction
        const Eigen::Vector3d dir = Eigen::Vector3d(N(rng), N(rng), N(rng)).normalized();
        p += (0.05 + 0.15 * U(rng)) * dir;
      }
    }
    tracks.push_back(std::move(tr));
  }
  return tracks;
}

}  // namespace throwkit::learning
