#include "throwkit/svg_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace throwkit::svg {

namespace {
std::string f1(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f", v);
  return b;
}
}  // namespace

double nice_step(double lo, double hi, int target) {
  const double span = hi - lo;
  if (!(span > 0) || !std::isfinite(span)) return 1.0;
  const double raw = span / std::max(1, target);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  // The candidate whose interval count is nearest the target (on a log scale).
  double best = mag, best_err = 1e300;
  for (double scale : {0.1, 1.0, 10.0})
    for (double m : {1.0, 2.0, 2.5, 5.0}) {
      const double step = m * mag * scale, err = std::abs(std::log(span / step / std::max(1, target)));
      if (err < best_err - 1e-12) best = step, best_err = err;
    }
  return best;
}

std::vector<double> nice_ticks(double lo, double hi, int target) {
  const double step = nice_step(lo, hi, target);
  const double eps = 1e-9 * std::max(std::abs(hi - lo), 1e-12);
  std::vector<double> t;
  for (double k = std::ceil((lo - eps) / step); k * step <= hi + eps && t.size() < 100; k += 1) {
    const double v = k * step;
    t.push_back(std::abs(v) < 1e-12 * step ? 0.0 : v);
  }
  return t;
}

void nice_range(double& lo, double& hi, int target) {
  if (!(hi > lo)) {
    const double d = std::max(std::abs(lo) * 0.1, 0.1);
    lo -= d;
    hi += d;
  }
  const double step = nice_step(lo, hi, target);
  lo = std::floor(lo / step + 1e-9) * step;
  hi = std::ceil(hi / step - 1e-9) * step;
}

std::string tick_label(double v, double step) {
  int dec = 0;
  for (double s = step; dec < 6 && std::abs(s - std::round(s)) > 1e-9 * std::max(1.0, std::abs(s)); s *= 10) ++dec;
  char b[48];
  std::snprintf(b, sizeof b, "%.*f", dec, std::abs(v) < 0.5 * std::pow(10.0, -dec) ? 0.0 : v);
  return b;
}

const std::vector<std::string>& palette() {
  static const std::vector<std::string> p = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                                             "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};
  return p;
}

std::string escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '\'': o += "&apos;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}

double Axes::px(double x) const { return x0 + (x - xlo) / (xhi - xlo) * w; }
double Axes::py(double y) const { return y0 + h - (y - ylo) / (yhi - ylo) * h; }
std::string Axes::clip() const { return " clip-path='url(#clip" + std::to_string(id_) + ")'"; }

void Axes::remember(const std::string& label, const std::string& color, const std::string& kind, const std::string& dash) {
  if (!label.empty()) entries_.push_back({label, color, kind, dash});
}

void Axes::frame(const std::string& title, const std::string& xlabel, const std::string& ylabel) {
  auto& o = fig_->body();
  o << "<g class='axes' data-title='" << escape(title) << "'>\n";
  o << "<rect x='" << f1(x0) << "' y='" << f1(y0) << "' width='" << f1(w) << "' height='" << f1(h)
    << "' fill='white' stroke='#333'/>\n";
  const double xs = nice_step(xlo, xhi), ys = nice_step(ylo, yhi, std::max(3, static_cast<int>(h / 60)));
  for (double t : nice_ticks(xlo, xhi)) {
    const double x = px(t);
    o << "<line class='grid' x1='" << f1(x) << "' x2='" << f1(x) << "' y1='" << f1(y0) << "' y2='" << f1(y0 + h)
      << "' stroke='#e6e6e6'/>\n<line x1='" << f1(x) << "' x2='" << f1(x) << "' y1='" << f1(y0 + h) << "' y2='"
      << f1(y0 + h + 4) << "' stroke='#333'/>\n<text class='xtick' x='" << f1(x) << "' y='" << f1(y0 + h + 16)
      << "' font-size='10' text-anchor='middle'>" << tick_label(t, xs) << "</text>\n";
  }
  double widest = 0;
  for (double t : y_ticks ? nice_ticks(ylo, yhi, std::max(3, static_cast<int>(h / 60))) : std::vector<double>{}) {
    const double y = py(t);
    const std::string l = tick_label(t, ys);
    widest = std::max(widest, 6.0 * static_cast<double>(l.size()));
    o << "<line class='grid' x1='" << f1(x0) << "' x2='" << f1(x0 + w) << "' y1='" << f1(y) << "' y2='" << f1(y)
      << "' stroke='#e6e6e6'/>\n<line x1='" << f1(x0 - 4) << "' x2='" << f1(x0) << "' y1='" << f1(y) << "' y2='"
      << f1(y) << "' stroke='#333'/>\n<text class='ytick' x='" << f1(x0 - 6) << "' y='" << f1(y + 3.5)
      << "' font-size='10' text-anchor='end'>" << l << "</text>\n";
  }
  o << "<rect x='" << f1(x0) << "' y='" << f1(y0) << "' width='" << f1(w) << "' height='" << f1(h)
    << "' fill='none' stroke='#333'/>\n";
  o << "<text class='title' x='" << f1(x0 + w / 2) << "' y='" << f1(y0 - 8)
    << "' text-anchor='middle' font-size='13' font-weight='bold'>" << escape(title) << "</text>\n";
  o << "<text class='xlabel' x='" << f1(x0 + w / 2) << "' y='" << f1(y0 + h + 34)
    << "' text-anchor='middle' font-size='12'>" << escape(xlabel) << "</text>\n";
  const double lx = x0 - widest - 18;
  o << "<text class='ylabel' x='" << f1(lx) << "' y='" << f1(y0 + h / 2) << "' text-anchor='middle' font-size='12'"
    << " transform='rotate(-90 " << f1(lx) << " " << f1(y0 + h / 2) << ")'>" << escape(ylabel) << "</text>\n";
  o << "</g>\n";
}

