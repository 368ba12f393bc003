// BRT cache: built on first use, loaded on the second; corrupt, truncated and stale files are
// rebuilt with a warning (and rewritten valid); the key changes with every input.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "throwkit/cache.hpp"
#include "unit/brt_test_util.hpp"

namespace throwkit {
namespace {
namespace fs = std::filesystem;

BrtParams small_params(const test::FlightFixture& f) {
  return load_brt_params(YamlReader(YAML::Load("{landing: {positions: 2, speeds: 3, angles: 4}, "
                                               "index: {z_step: 0.25, gamma_step_deg: 10, speed_step: 0.5}}"),
                                    "test", "brt"),
                         f.object, f.env);
}

class BrtCache : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = (fs::temp_directory_path() / ("throwkit_brt_cache_test_" + std::to_string(::getpid()))).string();
    fs::remove_all(dir);
    fx = test::make_flight("flight/drag", "ball");
    p = small_params(*fx);
    path = cache_path(dir, "brt", brt_cache_key(*fx->flight, p));
  }
  void TearDown() override { fs::remove_all(dir); }

  // Loads through the cache; returns the warning text printed on stderr.
  std::string load(std::shared_ptr<const Brt>& out) {
    ::testing::internal::CaptureStderr();
    out = build_or_load_brt(*fx->flight, p, dir, false);
    return ::testing::internal::GetCapturedStderr();
  }
  void expect_rebuilt_with_warning(const char* what) {
    std::shared_ptr<const Brt> b;
    const std::string err = load(b);
    EXPECT_NE(err.find("warning"), std::string::npos) << what << ": no warning, stderr: " << err;
    EXPECT_NE(err.find("rebuilding"), std::string::npos) << err;
    ASSERT_TRUE(b);
    EXPECT_EQ(b->size(), reference->size());
    EXPECT_TRUE(cache_read(path, "brt", kBrtFormatVersion, b->key()).hit) << what << ": not rewritten";
  }
  std::vector<char> file_bytes() {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }
  void write_bytes(const std::vector<char>& b) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(b.data(), static_cast<std::streamsize>(b.size()));
  }
  void build_reference() {
    std::string err = load(reference);
    EXPECT_EQ(err, "") << "first build of a missing file must be silent";
    ASSERT_TRUE(fs::exists(path));
  }

  std::string dir, path;
  std::shared_ptr<test::FlightFixture> fx;
  BrtParams p;
  std::shared_ptr<const Brt> reference;
};

TEST_F(BrtCache, BuildsThenLoadsIdentically) {
  build_reference();
  std::shared_ptr<const Brt> again;
  EXPECT_EQ(load(again), "");
  ASSERT_EQ(again->size(), reference->size());
  for (std::size_t i = 0; i < again->size(); ++i) {
    ASSERT_EQ(again->states()[i].r, reference->states()[i].r);
    ASSERT_EQ(again->states()[i].zd, reference->states()[i].zd);
  }
  const auto q1 = again->required_speed(-1.2, 0.4, 0.8), q2 = reference->required_speed(-1.2, 0.4, 0.8);
  EXPECT_EQ(q1.status, q2.status);
  EXPECT_EQ(q1.speed, q2.speed);
}

TEST_F(BrtCache, CorruptFileIsRebuilt) {
  build_reference();
  auto b = file_bytes();
  b[b.size() / 2] ^= 0x5a;  // flip bits in the payload: checksum mismatch
  write_bytes(b);
  expect_rebuilt_with_warning("corrupt");
}

TEST_F(BrtCache, TruncatedFileIsRebuilt) {
  build_reference();
  auto b = file_bytes();
  b.resize(b.size() - 100);
  write_bytes(b);
  expect_rebuilt_with_warning("truncated");
  b.resize(20);  // inside the header
  write_bytes(b);
  expect_rebuilt_with_warning("truncated header");
}

