// The camera model without rendering: its description files, the stereo depth noise against its
// formula (RMS = z^2 subpixel / (fx baseline), Intel's depth-tuning white paper), the range and
// edge dropouts, colour noise against shot and read noise, determinism, and the pinhole.
#include "catchsim/sim/camera.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace catchsim {
namespace {

CameraParams d435() { return load_camera(testing::asset("cameras/d435_848x480.json")); }

CameraFrame flat(const CameraParams& c, float z, std::uint8_t grey = 100) {
  CameraFrame f;
  f.width = c.width;
  f.height = c.height;
  f.depth.assign(static_cast<std::size_t>(c.width) * c.height, z);
  f.rgb.assign(3 * f.depth.size(), grey);
  return f;
}

TEST(Camera, ThePresetsReadAndTheirFocalLengthIsTheirFieldOfView) {
  const CameraParams c = d435();
  EXPECT_EQ(c.width, 848);
  EXPECT_NEAR(2.0 * std::atan(0.5 * c.width / c.fx) * 180.0 / kPi, 90.0, 1e-9) << "the D435's 90 degree HFOV";
  const CameraParams fast = load_camera(testing::asset("cameras/d435_848x100.json"));
  EXPECT_EQ(fast.rate_hz, 300);
  EXPECT_EQ(fast.fx, c.fx);
  // The placements are the same sensor: every value but where it is and what it is called.
  for (const char* placed : {"cameras/d435_on_base.json", "cameras/d435_behind_thrower.json"}) {
    const CameraParams p = load_camera(testing::asset(placed));
    for (const fields::Difference& d : fields::differences(fields::flatten(fields::of(c)), fields::flatten(fields::of(p)))) {
      const bool placement = d.path == "name" || d.path == "link" || d.path == "source" ||
                             d.path.rfind("position", 0) == 0 || d.path.rfind("look_at", 0) == 0;
      EXPECT_TRUE(placement) << placed << ": " << d.path << " is " << d.b << ", the D435's " << d.a;
    }
  }
}

TEST(Camera, DepthNoiseHasTheStereoModelsRmsAndNoBias) {
  const CameraParams c = d435();
  EXPECT_NEAR(depth_rms(c, 2.0), 4.0 * 0.08 / (424.0 * 0.05), 1e-15);
  for (const float z : {0.5f, 2.0f, 4.0f}) {
    CameraFrame f = flat(c, z);
    Rng rng(1, 0, 9);
    add_camera_noise(c, f, rng);
    double sum = 0, sq = 0;
    for (float d : f.depth) {
      ASSERT_GT(d, 0.0f) << "a flat wall in range has no invalid pixel";
      sum += d - z;
      sq += (d - z) * (d - z);
    }
    const double n = static_cast<double>(f.depth.size()), rms = std::sqrt(sq / n), predicted = depth_rms(c, z);
    EXPECT_NEAR(rms, predicted, 0.01 * predicted) << "z = " << z;  // 407,040 pixels: the RMS to 0.2 %
    EXPECT_NEAR(sum / n, 0.0, 5.0 * predicted / std::sqrt(n)) << "z = " << z;
  }
}

TEST(Camera, DepthOutOfRangeAndAtEdgesIsInvalid) {
  const CameraParams c = d435();
  for (const float z : {0.1f, 12.0f}) {
    CameraFrame f = flat(c, z);
    Rng rng(1, 0, 9);
    add_camera_noise(c, f, rng);
    for (float d : f.depth) ASSERT_EQ(d, 0.0f) << z << " m is outside 0.2-10 m";
  }
  // A step from 1 m to 3 m at column 400: the columns either side of it are edges.
  CameraFrame f = flat(c, 1.0f);
  for (int y = 0; y < f.height; ++y)
    for (int x = 400; x < f.width; ++x) f.depth[static_cast<std::size_t>(y) * f.width + x] = 3.0f;
  Rng rng(1, 0, 9);
  add_camera_noise(c, f, rng);
  for (int y = 1; y < f.height - 1; ++y) {
    const auto at = [&](int x) { return f.depth[static_cast<std::size_t>(y) * f.width + x]; };
    EXPECT_EQ(at(399), 0.0f);
    EXPECT_EQ(at(400), 0.0f);
    EXPECT_GT(at(398), 0.0f);
    EXPECT_GT(at(401), 0.0f);
  }
}

TEST(Camera, ColourNoiseIsShotAndReadNoiseAndTheSameDrawsGiveTheSameFrame) {
  const CameraParams c = d435();
  CameraFrame a = flat(c, 2.0f, 100), b = a, other = a;
  Rng r1(3, 7, 9), r2(3, 7, 9), r3(3, 8, 9);
  add_camera_noise(c, a, r1);
  add_camera_noise(c, b, r2);
  add_camera_noise(c, other, r3);
  EXPECT_EQ(a.rgb, b.rgb);
  EXPECT_EQ(a.depth, b.depth);
  EXPECT_NE(a.rgb, other.rgb) << "another trial's stream";
  double sum = 0, sq = 0;
  for (std::uint8_t v : a.rgb) {
    sum += v - 100.0;
    sq += (v - 100.0) * (v - 100.0);
  }
  const double n = static_cast<double>(a.rgb.size());
  const double predicted = std::sqrt(c.colour_noise.shot_gain * 100.0 + std::pow(c.colour_noise.read_sigma, 2));
  // Rounding to counts adds 1/12 of a count squared.
  EXPECT_NEAR(std::sqrt(sq / n), std::sqrt(predicted * predicted + 1.0 / 12.0), 0.01 * predicted);
  EXPECT_NEAR(sum / n, 0.0, 0.05);
}

TEST(Camera, ThePinholeProjectsAndBackProjectsAndTheMountLooksWhereItSays) {
  const CameraParams c = d435();
  Eigen::Vector2d px;
  ASSERT_TRUE(project(c, Eigen::Vector3d(0.3, -0.2, 2.0), px));
  EXPECT_TRUE(back_project(c, px.x(), px.y(), 2.0).isApprox(Eigen::Vector3d(0.3, -0.2, 2.0), 1e-12));
  EXPECT_FALSE(project(c, Eigen::Vector3d(0, 0, -1), px));
  const Eigen::Isometry3d X = c.mount();
  EXPECT_TRUE((X * Eigen::Vector3d(0, 0, 1)).isApprox(c.position + (c.look_at - c.position).normalized(), 1e-12));
  EXPECT_LT((X.linear().col(1)).dot(Eigen::Vector3d::UnitZ()), 0.0) << "the image's y runs down";
  EXPECT_NEAR(X.linear().determinant(), 1.0, 1e-12);
}

TEST(Camera, ADrawnDiscIsFoundAtItsCentreAndDepth) {
  CameraParams c = d435();
  const BallColour colour;
  const Eigen::Vector3d ball(0.2, -0.1, 3.0);
  Eigen::Vector2d centre;
  ASSERT_TRUE(project(c, ball, centre));
  const double r_px = c.fx * colour.radius / ball.z();
  CameraFrame f = flat(c, 8.0f, 60);
  for (int y = 0; y < f.height; ++y)
    for (int x = 0; x < f.width; ++x) {
      const double du = (x + 0.5 - centre.x()) / r_px, dv = (y + 0.5 - centre.y()) / r_px, rr = du * du + dv * dv;
      if (rr > 1.0) continue;
      const std::size_t i = static_cast<std::size_t>(y) * f.width + x;
      f.rgb[3 * i] = 204, f.rgb[3 * i + 1] = 255, f.rgb[3 * i + 2] = 0;  // optic yellow
      f.depth[i] = static_cast<float>(ball.z() - colour.radius * std::sqrt(1.0 - rr));
    }
  const std::optional<BallDetection> d = detect_ball(c, f, colour);
  ASSERT_TRUE(d);
  EXPECT_LT((d->centroid - centre).norm(), 0.1) << "the disc's centroid";
  EXPECT_LT((d->p_C - ball).norm(), 0.01) << d->p_C.transpose();
  EXPECT_GT(d->confidence, 0.8);
  c.depth = false;  // colour only: the distance from the disc's size
  const std::optional<BallDetection> colour_only = detect_ball(c, f, colour);
  ASSERT_TRUE(colour_only);
  EXPECT_LT((colour_only->p_C - ball).norm(), 0.1 * ball.z());
  CameraFrame empty = flat(c, 8.0f, 60);
  EXPECT_FALSE(detect_ball(c, empty, colour)) << "no ball, no detection";
}

// Noise lends the ball's colour to a few pixels elsewhere (the cup, the arm's shading): the ball is
// the largest connected blob, and a pixel 300 px away does not move its centroid (it moved a
// 100-pixel blob's by 3 px when every matching pixel counted).
TEST(Camera, StrayPixelsOfTheBallsColourDoNotMoveItsCentroid) {
  CameraParams c = d435();
  c.depth = false;
  const BallColour colour;
  CameraFrame f = flat(c, 8.0f, 60);
  const auto paint = [&](int x, int y) {
    const std::size_t i = static_cast<std::size_t>(y) * f.width + x;
    f.rgb[3 * i] = 204, f.rgb[3 * i + 1] = 255, f.rgb[3 * i + 2] = 0;
  };
  const Eigen::Vector2d centre(600.0, 100.0);
  const double r_px = 6.0;
  for (int y = 90; y < 110; ++y)
    for (int x = 590; x < 610; ++x)
      if ((Eigen::Vector2d(x + 0.5, y + 0.5) - centre).norm() < r_px) paint(x, y);
  const std::optional<BallDetection> alone = detect_ball(c, f, colour);
  ASSERT_TRUE(alone);
  paint(150, 320);
  paint(152, 322);  // diagonal neighbours of one another would be one blob; these are two
  const std::optional<BallDetection> d = detect_ball(c, f, colour);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->centroid, alone->centroid);
  EXPECT_EQ(d->pixels, alone->pixels);
  EXPECT_LT((d->centroid - centre).norm(), 0.1);
  for (int y = 300; y < 316; ++y)  // a larger blob elsewhere is taken for the ball
    for (int x = 100; x < 116; ++x) paint(x, y);
  const std::optional<BallDetection> larger = detect_ball(c, f, colour);
  ASSERT_TRUE(larger);
  EXPECT_LT((larger->centroid - Eigen::Vector2d(108.0, 308.0)).norm(), 1e-9);
}

