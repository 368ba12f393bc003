// Regression tests of the fuzz suite's findings (issue 24): each input below made a reader crash,
// throw another exception type, give a misleading message or accept an absurd value before its
// fix. Inputs too large for the corpus are generated here.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "throwkit/cache.hpp"
#include "throwkit/config.hpp"
#include "throwkit/error.hpp"
#include "throwkit/robot_model.hpp"
#include "throwkit/yaml_reader.hpp"

using namespace throwkit;
namespace fs = std::filesystem;

namespace {
const std::string kSrc = THROWKIT_SOURCE_DIR;

std::string read(const std::string& p) {
  std::ifstream in(p);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
std::string write_temp(const std::string& name, const std::string& text) {
  const fs::path d = fs::path(THROWKIT_BINARY_DIR) / "fuzz_regressions";
  fs::create_directories(d);
  const fs::path p = d / name;
  std::ofstream(p, std::ios::binary) << text;
  return p.string();
}
std::string ball_config() {
  std::string s = read(kSrc + "/tests/fuzz/corpus/config/good-panda-ball.yaml");
  for (std::size_t at = s.find("@SRC@"); at != std::string::npos; at = s.find("@SRC@", at)) s.replace(at, 5, kSrc);
  return s;
}
std::string replaced(std::string s, const std::string& from, const std::string& to) {
  const std::size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}
// The message of the throwkit::Error `f` throws ("" and a test failure when it throws nothing or
// another type).
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "another exception type: " << e.what();
    return "";
  }
  ADD_FAILURE() << "no error";
  return "";
}
}  // namespace

// Found by Fuzz.UrdfLoader's repeated-token mutation: urdfdom's XML parser recursed once per
// nesting level and overflowed the stack (throwkit plan exited with SIGSEGV, 139).
TEST(FuzzRegression, DeeplyNestedUrdfIsAnErrorNotAStackOverflow) {
  const std::string urdf = replaced(read(kSrc + "/robots/panda/panda.urdf"), "</robot>",
                                    [] {
                                      std::string s;
                                      for (int i = 0; i < 1000000; ++i) s += "<x>";
                                      for (int i = 0; i < 1000000; ++i) s += "</x>";
                                      return s + "</robot>";
                                    }());
  const std::string p = write_temp("deep.urdf", urdf);
  const std::string msg = error_of([&] { load_robot_model(p, kSrc + "/robots/panda/panda.limits.yaml"); });
  EXPECT_NE(msg.find("nested more than 100 levels"), std::string::npos) << msg;
  EXPECT_NE(msg.find(p), std::string::npos) << msg;
  // quotes, comments and CDATA holding '<' or '>' do not count as elements
  const std::string tricky = replaced(read(kSrc + "/robots/panda/panda.urdf"), "</robot>",
                                      "<!-- <a><b><c> --><x name=\"a>b\" other='<y>'><![CDATA[<z><z>]]></x></robot>");
  EXPECT_NO_THROW(load_robot_model(write_temp("tricky.urdf", tricky), kSrc + "/robots/panda/panda.limits.yaml"));
}

// Found by Fuzz.ConfigReader (a duplicated digit run inside a path): fs::exists threw
// std::filesystem::filesystem_error ("File name too long") out of load_config.
TEST(FuzzRegression, OverlongPathIsAThrowkitError) {
  const std::string longname = "/tmp/" + std::string(5000, 'a') + ".urdf";
  const std::string cfg =
      write_temp("long_path.yaml", replaced(ball_config(), kSrc + "/robots/panda/panda.urdf", longname));
  const std::string msg = error_of([&] { load_config(cfg); });
  EXPECT_NE(msg.find("robot.urdf"), std::string::npos) << msg.substr(0, 400);
  EXPECT_NE(msg.find("File name too long"), std::string::npos) << msg.substr(0, 400);
  EXPECT_LT(msg.size(), 1000u) << "the path is quoted shortened";
  const std::string msg2 = error_of([&] { load_robot_model(longname, kSrc + "/robots/panda/panda.limits.yaml"); });
  EXPECT_NE(msg2.find("File name too long"), std::string::npos) << msg2.substr(0, 400);
}

// yaml-cpp's depth guard says "bad file" for a deeply nested document; the error now says what
// is wrong.
TEST(FuzzRegression, DeeplyNestedYamlSaysSo) {
  const std::string p = write_temp("deep.yaml", "a: " + std::string(5000, '[') + std::string(5000, ']') + "\n");
  const std::string msg = error_of([&] { YamlReader::load_file(p); });
  EXPECT_NE(msg.find("nested too deeply"), std::string::npos) << msg;
  EXPECT_EQ(msg.find("bad file"), std::string::npos) << msg;
}

// Found by Fuzz.LimitsReader: gravity [0, 0, -1e300] was accepted (RNEA then overflows).
TEST(FuzzRegression, AbsurdGravityIsRefused) {
  const std::string limits = replaced(read(kSrc + "/robots/panda/panda.limits.yaml"), "gravity: [0.0, 0.0, -9.81]",
                                      "gravity: [0.0, 0.0, -1e300]");
  const std::string p = write_temp("gravity.limits.yaml", limits);
  const std::string msg = error_of([&] { load_robot_model(kSrc + "/robots/panda/panda.urdf", p); });
  EXPECT_NE(msg.find("gravity"), std::string::npos) << msg;
  EXPECT_NE(msg.find("100"), std::string::npos) << msg;
}

