// The headless renderer and thumbnails: deterministic pixels, the ball and the cup where the camera
// projects them, link frames equal to Bullet's, PNG round trips, and clear errors; the moment that
// explains each outcome on the golden replays, the overlay, the close-up, the framing, and the
// report's thumbnails drawn after the campaign.

#include "catchsim/record/recorder.hpp"
#include "catchsim/record/replay_tools.hpp"
#include "catchsim/replays/base64.hpp"
#include "catchsim/viz/bench_camera.hpp"
#include "catchsim/viz/camera_render.hpp"
#include "catchsim/viz/thumbnail.hpp"
#include "catchsim/sim/world.hpp"
#include "test_support.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <map>

namespace catchsim {
namespace {

using ::testing::HasSubstr;

/// One renderer for the suite (EGL initialisation is the slow part); nullptr when EGL is missing,
/// which fails the tests that need it with the reason.
Renderer* renderer(std::string* why = nullptr) {
  static std::string error;
  static std::unique_ptr<Renderer> r = [] {
    ::setenv("LP_NUM_THREADS", "1", 1);  // llvmpipe byte-identical run to run
    try {
      return make_renderer();
    } catch (const RenderUnavailable& e) {
      error = e.what();
      return std::unique_ptr<Renderer>();
    }
  }();
  if (why != nullptr) *why = error;
  return r.get();
}

std::string golden_path(const std::string& name) {
  return std::string(CATCHSIM_ASSETS_DIR) + "/../replays/golden/" + name + ".mcap";
}

const replay::Replay& golden() {
  static const replay::Replay r = replay::read(golden_path("ds_nominal_caught"));
  return r;
}

/// A golden trial as a thumbnail sees it.
struct GoldenTrial {
  replay::Replay replay;
  ReplayInputs in;
  TrialTrace trace;
  explicit GoldenTrial(const std::string& name)
      : replay(replay::read(golden_path(name))),
        in(replay_inputs(replay, testing::asset("robot"), &testing::robot_description())),
        trace(trace_of(replay, in.config)) {}
  /// The index of the recorded state at time t (the last one's when there is none, with a failure).
  std::size_t index_at(double t) const {
    for (std::size_t k = 0; k < trace.states.size(); ++k)
      if (trace.states[k][0] == t) return k;
    ADD_FAILURE() << "no recorded state at t = " << t;
    return trace.states.size() - 1;
  }
  const replay::State& state_at(double t) const { return trace.states[index_at(t)]; }
  Eigen::Vector3d ball_in_cup(const replay::State& s) const {
    JointVector q;
    for (int k = 0; k < kDof; ++k) q[k] = s[static_cast<std::size_t>(7 + k)];
    const int cup = in.description.link_index(trace.cup_link);
    return link_frames_at(in.description, in.model, q)[static_cast<std::size_t>(cup)].inverse() *
           Eigen::Vector3d(s[1], s[2], s[3]);
  }
  bool inside_cup(const replay::State& s) const {
    const Eigen::Vector3d p = ball_in_cup(s);
    return std::hypot(p.x(), p.y()) < trace.cup.shape.inner_radius && p.z() > trace.cup.shape.bottom && p.z() < trace.cup.shape.rim;
  }
};

bool near_color(const Image& img, const Eigen::Vector2d& px, int radius, const std::function<bool(Rgb)>& match) {
  for (int dy = -radius; dy <= radius; ++dy)
    for (int dx = -radius; dx <= radius; ++dx) {
      const int x = static_cast<int>(px.x()) + dx, y = static_cast<int>(px.y()) + dy;
      if (img.contains(x, y) && match(img.at(x, y))) return true;
    }
  return false;
}

TEST(Render, LinkFramesMatchBullet) {
  const RobotModel& m = testing::robot();
  WorldParams params;
  World world(testing::robot_description(), m, params);
  JointVector q = m.q_start;
  q[1] += 0.3;
  q[6] = 0.4;
  q[7] = -0.2;
  world.set_robot_state(q, JointVector::Zero());
  const std::vector<Eigen::Isometry3d> frames = link_frames_at(testing::robot_description(), m, q);
  for (std::size_t i = 0; i < frames.size(); ++i)
    EXPECT_LT((frames[i].matrix() - world.link_frame(static_cast<int>(i)).matrix()).norm(), 1e-9)
        << testing::robot_description().links[i].name;
}

TEST(Render, ThumbnailShowsTheBallAndTheCupWhereTheCameraProjectsThem) {
  std::string why;
  Renderer* gl = renderer(&why);
  ASSERT_NE(gl, nullptr) << why;
  const replay::Replay& r = golden();
  const ReplayInputs in = replay_inputs(r, testing::asset("robot"), &testing::robot_description());
  // Early in the flight: ball and cup apart.
  const double t = 0.5;
  const int w = 640, h = 480;
  const RenderScene scene = trial_scene(trace_of(r, in.config), in.model, in.description, t, w, h);
  const Image img = gl->render(scene, w, h);
  ASSERT_EQ(img.width, w);

  const RenderSphere& ball = scene.spheres.front();
  Eigen::Vector2d ball_px;
  ASSERT_TRUE(scene.camera.project(ball.center, w, h, ball_px));
  EXPECT_TRUE(near_color(img, ball_px, 1, [](Rgb c) { return c.r > 140 && c.g > 140 && c.b < 90; }))
      << "no ball-yellow pixel at " << ball_px.transpose();

  const int cup = testing::robot_description().link_index("cup");
  const Eigen::Isometry3d cup_frame = link_frames_at(testing::robot_description(), in.model, [&] {
    JointVector q;
    for (int k = 0; k < kDof; ++k) q[k] = r.states[50][static_cast<std::size_t>(7 + k)];
    return q;
  }())[static_cast<std::size_t>(cup)];
  Eigen::Vector2d cup_px;
  ASSERT_TRUE(scene.camera.project(cup_frame * Eigen::Vector3d(0, 0, 0.05), w, h, cup_px));
  EXPECT_TRUE(near_color(img, cup_px, 2, [](Rgb c) { return c.r > 120 && c.r > c.g + 40 && c.g > c.b + 20; }))
      << "no cup-orange pixel at " << cup_px.transpose();
  // And the top-left corner is background, not robot.
  EXPECT_EQ(img.at(1, 1), scene.background);
}

// The depth image against the geometry it was drawn from: a sphere's nearest point straight
// ahead of the camera, the floor plane along a pixel's ray, and the far plane where nothing is.
TEST(Render, DepthIsTheDistanceAlongTheCamerasAxis) {
  std::string why;
  Renderer* gl = renderer(&why);
  ASSERT_NE(gl, nullptr) << why;
  RenderScene scene;
  scene.floor_grid = false;
  scene.camera.eye = Eigen::Vector3d(0, -3, 1);
  scene.camera.target = Eigen::Vector3d(0, 0, 1);
  scene.spheres.push_back({Eigen::Vector3d(0, 0, 1), 0.2, Rgb{200, 200, 40}});
  const int w = 320, h = 240;
  std::vector<float> depth;
  const Image img = gl->render(scene, w, h, depth);
  ASSERT_EQ(depth.size(), static_cast<std::size_t>(w * h));
  EXPECT_EQ(img.rgb, gl->render(scene, w, h).rgb) << "asking for depth changes the picture";
  const auto at = [&](int x, int y) { return depth[static_cast<std::size_t>(y * w + x)]; };
  // The sphere's front, 2.8 m ahead; tessellated into 9 rings of 16 segments, its facets lie
  // inside it by at most r (1 - cos 10 deg cos 11.25 deg).
  EXPECT_GE(at(w / 2, h / 2), 2.8 - 1e-4);
  EXPECT_LE(at(w / 2, h / 2), 2.8 + 0.2 * (1.0 - std::cos(kPi / 18.0) * std::cos(kPi / 16.0)));
  EXPECT_NEAR(at(2, 2), scene.camera.far, 1e-3 * scene.camera.far);
  // A large floor box under the camera: depth along the axis is the ray's length times the cosine
  // of its angle from the axis, which for a level camera is the forward distance to the hit.
  RenderScene floor = scene;
  floor.spheres.clear();
  floor.floor_grid = true;
  gl->render(floor, w, h, depth);
  const double tan_half = std::tan(floor.camera.fov_y_deg * kPi / 360.0);
  for (const int y : {h - 2, h - 20, h - 60}) {
    // Pixel row y's ray falls by (y + 0.5 - h/2) / (h/2) * tan_half per metre forward.
    const double drop = (y + 0.5 - h / 2.0) / (h / 2.0) * tan_half;
    EXPECT_NEAR(at(w / 2, y), 1.0 / drop, 0.01 / drop) << "row " << y;
  }
}

// A camera's frame of a lone ball: where its centre projects, the rendered depth is its near
// surface (within the sphere's facets), the principal point is where the pinhole puts it, and the
// noiseless detector finds the centre within a centimetre from 1 to 4 m.
TEST(CameraRender, ABallsDepthAndDetectionAgreeWithThePinhole) {
  std::string why;
  Renderer* gl = renderer(&why);
  ASSERT_NE(gl, nullptr) << why;
  CameraParams c = load_camera(testing::asset("cameras/d435_848x480.json"));
  c.cx = 400.0;  // off centre, so that a wrong principal point shows
  c.position = Eigen::Vector3d(0, 0, 1);
  c.look_at = Eigen::Vector3d(1, 0, 1);
  const Eigen::Isometry3d X_WC = c.mount();
  const double radius = 0.0335;
  BallColour colour;
  colour.radius = radius;
  for (const double d : {1.0, 2.0, 4.0}) {
    RenderScene scene;
    scene.floor_grid = false;
    const Eigen::Vector3d ball_W(d, 0.15, 1.05);
    scene.spheres.push_back({ball_W, radius, Rgb{222, 226, 40}});
    const CameraFrame f = camera_frame(*gl, scene, c, X_WC);
    ASSERT_EQ(f.depth.size(), static_cast<std::size_t>(c.width * c.height));
    const Eigen::Vector3d p_C = X_WC.inverse() * ball_W;
    Eigen::Vector2d px;
    ASSERT_TRUE(project(c, p_C, px));
    const double near_surface = f.depth[static_cast<std::size_t>(px.y()) * c.width + static_cast<std::size_t>(px.x())];
    // 9 rings of 16 segments: the facets lie inside the sphere by at most r (1 - cos 10 deg cos 11.25 deg).
    EXPECT_GE(near_surface, p_C.z() - radius - 1e-3) << d;
    EXPECT_LE(near_surface, p_C.z() - radius + radius * (1.0 - std::cos(kPi / 18.0) * std::cos(kPi / 16.0)) + 1e-3) << d;
    const std::optional<BallDetection> det = detect_ball(c, f, colour);
    ASSERT_TRUE(det) << d;
    EXPECT_LT((det->centroid - px).norm(), 0.5) << d << " m: the blob is centred where the pinhole projects the ball";
    EXPECT_LT((det->p_C - p_C).norm(), 0.01) << d << " m: " << det->p_C.transpose() << " against " << p_C.transpose();
  }
}

// A trial that senses by camera: the ball detected in each frame reaches the estimator through
// the camera's latency, the trial is the same bit for bit run twice, and a camera on the base sees
// the ball where it is while the base moves under it.
struct CameraTrialWatch : TrialObserver {
  std::vector<MocapObservation> seen;
  std::vector<std::pair<double, Eigen::Vector3d>> truth;
  double base_travel = 0.0;  ///< the base's largest distance from where it started, m
  void observation(const MocapObservation& o) override { seen.push_back(o); }
  void step(long, const StepRecord& s, const World&) override {
    truth.emplace_back(s.t, s.ball_p);
    const JointVector& start = testing::robot().q_start;
    base_travel = std::max(base_travel, std::hypot(s.q[kArmDof] - start[kArmDof], s.q[kArmDof + 1] - start[kArmDof + 1]));
  }
  /// The detections' distances from the ball's true position at their time, sorted.
  std::vector<double> errors() const {
    std::vector<double> e;
    for (const MocapObservation& o : seen)
      for (const auto& [t, p] : truth)
        if (std::abs(t - o.t_measured) < 1e-9) e.push_back((p - o.p_W).norm());
    std::sort(e.begin(), e.end());
    return e;
  }
  double median_error() const {
    const std::vector<double> e = errors();
    return e.empty() ? 1e9 : e[e.size() / 2];
  }
};

TrialConfig camera_trial(const std::string& link, const Eigen::Vector3d& position, const Eigen::Vector3d& look_at) {
  TrialConfig c;
  testing::use_ball_and_cup(c);
  CameraParams cam = load_camera(testing::asset("cameras/d435_848x480.json"));
  cam.link = link;
  cam.position = position;
  cam.look_at = look_at;
  c.sensing = "cameras";
  c.cameras = {cam};
  return c;
}

TrialConfig room_pair_trial() {
  TrialConfig c;
  testing::use_ball_and_cup(c);
  c.sensing = "cameras";
  c.cameras = {load_camera(testing::asset("cameras/room_pair_a.json")), load_camera(testing::asset("cameras/room_pair_b.json"))};
  return c;
}

TEST(CameraTrial, DetectionsReachTheEstimatorThroughTheLatencyAndRepeatBitForBit) {
  std::string why;
  ASSERT_NE(renderer(&why), nullptr) << why;
  const TrialConfig c = camera_trial("", Eigen::Vector3d(-1, -3, 1.2), Eigen::Vector3d(0, 0, 1.4));
  const Throw t = nominal_throw(testing::robot());
  CameraTrialWatch a, b;
  WorldCameras cams_a(*renderer(), testing::robot_description(), c), cams_b(*renderer(), testing::robot_description(), c);
  const TrialResult ra = run_trial(testing::robot(), testing::robot_description(), c, t, &a, &cams_a);
  const TrialResult rb = run_trial(testing::robot(), testing::robot_description(), c, t, &b, &cams_b);
  EXPECT_EQ(fields::to_json(static_cast<const TrialSummary&>(ra)).substr(0, 400),
            fields::to_json(static_cast<const TrialSummary&>(rb)).substr(0, 400));
  ASSERT_EQ(a.seen.size(), b.seen.size());
  for (std::size_t i = 0; i < a.seen.size(); ++i) ASSERT_EQ(a.seen[i].p_W, b.seen[i].p_W) << i;
  // A frame every 1/90 s over the flight, each detection 30 ms from its frame to the estimator.
  ASSERT_GT(a.seen.size(), 60u);
  for (const MocapObservation& o : a.seen) EXPECT_NEAR(o.t_available - o.t_measured, 0.03, 1e-12);
  // At 3-7 m a detection's error is a few centimetres (bench-camera); in the world, where the ball is.
  EXPECT_LT(a.median_error(), 0.05) << "largest " << a.errors().back();
  EXPECT_GT(ra.plans, 10);
  EXPECT_THROW(run_trial(testing::robot(), testing::robot_description(), c, t), InputError) << "no renderer";
}

TEST(CameraTrial, EachDetectionWeighedByTheNoiseItReportsIsWhatLetsThePlansHold) {
  // The effect switched off: the same camera with the estimator assuming the motion capture's
  // 2 mm for every detection (centimetres off at 3-7 m) misses the throw the reported noise catches.
  std::string why;
  ASSERT_NE(renderer(&why), nullptr) << why;
  const TrialConfig reported = camera_trial("", Eigen::Vector3d(-1, -3, 1.2), Eigen::Vector3d(0, 0, 1.4));
  TrialConfig fixed = reported;
  fixed.set_fields({{"estimator.noise_sigma", "0.002"}}, "trial");
  EXPECT_EQ(fixed.estimator.observation_noise, ObservationNoise::Fixed) << "an assumed noise given is every observation's";
  const Throw t = nominal_throw(testing::robot());
  WorldCameras cams(*renderer(), testing::robot_description(), reported);
  CameraTrialWatch watch;
  const TrialResult r = run_trial(testing::robot(), testing::robot_description(), reported, t, &watch, &cams);
  const TrialResult f = run_trial(testing::robot(), testing::robot_description(), fixed, t, nullptr, &cams);
  EXPECT_EQ(r.outcome, Outcome::Caught) << to_string(r.outcome);
  EXPECT_NE(f.outcome, Outcome::Caught);
  EXPECT_GT(f.closest_distance, 2.0 * r.closest_distance);
  // Each detection reports its noise: at 3-7 m, between the noise model's floor and 0.3 m.
  for (const MocapObservation& o : watch.seen) {
    EXPECT_GT(o.sigma, 0.002);
    EXPECT_LT(o.sigma, 0.3);
  }
}

TEST(CameraTrial, TwoColourCamerasTriangulateTheBallThatOneSeesOnlyByItsSize) {
  std::string why;
  ASSERT_NE(renderer(&why), nullptr) << why;
  const TrialConfig pair = room_pair_trial();
  TrialConfig one = pair;
  one.cameras.resize(1);
  const Throw t = nominal_throw(testing::robot());
  WorldCameras cams_pair(*renderer(), testing::robot_description(), pair), cams_one(*renderer(), testing::robot_description(), one);
  CameraTrialWatch with_pair, alone;
  const TrialResult rp = run_trial(testing::robot(), testing::robot_description(), pair, t, &with_pair, &cams_pair);
  run_trial(testing::robot(), testing::robot_description(), one, t, &alone, &cams_one);
  // One observation a frame from the pair: triangulated, not two at the same time.
  ASSERT_GT(with_pair.seen.size(), 40u);
  for (std::size_t i = 1; i < with_pair.seen.size(); ++i)
    EXPECT_GT(with_pair.seen[i].t_measured, with_pair.seen[i - 1].t_measured) << i;
  EXPECT_LT(with_pair.median_error(), 0.01) << "rays crossing at about 90 degrees";
  EXPECT_LT(2.0 * with_pair.median_error(), alone.median_error()) << "against the distance from the blob's size";
  EXPECT_EQ(rp.outcome, Outcome::Caught) << to_string(rp.outcome);
  EXPECT_GT(rp.plans, 10);
}

// Motion blur: a colour camera exposing 8 ms averages the control steps from 8 ms before its
// frame's tick to the step that takes it; the ball's smear is centred on its position at mid-exposure, where the frame
// is stamped (as a RealSense stamps its frames), and against the tick itself it is a few
// centimetres off (the ball flies at about 5 m/s).
TEST(CameraTrial, AnExposureSmearsTheBallAboutItsPositionAtMidExposureWhereTheFrameIsStamped) {
  std::string why;
  ASSERT_NE(renderer(&why), nullptr) << why;
  const TrialConfig sharp = room_pair_trial();
  TrialConfig blurred = sharp;
  for (CameraParams& c : blurred.cameras) c.exposure = 0.008;
  blurred.validate();
  struct Blobs : CameraTrialWatch {
    double pixels = 0.0;
    int frames = 0;
    void camera_frame(std::size_t, double, const Eigen::Isometry3d&, const CameraFrame&, const BallDetection* d,
                      const World&) override {
      if (d == nullptr) return;
      pixels += d->pixels;
      ++frames;
    }
  };
  const Throw t = nominal_throw(testing::robot());
  WorldCameras cams_sharp(*renderer(), testing::robot_description(), sharp),
      cams_blurred(*renderer(), testing::robot_description(), blurred);
  Blobs a, b;
  run_trial(testing::robot(), testing::robot_description(), sharp, t, &a, &cams_sharp);
  const TrialResult r = run_trial(testing::robot(), testing::robot_description(), blurred, t, &b, &cams_blurred);
  ASSERT_GT(b.seen.size(), 40u);
  for (const MocapObservation& o : b.seen) {
    // Frame k's tick is k / 60 s, taken at the first control step at or after it; its sub-frames
    // are the steps from 8 ms before the tick to then, and its stamp their middle.
    const double k = std::round((o.t_measured + 0.004) * 60.0);
    const double taken = std::ceil(k / 60.0 * 1000.0 - 1e-6) / 1000.0;
    const double first = std::max(0.0, std::ceil((k / 60.0 - 0.008) * 1000.0 - 1e-6) / 1000.0);
    EXPECT_NEAR(o.t_measured, 0.5 * (first + taken), 1e-9) << "frame " << k;
    EXPECT_NEAR(o.t_available - o.t_measured, 0.03, 1e-12) << "the latency counts from mid-exposure";
  }
  EXPECT_LT(b.median_error(), 0.01) << "the smear's centre against the ball at mid-exposure";
  EXPECT_LT(b.median_error(), 2.0 * a.median_error() + 0.002);
  CameraTrialWatch at_tick = b;
  for (MocapObservation& o : at_tick.seen) o.t_measured += 0.004;
  EXPECT_GT(at_tick.median_error(), 0.015) << "against the ball at the end of the exposure";
  EXPECT_NE(a.pixels / a.frames, b.pixels / b.frames) << "the smear is not the sharp blob";
  EXPECT_EQ(r.outcome, Outcome::Caught) << to_string(r.outcome);
}

TEST(CameraRender, TheNoiseADetectionReportsIsTheSpreadOfItsError) {
  // 64 noisy frames of a ball at 4 m and at 6 m: the detections' reported sigma against their
  // error along the ray (the axis it bounds), within a factor of two.
  std::string why;
  Renderer* gl = renderer(&why);
  ASSERT_NE(gl, nullptr) << why;
  CameraParams c = load_camera(testing::asset("cameras/d435_848x480.json"));
  c.position = Eigen::Vector3d(0, 0, 1);
  c.look_at = Eigen::Vector3d(1, 0, 1);
  const Eigen::Isometry3d X_WC = c.mount();
  BallColour colour;
  colour.radius = 0.0335;
  for (const double d : {4.0, 6.0}) {
    RenderScene scene;
    scene.floor_grid = false;
    const Eigen::Vector3d ball_W(d, 0.1, 1.05);
    scene.spheres.push_back({ball_W, colour.radius, kBallRgb});
    const CameraFrame clean = camera_frame(*gl, scene, c, X_WC);
    const Eigen::Vector3d p_C = X_WC.inverse() * ball_W;
    double err2 = 0.0, sigma2 = 0.0;
    int n = 0;
    for (int k = 0; k < 64; ++k) {
      CameraFrame f = clean;
      Rng rng(testing::test_seed(), static_cast<std::uint64_t>(k), 7);
      add_camera_noise(c, f, rng);
      const std::optional<BallDetection> det = detect_ball(c, f, colour);
      if (!det) continue;
      ++n;
      err2 += std::pow(det->p_C.z() - p_C.z(), 2);
      sigma2 += det->sigma * det->sigma;
    }
    ASSERT_GT(n, 60) << d;
    const double rms = std::sqrt(err2 / n), reported = std::sqrt(sigma2 / n);
    EXPECT_GT(reported, 0.5 * rms) << d << " m: reported " << reported << " m, RMS " << rms << " m";
    EXPECT_LT(reported, 2.0 * rms) << d << " m: reported " << reported << " m, RMS " << rms << " m";
  }
}

TEST(CameraTrial, ACameraOnTheBaseMovesWithItAndStillSeesTheBallWhereItIs) {
  std::string why;
  ASSERT_NE(renderer(&why), nullptr) << why;
  // On the base, 0.5 m up and behind the arm, looking out along the throw.
  const TrialConfig c = camera_trial("base_link", Eigen::Vector3d(-0.4, -0.4, 0.5), Eigen::Vector3d(2, 2, 1.5));
  CameraTrialWatch watch;
  WorldCameras cams(*renderer(), testing::robot_description(), c);
  Throw t = nominal_throw(testing::robot());
  t.v.x() += 0.4;  // a throw the base must move for
  const TrialResult r = run_trial(testing::robot(), testing::robot_description(), c, t, &watch, &cams);
  ASSERT_GT(watch.seen.size(), 15u);
  EXPECT_GT(watch.base_travel, 0.05) << "the base, and the camera on it, moved";
  EXPECT_LT(watch.median_error(), 0.05) << "the detections are in the world, the camera's motion taken out";
  EXPECT_GT(r.plans, 5);
  TrialConfig nowhere = c;
  nowhere.cameras[0].link = "no_such_link";
  try {
    run_trial(testing::robot(), testing::robot_description(), nowhere, t, nullptr, &cams);
    ADD_FAILURE() << "a camera on an unknown link ran";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("cameras[0].link: "));
    EXPECT_THAT(e.what(), ::testing::HasSubstr("no link named 'no_such_link'"));
  }
}

// A camera trial's replay carries what the camera saw when asked: every frame's detection, the
// image of every N-th within the budget, the calibration once; the replay still re-simulates.
TEST(CameraReplay, CarriesEveryNthFrameWithinItsBudgetAndStillReSimulatesBitForBit) {
  std::string why;
  ASSERT_NE(renderer(&why), nullptr) << why;
  TrialConfig c = camera_trial("", Eigen::Vector3d(-1, -3, 1.2), Eigen::Vector3d(0, 0, 1.4));
  c.cameras[0] = scaled_camera(c.cameras[0], 212, 120);
  struct Frames : TrialObserver {
    std::vector<std::string> rgb;
    void camera_frame(std::size_t, double, const Eigen::Isometry3d&, const CameraFrame& f, const BallDetection*,
                      const World&) override {
      rgb.emplace_back(reinterpret_cast<const char*>(f.rgb.data()), f.rgb.size());
    }
  } frames;
  const std::string path = ::testing::TempDir() + "camera_replay.mcap";
  const Throw t = nominal_throw(testing::robot());
  const std::uint64_t frame_bytes = 5 * 212 * 120 * 4 / 3;  // rgb8 and 16UC1, as base64
  {
    ReplayRecorder recorder(path, testing::robot(), testing::robot_description(), c, t);
    recorder.record_camera_frames(10, 6 * frame_bytes);
    TrialObservers all({&recorder, &frames});
    WorldCameras cams(*renderer(), testing::robot_description(), c);
    run_trial(testing::robot(), testing::robot_description(), c, t, &all, &cams);
    const int due = static_cast<int>((frames.rgb.size() + 9) / 10);
    ASSERT_GT(due, 6) << frames.rgb.size() << " frames";
    EXPECT_EQ(recorder.camera_frames_written(), 6);
    EXPECT_EQ(recorder.camera_frames_over_budget(), due - 6);
  }
  const replay::Replay r = replay::read(path);
  std::map<std::string, std::vector<const mcap::Message*>> on;
  for (const mcap::Message& m : r.file.messages)
    for (const auto& [id, channel] : r.file.channels)
      if (id == m.channel_id && channel.topic.rfind("/camera0/", 0) == 0) on[channel.topic].push_back(&m);
  EXPECT_EQ(on["/camera0/calibration"].size(), 1u);
  EXPECT_EQ(on["/camera0/detections"].size(), frames.rgb.size());
  ASSERT_EQ(on["/camera0/image"].size(), 6u);
  EXPECT_EQ(on["/camera0/depth"].size(), 6u);
  for (std::size_t i = 0; i < 6; ++i) {
    const nlohmann::json image = nlohmann::json::parse(on["/camera0/image"][i]->data);
    EXPECT_EQ(image["width"], 212);
    EXPECT_EQ(image["encoding"], "rgb8");
    EXPECT_EQ(image["data"], replay::base64(frames.rgb[10 * i])) << "frame " << 10 * i << ", as the detector saw it";
  }
  const VerifyReport v = verify_replay(r, testing::asset("robot"), &testing::robot_description(), thread_world_cameras);
  EXPECT_TRUE(v.ok() && v.bitwise) << "the camera channels change nothing a re-simulation compares";
}

TEST(Render, IsByteIdenticalRunToRun) {
  std::string why;
  Renderer* gl = renderer(&why);
  ASSERT_NE(gl, nullptr) << why;
  const ReplayInputs in = replay_inputs(golden(), testing::asset("robot"), &testing::robot_description());
  const TrialTrace trace = trace_of(golden(), in.config);
  const Image a = thumbnail(*gl, trace, in.model, in.description, catch_moment(trace));
  const Image b = thumbnail(*gl, trace, in.model, in.description, catch_moment(trace));
  // A live trace of the same trial draws the same picture as its replay.
  TraceObserver live(in.config);
  run_trial(in.model, in.description, in.config, in.ball_throw, &live);
  // Up to the replay's rounding: the estimate channel keeps 9 decimals (recorder.cpp), which can
  // move the predicted path by a pixel's shade in a few places.
  const Image from_live = thumbnail(*gl, live.trace, in.model, in.description, catch_moment(live.trace));
  int differing = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) differing += !(from_live.at(x, y) == a.at(x, y));
  EXPECT_LE(differing, 20) << "of " << a.width * a.height << " pixels";
  EXPECT_EQ(a.width, 320);
  EXPECT_EQ(a.height, 240);
  EXPECT_EQ(encode_png(a), encode_png(b));
  // Something was drawn besides the background.
  int non_background = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) non_background += !(a.at(x, y) == Rgb{236, 240, 245});
  EXPECT_GT(non_background, a.width * a.height / 2);
}