TEST(Camera, RaysMeetWhereTheyCrossWithTheNoiseTheirAnglesGiveAndParallelOnesDoNot) {
  const Eigen::Vector3d ball(1.0, 2.0, 1.5);
  const double s = 1e-3;  // rad
  std::vector<BallRay> rays;
  for (const Eigen::Vector3d& o : {Eigen::Vector3d(4.0, 2.0, 1.5), Eigen::Vector3d(1.0, -1.0, 1.5)})
    rays.push_back({o, (ball - o).normalized(), s});
  const std::optional<PointEstimate> met = triangulate(rays);
  ASSERT_TRUE(met);
  EXPECT_LT((met->p - ball).norm(), 1e-12);
  // Two perpendicular rays 3 m long: each pins the point to 3 mm across itself, the other along it.
  EXPECT_NEAR(met->sigma, 3.0 * s, 1e-12);
  // A third ray, off by 1 mm at 3 m, moves the point less than a millimetre.
  rays.push_back({Eigen::Vector3d(1.0, 2.0, 4.5), (ball + Eigen::Vector3d(1e-3, 0, 0) - Eigen::Vector3d(1.0, 2.0, 4.5)).normalized(), s});
  EXPECT_LT((triangulate(rays)->p - ball).norm(), 1e-3);
  EXPECT_LT(triangulate(rays)->sigma, 3.0 * s);
  EXPECT_FALSE(triangulate({rays[0]})) << "one ray";
  const BallRay near_parallel{Eigen::Vector3d(4.0, 2.1, 1.5), (ball - Eigen::Vector3d(4.0, 2.1, 1.5)).normalized(), s};
  EXPECT_FALSE(triangulate({rays[0], near_parallel})) << "2 degrees apart";
  const PointEstimate f = fuse({{Eigen::Vector3d(0, 0, 0), 0.02}, {Eigen::Vector3d(0.3, 0, 0), 0.01}});
  EXPECT_NEAR(f.p.x(), 0.3 * 4.0 / 5.0, 1e-12) << "inverse variances 1 : 4";
  EXPECT_NEAR(f.sigma, 1.0 / std::sqrt(1.0 / 4e-4 + 1.0 / 1e-4), 1e-15);
}

TEST(Camera, TheRoomPairIsTheD435sColourSensorOnEitherSideOfTheThrow) {
  for (const char* name : {"cameras/room_pair_a.json", "cameras/room_pair_b.json"}) {
    const CameraParams c = load_camera(testing::asset(name));
    EXPECT_FALSE(c.depth);
    EXPECT_EQ(c.rate_hz, 60) << "the colour sensor's rate at 848 x 480";
    EXPECT_NEAR(2.0 * std::atan(0.5 * c.width / c.fx) * 180.0 / kPi, 69.4, 0.1) << "its 69.4 degree HFOV";
  }
}

}  // namespace
}  // namespace catchsim
