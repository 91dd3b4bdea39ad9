// Recordings: the CSV reader (frames, units, every malformed input named) and the cutting of a
// long recording into throws, against recordings whose throws are known.

#include "catchsim/throws/random.hpp"
#include "catchsim/throws/segmentation.hpp"
#include "catchsim/planners/ball.hpp"
#include "test_support.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

namespace catchsim {
namespace {

using ::testing::HasSubstr;

std::string temp_file(const std::string& name, const std::string& text) {
  const std::string path = (std::filesystem::temp_directory_path() / ("catchsim_rec_" + name)).string();
  std::ofstream(path) << text;
  return path;
}

std::string read_error(const std::string& name, const std::string& text, const RecordingFrame& frame = {}) {
  try {
    (void)read_recording_csv(temp_file(name, text), frame);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

/// A session as a mocap records it at 100 Hz with 2 mm noise: for each throw the ball at rest in
/// the hand, 0.15 s of wind-up, the flight until it is caught (or lands), and rest again.
struct Session {
  std::string csv;
  std::vector<Throw> truth;
  std::vector<double> release_times;
};

Session session(int throws, std::uint64_t seed, double rate_hz = 100.0) {
  Session s;
  Rng rng(seed, 0, 0);
  std::ostringstream out;
  out.precision(17);
  out << "t,x,y,z\n";
  double t = 0.0;
  const double dt = 1.0 / rate_hz, W = 0.15;
  auto sample = [&](const Eigen::Vector3d& p) {
    out << t << "," << p.x() + 0.002 * rng.normal() << "," << p.y() + 0.002 * rng.normal() << ","
        << p.z() + 0.002 * rng.normal() << "\n";
    t += dt;
  };
  for (int i = 0; i < throws; ++i) {
    const Eigen::Vector3d p_r(2.5 + 0.3 * rng.uniform(), 2.5 + 0.3 * rng.uniform(), 1.4 + 0.3 * rng.uniform());
    const Eigen::Vector3d v(-2.4 + 0.3 * rng.uniform(), -2.4 + 0.3 * rng.uniform(), 4.5 + 0.4 * rng.uniform());
    for (int k = 0; k < static_cast<int>(0.5 * rate_hz); ++k) sample(p_r - 0.5 * v * W);  // at rest in the hand
    const double t_release = t + W;
    while (t < t_release - 1e-9) {
      const double tau = t - t_release;
      sample(p_r + v * tau + v * (tau * tau / (2.0 * W)));
    }
    s.release_times.push_back(t_release);
    s.truth.push_back({p_r, v});
    Eigen::Vector3d p = p_r;
    const double t_catch = t_release + 0.9;
    while (t < t_catch) {
      const double tau = t - t_release;
      p = p_r + v * tau + Eigen::Vector3d(0, 0, -0.5 * kGravity * tau * tau);
      sample(p);
    }
    for (int k = 0; k < static_cast<int>(0.8 * rate_hz); ++k) sample(p);  // caught, then held
  }
  s.csv = out.str();
  return s;
}

TEST(Recording, CutsASessionIntoItsThrowsWithTheirReleaseStates) {
  const Session s = session(6, testing::test_seed());
  const Recording r = read_recording_csv(temp_file("session.csv", s.csv), RecordingFrame{});
  const Segmentation seg = segment_throws(r, SegmentParams{});
  ASSERT_EQ(seg.throws.size(), 6u);
  EXPECT_TRUE(seg.skipped.empty()) << seg.skipped.front().why;
  double worst_p = 0.0, worst_v = 0.0, worst_t = 0.0;
  for (std::size_t i = 0; i < 6; ++i) {
    const RecordedThrow& t = seg.throws[i];
    EXPECT_EQ(t.id, static_cast<std::int64_t>(i));
    // The hand's last sample or two may fit the flight too; the fit's state is at the first sample.
    const double lead = s.release_times[i] - t.t0;
    worst_t = std::max(worst_t, std::abs(lead));
    const double tau = t.t0 - s.release_times[i];
    const Eigen::Vector3d p_true = s.truth[i].p + s.truth[i].v * tau + Eigen::Vector3d(0, 0, -0.5 * kGravity) * tau * tau;
    const Eigen::Vector3d v_true = s.truth[i].v + Eigen::Vector3d(0, 0, -kGravity) * tau;
    worst_p = std::max(worst_p, (t.release.p - p_true).norm());
    worst_v = std::max(worst_v, (t.release.v - v_true).norm());
    EXPECT_GT(t.t1 - t.t0, 0.8) << "the flight lasts 0.9 s";
    EXPECT_LT(t.rms_residual, 0.003);
  }
  std::printf("6 throws: release within %.0f ms, fitted position within %.1f mm, velocity within %.3f m/s\n",
              1e3 * worst_t, 1e3 * worst_p, worst_v);
  EXPECT_LE(worst_t, 0.025);
  EXPECT_LT(worst_p, 0.005);
  EXPECT_LT(worst_v, 0.05);
}

TEST(Recording, AWindowRefusedByChanceRarelyCutsAFlightInTwo) {
  // At 250 Hz a flight spans about 190 windows, each refused by chance 1 in 1000 times. Without
  // joining the runs around such a window, 6 of these 200 flights were cut in two (3 %). Joined
  // where the fits either side meet, none of 1,800 over seeds 1 to 9 was.
  const Session s = session(200, testing::test_seed() + 2, 250.0);
  const Segmentation seg = segment_throws(read_recording_csv(temp_file("fast.csv", s.csv), {}), SegmentParams{});
  std::printf("200 throws at 250 Hz: %zu found\n", seg.throws.size());
  EXPECT_GE(seg.throws.size(), 200u);
  EXPECT_LE(seg.throws.size(), 201u);
  EXPECT_TRUE(seg.skipped.empty());
}

TEST(Recording, UnitsAxesAndPlacementReachTheWorld) {
  // The same point recorded in millimetres, y up, from an origin at (1, 2, 0) turned 90 degrees.
  RecordingFrame f;
  f.unit = 0.001;
  f.y_up = true;
  f = with_placement(f, "1,2,0,90", "--recording-transform");
  const Recording r = read_recording_csv(temp_file("mm.csv", "t,x,y,z,frame\n0,1000,1500,-500,vicon\n"), f);
  // (1000, 1500, -500) mm, y up -> (1, 0.5, 1.5) m; yawed 90 degrees -> (-0.5, 1, 1.5); placed.
  EXPECT_NEAR((r.samples[0].p_W - Eigen::Vector3d(0.5, 3.0, 1.5)).norm(), 0.0, 1e-12);
  EXPECT_THAT([&] { (void)with_placement(f, "1,2,nan,0", "--recording-transform"); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("--recording-transform: expected x,y,z,yaw_deg")));
}

TEST(Recording, ThrowIdsKeepThrowsApartAndAreReportedWhenEmpty) {
  const Session s = session(2, testing::test_seed() + 1);
  // The same session with ids: rows of the first throw id 7, of the second 9, and a stray id 3.
  std::istringstream in(s.csv);
  std::ostringstream out;
  std::string line;
  std::getline(in, line);
  out << "throw_id," << line << "\n";
  const std::size_t rows_per_throw = std::count(s.csv.begin(), s.csv.end(), '\n') / 2;
  for (std::size_t k = 0; std::getline(in, line); ++k) out << (k < rows_per_throw ? 7 : 9) << "," << line << "\n";
  out << "3,100,0,0,1\n3,100.01,0,0,1\n";
  const Recording r = read_recording_csv(temp_file("ids.csv", out.str()), RecordingFrame{});
  const Segmentation seg = segment_throws(r, SegmentParams{});
  ASSERT_EQ(seg.throws.size(), 2u);
  EXPECT_EQ(seg.throws[0].id, 7);
  EXPECT_EQ(seg.throws[1].id, 9);
  ASSERT_EQ(seg.skipped.size(), 1u);
  EXPECT_EQ(seg.skipped[0].id, 3);
  EXPECT_THAT(seg.skipped[0].why, HasSubstr("shorter than one free-flight window (0.15 s)"));
}

TEST(Recording, ShortFlightsAreSkippedWithTheirReason) {
  // 0.18 s of free flight only: long enough for a free-flight window, too short for a throw.
  std::ostringstream out;
  out.precision(17);
  out << "t,x,y,z\n";
  for (int k = 0; k < 19; ++k) {
    const double t = 0.01 * k;
    out << t << "," << t << ",0," << 2.0 + 3.0 * t - 0.5 * kGravity * t * t << "\n";
  }
  const Segmentation seg = segment_throws(read_recording_csv(temp_file("short.csv", out.str()), {}), SegmentParams{});
  EXPECT_TRUE(seg.throws.empty());
  ASSERT_EQ(seg.skipped.size(), 1u);
  EXPECT_THAT(seg.skipped[0].why, HasSubstr("shorter than 0.2 s"));
}

TEST(Recording, EveryMalformedInputIsNamed) {
  EXPECT_THAT(read_error("empty.csv", ""), HasSubstr("no header line naming t,x,y,z"));
  EXPECT_THAT(read_error("nohdr.csv", "0,1,2,3\n"), HasSubstr(":1: expected the header naming t,x,y,z"));
  EXPECT_THAT(read_error("missing.csv", "t,x,y\n0,1,2\n"), HasSubstr("no column z"));
  EXPECT_THAT(read_error("unknown.csv", "t,x,y,z,speed\n"), HasSubstr("unknown column 'speed'"));
  EXPECT_THAT(read_error("twice.csv", "t,x,y,z,x\n"), HasSubstr("column x twice"));
  EXPECT_THAT(read_error("text.csv", "t,x,y,z\n0,1,abc,3\n"), HasSubstr(":2: column y: 'abc' is not a finite number"));
  EXPECT_THAT(read_error("nan.csv", "t,x,y,z\n0,1,2,nan\n"), HasSubstr("column z: 'nan' is not a finite number"));
  EXPECT_THAT(read_error("width.csv", "t,x,y,z\n0,1,2\n"), HasSubstr(":2: expected 4 values, got 3"));
  EXPECT_THAT(read_error("back.csv", "t,x,y,z\n0.5,1,2,3\n0.4,1,2,3\n"),
              HasSubstr(":3: t = 0.4 s does not follow 0.5 s (line 2): stamps must increase"));
  EXPECT_THAT(read_error("dup.csv", "t,x,y,z\n0.5,1,2,3\n0.5,1,2,3\n"), HasSubstr("does not follow 0.5 s"));
  EXPECT_THAT(read_error("gap.csv", "throw_id,t,x,y,z\n1,0,1,2,3\n1,2,1,2,3\n"),
              HasSubstr("a gap of 2 s inside throw 1 (more than 0.5 s)"));
  EXPECT_THAT(read_error("id.csv", "throw_id,t,x,y,z\n1.5,0,1,2,3\n"), HasSubstr("column throw_id: '1.5' is not an integer"));
  RecordingFrame vicon;
  vicon.frame = "vicon";
  EXPECT_THAT(read_error("frame.csv", "t,x,y,z,frame\n0,1,2,3,optitrack\n", vicon),
              HasSubstr("column frame: 'optitrack', expected 'vicon'"));
  EXPECT_THAT(read_error("only.csv", "t,x,y,z\n# nothing\n"), HasSubstr("no samples after the header"));
  EXPECT_THAT(read_error("none.csv", "", RecordingFrame{}), HasSubstr("none.csv: no header"));
  EXPECT_THAT([] { (void)read_recording_csv("/nonexistent/r.csv", {}); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("/nonexistent/r.csv: cannot open recording")));
}

}  // namespace
}  // namespace catchsim
