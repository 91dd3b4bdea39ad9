// The generated robot assets (tools/gen_assets.cpp): they match the JSON they come from, parse with
// urdfdom, follow the URDF conventions the simulator relies on, and have valid inertias.

#include "catchsim/sim/trial.hpp"
#include "test_support.hpp"

#include "catchsim/throws/random.hpp"
#include "catchsim/robot/kinematics.hpp"
#include "catchsim/robot/links_spec.hpp"
#include "catchsim/tools/gen_assets.hpp"

#include <gtest/gtest.h>

#include <urdf_parser/urdf_parser.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>


namespace catchsim {
namespace {

namespace fs = std::filesystem;
using testing::asset;

const std::string kUrdf = "robot/ur10_ridgeback.urdf";

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

fs::path fresh_temp_dir(const std::string& name) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("catchsim_assets_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

assetgen::GeneratedFiles generate_committed() {
  return assetgen::generate_assets(asset("robot/ur10_ridgeback.json"), asset("robot/links.json"), asset("cups"));
}

const urdf::ModelInterface& urdf_model() {
  static const urdf::ModelInterfaceSharedPtr model = urdf::parseURDFFile(asset(kUrdf));
  if (!model) throw std::runtime_error("cannot parse " + asset(kUrdf));
  return *model;
}

Eigen::Isometry3d to_iso(const urdf::Pose& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() << p.position.x, p.position.y, p.position.z;
  X.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  return X;
}

Eigen::Vector3d to_vec(const urdf::Vector3& v) { return Eigen::Vector3d(v.x, v.y, v.z); }

/// World pose of a link, walking the URDF chain with joint positions taken by name.
Eigen::Isometry3d link_in_world(const urdf::ModelInterface& m, const std::string& link,
                                const JointVector& q) {
  const RobotModel& rm = testing::robot();
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  urdf::LinkConstSharedPtr l = m.getLink(link);
  while (l && l->parent_joint) {
    const urdf::Joint& j = *l->parent_joint;
    double qj = 0.0;
    for (int i = 0; i < kDof; ++i)
      if (rm.joints[static_cast<std::size_t>(i)].name == j.name) qj = q[i];
    Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
    if (j.type == urdf::Joint::REVOLUTE)
      motion.linear() = Eigen::AngleAxisd(qj, to_vec(j.axis)).toRotationMatrix();
    else if (j.type == urdf::Joint::PRISMATIC)
      motion.translation() = qj * to_vec(j.axis);
    X = to_iso(j.parent_to_joint_origin_transform) * motion * X;
    l = m.getLink(j.parent_link_name);
  }
  return X;
}

TEST(Assets, RegeneratingGivesTheCommittedFilesByteForByte) {
  const assetgen::GeneratedFiles files = generate_committed();
  const fs::path out = fresh_temp_dir("regen");
  assetgen::write_assets(out.string(), files);
  std::set<std::string> generated_meshes;
  for (const auto& [rel, content] : files) {
    const std::string committed = read_file(fs::path(asset(rel)));
    ASSERT_FALSE(committed.empty()) << asset(rel) << " is missing; regenerate the assets";
    EXPECT_EQ(read_file(out / rel), content) << rel << ": written file differs from memory";
    EXPECT_TRUE(committed == content)
        << asset(rel) << " has drifted from ur10_ridgeback.json / links.json. Regenerate: "
        << "catchsim_gen_assets --assets " << CATCHSIM_ASSETS_DIR;
    if (rel.rfind("robot/meshes/", 0) == 0) generated_meshes.insert(fs::path(rel).filename().string());
  }
  // No stale meshes left behind by an older generator.
  for (const auto& e : fs::directory_iterator(fs::path(asset("robot/meshes"))))
    EXPECT_TRUE(generated_meshes.count(e.path().filename().string()) == 1)
        << e.path() << " is not produced by the generator";
  fs::remove_all(out);
}

TEST(Assets, GenerationIsDeterministic) {
  EXPECT_TRUE(generate_committed() == generate_committed());
}

TEST(Assets, UrdfHasTheJsonJointsWithTheirTypesAxesAndLimits) {
  const RobotModel& rm = testing::robot();
  const LinksSpec links = load_links_spec(asset("robot/links.json"), rm);
  const urdf::ModelInterface& m = urdf_model();
  EXPECT_EQ(m.getName(), rm.name);
  ASSERT_TRUE(m.getRoot());
  EXPECT_EQ(m.getRoot()->name, "world");

  int moving = 0;
  for (const auto& [name, joint] : m.joints_) moving += joint->type != urdf::Joint::FIXED;
  EXPECT_EQ(moving, kDof);

  const char* children[kDof] = {"shoulder_link", "upper_arm_link", "forearm_link", "wrist_1_link",
                                "wrist_2_link",  "wrist_3_link",   "base_x_carriage", "base_link"};
  const Eigen::Vector3d axes[kDof] = {Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitZ(),
                                      Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitZ(),
                                      Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitZ(),
                                      Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY()};
  for (int i = 0; i < kDof; ++i) {
    const JointInfo& info = rm.joints[static_cast<std::size_t>(i)];
    SCOPED_TRACE(info.name);
    const urdf::JointConstSharedPtr j = m.getJoint(info.name);
    ASSERT_TRUE(j) << "no joint named " << info.name;
    EXPECT_EQ(j->type, info.type == JointType::Revolute ? urdf::Joint::REVOLUTE
                                                         : urdf::Joint::PRISMATIC);
    EXPECT_EQ(j->child_link_name, children[i]);
    EXPECT_LT((to_vec(j->axis) - axes[i]).norm(), 1e-15);
    ASSERT_TRUE(j->limits);
    // The hard stops: the hardware's range for the arm (links.json), holding the planner's limits.
    const std::array<double, 2> stops = i < kArmDof ? links.arm[static_cast<std::size_t>(i)].range
                                                    : std::array<double, 2>{info.limits.q_min, info.limits.q_max};
    EXPECT_NEAR(j->limits->lower, stops[0], 1e-11);
    EXPECT_NEAR(j->limits->upper, stops[1], 1e-11);
    EXPECT_LE(j->limits->lower, info.limits.q_min);
    EXPECT_GE(j->limits->upper, info.limits.q_max);
    EXPECT_NEAR(j->limits->velocity, info.limits.qd_max, 1e-11);
    EXPECT_GT(j->limits->effort, 0.0);
  }
  // The base must be able to push the whole robot at the hardware acceleration (2.5 m/s^2).
  double total_mass = 0.0;
  for (const auto& [name, link] : m.links_)
    if (link->inertial) total_mass += link->inertial->mass;
  EXPECT_GT(m.getJoint(rm.joints[kBaseX].name)->limits->effort, 2.5 * total_mass);
}

TEST(Assets, EveryReferencedMeshExistsAsARelativePath) {
  const urdf::ModelInterface& m = urdf_model();
  const fs::path dir = fs::path(asset(kUrdf)).parent_path();
  int meshes = 0;
  for (const auto& [name, link] : m.links_) {
    std::vector<urdf::GeometrySharedPtr> geometries;
    for (const auto& v : link->visual_array) geometries.push_back(v->geometry);
    for (const auto& c : link->collision_array) geometries.push_back(c->geometry);
    if (name != "world" && name != "base_x_carriage" && name != "cup") {
      EXPECT_FALSE(link->visual_array.empty()) << name << " has no visual";
    }
    for (const auto& g : geometries) {
      const auto mesh = std::dynamic_pointer_cast<urdf::Mesh>(g);
      if (!mesh) continue;
      ++meshes;
      EXPECT_EQ(mesh->filename.rfind("meshes/", 0), 0u) << name << ": " << mesh->filename;
      EXPECT_TRUE(fs::is_regular_file(dir / mesh->filename)) << name << ": " << mesh->filename;
    }
  }
  EXPECT_GE(meshes, 8);
}

TEST(Assets, MassesAndInertiasArePhysical) {
  const urdf::ModelInterface& m = urdf_model();
  EXPECT_FALSE(m.getLink("world")->inertial);
  for (const auto& [name, link] : m.links_) {
    if (name == "world" || name == "cup") continue;  // the cup link is a frame (below)
    SCOPED_TRACE(name);
    ASSERT_TRUE(link->inertial);
    const urdf::Inertial& in = *link->inertial;
    EXPECT_GT(in.mass, 0.0);
    Eigen::Matrix3d I;
    I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    const Eigen::Vector3d p = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I).eigenvalues();
    EXPECT_GT(p.minCoeff(), 0.0);
    for (int k = 0; k < 3; ++k)
      EXPECT_GE(p[(k + 1) % 3] + p[(k + 2) % 3], p[k] * (1.0 - 1e-12)) << "triangle inequality";
  }
  // REFERENCE.md section 1.
  const std::pair<const char*, double> masses[] = {
      {"arm_base", 4.0},      {"shoulder_link", 7.778}, {"upper_arm_link", 12.93},
      {"forearm_link", 3.87}, {"wrist_1_link", 1.96},   {"wrist_2_link", 1.96},
      {"wrist_3_link", 0.202}};
  for (const auto& [name, mass] : masses) EXPECT_DOUBLE_EQ(m.getLink(name)->inertial->mass, mass);
  EXPECT_NEAR(m.getLink("base_link")->inertial->mass, 195.0, 10.0);
}

TEST(Assets, UrdfLinkFramesAgreeWithDhForwardKinematics) {
  const RobotModel& rm = testing::robot();
  const urdf::ModelInterface& m = urdf_model();
  const char* links[kArmDof] = {"shoulder_link", "upper_arm_link", "forearm_link",
                                "wrist_1_link",  "wrist_2_link",   "wrist_3_link"};
  Rng rng(testing::test_seed(), 0, 11);
  for (int trial = 0; trial < testing::scaled(200); ++trial) {
    JointVector q;
    for (int i = 0; i < kDof; ++i) {
      const JointLimits& l = rm.limits(i);
      q[i] = rng.uniform(l.q_min, l.q_max);
    }
    const auto D = dh_frames_in_world(rm, q);
    for (int i = 0; i < kArmDof; ++i) {
      const Eigen::Isometry3d expected =
          D[static_cast<std::size_t>(i)] * Eigen::AngleAxisd(q[i], Eigen::Vector3d::UnitZ());
      EXPECT_LT((link_in_world(m, links[i], q).matrix() - expected.matrix()).norm(), 1e-9)
          << links[i] << " at trial " << trial;
    }
    const Eigen::Isometry3d cup = link_in_world(m, "cup", q);
    EXPECT_LT((cup.matrix() - D[6].matrix()).norm(), 1e-9) << "cup frame != D6 at trial " << trial;
    EXPECT_LT((arm_in_world(rm, q[kBaseX], q[kBaseY]).matrix() -
               link_in_world(m, "arm_base", q).matrix()).norm(), 1e-12);
    const Eigen::Isometry3d base = link_in_world(m, "base_link", q);
    EXPECT_LT((base.translation() - Eigen::Vector3d(q[kBaseX], q[kBaseY], 0.0)).norm(), 1e-12);
  }
}

TEST(Assets, TheCupLinkIsAFrameTheCupIsBuiltOn) {
  // The cup is not the robot's: the URDF carries its frame only, and the simulator builds the cup
  // there from its description (tests/cup_test.cpp).
  const urdf::LinkConstSharedPtr cup = urdf_model().getLink("cup");
  ASSERT_TRUE(cup);
  EXPECT_FALSE(cup->inertial);
  EXPECT_TRUE(cup->collision_array.empty());
  EXPECT_TRUE(cup->visual_array.empty());
}

TEST(Assets, BadLinksJsonIsRejectedNamingFileFieldAndValue) {
  const fs::path dir = fresh_temp_dir("bad");
  fs::create_directories(dir / "robot");
  fs::copy_file(asset("robot/ur10_ridgeback.json"), dir / "robot/ur10_ridgeback.json");
  std::string links = read_file(fs::path(asset("robot/links.json")));
  const std::string from = "\"mass\": 3.87";
  const auto at = links.find(from);
  ASSERT_NE(at, std::string::npos);
  links.replace(at, from.size(), "\"mass\": -3.5");
  const fs::path bad = dir / "robot/links.json";
  std::ofstream(bad, std::ios::binary) << links;

  try {
    assetgen::generate_assets((dir / "robot/ur10_ridgeback.json").string(), bad.string(), asset("cups"));
    FAIL() << "a negative mass was accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(bad.string()), std::string::npos) << what;
    EXPECT_NE(what.find("arm.elbow.mass"), std::string::npos) << what;
    EXPECT_NE(what.find("-3.5"), std::string::npos) << what;
  }

  std::string dir_arg = dir.string();
  char prog[] = "catchsim_gen_assets";
  char flag[] = "--assets";
  char* argv[] = {prog, flag, dir_arg.data()};
  EXPECT_EQ(assetgen::run_cli(3, argv), 1);
  EXPECT_FALSE(fs::exists(dir / kUrdf)) << "nothing is written on bad input";
  char* no_args[] = {prog};
  EXPECT_EQ(assetgen::run_cli(1, no_args), 2);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace catchsim

