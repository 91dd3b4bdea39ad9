#include "catchsim/sim/camera.hpp"

#include <Eigen/Eigenvalues>

#include "catchsim/core/errors.hpp"
#include "catchsim/robot/types.hpp"

#include <algorithm>
#include <cmath>

namespace catchsim {

void DepthNoise::fields(fields::Archive& a) {
  a.number("subpixel", subpixel, fields::closed(0.0, 10.0));
  a.number("baseline", baseline, fields::above_up_to(0.0, 10.0));
  a.number("min_range", min_range, fields::closed(0.0, 1000.0));
  a.number("max_range", max_range, fields::above_up_to(0.0, 1000.0));
  a.number("edge_jump", edge_jump, fields::closed(0.0, 10.0));
}

void ColourNoise::fields(fields::Archive& a) {
  a.number("shot_gain", shot_gain, fields::closed(0.0, 100.0));
  a.number("read_sigma", read_sigma, fields::closed(0.0, 255.0));
}

void CameraParams::fields(fields::Archive& a) {
  a.text("name", name);
  a.integer("width", width, 1, 8192);
  a.integer("height", height, 1, 8192);
  a.number("fx", fx, fields::above_up_to(0.0, 1e6));
  a.number("fy", fy, fields::above_up_to(0.0, 1e6));
  a.number("cx", cx, fields::closed(0.0, 8192.0));
  a.number("cy", cy, fields::closed(0.0, 8192.0));
  a.text("link", link, fields::Need::Optional);
  a.vector3("position", position, fields::closed(-100.0, 100.0));
  a.vector3("look_at", look_at, fields::closed(-100.0, 100.0));
  a.vector3("up", up, fields::closed(-1.0, 1.0), fields::Need::Optional);
  a.number("rate_hz", rate_hz, fields::above_up_to(0.0, 1e4));
  a.number("exposure", exposure, fields::closed(0.0, 1.0), fields::Need::Optional);
  a.number("latency", latency, fields::closed(0.0, 2.0));
  a.boolean("depth", depth);
  a.object("depth_noise", depth_noise, fields::Need::Optional);
  a.object("colour_noise", colour_noise, fields::Need::Optional);
  a.text("source", source, fields::Need::Optional);
}

std::uint64_t CameraParams::frame_bytes() const {
  return static_cast<std::uint64_t>(width) * static_cast<std::uint64_t>(height) * (3u + (depth ? 4u : 0u));
}

void CameraParams::validate(const std::string& where) const {
  fields::validate(fields::of(const_cast<CameraParams&>(*this)), where);
  const auto refuse = [&](const std::string& field, const std::string& why) {
    throw InputError(where + ": " + field + ": " + why, field);
  };
  if (cx < 0.0 || cx > width) refuse("cx", "the principal point must lie on the image (0 to " + std::to_string(width) + "), got " + format_value(cx));
  if (cy < 0.0 || cy > height) refuse("cy", "the principal point must lie on the image (0 to " + std::to_string(height) + "), got " + format_value(cy));
  if (exposure * rate_hz >= 1.0)
    refuse("exposure", format_value(exposure) + " s is a frame period (1/rate_hz = " + format_value(1.0 / rate_hz) +
                           " s) or more");
  if (frame_bytes() > kMaxFrameBytes)
    refuse("width", std::to_string(width) + "x" + std::to_string(height) + " takes " + std::to_string(frame_bytes()) +
                        " bytes a frame, over the budget of " + std::to_string(kMaxFrameBytes));
  if ((look_at - position).norm() < 1e-6) refuse("look_at", "must differ from position");
  if ((look_at - position).normalized().cross(up).norm() < 1e-6) refuse("up", "must not lie along the line of sight");
  if (depth && depth_noise.max_range <= depth_noise.min_range)
    refuse("depth_noise.max_range", "must exceed min_range (" + format_value(depth_noise.min_range) + "), got " +
                                        format_value(depth_noise.max_range));
}

Eigen::Isometry3d CameraParams::mount() const {
  const Eigen::Vector3d z = (look_at - position).normalized();
  const Eigen::Vector3d x = z.cross(up).normalized();  // right: forward x up
  const Eigen::Vector3d y = z.cross(x);                // down the image
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear().col(0) = x;
  X.linear().col(1) = y;
  X.linear().col(2) = z;
  X.translation() = position;
  return X;
}

CameraParams load_camera(const std::string& path) {
  CameraParams c;
  fields::from_json(fields::read_file(path, "camera", 1u << 20), path, c);
  c.validate(path);
  return c;
}

double depth_rms(const CameraParams& camera, double z) {
  return z * z * camera.depth_noise.subpixel / (camera.fx * camera.depth_noise.baseline);
}

namespace {

/// Standard normal deviates by table, for the millions a frame's noise needs: the 4096 quantiles of
/// N(0, 1) at (i + 0.5) / 4096, rescaled to unit variance, five drawn from each 64-bit draw (12 bits
/// each). Its tails stop at 3.5 sigma, which sensor noise never needs to pass.
class NormalTable {
 public:
  NormalTable() {
    double sq = 0.0;
    for (int i = 0; i < kSize; ++i) {
      const double p = (i + 0.5) / kSize;
      double lo = -8.0, hi = 8.0;  // the quantile by bisection on the CDF
      for (int k = 0; k < 80; ++k) {
        const double mid = 0.5 * (lo + hi);
        (0.5 * std::erfc(-mid / std::sqrt(2.0)) < p ? lo : hi) = mid;
      }
      value_[i] = 0.5 * (lo + hi);
      sq += value_[i] * value_[i];
    }
    const double scale = 1.0 / std::sqrt(sq / kSize);
    for (double& v : value_) v *= scale;
  }
  /// The next deviate from `rng`, refilling five at a time.
  double draw(Rng& rng) {
    if (left_ == 0) {
      bits_ = rng.next();
      left_ = 5;
    }
    --left_;
    const double v = value_[bits_ & (kSize - 1)];
    bits_ >>= 12;
    return v;
  }

