#pragma once
// A small SVG plotting helper shared by every figure throwkit writes (the plan plot, the
// experiments' maps and scatters): panels with "nice" ticks (steps 1, 2, 2.5 or 5 x 10^k, the one whose interval count is nearest the asked-for count), axis
// labels set apart from the tick labels, optional equal aspect (lengths to scale), data clipped
// to the panel, and legends. Coordinates are data units; the figure lays panels out in pixels.
//
// Thread-safety: a Figure is a plain value; distinct figures may be built concurrently.
#include <memory>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace throwkit::svg {

/// Tick values covering [lo, hi] with about `target` intervals and a step of 1, 2, 2.5 or 5 x 10^k;
/// the first and last ticks lie inside [lo, hi] (within 1e-9 of the span).
std::vector<double> nice_ticks(double lo, double hi, int target = 5);
/// The tick step nice_ticks uses.
double nice_step(double lo, double hi, int target = 5);
/// [lo, hi] widened to the enclosing multiples of the nice step (for axis ranges).
void nice_range(double& lo, double& hi, int target = 5);
/// Tick label: the value with as many decimals as the step needs ("0.25", "1", "-0.5").
std::string tick_label(double v, double step);

/// Palette of distinguishable line colours (Tableau 10).
const std::vector<std::string>& palette();

struct Style {
  Style(std::string stroke_ = "#1f77b4", double width_ = 1.5, std::string dash_ = "", std::string fill_ = "none",
        double opacity_ = 1.0)
      : stroke(std::move(stroke_)), width(width_), dash(std::move(dash_)), fill(std::move(fill_)), opacity(opacity_) {}
  std::string stroke;
  double width;
  std::string dash;  ///< stroke-dasharray, empty: solid
  std::string fill;  ///< polygons: fill colour or "none"
  double opacity;
};

class Figure;

/// One panel: a pixel box and a data range; draw calls map data to pixels and clip to the box.
class Axes {
 public:
  /// Frame, ticks, grid, title and axis labels. Ticks and labels sit outside the box: leave
  /// about 60 px left, 45 px below and 24 px above it.
  void frame(const std::string& title, const std::string& xlabel, const std::string& ylabel);
  void line(const std::vector<double>& x, const std::vector<double>& y, const Style& s, const std::string& label = "");
  /// Closed polygon (filled with s.fill).
  void polygon(const std::vector<double>& x, const std::vector<double>& y, const Style& s,
               const std::string& label = "");
  /// Markers: "circle", "ring" (hollow circle), "cross", "square".
  void markers(const std::vector<double>& x, const std::vector<double>& y, const std::string& color,
               const std::string& shape = "circle", double radius = 3, const std::string& label = "");
  void hline(double y, const Style& s, const std::string& label = "");
  void vline(double x, const Style& s, const std::string& label = "");
  /// Bars from x = 0 to `value` at row centre y (height in data units).
  void hbar(double y, double value, double height, const std::string& color, const std::string& label = "");
  /// Text at a data position (anchor start|middle|end).
  void text(double x, double y, const std::string& text, const std::string& anchor = "start", int size = 11);
  /// The legend of every labelled item so far, in a box with its top-left corner at pixel
  /// (px, py) (figure coordinates; e.g. below the panel), or inside the top-right of the panel
  /// when px < 0, laid out in `columns` columns. Returns the legend's pixel height.
  double legend(double px = -1, double py = -1, int columns = 1);

  double px(double x) const;
  double py(double y) const;
  bool y_ticks = true;          ///< false: frame() draws no y ticks or grid (bar rows)
  double x0, y0, w, h;          ///< pixel box
  double xlo, xhi, ylo, yhi;    ///< data range

 private:
  friend class Figure;
  Axes(Figure* f, int id) : fig_(f), id_(id) {}
  std::string clip() const;
  void remember(const std::string& label, const std::string& color, const std::string& kind, const std::string& dash);
  Figure* fig_;
  int id_;
  struct Entry {
    std::string label, color, kind, dash;
  };
  std::vector<Entry> entries_;
};

class Figure {
 public:
  Figure(double width, double height, const std::string& title = "");
  /// A panel at pixel box (x0, y0, w, h) showing [xlo, xhi] x [ylo, yhi]. With `equal_aspect`
  /// the ranges are widened about their centres so that one metre is as long on both axes.
  /// `nice` widens each range to its nice tick multiples first.
  Axes& axes(double x0, double y0, double w, double h, double xlo, double xhi, double ylo, double yhi,
             bool equal_aspect = false, bool nice = true);
  /// Text at a pixel position.
  void text(double x, double y, const std::string& text, int size = 12, const std::string& anchor = "start",
            const std::string& weight = "normal");
  std::string str() const;
  std::ostringstream& body() { return body_; }

 private:
  double width_, height_;
  std::ostringstream body_;
  std::vector<std::unique_ptr<Axes>> axes_;
  int next_id_ = 0;
};

/// `s` with &, <, >, ' and " escaped for SVG text and attributes.
std::string escape(const std::string& s);

}  // namespace throwkit::svg
