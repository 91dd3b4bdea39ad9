#include "catchsim/viz/thumbnail.hpp"

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <ostream>
#include <cmath>
#include <cstdlib>
#include <map>
#include <memory>
#include <mutex>

#include "catchsim/record/messages.hpp"
#include "catchsim/robot/kinematics.hpp"
#include "catchsim/viz/plot.hpp"

namespace catchsim {
namespace {

/// Visual meshes are read once per process; campaigns render from several threads.
std::shared_ptr<const Mesh> cached_mesh(const std::string& path) {
  static std::mutex mutex;
  static std::map<std::string, std::shared_ptr<const Mesh>> cache;
  const std::lock_guard<std::mutex> lock(mutex);
  auto& slot = cache[path];
  if (!slot) slot = std::make_shared<const Mesh>(load_mesh(path));
  return slot;
}

Rgb rgb_of(const Eigen::Vector4d& rgba) {
  auto c = [](double v) { return static_cast<std::uint8_t>(std::lround(255.0 * std::clamp(v, 0.0, 1.0))); };
  return {c(rgba[0]), c(rgba[1]), c(rgba[2])};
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
    tr.observations.push_back({o.t_measured, o.p});
  for (const auto& [t, e] : read_messages<EstimateMessage>(r, replay::Topic::Estimate))
    if (e.has_fit) tr.predictions.push_back({t, e.fit});
  for (const auto& [t, p] : read_messages<PlanMessage>(r, replay::Topic::Plan))
    if (p.accepted) tr.accepted_plans.push_back({t, p.q_f});
  if (const std::optional<TrialSummary> o = recorded_outcome(r)) tr.closest_time = o->closest_time;
  return tr;
}

void TraceObserver::observation(const MocapObservation& obs) { trace.observations.push_back({obs.t_measured, obs.p_W}); }
void TraceObserver::estimate(double t, const BallEstimator&, const BallParabola* fit) {
  if (fit != nullptr) trace.predictions.push_back({t, *fit});
}
void TraceObserver::plan(double t, const PlanResult& plan, bool accepted, double) {
  if (accepted) trace.accepted_plans.push_back({t, plan.q_f});
}
void TraceObserver::step(long step, const StepRecord& s, const World&) {
  if (step % ReplayRecorder::kStateEvery == 0) trace.states.push_back(state_of(s));
}
void TraceObserver::finish(const TrialResult& result) { trace.closest_time = result.closest_time; }

double catch_moment(const TrialTrace& tr) {
  if (tr.closest_time >= 0.0) return tr.closest_time;
  return tr.states.empty() ? 0.0 : tr.states.back()[0];
}

double parse_moment(const TrialTrace& tr, const std::string& at) {
  if (at == "catch") return catch_moment(tr);
  char* end = nullptr;
  const double t = std::strtod(at.c_str(), &end);
  if (at.empty() || end != at.c_str() + at.size() || !std::isfinite(t) || t < 0.0)
    throw InputError("--at: expected 'catch' or a time >= 0 in seconds, got '" + at + "'");
  const double last = tr.states.empty() ? 0.0 : tr.states.back()[0];
  if (t > last + 1e-9)
    throw InputError("--at: " + at + " s is after the end of the recording (" + format_value(last) + " s)");
  return t;
}

RenderScene trial_scene(const TrialTrace& r, const RobotModel& model, const RobotDescription& description, double t,
                        int width, int height) {
  if (r.states.empty()) throw InputError("thumbnail: the trial has no recorded state");
  // The recorded state nearest t.
  const replay::State* s = &r.states.front();
  for (const replay::State& x : r.states)
    if (std::abs(x[0] - t) < std::abs((*s)[0] - t)) s = &x;
  JointVector q;
  for (int k = 0; k < kDof; ++k) q[k] = (*s)[static_cast<std::size_t>(7 + k)];
  const Eigen::Vector3d ball((*s)[1], (*s)[2], (*s)[3]);

  RenderScene scene;
  const std::vector<Eigen::Isometry3d> frames = link_frames_at(description, model, q);
  std::vector<Eigen::Vector3d> frame_points{ball};
  auto extend = [&](const Eigen::Vector3d& p) { frame_points.push_back(p); };
  for (std::size_t i = 0; i < description.links.size(); ++i) {
    for (const Shape& v : description.links[i].visuals) {
      if (v.type != ShapeType::Mesh) continue;
      scene.meshes.push_back({cached_mesh(v.mesh_path), frames[i] * v.X_LS, v.mesh_scale, rgb_of(v.rgba)});
    }
    extend(frames[i].translation());
  }
  scene.spheres.push_back({ball, r.ball_radius, {222, 226, 40}});

  // The true path so far (thin), the observations (red), the last prediction (dashed green) and the
  // last accepted plan's catch point (magenta).
  RenderLine truth{{}, 0.004, {120, 120, 60}, false};
  for (const replay::State& x : r.states)
    if (x[0] <= (*s)[0]) truth.points.emplace_back(x[1], x[2], x[3]);
  for (const Eigen::Vector3d& p : truth.points) extend(p);
  if (!truth.points.empty()) {
    extend(Eigen::Vector3d(truth.points.front().x(), truth.points.front().y(), 0.0));
    scene.lines.push_back(truth);
  }
  RenderLine observed{{}, 0.008, {214, 50, 40}, false};
  for (const auto& [time, p] : r.observations) {
    if (time > (*s)[0]) break;
    observed.points.push_back(p);
  }
  if (observed.points.size() > 1) scene.lines.push_back(observed);
  for (auto it = r.predictions.rbegin(); it != r.predictions.rend(); ++it) {
    if (it->first > (*s)[0]) continue;
    RenderLine predicted{{}, 0.007, {40, 170, 70}, true};
    for (int k = 0; k <= 24; ++k) {
      const Eigen::Vector3d p = it->second.position((*s)[0] - it->first + 0.03 * (k - 8));
      if (p.z() < 0.0) break;
      predicted.points.push_back(p);
    }
    if (predicted.points.size() > 1) scene.lines.push_back(predicted);
    break;
  }
  for (auto it = r.accepted_plans.rbegin(); it != r.accepted_plans.rend(); ++it) {
    if (it->first > (*s)[0]) continue;
    scene.spheres.push_back({forward_kinematics(model, it->second).p_WE, 0.02, {220, 40, 200}});
    break;
  }
  for (const Eigen::Isometry3d& f : frames) extend(Eigen::Vector3d(f.translation().x(), f.translation().y(), 0.0));
  // From the side of the throw, so robot and ball separate in the picture.
  const Eigen::Vector2d throw_dir = (truth.points.empty() ? ball : truth.points.front()).head<2>() - frames[0].translation().head<2>();
  const double az = std::atan2(throw_dir.y(), throw_dir.x()) * 180.0 / kPi - 70.0;
  scene.camera = Camera::framing(frame_points, az, 22.0, width, height);
  return scene;
}

Image thumbnail(Renderer& renderer, const TrialTrace& trace, const RobotModel& model,
                const RobotDescription& description, double t, int width, int height) {
  return renderer.render(trial_scene(trace, model, description, t, width, height), width, height);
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
  ThumbnailObserver(std::shared_ptr<ThumbnailState> state, std::string path, double ball_radius)
      : TraceObserver(ball_radius), state_(std::move(state)), path_(std::move(path)) {}
  void finish(const TrialResult& result) override {
    TraceObserver::finish(result);
    thread_local std::unique_ptr<Renderer> renderer;
    try {
      if (!renderer) renderer = make_renderer();
      write_png(thumbnail(*renderer, trace, state_->model, state_->description, catch_moment(trace)), path_);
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
        if (ec) throw InputError(dir.string() + ": cannot create the thumbnail directory: " + ec.message());
        state->made_dir = true;
      }
    }
    return std::make_unique<ThumbnailObserver>(state, thumbnail_path(state->out_dir, trial.index, trial.planner),
                                               trial.config.world.ball.radius);
  };
}

void write_contact_sheet(const std::vector<TrialRecord>& records, const std::string& out_dir) {
  std::vector<std::pair<std::string, std::string>> failed;  // thumbnail, label
  for (const TrialRecord& r : records) {
    const std::string path = thumbnail_path(out_dir, r.index, r.planner);
    std::error_code ec;
    if (r.result.outcome != "caught" && fs::exists(path, ec))
      failed.push_back({path, "#" + std::to_string(r.index) + " " + r.planner + ": " + r.result.outcome});
  }
  std::sort(failed.begin(), failed.end());
  if (failed.empty()) return;
  constexpr std::size_t kMax = 48;
  constexpr int kColumns = 6, kW = 320, kH = 240, kGap = 4;
  const int n = static_cast<int>(std::min(failed.size(), kMax));
  const int rows = (n + kColumns - 1) / kColumns, cols = std::min(n, kColumns);
  Image sheet(cols * (kW + kGap) + kGap, rows * (kH + kGap) + kGap, {60, 60, 60});
  for (int i = 0; i < n; ++i) {
    const int x = kGap + (i % kColumns) * (kW + kGap), y = kGap + (i / kColumns) * (kH + kGap);
    sheet.blit(read_png(failed[static_cast<std::size_t>(i)].first), x, y);
    draw_text(sheet, x + 6, y + 5, failed[static_cast<std::size_t>(i)].second, {30, 30, 30});
  }
  write_png(sheet, (fs::path(out_dir) / "failures.png").string());
}

}  // namespace catchsim
