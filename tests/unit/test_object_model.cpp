// ObjectModel: the four deliverable objects load with the fact-sheet values; malformed object
// YAMLs give errors naming the file and key.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "throwkit/error.hpp"
#include "throwkit/object_model.hpp"

using namespace throwkit;
namespace fs = std::filesystem;

namespace {
std::string obj(const std::string& name) {
  return std::string(THROWKIT_SOURCE_DIR) + "/objects/" + name + ".yaml";
}

void expect_error(const std::string& yaml, const std::vector<std::string>& needles) {
  const fs::path f = fs::temp_directory_path() /
                     ("throwkit_obj_" + std::to_string(::getpid()) + "_" +
                      ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".yaml");
  std::ofstream(f) << yaml;
  try {
    load_object_model(f.string());
    ADD_FAILURE() << "no error for:\n" << yaml;
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(f.string()), std::string::npos) << msg;
    for (const auto& n : needles) EXPECT_NE(msg.find(n), std::string::npos) << "lacks '" << n << "': " << msg;
  }
  fs::remove(f);
}

const std::string kGood =
    "shape: box\nmass: 0.1\nsize: [0.1, 0.2, 0.3]\ndrag_coefficient: 1.0\nreference_area: 0.02\n"
    "grasp: {xyz: [0, 0, 0.01], rpy: [0, 0, 0]}\nrelease_delay: {nominal: 0.09, min: 0.04, max: 0.14}\n";
}  // namespace

TEST(ObjectModel, DeliverableObjects) {
  const ObjectModel ball = load_object_model(obj("ball"));
  EXPECT_EQ(ball.shape, ObjectModel::Shape::Sphere);
  EXPECT_EQ(ball.mass, 0.100);
  EXPECT_EQ(ball.size, Eigen::Vector3d::Constant(0.060));
  EXPECT_NEAR(ball.reference_area, M_PI * 0.03 * 0.03, 1e-6);
  EXPECT_EQ(ball.drag_coefficient, 0.47);
  EXPECT_TRUE(ball.grasp.isApprox(Eigen::Isometry3d::Identity()));
  EXPECT_NEAR(ball.half_size(), 0.03, 1e-15);

  struct Box {
    const char* name;
    double m, x, y, z, area;
  } boxes[] = {{"cardboard_box", 0.120, 0.080, 0.065, 0.060, 0.080 * 0.065},
               {"pollen_filter", 0.050, 0.150, 0.100, 0.045, 0.150 * 0.100},
               {"dishwasher_filter", 0.140, 0.170, 0.100, 0.100, 0.170 * 0.100}};
  for (const auto& b : boxes) {
    const ObjectModel o = load_object_model(obj(b.name));
    EXPECT_EQ(o.name, b.name);
    EXPECT_EQ(o.shape, ObjectModel::Shape::Box);
    EXPECT_EQ(o.mass, b.m) << b.name;
    EXPECT_EQ(o.size, Eigen::Vector3d(b.x, b.y, b.z)) << b.name;
    EXPECT_EQ(o.drag_coefficient, 1.05) << b.name;
    EXPECT_NEAR(o.reference_area, b.area, 1e-12) << b.name;
    EXPECT_EQ(o.release_delay_min, 0.04);
    EXPECT_EQ(o.release_delay_max, 0.14);
  }
  // Cardboard box: its 60 mm side lies along the finger axis (tool y).
  const ObjectModel cb = load_object_model(obj("cardboard_box"));
  EXPECT_NEAR(std::abs((cb.grasp.linear() * Eigen::Vector3d::UnitZ()).y()), 1.0, 1e-12);
  // Suction-held filters: centre half the thickness along tool z.
  EXPECT_NEAR(load_object_model(obj("pollen_filter")).grasp.translation().z(), 0.0225, 1e-15);
  EXPECT_NEAR(load_object_model(obj("dishwasher_filter")).grasp.translation().z(), 0.05, 1e-15);
}