TEST(ExplainingMoment, CaughtIsTheBallAtTheCupsMouth) {
  const GoldenTrial g("ds_nominal_caught");
  ASSERT_EQ(g.trace.outcome, Outcome::Caught);
  const double t = explaining_moment(g.trace, g.in.model, g.in.description);
  // The state before the first one inside: above the mouth, within a few centimetres of it.
  const std::size_t k = g.index_at(t);
  ASSERT_LT(k + 1, g.trace.states.size());
  const replay::State& s = g.trace.states[k];
  EXPECT_FALSE(g.inside_cup(s)) << "t = " << t;
  EXPECT_TRUE(g.inside_cup(g.trace.states[k + 1])) << "t = " << t;
  const Eigen::Vector3d p = g.ball_in_cup(s);
  EXPECT_LT(std::hypot(p.x(), p.y()), g.trace.cup.shape.inner_radius);
  EXPECT_GT(p.z(), g.trace.cup.shape.rim);
  EXPECT_LT(p.z(), g.trace.cup.shape.rim + 0.1);
}

TEST(ExplainingMoment, BouncedOutShowsTheBallOutsideTheCupGoingAway) {
  const GoldenTrial g("unlined_cup_bounced_out");
  ASSERT_EQ(g.trace.outcome, Outcome::BouncedOut);
  const double t = explaining_moment(g.trace, g.in.model, g.in.description);
  const std::size_t k = g.index_at(t);
  ASSERT_LT(k + 1, g.trace.states.size());
  EXPECT_FALSE(g.inside_cup(g.trace.states[k])) << "t = " << t;
  // After the catch moment, which alone would look like a catch.
  EXPECT_GT(t, catch_moment(g.trace));
  // Clear of the cup's mouth and moving away from it.
  const Eigen::Vector3d mouth(0, 0, g.trace.cup.shape.rim);
  const Eigen::Vector3d p = g.ball_in_cup(g.trace.states[k]);
  EXPECT_GT((p - mouth).norm(), 0.2) << p.transpose();
  EXPECT_GT((g.ball_in_cup(g.trace.states[k + 1]) - mouth).norm(), (p - mouth).norm());
}

