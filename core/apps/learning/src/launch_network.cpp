// Neural-network launch model (launch_network.hpp) on OpenCV's ml module.
#include "throwkit_apps/launch_network.hpp"

#include <opencv2/core.hpp>
#include <opencv2/ml.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <numeric>
#include <random>
#include <sstream>

#include "text_io.hpp"
#include "throwkit/error.hpp"

namespace throwkit::learning {

struct LaunchNetwork::Impl {
  cv::Ptr<cv::ml::ANN_MLP> net;
  double valve = 0, height = 0, pitch = 0;  // median conditions of the rows (inverse check)
};

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The ridge model's split (throwkit_pneumatic learned_launch_model.cpp, split_rows), replicated
// so that both models are tested on the same rows.
void split_rows(int n, const LaunchNetworkOptions& o, std::vector<int>& tr, std::vector<int>& va, std::vector<int>& te,
                const std::string& source) {
  std::vector<int> idx(n);
  std::iota(idx.begin(), idx.end(), 0);
  std::mt19937 rng(o.seed);
  std::shuffle(idx.begin(), idx.end(), rng);
  const int ntr = std::max(1, int(std::lround(o.train * n)));
  const int nva = std::max(1, int(std::lround(o.validation * n)));
  if (n - ntr - nva < 1) throw Error(source + ": too few rows for a test set");
  tr.assign(idx.begin(), idx.begin() + ntr);
  va.assign(idx.begin() + ntr, idx.begin() + ntr + nva);
  te.assign(idx.begin() + ntr + nva, idx.end());
}

cv::Mat inputs(const std::vector<LaunchSample>& s, const std::vector<int>& rows) {
  cv::Mat X(int(rows.size()), 4, CV_32F);
  for (size_t k = 0; k < rows.size(); ++k) {
    const LaunchSample& r = s[rows[k]];
    X.at<float>(int(k), 0) = float(r.pressure_bar);
    X.at<float>(int(k), 1) = float(r.valve_ms);
    X.at<float>(int(k), 2) = float(r.tool_height);
    X.at<float>(int(k), 3) = float(r.tool_pitch_deg);
  }
  return X;
}

cv::Ptr<cv::ml::ANN_MLP> train(const std::vector<LaunchSample>& s, const std::vector<int>& rows, int hidden,
                               const LaunchNetworkOptions& o, const std::string& source) {
  cv::Mat Y(int(rows.size()), 1, CV_32F);
  for (size_t k = 0; k < rows.size(); ++k) Y.at<float>(int(k), 0) = float(s[rows[k]].target);
  auto net = cv::ml::ANN_MLP::create();
  const cv::Mat layers = (cv::Mat_<int>(1, 3) << 4, hidden, 1);
  net->setLayerSizes(layers);
  net->setActivationFunction(cv::ml::ANN_MLP::SIGMOID_SYM);
  net->setTrainMethod(cv::ml::ANN_MLP::RPROP);
  net->setTermCriteria(cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, o.max_iterations, 1e-9));
  cv::theRNG().state = 0x9E3779B97F4A7C15ull ^ o.seed;  // weight initialisation, seeded
  // OpenCV standardises the inputs and scales the output to the activation's range itself.
  if (!net->train(cv::ml::TrainData::create(inputs(s, rows), cv::ml::ROW_SAMPLE, Y)))
    throw Error(source + ": the network's training failed (hidden " + std::to_string(hidden) + ")");
  return net;
}

std::vector<double> predict_rows(const cv::ml::ANN_MLP& net, const std::vector<LaunchSample>& s, const std::vector<int>& rows) {
  cv::Mat out;
  net.predict(inputs(s, rows), out);
  std::vector<double> y(rows.size());
  for (size_t k = 0; k < rows.size(); ++k) y[k] = out.at<float>(int(k), 0);
  return y;
}

double rmse_of(const cv::ml::ANN_MLP& net, const std::vector<LaunchSample>& s, const std::vector<int>& rows, double* max_abs = nullptr) {
  const auto y = predict_rows(net, s, rows);
  double e2 = 0, m = 0;
  for (size_t k = 0; k < rows.size(); ++k) {
    const double e = y[k] - s[rows[k]].target;
    e2 += e * e;
    m = std::max(m, std::abs(e));
  }
  if (max_abs) *max_abs = m;
  return std::sqrt(e2 / double(rows.size()));
}