 private:
  static constexpr int kSize = 4096;
  double value_[kSize];
  std::uint64_t bits_ = 0;
  int left_ = 0;
};

const NormalTable& normal_table() {
  static const NormalTable table;
  return table;
}

}  // namespace

void add_camera_noise(const CameraParams& camera, CameraFrame& frame, Rng& rng) {
  NormalTable normal = normal_table();  // its own refill state: the frame's draws start afresh
  const int w = frame.width, h = frame.height;
  if (camera.depth && !frame.depth.empty()) {
    const DepthNoise& n = camera.depth_noise;
    const std::vector<float> clean = frame.depth;
    const auto at = [&](int x, int y) { return static_cast<double>(clean[static_cast<std::size_t>(y) * w + x]); };
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const double z = at(x, y);
        const double noise = normal.draw(rng);  // drawn for every pixel, so that a pixel's draw does not depend on others
        float& out = frame.depth[static_cast<std::size_t>(y) * w + x];
        if (z < n.min_range || z > n.max_range) {  // out of range (the sky among them): no edge to look for
          out = 0.0f;
          continue;
        }
        bool edge = false;
        if (n.edge_jump > 0.0) {
          const double jump = n.edge_jump * z;
          edge = (x + 1 < w && std::abs(at(x + 1, y) - z) > jump) || (x > 0 && std::abs(at(x - 1, y) - z) > jump) ||
                 (y + 1 < h && std::abs(at(x, y + 1) - z) > jump) || (y > 0 && std::abs(at(x, y - 1) - z) > jump);
        }
        out = edge ? 0.0f : static_cast<float>(z + depth_rms(camera, z) * noise);
      }
  }
  const ColourNoise& c = camera.colour_noise;
  if (c.shot_gain > 0.0 || c.read_sigma > 0.0) {
    double sigma[256];
    for (int v = 0; v < 256; ++v) sigma[v] = std::sqrt(c.shot_gain * v + c.read_sigma * c.read_sigma);
    for (std::uint8_t& v : frame.rgb) {
      // floor(x + 0.5) clamped to [0, 255], without libm's floor call (x86-64's baseline has no
      // rounding instruction): truncation is floor for the non-negative, and below 0 it clamps.
      const double x = v + sigma[v] * normal.draw(rng) + 0.5;
      const double t = x < 0.0 ? 0.0 : static_cast<double>(static_cast<long long>(std::min(x, 255.0)));
      v = static_cast<std::uint8_t>(t);
    }
  }
}