TEST(ExplainingMoment, HitRimShowsTheBallAtTheRim) {
  const GoldenTrial g("hit_rim_calibration");
  ASSERT_EQ(g.trace.outcome, Outcome::HitRim);
  const double t = explaining_moment(g.trace, g.in.model, g.in.description);
  const Eigen::Vector3d p = g.ball_in_cup(g.state_at(t));
  // Within a ball's diameter of the rim's circle, and not inside.
  const double from_rim = std::hypot(std::hypot(p.x(), p.y()) - g.trace.cup.shape.inner_radius, p.z() - g.trace.cup.shape.rim);
  EXPECT_LT(from_rim, 2.0 * g.trace.ball_radius) << "t = " << t << ", ball in the cup frame " << p.transpose();
  EXPECT_FALSE(g.inside_cup(g.state_at(t)));
}

TEST(ExplainingMoment, MissedIsTheClosestApproach) {
  const GoldenTrial g("missed_calibration");
  ASSERT_EQ(g.trace.outcome, Outcome::Missed);
  ASSERT_GT(g.trace.closest_time, 0.0);
  EXPECT_EQ(explaining_moment(g.trace, g.in.model, g.in.description), g.trace.closest_time);
  EXPECT_EQ(parse_moment(g.trace, g.in.model, g.in.description, "outcome"), g.trace.closest_time);
  EXPECT_EQ(parse_moment(g.trace, g.in.model, g.in.description, "catch"), g.trace.closest_time);
}

