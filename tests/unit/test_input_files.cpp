// Bounded reading of input files (issue 24): every reader goes through read_input_file, which
// refuses special files (FIFO, device, directory) by type and large files by size, with the limit
// in the message, within a bounded time; and the readers built on it (YAML, URDF, object, cache)
// carry those errors with the file named. A FIFO that nobody writes would block a plain read
// forever; each case here runs under a watchdog (alarm) so a regression fails instead of hanging.
#include <gtest/gtest.h>

#include <csignal>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>

#include "throwkit/cache.hpp"
#include "throwkit/config.hpp"
#include "throwkit/error.hpp"
#include "throwkit/input_file.hpp"
#include "throwkit/object_model.hpp"
#include "throwkit/robot_model.hpp"
#include "throwkit/setup.hpp"
#include "throwkit/yaml_reader.hpp"

using namespace throwkit;
namespace fs = std::filesystem;

namespace {
const std::string kSrc = THROWKIT_SOURCE_DIR;

// A folder of its own per test (ctest runs tests in parallel processes).
struct TempDir {
  fs::path dir;
  TempDir() {
    dir = fs::temp_directory_path() / ("throwkit_input_" + std::to_string(::getpid()) + "_" +
                                       ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir);
  }
  ~TempDir() { fs::remove_all(dir); }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(dir / name) << text;
    return (dir / name).string();
  }
  std::string fifo(const std::string& name) const {
    const std::string p = (dir / name).string();
    EXPECT_EQ(::mkfifo(p.c_str(), 0600), 0);
    return p;
  }
};

// Runs f, expecting a throwkit::Error containing every needle, within `seconds` (a hang is
// killed by SIGALRM, which fails the test with the process).
template <class F>
void expect_error_within(double seconds, F&& f, const std::vector<std::string>& needles) {
  ::alarm(static_cast<unsigned>(seconds) + 5);  // watchdog: a blocked read dies instead of hanging ctest
  const auto t0 = std::chrono::steady_clock::now();
  try {
    f();
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    const std::string msg = e.what();
    for (const auto& n : needles) EXPECT_NE(msg.find(n), std::string::npos) << "lacks '" << n << "': " << msg;
    EXPECT_LT(msg.size(), 1000u) << msg.substr(0, 1000);
  }
  ::alarm(0);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), seconds);
}
}  // namespace

TEST(InputFile, RegularFilesAreReadWhole) {
  TempDir t;
  const std::string text = "a: 1\nb: [1, 2]\n";
  EXPECT_EQ(read_input_file(t.write("ok.yaml", text), 100, "YAML"), text);
  EXPECT_EQ(read_input_file(t.write("empty.yaml", ""), 100, "YAML"), "");
  // exactly at the limit is fine, one byte more is not
  const std::string f = t.write("ten.txt", std::string(10, 'x'));
  EXPECT_EQ(read_input_file(f, 10, "text").size(), 10u);
  expect_error_within(5, [&] { read_input_file(f, 9, "text"); }, {f, "10 bytes", "9 bytes"});
  // a symbolic link to a regular file is followed
  fs::create_symlink(f, t.dir / "link.txt");
  EXPECT_EQ(read_input_file((t.dir / "link.txt").string(), 10, "text").size(), 10u);
}

TEST(InputFile, SpecialFilesAreRefusedByType) {
  TempDir t;
  const std::string fifo = t.fifo("pipe.yaml");
  expect_error_within(3, [&] { read_input_file(fifo, kMaxYamlBytes, "YAML"); }, {fifo, "FIFO"});
  expect_error_within(3, [&] { read_input_file("/dev/zero", kMaxUrdfBytes, "URDF"); },
                      {"/dev/zero", "character device"});
  expect_error_within(3, [&] { read_input_file(t.dir.string(), kMaxYamlBytes, "YAML"); },
                      {t.dir.string(), "directory"});
  fs::create_symlink("/dev/zero", t.dir / "zero.bin");
  const std::string zero = (t.dir / "zero.bin").string();
  expect_error_within(3, [&] { read_input_file(zero, kMaxCacheBytes, "cache file"); }, {zero, "character device"});
  expect_error_within(3, [&] { read_input_file((t.dir / "none").string(), 10, "YAML"); }, {"not found"});
}

TEST(InputFile, LimitsAreInTheMessages) {
  EXPECT_EQ(format_bytes(kMaxYamlBytes), "4 MiB");
  EXPECT_EQ(format_bytes(512), "512 bytes");
  EXPECT_EQ(quote_for_message("abc"), "'abc'");
  const std::string q = quote_for_message(std::string(1000, 'z'));
  EXPECT_LT(q.size(), 240u);
  EXPECT_NE(q.find("1000 characters"), std::string::npos) << q;
}

