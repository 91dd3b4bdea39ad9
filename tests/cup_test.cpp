// The cup's description is the cup: the physics builds its collision shapes, visual and mass from
// it, and nothing else decides its shape (assets/cups/).

#include "catchsim/record/replay_tools.hpp"
#include "catchsim/sim/cup.hpp"
#include "catchsim/sim/trial.hpp"
#include "catchsim/sim/world.hpp"
#include "catchsim/replays/replay.hpp"
#include "test_support.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <cmath>

namespace catchsim {
namespace {

using ::testing::HasSubstr;

const char* const kCups[] = {"lined_cup", "bottle_bottom", "bottle_top"};

CupDescription cup(const std::string& name) { return load_cup(testing::asset("cups/" + name + ".json")); }

/// The URDF a recording made before cups were described carries, with the lined cup in it.
RobotDescription urdf_with_its_own_cup() {
  const replay::Replay r =
      replay::read(std::string(CATCHSIM_ASSETS_DIR) + "/../replays/golden/ds_nominal_caught.mcap");
  return parse_robot_description(r.urdf, "golden robot.urdf", testing::asset("robot"));
}

// The lined cup is the cup the URDF used to carry, piece for piece.
TEST(Cup, TheLinedCupIsTheCupTheUrdfCarriedBefore) {
  const RobotDescription old = urdf_with_its_own_cup();
  const LinkDescription& was = old.links[static_cast<std::size_t>(old.link_index("cup"))];
  const std::vector<CupPiece> now = cup("lined_cup").shape.pieces();
  ASSERT_EQ(was.collisions.size(), now.size());
  for (std::size_t i = 0; i < now.size(); ++i) {
    const Shape& s = was.collisions[i];
    EXPECT_LT((s.X_LS.matrix() - now[i].X_CP.matrix()).norm(), 1e-9) << i;
    if (now[i].type == CupPiece::Type::Box) {
      EXPECT_LT((s.box_size - now[i].box_size).norm(), 1e-9) << i;
    }
    if (now[i].type == CupPiece::Type::Cylinder) {
      EXPECT_NEAR(s.radius, now[i].radius, 1e-12);
      EXPECT_NEAR(s.length, now[i].length, 1e-12);
    }
  }
}

// Each piece's inner face lies on the inside's profile, and a resting ball is inside the cup.
TEST(Cup, EveryShippedCupHasAnInsideItsPiecesBound) {
  const double ball = load_ball_params(testing::asset("balls/tennis.json")).radius;
  for (const char* name : kCups) {
    SCOPED_TRACE(name);
    const CupShape c = cup(name).shape;
    EXPECT_NO_THROW(c.validate(ball, name));
    int walls = 0;
    for (const CupPiece& p : c.pieces()) {
      if (p.type != CupPiece::Type::Box) continue;
      ++walls;
      const Eigen::Vector3d centre = p.X_CP.translation();
      EXPECT_NEAR(std::hypot(centre.x(), centre.y()) - 0.5 * p.box_size.x(), c.inner_radius, 1e-12);
      EXPECT_NEAR(centre.z() + 0.5 * p.box_size.z(), c.rim, 1e-12) << "the wall ends at the rim";
    }
    EXPECT_EQ(walls, c.segments);
    // Where the ball comes to rest on the axis: on the base, or where the shoulder's cone is as
    // narrow as the ball (its wall at the cone's slant).
    double rest = c.bottom + ball;
    if (c.kind == CupKind::BottleTop) {
      const double slope = (c.inner_radius - c.neck_radius) / c.shoulder_length;
      const double at = ball * std::sqrt(1.0 + slope * slope);  // the inside's radius where the ball touches
      rest = c.bottom + c.neck_length + (at - c.neck_radius) / slope;
    }
    EXPECT_TRUE(c.inside(Eigen::Vector3d(0, 0, rest + 1e-3))) << "at rest " << rest;
    EXPECT_FALSE(c.inside(Eigen::Vector3d(0, 0, c.rim + 1e-3)));
    EXPECT_FALSE(c.inside(Eigen::Vector3d(c.inner_radius + 1e-3, 0, 0.5 * (rest + c.rim))));
    const CupMass m = c.mass_properties();
    EXPECT_NEAR(m.mass, c.mass, 1e-12);
    EXPECT_NEAR(m.com.head<2>().norm(), 0.0, 1e-12) << "on the axis";
    const Eigen::Vector3d moments = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(m.inertia).eigenvalues();
    EXPECT_GT(moments.minCoeff(), 0.0);
  }
}

// The world carries the description's cup: its shapes, its visual, and its mass on the link.
TEST(Cup, TheRobotCarriesTheCupItsDescriptionBuilds) {
  const RobotDescription& bare = testing::robot_description();
  const int link = bare.link_index("cup");
  ASSERT_GE(link, 0);
  EXPECT_TRUE(bare.links[static_cast<std::size_t>(link)].collisions.empty()) << "the URDF's cup link is a frame";
  for (const char* name : kCups) {
    const CupDescription c = cup(name);
    const RobotDescription d = with_cup(bare, c, "cup");
    const LinkDescription& L = d.links[static_cast<std::size_t>(link)];
    EXPECT_EQ(L.collisions.size(), c.shape.pieces().size()) << name;
    ASSERT_EQ(L.visuals.size(), 1u) << name;
    ASSERT_TRUE(L.visuals[0].mesh) << name;
    EXPECT_GT(L.visuals[0].mesh->indices.size(), 300u) << name;
    EXPECT_NEAR(L.mass, c.shape.mass, 1e-12) << name;
    ASSERT_TRUE(L.surface);
    EXPECT_EQ(L.surface->material, c.surface.material);
    World world(d, testing::robot(), WorldParams{});  // Bullet takes its shapes and mass
  }
}

// A URDF whose cup link has its own shapes must describe the same cup, or it is refused naming
// both; the same cup is rebuilt from the description.
TEST(Cup, AUrdfCupThatDisagreesWithTheDescriptionIsRefused) {
  const RobotDescription old = urdf_with_its_own_cup();
  EXPECT_NO_THROW(with_cup(old, cup("lined_cup"), "cup"));
  try {
    with_cup(old, cup("bottle_bottom"), "cup");
    ADD_FAILURE() << "a URDF cup unlike the description was accepted";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("link 'cup': its collision shapes reach 0.056"));
    EXPECT_THAT(e.what(), HasSubstr("(trial.cup, bottle_bottom) reaches 0.05"));
    EXPECT_THAT(e.what(), HasSubstr("0.159"));
  }
  CupDescription own = cup("lined_cup");
  own.shape.kind = CupKind::Urdf;
  const RobotDescription kept = with_cup(old, own, "cup");
  EXPECT_EQ(kept.links[static_cast<std::size_t>(kept.link_index("cup"))].collisions.size(), 17u)
      << "kind urdf keeps the URDF's own shapes";
}

// The description decides the physics: a wider cup takes a ball that strikes a narrower one's rim
// (the nominal throw aimed 4 cm off by a calibration error), and a cup the ball cannot enter is
// refused.
TEST(Cup, ItsDiameterChangesTheOutcome) {
  const RobotModel& m = testing::robot();
  TrialConfig c;
  testing::use_ball_and_cup(c);
  c.mocap.bias_W = Eigen::Vector3d(0.04, 0.0, 0.0);
  std::vector<std::string> outcomes;
  for (const double r : {0.045, 0.055}) {
    c.cup.shape.inner_radius = r;
    outcomes.push_back(to_string(run_trial(m, testing::robot_description(), c, nominal_throw(m)).outcome));
  }
  EXPECT_EQ(outcomes[0], "hit_rim") << "4.5 cm";
  EXPECT_EQ(outcomes[1], "caught") << "5.5 cm";
  c.cup.shape.inner_radius = 0.02;
  try {
    c.validate();
    ADD_FAILURE() << "a cup narrower than the ball was accepted";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("trial: cup.inner_radius: 0.02 m leaves no room for the ball (radius 0.0335 m)"));
  }
}

