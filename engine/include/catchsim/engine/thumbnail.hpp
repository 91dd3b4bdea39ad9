#pragma once
/// Pictures of a recorded trial: the robot (its URDF visual meshes), the cup, the ball, the
/// observed, true and predicted ball trajectories and the planned catch point, at one moment.

#include <string>
#include <vector>

#include "catchsim/engine/render.hpp"
#include "catchsim/engine/replay_tools.hpp"

namespace catchsim {

/// World frame of every description link at joint positions q (the model's joint names pick the
/// joints); the same frames Bullet computes, without building a world.
std::vector<Eigen::Isometry3d> link_frames_at(const RobotDescription& description, const RobotModel& model,
                                              const JointVector& q);

/// The moment a thumbnail shows by default: when the ball came closest to the catch point.
double catch_moment(const replay::Replay& r);
/// "catch" or a time in seconds; InputError naming the value otherwise.
double parse_moment(const replay::Replay& r, const std::string& at);

/// The scene at time t (the nearest recorded state), framed on the robot and the throw for a
/// width x height picture.
RenderScene trial_scene(const replay::Replay& r, const ReplayInputs& in, double t, int width, int height);

Image thumbnail(Renderer& renderer, const replay::Replay& r, const ReplayInputs& in, double t, int width = 320,
                int height = 240);

}  // namespace catchsim
