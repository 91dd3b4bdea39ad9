#pragma once
/// A camera that sees the ball: a pinhole with its intrinsics, mounted in the world or on a link,
/// its frame rate, exposure and latency, and the noise of a stereo depth camera and of a colour
/// sensor; what a rendered frame (colour and linear depth) becomes as that camera reports it; and
/// a ball detector on those frames. The rendering itself is the viz layer's (EGL): here the frame
/// is an input.

#include "catchsim/core/fields.hpp"
#include "catchsim/throws/random.hpp"

#include <Eigen/Geometry>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace catchsim {

/// Stereo depth noise: RMS = z^2 * subpixel / (fx * baseline) (Intel's depth-tuning white paper,
/// D4xx); pixels nearer than min_range, farther than max_range or at a depth edge are invalid (0).
struct DepthNoise {
  double subpixel = 0.08;  ///< disparity RMS, pixels
  double baseline = 0.05;  ///< m
  double min_range = 0.2, max_range = 10.0;  ///< m
  /// A pixel whose depth differs from a 4-neighbour's by more than this share of its own is an
  /// edge, where stereo matching fails: invalid. 0: no edge dropout.
  double edge_jump = 0.05;
  void fields(fields::Archive& a);
};

/// Colour sensor noise per channel, in 8-bit counts: shot noise sqrt(gain * value) and read noise.
struct ColourNoise {
  double shot_gain = 0.0;  ///< counts per count of signal: variance gain * value
  double read_sigma = 0.0;  ///< counts
  void fields(fields::Archive& a);
};

struct CameraParams {
  std::string name = "camera";
  int width = 424, height = 240;
  double fx = 212.0, fy = 212.0, cx = 212.0, cy = 120.0;  ///< pixels; pixel (0, 0)'s centre is at (0.5, 0.5)
  /// Where it is: on this URDF link ("" : the world), its optical centre at `position` looking at
  /// `look_at` with `up` roughly up, all in that frame (m). The optical frame: z forward, x right,
  /// y down the image.
  std::string link;
  Eigen::Vector3d position = Eigen::Vector3d(0, 0, 1), look_at = Eigen::Vector3d(1, 0, 1),
                  up = Eigen::Vector3d::UnitZ();
  double rate_hz = 90;       ///< frames per second
  double exposure = 0.0;     ///< s; 0: instantaneous, else the frame averages the exposure
  double latency = 0.0;      ///< from the frame's mid-exposure to its detection's availability, s
  bool depth = true;         ///< a depth camera (else colour only)
  DepthNoise depth_noise;
  ColourNoise colour_noise;
  /// Where the camera's presets and values come from (a data sheet, a paper), for its file.
  std::string source;

  void fields(fields::Archive& a);
  /// InputError naming the field and value: a size of 0 or over 8192, a focal length <= 0, a
  /// principal point off the image, a rate <= 0, an exposure of a frame period or more, a frame
  /// whose colour and depth take more than kMaxFrameBytes, look_at at the position.
  void validate(const std::string& where) const;
  /// The optical frame in its parent frame (the world or the link).
  Eigen::Isometry3d mount() const;
  /// Bytes of one frame: 3 per pixel of colour, 4 of depth.
  std::uint64_t frame_bytes() const;
};

inline constexpr std::uint64_t kMaxFrameBytes = 64ull << 20;  ///< 64 MiB per frame

class World;

/// A camera description file (assets/cameras/*.json); InputError naming the file otherwise.
CameraParams load_camera(const std::string& path);

/// One frame as a camera reports it: colour (RGB, row-major from the top row) and linear depth
/// along the optical axis, m (0: invalid).
struct CameraFrame {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;
  std::vector<float> depth;
};

/// Draws what a camera sees of the world as it now is, before noise: the viz layer's EGL renderer,
/// given to a trial whose sensing is its cameras (the simulation itself draws nothing).
class CameraRenderer {
 public:
  virtual ~CameraRenderer() = default;
  /// The frame of `camera` with its optical frame at X_WC in the world.
  virtual CameraFrame render(const CameraParams& camera, const Eigen::Isometry3d& X_WC, const World& world) = 0;
};

