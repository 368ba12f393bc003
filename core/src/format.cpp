#include "throwkit/format.hpp"

#include <cmath>
#include <cstdio>
#include <string_view>

namespace throwkit {

double round_to(double v, int decimals) {
  if (!std::isfinite(v)) return v;
  if (decimals < 0) decimals = 0;
  if (decimals > 15) decimals = 15;
  const double scale = std::pow(10.0, decimals);  // exact for 0..15 (10^15 < 2^53)
  const double scaled = v * scale;
  if (!(std::abs(scaled) < 9e15)) return v;  // beyond integer precision: already that coarse
  // n / 10^d with n and 10^d exact: the correctly rounded double nearest to the decimal n e-d.
  return std::round(scaled) / scale + 0.0;    // + 0.0 turns -0 into 0
}

std::vector<double> round_to(const Eigen::VectorXd& v, int decimals) {
  std::vector<double> out(static_cast<std::size_t>(v.size()));
  for (Eigen::Index i = 0; i < v.size(); ++i) out[static_cast<std::size_t>(i)] = round_to(v[i], decimals);
  return out;
}

std::vector<double> round_to(const Eigen::Vector3d& v, int decimals) {
  return {round_to(v.x(), decimals), round_to(v.y(), decimals), round_to(v.z(), decimals)};
}

namespace {
void round_in_place(nlohmann::json& j, int decimals) {
  if (j.is_number_float()) {
    j = round_to(j.get<double>(), decimals);
  } else if (j.is_array()) {
    for (auto& e : j) round_in_place(e, decimals);
  } else if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) {
      const std::string_view key = it.key();
      const bool ms = key.size() >= 3 && key.substr(key.size() - 3) == "_ms";
      round_in_place(it.value(), ms ? kDecimalsMs : decimals);
    }
  }
}
}  // namespace

nlohmann::json rounded(const nlohmann::json& j, int decimals) {
  nlohmann::json out = j;
  round_in_place(out, decimals);
  return out;
}

std::string fmt_fixed(double v, int decimals) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals < 0 ? 0 : decimals, round_to(v, decimals));
  return buf;
}

std::string fmt_decimal(double v, int decimals) {
  std::string s = fmt_fixed(v, decimals);
  if (!std::isfinite(v) || s.find('.') == std::string::npos) return s;
  s.erase(s.find_last_not_of('0') + 1);
  if (s.back() == '.') s.pop_back();
  return s == "-0" ? "0" : s;
}

std::string fmt_fixed(const Eigen::VectorXd& v, int decimals) {
  std::string s;
  for (Eigen::Index i = 0; i < v.size(); ++i) s += (i ? ", " : "") + fmt_fixed(v[i], decimals);
  return s;
}

}  // namespace throwkit