// Found by the corpus's bad cases: a config's 1e9 m opening, a 1e300 m default target and a
// 1e300 m mounting box were accepted at load (the first two failed only at the first query).
TEST(FuzzRegression, AbsurdBoxTargetAndMountingAreRefusedAtLoad) {
  const std::string ball = ball_config();
  const struct {
    std::string from, to, key;
  } cases[] = {
      {"size: [0.33, 0.23]", "size: [1e9, 0.23]", "target_box.size"},
      {"default_target: [0.9, 0.3, -0.2]", "default_target: [1e300, 0.3, -0.2]", "target_box.default_target"},
      {"default_target: [0.9, 0.3, -0.2]", "default_target: [0.9, 0.3, -500]", "target_box.default_target"},
      {"size: [0.6, 0.6, 0.8]", "size: [0.6, 1e300, 0.8]", "mounting_surface.size"},
      {"center: [0.0, 0.0, -0.4]", "center: [0.0, 1e300, -0.4]", "mounting_surface.center"},
  };
  for (const auto& c : cases) {
    const std::string p = write_temp("absurd.yaml", replaced(ball, c.from, c.to));
    const std::string msg = error_of([&] { load_config(p); });
    EXPECT_NE(msg.find(c.key), std::string::npos) << c.to << ": " << msg;
  }
  EXPECT_NO_THROW(load_config(write_temp("ball.yaml", ball)));
}

// Found by Fuzz.ConfigReader (seed 7, iteration 3253: a '?' inserted before a key): a complex
// key made YamlReader::finish() throw YAML::TypedBadConversion instead of a throwkit::Error.
TEST(FuzzRegression, ComplexYamlKeyIsAThrowkitError) {
  for (const char* key : {"? default_target: [0.9, 0.3, -0.2]", "? [a, b]: 1", "? {a: 1}: 2"}) {
    const std::string p =
        write_temp("complex_key.yaml", replaced(ball_config(), "default_target: [0.9, 0.3, -0.2]", key));
    const std::string msg = error_of([&] { load_config(p); });
    EXPECT_NE(msg.find("not a name"), std::string::npos) << key << ": " << msg;
    EXPECT_NE(msg.find("target_box"), std::string::npos) << key << ": " << msg;
  }
}

// Found by Fuzz.UrdfLoader (seed 7: a duplicated <parent> line): joint 2 with two parents, of
// which urdfdom takes the first (panda_hand), closes a cycle above the tool link that never
// reaches the root; the walk up from the tool looped forever (throwkit plan hung).
TEST(FuzzRegression, UrdfJointCycleAboveTheToolIsAnError) {
  const std::string urdf = replaced(read(kSrc + "/robots/panda/panda.urdf"),
                                    "<joint name=\"panda_joint2\" type=\"revolute\">",
                                    "<joint name=\"panda_joint2\" type=\"revolute\">\n    <parent link=\"panda_hand\"/>");
  const std::string p = write_temp("cycle.urdf", urdf);
  const std::string msg = error_of([&] { load_robot_model(p, kSrc + "/robots/panda/panda.limits.yaml"); });
  EXPECT_NE(msg.find("cycle"), std::string::npos) << msg;
}

// A URDF of more than 1000 links (a chain of them would overflow the stack of the recursive
// link-tree walk) is refused before the walk.
TEST(FuzzRegression, UrdfWithTooManyLinksIsRefused) {
  std::string extra;
  std::string parent = "panda_hand";
  for (int i = 0; i < 1500; ++i) {
    const std::string name = "extra" + std::to_string(i);
    extra += "<link name=\"" + name + "\"/><joint name=\"j_" + name + "\" type=\"fixed\"><parent link=\"" + parent +
             "\"/><child link=\"" + name + "\"/></joint>\n";
    parent = name;
  }
  const std::string p = write_temp("many_links.urdf", replaced(read(kSrc + "/robots/panda/panda.urdf"), "</robot>", extra + "</robot>"));
  const std::string msg = error_of([&] { load_robot_model(p, kSrc + "/robots/panda/panda.limits.yaml"); });
  EXPECT_NE(msg.find("at most 1000"), std::string::npos) << msg;
}

// Found by tools/reliability_table.py: a directory given as the config said "file not found".
TEST(FuzzRegression, DirectoryAsTheConfigIsNamedAsOne) {
  const std::string dir = (fs::path(THROWKIT_BINARY_DIR) / "fuzz_regressions").string();
  fs::create_directories(dir);
  const std::string msg = error_of([&] { load_config(dir); });
  EXPECT_NE(msg.find("is a directory"), std::string::npos) << msg;
}

// Found by Fuzz.CacheReader under UBSan (seed 11): an empty array in a payload made
// ByteReader::get_bytes pass a null pointer to memcpy ("null pointer passed as argument 1").
// A count that would wrap pos + n around is a truncated payload, not a read past the end.
TEST(FuzzRegression, ByteReaderEmptyAndHugeReads) {
  std::vector<char> buf(16, 'x');
  ByteReader r(buf);
  std::vector<double> empty;
  EXPECT_NO_THROW(r.get_bytes(empty.data(), 0));
  (void)r.get<double>();
  char out[8];
  EXPECT_THROW(r.get_bytes(out, static_cast<std::size_t>(-4)), Error);
  EXPECT_NO_THROW(r.get_bytes(out, 8));
  EXPECT_TRUE(r.at_end());
}