// The readers on top: URDF, config, object, YAML and cache files.
TEST(InputFile, ReadersRefuseSpecialAndHugeFiles) {
  TempDir t;
  const std::string limits = kSrc + "/robots/panda/panda.limits.yaml";
  expect_error_within(5, [&] { load_robot_model("/dev/zero", limits); }, {"/dev/zero", "not a regular file"});
  const std::string fifo_urdf = t.fifo("robot.urdf");
  expect_error_within(5, [&] { load_robot_model(fifo_urdf, limits); }, {fifo_urdf, "FIFO"});
  const std::string fifo_obj = t.fifo("object.yaml");
  expect_error_within(5, [&] { load_object_model(fifo_obj); }, {fifo_obj, "FIFO"});
  expect_error_within(5, [&] { YamlReader::load_file(t.dir.string()); }, {t.dir.string(), "directory"});
  // a config whose urdf is /dev/zero and one whose object is a FIFO
  std::string cfg = "robot:\n  urdf: /dev/zero\n  limits: " + limits + "\nobject: " + kSrc +
                    "/objects/ball.yaml\ntarget_box: {size: [0.33, 0.23], default_target: [0.9, 0.3, 0.2]}\n"
                    "plugins:\n  flight: {alias: flight/gravity}\n  feasibility: [{alias: feasibility/hedgehog}]\n"
                    "  trajectory: {alias: trajectory/jerk_limited}\n  effector: {alias: effector/finger}\n";
  const std::string c1 = t.write("zero_urdf.yaml", cfg);
  expect_error_within(5, [&] { make_setup(load_config(c1), SetupOptions{.progress = false}); }, {"/dev/zero"});
  const std::string fifo2 = t.fifo("ball.yaml");
  std::string cfg2 = cfg;
  cfg2.replace(cfg2.find("/dev/zero"), 9, kSrc + "/robots/panda/panda.urdf");
  cfg2.replace(cfg2.find(kSrc + "/objects/ball.yaml"), (kSrc + "/objects/ball.yaml").size(), fifo2);
  const std::string c2 = t.write("fifo_object.yaml", cfg2);
  expect_error_within(5, [&] { make_setup(load_config(c2), SetupOptions{.progress = false}); }, {fifo2, "FIFO"});
  // a YAML past the limit is refused before parsing (a 32 MB YAML cost 2 GB and 49 s)
  const std::string big = (t.dir / "big.yaml").string();
  {
    std::ofstream out(big);
    const std::string line = "# " + std::string(1022, 'x') + "\n";
    for (std::uintmax_t n = 0; n <= kMaxYamlBytes / line.size(); ++n) out << line;
  }
  expect_error_within(3, [&] { YamlReader::load_file(big); }, {big, "4 MiB"});
}

TEST(InputFile, CacheFilesThatAreNotRegularAreAMissWithTheReason) {
  TempDir t;
  const std::string path = (t.dir / "brt-x.bin").string();
  fs::create_symlink("/dev/zero", path);
  ::alarm(10);
  const CacheRead r = cache_read(path, "brt", 1, "x");
  ::alarm(0);
  EXPECT_FALSE(r.hit);
  EXPECT_NE(r.reason.find("character device"), std::string::npos) << r.reason;
  const std::string fifo = t.fifo("hedgehog-y.bin");
  ::alarm(10);
  const CacheRead f = cache_read(fifo, "hedgehog", 1, "y");
  ::alarm(0);
  EXPECT_FALSE(f.hit);
  EXPECT_NE(f.reason.find("FIFO"), std::string::npos) << f.reason;
}

// Duplicate keys anywhere a YamlReader reads a mapping.
TEST(InputFile, DuplicateYamlKeysAreRefused) {
  TempDir t;
  const std::string f = t.write("dup.yaml", "a: 1\nb:\n  c: 2\n  c: 3\n");
  YamlReader root = YamlReader::load_file(f);
  expect_error_within(3, [&] { root.child("b"); }, {f, "b.c", "duplicate key", "lines 3 and 4"});
  const std::string g = t.write("dup_top.yaml", "a: 1\na: 2\n");
  expect_error_within(3, [&] { YamlReader::load_file(g); }, {g, ": a: duplicate key", "lines 1 and 2"});
  // a config with a repeated top-level key
  const std::string cfg = t.write("dup_cfg.yaml", "robot: {urdf: a.urdf}\nrobot: {urdf: b.urdf}\n");
  expect_error_within(3, [&] { load_config(cfg); }, {cfg, "robot", "duplicate key"});
}
