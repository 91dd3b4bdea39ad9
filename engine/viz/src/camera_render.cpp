#include "catchsim/viz/camera_render.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "cairo_image.hpp"
#include "catchsim/robot/types.hpp"

namespace catchsim {

Camera render_camera(const CameraParams& camera, const Eigen::Isometry3d& X_WC) {
  Camera c;
  c.eye = X_WC.translation();
  c.target = c.eye + X_WC.linear().col(2);
  c.up = -X_WC.linear().col(1);
  c.pinhole = Camera::Pinhole{camera.fx, camera.fy, camera.cx, camera.cy};
  // Nearer than the depth range, so that what is too close still hides what is behind it.
  c.near = camera.depth ? std::max(0.01, 0.5 * camera.depth_noise.min_range) : 0.01;
  c.far = camera.depth ? 2.0 * camera.depth_noise.max_range : 100.0;
  return c;
}

CameraFrame camera_frame(Renderer& renderer, RenderScene scene, const CameraParams& camera,
                         const Eigen::Isometry3d& X_WC) {
  scene.camera = render_camera(camera, X_WC);
  scene.antialias = false;  // a pixel is one sample at its centre, as the depth is
  CameraFrame f;
  f.width = camera.width;
  f.height = camera.height;
  const Image img = camera.depth ? renderer.render(scene, camera.width, camera.height, f.depth)
                                 : renderer.render(scene, camera.width, camera.height);
  f.rgb = img.rgb;
  return f;
}

WorldCameras::WorldCameras(Renderer& renderer, const RobotDescription& description, const TrialConfig& config)
    : renderer_(renderer) {
  const RobotDescription d = with_cup(description, config.cup, config.world.cup_link);
  for (std::size_t i = 0; i < d.links.size(); ++i)
    for (const Shape& v : d.links[i].visuals) {
      if (v.type != ShapeType::Mesh) continue;
      scene_.meshes.push_back({v.mesh ? v.mesh : renderer.meshes().mesh(v.mesh_path), Eigen::Isometry3d::Identity(),
                               v.mesh_scale, rgb_of(v.rgba)});
      visuals_.push_back({static_cast<int>(i), v.X_LS});
    }
  scene_.spheres.push_back({Eigen::Vector3d::Zero(), config.world.ball.radius, kBallRgb});
}

CameraFrame WorldCameras::render(const CameraParams& camera, const Eigen::Isometry3d& X_WC, const World& world) {
  for (std::size_t k = 0; k < visuals_.size(); ++k)
    scene_.meshes[k].pose = world.link_frame(visuals_[k].link) * visuals_[k].X_LS;
  scene_.spheres.front().center = world.ball_position();
  return camera_frame(renderer_, scene_, camera, X_WC);
}

std::unique_ptr<CameraRenderer> thread_world_cameras(const RobotDescription& description, const TrialConfig& config) {
  thread_local std::unique_ptr<Renderer> renderer;
  if (!renderer) renderer = make_renderer();
  return std::make_unique<WorldCameras>(*renderer, description, config);
}

}  // namespace catchsim