double cv_rmse(const std::vector<LaunchSample>& s, const std::vector<int>& train_rows, int hidden, const LaunchNetworkOptions& o,
               const std::string& source) {
  double e2 = 0;
  int n = 0;
  for (int f = 0; f < o.folds; ++f) {
    std::vector<int> fit, hold;
    for (size_t k = 0; k < train_rows.size(); ++k) (int(k) % o.folds == f ? hold : fit).push_back(train_rows[k]);
    if (hold.empty() || fit.size() < 5) continue;
    const auto net = train(s, fit, hidden, o, source);
    const double r = rmse_of(*net, s, hold);
    e2 += r * r * double(hold.size());
    n += int(hold.size());
  }
  return std::sqrt(e2 / std::max(1, n));
}

double median_of(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + long(v.size() / 2), v.end());
  return v[v.size() / 2];
}

}  // namespace

LaunchNetwork::LaunchNetwork() : impl_(std::make_unique<Impl>()) {}
LaunchNetwork::~LaunchNetwork() = default;
LaunchNetwork::LaunchNetwork(LaunchNetwork&&) noexcept = default;
LaunchNetwork& LaunchNetwork::operator=(LaunchNetwork&&) noexcept = default;

double LaunchNetwork::predict(double p, double valve_ms, double h, double pitch) const {
  const LaunchSample s{p, valve_ms, h, pitch, 0};
  return predict_rows(*impl_->net, {s}, {0})[0];
}

