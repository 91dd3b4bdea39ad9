#pragma once
/// What a catchsim camera (catchsim/sim/camera.hpp) sees of a scene, rendered through EGL: its
/// colour and linear depth at its own intrinsics and pose, before its noise.

#include "catchsim/sim/camera.hpp"
#include "catchsim/sim/trial.hpp"
#include "catchsim/viz/render.hpp"

namespace catchsim {

/// The render camera of a catchsim camera whose optical frame is X_WC in the world (z forward,
/// y down the image): its pinhole, and near and far planes around its depth range.
Camera render_camera(const CameraParams& camera, const Eigen::Isometry3d& X_WC);

/// The scene as the camera sees it, noiseless and point-sampled (one sample at each pixel's
/// centre): colour, and depth along its axis (m; where nothing was drawn, the far plane, which its
/// depth range then leaves invalid).
CameraFrame camera_frame(Renderer& renderer, RenderScene scene, const CameraParams& camera,
                         const Eigen::Isometry3d& X_WC);

/// One camera frame for a reader: the colour image as the detector saw it (noise and all) with
/// the detection's circle (its centroid, the radius its distance gives) and a cross where the
/// ball's centre truly is (truth_C, in the optical frame; nullptr: not drawn), an 8x inset around
/// the ball, the depth beside it, and a caption.
Image camera_view(const CameraParams& camera, const CameraFrame& frame, const BallDetection* detection,
                  const Eigen::Vector3d* truth_C, double ball_radius, const std::string& caption);

/// What a trial's cameras see, drawn through a renderer: the robot with the trial's cup at the
/// world's link frames, the ball and the floor, as they are at the frame. One per trial; the
/// renderer (an EGL context, one per thread) is the caller's.
class WorldCameras final : public CameraRenderer {
 public:
  WorldCameras(Renderer& renderer, const RobotDescription& description, const TrialConfig& config);
  CameraFrame render(const CameraParams& camera, const Eigen::Isometry3d& X_WC, const World& world) override;

 private:
  struct Visual {
    int link;
    Eigen::Isometry3d X_LS;  ///< the visual in its link's frame
  };
  Renderer& renderer_;
  RenderScene scene_;           ///< the robot's meshes (posed per frame) and the ball
  std::vector<Visual> visuals_;  ///< scene_.meshes' links, in order
};

/// WorldCameras for a trial on this thread's own renderer, made on its first use (EGL contexts
/// are per thread): what a campaign's worker gives each of its trials that sense by camera.
/// RenderUnavailable without EGL.
std::unique_ptr<CameraRenderer> thread_world_cameras(const RobotDescription& description, const TrialConfig& config);

}  // namespace catchsim