bool project(const CameraParams& camera, const Eigen::Vector3d& p_C, Eigen::Vector2d& pixel) {
  if (p_C.z() <= 0.0) return false;
  pixel = Eigen::Vector2d(camera.fx * p_C.x() / p_C.z() + camera.cx, camera.fy * p_C.y() / p_C.z() + camera.cy);
  return true;
}

Eigen::Vector3d back_project(const CameraParams& camera, double u, double v, double z) {
  return Eigen::Vector3d((u - camera.cx) / camera.fx * z, (v - camera.cy) / camera.fy * z, z);
}

namespace {

/// HSV of an 8-bit RGB pixel: hue in degrees, saturation and value in [0, 1].
void hsv(const std::uint8_t* p, double& hue, double& saturation, double& value) {
  const double r = p[0] / 255.0, g = p[1] / 255.0, b = p[2] / 255.0;
  const double hi = std::max({r, g, b}), lo = std::min({r, g, b}), d = hi - lo;
  value = hi;
  saturation = hi > 0.0 ? d / hi : 0.0;
  if (d <= 0.0) hue = 0.0;
  else if (hi == r) hue = 60.0 * std::fmod((g - b) / d + 6.0, 6.0);
  else if (hi == g) hue = 60.0 * ((b - r) / d + 2.0);
  else hue = 60.0 * ((r - g) / d + 4.0);
}

}  // namespace

std::optional<BallDetection> detect_ball(const CameraParams& camera, const CameraFrame& frame,
                                         const BallColour& colour, int min_pixels) {
  const int w = frame.width, h = frame.height;
  // The pixels of the ball's colour; noise lends it to a few elsewhere (the cup's orange, the
  // arm's shading), and one such pixel 300 px away moves a 100-pixel blob's centroid by 3 px: the
  // ball is the largest 8-connected blob among them.
  std::vector<std::uint8_t> mask(static_cast<std::size_t>(w) * h, 0);
  std::vector<std::size_t> matched;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * w + x;
      const std::uint8_t* p = &frame.rgb[3 * i];
      const int hi = std::max({p[0], p[1], p[2]}), lo = std::min({p[0], p[1], p[2]});
      // Value and saturation first: most pixels fail them without a hue.
      if (hi < colour.min_value * 255.0 || hi - lo < colour.min_saturation * hi) continue;
      double hue = 0, sat = 0, val = 0;
      hsv(p, hue, sat, val);
      if (hue < colour.hue_lo || hue > colour.hue_hi || sat < colour.min_saturation || val < colour.min_value) continue;
      mask[i] = 1;
      matched.push_back(i);
    }
  std::vector<std::size_t> blob, best;
  for (const std::size_t seed : matched) {
    if (mask[seed] != 1) continue;
    blob.assign(1, seed);
    mask[seed] = 2;
    for (std::size_t k = 0; k < blob.size(); ++k) {
      const int x = static_cast<int>(blob[k] % w), y = static_cast<int>(blob[k] / w);
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int nx = x + dx, ny = y + dy;
          if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
          const std::size_t j = static_cast<std::size_t>(ny) * w + nx;
          if (mask[j] != 1) continue;
          mask[j] = 2;
          blob.push_back(j);
        }
    }
    if (blob.size() > best.size()) best.swap(blob);
  }
  const double n = static_cast<double>(best.size());
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  std::vector<float> depths;
  for (const std::size_t i : best) {
    sum += Eigen::Vector2d(static_cast<double>(i % w) + 0.5, static_cast<double>(i / w) + 0.5);
    if (camera.depth && !frame.depth.empty() && frame.depth[i] > 0.0f) depths.push_back(frame.depth[i]);
  }
  if (n < min_pixels) return std::nullopt;
  BallDetection d;
  d.pixels = n;
  d.centroid = sum / n;
  // The blob's radius in pixels gives the distance of a colour-only camera. A depth camera sees
  // the ball's near surface: over the disc it covers, half the area lies within sqrt(1/2) of its
  // radius from the centre, where the surface is R sqrt(1/2) in front of the centre, so the median
  // depth plus R sqrt(1/2) is the centre's.
  const double r_px = std::sqrt(n / kPi);
  double z = camera.fx * colour.radius / r_px;
  d.sigma = z * kCentroidSigmaPx / r_px;
  double valid = 1.0;
  if (camera.depth) {
    if (depths.empty()) return std::nullopt;
    const auto mid = depths.begin() + static_cast<std::ptrdiff_t>(depths.size() / 2);
    std::nth_element(depths.begin(), mid, depths.end());
    const double median = *mid;
    z = median + colour.radius * std::sqrt(0.5);
    valid = static_cast<double>(depths.size()) / n;
    // The median's standard error, 1.2533 sigma / sqrt(n) for a normal sample, with sigma the
    // depths' own spread (1.4826 MAD, the sphere's relief in it) or the model's if larger.
    for (float& v : depths) v = static_cast<float>(std::abs(v - median));
    std::nth_element(depths.begin(), mid, depths.end());
    const double spread = std::max(1.4826 * *mid, depth_rms(camera, median));
    d.sigma = 1.2533 * spread / std::sqrt(static_cast<double>(depths.size()));
  }
  d.p_C = back_project(camera, d.centroid.x(), d.centroid.y(), z);
  const double expected = kPi * std::pow(camera.fx * colour.radius / z, 2);
  d.confidence = std::min(n, expected) / std::max(n, expected) * valid;
  return d;
}