TEST(ExplainingMoment, ALiveTraceGivesTheReplaysMoment) {
  const GoldenTrial g("unlined_cup_bounced_out");
  TraceObserver live(g.in.config);
  run_trial(g.in.model, g.in.description, g.in.config, g.in.ball_throw, &live);
  EXPECT_EQ(live.trace.outcome, g.trace.outcome);
  EXPECT_EQ(explaining_moment(live.trace, g.in.model, g.in.description),
            explaining_moment(g.trace, g.in.model, g.in.description));
}

TEST(Render, OverlayDrawsTheTimeStampAndTheLegendDeterministically) {
  std::string why;
  Renderer* gl = renderer(&why);
  ASSERT_NE(gl, nullptr) << why;
  const GoldenTrial g("hit_rim_calibration");
  const double t = explaining_moment(g.trace, g.in.model, g.in.description);
  const Image plain = gl->render(trial_scene(g.trace, g.in.model, g.in.description, t, 320, 240), 320, 240);
  Image shown = plain, again = plain;
  draw_overlay(shown, g.trace, t);
  draw_overlay(again, g.trace, t);
  EXPECT_EQ(encode_png(again), encode_png(shown));
  // Text and swatches in the top band (time stamp, outcome) and the bottom band (legend).
  auto differing = [&](int y0, int y1) {
    int n = 0;
    for (int y = y0; y < y1; ++y)
      for (int x = 0; x < 320; ++x) n += !(plain.at(x, y) == shown.at(x, y));
    return n;
  };
  EXPECT_GT(differing(0, 16), 300);
  EXPECT_GT(differing(224, 240), 300);
  // Dark text pixels in both bands, not only the translucent band.
  auto dark = [&](int y0, int y1) {
    int n = 0;
    for (int y = y0; y < y1; ++y)
      for (int x = 0; x < 320; ++x) n += shown.at(x, y).r < 90 && shown.at(x, y).g < 90 && shown.at(x, y).b < 90;
    return n;
  };
  EXPECT_GT(dark(0, 16), 40);
  EXPECT_GT(dark(224, 240), 40);
  // The outcome in red beside the time stamp.
  int red = 0;
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 200; ++x) red += shown.at(x, y).r > 150 && shown.at(x, y).g < 80 && shown.at(x, y).b < 80;
  EXPECT_GT(red, 20);
  // The middle of the picture is left as rendered.
  EXPECT_EQ(differing(20, 220), 0);
}

