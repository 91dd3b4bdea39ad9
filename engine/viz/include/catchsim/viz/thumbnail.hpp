#pragma once
/// Pictures of a trial: the robot (its URDF visual meshes), the cup, the ball, the observed, true
/// and predicted ball trajectories and the planned catch point, at one moment. Drawn from a
/// TrialTrace, which a replay file or a live TraceObserver provides.

#include <iosfwd>
#include <string>
#include <vector>

#include "catchsim/viz/render.hpp"
#include "catchsim/experiments/campaign.hpp"
#include "catchsim/record/replay_tools.hpp"

namespace catchsim {

/// What a picture of a trial needs, in memory.
struct TrialTrace {
  std::vector<replay::State> states;  ///< every 10 ms, as recorded
  std::vector<std::pair<double, Eigen::Vector3d>> observations;  ///< (t measured, position)
  std::vector<std::pair<double, BallParabola>> predictions;      ///< (t, the estimator's fit then)
  std::vector<std::pair<double, JointVector>> accepted_plans;    ///< (t, q_f)
  double closest_time = -1.0;
  double ball_radius = 0.033;
};

/// The trace of a replay file.
TrialTrace trace_of(const replay::Replay& r, const TrialConfig& config);

/// Collects a TrialTrace while a trial runs, with none of a replay's encoding.
class TraceObserver : public TrialObserver {
 public:
  explicit TraceObserver(double ball_radius) { trace.ball_radius = ball_radius; }
  TrialTrace trace;
  void observation(const MocapObservation& obs) override;
  void estimate(double t, const BallEstimator& estimator, const BallParabola* fit) override;
  void plan(double t, const PlanResult& plan, bool accepted, double t_active) override;
  void step(long step, const StepRecord& s, const World& world) override;
  void finish(const TrialResult& result) override;
};

/// World frame of every description link at joint positions q (the model's joint names pick the
/// joints); the same frames Bullet computes, without building a world.
std::vector<Eigen::Isometry3d> link_frames_at(const RobotDescription& description, const RobotModel& model,
                                              const JointVector& q);

/// The moment a thumbnail shows by default: when the ball came closest to the catch point.
double catch_moment(const TrialTrace& trace);
/// "catch" or a time in seconds within the recording; InputError naming the value otherwise.
double parse_moment(const TrialTrace& trace, const std::string& at);

/// The scene at time t (the nearest recorded state), framed on the robot and the throw for a
/// width x height picture.
RenderScene trial_scene(const TrialTrace& trace, const RobotModel& model, const RobotDescription& description, double t,
                        int width, int height);

Image thumbnail(Renderer& renderer, const TrialTrace& trace, const RobotModel& model,
                const RobotDescription& description, double t, int width = 320, int height = 240);

/// A campaign's pictures: a 320x240 PNG of every trial's catch moment in OUT/thumbnails/, drawn as
/// the trial ends by a renderer per worker thread (EGL contexts are per thread). Without EGL the
/// first failure is noted once on `note` and the campaign runs on without pictures.
ObserverFactory campaign_thumbnails(const std::string& out_dir, const RobotModel& model,
                                    const RobotDescription& description, std::ostream* note);

/// OUT/failures.png from the failed trials' thumbnails (up to 48, in index order); nothing when no
/// failure has one.
void write_contact_sheet(const std::vector<TrialRecord>& records, const std::string& out_dir);

}  // namespace catchsim