TEST_F(BrtCache, StaleFileIsRebuilt) {
  build_reference();
  // Same path, but written for other inputs (another key) or by another format version.
  cache_write(path, "brt", kBrtFormatVersion, "0123456789abcdef0123456789abcdef",
              reference->serialize());
  expect_rebuilt_with_warning("stale key");
  cache_write(path, "brt", kBrtFormatVersion + 1, reference->key(), reference->serialize());
  expect_rebuilt_with_warning("old version");
}

TEST_F(BrtCache, ValidHeaderWithMalformedPayloadIsRebuilt) {
  build_reference();
  std::vector<char> junk(64, '\x7f');  // checksum right, content nonsense
  cache_write(path, "brt", kBrtFormatVersion, reference->key(), junk);
  expect_rebuilt_with_warning("malformed payload");
}

// Issue 24: a payload of NaN with a recomputed (valid) checksum is refused by content and rebuilt.
TEST_F(BrtCache, NanPayloadWithAValidChecksumIsRebuilt) {
  build_reference();
  std::vector<char> payload = reference->serialize();
  // the index nodes are the payload's tail (4 floats each): fill them with NaN
  const std::size_t tail = std::min<std::size_t>(payload.size() / 2, 16 * 64);
  const float nan = std::nanf("");
  for (std::size_t k = payload.size() - tail; k + 4 <= payload.size(); k += 4) std::memcpy(&payload[k], &nan, 4);
  EXPECT_THROW(Brt::deserialize(payload), Error);
  cache_write(path, "brt", kBrtFormatVersion, reference->key(), payload);
  expect_rebuilt_with_warning("NaN payload");
}

// kill -9 in the middle of a write leaves path.tmp.<pid>: the next run removes it (its writer is
// gone), and keeps the temporary file of a process that is alive (this one).
TEST_F(BrtCache, StaleTemporaryFilesAreRemovedAtTheNextStart) {
  build_reference();
  pid_t dead = 0;
  if (pid_t c = ::fork(); c == 0) {
    ::_exit(0);
  } else {
    ::waitpid(c, nullptr, 0);
    dead = c;  // reaped: no such process now
  }
  const std::string stale = path + ".tmp." + std::to_string(dead);
  const std::string live = path + ".tmp." + std::to_string(::getpid()) + "x";  // not a pid suffix: kept
  const std::string mine = cache_path(dir, "hedgehog", "k") + ".tmp." + std::to_string(::getpid());
  for (const auto& f : {stale, live, mine}) std::ofstream(f) << std::string(1000, 'x');
  std::shared_ptr<const Brt> b;
  EXPECT_EQ(load(b), "");
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_TRUE(fs::exists(live));
  EXPECT_TRUE(fs::exists(mine));
}

// A cache that cannot be written (here: its folder would have to be created under a regular
// file, which fails for root too) warns and keeps the BRT in memory; a directory where the cache
// file should be is a clear warning naming it, and the BRT is still built.
TEST_F(BrtCache, UnwritableCacheWarnsAndKeepsTheBrt) {
  fs::create_directories(dir);
  std::ofstream(dir + "/file") << "x";
  ::testing::internal::CaptureStderr();
  auto b = build_or_load_brt(*fx->flight, p, dir + "/file/sub", false);
  std::string err = ::testing::internal::GetCapturedStderr();
  ASSERT_TRUE(b);
  EXPECT_GT(b->size(), 0u);
  EXPECT_NE(err.find("warning"), std::string::npos) << err;
  fs::create_directories(path);  // a directory at the cache file's path
  ::testing::internal::CaptureStderr();
  b = build_or_load_brt(*fx->flight, p, dir, false);
  err = ::testing::internal::GetCapturedStderr();
  ASSERT_TRUE(b);
  EXPECT_NE(err.find("is a directory"), std::string::npos) << err;
}