/// The depth RMS the noise model gives at depth z, m.
double depth_rms(const CameraParams& camera, double z);
/// Adds the camera's noise to a rendered frame in place: depth per the stereo model with invalid
/// pixels out of range and at edges; colour shot and read noise, clamped to 0-255. The draws come
/// from `rng`, pixel by pixel in order, so the same frame and stream give the same result.
void add_camera_noise(const CameraParams& camera, CameraFrame& frame, Rng& rng);

/// Pixel (x right, y down, continuous: pixel i spans [i, i + 1)) of a point in the optical frame;
/// false behind the camera.
bool project(const CameraParams& camera, const Eigen::Vector3d& p_C, Eigen::Vector2d& pixel);
/// The optical-frame point at pixel (u, v) and depth z along the axis.
Eigen::Vector3d back_project(const CameraParams& camera, double u, double v, double z);

/// What the detector looks for: the ball's colour as a hue band and the least saturation and value
/// a pixel needs (a tennis ball's optic yellow, hue about 60 degrees).
struct BallColour {
  double hue_lo = 40.0, hue_hi = 80.0;  ///< degrees
  double min_saturation = 0.45, min_value = 0.35;
  double radius = 0.033;  ///< the ball's, m: its centre lies this far behind the surface seen
};

struct BallDetection {
  double pixels = 0;                                ///< the blob's area, pixels
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();  ///< pixels
  Eigen::Vector3d p_C = Eigen::Vector3d::Zero();    ///< the ball's centre in the optical frame, m
  /// In (0, 1]: the blob's area against the disc the estimated centre and radius project to, and
  /// the share of its pixels with valid depth.
  double confidence = 0.0;
  /// The noise std per axis it reports, m: the standard error of its distance along the ray, the
  /// largest of its three (a depth camera: of the median of its valid depths, from their own
  /// spread, at least the noise model's; colour only: of the distance from a radius known to half
  /// a pixel).
  double sigma = 0.0;
};

/// The ball in one frame: the largest 8-connected blob of its colour, its centroid, and (a depth camera) the
/// median depth of those with valid depth plus the ball's radius along the ray; std::nullopt when
/// fewer than `min_pixels` match or (with depth) none has valid depth.
std::optional<BallDetection> detect_ball(const CameraParams& camera, const CameraFrame& frame,
                                         const BallColour& colour, int min_pixels = 4);

/// A colour camera's detection as a ray in the world: from its optical centre through the blob's
/// centroid, its direction's noise (rad) the centroid's, known to kCentroidSigmaPx.
struct BallRay {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero(), direction = Eigen::Vector3d::UnitZ();
  double sigma_angle = 0.0;
};
/// A colour-only detection's centroid (and radius) is known to half a pixel (assumed, range
/// 0.25-1: the blob's outline is classified pixel by pixel under noise).
inline constexpr double kCentroidSigmaPx = 0.5;
BallRay ball_ray(const CameraParams& camera, const Eigen::Isometry3d& X_WC, const BallDetection& detection);

/// A position with the noise std of its largest axis, m.
struct PointEstimate {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  double sigma = 0.0;
};
/// Where two or more rays meet: the point whose distances from the rays, each weighed by its
/// lateral noise there (distance times sigma_angle), have the least squared sum, and the largest
/// axis of its covariance. std::nullopt for fewer than two rays, or rays within 4 degrees of
/// parallel (the point along them is then barely known).
std::optional<PointEstimate> triangulate(const std::vector<BallRay>& rays);
/// Estimates of one point fused by their inverse variances; the fused noise is sqrt(1 / sum 1/s^2).
/// Requires a non-empty list.
PointEstimate fuse(const std::vector<PointEstimate>& estimates);

}  // namespace catchsim
