#pragma once
// Number formatting shared by every door (CLI, server, applications): JSON numbers rounded to the
// precision that means something, and short fixed-point text for people. Rounding to `decimals`
// places returns the double nearest to that decimal, so nlohmann's shortest round-trip printing
// writes at most `decimals` decimals (0.801386, never 0.8013859999999999), and rounding noise
// (-2.6e-12) becomes 0.
#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace throwkit {

/// schema_version of every JSON output other than the plan (plan_json.hpp: kPlanSchemaVersion):
/// plugins, simulate, bench, build brt/hedgehog, hedgehog export, robot fk, trajectory, sequence,
/// fit-launch. "MAJOR.MINOR": the major changes when a field is removed, renamed or changes its
/// meaning or unit; the minor when a field is added. The schemas are in schema/*.schema.json.
inline constexpr const char* kOutputSchemaVersion = "1.0";

/// Precision (decimal places) of the JSON outputs, by unit: seconds and metres and radians (and
/// their rates) to 1e-6, milliseconds to 1e-3 (1 microsecond).
inline constexpr int kDecimalsSI = 6;
inline constexpr int kDecimalsMs = 3;

/// v rounded to `decimals` places (0..15); -0 becomes 0; non-finite values are returned as they
/// are (nlohmann writes them as null).
double round_to(double v, int decimals);
std::vector<double> round_to(const Eigen::VectorXd& v, int decimals);
std::vector<double> round_to(const Eigen::Vector3d& v, int decimals);

/// A copy of `j` with every floating-point number rounded: keys ending in "_ms" (timings in
/// milliseconds) and everything below them to kDecimalsMs places, all other numbers to
/// `decimals`. Integers, strings and booleans are unchanged.
nlohmann::json rounded(const nlohmann::json& j, int decimals = kDecimalsSI);

/// Fixed-point text with `decimals` places for people ("0.801", "-0.000" printed as "0.000"),
/// "nan"/"inf" for non-finite values.
std::string fmt_fixed(double v, int decimals = 3);
/// Plain decimal text with at most `decimals` places, trailing zeros dropped, never an exponent:
/// "0.000008", "1.5", "0", "-1.570797" (for CSV files people read); "nan"/"inf" for non-finite.
std::string fmt_decimal(double v, int decimals = 6);
/// The entries of v as fmt_fixed, separated by ", ".
std::string fmt_fixed(const Eigen::VectorXd& v, int decimals = 3);

}  // namespace throwkit
