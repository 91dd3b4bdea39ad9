// The scene catchsim bench-peers hands to other simulators: its URDF is the description the world
// is built from (read back by catchsim's own URDF reader: the same links, joints, inertials and
// collision shapes, the bottle's hull pieces among them), and its commands are the trial's, one per
// physics step, so that played open loop they move the cup as the trial did.
#include "catchsim/sim/peer_scene.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <filesystem>

namespace catchsim {
namespace {

using testing::robot;
using testing::robot_description;
using testing::robot_with_cup;
using testing::use_ball_and_cup;

TrialConfig bottle_trial() {
  TrialConfig c;
  use_ball_and_cup(c, "tennis", "bottle_top");
  return c;
}

TEST(PeerScene, ItsUrdfReadsBackAsTheDescriptionTheWorldIsBuiltFrom) {
  const TrialConfig c = bottle_trial();
  const RobotDescription d = robot_with_cup(c);
  const std::string dir = ::testing::TempDir() + "peer_scene_urdf";
  std::filesystem::create_directories(dir + "/meshes");
  const std::string urdf = peer_urdf(d, dir);
  const RobotDescription back = parse_robot_description(urdf, "peer.urdf", dir);
  ASSERT_EQ(back.links.size(), d.links.size());
  ASSERT_EQ(back.joints.size(), d.joints.size());
  int hulls = 0;
  for (std::size_t i = 0; i < d.links.size(); ++i) {
    const LinkDescription &a = d.links[i], &b = back.links[i];
    EXPECT_EQ(a.name, b.name);
    EXPECT_NEAR(a.mass, b.mass, 1e-9 * a.mass);
    EXPECT_TRUE(a.inertia.isApprox(b.inertia, 1e-8) || a.mass == 0.0) << a.name;
    EXPECT_TRUE(a.X_LI.isApprox(b.X_LI, 1e-9)) << a.name;
    ASSERT_EQ(a.collisions.size(), b.collisions.size()) << a.name;
    for (std::size_t k = 0; k < a.collisions.size(); ++k) {
      const Shape &s = a.collisions[k], &t = b.collisions[k];
      EXPECT_TRUE(s.X_LS.isApprox(t.X_LS, 1e-9)) << a.name << " shape " << k;
      EXPECT_TRUE(s.box_size.isApprox(t.box_size, 1e-9)) << a.name << " shape " << k;
      EXPECT_NEAR(s.radius, t.radius, 1e-9);
      EXPECT_NEAR(s.length, t.length, 1e-9);
      if (s.type != ShapeType::Mesh || !s.mesh) continue;
      ++hulls;
      // The OBJ holds the hull's corners: every one of them a point of the piece.
      ASSERT_EQ(t.type, ShapeType::Mesh);
      const Mesh& m = t.mesh ? *t.mesh : load_mesh(t.mesh_path);
      ASSERT_FALSE(m.vertices.empty());
      for (const Eigen::Vector3f& v : m.vertices) {
        double nearest = 1.0;
        for (const Eigen::Vector3f& p : s.mesh->vertices) nearest = std::min(nearest, static_cast<double>((v - p).norm()));
        EXPECT_LT(nearest, 1e-7);
      }
    }
  }
  EXPECT_GT(hulls, 8) << "the bottle's shoulder is hull pieces";
  for (std::size_t j = 0; j < d.joints.size(); ++j) {
    const JointDescription &a = d.joints[j], &b = back.joints[j];
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(a.kind, b.kind);
    EXPECT_TRUE(a.X_PJ.isApprox(b.X_PJ, 1e-9)) << a.name;
    EXPECT_TRUE(a.axis.isApprox(b.axis, 1e-9)) << a.name;
    EXPECT_DOUBLE_EQ(a.effort, b.effort);
    EXPECT_DOUBLE_EQ(a.lower, b.lower);
    EXPECT_DOUBLE_EQ(a.upper, b.upper);
  }
}

class CupPath final : public TrialObserver {
 public:
  explicit CupPath(int link) : link_(link) {}
  void step(long /*step*/, const StepRecord& /*s*/, const World& world) override {
    cup.push_back(world.link_frame(link_).translation());
  }
  std::vector<Eigen::Vector3d> cup;

 private:
  int link_;
};

TEST(PeerScene, ItsCommandsPlayedOpenLoopMoveTheCupAsTheTrialDid) {
  const TrialConfig c = bottle_trial();
  const Throw t = nominal_throw(robot());
  const PeerScene scene = record_peer_scene(robot(), robot_description(), c, t);
  CupPath path(robot_description().link_index(c.world.cup_link));
  run_trial(robot(), robot_description(), c, t, &path);
  ASSERT_EQ(scene.commands.size(), path.cup.size());
  // The vectors are in JointVector order, and the scene names that order.
  ASSERT_EQ(scene.joints.size(), static_cast<std::size_t>(kDof));
  for (int k = 0; k < kDof; ++k) EXPECT_EQ(scene.joints[static_cast<std::size_t>(k)], robot().joints[static_cast<std::size_t>(k)].name);
  EXPECT_EQ(scene.joints.front(), "shoulder_pan");
  EXPECT_EQ(scene.joints.back(), "base_y");
  EXPECT_EQ(scene.world.contact.physics_dt, scene.world.dt);
  EXPECT_EQ(scene.world.contact.finest_physics_dt, scene.world.dt);
  EXPECT_FALSE(scene.world.ball.drag);
  const PeerRun run = run_peer_scene(scene, robot());
  ASSERT_EQ(run.cup.size(), scene.commands.size() + 1);
  // The observer sees the cup before each step, the run after it: run.cup[i] is path.cup[i]'s time.
  double worst = 0.0;
  for (std::size_t i = 0; i < path.cup.size(); ++i) worst = std::max(worst, (run.cup[i] - path.cup[i]).norm());
  EXPECT_LT(worst, 2e-3) << "the cup open loop against the trial's, m";
  double moved = 0.0;
  for (const Eigen::Vector3d& p : run.cup) moved = std::max(moved, (p - run.cup.front()).norm());
  EXPECT_GT(moved, 0.05) << "the cup moved to the catch, m";
  const PeerRun again = run_peer_scene(scene, robot());
  EXPECT_EQ(again.ball, run.ball);
  EXPECT_EQ(again.cup, run.cup);
}

}  // namespace
}  // namespace catchsim
