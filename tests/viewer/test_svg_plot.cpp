// The SVG helper's ticks (throwkit/svg_plot.hpp) against their definition, over seeded random
// ranges: evenly spaced, a step of 1, 2, 2.5 or 5 x 10^k, covering the range to within one step at
// each end, about the asked-for count, and labels that read back to the tick value.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "throwkit/svg_plot.hpp"

namespace {

bool nice_mantissa(double step) {
  const double m = step / std::pow(10.0, std::floor(std::log10(step)));
  for (double n : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (std::abs(m - n) < 1e-9) return true;
  return false;
}

TEST(SvgPlot, TicksAreNiceAndCoverTheRange) {
  std::mt19937 rng(20);
  std::uniform_real_distribution<double> centre(-50, 50), logspan(-3, 3);
  for (int i = 0; i < 2000; ++i) {
    const double span = std::pow(10.0, logspan(rng)), lo = centre(rng), hi = lo + span;
    const auto t = throwkit::svg::nice_ticks(lo, hi, 5);
    const double step = throwkit::svg::nice_step(lo, hi, 5);
    SCOPED_TRACE("range [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    ASSERT_GE(t.size(), 2u);
    EXPECT_TRUE(nice_mantissa(step)) << "step " << step;
    EXPECT_GE(t.size(), 3u);
    EXPECT_LE(t.size(), 11u);
    EXPECT_GE(t.front(), lo - 1e-9 * span);
    EXPECT_LT(t.front() - lo, step + 1e-9 * span);
    EXPECT_LE(t.back(), hi + 1e-9 * span);
    EXPECT_LT(hi - t.back(), step + 1e-9 * span);
    for (std::size_t k = 1; k < t.size(); ++k) EXPECT_NEAR(t[k] - t[k - 1], step, 1e-9 * span);
    for (double v : t) {
      EXPECT_NEAR(std::remainder(v, step), 0.0, 1e-9 * std::max(1.0, std::abs(v)));  // a multiple of the step
      EXPECT_NEAR(std::stod(throwkit::svg::tick_label(v, step)), v, 1e-6 * step) << "label of " << v;
    }
  }
}

TEST(SvgPlot, NiceRangeEnclosesAndEndsOnTicks) {
  double lo = -0.37, hi = 1.12;
  throwkit::svg::nice_range(lo, hi);
  EXPECT_LE(lo, -0.37);
  EXPECT_GE(hi, 1.12);
  const double step = throwkit::svg::nice_step(lo, hi);
  EXPECT_NEAR(std::remainder(lo, step), 0.0, 1e-12);
  EXPECT_NEAR(std::remainder(hi, step), 0.0, 1e-12);
  EXPECT_EQ(throwkit::svg::tick_label(0.5, 0.25), "0.50");
  EXPECT_EQ(throwkit::svg::tick_label(-1e-17, 0.5), "0.0");
  EXPECT_EQ(throwkit::svg::tick_label(20, 5), "20");
}

TEST(SvgPlot, FigureHasClippedPanelsAndALegend) {
  throwkit::svg::Figure f(400, 300, "a <title> & more");
  auto& ax = f.axes(60, 40, 300, 200, 0, 1, 0, 1, true);
  ax.frame("panel", "x (m)", "y (m)");
  ax.line({0, 1}, {0, 1}, throwkit::svg::Style("#123456"), "diagonal");
  ax.legend();
  const std::string s = f.str();
  EXPECT_NE(s.find("clip-path='url(#clip0)'"), std::string::npos);
  EXPECT_NE(s.find("<clipPath id='clip0'>"), std::string::npos);
  EXPECT_NE(s.find("class='legend-entry'"), std::string::npos);
  EXPECT_NE(s.find("a &lt;title&gt; &amp; more"), std::string::npos) << "text is escaped";
  // equal aspect: one data unit is as long in x as in y
  EXPECT_NEAR((ax.px(1) - ax.px(0)), (ax.py(0) - ax.py(1)), 1e-9);
}

}  // namespace
