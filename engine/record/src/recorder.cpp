#include "catchsim/record/recorder.hpp"

#include "catchsim/core/version.hpp"

#include <atomic>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <array>
#include <map>
#include <mutex>
#include <memory>
#include <strings.h>
#include <string_view>

#include "catchsim/planners/planner.hpp"
#include "catchsim/record/messages.hpp"
#include "catchsim/replays/base64.hpp"
#include "catchsim/robot/kinematics.hpp"

namespace catchsim {
namespace {

/// JSON text built directly: the per-step channels are written hundreds of times per trial, and
/// building nlohmann trees for them cost more than the trial's planning. Exact numbers are the
/// shortest text that reads back to the same double (std::to_chars); rounded ones (a channel's
/// decimal places, std::round) are written as the decimal they are, which reads back to the same
/// double as to_chars of the rounded value would, in about half the time.
enum Places : int { kExact = -1, kTenthMm = 4, kMicro = 6, kNano = 9 };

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

// The plot channels keep kNano (ball, estimate) or kMicro (the joints, 100 messages a second):
// the exact values are in /catchsim/state. Observations and plans are
// written exactly. The 3D channels are for eyes: a micrometre (kMicro) is plenty, a tenth of a
// millimetre for the observation trail every scene repeats, and short numbers keep files small.

void vec(Json& j, const char* k, const double* v, int n, int places) {
  j.key(k);
  j.open('[');
  for (int i = 0; i < n; ++i) j.num(v[i], places);
  j.close(']');
}
void vec3(Json& j, const char* k, const Eigen::Vector3d& v, int places = kNano) { vec(j, k, v.data(), 3, places); }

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

Rgba rgba_of(const Eigen::Vector4d& c) { return {c[0], c[1], c[2], c[3]}; }

void zero_duration(Json& j, const char* k) {
  j.key(k);
  j.object([&] {
    j.key("sec"), j.integer(0);
    j.key("nsec"), j.integer(0);
  });
}

/// A foxglove.SceneEntity that stays until replaced (lifetime 0), in `frame` (moving with it when
/// `locked`); `fill` writes the primitive lists named in `filled` ("spheres", "lines", ...), and
/// every other list the schema requires is written empty.
template <typename F>
void entity(Json& j, double t, const std::string& frame, bool locked, const std::string& id, const std::string& filled,
            F&& fill) {
  j.object([&] {
    stamp(j, t);
    j.key("frame_id"), j.str(frame);
    j.key("id"), j.str(id);
    zero_duration(j, "lifetime");
    j.key("frame_locked"), j.literal(locked ? "true" : "false");
    j.key("metadata"), j.open('['), j.close(']');
    for (const char* list : {"arrows", "cubes", "spheres", "cylinders", "lines", "triangles", "texts", "models"}) {
      j.key(list);
      j.open('[');
      if (filled.find(list) != std::string::npos) fill(std::string(list));
      j.close(']');
    }
  });
}
template <typename F>
void world_entity(Json& j, double t, const std::string& id, const std::string& filled, F&& fill) {
  entity(j, t, "world", false, id, filled, std::forward<F>(fill));
}
void sphere(Json& j, const Eigen::Vector3d& p, double d, const Rgba& c) {
  j.object([&] {
    pose(j, p);
    size3(j, d);
    color(j, c);
  });
}
void line_strip(Json& j, const std::vector<Eigen::Vector3d>& points, double thickness, const Rgba& c,
                int places = kMicro) {
  j.object([&] {
    j.key("type"), j.integer(0);  // LINE_STRIP
    pose(j, Eigen::Vector3d::Zero());
    j.key("thickness"), j.num(thickness);
    j.key("scale_invariant"), j.literal("false");
    j.key("points");
    j.open('[');
    for (const Eigen::Vector3d& p : points) j.object([&] {
        j.key("x"), j.num(p.x(), places);
        j.key("y"), j.num(p.y(), places);
        j.key("z"), j.num(p.z(), places);
      });
    j.close(']');
    color(j, c);
    j.key("colors"), j.open('['), j.close(']');
    j.key("indices"), j.open('['), j.close(']');
  });
}

const char* media_type(const std::string& path) {
  const std::string ext = std::filesystem::path(path).extension().string();
  auto is = [&](const char* e) { return strcasecmp(ext.c_str(), e) == 0; };
  if (is(".obj")) return "model/obj";
  if (is(".stl")) return "model/stl";
  if (is(".dae")) return "model/vnd.collada+xml";
  if (is(".glb")) return "model/gltf-binary";
  if (is(".gltf")) return "model/gltf+json";
  return "";
}

/// A mesh made in memory (the cup's) as OBJ text, each position once.
std::string obj_text(const Mesh& m) {
  std::string out;
  std::map<std::array<float, 3>, std::size_t> index;
  std::vector<std::size_t> of_vertex;
  for (const Eigen::Vector3f& v : m.vertices) {
    const auto [it, added] = index.try_emplace({v.x(), v.y(), v.z()}, index.size() + 1);
    if (added) out += "v " + format_value(v.x()) + " " + format_value(v.y()) + " " + format_value(v.z()) + "\n";
    of_vertex.push_back(it->second);
  }
  for (std::size_t i = 0; i + 2 < m.indices.size(); i += 3)
    out += "f " + std::to_string(of_vertex[m.indices[i]]) + " " + std::to_string(of_vertex[m.indices[i + 1]]) + " " +
           std::to_string(of_vertex[m.indices[i + 2]]) + "\n";
  return out;
}

/// A visual mesh's media type and its data as base64: a file's, or one made in memory.
std::pair<const char*, std::shared_ptr<const std::string>> mesh_data(const Shape& v) {
  if (v.mesh) return {"model/obj", std::make_shared<const std::string>(replay::base64(obj_text(*v.mesh)))};
  const char* type = media_type(v.mesh_path);
  // Read for each recording: the robot's files are some 50 kB, and a cache that outlived the
  // recorder would serve a file changed since.
  if (*type == '\0') return {type, nullptr};
  return {type, std::make_shared<const std::string>(replay::base64(fields::read_file(v.mesh_path, "visual mesh")))};
}

/// The /robot message: every link's visuals as primitives locked to the link's /tf frame, meshes
/// embedded (ModelPrimitive data) with the URDF's colour.
std::string robot_scene(const RobotDescription& d) {
  std::string text;
  Json j(text);
  j.object([&] {
    j.key("deletions"), j.open('['), j.close(']');
    j.key("entities");
    j.open('[');
    for (const LinkDescription& link : d.links) {
      if (link.visuals.empty()) continue;
      std::string filled;
      for (const Shape& v : link.visuals) {
        if (v.type == ShapeType::Box) filled += " cubes";
        if (v.type == ShapeType::Sphere) filled += " spheres";
        if (v.type == ShapeType::Cylinder) filled += " cylinders";
        // A mesh type no viewer loads (assimp reads more) is left undrawn.
        if (v.type == ShapeType::Mesh && (v.mesh || *media_type(v.mesh_path) != '\0')) filled += " models";
      }
      entity(j, 0.0, link.name, true, "robot/" + link.name, filled, [&](const std::string& list) {
        for (const Shape& v : link.visuals) {
          const Eigen::Vector3d p = v.X_LS.translation();
          const Eigen::Quaterniond q(v.X_LS.rotation());
          if (list == "cubes" && v.type == ShapeType::Box) j.object([&] {
              pose(j, p, q);
              xyz(j, "size", v.box_size);
              color(j, rgba_of(v.rgba));
            });
          if (list == "spheres" && v.type == ShapeType::Sphere) j.object([&] {
              pose(j, p, q);
              size3(j, 2.0 * v.radius);
              color(j, rgba_of(v.rgba));
            });
          if (list == "cylinders" && v.type == ShapeType::Cylinder) j.object([&] {
              pose(j, p, q);
              xyz(j, "size", Eigen::Vector3d(2.0 * v.radius, 2.0 * v.radius, v.length));
              j.key("bottom_scale"), j.num(1.0);
              j.key("top_scale"), j.num(1.0);
              color(j, rgba_of(v.rgba));
            });
          if (list != "models" || v.type != ShapeType::Mesh) continue;
          // Named, not a structured binding: C++17 lambdas cannot capture bindings (clang refuses).
          const auto mesh = mesh_data(v);
          const char* type = mesh.first;
          const std::shared_ptr<const std::string>& data = mesh.second;
          if (data) j.object([&] {
              pose(j, p, q);
              xyz(j, "scale", v.mesh_scale);
              color(j, rgba_of(v.rgba));
              j.key("override_color"), j.literal("true");
              j.key("url"), j.str("");
              j.key("media_type"), j.str(type);
              j.key("data");
              j.sep();
              j.s += '"';
              j.s += *data;
              j.s += '"';
            });
        }
      });
    }
    j.close(']');
  });
  return text;
}

}  // namespace

std::string catchsim_version() { return kVersion; }

replay::State state_of(const StepRecord& s) {
  replay::State state;
  const auto put = [&state](const char* block, const double* v, int n) {
    const replay::StateBlock& b = replay::state_block(block);
    if (b.width != n) throw std::logic_error(std::string("replay state: block ") + block + " is not " + std::to_string(n) + " wide");
    std::copy(v, v + n, state.begin() + b.offset);
  };
  put("t", &s.t, 1);
  put("ball_p", s.ball_p.data(), 3);
  put("ball_v", s.ball_v.data(), 3);
  put("q", s.q.data(), kDof);
  put("qd", s.qd.data(), kDof);
  put("q_ref", s.q_ref.data(), kDof);
  put("qd_ref", s.qd_ref.data(), kDof);
  put("cmd", s.cmd.data(), kDof);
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
      writer_(path,
              replay::Header{replay::kFormatVersion, catchsim_version(), build_fingerprint(), trial_config_json(config),
                             throw_json(ball_throw), recorded != nullptr ? recorded_flight_json(*recorded) : "",
                             config.planner, config.seed, config.index},
              description.urdf, model.text, channel_schemas()) {
  if (description.urdf.empty() || model.text.empty())
    throw InputError(path + ": cannot record: the robot was not loaded from files (no URDF or model text)");
  writer_.json(replay::Topic::Robot, 0.0, robot_scene(with_cup(description, config.cup, config.world.cup_link)));
  cameras_ = config.cameras;
  camera_frames_seen_.assign(cameras_.size(), 0);
}

void ReplayRecorder::observation(const MocapObservation& obs) {
  Json j(text_);
  j.object([&] {
    j.key("t_measured"), j.num(obs.t_measured);
    j.key("t_available"), j.num(obs.t_available);
    vec(j, "p", obs.p_W.data(), 3, kExact);
  });
  writer_.json(replay::Topic::Observation, obs.t_measured, j.s);
  observations_.push_back(obs.p_W);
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
    if (fit != nullptr) {
      prediction_ = *fit;
      prediction_t_ = t;
      have_prediction_ = true;
      j.key("fit");
      j.object([&] {
        vec3(j, "a0", prediction_.a0);
        vec3(j, "a1", prediction_.a1);
        vec3(j, "a2", prediction_.a2);
      });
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
      j.key("t_f"), j.num(p.t_f);
      j.key("t_catch"), j.num(t_active + p.t_f);
      j.key("cost"), j.num(p.cost);
    }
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
  Json j(text_);
  j.object([&] {
    j.key("t"), j.num(s.t);
    j.key("joints");
    j.open('[');
    for (int k = 0; k < kDof; ++k) j.object([&] {
        j.key("name"), j.str(model_.joints[static_cast<std::size_t>(k)].name);
        j.key("q"), j.num(s.q[k], kMicro);
        j.key("qd"), j.num(s.qd[k], kMicro);
        j.key("q_ref"), j.num(s.q_ref[k], kMicro);
        j.key("qd_ref"), j.num(s.qd_ref[k], kMicro);
        j.key("error"), j.num(s.q[k] - s.q_ref[k], kMicro);
      });
    j.close(']');
  });
  writer_.json(replay::Topic::Joints, s.t, j.s);
  if (step % kPlotEvery != 0) return;
  Json ball(text_);
  ball.object([&] {
    ball.key("t"), ball.num(s.t);
    vec3(ball, "p", s.ball_p);
    vec3(ball, "v", s.ball_v);
  });
  writer_.json(replay::Topic::Ball, s.t, ball.s);
  if (step % kSceneEvery == 0) scene(s, world);
}

void ReplayRecorder::scene(const StepRecord& s, const World& world) {
  // /tf: each link in its parent link (the URDF's tree), its root under "world".
  Json tf(text_);
  tf.object([&] {
    tf.key("transforms");
    tf.open('[');
    auto transform = [&](const std::string& parent, const std::string& child, const Eigen::Isometry3d& T) {
      tf.object([&] {
        stamp(tf, s.t);
        tf.key("parent_frame_id"), tf.str(parent);
        tf.key("child_frame_id"), tf.str(child);
        xyz(tf, "translation", T.translation());
        quat(tf, "rotation", Eigen::Quaterniond(T.rotation()));
      });
    };
    std::vector<Eigen::Isometry3d>& frames = frames_;
    frames.resize(description_.links.size());
    for (std::size_t i = 0; i < description_.links.size(); ++i) {
      frames[i] = world.link_frame(static_cast<int>(i));
      const LinkDescription& link = description_.links[i];
      if (link.parent_joint < 0) {
        if (link.name != kWorldFrame) transform(kWorldFrame, link.name, frames[i]);
        continue;
      }
      const auto parent = static_cast<std::size_t>(description_.joints[static_cast<std::size_t>(link.parent_joint)].parent_link);
      transform(description_.links[parent].name, link.name, frames[parent].inverse() * frames[i]);
    }
    tf.close(']');
  });
  writer_.json(replay::Topic::FrameTransforms, s.t, tf.s);

  // /scene: every entity in every message, so that the last message before a seek shows it all.
  Json sc(text_);
  sc.object([&] {
    sc.key("deletions"), sc.open('['), sc.close(']');
    sc.key("entities");
    sc.open('[');
    world_entity(sc, s.t, "ball", "spheres", [&](const std::string&) {
      sphere(sc, s.ball_p, 2.0 * ball_radius_, {0.8, 0.9, 0.1, 1.0});
    });
    // The observations so far as a trail, and the ones since the last scene as dots.
    if (!observations_.empty()) {
      world_entity(sc, s.t, "observations", "lines spheres", [&](const std::string& list) {
        if (list == "lines") {
          line_strip(sc, observations_, 0.006, {0.9, 0.2, 0.2, 0.8}, kTenthMm);
          return;
        }
        for (std::size_t k = new_observations_from_; k < observations_.size(); ++k)
          sphere(sc, observations_[k], 0.015, {0.9, 0.2, 0.2, 0.9});
      });
    }
    new_observations_from_ = observations_.size();
    if (have_prediction_) {
      std::vector<Eigen::Vector3d> path;
      for (int k = 0; k <= 20; ++k) path.push_back(prediction_.position(s.t - prediction_t_ + 0.05 * k));
      world_entity(sc, s.t, "prediction", "lines",
                   [&](const std::string&) { line_strip(sc, path, 0.01, {0.2, 0.8, 0.3, 1.0}); });
    }
    if (have_catch_point_)
      world_entity(sc, s.t, "catch_point", "spheres",
                   [&](const std::string&) { sphere(sc, catch_point_, 0.04, {1.0, 0.1, 0.6, 0.7}); });
    sc.close(']');
  });
  writer_.json(replay::Topic::SceneUpdate, s.t, sc.s);
}

void ReplayRecorder::contact(const BallImpact& impact) {
  ContactMessage m;
  m.t = impact.t;
  m.link = impact.link < 0 ? "floor" : description_.links[static_cast<std::size_t>(impact.link)].name;
  m.surface = impact.surface;
  m.speed = impact.speed;
  m.impulse = impact.impulse;
  m.restitution = impact.restitution;
  m.p = impact.point;
  writer_.json(replay::Topic::Contacts, impact.t, fields::to_json(m));
}

void ReplayRecorder::record_camera_frames(int every, std::uint64_t budget_bytes) {
  if (every < 0) throw InputError("camera frames: every " + std::to_string(every) + "-th frame: must be 0 (none) or more");
  frames_every_ = every;
  frames_budget_ = budget_bytes;
}

namespace {

void rgba(Json& j, const char* k, double r, double g, double b, double a) {
  j.key(k);
  j.object([&] {
    j.key("r"), j.num(r, kMicro);
    j.key("g"), j.num(g, kMicro);
    j.key("b"), j.num(b, kMicro);
    j.key("a"), j.num(a, kMicro);
  });
}

void raw_image(Json& j, double t, const std::string& frame_id, int width, int height, const char* encoding,
               int bytes_per_pixel, const std::string& data) {
  j.object([&] {
    stamp(j, t);
    j.key("frame_id"), j.str(frame_id);
    j.key("width"), j.integer(width);
    j.key("height"), j.integer(height);
    j.key("encoding"), j.str(encoding);
    j.key("step"), j.integer(static_cast<long long>(width) * bytes_per_pixel);
    j.key("data"), j.str(replay::base64(data));
  });
}

void point2(Json& j, const char* k, double x, double y) {
  j.key(k);
  j.object([&] {
    j.key("x"), j.num(x, kMicro);
    j.key("y"), j.num(y, kMicro);
  });
}

/// foxglove.CameraCalibration of a pinhole without distortion; P = [K | 0] for a camera that is
/// its own rectified one.
void calibration(Json& j, double t, const std::string& frame_id, const CameraParams& c) {
  j.object([&] {
    stamp(j, t);
    j.key("frame_id"), j.str(frame_id);
    j.key("width"), j.integer(c.width);
    j.key("height"), j.integer(c.height);
    j.key("distortion_model"), j.str("plumb_bob");
    const double d[] = {0, 0, 0, 0, 0}, kk[] = {c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1},
                 r[] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, pp[] = {c.fx, 0, c.cx, 0, 0, c.fy, c.cy, 0, 0, 0, 1, 0};
    vec(j, "D", d, 5, kExact);
    vec(j, "K", kk, 9, kExact);
    vec(j, "R", r, 9, kExact);
    vec(j, "P", pp, 12, kExact);
  });
}

/// foxglove.ImageAnnotations of a frame: the detected blob's circle and a label, or nothing.
void detections(Json& j, double t, const BallDetection* d) {
  j.object([&] {
    stamp(j, t);
    j.key("circles");
    j.open('[');
    if (d != nullptr) {
      j.object([&] {
        stamp(j, t);
        point2(j, "position", d->centroid.x(), d->centroid.y());
        j.key("diameter"), j.num(2.0 * std::sqrt(d->pixels / kPi), kMicro);
        j.key("thickness"), j.num(2.0, kMicro);
        rgba(j, "fill_color", 0, 0, 0, 0);
        rgba(j, "outline_color", 0.0, 0.8, 0.25, 1.0);
      });
    }
    j.close(']');
    j.key("points");
    j.open('[');
    j.close(']');
    j.key("texts");
    j.open('[');
    if (d != nullptr) {
      j.object([&] {
        stamp(j, t);
        point2(j, "position", d->centroid.x() + 8.0, d->centroid.y() - 8.0);
        char label[96];
        std::snprintf(label, sizeof label, "%.2f m, sigma %.1f cm, confidence %.2f", d->p_C.z(), 1e2 * d->sigma,
                      d->confidence);
        j.key("text"), j.str(label);
        j.key("font_size"), j.num(12.0, kMicro);
        rgba(j, "text_color", 0.0, 0.8, 0.25, 1.0);
        rgba(j, "background_color", 0, 0, 0, 0.5);
      });
    }
    j.close(']');
  });
}

/// Depth in millimetres in 16 bits, little-endian, 0 invalid: the RealSense's own depth format.
std::string depth_mm(const CameraFrame& frame) {
  std::string mm(2 * frame.depth.size(), '\0');
  for (std::size_t i = 0; i < frame.depth.size(); ++i) {
    const auto v = static_cast<std::uint16_t>(std::clamp(std::lround(1e3 * frame.depth[i]), 0L, 65535L));
    mm[2 * i] = static_cast<char>(v & 0xff);
    mm[2 * i + 1] = static_cast<char>(v >> 8);
  }
  return mm;
}

}  // namespace

void ReplayRecorder::camera_frame(std::size_t k, double t, const Eigen::Isometry3d& /*X_WC*/, const CameraFrame& frame,
                                  const BallDetection* detection, const World& /*world*/) {
  if (frames_every_ == 0 || k >= cameras_.size()) return;
  const std::string frame_id = "camera" + std::to_string(k);
  long& seen = camera_frames_seen_[k];
  if (seen == 0) {
    Json j(text_);
    calibration(j, t, frame_id, cameras_[k]);
    writer_.camera(k, replay::CameraTopic::Calibration, t, j.s);
  }
  {
    Json j(text_);
    detections(j, t, detection);
    writer_.camera(k, replay::CameraTopic::Detections, t, j.s);
  }
  if (seen++ % frames_every_ != 0) return;
  const std::size_t pixels = static_cast<std::size_t>(frame.width) * static_cast<std::size_t>(frame.height);
  const std::uint64_t bytes = (frame.depth.empty() ? 3 : 5) * pixels * 4 / 3;  // base64's payload
  if (frames_bytes_ + bytes > frames_budget_) {
    ++frames_over_budget_;
    return;
  }
  frames_bytes_ += bytes;
  ++frames_written_;
  Json image(text_);
  raw_image(image, t, frame_id, frame.width, frame.height, "rgb8", 3,
            std::string(reinterpret_cast<const char*>(frame.rgb.data()), frame.rgb.size()));
  writer_.camera(k, replay::CameraTopic::Image, t, image.s);
  if (frame.depth.empty()) return;
  Json depth(text_);
  raw_image(depth, t, frame_id, frame.width, frame.height, "16UC1", 2, depth_mm(frame));
  writer_.camera(k, replay::CameraTopic::Depth, t, depth.s);
}

void ReplayRecorder::finish(const TrialResult& r) {
  writer_.json(replay::Topic::Outcome, r.end_time, fields::to_json(static_cast<const TrialSummary&>(r)));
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
/// The replay bytes a campaign run has kept, against its budget (shared by its recorders).
struct ReplayBudget {
  std::uint64_t limit = 0;
  std::atomic<std::uint64_t> kept{0};
};

class CampaignRecorder final : public ReplayRecorder {
 public:
  CampaignRecorder(const std::string& path, bool keep_caught, std::shared_ptr<ReplayBudget> budget,
                   const RobotModel& model, const RobotDescription& description, const TrialConfig& config,
                   const Throw& ball_throw, const RecordedFlight* recorded)
      : ReplayRecorder(path, model, description, config, ball_throw, recorded), path_(path), keep_caught_(keep_caught),
        budget_(std::move(budget)) {}
  void finish(const TrialResult& result) override {
    ReplayRecorder::finish(result);
    std::error_code ec;
    if (!keep_caught_ && result.outcome == Outcome::Caught) {
      std::filesystem::remove(path_, ec);
      return;
    }
    // A file that would take the run past its budget is not kept (the report reruns its trial).
    const std::uint64_t size = std::filesystem::file_size(path_, ec);
    if (ec) return;
    if (budget_->kept.fetch_add(size) + size > budget_->limit) {
      budget_->kept.fetch_sub(size);
      std::filesystem::remove(path_, ec);
    }
  }

 private:
  std::string path_;
  bool keep_caught_;
  std::shared_ptr<ReplayBudget> budget_;
};

}  // namespace

ObserverFactory campaign_recorders(RecordMode mode, const std::string& out_dir, const RobotModel& model,
                                   const RobotDescription& description, std::uint64_t budget_bytes) {
  if (mode == RecordMode::None) return {};
  auto made_dir = std::make_shared<std::once_flag>();
  auto budget = std::make_shared<ReplayBudget>();
  budget->limit = budget_bytes;
  return [mode, out_dir, made_dir, budget, &model, &description](const CampaignTrial& trial) -> std::unique_ptr<TrialObserver> {
    const std::filesystem::path dir = std::filesystem::path(out_dir) / "replays";
    std::call_once(*made_dir, [&] {
      std::error_code ec;
      std::filesystem::create_directories(dir, ec);
      if (ec) throw_file_error(dir.string() + ": cannot create the replay directory", ec.value());
    });
    return std::make_unique<CampaignRecorder>(replay_path(out_dir, trial.index, trial.planner), mode == RecordMode::All,
                                              budget, model, description, trial.config, trial.ball_throw.release,
                                              trial.recorded);
  };
}

}  // namespace catchsim
