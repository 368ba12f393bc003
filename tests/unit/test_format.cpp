// throwkit/format.hpp: rounding for the JSON outputs and fixed-point text for people. The expected
// texts are written out by hand (what docs/output-format.md promises), not computed.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "throwkit/format.hpp"

using throwkit::fmt_fixed;
using throwkit::round_to;
using throwkit::rounded;

TEST(Format, RoundedNumbersPrintShort) {
  // the two numbers of issue 15
  EXPECT_EQ(nlohmann::json(round_to(0.8013859999999999, 3)).dump(), "0.801");
  EXPECT_EQ(nlohmann::json(round_to(0.8013859999999999, 6)).dump(), "0.801386");
  EXPECT_EQ(nlohmann::json(round_to(-2.62501e-12, 6)).dump(), "0.0");
  EXPECT_FALSE(std::signbit(round_to(-2.62501e-12, 6)));  // no "-0.0"
  EXPECT_EQ(nlohmann::json(round_to(0.1 + 0.2, 6)).dump(), "0.3");
  EXPECT_EQ(nlohmann::json(round_to(-1.23456789, 6)).dump(), "-1.234568");
  EXPECT_EQ(nlohmann::json(round_to(123456.7890123, 6)).dump(), "123456.789012");
  EXPECT_DOUBLE_EQ(round_to(2.5e20, 6), 2.5e20);  // beyond integer precision: unchanged
  EXPECT_TRUE(std::isnan(round_to(std::numeric_limits<double>::quiet_NaN(), 6)));
  EXPECT_TRUE(std::isinf(round_to(std::numeric_limits<double>::infinity(), 6)));
}

TEST(Format, RoundedJsonUsesMillisecondsRule) {
  const nlohmann::json j = {{"time", 0.12345678912},
                            {"count", 3},
                            {"timing_ms", {{"total", 0.8013859999999999}}},
                            {"p99_ms", 1.23456789},
                            {"rows", {{{"x", -1e-13}}, {{"x", 1.0000004}}}},
                            {"name", "a"}};
  const nlohmann::json r = rounded(j);
  EXPECT_EQ(r.dump(),
            R"({"count":3,"name":"a","p99_ms":1.235,"rows":[{"x":0.0},{"x":1.0}],"time":0.123457,)"
            R"("timing_ms":{"total":0.801}})");
  EXPECT_EQ(rounded(j, 9)["time"].dump(), "0.123456789");
}

TEST(Format, FixedText) {
  EXPECT_EQ(fmt_fixed(0.8013859999999999, 3), "0.801");
  EXPECT_EQ(fmt_fixed(-2.62501e-12, 3), "0.000");
  EXPECT_EQ(fmt_fixed(-0.0004, 3), "0.000");
  EXPECT_EQ(fmt_fixed(-0.0006, 3), "-0.001");
  EXPECT_EQ(fmt_fixed(12.5, 0), "13");
  EXPECT_EQ(fmt_fixed(std::numeric_limits<double>::quiet_NaN()), "nan");
  EXPECT_EQ(fmt_fixed(-std::numeric_limits<double>::infinity()), "-inf");
  EXPECT_EQ(fmt_fixed(Eigen::Vector3d(1, -0.00001, 2.3456), 2), "1.00, 0.00, 2.35");
}

TEST(Format, DecimalTextHasNoExponent) {
  using throwkit::fmt_decimal;
  EXPECT_EQ(fmt_decimal(8e-06), "0.000008");
  EXPECT_EQ(fmt_decimal(-2.62501e-12), "0");
  EXPECT_EQ(fmt_decimal(-1.5707963), "-1.570796");
  EXPECT_EQ(fmt_decimal(1.5), "1.5");
  EXPECT_EQ(fmt_decimal(120.0), "120");
  EXPECT_EQ(fmt_decimal(0.8013859999999999, 3), "0.801");
  EXPECT_EQ(fmt_decimal(std::numeric_limits<double>::quiet_NaN()), "nan");
}