void Axes::line(const std::vector<double>& x, const std::vector<double>& y, const Style& s, const std::string& label) {
  auto& o = fig_->body();
  o << "<polyline" << clip() << " fill='none' stroke='" << s.stroke << "' stroke-width='" << s.width << "'"
    << (s.dash.empty() ? "" : " stroke-dasharray='" + s.dash + "'")
    << (s.opacity < 1 ? " stroke-opacity='" + f1(s.opacity) + "'" : "") << " points='";
  for (std::size_t i = 0; i < std::min(x.size(), y.size()); ++i)
    if (std::isfinite(x[i]) && std::isfinite(y[i])) o << f1(px(x[i])) << "," << f1(py(y[i])) << " ";
  o << "'/>\n";
  remember(label, s.stroke, "line", s.dash);
}

void Axes::polygon(const std::vector<double>& x, const std::vector<double>& y, const Style& s, const std::string& label) {
  auto& o = fig_->body();
  o << "<polygon" << clip() << " fill='" << s.fill << "' fill-opacity='" << f1(s.opacity) << "' stroke='" << s.stroke
    << "' stroke-width='" << s.width << "'" << (s.dash.empty() ? "" : " stroke-dasharray='" + s.dash + "'")
    << " points='";
  for (std::size_t i = 0; i < std::min(x.size(), y.size()); ++i) o << f1(px(x[i])) << "," << f1(py(y[i])) << " ";
  o << "'/>\n";
  remember(label, s.fill == "none" ? s.stroke : s.fill, "area", s.dash);
}

void Axes::markers(const std::vector<double>& x, const std::vector<double>& y, const std::string& color,
                   const std::string& shape, double r, const std::string& label) {
  auto& o = fig_->body();
  o << "<g" << clip() << ">\n";
  for (std::size_t i = 0; i < std::min(x.size(), y.size()); ++i) {
    const double X = px(x[i]), Y = py(y[i]);
    if (shape == "cross")
      o << "<path d='M" << f1(X - r) << "," << f1(Y - r) << " L" << f1(X + r) << "," << f1(Y + r) << " M" << f1(X - r)
        << "," << f1(Y + r) << " L" << f1(X + r) << "," << f1(Y - r) << "' stroke='" << color << "' stroke-width='1.5'/>\n";
    else if (shape == "square")
      o << "<rect x='" << f1(X - r) << "' y='" << f1(Y - r) << "' width='" << f1(2 * r) << "' height='" << f1(2 * r)
        << "' fill='" << color << "'/>\n";
    else
      o << "<circle cx='" << f1(X) << "' cy='" << f1(Y) << "' r='" << r << "' fill='"
        << (shape == "ring" ? "none" : color) << "' stroke='" << color << "'/>\n";
  }
  o << "</g>\n";
  remember(label, color, shape, "");
}

void Axes::hline(double y, const Style& s, const std::string& label) { line({xlo, xhi}, {y, y}, s, label); }
void Axes::vline(double x, const Style& s, const std::string& label) { line({x, x}, {ylo, yhi}, s, label); }

void Axes::hbar(double y, double value, double height, const std::string& color, const std::string& label) {
  auto& o = fig_->body();
  const double a = py(y + height / 2), b = py(y - height / 2);
  o << "<rect" << clip() << " x='" << f1(px(0)) << "' y='" << f1(a) << "' width='" << f1(std::max(0.0, px(value) - px(0)))
    << "' height='" << f1(b - a) << "' fill='" << color << "'/>\n";
  remember(label, color, "area", "");
}

void Axes::text(double x, double y, const std::string& t, const std::string& anchor, int size) {
  fig_->body() << "<text x='" << f1(px(x)) << "' y='" << f1(py(y)) << "' font-size='" << size << "' text-anchor='"
               << anchor << "'>" << escape(t) << "</text>\n";
}

