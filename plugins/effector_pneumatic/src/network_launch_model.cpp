// The pneumatic launch network evaluated in plain Eigen (see
// throwkit_pneumatic/network_launch_model.hpp).
#include "throwkit_pneumatic/network_launch_model.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <sstream>

#include "throwkit/error.hpp"
#include "throwkit/yaml_reader.hpp"

namespace throwkit {

NetworkLaunchModel NetworkLaunchModel::load(const std::string& path) {
  const std::string fix = "; write it with `throwkit fit-launch --log LOG --network --save-network DIR`";
  if (!std::filesystem::is_regular_file(path)) throw Error("launch network " + path + ": no such file" + fix);
  YamlReader r = [&] {
    try {
      return YamlReader::load_file(path);
    } catch (const Error& e) {
      throw Error(std::string(e.what()) + fix);
    }
  }();
  if (!r.node().IsMap() || !r.has("throwkit_launch_network"))
    throw Error("launch network " + path + ": not a throwkit launch-network weights file (no throwkit_launch_network key;"
                " the OpenCV .yml model is not read here, use the .weights.yaml beside it)" + fix);
  if (r.get_int("throwkit_launch_network", 0, 0, 1000) != 1)
    r.fail("throwkit_launch_network", "format version is not 1 (this throwkit reads version 1)");
  NetworkLaunchModel m;
  m.file_ = path;
  m.object_ = r.get_string("object");
  m.target_ = r.get_string("target");
  if (m.target_ != "exit_speed" && m.target_ != "distance") r.fail("target", "'" + m.target_ + "' is not exit_speed or distance");
  const auto inputs = r.get_strings("inputs");
  if (inputs != std::vector<std::string>{"pressure_bar", "valve_ms", "tool_height", "tool_pitch_deg"})
    r.fail("inputs", "must be [pressure_bar, valve_ms, tool_height, tool_pitch_deg]");
  const YamlReader act = r.child("activation");
  if (act.get_string("function") != "sigmoid_sym") act.fail("function", "only sigmoid_sym is supported");
  m.alpha_ = act.get_double("alpha");
  m.beta_ = act.get_double("beta");
  act.finish();
  const auto in = r.get_doubles("input_scale", size_t(8));
  m.in_a_.resize(4);
  m.in_b_.resize(4);
  for (int i = 0; i < 4; ++i) m.in_a_[i] = in[2 * i], m.in_b_[i] = in[2 * i + 1];
  const auto out = r.get_doubles("output_scale", size_t(2));
  m.out_a_ = out[0];
  m.out_b_ = out[1];
  const auto pr = r.get_doubles("pressure_range_bar", size_t(2));
  m.p_lo_ = pr[0];
  m.p_hi_ = pr[1];
  if (!(m.p_lo_ < m.p_hi_)) r.fail("pressure_range_bar", "must be [lo, hi] with lo < hi");
  int prev = 4;
  for (const YamlReader& l : r.children_seq("layers")) {
    const int ni = l.get_int("inputs", 0, 1, 4096), no = l.get_int("outputs", 0, 1, 4096);
    if (ni != prev) l.fail("inputs", std::to_string(ni) + " does not match the previous layer's " + std::to_string(prev) + " outputs");
    const auto w = l.get_doubles("weights", size_t((ni + 1) * no));
    Eigen::MatrixXd W(ni + 1, no);
    for (int a = 0; a <= ni; ++a)
      for (int b = 0; b < no; ++b) W(a, b) = w[size_t(a * no + b)];
    m.w_.push_back(W);
    l.finish();
    prev = no;
  }
  if (m.w_.empty()) r.fail("layers", "has no layer");
  if (prev != 1) r.fail("layers", "the last layer has " + std::to_string(prev) + " outputs; the launch network has 1");
  r.finish();
  return m;
}

double NetworkLaunchModel::predict(double p, double valve_ms, double h, double pitch_deg) const {
  Eigen::VectorXd x(4);
  x << p, valve_ms, h, pitch_deg;
  x = in_a_.cwiseProduct(x) + in_b_;
  for (const Eigen::MatrixXd& W : w_) {
    const long n = W.rows() - 1;
    Eigen::VectorXd s = W.topRows(n).transpose() * x + W.row(n).transpose();
    for (long k = 0; k < s.size(); ++k) {
      const double e = std::exp(-alpha_ * s[k]);
      s[k] = beta_ * (1 - e) / (1 + e);
    }
    x = s;
  }
  return out_a_ * x[0] + out_b_;
}

double NetworkLaunchModel::exit_speed(double p, const LaunchConditions& c) const {
  if (target_ != "exit_speed")
    throw Error("launch network " + file_ + " predicts '" + target_ +
                "'; planning needs a network of the exit speed (fit-launch --target exit_speed --network)");
  return predict(p, c.valve_s * 1e3, c.tool_height, c.tool_pitch * 180 / M_PI);
}

PressureSolution NetworkLaunchModel::pressure_for(double speed, const LaunchConditions& c, double max_bar) const {
  PressureSolution s = LaunchModel::pressure_for(speed, c, max_bar);
  if (!s.in_range) return s;
  const double tol = 1e-9 * std::max(1.0, p_hi_);
  if (s.pressure_bar >= p_lo_ - tol && s.pressure_bar <= p_hi_ + tol) return s;
  std::ostringstream os;
  os.precision(2);
  os << std::fixed << "exit speed " << speed << " m/s needs " << s.pressure_bar << " bar by the launch network " << file_
     << ", outside the pressures it was trained on [" << p_lo_ << ", " << p_hi_ << "] bar (" << object_
     << "); the network is not extrapolated: log throws at that pressure or use launch_model: physics";
  s.in_range = false;
  s.reason = os.str();
  return s;
}

}  // namespace throwkit
