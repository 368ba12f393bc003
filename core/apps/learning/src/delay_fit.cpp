// The release delay from gripper timestamps or observed landings (delay_fit.hpp).
#include "throwkit_apps/delay_fit.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <map>
#include <numeric>
#include <sstream>

#include "text_io.hpp"
#include "throwkit/error.hpp"
#include "throwkit/format.hpp"
#include "throwkit/input_file.hpp"
#include "throwkit/object_model.hpp"
#include "throwkit_apps/flight_fit.hpp"

namespace throwkit::learning {

namespace {

using detail::num;

std::vector<std::string> fields(const std::string& line) {
  std::vector<std::string> f;
  std::stringstream ss(line);
  std::string cur;
  while (std::getline(ss, cur, ',')) {
    const auto b = cur.find_first_not_of(" \t\r"), e = cur.find_last_not_of(" \t\r");
    f.push_back(b == std::string::npos ? std::string() : cur.substr(b, e - b + 1));
  }
  if (!line.empty() && line.back() == ',') f.emplace_back();
  return f;
}

// A CSV with named columns: each row's id (column "throw") and its numbers by column name.
struct Table {
  std::map<std::string, int> col;
  struct Row {
    int line;
    std::string id;
    std::map<std::string, double> v;
  };
  std::vector<Row> rows;
};

Table read_table(const std::string& path, const std::vector<std::string>& numeric) {
  const std::string text = read_input_file(path, kMaxTableBytes, "delay CSV");
  std::stringstream in(text);
  std::string line;
  Table t;
  int n = 0;
  bool header = false;
  while (std::getline(in, line)) {
    ++n;
    const auto b = line.find_first_not_of(" \t\r");
    if (b == std::string::npos || line[b] == '#') continue;
    const auto f = fields(line);
    if (!header) {
      for (int i = 0; i < int(f.size()); ++i) t.col[f[i]] = i;
      header = true;
      if (!t.col.count("throw")) throw Error(path + ":" + std::to_string(n) + ": the header lacks column 'throw'");
      continue;
    }
    Table::Row r{n, {}, {}};
    auto get = [&](const std::string& name) -> const std::string& {
      const int c = t.col.at(name);
      if (c >= int(f.size()))
        throw Error(path + ":" + std::to_string(n) + ": column '" + name + "' (column " + std::to_string(c + 1) + ") is missing (" +
                    std::to_string(f.size()) + " fields)");
      return f[c];
    };
    r.id = get("throw");
    for (const std::string& c : numeric) {
      if (!t.col.count(c)) continue;
      const std::string& s = get(c);
      const std::string where = path + ":" + std::to_string(n) + ": column '" + c + "' (column " + std::to_string(t.col.at(c) + 1) + ")";
      errno = 0;
      char* end = nullptr;
      const double v = std::strtod(s.c_str(), &end);
      if (s.empty() || end != s.c_str() + s.size() || errno == ERANGE) throw Error(where + ": " + quote_for_message(s, 40) + " is not a number");
      if (!std::isfinite(v)) throw Error(where + ": " + quote_for_message(s, 40) + " is not finite");
      r.v[c] = v;
    }
    t.rows.push_back(std::move(r));
  }
  if (!header) throw Error(path + ": no header line");
  return t;
}

bool has_all(const Table& t, const std::vector<std::string>& cols, std::string& missing) {
  for (const auto& c : cols)
    if (!t.col.count(c)) {
      missing = c;
      return false;
    }
  return true;
}

// Linear-interpolation quantile of sorted values.
double quantile(const std::vector<double>& s, double q) {
  const double x = q * double(s.size() - 1);
  const size_t i = size_t(std::floor(x));
  if (i + 1 >= s.size()) return s.back();
  return s[i] + (x - double(i)) * (s[i + 1] - s[i]);
}

// The delay in [0, max_delay] whose landing is nearest to the observed one.
DelaySample delay_from_landing(const Table::Row& r, const FlightFitOptions& fo, double max_delay, const std::string& path) {
  const Eigen::Vector3d p(r.v.at("px"), r.v.at("py"), r.v.at("pz")), v(r.v.at("vx"), r.v.at("vy"), r.v.at("vz"));
  auto val = [&](const char* k) { return r.v.count(k) ? r.v.at(k) : 0.0; };
  const Eigen::Vector3d a(val("ax"), val("ay"), val("az"));
  const Eigen::Vector2d land(r.v.at("land_x"), r.v.at("land_y"));
  const double zl = r.v.at("land_z");
  auto miss = [&](double d) {
    const Eigen::Vector2d q = predict_landing(p + v * d + 0.5 * a * d * d, v + a * d, zl, fo.table_drag_coefficient, {0, 0}, fo);
    return std::isfinite(q.x()) ? (q - land).norm() : 1e9;
  };
  const int n = 200;
  double best = 0, best_m = miss(0);
  for (int i = 1; i <= n; ++i) {
    const double d = max_delay * i / n, m = miss(d);
    if (m < best_m) best = d, best_m = m;
  }
  double lo = std::max(0.0, best - max_delay / n), hi = std::min(max_delay, best + max_delay / n);
  const double gr = 0.5 * (std::sqrt(5.0) - 1);
  for (int it = 0; it < 40; ++it) {
    const double x1 = hi - gr * (hi - lo), x2 = lo + gr * (hi - lo);
    if (miss(x1) < miss(x2))
      hi = x2;
    else
      lo = x1;
  }
  const double d = 0.5 * (lo + hi);
  const double m = miss(d);
  if (!(m < 1e8))
    throw Error(path + ":" + std::to_string(r.line) + ": throw '" + r.id + "' does not come down to land_z " + num(zl) +
                " m with any delay in [0, " + num(max_delay) + "] s; check the release state and the landing height");
  const double h = 1e-3;
  const Eigen::Vector2d qa = predict_landing(p + v * (d + h) + 0.5 * a * (d + h) * (d + h), v + a * (d + h), zl, fo.table_drag_coefficient, {0, 0}, fo);
  const Eigen::Vector2d qb = predict_landing(p + v * (d - h) + 0.5 * a * (d - h) * (d - h), v + a * (d - h), zl, fo.table_drag_coefficient, {0, 0}, fo);
  return {r.id, r.line, d, m, (qa - qb).norm() / (2 * h)};
}

}  // namespace

DelayFitResult fit_delay(const std::string& path, const DelayFitOptions& o) {
  if (!(o.coverage > 0 && o.coverage < 1)) throw Error("fit-delay: --coverage " + num(o.coverage) + " must be in (0, 1)");
  if (!(o.max_delay > 0 && o.max_delay <= 2)) throw Error("fit-delay: --max-delay " + num(o.max_delay) + " must be in (0, 2] s");
  const std::vector<std::string> stamp_cols = {"t_command", "t_open"};
  const std::vector<std::string> land_cols = {"px", "py", "pz", "vx", "vy", "vz", "land_x", "land_y", "land_z"};
  std::vector<std::string> all = stamp_cols;
  all.insert(all.end(), land_cols.begin(), land_cols.end());
  for (const char* c : {"ax", "ay", "az"}) all.push_back(c);
  const Table t = read_table(path, all);
  DelayFitResult r;
  std::string miss1, miss2;
  if (has_all(t, stamp_cols, miss1)) {
    r.form = "timestamps";
    for (const auto& row : t.rows) {
      const double d = row.v.at("t_open") - row.v.at("t_command");
      if (!(d >= 0))
        throw Error(path + ":" + std::to_string(row.line) + ": column 't_open' (column " + std::to_string(t.col.at("t_open") + 1) +
                    "): the gripper opened " + num(-d) + " s before its command (t_open < t_command)");
      r.samples.push_back({row.id, row.line, d, 0.0, 0.0});
    }
  } else if (has_all(t, land_cols, miss2)) {
    r.form = "landings";
    FlightFitOptions fo;
    fo.mass = o.mass;
    fo.reference_area = o.reference_area;
    fo.table_drag_coefficient = o.drag_coefficient;
    fo.air_density = o.air_density;
    fo.gravity = o.gravity;
    if (!(fo.mass > 0) || !(fo.reference_area > 0)) throw Error("fit-delay: the landings form needs the object (--object): mass and area");
    for (const auto& row : t.rows) r.samples.push_back(delay_from_landing(row, fo, o.max_delay, path));
  } else {
    throw Error(path + ": the header has neither the gripper-timestamp columns (lacks '" + miss1 +
                "') nor the landing columns (lacks '" + miss2 + "'); see `throwkit fit-delay --help`");
  }
  if (r.samples.size() < 3)
    throw Error(path + ": " + std::to_string(r.samples.size()) + " throws; at least 3 are needed to estimate a delay window");
  std::vector<double> d;
  for (const auto& s : r.samples) d.push_back(s.delay);
  std::sort(d.begin(), d.end());
  const double n = double(d.size());
  r.mean = std::accumulate(d.begin(), d.end(), 0.0) / n;
  for (double x : d) r.std += (x - r.mean) * (x - r.mean) / (n - 1);
  r.std = std::sqrt(r.std);
  r.median = quantile(d, 0.5);
  r.min = d.front();
  r.max = d.back();
  r.coverage = o.coverage;
  r.window_min = quantile(d, 0.5 * (1 - o.coverage));
  r.window_max = quantile(d, 0.5 * (1 + o.coverage));
  return r;
}

void write_delay_object(const std::string& object_file, const std::string& out_file, const DelayFitResult& fit,
                        const std::string& csv) {
  load_object_model(object_file);
  std::stringstream in(read_input_file(object_file, kMaxYamlBytes, "object YAML"));
  std::ostringstream out;
  out << "# Release delay window fitted by `throwkit fit-delay --landings " << csv << "` (" << fit.form << ", "
      << fit.samples.size() << " throws): median " << fmt_decimal(fit.median, 4) << " s, " << fmt_decimal(100 * fit.coverage, 1)
      << " % window [" << fmt_decimal(fit.window_min, 4) << ", " << fmt_decimal(fit.window_max, 4) << "] s, mean "
      << fmt_decimal(fit.mean, 4) << " +- " << fmt_decimal(fit.std, 4) << " s\n";
  std::string line;
  int replaced = 0;
  while (std::getline(in, line)) {
    if (line.rfind("release_delay:", 0) == 0) {
      out << "release_delay: {nominal: " << fmt_decimal(fit.median, 4) << ", min: " << fmt_decimal(fit.window_min, 4)
          << ", max: " << fmt_decimal(fit.window_max, 4) << "}   # fitted\n";
      ++replaced;
    } else {
      out << line << "\n";
    }
  }
  if (replaced != 1)
    throw Error(object_file + ": expected one top-level one-line 'release_delay: {...}' to replace, found " + std::to_string(replaced) +
                "; " + out_file + " is not written");
  detail::write_text_atomic(out_file, out.str());
  const ObjectModel check = load_object_model(out_file);
  if (std::abs(check.release_delay_max - fit.window_max) > 1e-4)
    throw Error(out_file + ": written, but its release_delay does not read back");
}

}  // namespace throwkit::learning
