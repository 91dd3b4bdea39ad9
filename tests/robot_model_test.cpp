#include "catchsim/robot/robot_model.hpp"
#include "test_support.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>

namespace catchsim {
namespace {

using ::testing::HasSubstr;

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// The shipped description with one substring replaced, written to a temporary file.
std::string variant(const std::string& from, const std::string& to) {
  std::string text = read_file(testing::asset("robot/ur10_ridgeback.json"));
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << "fixture text not found: " << from;
  if (pos != std::string::npos) text.replace(pos, from.size(), to);
  const std::string path = ::testing::TempDir() + "robot_variant.json";
  std::ofstream(path) << text;
  return path;
}

void expect_error(const std::string& path, const std::string& fragment) {
  try {
    load_robot_model(path);
    ADD_FAILURE() << "expected InputError containing '" << fragment << "'";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr(path));
    EXPECT_THAT(e.what(), HasSubstr(fragment));
  }
}

TEST(RobotModel, ShippedDescriptionHasThePapersLimits) {
  const RobotModel& m = testing::robot();
  const double deg = kPi / 180.0;
  EXPECT_NEAR(m.limits(0).qd_max, 86 * deg, 1e-15);
  EXPECT_NEAR(m.limits(3).qd_max, 115 * deg, 1e-15);
  EXPECT_NEAR(m.limits(5).qd_max, 180 * deg, 1e-15);
  EXPECT_NEAR(m.limits(2).qdd_max, 458 * deg, 1e-15);
  EXPECT_EQ(m.limits(kBaseX).qd_max, 0.9);
  EXPECT_EQ(m.limits(kBaseY).qdd_max, 1.5);
  EXPECT_EQ(m.limits(kBaseX).q_min, -2.0);
  EXPECT_EQ(m.catch_space.radius, 1.36);
  EXPECT_EQ(m.catch_space.height, 2.0);
  EXPECT_EQ(m.dh.a2, -0.612);
  EXPECT_NEAR(m.q6_fixed, kPi / 2, 1e-15);
}

TEST(RobotModel, BadDescriptionsNameFileFieldAndValue) {
  expect_error(variant("\"qd_max_deg\": 86", "\"qd_max_deg\": -3"), "joints[0].qd_max_deg: must be finite and > 0, got -3");
  expect_error(variant("\"q_min\": -2.0", "\"q_min\": 3.0"), "joints[6]: q_min must be < q_max, got 3 >= 2");
  expect_error(variant("\"d4\": 0.163941", "\"d4\": 1e999"), "number overflow parsing '1e999'");
  expect_error(variant("\"radius\": 1.36", "\"radius\": 0"), "catch_space.radius: must be finite and > 0, got 0");
  expect_error(variant("\"radius\": 1.36", "\"radus\": 1.36"), "catch_space.radus: unknown field");
  expect_error(variant("\"type\": \"prismatic\"", "\"type\": \"planar\""), "must be \"revolute\" or \"prismatic\"");
  expect_error(variant("\"arm_deg\": [22.328", "\"arm_deg\": [\"x\""), "start.arm_deg[0]: must be a number");
  expect_error(variant("\"base\": [0.0, 0.0]", "\"base\": [0.0, 2.5]"), "base_y start 2.5 is outside");
  expect_error(variant("\"q6_fixed_deg\": 90.0", "\"q6_fixed_deg\": 400"), "q6_fixed_deg");
  expect_error(variant("\"tool_offset\": 0.06,", ""), "tool_offset: missing");
  expect_error(variant("\"joints\": [", "\"joints\": {"), "malformed JSON: ");
  expect_error(testing::asset("robot/does_not_exist.json"), "cannot open");
}

}  // namespace
}  // namespace catchsim