TEST(ObjectModel, GoodTemplateLoads) {
  const fs::path f = fs::temp_directory_path() / ("throwkit_obj_good_" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(f) << kGood;
  const ObjectModel o = load_object_model(f.string());
  EXPECT_EQ(o.grasp.translation().z(), 0.01);
  fs::remove(f);
}

TEST(ObjectModel, Errors) {
  auto with = [](const std::string& from, const std::string& to) {
    std::string s = kGood;
    s.replace(s.find(from), from.size(), to);
    return s;
  };
  expect_error(kGood + "colour: red\n", {"colour", "unknown key"});
  expect_error(with("grasp: {xyz", "grasp: {xzy"), {"grasp.xzy", "unknown key"});
  expect_error(with("mass: 0.1", "mass: 0"), {"mass", "> 0"});
  expect_error(with("mass: 0.1", "mass: -1"), {"mass"});
  expect_error(with("mass: 0.1\n", ""), {"mass", "missing"});
  expect_error(with("shape: box", "shape: cone"), {"shape", "cone"});
  expect_error(with("drag_coefficient: 1.0", "drag_coefficient: -0.1"), {"drag_coefficient"});
  expect_error(with("reference_area: 0.02", "reference_area: 0"), {"reference_area"});
  expect_error(with("size: [0.1, 0.2, 0.3]", "size: [0.1, 0.2]"), {"size", "expected 3"});
  expect_error(with("size: [0.1, 0.2, 0.3]", "size: [0.1, -0.2, 0.3]"), {"size[1]"});
  expect_error(with("shape: box", "shape: sphere"), {"size", "diameter"});
  expect_error(with("min: 0.04, max: 0.14", "min: 0.15, max: 0.14"), {"release_delay", "min <= nominal <= max"});
  expect_error(with("nominal: 0.09", "nominal: 0.2"), {"release_delay"});
  expect_error(with("nominal: 0.09", "nominal: -1"), {"release_delay.nominal"});
  try {
    load_object_model("/nonexistent/object.yaml");
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/object.yaml"), std::string::npos);
  }
}

// Issue 24: absurd values are refused with the bound in the message (a 100 s release delay, a
// 1e9 m object, a 1e6 kg object), and a key given twice is refused (yaml-cpp keeps both pairs; a
// lookup silently took the first).
TEST(ObjectModel, AbsurdValuesAndDuplicateKeys) {
  auto with = [](const std::string& from, const std::string& to) {
    std::string s = kGood;
    s.replace(s.find(from), from.size(), to);
    return s;
  };
  expect_error(with("nominal: 0.09, min: 0.04, max: 0.14", "nominal: 50, min: 0.04, max: 100"),
               {"release_delay.max", "100", "2"});
  expect_error(with("size: [0.1, 0.2, 0.3]", "size: [0.1, 1e9, 0.3]"), {"size[1]", "1000000000", "5 m"});
  expect_error("shape: sphere\nmass: 0.1\nsize: 1e9\ndrag_coefficient: 0.47\nreference_area: 0.02\n",
               {"size", "5 m"});
  expect_error(with("mass: 0.1", "mass: 1e6"), {"mass", "1000 kg"});
  expect_error(with("mass: 0.1", "mass: 1e-12"), {"mass", "1e-06"});
  expect_error(with("mass: 0.1\n", "mass: 0.1\nmass: 0.5\n"), {"mass", "duplicate key", "lines 2 and 3"});
  expect_error(with("rpy: [0, 0, 0]}", "rpy: [0, 0, 0], rpy: [1, 0, 0]}"), {"grasp", "rpy", "duplicate key"});
  // a 50 000-character scalar is quoted only in part
  const std::string huge(50000, '7');
  const fs::path f = fs::temp_directory_path() / ("throwkit_obj_huge_" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(f) << with("mass: 0.1", "mass: x" + huge);
  try {
    load_object_model(f.string());
    ADD_FAILURE() << "no error for a 50 000-character mass";
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_LT(msg.size(), 600u) << msg.substr(0, 600);
    EXPECT_NE(msg.find("50001 characters"), std::string::npos) << msg.substr(0, 600);
  }
  fs::remove(f);
}