// At a long motion-capture latency the observed trail is what the robot had: it ends a latency
// behind the ball, not at it; and before the ball reaches the cup the outcome is not shown as if
// it had happened (grey, with its time), after it is (red).
TEST(Render, TheObservedTrailEndsWhereTheRobotsNewestSampleWasAndTheOutcomeWaitsForItsTime) {
  GoldenTrial g("hit_rim_calibration");
  for (TrialTrace::Sample& o : g.trace.observations) o.t_available = o.t_measured + 0.3;
  const double t = 0.6;
  const RenderScene scene = trial_scene(g.trace, g.in.model, g.in.description, t, 320, 240);
  Eigen::Vector3d newest = Eigen::Vector3d::Zero();
  double measured = -1;
  for (const TrialTrace::Sample& o : g.trace.observations)
    if (o.t_available <= t && o.t_measured > measured) {
      measured = o.t_measured;
      newest = o.p;
    }
  ASSERT_NEAR(measured, 0.3, 0.011);
  const auto observed = std::find_if(scene.lines.begin(), scene.lines.end(),
                                     [](const RenderLine& l) { return l.radius == 0.008; });
  ASSERT_NE(observed, scene.lines.end());
  EXPECT_EQ(observed->points.back(), newest) << "the trail ends at the newest sample available at t";

  std::string why;
  Renderer* gl = renderer(&why);
  ASSERT_NE(gl, nullptr) << why;
  const auto red_in_top_band = [&](double at) {
    Image img = gl->render(trial_scene(g.trace, g.in.model, g.in.description, at, 320, 240), 320, 240);
    draw_overlay(img, g.trace, at);
    int red = 0;
    for (int y = 0; y < 16; ++y)
      for (int x = 0; x < 320; ++x) red += img.at(x, y).r > 150 && img.at(x, y).g < 80 && img.at(x, y).b < 80;
    return red;
  };
  ASSERT_GT(g.trace.closest_time, 0.5);
  EXPECT_EQ(red_in_top_band(0.5), 0) << "the hit_rim to come is not shown in red at 0.5 s";
  EXPECT_GT(red_in_top_band(g.trace.closest_time), 20);
}

