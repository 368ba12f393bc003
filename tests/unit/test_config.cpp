// Config loading: every malformed-input class gives an error naming the file, the key and the
// expected form.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "throwkit/config.hpp"
#include "throwkit/error.hpp"
#include "throwkit/yaml_reader.hpp"

using namespace throwkit;
namespace fs = std::filesystem;

namespace {
const std::string kSrc = THROWKIT_SOURCE_DIR;

// Writes `text` as a config next to configs/ (so relative robot/object paths resolve). The
// file name starts with the running test's name: ctest runs every test in its own process, in
// parallel, and two tests must not write the same file.
std::string write_config(const std::string& name, const std::string& text) {
  fs::path dir = fs::path(THROWKIT_BINARY_DIR) / "test_configs";
  fs::create_directories(dir);
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  fs::path p = dir / ((info ? std::string(info->name()) + "_" : std::string()) + name);
  std::ofstream(p) << text;
  return p.string();
}

const std::string kGood = R"(robot:
  urdf: )" + kSrc + R"(/robots/panda/panda.urdf
  limits: )" + kSrc + R"(/robots/panda/panda.limits.yaml
object: )" + kSrc + R"(/objects/ball.yaml
target_box: {size: [0.33, 0.23], default_target: [0.9, 0.3, -0.2]}
plugins:
  flight: {alias: flight/gravity}
  feasibility: [{alias: feasibility/hedgehog}]
  trajectory: {alias: trajectory/jerk_limited}
  effector: {alias: effector/finger}
)";

void expect_error(const std::string& text, const std::vector<std::string>& parts) {
  static int n = 0;
  std::string f = write_config("bad" + std::to_string(n++) + ".yaml", text);
  try {
    load_config(f);
    FAIL() << "expected an error for:\n" << text;
  } catch (const Error& e) {
    std::string m = e.what();
    EXPECT_NE(m.find(f), std::string::npos) << "message must name the file: " << m;
    for (const auto& p : parts) EXPECT_NE(m.find(p), std::string::npos) << "missing '" << p << "' in: " << m;
  }
}

std::string replace(std::string s, const std::string& a, const std::string& b) {
  auto i = s.find(a);
  EXPECT_NE(i, std::string::npos) << a;
  return s.replace(i, a.size(), b);
}
}  // namespace

TEST(Config, LoadsTheShippedDefault) {
  Config c = load_config(kSrc + "/configs/panda_ball.yaml");
  EXPECT_EQ(c.flight.alias, "flight/gravity");
  EXPECT_TRUE(fs::exists(c.robot_urdf));
  ASSERT_TRUE(c.default_target.has_value());
  EXPECT_NEAR(c.env.box.size.x(), 0.33, 1e-12);
  EXPECT_NEAR(c.env.air_density, 1.204, 1e-12);
}

TEST(Config, GoodInlineConfigLoads) {
  Config c = load_config(write_config("good.yaml", kGood));
  EXPECT_EQ(c.feasibility.size(), 1u);
  EXPECT_EQ(c.trajectory.alias, "trajectory/jerk_limited");
}

TEST(Config, UnknownTopLevelKey) { expect_error(kGood + "colour: red\n", {"colour", "unknown key"}); }

TEST(Config, UnknownNestedKey) {
  expect_error(replace(kGood, "size: [0.33, 0.23]", "size: [0.33, 0.23], sise: 1"),
               {"target_box.sise", "unknown key"});
}

TEST(Config, WrongType) {
  expect_error(replace(kGood, "size: [0.33, 0.23]", "size: big"), {"target_box.size", "list of numbers"});
}

TEST(Config, WrongLength) {
  expect_error(replace(kGood, "size: [0.33, 0.23]", "size: [0.33]"), {"target_box.size", "expected 2 numbers"});
}

TEST(Config, OutOfRange) {
  expect_error(kGood + "air: {density: -1}\n", {"air.density", "out of range", "[0, 100]"});
}

TEST(Config, NotANumber) {
  expect_error(kGood + "air: {density: .nan}\n", {"air.density", "finite"});
}

TEST(Config, MissingFile) {
  expect_error(replace(kGood, "/objects/ball.yaml", "/objects/nothing.yaml"), {"object", "file not found", "nothing.yaml"});
}

TEST(Config, MissingSection) {
  std::string t = kGood.substr(0, kGood.find("plugins:"));
  expect_error(t, {"plugins", "missing section"});
}

TEST(Config, PluginOfWrongKind) {
  expect_error(replace(kGood, "flight: {alias: flight/gravity}", "flight: {alias: trajectory/jerk_limited}"),
               {"plugins.flight", "not a flight plugin"});
}

TEST(Config, UnknownKeyInPluginSpec) {
  expect_error(replace(kGood, "flight: {alias: flight/gravity}", "flight: {alias: flight/gravity, parms: {}}"),
               {"plugins.flight.parms", "unknown key"});
}

TEST(Config, MalformedYaml) { expect_error("robot: [unclosed\n", {"malformed YAML", "line"}); }

TEST(Config, MissingConfigFile) {
  try {
    load_config("/nonexistent/config.yaml");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/config.yaml: file not found"), std::string::npos);
  }
}

TEST(YamlReader, PluginParamsRejectUnknownKeys) {
  YAML::Node n = YAML::Load("{a: 1, b: 2}");
  YamlReader r(n, "cfg.yaml", "plugins.flight.params");
  EXPECT_DOUBLE_EQ(r.get_double("a", 0), 1.0);
  try {
    r.finish();
    FAIL();
  } catch (const Error& e) {
    std::string m = e.what();
    EXPECT_NE(m.find("cfg.yaml: plugins.flight.params.b: unknown key"), std::string::npos) << m;
  }
}

TEST(YamlReader, IntRangeAndBool) {
  YAML::Node n = YAML::Load("{n: 5000000000, b: maybe, i: 3.5}");
  YamlReader r(n, "f.yaml");
  EXPECT_THROW(r.get_int("n", 0, 0, 100), Error);
  EXPECT_THROW(r.get_bool("b", false), Error);
  EXPECT_THROW(r.get_int("i", 0, 0, 100), Error);
}
