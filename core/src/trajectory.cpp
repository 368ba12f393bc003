// Trajectory sampling, TrajectoryBuilder, the TrajectoryGenerator input checks, and kinematic
// limits from a model.
#include "throwkit/trajectory.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

#include "throwkit/dof.hpp"
#include "throwkit/error.hpp"
#include "throwkit/robot_model.hpp"

namespace throwkit {

namespace {

/// Index of the segment of `segs` containing t (segments contiguous from 0); -1 if empty.
int find_segment(const std::vector<JerkSegment>& segs, double t) {
  if (segs.empty()) return -1;
  // binary search on t0
  auto it = std::upper_bound(segs.begin(), segs.end(), t,
                             [](double tt, const JerkSegment& s) { return tt < s.t0; });
  int k = static_cast<int>(it - segs.begin()) - 1;
  return std::max(k, 0);
}

inline void eval(const JerkSegment& s, double tau, double& p, double& v, double& a, double& j) {
  p = s.p0 + tau * (s.v0 + tau * (0.5 * s.a0 + tau * s.j / 6.0));
  v = s.v0 + tau * (s.a0 + 0.5 * s.j * tau);
  a = s.a0 + s.j * tau;
  j = s.j;
}

std::string num(double v) {
  std::ostringstream o;
  o.precision(10);
  o << v;
  return o.str();
}

}  // namespace

void Trajectory::sample(double t, Eigen::Ref<Eigen::VectorXd> q, Eigen::Ref<Eigen::VectorXd> qd,
                        Eigen::Ref<Eigen::VectorXd> qdd, Eigen::Ref<Eigen::VectorXd> jerk) const {
  const double tc = std::clamp(t, 0.0, duration_);
  for (int i = 0; i < dofs(); ++i) {
    const auto& segs = dofs_[i];
    const int k = find_segment(segs, tc);
    if (k < 0) {
      q[i] = qd[i] = qdd[i] = jerk[i] = 0;
      continue;
    }
    const JerkSegment& s = segs[k];
    const double tau = std::clamp(tc - s.t0, 0.0, s.duration);
    double p, v, a, j;
    eval(s, tau, p, v, a, j);
    if (tc > s.t0 + s.duration) j = 0;  // past the last segment: its end state is held
    q[i] = p;
    qd[i] = v;
    qdd[i] = a;
    jerk[i] = (t > duration_ || t < 0) ? 0.0 : j;
  }
}

void Trajectory::sample(double t, Eigen::Ref<Eigen::VectorXd> q, Eigen::Ref<Eigen::VectorXd> qd,
                        Eigen::Ref<Eigen::VectorXd> qdd) const {
  // Fixed-size scratch for the jerk so that sampling stays allocation-free.
  if (dofs() > kMaxDofs)
    throw Error("Trajectory::sample: " + std::to_string(dofs()) + " DoFs, more than kMaxDofs = " +
                std::to_string(kMaxDofs) + " (throwkit/dof.hpp)");
  Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxDofs, 1> j(dofs());
  sample(t, q, qd, qdd, j);
}

void Trajectory::sample_hinted(double t, Eigen::Ref<Eigen::VectorXd> q, Eigen::Ref<Eigen::VectorXd> qd,
                               Eigen::Ref<Eigen::VectorXd> qdd, int* hint) const {
  const double tc = std::clamp(t, 0.0, duration_);
  for (int i = 0; i < dofs(); ++i) {
    const auto& segs = dofs_[i];
    if (segs.empty()) {
      q[i] = qd[i] = qdd[i] = 0;
      continue;
    }
    int k = std::clamp(hint[i], 0, static_cast<int>(segs.size()) - 1);
    if (segs[k].t0 > tc) {
      k = find_segment(segs, tc);
    } else {
      // the last segment whose t0 <= tc, as find_segment's upper_bound gives
      while (k + 1 < static_cast<int>(segs.size()) && !(tc < segs[k + 1].t0)) ++k;
    }
    hint[i] = k;
    const JerkSegment& s = segs[k];
    const double tau = std::clamp(tc - s.t0, 0.0, s.duration);
    double p, v, a, j;
    eval(s, tau, p, v, a, j);
    q[i] = p;
    qd[i] = v;
    qdd[i] = a;
  }
}

JointState Trajectory::state_at(double t) const {
  JointState s = JointState::zeros(dofs());
  sample(t, s.q, s.qd, s.qdd);
  return s;
}

void Trajectory::append_trajectory(const Trajectory& tail) {
  if (dofs() == 0) {
    *this = tail;
    return;
  }
  if (tail.dofs() != dofs())
    throw Error("Trajectory::append_trajectory: tail has " + std::to_string(tail.dofs()) +
                " DoFs, this trajectory " + std::to_string(dofs()));
  const double off = duration_;
  for (int i = 0; i < dofs(); ++i)
    for (JerkSegment s : tail.dofs_[i]) {
      s.t0 += off;
      dofs_[i].push_back(s);
    }
  duration_ = off + tail.duration_;
}

TrajectoryBuilder::TrajectoryBuilder(int dofs) {
  if (dofs < 0 || dofs > kMaxDofs)
    throw Error("TrajectoryBuilder: " + std::to_string(dofs) + " DoFs; a trajectory has 0 to " +
                std::to_string(kMaxDofs) + " (kMaxDofs, throwkit/dof.hpp)");
  dofs_.assign(static_cast<size_t>(dofs), {});
}

TrajectoryBuilder::TrajectoryBuilder(Trajectory head)
    : dofs_(std::move(head.dofs_)), target_time_(head.target_time_), duration_(head.duration_) {
  if (dofs() > kMaxDofs)
    throw Error("TrajectoryBuilder: the trajectory to continue has " + std::to_string(dofs()) +
                " DoFs, more than kMaxDofs = " + std::to_string(kMaxDofs));
}

TrajectoryBuilder& TrajectoryBuilder::append(int dof, const JerkSegment& s) {
  if (dof < 0 || dof >= dofs())
    throw Error("TrajectoryBuilder::append: DoF " + std::to_string(dof) + " of a " +
                std::to_string(dofs()) + "-DoF trajectory");
  dofs_[static_cast<size_t>(dof)].push_back(s);
  return *this;
}

TrajectoryBuilder& TrajectoryBuilder::append_tail(const Trajectory& tail) {
  if (tail.dofs() != dofs())
    throw Error("TrajectoryBuilder::append_tail: tail has " + std::to_string(tail.dofs()) +
                " DoFs, this trajectory " + std::to_string(dofs()));
  const double off = duration_;
  for (int i = 0; i < dofs(); ++i)
    for (JerkSegment s : tail.segments(i)) {
      s.t0 += off;
      dofs_[static_cast<size_t>(i)].push_back(s);
    }
  duration_ = off + tail.duration();
  return *this;
}

TrajectoryBuilder& TrajectoryBuilder::set_times(double target_time, double duration) {
  target_time_ = target_time;
  duration_ = duration;
  return *this;
}

Trajectory TrajectoryBuilder::build() {
  // messages are built only on failure (this runs for every generated trajectory)
  auto fail = [](const std::string& what) { throw Error("TrajectoryBuilder::build: " + what); };
  auto dof = [](int i) { return "DoF " + std::to_string(i); };
  auto seg = [&](int i, size_t k) { return dof(i) + " segment " + std::to_string(k); };
  if (!std::isfinite(duration_) || duration_ < 0)
    fail("duration " + num(duration_) + " s must be finite and >= 0");
  if (!std::isfinite(target_time_) || target_time_ < 0 || target_time_ > duration_)
    fail("target time " + num(target_time_) + " s must lie in [0, duration = " + num(duration_) + " s]");
  const double tol = kTimeTolerance * (1 + duration_);
  for (int i = 0; i < dofs(); ++i) {
    const auto& segs = dofs_[static_cast<size_t>(i)];
    if (segs.empty()) {
      if (duration_ > tol) fail(dof(i) + " has no segments but the duration is " + num(duration_) + " s");
      continue;
    }
    double t_end = 0;
    for (size_t k = 0; k < segs.size(); ++k) {
      const JerkSegment& s = segs[k];
      if (!(std::isfinite(s.t0) && std::isfinite(s.duration) && std::isfinite(s.p0) &&
            std::isfinite(s.v0) && std::isfinite(s.a0) && std::isfinite(s.j)))
        fail(seg(i, k) + " has a value that is not finite (t0 " + num(s.t0) + ", duration " +
             num(s.duration) + ", p0 " + num(s.p0) + ", v0 " + num(s.v0) + ", a0 " + num(s.a0) +
             ", j " + num(s.j) + ")");
      if (s.duration < 0) fail(seg(i, k) + " has a negative duration " + num(s.duration) + " s");
      if (std::abs(s.t0 - t_end) > tol)
        fail(seg(i, k) + " starts at t = " + num(s.t0) + " s, not where the previous one ends (" +
             num(t_end) + " s)");
      t_end = s.t0 + s.duration;
    }
    if (std::abs(t_end - duration_) > tol)
      fail(dof(i) + " ends at t = " + num(t_end) + " s, not at the duration " + num(duration_) + " s");
  }
  Trajectory t(std::move(dofs_), target_time_, duration_);
  dofs_.clear();
  target_time_ = duration_ = 0;
  return t;
}

std::string_view to_string(TrajectoryStatus s) {
  switch (s) {
    case TrajectoryStatus::ok: return "ok";
    case TrajectoryStatus::no_profile: return "no_profile";
    case TrajectoryStatus::position_limits: return "position_limits";
    case TrajectoryStatus::dynamic_limits: return "dynamic_limits";
    case TrajectoryStatus::solver_failed: return "solver_failed";
  }
  return "unknown";
}

TrajectoryResult TrajectoryGenerator::generate(const TrajectoryRequest& request,
                                               const KinematicLimits& limits) const {
  const int n = limits.dofs();
  // error-message prefixes are built only when an error is thrown (this runs for every trajectory)
  auto who = [&] { return "trajectory generator '" + alias() + "': "; };
  auto size_check = [&](const Eigen::VectorXd& v, const std::string& what) {
    if (v.size() != n)
      throw Error(who() + what + " has " + std::to_string(v.size()) + " entries, the limits have " +
                  std::to_string(n) + " DoFs");
  };
  if (n == 0) throw Error(who() + "limits have no DoFs (limits.qd_max is empty)");
  size_check(limits.qdd_max, "limits.qdd_max");
  size_check(limits.qddd_max, "limits.qddd_max");
  const bool have_pos = limits.q_min.size() > 0 || limits.q_max.size() > 0;
  if (have_pos) {
    size_check(limits.q_min, "limits.q_min");
    size_check(limits.q_max, "limits.q_max");
  }
  const JointState* states[2] = {&request.start, &request.target};
  const char* names[2] = {"start", "target"};
  for (int s = 0; s < 2; ++s) {
    size_check(states[s]->q, std::string(names[s]) + ".q");
    size_check(states[s]->qd, std::string(names[s]) + ".qd");
    size_check(states[s]->qdd, std::string(names[s]) + ".qdd");
  }
  for (int i = 0; i < n; ++i) {
    auto d = [i] { return "DoF " + std::to_string(i); };
    const double lv[3] = {limits.qd_max[i], limits.qdd_max[i], limits.qddd_max[i]};
    const char* ln[3] = {"velocity", "acceleration", "jerk"};
    for (int k = 0; k < 3; ++k)
      if (!(std::isfinite(lv[k]) && lv[k] > 0))
        throw Error(who() + d() + ": " + ln[k] + " limit " + num(lv[k]) +
                    " must be finite and > 0 (check the robot's limits YAML)");
    if (have_pos && !(limits.q_min[i] <= limits.q_max[i]))  // NaN fails too; +-inf allowed
      throw Error(who() + d() + ": position limits [" + num(limits.q_min[i]) + ", " +
                  num(limits.q_max[i]) + "] are not an interval");
    for (int s = 0; s < 2; ++s) {
      const JointState& st = *states[s];
      const double vals[3] = {st.q[i], st.qd[i], st.qdd[i]};
      const char* vn[3] = {"position", "velocity", "acceleration"};
      for (int k = 0; k < 3; ++k)
        if (!std::isfinite(vals[k]))
          throw Error(who() + names[s] + " " + vn[k] + " of " + d() + " is " + num(vals[k]) +
                      " (must be finite)");
      const double tol = 1e-12;
      if (std::abs(st.qd[i]) > lv[0] * (1 + tol))
        throw Error(who() + names[s] + " velocity of " + d() + " is " + num(st.qd[i]) +
                    ", outside the limit +-" + num(lv[0]) + " (states outside the limits are not supported)");
      if (std::abs(st.qdd[i]) > lv[1] * (1 + tol))
        throw Error(who() + names[s] + " acceleration of " + d() + " is " + num(st.qdd[i]) +
                    ", outside the limit +-" + num(lv[1]) + " (states outside the limits are not supported)");
      if (have_pos && (st.q[i] < limits.q_min[i] - tol || st.q[i] > limits.q_max[i] + tol))
        throw Error(who() + names[s] + " position of " + d() + " is " + num(st.q[i]) +
                    ", outside the position limits [" + num(limits.q_min[i]) + ", " +
                    num(limits.q_max[i]) + "]");
    }
  }
  const auto t0 = std::chrono::steady_clock::now();
  TrajectoryResult r = do_generate(request, limits);
  const auto t1 = std::chrono::steady_clock::now();
  if (r.compute_seconds == 0) r.compute_seconds = std::chrono::duration<double>(t1 - t0).count();
  // The result's contract, for every plugin (callers decide on status): ok exactly when the
  // status is ok, and a failing DoF that exists.
  if (r.ok != (r.status == TrajectoryStatus::ok))
    throw Error(who() + "returned ok = " + (r.ok ? "true" : "false") +
                " with a status that says otherwise; a generator must set ok == (status == ok)");
  if (r.failing_dof < -1 || r.failing_dof >= n)
    throw Error(who() + "returned failing_dof " + std::to_string(r.failing_dof) + " for " + std::to_string(n) +
                " DoFs (expected -1 or 0.." + std::to_string(n - 1) + ")");
  return r;
}

KinematicLimits kinematic_limits(const RobotModel& model) {
  const int na = model.dof(), n = model.total_dof();
  const JointLimits& L = model.limits;
  KinematicLimits k;
  k.q_min.resize(n);
  k.q_max.resize(n);
  k.qd_max.resize(n);
  k.qdd_max.resize(n);
  k.qddd_max.resize(n);
  auto take = [&](const Eigen::VectorXd& v, const char* what) {
    if (v.size() != na)
      throw Error("robot '" + model.name + "' (" + model.limits_file + "): " + what + " has " +
                  std::to_string(v.size()) + " entries for " + std::to_string(na) + " joints");
    return v;
  };
  k.q_min.head(na) = take(L.q_min, "q_min");
  k.q_max.head(na) = take(L.q_max, "q_max");
  k.qd_max.head(na) = take(L.qd_max, "velocity limits");
  k.qdd_max.head(na) = take(L.qdd_max, "acceleration limits");
  k.qddd_max.head(na) = take(L.qddd_max, "jerk limits");
  if (model.base.present) {
    const double inf = std::numeric_limits<double>::infinity();
    for (int a = 0; a < 2; ++a) {
      // The planar base has no position limits of its own: the workspace bounds it.
      k.q_min[na + a] = -inf;
      k.q_max[na + a] = inf;
      k.qd_max[na + a] = model.base.max_velocity[a];
      k.qdd_max[na + a] = model.base.max_acceleration[a];
      k.qddd_max[na + a] = model.base.max_jerk[a];
    }
  }
  return k;
}

}  // namespace throwkit