TEST(Render, ThumbnailMagnifiesTheCupAndTheBallInACorner) {
  std::string why;
  Renderer* gl = renderer(&why);
  ASSERT_NE(gl, nullptr) << why;
  const GoldenTrial g("hit_rim_calibration");
  const double t = explaining_moment(g.trace, g.in.model, g.in.description);
  Image plain = gl->render(trial_scene(g.trace, g.in.model, g.in.description, t, 320, 240), 320, 240);
  draw_overlay(plain, g.trace, t);
  const Image shown = thumbnail(*gl, g.trace, g.in.model, g.in.description, t);
  auto yellow = [](const Image& img) {
    int n = 0;
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x) n += img.at(x, y).r > 140 && img.at(x, y).g > 140 && img.at(x, y).b < 90;
    return n;
  };
  // The ball is a few pixels across in the whole picture, many times that in the close-up.
  EXPECT_GT(yellow(shown), yellow(plain) + 150) << yellow(plain) << " ball pixels without the close-up";
  // The ball far from the cup (out of reach): no close-up.
  const GoldenTrial far("no_plan_out_of_reach");
  const double t_far = explaining_moment(far.trace, far.in.model, far.in.description);
  Image far_plain = gl->render(trial_scene(far.trace, far.in.model, far.in.description, t_far, 320, 240), 320, 240);
  draw_overlay(far_plain, far.trace, t_far);
  EXPECT_EQ(encode_png(thumbnail(*gl, far.trace, far.in.model, far.in.description, t_far)), encode_png(far_plain));
}

