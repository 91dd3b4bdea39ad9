#pragma once
/// Records a trial into a replay file (catchsim/replays/replay.hpp) as it runs.

#include <memory>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "catchsim/experiments/campaign.hpp"
#include "catchsim/sim/trial.hpp"
#include "catchsim/replays/replay.hpp"

namespace catchsim {

/// The build as it affects floating-point results: compiler, flags, Bullet, and the CPU features
/// glibc's libm dispatches on. Two builds with the same fingerprint reproduce bit for bit.
std::string build_fingerprint();
std::string catchsim_version();

/// The state sample the recorder writes for a step; verification samples with it too.
replay::State state_of(const StepRecord& s);

/// A TrialObserver writing every channel of the replay format. The file is complete once
/// finish() has run (run_trial calls it); a crash before that leaves a salvageable file.
class ReplayRecorder : public TrialObserver {
 public:
  /// The exact state and /catchsim/joints every this many physics steps (100 Hz at 1 kHz, the
  /// mocap rate); /catchsim/ball every kPlotEvery (50 Hz); the 3D channels (/tf, /scene) every
  /// kSceneEvery (25 Hz, smooth enough to watch). Fewer, larger messages keep recording within
  /// 10 % of a trial's cost.
  static constexpr long kStateEvery = 10;
  static constexpr long kPlotEvery = 20;
  static constexpr long kSceneEvery = 40;

  /// For a trial from a recording, `recorded` is its flight (written to the header) and
  /// `ball_throw` the flight's state at its first sample.
  ReplayRecorder(const std::string& path, const RobotModel& model, const RobotDescription& description,
                 const TrialConfig& config, const Throw& ball_throw, const RecordedFlight* recorded = nullptr);

  void observation(const MocapObservation& obs) override;
  void estimate(double t, const BallEstimator& estimator, const BallParabola* fit) override;
  void plan(double t, const PlanResult& plan, bool accepted, double t_active) override;
  void step(long step, const StepRecord& s, const World& world) override;
  void contact(const BallImpact& impact) override;
  void camera_frame(std::size_t camera, double t, const Eigen::Isometry3d& X_WC, const CameraFrame& frame,
                    const BallDetection* detection, const World& world) override;
  void finish(const TrialResult& result) override;

  /// Also writes what the cameras saw (replay.hpp's /cameraK/* channels): each camera's
  /// calibration, every frame's detection, and the image and depth of every `every`-th frame while
  /// the frames written stay within `budget_bytes` of payload; later frames' images are left out
  /// and counted. 0: none (the default).
  void record_camera_frames(int every, std::uint64_t budget_bytes);
  int camera_frames_written() const { return frames_written_; }
  int camera_frames_over_budget() const { return frames_over_budget_; }

  std::uint64_t bytes_written() const { return writer_.bytes_written(); }

 private:
  /// The frame /scene is drawn in and the root of /tf.
  static constexpr const char* kWorldFrame = "world";
  /// The 3D channels (/tf and /scene) of one step.
  void scene(const StepRecord& s, const World& world);

  const RobotModel& model_;
  const RobotDescription& description_;
  double ball_radius_;
  replay::Writer writer_;
  std::vector<Eigen::Vector3d> observations_;
  std::size_t new_observations_from_ = 0;  ///< the first observation since the last scene
  std::vector<Eigen::Isometry3d> frames_;   ///< every link's world frame, reused scene after scene
  std::string text_;  ///< the JSON of the message being written, its capacity kept
  bool have_prediction_ = false;
  BallParabola prediction_;
  double prediction_t_ = 0.0;
  bool have_catch_point_ = false;
  Eigen::Vector3d catch_point_ = Eigen::Vector3d::Zero();
  std::vector<CameraParams> cameras_;
  std::vector<long> camera_frames_seen_;  ///< per camera
  int frames_every_ = 0;
  std::uint64_t frames_budget_ = 0, frames_bytes_ = 0;
  int frames_written_ = 0, frames_over_budget_ = 0;
};

/// Which trials of a campaign write a replay file to OUT/replays/.
enum class RecordMode { None, Failed, All };
/// "none", "failed" or "all"; InputError otherwise.
RecordMode parse_record_mode(const std::string& text);

/// A campaign's replay files: a recorder per trial writing OUT/replays/INDEX-PLANNER.mcap (the
/// directory made on first use); with Failed, a caught trial's file is removed as the trial ends,
/// and a file that would take this run's kept files past `budget_bytes` is removed too (the
/// report reruns its trial instead). An empty factory for None.
ObserverFactory campaign_recorders(RecordMode mode, const std::string& out_dir, const RobotModel& model,
                                   const RobotDescription& description,
                                   std::uint64_t budget_bytes = std::numeric_limits<std::uint64_t>::max());

}  // namespace catchsim
