// throwkit: command-line entry point. Subcommands live in cmd_*.cpp.
#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include "command.hpp"
#include "throwkit/error.hpp"

namespace throwkit::cli {
namespace {
std::vector<std::pair<int, std::function<void(CLI::App&)>>>& registry() {
  static std::vector<std::pair<int, std::function<void(CLI::App&)>>> r;
  return r;
}
}  // namespace

CommandRegistration::CommandRegistration(int order, std::function<void(CLI::App&)> add) {
  registry().emplace_back(order, std::move(add));
}

std::vector<double> parse_list(const std::string& text, const std::string& opt) {
  std::vector<double> out;
  size_t pos = 0;
  while (pos <= text.size()) {
    size_t comma = text.find(',', pos);
    std::string item = text.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
    try {
      size_t used = 0;
      double v = std::stod(item, &used);
      if (used != item.size()) throw std::invalid_argument(item);
      out.push_back(v);
    } catch (const std::exception&) {
      throw Error(opt + ": '" + item + "' is not a number (expected comma-separated numbers, e.g. 0.1,0,-0.2)");
    }
    if (comma == std::string::npos) break;
    pos = comma + 1;
  }
  return out;
}

Eigen::Vector3d target_or_default(const std::string& text, const Config& config) {
  if (!text.empty()) {
    auto t = parse_list(text, "--target");
    if (t.size() != 3) throw Error("--target: expected x,y,z (3 numbers), got " + std::to_string(t.size()));
    return {t[0], t[1], t[2]};
  }
  if (config.default_target) return *config.default_target;
  throw Error("no --target given and " + config.file + " has no target_box.default_target");
}

namespace {
std::string fmt_bound(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}
bool parse_number(const std::string& s, double& v) {
  try {
    size_t used = 0;
    v = std::stod(s, &used);
    return used == s.size();
  } catch (const std::exception&) {
    return false;
  }
}
}  // namespace

CLI::Validator finite_in(double lo, double hi) {
  const std::string range = "[" + fmt_bound(lo) + ", " + fmt_bound(hi) + "]";
  return CLI::Validator(
      [lo, hi, range](std::string& s) -> std::string {
        double v = 0;
        if (!parse_number(s, v)) return "'" + s.substr(0, 200) + "' is not a number";
        if (!std::isfinite(v) || v < lo || v > hi) return "'" + s.substr(0, 200) + "' is outside " + range;
        return {};
      },
      "FINITE in " + range);
}

CLI::Validator zero_or_in(double lo, double hi) {
  const std::string range = "0 or [" + fmt_bound(lo) + ", " + fmt_bound(hi) + "]";
  return CLI::Validator(
      [lo, hi, range](std::string& s) -> std::string {
        double v = 0;
        if (!parse_number(s, v)) return "'" + s.substr(0, 200) + "' is not a number";
        if (!(v == 0 || (std::isfinite(v) && v >= lo && v <= hi))) return "'" + s.substr(0, 200) + "' is not " + range;
        return {};
      },
      range);
}

CLI::Validator non_empty() {
  return CLI::Validator([](std::string& s) -> std::string { return s.empty() ? "an empty value is not allowed" : ""; },
                        "NON-EMPTY");
}

Eigen::VectorXd parse_state(const std::string& text) {
  if (text.empty()) return {};
  auto s = parse_list(text, "--state");
  return Eigen::Map<Eigen::VectorXd>(s.data(), static_cast<Eigen::Index>(s.size()));
}

}  // namespace throwkit::cli

int main(int argc, char** argv) {
  using namespace throwkit::cli;
  CLI::App app{"throwkit: plans robot throws (BRT + velocity hedgehog + time-optimal trajectories)"};
  app.require_subcommand(1);
  auto regs = registry();
  std::stable_sort(regs.begin(), regs.end(), [](auto& a, auto& b) { return a.first < b.first; });
  for (auto& [order, add] : regs) add(app);
  int code = kExitOk;
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help / --version exit 0; every malformed command line exits 1 (not CLI11's own codes)
    return app.exit(e) == 0 ? kExitOk : kExitError;
  } catch (const Exit& e) {
    code = e.code;
  } catch (const throwkit::Error& e) {
    std::cerr << "throwkit: error: " << e.what() << "\n";
    return kExitError;
  } catch (const std::exception& e) {
    std::cerr << "throwkit: error: " << e.what() << "\n";
    return kExitError;
  }
  // A full disk or a closed pipe on stdout must not look like success (e.g. `> /dev/full`).
  std::cout.flush();
  if (!std::cout) {
    std::cerr << "throwkit: error: cannot write to standard output (disk full or pipe closed?)\n";
    return kExitError;
  }
  return code;
}