TEST(Render, FramingFillsThePictureWithTheRobotAndTheBallPath) {
  std::string why;
  Renderer* gl = renderer(&why);
  ASSERT_NE(gl, nullptr) << why;
  for (const char* name :
       {"ds_nominal_caught", "unlined_cup_bounced_out", "hit_rim_calibration", "missed_calibration"}) {
    const GoldenTrial g(name);
    const double t = explaining_moment(g.trace, g.in.model, g.in.description);
    RenderScene scene = trial_scene(g.trace, g.in.model, g.in.description, t, 320, 240);
    scene.floor_grid = false;  // only the robot, the ball and its paths differ from the background
    const Image img = gl->render(scene, 320, 240);
    int x0 = 320, x1 = -1, y0 = 240, y1 = -1;
    for (int y = 0; y < 240; ++y)
      for (int x = 0; x < 320; ++x)
        if (!(img.at(x, y) == scene.background)) {
          x0 = std::min(x0, x);
          x1 = std::max(x1, x);
          y0 = std::min(y0, y);
          y1 = std::max(y1, y);
        }
    const double w = (x1 - x0 + 1) / 320.0, h = (y1 - y0 + 1) / 240.0;
    EXPECT_TRUE(w >= 0.6 || h >= 0.6) << name << ": drawn box " << w << " x " << h << " of the picture";
    // The robot itself, not only the ball's paths crossing the picture: the cup and the base's
    // far corner are apart by most of the height less the overlay's bands.
    JointVector q;
    const replay::State* s = &g.trace.states.front();
    for (const replay::State& x : g.trace.states)
      if (std::abs(x[0] - t) < std::abs((*s)[0] - t)) s = &x;
    for (int k = 0; k < kDof; ++k) q[k] = (*s)[static_cast<std::size_t>(7 + k)];
    const std::vector<Eigen::Isometry3d> frames = link_frames_at(g.in.description, g.in.model, q);
    Eigen::Vector2d cup_px, base_px;
    const int cup = g.in.description.link_index(g.trace.cup_link);
    ASSERT_TRUE(scene.camera.project(frames[static_cast<std::size_t>(cup)].translation(), 320, 240, cup_px));
    ASSERT_TRUE(scene.camera.project(frames[0].translation(), 320, 240, base_px));
    EXPECT_GT(std::abs(base_px.y() - cup_px.y()), 0.4 * 240) << name;
  }
}

