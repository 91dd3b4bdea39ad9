#include "catchsim/viz/bench_camera.hpp"

#include "catchsim/robot/types.hpp"
#include "catchsim/viz/camera_render.hpp"
#include "catchsim/viz/thumbnail.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ostream>

namespace catchsim {
namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point a) { return std::chrono::duration<double, std::milli>(Clock::now() - a).count(); }

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

}  // namespace

CameraParams scaled_camera(const CameraParams& camera, int width, int height) {
  CameraParams c = camera;
  const double sx = static_cast<double>(width) / camera.width, sy = static_cast<double>(height) / camera.height;
  c.width = width;
  c.height = height;
  c.fx *= sx;
  c.cx *= sx;
  c.fy *= sy;
  c.cy *= sy;
  return c;
}

CameraBenchReport run_bench_camera(const RobotModel& model, const RobotDescription& description,
                                   const ThrowDistribution& distribution, const TrialConfig& config,
                                   const CameraParams& camera, int frames) {
  if (frames < 2) throw InputError("bench-camera: --frames must be at least 2");
  if (!camera.link.empty())
    throw InputError("bench-camera: the camera is on link '" + camera.link + "': the benchmark takes a camera in the world");
  camera.validate("bench-camera camera");
  const std::unique_ptr<Renderer> renderer = make_renderer();
  CameraBenchReport r;
  r.renderer = renderer->description();
  r.camera = camera.name;
  TraceObserver trace(config);
  const TrialResult result = run_trial(model, description, config, resolve_throw(distribution, config.seed, 0).release, &trace);
  const double t_end = result.closest_time > 0.0 ? result.closest_time : result.end_time;
  BallColour colour;
  colour.radius = config.world.ball.radius;
  const Eigen::Isometry3d X_WC = camera.mount();
  std::vector<CameraAccuracyBin> bins;
  for (double z = 1.0; z < 7.0; z += 1.0) bins.push_back({z, z + 1.0, 0, 0, 0, 0, 0});
  std::vector<double> along(bins.size(), 0.0), along2(bins.size(), 0.0), all(bins.size(), 0.0),
      reported(bins.size(), 0.0), pixel2(bins.size(), 0.0);
  std::vector<Eigen::Vector2d> pixel(bins.size(), Eigen::Vector2d::Zero());
  for (const auto& [w, h] : {std::pair{424, 240}, std::pair{848, 480}}) {
    const CameraParams c = scaled_camera(camera, w, h);
    CameraBenchSize size{w, h, 0, 0, 0, frames};
    std::vector<double> render_ms, noise_ms, detect_ms;
    for (int k = 0; k < frames; ++k) {
      const double t = 0.1 + (t_end - 0.1) * k / (frames - 1);
      const RenderScene scene = trial_scene(trace.trace, model, description, t, w, h, &renderer->meshes(), false);
      Clock::time_point start = Clock::now();
      CameraFrame frame = camera_frame(*renderer, scene, c, X_WC);
      render_ms.push_back(ms_since(start));
      start = Clock::now();
      Rng rng(config.seed, static_cast<std::uint64_t>(k), 40);
      add_camera_noise(c, frame, rng);
      noise_ms.push_back(ms_since(start));
      start = Clock::now();
      const std::optional<BallDetection> d = detect_ball(c, frame, colour);
      detect_ms.push_back(ms_since(start));
      if (w != camera.width || h != camera.height || scene.spheres.empty()) continue;
      const Eigen::Vector3d truth = X_WC.inverse() * scene.spheres.front().center;
      for (std::size_t b = 0; b < bins.size(); ++b) {
        if (truth.z() < bins[b].z_lo || truth.z() >= bins[b].z_hi) continue;
        ++bins[b].frames;
        if (!d) continue;
        ++bins[b].detected;
        along[b] += d->p_C.z() - truth.z();
        along2[b] += std::pow(d->p_C.z() - truth.z(), 2);
        all[b] += (d->p_C - truth).squaredNorm();
        reported[b] += d->sigma * d->sigma;
        Eigen::Vector2d centre;
        if (project(c, truth, centre)) {
          pixel[b] += d->centroid - centre;
          pixel2[b] += (d->centroid - centre).squaredNorm();
        }
      }
    }
    size.render_ms = median(render_ms);
    size.noise_ms = median(noise_ms);
    size.detect_ms = median(detect_ms);
    r.sizes.push_back(size);
  }
  for (std::size_t b = 0; b < bins.size(); ++b) {
    CameraAccuracyBin& bin = bins[b];
    if (bin.frames == 0) continue;
    if (bin.detected > 0) {
      bin.bias = along[b] / bin.detected;
      bin.rms = std::sqrt(all[b] / bin.detected);
      bin.rms_along = std::sqrt(along2[b] / bin.detected);
      bin.reported = std::sqrt(reported[b] / bin.detected);
      bin.pixel_bias = pixel[b].norm() / bin.detected;
      bin.pixel_rms = std::sqrt(pixel2[b] / bin.detected);
    }
    const double z = 0.5 * (bin.z_lo + bin.z_hi), pixels = kPi * std::pow(camera.fx * config.world.ball.radius / z, 2);
    bin.model_rms = depth_rms(camera, z);
    bin.model_detector_rms = 1.2533 * bin.model_rms / std::sqrt(pixels);
    r.accuracy.push_back(bin);
  }
  return r;
}

void print_bench_camera(const CameraBenchReport& r, std::ostream& out) {
  char line[200];
  out << "bench-camera: " << r.camera << " on " << r.renderer << "\n";
  out << "per frame (median): render and read-back, noise, detection\n";
  for (const CameraBenchSize& s : r.sizes) {
    std::snprintf(line, sizeof line, "  %4dx%-4d %8.2f ms %8.2f ms %8.2f ms  (%d frames)\n", s.width, s.height,
                  s.render_ms, s.noise_ms, s.detect_ms, s.frames);
    out << line;
  }
  out << "detector against the truth at the camera's own size, noise on (distance along the optical axis):\n";
  out << "  z [m]  frames  detected  along z: bias, RMS [mm]  RMS 3-D [mm]  reported sigma [mm]  model: a pixel's "
         "depth RMS, the detector's [mm]  centroid: bias, RMS [px]\n";
  for (const CameraAccuracyBin& b : r.accuracy) {
    std::snprintf(line, sizeof line, "  %.0f-%.0f  %6d  %8d  %13.1f %8.1f  %12.1f  %19.1f  %14.1f %8.1f  %13.2f %5.2f\n",
                  b.z_lo, b.z_hi, b.frames, b.detected, 1e3 * b.bias, 1e3 * b.rms_along, 1e3 * b.rms, 1e3 * b.reported,
                  1e3 * b.model_rms, 1e3 * b.model_detector_rms, b.pixel_bias, b.pixel_rms);
    out << line;
  }
}

}  // namespace catchsim
