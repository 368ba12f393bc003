// Plugin registry: loading, aliases, unknown aliases, the first plugin of an interface,
// API-version mismatch, CLI listing.
#include <gtest/gtest.h>

#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "throwkit/error.hpp"
#include "throwkit/flight_model.hpp"
#include "throwkit/registry.hpp"
#include "throwkit/simulator.hpp"
#include "throwkit/trajectory.hpp"

using namespace throwkit;

namespace {
const std::string kDir = THROWKIT_TEST_PLUGIN_DIR;

std::string run(const std::string& cmd, int& code) {
  std::string out;
  FILE* p = popen(cmd.c_str(), "r");
  std::array<char, 4096> buf;
  while (p && fgets(buf.data(), buf.size(), p)) out += buf.data();
  code = p ? WEXITSTATUS(pclose(p)) : -1;
  return out;
}
}  // namespace

TEST(Registry, LoadsTestPluginAndInstantiatesByAlias) {
  PluginRegistry reg;
  reg.load_library(kDir + "/libthrowkit_test_flight.so");
  auto aliases = reg.aliases("flight");
  ASSERT_EQ(aliases.size(), 1u);
  EXPECT_EQ(aliases[0], "flight/test_vacuum");
  auto f = reg.create<FlightModel>("flight/test_vacuum");
  ASSERT_TRUE(f);
  EXPECT_EQ(f->alias(), "flight/test_vacuum");
  ObjectState s{{0, 0, 1}, {1, 2, 3}};
  auto e = f->propagate(s, 2.0);
  EXPECT_DOUBLE_EQ(e.p.x(), 2.0);  // the plugin's parabola: p + v t - g t^2 / 2 e_z
  EXPECT_DOUBLE_EQ(e.p.z(), 1.0 + 3.0 * 2.0 - 0.5 * 9.81 * 4.0);
}

TEST(Registry, UnknownAliasListsAvailableOfThatKind) {
  PluginRegistry reg;
  reg.load_library(kDir + "/libthrowkit_test_flight.so");
  try {
    reg.create<FlightModel>("flight/nope");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    std::string m = e.what();
    EXPECT_NE(m.find("unknown flight plugin 'flight/nope'"), std::string::npos) << m;
    EXPECT_NE(m.find("flight/test_vacuum"), std::string::npos) << m;
  }
}

TEST(Registry, FirstPluginOfAnInterfaceIsFoundByTheInterface) {
  PluginRegistry reg;
  reg.load_library(kDir + "/libthrowkit_test_flight.so");
  auto f = reg.create_first<FlightModel>();
  ASSERT_TRUE(f);
  EXPECT_EQ(f->alias(), "flight/test_vacuum");
  try {
    reg.create_first<Simulator>();
    FAIL() << "expected an error: no simulator is loaded";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("throwkit::Simulator"), std::string::npos) << m;
    EXPECT_NE(m.find("flight/test_vacuum"), std::string::npos) << m;  // what is loaded
    EXPECT_NE(m.find("THROWKIT_PLUGIN_PATH"), std::string::npos) << m;
  }
}

TEST(Registry, WrongKindIsAnError) {
  PluginRegistry reg;
  reg.load_library(kDir + "/libthrowkit_test_flight.so");
  EXPECT_THROW(reg.create<TrajectoryGenerator>("flight/test_vacuum"), Error);
}

TEST(Registry, RefusesMismatchedApiVersion) {
  PluginRegistry reg;
  try {
    reg.load_library(kDir + "/libthrowkit_test_mismatched.so");
    FAIL() << "expected the mismatched plugin to be refused";
  } catch (const Error& e) {
    std::string m = e.what();
    EXPECT_NE(m.find("API version " + std::to_string(kPluginApiVersion + 41)), std::string::npos) << m;
    EXPECT_NE(m.find("rebuild the plugin"), std::string::npos) << m;
  }
  EXPECT_TRUE(reg.aliases("flight").empty());
}

