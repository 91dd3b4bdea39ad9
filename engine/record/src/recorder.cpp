#include "catchsim/record/recorder.hpp"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <mutex>
#include <string_view>

#include "catchsim/planners/planner.hpp"
#include "catchsim/record/messages.hpp"
#include "catchsim/robot/kinematics.hpp"

namespace catchsim {
namespace {

/// JSON text built directly: the per-step channels are written hundreds of times per trial, and
/// building nlohmann trees for them cost more than the trial's planning. Exact numbers are the
/// shortest text that reads back to the same double (std::to_chars); rounded ones (a channel's
/// decimal places, std::round) are written as the decimal they are, which reads back to the same
/// double as to_chars of the rounded value would, in about half the time.
enum Places : int { kExact = -1, kMicro = 6, kNano = 9 };

struct Json {
  std::string& s;  ///< the recorder's buffer, reused message after message
  bool first = true;

  explicit Json(std::string& buffer) : s(buffer) { s.clear(); }

  void sep() {
    if (!first) s += ',';
    first = false;
  }
  void key(std::string_view k) {
    sep();
    s += '"';
    s += k;
    s += "\":";
    first = true;
  }
  void num(double v, int places = kExact) {
    sep();
    if (!std::isfinite(v)) {
      s += "null";  // JSON has no NaN; the exact state is in the binary channel
      return;
    }
    if (places >= 0) {
      static constexpr double kScale[] = {1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9};
      const double scale = kScale[places];
      const double r = std::round(v * scale);
      if (std::fabs(r) < 9007199254740992.0) {  // 2^53: every integer below is exact
        decimal(r, places);
        return;
      }
      v = r / scale;
    }
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    s.append(buf, r.ptr);
  }
  /// r * 10^-places for an integer-valued r, without trailing zeros ("-0" for negative zero, as
  /// to_chars).
  void decimal(double r, int places) {
    char buf[32];
    char* const end = buf + sizeof buf;
    char* p = end;
    const bool negative = std::signbit(r);
    auto u = static_cast<unsigned long long>(std::fabs(r));
    bool fraction = false;
    for (int i = 0; i < places; ++i, u /= 10) {
      const auto d = static_cast<char>(u % 10);
      if (fraction || d != 0) {
        *--p = static_cast<char>('0' + d);
        fraction = true;
      }
    }
    if (fraction) *--p = '.';
    do {
      *--p = static_cast<char>('0' + u % 10);
      u /= 10;
    } while (u != 0);
    if (negative) *--p = '-';
    s.append(p, end);
  }
  void literal(const char* v) {  // true, false, null
    sep();
    s += v;
  }
  void integer(long long v) {
    sep();
    s += std::to_string(v);
  }
  void str(const std::string& v) {
    sep();
    s += '"';
    s += v;  // ids and frame names: no characters that need escaping
    s += '"';
  }
  void open(char c) {
    sep();
    s += c;
    first = true;
  }
  void close(char c) {
    s += c;
    first = false;
  }
  template <typename F>
  void object(F&& body) {
    open('{');
    body();
    close('}');
  }
};

// The plot channels (ball, joints, estimate) keep kNano: the exact values are in /catchsim/state.
// Observations and plans are written exactly. The 3D channels are for eyes: a micrometre (kMicro)
// is plenty, and short numbers keep files small.

void vec(Json& j, const char* k, const double* v, int n, int places) {
  j.key(k);
  j.open('[');
  for (int i = 0; i < n; ++i) j.num(v[i], places);
  j.close(']');
}
void vec3(Json& j, const char* k, const Eigen::Vector3d& v, int places = kNano) { vec(j, k, v.data(), 3, places); }
void joints(Json& j, const char* k, const JointVector& v) { vec(j, k, v.data(), kDof, kNano); }

void xyz(Json& j, const char* k, const Eigen::Vector3d& v) {
  j.key(k);
  j.object([&] {
    j.key("x"), j.num(v.x(), kMicro);
    j.key("y"), j.num(v.y(), kMicro);
    j.key("z"), j.num(v.z(), kMicro);
  });
}
void quat(Json& j, const char* k, const Eigen::Quaterniond& q) {
  j.key(k);
  j.object([&] {
    j.key("x"), j.num(q.x(), kMicro);
    j.key("y"), j.num(q.y(), kMicro);
    j.key("z"), j.num(q.z(), kMicro);
    j.key("w"), j.num(q.w(), kMicro);
  });
}
void stamp(Json& j, double t) {
  const std::uint64_t ns = replay::to_ns(t);
  j.key("timestamp");
  j.object([&] {
    j.key("sec"), j.integer(static_cast<long long>(ns / 1000000000u));
    j.key("nsec"), j.integer(static_cast<long long>(ns % 1000000000u));
  });
}
void pose(Json& j, const Eigen::Vector3d& p, const Eigen::Quaterniond& q = Eigen::Quaterniond::Identity()) {
  j.key("pose");
  j.object([&] {
    xyz(j, "position", p);
    quat(j, "orientation", q);
  });
}
struct Rgba {
  double r, g, b, a;
};
void color(Json& j, const Rgba& c) {
  j.key("color");
  j.object([&] {
    j.key("r"), j.num(c.r);
    j.key("g"), j.num(c.g);
    j.key("b"), j.num(c.b);
    j.key("a"), j.num(c.a);
  });
}
void size3(Json& j, double d) {
  j.key("size");
  j.object([&] {
    j.key("x"), j.num(d);
    j.key("y"), j.num(d);
    j.key("z"), j.num(d);
  });
}

/// A foxglove.SceneEntity in world coordinates that stays until replaced; `fill` writes the lists
/// named in `filled` ("spheres", "lines", "cylinders"). Fields at their defaults (lifetime 0,
/// frame_locked false, empty lists) are left out: Foxglove and Lichtblick fill them in, and the
/// 3D channels are a third of a replay.
template <typename F>
void entity(Json& j, double t, const std::string& id, const std::string& filled, F&& fill) {
  j.object([&] {
    stamp(j, t);
    j.key("frame_id"), j.str("world");
    j.key("id"), j.str(id);
    for (const char* list : {"spheres", "cylinders", "lines"}) {
      if (filled.find(list) == std::string::npos) continue;
      j.key(list);
      j.open('[');
      fill(std::string(list));
      j.close(']');
    }
  });
}
void sphere(Json& j, const Eigen::Vector3d& p, double d, const Rgba& c) {
  j.object([&] {
    pose(j, p);
    size3(j, d);
    color(j, c);
  });
}
void line_strip(Json& j, const std::vector<Eigen::Vector3d>& points, double thickness, const Rgba& c) {
  j.object([&] {
    j.key("type"), j.integer(0);
    pose(j, Eigen::Vector3d::Zero());
    j.key("thickness"), j.num(thickness);
    j.key("points");
    j.open('[');
    for (const Eigen::Vector3d& p : points) j.object([&] {
        j.key("x"), j.num(p.x(), kMicro);
        j.key("y"), j.num(p.y(), kMicro);
        j.key("z"), j.num(p.z(), kMicro);
      });
    j.close(']');
    color(j, c);
  });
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
  // Fixed for the process; a campaign records a replay per trial.
  static const std::string fingerprint = [] {
    std::string cpu;
    __builtin_cpu_init();
    if (__builtin_cpu_supports("fma")) cpu += " fma";
    if (__builtin_cpu_supports("avx2")) cpu += " avx2";
    if (__builtin_cpu_supports("avx512f")) cpu += " avx512f";
    return std::string("compiler ") + __VERSION__ + "; build " + CATCHSIM_BUILD_INFO + "; " + physics_engine_version() + "; cpu" +
           (cpu.empty() ? " baseline" : cpu);
  }();
  return fingerprint;
}

ReplayRecorder::ReplayRecorder(const std::string& path, const RobotModel& model, const RobotDescription& description,
                               const TrialConfig& config, const Throw& ball_throw, const RecordedFlight* recorded)
    : model_(model),
      description_(description),
      ball_radius_(config.world.ball.radius),
      cup_link_(description.link_index(config.world.cup_link)),
      writer_(path,
              replay::Header{replay::kFormatVersion, catchsim_version(), build_fingerprint(), trial_config_json(config),
                             throw_json(ball_throw), recorded != nullptr ? recorded_flight_json(*recorded) : "",
                             config.planner, config.seed, config.index},
              description.urdf, model.text) {
  if (description.urdf.empty() || model.text.empty())
    throw InputError(path + ": cannot record: the robot was not loaded from files (no URDF or model text)");
}

void ReplayRecorder::observation(const MocapObservation& obs) {
  Json j(text_);
  j.object([&] {
    j.key("t_measured"), j.num(obs.t_measured);
    j.key("t_available"), j.num(obs.t_available);
    vec(j, "p", obs.p_W.data(), 3, kExact);
  });
  writer_.json(replay::Topic::Observation, obs.t_measured, j.s);
  new_observations_.push_back(obs.p_W);
}

void ReplayRecorder::estimate(double t, const BallEstimator& est, const BallParabola* fit) {
  const BallState& s = est.state();
  Json j(text_);
  j.object([&] {
    j.key("t"), j.num(t);
    j.key("t_state"), j.num(s.t);
    vec3(j, "p", s.p_W);
    vec3(j, "v", s.v_W);
    j.key("var_p"), j.num(s.var_p);
    j.key("var_v"), j.num(s.var_v);
    j.key("k_drag"), j.num(est.drag_estimate(), kNano);
    j.key("fit");
    if (fit != nullptr) {
      prediction_ = *fit;
      prediction_t_ = t;
      have_prediction_ = true;
      j.object([&] {
        vec3(j, "a0", prediction_.a0);
        vec3(j, "a1", prediction_.a1);
        vec3(j, "a2", prediction_.a2);
      });
    } else {
      j.literal("null");
    }
  });
  writer_.json(replay::Topic::Estimate, t, j.s);
}

void ReplayRecorder::plan(double t, const PlanResult& p, bool accepted, double t_active) {
  const bool success = p.status == PlanStatus::Success;
  Json j(text_);
  j.object([&] {
    j.key("t"), j.num(t);
    j.key("status"), j.str(to_string(p.status));
    if (success) {
      vec(j, "q_f", p.q_f.data(), kDof, kExact);
    } else {
      j.key("q_f"), j.literal("null");
    }
    j.key("t_f"), success ? j.num(p.t_f) : j.literal("null");
    j.key("cost"), success ? j.num(p.cost) : j.literal("null");
    j.key("compute_ms"), j.num(p.stats.compute_ms);
    j.key("grid_samples"), j.integer(p.stats.grid_samples);
    j.key("evaluated_samples"), j.integer(p.stats.evaluated_samples);
    j.key("ik_solutions"), j.integer(p.stats.ik_solutions);
    j.key("feasible_samples"), j.integer(p.stats.feasible_samples);
    j.key("evaluations"), j.integer(p.stats.evaluations);
    j.key("accepted"), j.literal(accepted ? "true" : "false");
    j.key("t_active"), j.num(t_active);
  });
  if (accepted) {
    catch_point_ = forward_kinematics(model_, p.q_f).p_WE;
    have_catch_point_ = true;
  }
  writer_.json(replay::Topic::Plan, t, j.s);
}

void ReplayRecorder::step(long step, const StepRecord& s, const World& world) {
  if (step % kStateEvery != 0) return;
  writer_.state(state_of(s));
  if (step % kPlotEvery != 0) return;
  Json ball(text_);
  ball.object([&] {
    ball.key("t"), ball.num(s.t);
    vec3(ball, "p", s.ball_p);
    vec3(ball, "v", s.ball_v);
  });
  writer_.json(replay::Topic::Ball, s.t, ball.s);
  Json j(text_);
  j.object([&] {
    j.key("t"), j.num(s.t);
    joints(j, "q", s.q);
    joints(j, "qd", s.qd);
    joints(j, "q_ref", s.q_ref);
    joints(j, "qd_ref", s.qd_ref);
    joints(j, "cmd", s.cmd);
  });
  writer_.json(replay::Topic::Joints, s.t, j.s);
  if (step % kSceneEvery == 0) scene(s, world);
}

void ReplayRecorder::scene(const StepRecord& s, const World& world) {
  // 3D: every link's frame, and a scene of the ball, the robot as a stick figure through its link
  // origins, the cup, the observed samples, the predicted flight and the planned catch point.
  std::vector<Eigen::Vector3d> origins;
  Eigen::Isometry3d cup = Eigen::Isometry3d::Identity();
  Json tf(text_);
  tf.object([&] {
    tf.key("transforms");
    tf.open('[');
    for (std::size_t i = 0; i < description_.links.size(); ++i) {
      const Eigen::Isometry3d T = world.link_frame(static_cast<int>(i));
      tf.object([&] {
        stamp(tf, s.t);
        tf.key("parent_frame_id"), tf.str("world");
        tf.key("child_frame_id"), tf.str(description_.links[i].name);
        xyz(tf, "translation", T.translation());
        quat(tf, "rotation", Eigen::Quaterniond(T.rotation()));
      });
      origins.push_back(T.translation());
      if (static_cast<int>(i) == cup_link_) cup = T;
    }
    tf.close(']');
  });
  writer_.json(replay::Topic::FrameTransforms, s.t, tf.s);

  Json sc(text_);
  sc.object([&] {
    sc.key("deletions"), sc.open('['), sc.close(']');
    sc.key("entities");
    sc.open('[');
    entity(sc, s.t, "ball", "spheres", [&](const std::string&) {
      sphere(sc, s.ball_p, 2.0 * ball_radius_, {0.8, 0.9, 0.1, 1.0});
    });
    entity(sc, s.t, "robot", "lines cylinders", [&](const std::string& list) {
      if (list == "lines") {
        line_strip(sc, origins, 0.03, {0.3, 0.4, 0.9, 1.0});
        return;
      }
      sc.object([&] {
        pose(sc, cup * Eigen::Vector3d(0, 0, 0.05), Eigen::Quaterniond(cup.rotation()));
        size3(sc, 0.1);
        sc.key("bottom_scale"), sc.num(1.0);
        sc.key("top_scale"), sc.num(1.0);
        color(sc, {0.9, 0.5, 0.2, 0.6});
      });
    });
    // The samples since the last scene, as one entity that stays (lifetime 0) so the trail builds up.
    if (!new_observations_.empty()) {
      entity(sc, s.t, "observations/" + std::to_string(observation_batches_++), "spheres", [&](const std::string&) {
        for (const Eigen::Vector3d& p : new_observations_) sphere(sc, p, 0.015, {0.9, 0.2, 0.2, 0.8});
      });
    }
    new_observations_.clear();
    if (have_prediction_) {
      std::vector<Eigen::Vector3d> path;
      for (int k = 0; k <= 20; ++k) path.push_back(prediction_.position(s.t - prediction_t_ + 0.05 * k));
      entity(sc, s.t, "prediction", "lines",
             [&](const std::string&) { line_strip(sc, path, 0.01, {0.2, 0.8, 0.3, 1.0}); });
    }
    if (have_catch_point_)
      entity(sc, s.t, "catch_point", "spheres",
             [&](const std::string&) { sphere(sc, catch_point_, 0.04, {1.0, 0.1, 0.6, 0.7}); });
    sc.close(']');
  });
  writer_.json(replay::Topic::SceneUpdate, s.t, sc.s);
}

void ReplayRecorder::finish(const TrialResult& r) {
  writer_.json(replay::Topic::Outcome, r.end_time, fields::to_json(TrialSummary::of(r)));
  writer_.close();
}

RecordMode parse_record_mode(const std::string& text) {
  if (text == "none") return RecordMode::None;
  if (text == "failed") return RecordMode::Failed;
  if (text == "all") return RecordMode::All;
  throw InputError("--record-replays: expected all, failed or none, got '" + text + "'");
}

namespace {

/// A campaign trial's recorder; with `keep_caught` false the file goes once the trial is caught.
class CampaignRecorder final : public ReplayRecorder {
 public:
  CampaignRecorder(const std::string& path, bool keep_caught, const RobotModel& model,
                   const RobotDescription& description, const TrialConfig& config, const Throw& ball_throw,
                   const RecordedFlight* recorded)
      : ReplayRecorder(path, model, description, config, ball_throw, recorded), path_(path), keep_caught_(keep_caught) {}
  void finish(const TrialResult& result) override {
    ReplayRecorder::finish(result);
    std::error_code ec;
    if (!keep_caught_ && result.outcome == Outcome::Caught) std::filesystem::remove(path_, ec);
  }

 private:
  std::string path_;
  bool keep_caught_;
};

}  // namespace

ObserverFactory campaign_recorders(RecordMode mode, const std::string& out_dir, const RobotModel& model,
                                   const RobotDescription& description) {
  if (mode == RecordMode::None) return {};
  auto made_dir = std::make_shared<std::once_flag>();
  return [mode, out_dir, made_dir, &model, &description](const CampaignTrial& trial) -> std::unique_ptr<TrialObserver> {
    const std::filesystem::path dir = std::filesystem::path(out_dir) / "replays";
    std::call_once(*made_dir, [&] {
      std::error_code ec;
      std::filesystem::create_directories(dir, ec);
      if (ec) throw InputError(dir.string() + ": cannot create the replay directory: " + ec.message());
    });
    return std::make_unique<CampaignRecorder>(replay_path(out_dir, trial.index, trial.planner), mode == RecordMode::All,
                                              model, description, trial.config, trial.ball_throw.release,
                                              trial.recorded);
  };
}

}  // namespace catchsim
