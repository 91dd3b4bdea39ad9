#include "catchsim/viz/thumbnail.hpp"

#include "cairo_image.hpp"

#include <Eigen/Geometry>
#include <cairo.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <ostream>

#include "catchsim/record/messages.hpp"
#include "catchsim/robot/kinematics.hpp"

namespace catchsim {
namespace {

// The scene's colours, shared by the scene and its legend.
constexpr Rgb kBallColor = kBallRgb;
constexpr Rgb kTruthColor{120, 120, 60};
constexpr Rgb kObservedColor{214, 50, 40};
constexpr Rgb kPredictedColor{40, 170, 70};
constexpr Rgb kPlannedColor{220, 40, 200};

JointVector q_of(const replay::State& s) {
  return Eigen::Map<const JointVector>(s.data() + replay::state_block("q").offset);
}
Eigen::Vector3d ball_of(const replay::State& s) {
  return Eigen::Map<const Eigen::Vector3d>(s.data() + replay::state_block("ball_p").offset);
}
Eigen::Vector3d ball_velocity_of(const replay::State& s) {
  return Eigen::Map<const Eigen::Vector3d>(s.data() + replay::state_block("ball_v").offset);
}

/// The ball's centre in the cup frame at each recorded state.
std::vector<Eigen::Vector3d> ball_in_cup(const TrialTrace& tr, const RobotModel& model,
                                         const RobotDescription& description) {
  const int cup = description.link_index(tr.cup_link);
  if (cup < 0) throw InputError("thumbnail: the robot description has no cup link '" + tr.cup_link + "'");
  std::vector<Eigen::Vector3d> out;
  out.reserve(tr.states.size());
  for (const replay::State& s : tr.states) {
    const Eigen::Isometry3d X_WC = link_frames_at(description, model, q_of(s))[static_cast<std::size_t>(cup)];
    out.push_back(X_WC.inverse() * ball_of(s));
  }
  return out;
}

/// The trial's own test (Trial::State::score): the ball's centre within the cup's inside.
bool inside(const Eigen::Vector3d& p_C, const CupDescription& cup) { return cup.shape.inside(p_C); }

/// Distance of the ball's centre from the cup's body, a solid cylinder from the flange to the rim
/// of the cup's outer radius.
double distance_to_cup(const Eigen::Vector3d& p_C, const CupDescription& cup) {
  const double radial = std::max(0.0, std::hypot(p_C.x(), p_C.y()) - cup.shape.outer_radius());
  const double axial = std::max({0.0, -p_C.z(), p_C.z() - cup.shape.rim});
  return std::hypot(radial, axial);
}

/// Between states k and k + 1 something struck the ball: its velocity changed by more than
/// gravity (and drag, a few cm/s at most) makes it change in 10 ms.
bool struck_between(const TrialTrace& tr, std::size_t k) {
  const double dt = tr.states[k + 1][0] - tr.states[k][0];
  const Eigen::Vector3d dv = ball_velocity_of(tr.states[k + 1]) - ball_velocity_of(tr.states[k]);
  return (dv - Eigen::Vector3d(0, 0, -kGravity * dt)).norm() > 0.3;
}

}  // namespace

std::vector<Eigen::Isometry3d> link_frames_at(const RobotDescription& d, const RobotModel& model, const JointVector& q) {
  std::vector<Eigen::Isometry3d> frames(d.links.size(), Eigen::Isometry3d::Identity());
  for (std::size_t i = 0; i < d.links.size(); ++i) {
    const int j = d.links[i].parent_joint;
    if (j < 0) continue;
    const JointDescription& joint = d.joints[static_cast<std::size_t>(j)];
    double value = 0.0;
    for (int k = 0; k < kDof; ++k)
      if (model.joints[static_cast<std::size_t>(k)].name == joint.name) value = q[k];
    Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
    if (joint.kind == JointKind::Revolute) motion.linear() = Eigen::AngleAxisd(value, joint.axis).toRotationMatrix();
    if (joint.kind == JointKind::Prismatic) motion.translation() = value * joint.axis;
    frames[i] = frames[static_cast<std::size_t>(joint.parent_link)] * joint.X_PJ * motion;
  }
  return frames;
}

TrialTrace trace_of(const replay::Replay& r, const TrialConfig& config) {
  TrialTrace tr;
  tr.ball_radius = config.world.ball.radius;
  tr.states = r.states;
  for (const auto& [t, o] : read_messages<ObservationMessage>(r, replay::Topic::Observation))
    tr.observations.push_back({o.t_measured, o.t_available, o.p});
  for (const auto& [t, e] : read_messages<EstimateMessage>(r, replay::Topic::Estimate))
    if (e.has_fit) tr.predictions.push_back({t, e.fit});
  for (const auto& [t, p] : read_messages<PlanMessage>(r, replay::Topic::Plan))
    if (p.accepted) tr.accepted_plans.push_back({t, p.q_f});
  tr.cup = config.cup;
  tr.cup_link = config.world.cup_link;
  if (const std::optional<TrialSummary> o = recorded_outcome(r)) {
    tr.outcome = o->outcome;
    tr.closest_time = o->closest_time;
  }
  return tr;
}

void TraceObserver::observation(const MocapObservation& obs) {
  trace.observations.push_back({obs.t_measured, obs.t_available, obs.p_W});
}
void TraceObserver::estimate(double t, const BallEstimator&, const BallParabola* fit) {
  if (fit != nullptr) trace.predictions.push_back({t, *fit});
}
void TraceObserver::plan(double t, const PlanResult& plan, bool accepted, double) {
  if (accepted) trace.accepted_plans.push_back({t, plan.q_f});
}
void TraceObserver::step(long step, const StepRecord& s, const World&) {
  if (step % ReplayRecorder::kStateEvery == 0) trace.states.push_back(state_of(s));
}
void TraceObserver::finish(const TrialResult& result) {
  trace.outcome = result.outcome;
  trace.closest_time = result.closest_time;
}

double catch_moment(const TrialTrace& tr) {
  if (tr.closest_time >= 0.0) return tr.closest_time;
  return tr.states.empty() ? 0.0 : tr.states.back()[0];
}

double explaining_moment(const TrialTrace& tr, const RobotModel& model, const RobotDescription& description) {
  if (tr.states.empty() || !tr.outcome) return catch_moment(tr);
  const Outcome o = *tr.outcome;
  const std::size_t n = tr.states.size();
  auto time = [&](std::size_t k) { return tr.states[k][0]; };
  if (o == Outcome::NumericalFailure) return time(n - 1);
  const bool passed = o == Outcome::Missed || o == Outcome::Late || o == Outcome::NoPlan;
  const std::vector<Eigen::Vector3d> p_C = ball_in_cup(tr, model, description);
  const Eigen::Vector3d mouth(0, 0, tr.cup.shape.rim);
  if (passed) {
    // A ball that never came within a metre of the cup is shown where it ended, its whole flight
    // drawn: the closest approach may be the release.
    double nearest = INFINITY;
    for (const Eigen::Vector3d& p : p_C) nearest = std::min(nearest, (p - mouth).norm());
    return nearest > 1.0 ? time(n - 1) : catch_moment(tr);
  }
  if (o == Outcome::Caught) {
    // Inside, the cup's wall hides the ball; a step before, it is seen dropping in.
    for (std::size_t k = 0; k < n; ++k)
      if (inside(p_C[k], tr.cup)) return time(k > 0 ? k - 1 : k);
    return catch_moment(tr);
  }
  // The first contact near the cup: of the two states around it, the one nearer the cup.
  std::optional<std::size_t> contact;
  for (std::size_t k = 0; k + 1 < n && !contact; ++k) {
    if (!struck_between(tr, k)) continue;
    const double before = distance_to_cup(p_C[k], tr.cup), after = distance_to_cup(p_C[k + 1], tr.cup);
    if (std::min(before, after) < 2.0 * tr.ball_radius + 0.03) contact = before < after ? k : k + 1;
  }
  if (o == Outcome::HitRim) return contact ? time(*contact) : catch_moment(tr);
  // bounced_out: from the last state inside the cup (or the contact, when no state caught the
  // ball inside), the first one well clear of the cup and moving away from it.
  std::optional<std::size_t> left;
  for (std::size_t k = 0; k < n; ++k)
    if (inside(p_C[k], tr.cup)) left = k;
  if (!left) left = contact;
  if (!left) return catch_moment(tr);
  for (std::size_t k = *left + 1; k < n; ++k)
    if ((p_C[k] - mouth).norm() > 0.25 || time(k) >= time(*left) + 0.3) return time(k);
  return time(n - 1);
}

double parse_moment(const TrialTrace& tr, const RobotModel& model, const RobotDescription& description,
                    const std::string& at) {
  if (at == "outcome") return explaining_moment(tr, model, description);
  if (at == "catch") return catch_moment(tr);
  char* end = nullptr;
  const double t = std::strtod(at.c_str(), &end);
  if (at.empty() || end != at.c_str() + at.size() || !std::isfinite(t) || t < 0.0)
    throw InputError("--at: expected 'outcome', 'catch' or a time >= 0 in seconds, got '" + at + "'");
  const double last = tr.states.empty() ? 0.0 : tr.states.back()[0];
  if (t > last + 1e-9)
    throw InputError("--at: " + at + " s is after the end of the recording (" + format_value(last) + " s)");
  return t;
}

namespace {

/// A trial's scene at one moment before a camera is chosen, and what cameras frame.
struct SceneParts {
  RenderScene scene;
  std::vector<Eigen::Vector3d> frame_points;  ///< the robot and the ball's paths near it
  std::vector<Eigen::Vector3d> cup_points;    ///< the cup's mesh box and the ball, for the close-up
  double azimuth_deg = 0.0;
  bool ball_near_cup = false;
};

constexpr double kElevationDeg = 15.0;

/// The overlay is laid out for 320x240 and scales with the picture, keeping its legend within the width.
double overlay_unit(int width, int height) { return std::min(width / 320.0, height / 240.0); }
/// Height of the overlay's bands, the time stamp's above and the legend's below.
double overlay_band(int width, int height) { return 16.0 * overlay_unit(width, height); }
const FrameMargins kOverlayMargins{0.03, 0.03, 0.1, 0.1};  // the overlay's bands kept clear

/// The recorded state nearest t.
const replay::State& nearest_state(const TrialTrace& r, double t) {
  if (r.states.empty()) throw InputError("thumbnail: the trial has no recorded state");
  const replay::State* s = &r.states.front();
  for (const replay::State& x : r.states)
    if (std::abs(x[0] - t) < std::abs((*s)[0] - t)) s = &x;
  return *s;
}

/// The robot's meshes where they are now into the scene; the robot's extent (each link's origin and
/// its meshes' bounding-box corners), the cup link's corners also in parts.cup_points.
std::vector<Eigen::Vector3d> add_robot(const RobotDescription& description, const std::vector<Eigen::Isometry3d>& frames,
                                       int cup, MeshCache& meshes, SceneParts& parts) {
  std::vector<Eigen::Vector3d> robot_points;
  for (std::size_t i = 0; i < description.links.size(); ++i) {
    robot_points.push_back(frames[i].translation());
    for (const Shape& v : description.links[i].visuals) {
      if (v.type != ShapeType::Mesh) continue;
      const RenderMesh m{v.mesh ? v.mesh : meshes.mesh(v.mesh_path), frames[i] * v.X_LS, v.mesh_scale, rgb_of(v.rgba)};
      for (const Eigen::Vector3d& c : v.mesh ? corners_of(*v.mesh) : *meshes.corners(m.mesh)) {
        robot_points.push_back(m.pose * c.cwiseProduct(m.scale));
        if (static_cast<int>(i) == cup) parts.cup_points.push_back(robot_points.back());
      }
      parts.scene.meshes.push_back(m);
    }
  }
  return robot_points;
}

SceneParts scene_parts(const TrialTrace& r, const RobotModel& model, const RobotDescription& robot, double t,
                       MeshCache& meshes) {
  const replay::State& state = nearest_state(r, t);
  const double now = state[0];
  const Eigen::Vector3d ball = ball_of(state);

  SceneParts parts;
  RenderScene& scene = parts.scene;
  const RobotDescription description = with_cup(robot, r.cup, r.cup_link);
  const std::vector<Eigen::Isometry3d> frames = link_frames_at(description, model, q_of(state));
  const int cup = description.link_index(r.cup_link);
  const std::vector<Eigen::Vector3d> robot_points = add_robot(description, frames, cup, meshes, parts);
  if (cup >= 0) {
    const Eigen::Vector3d p_C = frames[static_cast<std::size_t>(cup)].inverse() * ball;
    parts.ball_near_cup = (p_C - Eigen::Vector3d(0, 0, r.cup.shape.rim)).norm() < 0.4;
  }
  for (int k = 0; k < 6; ++k) {  // the ball whole, not its centre
    Eigen::Vector3d offset = Eigen::Vector3d::Zero();
    offset[k / 2] = k % 2 ? r.ball_radius : -r.ball_radius;
    parts.cup_points.push_back(ball + offset);
  }
  Eigen::AlignedBox3d robot_box;
  for (const Eigen::Vector3d& p : robot_points) robot_box.extend(p);
  const Eigen::Vector3d robot_lo = robot_box.min(), robot_hi = robot_box.max();
  // The picture holds the robot and what of the ball's paths comes within this of it: the release,
  // metres away, would shrink the robot to a corner. While the ball itself is farther away, all
  // of it, so that the flight is seen whole.
  constexpr double kNear = 0.25;
  auto near_robot = [&](const Eigen::Vector3d& p) {
    return (p - robot_hi).cwiseMax(robot_lo - p).cwiseMax(0.0).norm() < kNear;
  };
  const bool ball_near = near_robot(ball);
  parts.frame_points = robot_points;
  auto extend = [&](const Eigen::Vector3d& p) {
    if (!ball_near || near_robot(p)) parts.frame_points.push_back(p);
  };
  parts.frame_points.push_back(ball);
  scene.spheres.push_back({ball, r.ball_radius, kBallColor});

  // The true path so far (thin), the observations (red), the last prediction (dashed green) and the
  // last accepted plan's catch point (magenta).
  RenderLine truth{{}, 0.005, kTruthColor, false};
  for (const replay::State& x : r.states)
    if (x[0] <= now) truth.points.push_back(ball_of(x));
  for (const Eigen::Vector3d& p : truth.points) extend(p);
  if (truth.points.size() > 1) scene.lines.push_back(truth);
  // The samples the robot had by now: measured a latency ago, so at a long latency the trail ends
  // well behind the ball, as the estimator saw it.
  RenderLine observed{{}, 0.008, kObservedColor, false};
  for (const TrialTrace::Sample& o : r.observations) {
    if (o.t_available > now) continue;
    observed.points.push_back(o.p);
    extend(o.p);
  }
  if (observed.points.size() > 1) scene.lines.push_back(observed);
  for (auto it = r.predictions.rbegin(); it != r.predictions.rend(); ++it) {
    if (it->first > now) continue;
    RenderLine predicted{{}, 0.007, kPredictedColor, true};
    for (int k = 0; k <= 24; ++k) {
      const Eigen::Vector3d p = it->second.position(now - it->first + 0.03 * (k - 8));
      if (p.z() < 0.0) break;
      predicted.points.push_back(p);
      extend(p);
    }
    if (predicted.points.size() > 1) scene.lines.push_back(predicted);
    break;
  }
  for (auto it = r.accepted_plans.rbegin(); it != r.accepted_plans.rend(); ++it) {
    if (it->first > now) continue;
    const Eigen::Vector3d p = forward_kinematics(model, it->second).p_WE;
    scene.spheres.push_back({p, 0.02, kPlannedColor});
    extend(p);
    break;
  }
  // From the side of the throw, so robot and ball separate in the picture.
  const Eigen::Vector3d release = truth.points.empty() ? ball : truth.points.front();
  const Eigen::Vector2d throw_dir = release.head<2>() - frames[0].translation().head<2>();
  parts.azimuth_deg = std::atan2(throw_dir.y(), throw_dir.x()) * 180.0 / kPi - 70.0;
  return parts;
}

}  // namespace

RenderScene trial_scene(const TrialTrace& r, const RobotModel& model, const RobotDescription& description, double t,
                        int width, int height, MeshCache* meshes, bool annotated) {
  MeshCache own;
  SceneParts parts = scene_parts(r, model, description, t, meshes != nullptr ? *meshes : own);
  if (!annotated) {
    parts.scene.lines.clear();
    parts.scene.spheres.resize(1);  // the ball, scene_parts' first
  }
  parts.scene.camera =
      Camera::framing(parts.frame_points, parts.azimuth_deg, kElevationDeg, width, height, kOverlayMargins);
  return parts.scene;
}

void draw_overlay(Image& image, const TrialTrace& trace, double t) {
  if (image.width < 1 || image.height < 1) return;
  CairoImage c(image);
  cairo_t* cr = c.cr();
  const double u = overlay_unit(image.width, image.height);
  const double band = overlay_band(image.width, image.height), pad = 5.0 * u;
  // Translucent bands keep the text readable over the floor and the robot.
  c.color({255, 255, 255}, 0.78);
  cairo_rectangle(cr, 0, 0, image.width, band);
  cairo_rectangle(cr, 0, image.height - band, image.width, band);
  cairo_fill(cr);

  char stamp[48];
  std::snprintf(stamp, sizeof stamp, "t = %.2f s", t);
  c.color({30, 30, 30});
  double x = pad + c.text(pad, band - 4.5 * u, stamp, 10.0 * u, true);
  if (trace.outcome) {
    // The outcome as it is at t: once the ball has reached the cup's catch point, else what is to
    // come, in grey with its time.
    const bool decided = trace.closest_time < 0.0 || t >= trace.closest_time - 1e-9;
    char later[64];
    std::snprintf(later, sizeof later, "(at %.2f s: %s)", trace.closest_time, to_string(*trace.outcome));
    if (decided)
      c.color(trace.outcome == Outcome::Caught ? Rgb{30, 130, 55} : Rgb{190, 35, 30});
    else
      c.color({110, 110, 110});
    x += 3.0 * pad + c.text(x + 3.0 * pad, band - 4.5 * u, decided ? to_string(*trace.outcome) : later, 10.0 * u, decided);
  }
  // How old the robot's newest sample is: the motion capture's latency, seen.
  double newest = -1.0;
  for (const TrialTrace::Sample& o : trace.observations)
    if (o.t_available <= t) newest = std::max(newest, o.t_measured);
  if (newest >= 0.0) {
    char age[64];
    std::snprintf(age, sizeof age, "observed up to %.0f ms ago", 1e3 * (t - newest));
    c.color({30, 30, 30});
    c.text(x + 3.0 * pad, band - 4.5 * u, age, 9.0 * u, false);
  }

  // The legend: a swatch and a name per colour of the scene.
  struct Entry {
    const char* name;
    Rgb color;
    enum { Line, Dashed, Dot } swatch;
  };
  const Entry entries[] = {{"true path", kTruthColor, Entry::Line},
                           {"observed", kObservedColor, Entry::Line},
                           {"predicted", kPredictedColor, Entry::Dashed},
                           {"planned catch", kPlannedColor, Entry::Dot},
                           {"ball", kBallColor, Entry::Dot}};
  double lx = pad;
  const double cy = image.height - 0.5 * band, size = 8.5 * u, swatch = 12.0 * u;
  for (const Entry& e : entries) {
    cairo_new_path(cr);  // the text leaves a current point that would join the swatch
    c.color(e.color);
    if (e.swatch == Entry::Dot) {
      cairo_arc(cr, lx + 0.5 * swatch, cy, 3.2 * u, 0.0, 2.0 * kPi);
      cairo_fill_preserve(cr);
      c.color({60, 60, 60});
      cairo_set_line_width(cr, 0.6 * u);
      cairo_stroke(cr);
    } else {
      cairo_set_line_width(cr, 2.2 * u);
      if (e.swatch == Entry::Dashed) {
        const double dash = 3.0 * u;
        cairo_set_dash(cr, &dash, 1, 0.0);
      }
      cairo_move_to(cr, lx, cy);
      cairo_line_to(cr, lx + swatch, cy);
      cairo_stroke(cr);
      cairo_set_dash(cr, nullptr, 0, 0.0);
    }
    c.color({30, 30, 30});
    lx += swatch + 2.5 * u;
    lx += c.text(lx, cy + 3.0 * u, e.name, size) + 6.0 * u;
  }
  c.finish();
}

namespace {

/// Top-left corner of the side x side square, in one of the picture's four corners inside the
/// overlay's bands, that covers the fewest pixels showing something besides the sky and the floor
/// (the commonest colour other than the sky; its grid lines are within 45 of it).
std::pair<int, int> quietest_corner(const Image& image, Rgb sky, int side, int band) {
  auto key = [](Rgb c) { return std::uint32_t{c.r} << 16 | std::uint32_t{c.g} << 8 | c.b; };
  std::map<std::uint32_t, long> count;  // of every 4th pixel of every 4th row: plenty for the commonest
  for (int y = 0; y < image.height; y += 4)
    for (int x = 0; x < image.width; x += 4) ++count[key(image.at(x, y))];
  count.erase(key(sky));
  std::uint32_t floor = 0;
  long most = 0;
  for (const auto& [c, n] : count)
    if (n > most) {
      most = n;
      floor = c;
    }
  auto far = [](Rgb c, std::uint32_t ref) {
    return std::abs(c.r - static_cast<int>(ref >> 16 & 255)) + std::abs(c.g - static_cast<int>(ref >> 8 & 255)) +
               std::abs(c.b - static_cast<int>(ref & 255)) >
           3 * 45;
  };
  const int left = 2, right = image.width - side - 2, top = band + 2, bottom = image.height - band - side - 2;
  std::pair<int, int> best{left, top};
  long least = -1;
  for (const std::pair<int, int>& corner :
       {std::pair<int, int>{left, top}, {right, top}, {left, bottom}, {right, bottom}}) {
    long n = 0;
    for (int y = corner.second; y < corner.second + side; ++y)
      for (int x = corner.first; x < corner.first + side; ++x)
        n += image.contains(x, y) && far(image.at(x, y), key(sky)) && far(image.at(x, y), floor);
    if (least < 0 || n < least) {
      least = n;
      best = corner;
    }
  }
  return best;
}

}  // namespace

Image thumbnail(Renderer& renderer, const TrialTrace& trace, const RobotModel& model,
                const RobotDescription& description, double t, int width, int height, bool with_closeup) {
  SceneParts parts = scene_parts(trace, model, description, t, renderer.meshes());
  RenderScene& scene = parts.scene;
  scene.camera = Camera::framing(parts.frame_points, parts.azimuth_deg, kElevationDeg, width, height, kOverlayMargins);
  Image image = renderer.render(scene, width, height);
  // The cup and the ball are a few pixels in the whole picture: a close-up of them, from the same
  // side, in the corner where it hides the least of the robot and the paths.
  const int side = std::min(width, height) * 2 / 5, band = static_cast<int>(std::ceil(overlay_band(width, height)));
  if (with_closeup && parts.ball_near_cup && side >= 32 && height > 2 * band + side + 4) {
    const auto [x, y] = quietest_corner(image, scene.background, side, band);
    RenderScene closeup = scene;
    closeup.camera = Camera::framing(parts.cup_points, parts.azimuth_deg, kElevationDeg, side, side,
                                     {0.12, 0.12, 0.12, 0.12});
    // Only the links near the cup can be in the close-up; the rest would cost triangles for nothing.
    const Eigen::Vector3d centre = closeup.camera.target;
    closeup.meshes.erase(std::remove_if(closeup.meshes.begin(), closeup.meshes.end(),
                                        [&](const RenderMesh& m) {
                                          for (const Eigen::Vector3d& c : *renderer.meshes().corners(m.mesh))
                                            if ((m.pose * c.cwiseProduct(m.scale) - centre).norm() < 0.6) return false;
                                          return true;
                                        }),
                         closeup.meshes.end());
    const Image inset = renderer.render(closeup, side, side);
    Image framed(side + 2, side + 2, {70, 70, 70});
    framed.blit(inset, 1, 1);
    image.blit(framed, x - 1, y - 1);
  }
  draw_overlay(image, trace, t);
  return image;
}

namespace {

namespace fs = std::filesystem;

/// What every thumbnail drawer of one campaign shares.
struct ThumbnailState {
  ThumbnailState(std::string dir, const RobotModel& m, const RobotDescription& d, std::ostream* n)
      : out_dir(std::move(dir)), model(m), description(d), note(n) {}
  std::string out_dir;
  const RobotModel& model;
  const RobotDescription& description;
  std::ostream* note;
  std::atomic<bool> available{true};
  std::mutex mutex;  ///< guards `note` and the directory's creation
  bool made_dir = false;
};

/// Collects the trial's trace and draws its thumbnail when it ends.
class ThumbnailObserver final : public TraceObserver {
 public:
  ThumbnailObserver(std::shared_ptr<ThumbnailState> state, std::string path, const TrialConfig& config)
      : TraceObserver(config), state_(std::move(state)), path_(std::move(path)) {}
  void finish(const TrialResult& result) override {
    TraceObserver::finish(result);
    thread_local std::unique_ptr<Renderer> renderer;
    try {
      if (!renderer) renderer = make_renderer();
      const double t = explaining_moment(trace, state_->model, state_->description);
      write_png(thumbnail(*renderer, trace, state_->model, state_->description, t, 320, 240,
                          result.outcome != Outcome::Caught),
                path_);
    } catch (const RenderUnavailable& e) {
      const std::lock_guard<std::mutex> lock(state_->mutex);
      if (state_->available.exchange(false) && state_->note != nullptr)
        *state_->note << "campaign: no thumbnails: " << e.what() << "\n";
    }
  }