TEST(Cup, BadCupDescriptionsAreRefusedNamingTheField) {
  CupShape c = cup("bottle_top").shape;
  c.neck_radius = 0.06;
  EXPECT_THAT([&] { c.validate(0.0335, "trial", "cup"); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("trial: cup.neck_radius: must be below inner_radius")));
  c = cup("bottle_top").shape;
  c.shoulder_length = 0.2;
  EXPECT_THAT([&] { c.validate(0.0335, "trial", "cup"); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("trial: cup.rim: must be above the shoulder's top")));
}

TEST(Cup, TheRetentionSpeedIsTheClimbFromTheSeatToTheRim) {
  // bottle_top: the tennis ball seats on the shoulder where the inside widens to its radius, and
  // must climb from there to the rim: sqrt(2 g h) / e, e the PET pair's at that speed.
  CupDescription c = cup("bottle_top");
  const BallParams ball = load_ball_params(testing::asset("balls/tennis.json"));
  c.surface = load_pair_table(testing::asset("contact/pairs.json")).find(ball.material, c.surface.material);
  const CupShape& s = c.shape;
  const double z_neck = s.bottom + s.neck_length;
  const double seat = z_neck + s.shoulder_length * (ball.radius - s.neck_radius) / (s.inner_radius - s.neck_radius);
  const double v = c.retention_speed(ball.radius);
  EXPECT_NEAR(v, std::sqrt(2 * 9.81 * (s.rim - seat)) / c.surface.restitution_at(v), 1e-9);
  EXPECT_GT(v, 1.0);
  EXPECT_LT(v, 3.0);
  // A flat-bottomed cup seats the ball on its bottom; a deeper cut keeps faster balls.
  CupDescription flat = cup("bottle_bottom");
  flat.surface = c.surface;
  EXPECT_NEAR(flat.retention_speed(ball.radius),
              std::sqrt(2 * 9.81 * (flat.shape.rim - flat.shape.bottom - ball.radius)) /
                  flat.surface.restitution_at(flat.retention_speed(ball.radius)),
              1e-9);
  CupDescription deeper = c;
  deeper.shape.rim += 0.1;
  EXPECT_GT(deeper.retention_speed(ball.radius), v);
}

}  // namespace
}  // namespace catchsim