double LaunchNetwork::pressure_for(double target, double valve_ms, double h, double pitch) const {
  double lo = report_.pressure_min, hi = report_.pressure_max;
  double flo = predict(lo, valve_ms, h, pitch) - target, fhi = predict(hi, valve_ms, h, pitch) - target;
  if (!(flo <= 0 && fhi >= 0)) return kNaN;  // outside the predictions over the training range
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi), fm = predict(mid, valve_ms, h, pitch) - target;
    (fm < 0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

LaunchNetwork LaunchNetwork::fit(const std::vector<LaunchSample>& s, const LaunchNetworkOptions& o, const std::string& source) {
  if (s.size() < 10) throw Error(source + ": " + std::to_string(s.size()) + " rows; the network needs at least 10");
  if (o.folds < 2) throw Error(source + ": --folds " + std::to_string(o.folds) + " must be >= 2");
  if (o.hidden.empty()) throw Error(source + ": no hidden-layer sizes to try");
  cv::setNumThreads(1);
  LaunchNetwork m;
  LaunchNetworkReport& r = m.report_;
  std::vector<int> tr, va, te;
  split_rows(int(s.size()), o, tr, va, te, source);
  double best = INFINITY;
  for (int h : o.hidden) {
    if (h < 1 || h > 256) throw Error(source + ": hidden-layer size " + std::to_string(h) + " must be in [1, 256]");
    r.cv_rmse.push_back(cv_rmse(s, tr, h, o, source));
    if (r.cv_rmse.back() < best) best = r.cv_rmse.back(), r.hidden = h;
  }
  m.impl_->net = train(s, tr, r.hidden, o, source);
  r.n_train = int(tr.size());
  r.n_validation = int(va.size());
  r.n_test = int(te.size());
  r.test_rows = te;
  r.rmse_train = rmse_of(*m.impl_->net, s, tr);
  r.rmse_validation = rmse_of(*m.impl_->net, s, va);
  r.rmse_test = rmse_of(*m.impl_->net, s, te, &r.max_abs_test);
  r.pressure_min = INFINITY;
  r.pressure_max = -INFINITY;
  std::vector<double> valve, height, pitch;
  for (int i : tr) {
    r.pressure_min = std::min(r.pressure_min, s[i].pressure_bar);
    r.pressure_max = std::max(r.pressure_max, s[i].pressure_bar);
    valve.push_back(s[i].valve_ms);
    height.push_back(s[i].tool_height);
    pitch.push_back(s[i].tool_pitch_deg);
  }
  m.impl_->valve = median_of(valve);
  m.impl_->height = median_of(height);
  m.impl_->pitch = median_of(pitch);
  // inverse check on a grid at the median conditions
  const int n = 100;
  std::vector<double> y(n + 1);
  for (int k = 0; k <= n; ++k)
    y[k] = m.predict(r.pressure_min + (r.pressure_max - r.pressure_min) * k / n, m.impl_->valve, m.impl_->height, m.impl_->pitch);
  r.output_min = y.front();
  r.output_max = y.back();
  r.monotone = true;
  for (int k = 1; k <= n; ++k) r.monotone &= y[k] > y[k - 1];
  r.inverse_max_error_bar = 0;
  for (int k = 1; k < n && r.monotone; ++k) {
    const double p = r.pressure_min + (r.pressure_max - r.pressure_min) * k / n;
    const double q = m.pressure_for(y[k], m.impl_->valve, m.impl_->height, m.impl_->pitch);
    r.inverse_max_error_bar = std::max(r.inverse_max_error_bar, std::isfinite(q) ? std::abs(q - p) : INFINITY);
  }
  if (!r.monotone) r.inverse_max_error_bar = kNaN;
  return m;
}

void LaunchNetwork::save(const std::string& path) const {
  const std::string tmp = path + ".tmp.yml";
  try {
    impl_->net->save(tmp);
  } catch (const cv::Exception& e) {
    std::remove(tmp.c_str());
    throw Error("cannot write " + path + ": " + e.what());
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw Error("cannot write " + path + " (renaming " + tmp + " failed)");
  }
}

namespace {
void put_row(std::ostream& os, const std::vector<double>& v) {
  os << "[";
  for (size_t k = 0; k < v.size(); ++k) os << (k ? ", " : "") << v[k];
  os << "]";
}
std::vector<double> flat(const cv::Mat& m) {
  cv::Mat d;
  m.convertTo(d, CV_64F);
  std::vector<double> v;
  for (int r = 0; r < d.rows; ++r)
    for (int c = 0; c < d.cols; ++c) v.push_back(d.at<double>(r, c));
  return v;
}
}  // namespace

void LaunchNetwork::save_weights(const std::string& path, const std::string& object, const std::string& target) const {
  const cv::ml::ANN_MLP& net = *impl_->net;
  // The activation and its parameters have no getters: read them from the model's own serialisation.
  cv::FileStorage w(".yml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
  net.write(w);
  cv::FileStorage r(w.releaseAndGetString(), cv::FileStorage::READ | cv::FileStorage::MEMORY);
  if (std::string(r["activation_function"]) != "SIGMOID_SYM") throw Error(path + ": only SIGMOID_SYM networks are exported");
  const double alpha = double(r["f_param1"]), beta = double(r["f_param2"]);
  if (!(alpha > 0) || !(beta > 0)) throw Error(path + ": cannot read the network's activation parameters");
  const cv::Mat sizes = net.getLayerSizes();
  const int L = int(sizes.total());
  std::ostringstream os;
  os.precision(17);
  os << "# throwkit launch network, plain weights (throwkit_pneumatic/network_launch_model.hpp).\n"
        "# Exported from the OpenCV ANN_MLP by throwkit fit-launch --network --save-network; the plugin\n"
        "# effector/pneumatic evaluates it with launch_model: network, network: THIS_FILE.\n"
     << "throwkit_launch_network: 1\nobject: " << object << "\ntarget: " << target
     << "\ninputs: [pressure_bar, valve_ms, tool_height, tool_pitch_deg]\n"
     << "activation: {function: sigmoid_sym, alpha: " << alpha << ", beta: " << beta << "}\ninput_scale: ";
  put_row(os, flat(net.getWeights(0)));
  os << "\noutput_scale: ";
  put_row(os, flat(net.getWeights(L)));
  os << "\npressure_range_bar: [" << report_.pressure_min << ", " << report_.pressure_max << "]\nlayers:\n";
  for (int l = 1; l < L; ++l) {
    os << "  - {inputs: " << sizes.at<int>(l - 1) << ", outputs: " << sizes.at<int>(l) << ", weights: ";
    put_row(os, flat(net.getWeights(l)));
    os << "}\n";
  }
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp);
    f << os.str();
    if (!f.flush()) {
      std::remove(tmp.c_str());
      throw Error("cannot write " + path);
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw Error("cannot write " + path + " (renaming " + tmp + " failed)");
  }
}

}  // namespace throwkit::learning