TEST(Registry, FolderLoadRecordsFailuresAndKeepsGoodOnes) {
  PluginRegistry reg;
  reg.load_folder(kDir);
  EXPECT_EQ(reg.aliases("flight").size(), 1u);
  ASSERT_EQ(reg.errors().size(), 1u);
  EXPECT_NE(reg.errors()[0].find("mismatched"), std::string::npos);
}

TEST(Registry, MissingLibraryIsAClearError) {
  PluginRegistry reg;
  try {
    reg.load_library(kDir + "/libdoes_not_exist.so");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("libdoes_not_exist.so"), std::string::npos);
  }
}

TEST(RegistryCli, PluginsJsonListsTestPluginsAndTheMismatch) {
  int code = 0;
  std::string out = run("THROWKIT_PLUGIN_PATH=" + kDir + " " THROWKIT_CLI " plugins --json", code);
  ASSERT_EQ(code, 0) << out;
  auto j = nlohmann::json::parse(out);
  bool found = false;
  for (auto& p : j["plugins"])
    if (p["alias"] == "flight/test_vacuum") {
      found = true;
      EXPECT_EQ(p["kind"], "flight");
      EXPECT_EQ(p["capabilities"]["closed_form"], true);
    }
  EXPECT_TRUE(found) << out;
  bool mismatch = false;
  for (auto& e : j["errors"])
    if (e.get<std::string>().find("API version") != std::string::npos) mismatch = true;
  EXPECT_TRUE(mismatch) << out;
}

// Issue 24: a renamed copy of a loaded plugin (same plugin class, another file name) made every
// command segfault. It is refused when loaded, naming both files; creating the ambiguous plugin
// is then an error (not a crash); a link to the same file is skipped silently.
TEST(Registry, RenamedCopyOfAPluginIsRefusedNamingBothFiles) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("throwkit_dup_plugin_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string orig = kDir + "/libthrowkit_test_flight.so";
  const std::string copy = (dir / "libthrowkit_renamed_copy.so").string();
  fs::copy_file(orig, copy, fs::copy_options::overwrite_existing);
  fs::create_symlink(orig, dir / "libthrowkit_link.so");
  PluginRegistry reg;
  reg.load_library(orig);
  reg.load_library((dir / "libthrowkit_link.so").string());  // the same file: skipped
  try {
    reg.load_library(copy);
    ADD_FAILURE() << "the copy was accepted";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(copy), std::string::npos) << m;
    EXPECT_NE(m.find("libthrowkit_test_flight.so"), std::string::npos) << m;
    EXPECT_NE(m.find("flight/test_vacuum"), std::string::npos) << m;
  }
  EXPECT_EQ(reg.aliases("flight").size(), 1u);
  EXPECT_THROW(reg.create<FlightModel>("flight/test_vacuum"), Error);
  fs::remove_all(dir);
}

// The same through the CLI: a renamed copy of a shipped plugin on THROWKIT_PLUGIN_PATH; `plan`
// exits 1 with both files named (it crashed with SIGSEGV before), `plugins` still lists.
TEST(RegistryCli, RenamedCopyOnThePluginPathExitsOneNamingBothFiles) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("throwkit_dup_cli_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string orig = THROWKIT_BINARY_DIR "/plugins_out/libthrowkit_flight_gravity.so";
  const std::string copy = (dir / "libthrowkit_gravity_old.so").string();
  fs::copy_file(orig, copy, fs::copy_options::overwrite_existing);
  int code = 0;
  const std::string out = run("THROWKIT_PLUGIN_PATH=" + dir.string() + " " THROWKIT_CLI " plan --config " +
                                  THROWKIT_SOURCE_DIR "/configs/panda_ball.yaml 2>&1",
                              code);
  EXPECT_EQ(code, 1) << out;
  EXPECT_NE(out.find(copy), std::string::npos) << out;
  EXPECT_NE(out.find("libthrowkit_flight_gravity.so"), std::string::npos) << out;
  run("THROWKIT_PLUGIN_PATH=" + dir.string() + " " THROWKIT_CLI " plugins > /dev/null 2>&1", code);
  EXPECT_NE(code, 139);
  EXPECT_LT(code, 128) << "killed by a signal";
  fs::remove_all(dir);
}