// Issue 24: the pollen filter's drag BRT (a light, large box: backward flights speed up without
// bound) held NaN states, so every run called its cache file corrupt and rebuilt it. Built once,
// it is then a silent cache hit, and every state is finite and within the velocity bounds.
TEST(BrtPollen, BuiltOnceThenLoadedFromTheCache) {
  const std::string dir =
      (fs::temp_directory_path() / ("throwkit_brt_pollen_" + std::to_string(::getpid()))).string();
  fs::remove_all(dir);
  auto fx = test::make_flight("flight/drag", "pollen_filter");
  const BrtParams p = test::default_params(*fx);
  ::testing::internal::CaptureStderr();
  auto first = build_or_load_brt(*fx->flight, p, dir, false);
  std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(err, "");
  EXPECT_EQ(first->content_problem(), "");
  for (const auto& s : first->states()) {
    ASSERT_TRUE(std::isfinite(s.r) && std::isfinite(s.z) && std::isfinite(s.speed));
    ASSERT_LE(std::abs(s.rd), p.max_rdot);
    ASSERT_LE(std::abs(s.zd), p.max_zdot);
  }
  ::testing::internal::CaptureStderr();
  auto second = build_or_load_brt(*fx->flight, p, dir, false);
  err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(err, "") << "the second run must load the cache silently";
  EXPECT_EQ(second->size(), first->size());
  fs::remove_all(dir);
}

// An object of 1e-12 kg with drag (k = 8e8 1/m): its flights need ~k |v| t integrator steps
// (the BRT took minutes to hours); the drag model refuses it when configured, naming the limit,
// and a drag constant just under the limit still integrates within the per-call step bound.
TEST(FlightDrag, StiffDragIsABoundedError) {
  const auto t0 = std::chrono::steady_clock::now();
  try {
    test::make_flight("flight/drag", "ball", "{mass: 1.0e-12}");
    ADD_FAILURE() << "no error for a 1e-12 kg object";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("1000"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("mass"), std::string::npos) << e.what();
  }
  // k = 1.204 * 0.47 * 2.827e-3 / (2 m) = 990 1/m at m = 8.08e-7 kg: accepted, a 1 s flight at
  // 3 m/s integrates (forwards and backwards) or fails with the step bound, never hangs
  auto fx = test::make_flight("flight/drag", "ball", "{mass: 8.08e-7}");
  ::alarm(60);  // watchdog: a hang fails the test instead of stalling ctest
  ObjectState s;
  s.v = {3.0, 0.0, 2.0};
  for (double t : {1.0, -1.0}) {
    try {
      fx->flight->propagate(s, t);
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("integration steps"), std::string::npos) << e.what();
    }
  }
  ::alarm(0);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 30.0);
}

TEST(BrtCacheKey, ChangesWithEveryInput) {
  auto drag = test::make_flight("flight/drag", "ball");
  const BrtParams p = small_params(*drag);
  const std::string k0 = brt_cache_key(*drag->flight, p);
  EXPECT_EQ(k0, brt_cache_key(*test::make_flight("flight/drag", "ball")->flight, p));
  // Flight model alias and its parameters.
  EXPECT_NE(k0, brt_cache_key(*test::make_flight("flight/gravity", "ball")->flight, p));
  EXPECT_NE(k0, brt_cache_key(*test::make_flight("flight/drag", "ball", "{drag_coefficient: 0.5}")->flight, p));
  EXPECT_NE(k0, brt_cache_key(*test::make_flight("flight/drag", "ball", "{mass: 0.11}")->flight, p));
  EXPECT_NE(k0, brt_cache_key(*test::make_flight("flight/drag", "ball", "{air_density: 1.1}")->flight, p));
  // Landing set and the other BRT parameters; the object.
  BrtParams q = p;
  q.landing.speed_max += 0.1;
  EXPECT_NE(k0, brt_cache_key(*drag->flight, q));
  q = p;
  q.horizon = 0.9;
  EXPECT_NE(k0, brt_cache_key(*drag->flight, q));
  q = p;
  q.object_description += " ";
  EXPECT_NE(k0, brt_cache_key(*drag->flight, q));
}

}  // namespace
}  // namespace throwkit
