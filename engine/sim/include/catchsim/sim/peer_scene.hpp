#pragma once
/// `catchsim bench-peers`: one catch as a scene other simulators can run — the robot with its cup
/// as URDF (collision shapes and inertials, from the description the world is built from), the
/// ball's release, and the joint velocity commands a closed-loop trial sent, one per physics step —
/// and catchsim's own cost and trajectories on it, for bench/peers/ to set MuJoCo and PyBullet beside.

#include "catchsim/sim/trial.hpp"

#include <string>
#include <vector>

namespace catchsim {

struct PeerScene {
  RobotDescription description;  ///< with the cup on its link
  WorldParams world;             ///< one physics step per command, no air drag or spin
  std::string cup_link;
  std::vector<std::string> joints;  ///< the joints in JointVector order (the model's: the arm's, then the base's)
  JointVector q0 = JointVector::Zero(), qd0 = JointVector::Zero();
  Eigen::Vector3d ball_p0 = Eigen::Vector3d::Zero(), ball_v0 = Eigen::Vector3d::Zero();
  std::vector<JointVector> commands;  ///< each held through one physics step
};

/// The trial of `config` on `release`, its commands recorded, in a world stepping once per command
/// at world.dt (the peers' fixed step: no finer step near the robot) with air drag and Magnus off
/// (the peers have neither).
PeerScene record_peer_scene(const RobotModel& model, const RobotDescription& description, const TrialConfig& config,
                            const Throw& release);

struct PeerRun {
  std::vector<Eigen::Vector3d> ball, cup;  ///< after each step, the initial state first
  double seconds = 0.0;                    ///< of stepping alone
  /// The first step in which the ball touched something (ball[first_contact + 1] is after it);
  /// -1 if it never did.
  long first_contact = -1;
};

/// The commands played open loop in a fresh world: positions after each step, and the wall time of
/// the steps (building the world not counted).
PeerRun run_peer_scene(const PeerScene& scene, const RobotModel& model);

/// The URDF of a description: links with their inertials and collision shapes (in-memory meshes as
/// convex-hull OBJ files written under `dir`/meshes/), joints with origins, axes and limits; no visuals.
std::string peer_urdf(const RobotDescription& description, const std::string& dir);

/// `dir`/robot.urdf, its meshes and `dir`/scene.json (bench/peers/README.md gives the format), with
/// `reference` as catchsim's trajectories and `us_per_step` its median cost.
void write_peer_scene(const PeerScene& scene, const PeerRun& reference, double us_per_step, const std::string& dir);
/// catchsim's run as bench/peers/ writes a peer's: engine, cost per step (median and best of the
/// runs), the trajectories.
void write_peer_result(const PeerScene& scene, const PeerRun& run, double us_median, double us_best,
                       const std::string& path);

}  // namespace catchsim