TEST(Render, ReportTimeThumbnailsAreDrawnForMissingFailuresOnly) {
  std::string why;
  Renderer* gl = renderer(&why);
  ASSERT_NE(gl, nullptr) << why;
  namespace fs = std::filesystem;
  const std::string dir = ::testing::TempDir() + "report_thumbnails";
  fs::remove_all(dir);
  Scenario manifest;
  manifest.inputs.robot.path = testing::asset("robot/ur10_ridgeback.json");
  manifest.inputs.urdf.path = testing::asset("robot/ur10_ridgeback.urdf");
  std::vector<TrialRecord> records;
  auto add = [&](int index, Outcome outcome, const char* golden_name) {
    TrialRecord r;
    r.index = index;
    r.planner = "ds";
    r.result.outcome = outcome;
    records.push_back(r);
    if (golden_name == nullptr) return;
    fs::create_directories(fs::path(replay_path(dir, index, "ds")).parent_path());
    fs::copy_file(golden_path(golden_name), replay_path(dir, index, "ds"));
  };
  add(0, Outcome::Caught, "ds_nominal_caught");            // not a failure: no picture
  add(1, Outcome::BouncedOut, "unlined_cup_bounced_out");  // drawn
  add(2, Outcome::HitRim, "hit_rim_calibration");          // has a thumbnail already: kept
  add(3, Outcome::Missed, nullptr);                         // no replay: nothing to draw from
  add(4, Outcome::Missed, "missed_calibration");            // drawn
  write_campaign(dir, manifest, records);
  fs::create_directories(dir + "/thumbnails");
  const Image existing(7, 5, {1, 2, 3});
  write_png(existing, thumbnail_path(dir, 2, "ds"));

  // Without EGL: a note and no pictures, no exception.
  ::setenv("CATCHSIM_EGL_PLATFORM", "none-such", 1);
  std::string note;
  EXPECT_EQ(render_missing_failure_thumbnails(dir, records, &note), 0);
  ::unsetenv("CATCHSIM_EGL_PLATFORM");
  EXPECT_THAT(note, HasSubstr("CATCHSIM_EGL_PLATFORM=none-such"));
  EXPECT_FALSE(fs::exists(thumbnail_path(dir, 1, "ds")));

  note.clear();
  EXPECT_EQ(render_missing_failure_thumbnails(dir, records, &note), 2) << note;
  EXPECT_EQ(note, "");
  EXPECT_FALSE(fs::exists(thumbnail_path(dir, 0, "ds")));
  EXPECT_FALSE(fs::exists(thumbnail_path(dir, 3, "ds")));
  EXPECT_EQ(read_png(thumbnail_path(dir, 2, "ds")).rgb, existing.rgb);
  // At the moment that explains the outcome, as `catchsim thumbnail` draws it.
  const GoldenTrial g("unlined_cup_bounced_out");
  const Image expected =
      thumbnail(*gl, g.trace, g.in.model, g.in.description, explaining_moment(g.trace, g.in.model, g.in.description));
  EXPECT_EQ(read_png(thumbnail_path(dir, 1, "ds")).rgb, expected.rgb);
  EXPECT_EQ(read_png(thumbnail_path(dir, 4, "ds")).width, 320);
  // Drawn once: a second call has nothing left to do.
  EXPECT_EQ(render_missing_failure_thumbnails(dir, records, &note), 0);
}

TEST(Render, PngRoundTripsAndBadInputIsNamed) {
  Image img(7, 5, {10, 20, 30});
  img.set(3, 2, {200, 100, 50});
  const std::string path = ::testing::TempDir() + "rt.png";
  write_png(img, path);
  const Image back = read_png(path);
  EXPECT_EQ(back.rgb, img.rgb);
  EXPECT_THAT([&] { write_png(img, "/nonexistent-dir/x.png"); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("/nonexistent-dir/x.png: cannot write")));
  const TrialTrace empty;
  EXPECT_THAT([&] { (void)parse_moment(empty, testing::robot(), testing::robot_description(), "soon"); },
              ::testing::ThrowsMessage<InputError>(
                  HasSubstr("expected 'outcome', 'catch' or a time >= 0 in seconds, got 'soon'")));
  std::string why;
  if (Renderer* gl = renderer(&why)) {
    EXPECT_THROW(gl->render(RenderScene{}, 0, 10), InputError);
    EXPECT_THAT(gl->description(), HasSubstr("OpenGL"));
  }
}

}  // namespace
}  // namespace catchsim