 private:
  std::shared_ptr<ThumbnailState> state_;
  std::string path_;
};

}  // namespace

ObserverFactory campaign_thumbnails(const std::string& out_dir, const RobotModel& model,
                                    const RobotDescription& description, std::ostream* note) {
  auto state = std::make_shared<ThumbnailState>(out_dir, model, description, note);
  return [state](const CampaignTrial& trial) -> std::unique_ptr<TrialObserver> {
    if (!state->available) return nullptr;
    {
      const std::lock_guard<std::mutex> lock(state->mutex);
      if (!state->made_dir) {
        const fs::path dir = fs::path(state->out_dir) / "thumbnails";
        std::error_code ec;
        fs::create_directories(dir, ec);
        if (ec) throw_file_error(dir.string() + ": cannot create the thumbnail directory", ec.value());
        state->made_dir = true;
      }
    }
    return std::make_unique<ThumbnailObserver>(state, thumbnail_path(state->out_dir, trial.index, trial.planner),
                                               trial.config);
  };
}

void write_contact_sheet(const std::vector<TrialRecord>& records, const std::string& out_dir) {
  std::vector<std::pair<std::string, std::string>> failed;  // thumbnail, label
  for (const TrialRecord& r : records) {
    const std::string path = thumbnail_path(out_dir, r.index, r.planner);
    std::error_code ec;
    if (r.result.outcome != Outcome::Caught && fs::exists(path, ec))
      failed.push_back({path, "#" + std::to_string(r.index) + " " + r.planner + ": " + to_string(r.result.outcome)});
  }
  std::sort(failed.begin(), failed.end());
  if (failed.empty()) return;
  constexpr std::size_t kMax = 48;
  // Each thumbnail with its label in a strip below it: the thumbnail's own overlay is on top.
  constexpr int kColumns = 6, kW = 320, kH = 240, kLabel = 16, kGap = 4;
  const int n = static_cast<int>(std::min(failed.size(), kMax));
  const int rows = (n + kColumns - 1) / kColumns, cols = std::min(n, kColumns);
  Image sheet(cols * (kW + kGap) + kGap, rows * (kH + kLabel + kGap) + kGap, {60, 60, 60});
  for (int i = 0; i < n; ++i) {
    const int x = kGap + (i % kColumns) * (kW + kGap), y = kGap + (i / kColumns) * (kH + kLabel + kGap);
    sheet.blit(read_png(failed[static_cast<std::size_t>(i)].first), x, y);
  }
  CairoImage c(sheet);
  c.color({235, 235, 235});
  for (int i = 0; i < n; ++i) {
    const int x = kGap + (i % kColumns) * (kW + kGap), y = kGap + (i / kColumns) * (kH + kLabel + kGap);
    c.text(x + 4, y + kH + 12, failed[static_cast<std::size_t>(i)].second, 11.0);
  }
  c.finish();
  write_png(sheet, (fs::path(out_dir) / "failures.png").string());
}

int render_missing_failure_thumbnails(const std::string& campaign_dir, const std::vector<TrialRecord>& records,
                                      std::string* note) {
  // The failures the report shows, in its order: the first 60 with a thumbnail or a replay.
  constexpr int kShown = 60;
  std::vector<const TrialRecord*> missing;
  int shown = 0;
  for (const TrialRecord& r : records) {
    if (r.result.outcome == Outcome::Caught || shown >= kShown) continue;
    std::error_code ec;
    if (fs::exists(thumbnail_path(campaign_dir, r.index, r.planner), ec)) {
      ++shown;
    } else if (fs::exists(replay_path(campaign_dir, r.index, r.planner), ec)) {
      missing.push_back(&r);
      ++shown;
    }
  }
  if (missing.empty()) return 0;
  auto tell = [&](const std::string& why) {
    if (note != nullptr) *note += (note->empty() ? "" : "; ") + why;
  };
  std::optional<RobotDescription> description;
  std::string mesh_dir;  // where the manifest's URDF resolves its meshes, for the replays' copies
  std::unique_ptr<Renderer> renderer;
  try {
    const Scenario manifest = read_manifest(campaign_dir);
    description.emplace(load_robot_description(manifest.inputs.urdf.path));
    mesh_dir = fs::path(manifest.inputs.urdf.path).parent_path().string();
    renderer = make_renderer();
  } catch (const InputError& e) {  // no EGL here, or the campaign's robot files are gone
    tell(std::string("no failure thumbnails drawn: ") + e.what());
    return 0;
  }
  int written = 0;
  for (const TrialRecord* r : missing) {
    const std::string replay_file = replay_path(campaign_dir, r->index, r->planner);
    try {
      const replay::Replay rec = replay::read(replay_file);
      const ReplayInputs in = replay_inputs(rec, mesh_dir, &*description);
      const TrialTrace trace = trace_of(rec, in.config);
      const std::string png = thumbnail_path(campaign_dir, r->index, r->planner);
      std::error_code ec;
      fs::create_directories(fs::path(png).parent_path(), ec);
      const double t = explaining_moment(trace, in.model, in.description);
      write_png(thumbnail(*renderer, trace, in.model, in.description, t), png);
      ++written;
    } catch (const RenderUnavailable& e) {
      tell(std::string("failure thumbnails stopped: ") + e.what());
      break;
    } catch (const InputError& e) {  // one unreadable replay costs its picture only
      tell(replay_file + ": no thumbnail: " + e.what());
    }
  }
  return written;
}

}  // namespace catchsim