namespace catchsim {
namespace {

/// Depth as grey, near light and far dark over the camera's range; invalid black.
Rgb depth_grey(const CameraParams& camera, float z) {
  if (!(z > 0.0f)) return {0, 0, 0};
  const double lo = camera.depth ? camera.depth_noise.min_range : 0.0, hi = camera.depth ? camera.depth_noise.max_range : 10.0;
  const double u = std::clamp((z - lo) / (hi - lo), 0.0, 1.0);
  const auto g = static_cast<std::uint8_t>(std::lround(235.0 - 185.0 * std::sqrt(u)));
  return {g, g, g};
}

constexpr Rgb kDetected{0, 200, 60}, kTruth{230, 30, 200};

}  // namespace

Image camera_view(const CameraParams& camera, const CameraFrame& frame, const BallDetection* detection,
                  const Eigen::Vector3d* truth_C, double ball_radius, const std::string& caption) {
  const int w = frame.width, h = frame.height, gap = 8, band = 24;
  const bool depth = !frame.depth.empty();
  Image out(depth ? 2 * w + gap : w, h + band, Rgb{255, 255, 255});
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * w + x;
      out.set(x, y, Rgb{frame.rgb[3 * i], frame.rgb[3 * i + 1], frame.rgb[3 * i + 2]});
      if (depth) out.set(w + gap + x, y, depth_grey(camera, frame.depth[i]));
    }
  // The ball is a few pixels across at metres: an inset magnifies the colour image around it,
  // 24 pixels square at 8x, in the colour image's top right corner.
  Eigen::Vector2d centre(w / 2.0, h / 2.0);
  Eigen::Vector2d truth_px;
  const bool truth_seen = truth_C != nullptr && project(camera, *truth_C, truth_px);
  if (truth_seen) centre = truth_px;
  else if (detection != nullptr) centre = detection->centroid;
  const int crop = 24, zoom = 8, inset = crop * zoom;
  const int x0 = static_cast<int>(std::floor(centre.x())) - crop / 2, y0 = static_cast<int>(std::floor(centre.y())) - crop / 2;
  const int ix = w - inset - 6, iy = 6;
  for (int y = 0; y < inset; ++y)
    for (int x = 0; x < inset; ++x) {
      const int sx = x0 + x / zoom, sy = y0 + y / zoom;
      const bool inside = sx >= 0 && sy >= 0 && sx < w && sy < h;
      const std::size_t i = inside ? static_cast<std::size_t>(sy) * w + sx : 0;
      out.set(ix + x, iy + y, inside ? Rgb{frame.rgb[3 * i], frame.rgb[3 * i + 1], frame.rgb[3 * i + 2]} : Rgb{40, 40, 40});
    }
  CairoImage c(out);
  cairo_t* cr = c.cr();
  const auto in_inset = [&](const Eigen::Vector2d& px) {
    return Eigen::Vector2d(ix + (px.x() - x0) * zoom, iy + (px.y() - y0) * zoom);
  };
  cairo_set_line_width(cr, 1.0);
  c.color(Rgb{255, 255, 255});
  cairo_rectangle(cr, ix - 0.5, iy - 0.5, inset + 1, inset + 1);
  cairo_stroke(cr);
  // Where the inset looks, outlined in the image.
  cairo_rectangle(cr, x0 - 0.5, y0 - 0.5, crop + 1, crop + 1);
  cairo_stroke(cr);
  cairo_set_line_width(cr, 2.0);
  if (detection != nullptr) {
    const double r_px = camera.fx * ball_radius / std::max(detection->p_C.z(), 1e-6);
    c.color(kDetected);
    for (const auto& [at, scale] : {std::pair{detection->centroid, 1.0}, std::pair{in_inset(detection->centroid), double(zoom)}}) {
      cairo_new_sub_path(cr);
      cairo_arc(cr, at.x(), at.y(), std::max(r_px * scale, 3.0), 0.0, 2.0 * kPi);
      cairo_stroke(cr);
    }
  }
  if (truth_seen) {
    c.color(kTruth);
    for (const auto& [at, arm] : {std::pair{truth_px, 4.0}, std::pair{in_inset(truth_px), 10.0}}) {
      cairo_move_to(cr, at.x() - arm, at.y());
      cairo_line_to(cr, at.x() + arm, at.y());
      cairo_move_to(cr, at.x(), at.y() - arm);
      cairo_line_to(cr, at.x(), at.y() + arm);
      cairo_stroke(cr);
    }
  }
  c.color(Rgb{30, 30, 30});
  double x = 6.0 + c.text(6.0, h + 16.0, caption, 12.0);
  c.color(kDetected);
  x += 12.0 + c.text(x + 12.0, h + 16.0, "o detected", 12.0, true);
  c.color(kTruth);
  c.text(x + 12.0, h + 16.0, "+ true centre", 12.0, true);
  if (depth) {
    c.color(Rgb{30, 30, 30});
    c.text(w + gap + 6.0, h + 16.0, "depth: light near, dark far, black invalid", 12.0);
  }
  c.finish();
  return out;
}

}  // namespace catchsim
