// Where the library finds its plugins and data (install_paths.hpp), the config lookup in the
// data folder, and the config's plugin_paths key. This binary runs the build tree's
// libthrowkit, so the expectations are the build's own folders (passed in by CMake).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>

#include "throwkit/config.hpp"
#include "throwkit/error.hpp"
#include "throwkit/install_paths.hpp"
#include "throwkit/registry.hpp"
#include "throwkit/setup.hpp"

using namespace throwkit;
namespace fs = std::filesystem;

namespace {
const fs::path kSrc = fs::canonical(THROWKIT_SOURCE_DIR);

// A fresh folder outside the source tree, made the working directory for the test.
struct TempCwd {
  fs::path dir, old = fs::current_path();
  TempCwd() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir = fs::path(THROWKIT_BINARY_DIR) / "test_install_paths" / info->name();
    fs::remove_all(dir);
    fs::create_directories(dir);
    fs::current_path(dir);
  }
  ~TempCwd() { fs::current_path(old); }
};

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

std::string config_text(const std::string& extra, const std::string& flight = "flight/gravity") {
  const std::string s = kSrc.string();
  return extra + "robot: {urdf: " + s + "/robots/panda/panda.urdf, limits: " + s +
         "/robots/panda/panda.limits.yaml}\nobject: " + s + "/objects/ball.yaml\n" +
         "plugins:\n  flight: {alias: " + flight + "}\n  feasibility: [{alias: feasibility/fcl}]\n" +
         "  trajectory: {alias: trajectory/jerk_limited}\n  effector: {alias: effector/finger}\n";
}
}  // namespace

TEST(InstallPaths, BuildTreeLibraryUsesTheBuildFolders) {
  const InstallLocation& loc = install_location();
  EXPECT_TRUE(loc.build_tree) << loc.library;
  EXPECT_EQ(fs::path(loc.library).filename().string().rfind("libthrowkit", 0), 0u) << loc.library;
  EXPECT_EQ(fs::canonical(loc.plugin_dir), fs::canonical(fs::path(THROWKIT_BINARY_DIR) / "plugins_out"));
  EXPECT_EQ(fs::canonical(loc.data_dir), kSrc);
  const auto path = PluginRegistry::default_search_path();
  ASSERT_FALSE(path.empty());
  EXPECT_EQ(path.back(), loc.plugin_dir);
}

TEST(InstallPaths, RelativeDataFileFallsBackToTheDataFolder) {
  TempCwd cwd;
  EXPECT_EQ(find_data_file("configs/panda_ball.yaml"), (kSrc / "configs/panda_ball.yaml").string());
  EXPECT_EQ(find_data_file("panda_ball.yaml", true), (kSrc / "configs/panda_ball.yaml").string());
  // A file present in the working directory wins.
  fs::create_directories("configs");
  std::ofstream("configs/panda_ball.yaml") << "x: 1\n";
  EXPECT_EQ(find_data_file("configs/panda_ball.yaml"), (cwd.dir / "configs/panda_ball.yaml").string());
}

TEST(InstallPaths, MissingFileNamesEveryPlaceTried) {
  TempCwd cwd;
  const std::string m = error_of([] { find_data_file("nothere.yaml", true); });
  for (const fs::path& p : {cwd.dir / "nothere.yaml", kSrc / "nothere.yaml", kSrc / "configs/nothere.yaml"})
    EXPECT_NE(m.find(p.string()), std::string::npos) << p << " not in: " << m;
  // load_config reports the same places.
  const std::string c = error_of([] { load_config("nothere.yaml"); });
  EXPECT_NE(c.find((kSrc / "configs/nothere.yaml").string()), std::string::npos) << c;
}

TEST(InstallPaths, LoadConfigFindsTheShippedConfigFromAnyFolder) {
  TempCwd cwd;
  const Config c = load_config("configs/panda_ball.yaml");
  EXPECT_EQ(fs::path(c.file), kSrc / "configs/panda_ball.yaml");
  EXPECT_TRUE(c.plugin_paths.empty());
}

TEST(PluginPaths, RelativeToTheConfigAndValidated) {
  TempCwd cwd;
  fs::create_directories("cfg/my_plugins");
  std::ofstream("cfg/good.yaml") << config_text("plugin_paths: [my_plugins, " + cwd.dir.string() + "]\n");
  const Config c = load_config("cfg/good.yaml");
  ASSERT_EQ(c.plugin_paths.size(), 2u);
  EXPECT_EQ(c.plugin_paths[0], (cwd.dir / "cfg/my_plugins").string());
  EXPECT_EQ(c.plugin_paths[1], cwd.dir.string());

  const std::vector<std::pair<std::string, std::vector<std::string>>> bad = {
      {"plugin_paths: [missing_dir]\n", {"plugin_paths[0]", "not a folder", "cfg/missing_dir"}},
      {"plugin_paths: my_plugins\n", {"plugin_paths", "expected a list"}},
      {"plugin_paths: [my_plugins, {a: 1}]\n", {"plugin_paths[1]", "expected a folder path"}},
      {"plugin_paths: [good.yaml]\n", {"plugin_paths[0]", "not a folder"}}};
  for (const auto& [extra, parts] : bad) {
    std::ofstream("cfg/bad.yaml") << config_text(extra);
    const std::string m = error_of([] { load_config("cfg/bad.yaml"); });
    ASSERT_FALSE(m.empty()) << extra;
    EXPECT_NE(m.find("bad.yaml"), std::string::npos) << m;
    for (const auto& p : parts) EXPECT_NE(m.find(p), std::string::npos) << "'" << p << "' not in: " << m;
  }
}

TEST(PluginPaths, MakeSetupLoadsTheConfigsPluginFolders) {
  TempCwd cwd;
  auto flights = PluginRegistry::instance().aliases("flight");
  ASSERT_EQ(std::count(flights.begin(), flights.end(), "flight/test_vacuum"), 0)
      << "the test plugin folder must not be on the default search path";
  std::ofstream("c.yaml") << config_text(std::string("plugin_paths: [") + THROWKIT_TEST_PLUGIN_DIR + "]\n",
                                         "flight/test_vacuum");
  const auto setup = make_setup(load_config("c.yaml"),
                                SetupOptions{.build_brt = false, .load_feasibility = false, .progress = false});
  ASSERT_TRUE(setup->flight);
  EXPECT_EQ(setup->flight->alias(), "flight/test_vacuum");
}