double Axes::legend(double lx, double ly, int columns) {
  if (entries_.empty()) return 0;
  std::size_t longest = 0;
  for (const auto& e : entries_) longest = std::max(longest, e.label.size());
  const std::size_t cols = static_cast<std::size_t>(std::max(1, columns));
  const std::size_t rows = (entries_.size() + cols - 1) / cols;
  const double cw = 40 + 6.2 * static_cast<double>(longest);
  const double bw = cw * static_cast<double>(cols) - 6, bh = 8 + 16.0 * static_cast<double>(rows);
  if (lx < 0) {
    lx = x0 + w - bw - 6;
    ly = y0 + 6;
  }
  auto& o = fig_->body();
  o << "<g class='legend'>\n<rect x='" << f1(lx) << "' y='" << f1(ly) << "' width='" << f1(bw) << "' height='" << f1(bh)
    << "' fill='white' fill-opacity='0.9' stroke='#999'/>\n";
  for (std::size_t i = 0; i < entries_.size(); ++i) {
    const Entry& e = entries_[i];
    const double y = ly + 12 + 16.0 * static_cast<double>(i / cols), x = lx + 6 + cw * static_cast<double>(i % cols);
    if (e.kind == "line")
      o << "<line x1='" << f1(x) << "' x2='" << f1(x + 20) << "' y1='" << f1(y) << "' y2='" << f1(y) << "' stroke='"
        << e.color << "' stroke-width='2'" << (e.dash.empty() ? "" : " stroke-dasharray='" + e.dash + "'") << "/>\n";
    else if (e.kind == "area" || e.kind == "square")
      o << "<rect x='" << f1(x + 4) << "' y='" << f1(y - 5) << "' width='12' height='10' fill='" << e.color << "'/>\n";
    else if (e.kind == "cross")
      o << "<path d='M" << f1(x + 6) << "," << f1(y - 4) << " L" << f1(x + 14) << "," << f1(y + 4) << " M" << f1(x + 6)
        << "," << f1(y + 4) << " L" << f1(x + 14) << "," << f1(y - 4) << "' stroke='" << e.color << "' stroke-width='1.5'/>\n";
    else
      o << "<circle cx='" << f1(x + 10) << "' cy='" << f1(y) << "' r='3.5' fill='" << (e.kind == "ring" ? "none" : e.color)
        << "' stroke='" << e.color << "'/>\n";
    o << "<text class='legend-entry' x='" << f1(x + 28) << "' y='" << f1(y + 4) << "' font-size='11'>" << escape(e.label)
      << "</text>\n";
  }
  o << "</g>\n";
  return bh;
}

Figure::Figure(double width, double height, const std::string& title) : width_(width), height_(height) {
  if (!title.empty()) text(12, 20, title, 14, "start", "bold");
}

Axes& Figure::axes(double x0, double y0, double w, double h, double xlo, double xhi, double ylo, double yhi,
                   bool equal_aspect, bool nice) {
  if (nice) {
    nice_range(xlo, xhi);
    nice_range(ylo, yhi, std::max(3, static_cast<int>(h / 60)));
  } else {
    if (!(xhi > xlo)) xlo -= 0.5, xhi += 0.5;
    if (!(yhi > ylo)) ylo -= 0.5, yhi += 0.5;
  }
  if (equal_aspect) {
    const double sx = (xhi - xlo) / w, sy = (yhi - ylo) / h, s = std::max(sx, sy);
    const double cx = 0.5 * (xlo + xhi), cy = 0.5 * (ylo + yhi);
    xlo = cx - 0.5 * s * w;
    xhi = cx + 0.5 * s * w;
    ylo = cy - 0.5 * s * h;
    yhi = cy + 0.5 * s * h;
  }
  axes_.push_back(std::unique_ptr<Axes>(new Axes(this, next_id_++)));
  Axes& a = *axes_.back();
  a.x0 = x0, a.y0 = y0, a.w = w, a.h = h, a.xlo = xlo, a.xhi = xhi, a.ylo = ylo, a.yhi = yhi;
  return a;
}

void Figure::text(double x, double y, const std::string& t, int size, const std::string& anchor, const std::string& weight) {
  body_ << "<text x='" << f1(x) << "' y='" << f1(y) << "' font-size='" << size << "' text-anchor='" << anchor
        << "' font-weight='" << weight << "'>" << escape(t) << "</text>\n";
}

std::string Figure::str() const {
  std::ostringstream o;
  o << "<svg xmlns='http://www.w3.org/2000/svg' width='" << width_ << "' height='" << height_ << "' viewBox='0 0 "
    << width_ << " " << height_ << "' font-family='sans-serif'>\n<defs>\n";
  for (const auto& a : axes_)
    o << "<clipPath id='clip" << a->id_ << "'><rect x='" << f1(a->x0) << "' y='" << f1(a->y0) << "' width='" << f1(a->w)
      << "' height='" << f1(a->h) << "'/></clipPath>\n";
  o << "</defs>\n<rect width='100%' height='100%' fill='white'/>\n" << body_.str() << "</svg>\n";
  return o.str();
}

}  // namespace throwkit::svg