BallRay ball_ray(const CameraParams& camera, const Eigen::Isometry3d& X_WC, const BallDetection& detection) {
  BallRay ray;
  ray.origin = X_WC.translation();
  ray.direction = (X_WC.linear() * back_project(camera, detection.centroid.x(), detection.centroid.y(), 1.0)).normalized();
  ray.sigma_angle = kCentroidSigmaPx / std::min(camera.fx, camera.fy);
  return ray;
}

std::optional<PointEstimate> triangulate(const std::vector<BallRay>& rays) {
  if (rays.size() < 2) return std::nullopt;
  // Weighted least squares: sum_i w_i (I - d_i d_i^T) p = sum_i w_i (I - d_i d_i^T) o_i, with w_i
  // the inverse lateral variance at the point; the weights need the point: three passes, the first
  // with unit weights.
  std::vector<double> w(rays.size(), 1.0);
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  double smallest = 0.0;
  for (int pass = 0; pass < 3; ++pass) {
    Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
    Eigen::Vector3d b = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < rays.size(); ++i) {
      const Eigen::Matrix3d off = Eigen::Matrix3d::Identity() - rays[i].direction * rays[i].direction.transpose();
      a += w[i] * off;
      b += w[i] * off * rays[i].origin;
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(a);
    // Two rays an angle q apart leave the unweighted A's smallest eigenvalue sin^2(q / 2) of its
    // largest: 1.2e-3 at 4 degrees.
    if (pass == 0 && !(eig.eigenvalues()(0) > 1.2e-3 * eig.eigenvalues()(2))) return std::nullopt;
    p = eig.eigenvectors() * eig.eigenvalues().cwiseInverse().asDiagonal() * eig.eigenvectors().transpose() * b;
    smallest = eig.eigenvalues()(0);
    if (pass == 2) break;
    for (std::size_t i = 0; i < rays.size(); ++i) {
      const double range = std::max((p - rays[i].origin).dot(rays[i].direction), 1e-3);
      w[i] = 1.0 / std::pow(range * rays[i].sigma_angle, 2);
    }
  }
  return PointEstimate{p, std::sqrt(1.0 / smallest)};
}

PointEstimate fuse(const std::vector<PointEstimate>& estimates) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double weight = 0.0;
  for (const PointEstimate& e : estimates) {
    const double w = 1.0 / (e.sigma * e.sigma);
    sum += w * e.p;
    weight += w;
  }
  return {sum / weight, std::sqrt(1.0 / weight)};
}

}  // namespace catchsim
