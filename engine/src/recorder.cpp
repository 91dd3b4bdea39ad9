#include "catchsim/engine/recorder.hpp"

#include <LinearMath/btScalar.h>
#include <nlohmann/json.hpp>

#include <cmath>

#include "catchsim/engine/trial_io.hpp"
#include "catchsim/planners/planner.hpp"
#include "catchsim/robot/kinematics.hpp"

namespace catchsim {
namespace {

using nlohmann::json;

json arr(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }
json arr(const JointVector& v) {
  json a = json::array();
  for (int i = 0; i < kDof; ++i) a.push_back(v[i]);
  return a;
}

/// The plot channels (ball, joints, estimate) keep 1e-9: the exact values are in /catchsim/state.
double nano(double x) { return std::round(x * 1e9) / 1e9; }
json arr9(const Eigen::Vector3d& v) { return json::array({nano(v.x()), nano(v.y()), nano(v.z())}); }
json arr9(const JointVector& v) {
  json a = json::array();
  for (int i = 0; i < kDof; ++i) a.push_back(nano(v[i]));
  return a;
}

/// The 3D channels are for eyes: a micrometre is plenty, and short numbers keep files small.
double um(double x) { return std::round(x * 1e6) / 1e6; }
json xyz(const Eigen::Vector3d& v) { return {{"x", um(v.x())}, {"y", um(v.y())}, {"z", um(v.z())}}; }
json stamp(double t) {
  const std::uint64_t ns = replay::to_ns(t);
  return {{"sec", ns / 1000000000u}, {"nsec", ns % 1000000000u}};
}
json pose(const Eigen::Vector3d& p, const Eigen::Quaterniond& q = Eigen::Quaterniond::Identity()) {
  return {{"position", xyz(p)}, {"orientation", {{"x", um(q.x())}, {"y", um(q.y())}, {"z", um(q.z())}, {"w", um(q.w())}}}};
}
json color(double r, double g, double b, double a = 1.0) { return {{"r", r}, {"g", g}, {"b", b}, {"a", a}}; }

/// A foxglove.SceneEntity with every primitive list present (empty unless filled in).
json entity(double t, const std::string& id) {
  return {{"timestamp", stamp(t)}, {"frame_id", "world"}, {"id", id}, {"lifetime", {{"sec", 0}, {"nsec", 0}}},
          {"frame_locked", false}, {"metadata", json::array()}, {"arrows", json::array()}, {"cubes", json::array()},
          {"spheres", json::array()}, {"cylinders", json::array()}, {"lines", json::array()},
          {"triangles", json::array()}, {"texts", json::array()}, {"models", json::array()}};
}
json sphere(const Eigen::Vector3d& p, double d, const json& c) {
  return {{"pose", pose(p)}, {"size", {{"x", d}, {"y", d}, {"z", d}}}, {"color", c}};
}
json line_strip(const std::vector<Eigen::Vector3d>& points, double thickness, const json& c) {
  json pts = json::array();
  for (const Eigen::Vector3d& p : points) pts.push_back(xyz(p));
  return {{"type", 0},         {"pose", pose(Eigen::Vector3d::Zero())}, {"thickness", thickness},
          {"scale_invariant", false}, {"points", pts}, {"color", c}, {"colors", json::array()},
          {"indices", json::array()}};
}

}  // namespace

std::string catchsim_version() { return CATCHSIM_VERSION; }

replay::State state_of(const StepRecord& s) {
  replay::State state;
  std::size_t k = 0;
  state[k++] = s.t;
  for (int i = 0; i < 3; ++i) state[k++] = s.ball_p[i];
  for (int i = 0; i < 3; ++i) state[k++] = s.ball_v[i];
  for (const JointVector* v : {&s.q, &s.qd, &s.q_ref, &s.qd_ref, &s.cmd})
    for (int i = 0; i < kDof; ++i) state[k++] = (*v)[i];
  return state;
}

std::string build_fingerprint() {
  std::string cpu;
  __builtin_cpu_init();
  if (__builtin_cpu_supports("fma")) cpu += " fma";
  if (__builtin_cpu_supports("avx2")) cpu += " avx2";
  if (__builtin_cpu_supports("avx512f")) cpu += " avx512f";
  return std::string("compiler ") + __VERSION__ + "; build " + CATCHSIM_BUILD_INFO + "; bullet " +
         std::to_string(btGetVersion()) + (sizeof(btScalar) == 8 ? " double" : " float") + "; cpu" +
         (cpu.empty() ? " baseline" : cpu);
}

ReplayRecorder::ReplayRecorder(const std::string& path, const RobotModel& model, const RobotDescription& description,
                               const TrialConfig& config, const Throw& ball_throw)
    : model_(model),
      description_(description),
      ball_radius_(config.world.ball.radius),
      writer_(path,
              replay::Header{replay::kFormatVersion, catchsim_version(), build_fingerprint(), trial_config_json(config),
                             throw_json(ball_throw), config.planner, config.seed, config.index},
              description.urdf, model.text) {
  if (description.urdf.empty() || model.text.empty())
    throw InputError(path + ": cannot record: the robot was not loaded from files (no URDF or model text)");
}

void ReplayRecorder::observation(const MocapObservation& obs) {
  writer_.json(replay::Topic::Observation, obs.t_measured,
               json{{"t_measured", obs.t_measured}, {"t_available", obs.t_available}, {"p", arr(obs.p_W)}}.dump());
  new_observations_.push_back(obs.p_W);
}

void ReplayRecorder::estimate(double t, const BallEstimator& est) {
  const BallState& s = est.state();
  json j = {{"t", t},         {"t_state", s.t},   {"p", arr9(s.p_W)}, {"v", arr9(s.v_W)}, {"var_p", s.var_p},
            {"var_v", s.var_v}, {"k_drag", nano(est.drag_estimate())}, {"fit", nullptr}};
  if (est.has_fit()) {
    prediction_ = est.fit(t);
    prediction_t_ = t;
    have_prediction_ = true;
    j["fit"] = {{"a0", arr9(prediction_.a0)}, {"a1", arr9(prediction_.a1)}, {"a2", arr9(prediction_.a2)}};
  }
  writer_.json(replay::Topic::Estimate, t, j.dump());
}

void ReplayRecorder::plan(double t, const PlanResult& p, bool accepted, double t_active) {
  const bool success = p.status == PlanStatus::Success;
  json j = {{"t", t},
            {"status", to_string(p.status)},
            {"q_f", success ? arr(p.q_f) : json(nullptr)},
            {"t_f", success ? json(p.t_f) : json(nullptr)},
            {"cost", success ? json(p.cost) : json(nullptr)},
            {"compute_ms", p.stats.compute_ms},
            {"grid_samples", p.stats.grid_samples},
            {"evaluated_samples", p.stats.evaluated_samples},
            {"ik_solutions", p.stats.ik_solutions},
            {"feasible_samples", p.stats.feasible_samples},
            {"evaluations", p.stats.evaluations},
            {"accepted", accepted},
            {"t_active", t_active}};
  if (accepted) {
    catch_point_ = forward_kinematics(model_, p.q_f).p_WE;
    have_catch_point_ = true;
  }
  writer_.json(replay::Topic::Plan, t, j.dump());
}

void ReplayRecorder::step(long step, const StepRecord& s, const World& world) {
  if (step % kStateEvery != 0) return;
  writer_.state(state_of(s));
  writer_.json(replay::Topic::Ball, s.t, json{{"t", s.t}, {"p", arr9(s.ball_p)}, {"v", arr9(s.ball_v)}}.dump());
  writer_.json(replay::Topic::Joints, s.t,
               json{{"t", s.t}, {"q", arr9(s.q)}, {"qd", arr9(s.qd)}, {"q_ref", arr9(s.q_ref)},
                    {"qd_ref", arr9(s.qd_ref)}, {"cmd", arr9(s.cmd)}}
                   .dump());
  if (step % kSceneEvery != 0) return;

  // 3D: every link's frame, and a scene of the ball, the robot as a stick figure through its link
  // origins, the cup, the observed samples, the predicted flight and the planned catch point.
  json transforms = json::array();
  std::vector<Eigen::Vector3d> origins;
  Eigen::Isometry3d cup = Eigen::Isometry3d::Identity();
  for (std::size_t i = 0; i < description_.links.size(); ++i) {
    const Eigen::Isometry3d T = world.link_frame(static_cast<int>(i));
    const Eigen::Quaterniond q(T.rotation());
    transforms.push_back({{"timestamp", stamp(s.t)},
                          {"parent_frame_id", "world"},
                          {"child_frame_id", description_.links[i].name},
                          {"translation", xyz(T.translation())},
                          {"rotation", {{"x", um(q.x())}, {"y", um(q.y())}, {"z", um(q.z())}, {"w", um(q.w())}}}});
    origins.push_back(T.translation());
    if (description_.links[i].name == "cup") cup = T;
  }
  writer_.json(replay::Topic::FrameTransforms, s.t, json{{"transforms", transforms}}.dump());

  json entities = json::array();
  json ball = entity(s.t, "ball");
  ball["spheres"].push_back(sphere(s.ball_p, 2.0 * ball_radius_, color(0.8, 0.9, 0.1)));
  entities.push_back(ball);
  json robot = entity(s.t, "robot");
  robot["lines"].push_back(line_strip(origins, 0.03, color(0.3, 0.4, 0.9)));
  json cylinder = {{"pose", pose(cup * Eigen::Vector3d(0, 0, 0.05), Eigen::Quaterniond(cup.rotation()))},
                   {"size", {{"x", 0.1}, {"y", 0.1}, {"z", 0.1}}},
                   {"bottom_scale", 1.0},
                   {"top_scale", 1.0},
                   {"color", color(0.9, 0.5, 0.2, 0.6)}};
  robot["cylinders"].push_back(cylinder);
  entities.push_back(robot);
  for (const Eigen::Vector3d& p : new_observations_) {
    json obs = entity(s.t, "observation/" + std::to_string(observations_drawn_++));
    obs["spheres"].push_back(sphere(p, 0.015, color(0.9, 0.2, 0.2, 0.8)));
    entities.push_back(obs);
  }
  new_observations_.clear();
  if (have_prediction_) {
    std::vector<Eigen::Vector3d> path;
    for (int k2 = 0; k2 <= 20; ++k2) path.push_back(prediction_.position(s.t - prediction_t_ + 0.05 * k2));
    json pred = entity(s.t, "prediction");
    pred["lines"].push_back(line_strip(path, 0.01, color(0.2, 0.8, 0.3)));
    entities.push_back(pred);
  }
  if (have_catch_point_) {
    json target = entity(s.t, "catch_point");
    target["spheres"].push_back(sphere(catch_point_, 0.04, color(1.0, 0.1, 0.6, 0.7)));
    entities.push_back(target);
  }
  writer_.json(replay::Topic::SceneUpdate, s.t, json{{"deletions", json::array()}, {"entities", entities}}.dump());
}

void ReplayRecorder::finish(const TrialResult& r) {
  writer_.json(replay::Topic::Outcome, r.end_time,
               json{{"outcome", to_string(r.outcome)},
                    {"catch_time", r.catch_time},
                    {"closest_distance", r.closest_distance},
                    {"closest_time", r.closest_time},
                    {"end_time", r.end_time},
                    {"plans", r.plans},
                    {"plan_failures", r.plan_failures},
                    {"cost", r.cost},
                    {"max_tracking_error", r.max_tracking_error},
                    {"mean_plan_ms", r.mean_plan_ms},
                    {"max_plan_ms", r.max_plan_ms}}
                   .dump());
  writer_.close();
}

}  // namespace catchsim
