// catchsim's Python binding (_catchsim): the robot model, FK and IK, the catch problem and the
// planners, on NumPy arrays; engine.cpp adds trials, the commands and replays. The package in python/catchsim wraps it with docstrings and stubs.

#include "arrays.hpp"
#include "engine.hpp"

#include "catchsim/planners/planner.hpp"
#include "catchsim/planners/plugin.hpp"
#include "catchsim/planners/registry.hpp"
#include "catchsim/robot/ik.hpp"
#include "catchsim/robot/kinematics.hpp"
#include "catchsim/robot/robot_model.hpp"

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <chrono>
#include <limits>
#include <map>
#include <optional>
#include <cmath>
#include <memory>
#include <mutex>
#include <string>

namespace py = pybind11;
using namespace catchsim;


using catchsim::python::Array;
using catchsim::python::InArray;
using catchsim::python::Real;
using catchsim::python::rows_of;
using catchsim::python::vector_of;

namespace {

/// A start the caller gives: within the model's joint limits (one outside them, even 1e300, was
/// planned as an ordinary miss).
JointVector start_of(const RobotModel& model, const std::optional<InArray>& q0) {
  if (!q0) return model.q_start;
  const JointVector q = vector_of<kDof>(*q0, "q0");
  for (int i = 0; i < kDof; ++i) {
    const JointLimits& l = model.limits(i);
    if (!(q[i] >= l.q_min && q[i] <= l.q_max))
      throw InputError("q0[" + std::to_string(i) + "] (" + model.joints[static_cast<std::size_t>(i)].name + ") = " +
                       format_value(q[i]) + " is outside the joint's limits [" + format_value(l.q_min) + ", " +
                       format_value(l.q_max) + "]");
  }
  return q;
}

CatchProblem make_problem(const RobotModel& model, const InArray& position, const InArray& velocity,
                          std::optional<InArray> q0, std::optional<InArray> qd0, Real w_arm, Real w_base,
                          Real floor_z) {
  CatchProblem p;
  const Eigen::Vector3d p0 = vector_of<3>(position, "position"), v0 = vector_of<3>(velocity, "velocity");
  check_ball_envelope(p0, v0, "ball");
  p.ball = BallParabola::ballistic(p0, v0);
  p.q0 = start_of(model, q0);
  p.qd0 = qd0 ? JointVector(vector_of<kDof>(*qd0, "qd0")) : JointVector::Zero();
  p.weights.arm = w_arm;
  p.weights.base = w_base;
  p.floor_z = floor_z;
  validate_problem(p);
  return p;
}

struct Plan {
  std::string status;
  bool success = false;
  Eigen::Matrix<double, kDof, 1> q_f = Eigen::Matrix<double, kDof, 1>::Zero();
  double t_f = 0.0, cost = 0.0, compute_ms = 0.0;
  int evaluations = 0, grid_samples = 0;
};

Plan to_plan(const PlanResult& r) {
  Plan p;
  p.status = to_string(r.status);
  p.success = r.status == PlanStatus::Success;
  p.q_f = r.q_f;
  p.t_f = r.t_f;
  p.cost = r.cost;
  p.compute_ms = r.stats.compute_ms;
  p.evaluations = r.stats.evaluations;
  p.grid_samples = r.stats.grid_samples;
  return p;
}

/// A planner written in Python: a callable, or an object with a plan method, taking the
/// CatchProblem and returning a Plan, a (q_f, t_f) pair or None (no catch). Each call takes the
/// GIL, so a campaign's workers plan one at a time while the physics runs in parallel.
class PythonPlanner final : public Planner {
 public:
  PythonPlanner(std::string name, py::object* object) : name_(std::move(name)), object_(object) {}
  std::string name() const override { return name_; }

 protected:
  PlanResult solve(const CatchProblem& problem) override {
    py::gil_scoped_acquire gil;
    PlanResult r;
    try {
      const py::object planner = *object_;
      const py::object answer = py::hasattr(planner, "plan") ? planner.attr("plan")(problem) : planner(problem);
      if (answer.is_none()) return r;
      if (py::isinstance<Plan>(answer)) {
        const Plan& p = answer.cast<const Plan&>();
        r.status = p.success ? PlanStatus::Success : PlanStatus::NoSolution;
        r.q_f = p.q_f;
        r.t_f = p.t_f;
        r.cost = std::isfinite(p.cost) ? p.cost : catch_cost(problem, r.q_f);
        return r;
      }
      if (!py::isinstance<py::tuple>(answer) || py::len(answer) != 2)
        throw PluginError("python planner " + name_ + ": returned something that is not a Plan, (q_f, t_f) or None: " +
                          "a " + py::str(answer.get_type().attr("__name__")).cast<std::string>());
      const py::tuple pair = answer.cast<py::tuple>();
      r.q_f = vector_of<kDof>(pair[0].cast<InArray>(), "q_f");
      r.t_f = pair[1].cast<double>();
      r.status = PlanStatus::Success;
      r.cost = catch_cost(problem, r.q_f);
    } catch (py::error_already_set& e) {
      throw PluginError("python planner " + name_ + ": " + e.what());
    } catch (const py::cast_error& e) {
      throw PluginError("python planner " + name_ + ": returned something that is not a Plan, (q_f, t_f) or None (" +
                        e.what() + ")");
    } catch (const InputError& e) {
      throw PluginError("python planner " + name_ + ": " + e.what());
    }
    const std::string problem_with = plan_result_problem(r);
    if (!problem_with.empty()) throw PluginError("python planner " + name_ + ": " + problem_with);
    return r;
  }

 private:
  std::string name_;
  py::object* object_;
};

/// The Python planners by name: each name registered once as a kind, whose planners call the
/// object given last under it (so a second call with the same name, a resumed campaign's, replaces
/// it). The objects live as long as the process: a kind is never removed.
void register_python_planner(const std::string& name, const py::object& object) {
  static std::mutex mutex;
  static auto* objects = new std::map<std::string, py::object*>();
  const std::lock_guard<std::mutex> lock(mutex);
  auto it = objects->find(name);
  if (it != objects->end()) {
    *it->second = object;
    return;
  }
  auto* held = new py::object(object);
  PlannerKind kind;
  kind.info = {name, "a Python planner", [] { return fields::Flat{}; }, "python"};
  kind.make = [name, held](const RobotModel&, const ParamReader&) -> std::unique_ptr<Planner> {
    return std::make_unique<PythonPlanner>(name, held);
  };
  register_planner(std::move(kind));
  objects->emplace(name, held);
}

/// One planner per spec and model, kept across calls so that a plan allocates nothing. A planner
/// keeps scratch state, and its calls run without the GIL: one Python thread plans with it at a
/// time (the others wait on its lock, taken after the GIL is released); two Planners plan in
/// parallel.
class PlannerHandle {
 public:
  PlannerHandle(const RobotModel& model, const std::string& spec) : model_(model), planner_(make_planner(spec, model)) {}
  std::string name() const { return planner_->name(); }
  Plan plan(const CatchProblem& p) {
    const std::lock_guard<std::mutex> lock(busy_);
    return to_plan(planner_->plan(p));
  }

  py::dict plan_batch(const InArray& states, std::optional<InArray> q0) {
    const std::size_t n = rows_of(states, 6, "states");
    if (states.ndim() != 2) throw InputError("states: expected shape (N, 6)");
    const JointVector start = start_of(model_, q0);
    py::array_t<bool> success(static_cast<py::ssize_t>(n));
    Array t_f(static_cast<py::ssize_t>(n)), cost(static_cast<py::ssize_t>(n)), ms(static_cast<py::ssize_t>(n));
    Array q_f({static_cast<py::ssize_t>(n), static_cast<py::ssize_t>(kDof)});
    const double* in = states.data();
    for (std::size_t i = 0; i < 6 * n; ++i)
      if (!std::isfinite(in[i]))
        throw InputError("states[" + std::to_string(i / 6) + ", " + std::to_string(i % 6) + "] must be finite, got " +
                         format_value(in[i]));
    for (std::size_t i = 0; i < n; ++i) {
      const double* x = in + 6 * i;
      check_ball_envelope({x[0], x[1], x[2]}, {x[3], x[4], x[5]}, "states[" + std::to_string(i) + "]");
    }
    bool* s = success.mutable_data();
    double *t = t_f.mutable_data(), *c = cost.mutable_data(), *m = ms.mutable_data(), *q = q_f.mutable_data();
    {
      py::gil_scoped_release release;
      const std::lock_guard<std::mutex> lock(busy_);
      CatchProblem p;
      p.q0 = start;
      for (std::size_t i = 0; i < n; ++i) {
        const double* x = in + 6 * i;
        p.ball = BallParabola::ballistic({x[0], x[1], x[2]}, {x[3], x[4], x[5]});
        const PlanResult r = planner_->plan(p);
        s[i] = r.status == PlanStatus::Success;
        t[i] = s[i] ? r.t_f : NAN;
        c[i] = s[i] ? r.cost : NAN;
        m[i] = r.stats.compute_ms;
        for (int j = 0; j < kDof; ++j) q[i * kDof + static_cast<std::size_t>(j)] = s[i] ? r.q_f[j] : NAN;
      }
    }
    py::dict out;
    out["success"] = success;
    out["t_f"] = t_f;
    out["q_f"] = q_f;
    out["cost"] = cost;
    out["compute_ms"] = ms;
    return out;
  }

 private:
  RobotModel model_;
  std::unique_ptr<Planner> planner_;
  std::mutex busy_;
};

/// The catch problem: made from the ball's state, compared and pickled exactly.
void bind_problem(py::module_& m) {
  py::class_<CatchProblem>(m, "CatchProblem")
      .def(py::init(&make_problem), py::arg("model"), py::arg("position"), py::arg("velocity"),
           py::arg("q0") = py::none(), py::arg("qd0") = py::none(), py::arg("weight_arm") = 1.0,
           py::arg("weight_base") = 5.0, py::arg("floor_z") = 0.0)
      .def_property_readonly("q0", [](const CatchProblem& p) { return Eigen::Matrix<double, kDof, 1>(p.q0); })
      .def_property_readonly("qd0", [](const CatchProblem& p) { return Eigen::Matrix<double, kDof, 1>(p.qd0); })
      .def("ball_position", [](const CatchProblem& p, Real t) { return Eigen::Vector3d(p.ball.position(t)); })
      .def("ball_velocity", [](const CatchProblem& p, Real t) { return Eigen::Vector3d(p.ball.velocity(t)); })
      .def("cost", [](const CatchProblem& p, const InArray& q) { return catch_cost(p, vector_of<kDof>(q, "q_f")); })
      .def("__eq__",
           [](const CatchProblem& a, const CatchProblem& b) {
             return a.ball.a0 == b.ball.a0 && a.ball.a1 == b.ball.a1 && a.ball.a2 == b.ball.a2 && a.q0 == b.q0 &&
                    a.qd0 == b.qd0 && a.weights.arm == b.weights.arm && a.weights.base == b.weights.base &&
                    a.floor_z == b.floor_z && a.impact_speed_max == b.impact_speed_max;
           })
      // Pickled whole (a vector environment's workers send it in info), every double exact.
      .def(py::pickle(
          [](const CatchProblem& p) {
            return py::make_tuple(Eigen::Vector3d(p.ball.a0), Eigen::Vector3d(p.ball.a1), Eigen::Vector3d(p.ball.a2),
                                  Eigen::Matrix<double, kDof, 1>(p.q0), Eigen::Matrix<double, kDof, 1>(p.qd0),
                                  p.weights.arm, p.weights.base, p.floor_z, p.impact_speed_max);
          },
          [](const py::tuple& t) {
            if (t.size() != 9) throw InputError("CatchProblem: a pickled state of 9 items expected");
            CatchProblem p;
            p.ball.a0 = vector_of<3>(t[0].cast<InArray>(), "a0");
            p.ball.a1 = vector_of<3>(t[1].cast<InArray>(), "a1");
            p.ball.a2 = vector_of<3>(t[2].cast<InArray>(), "a2");
            p.q0 = vector_of<kDof>(t[3].cast<InArray>(), "q0");
            p.qd0 = vector_of<kDof>(t[4].cast<InArray>(), "qd0");
            p.weights.arm = t[5].cast<double>();
            p.weights.base = t[6].cast<double>();
            p.floor_z = t[7].cast<double>();
            p.impact_speed_max = t[8].cast<double>();
            return p;
          }));
}

/// forward_kinematics and inverse_kinematics, over arrays.
void bind_kinematics(py::module_& m) {
  m.def("forward_kinematics", [](const RobotModel& model, const InArray& q) {
    const std::size_t n = rows_of(q, kDof, "q");
    Array p({static_cast<py::ssize_t>(n), py::ssize_t{3}}), nrm({static_cast<py::ssize_t>(n), py::ssize_t{3}});
    for (std::size_t i = 0; i < n; ++i) {
      const JointVector qi = Eigen::Map<const JointVector>(q.data() + i * kDof);
      if (!qi.allFinite()) throw InputError("q[" + std::to_string(i) + "] must be finite");
      const EndEffector ee = forward_kinematics(model, qi);
      for (int k = 0; k < 3; ++k) {
        p.mutable_data()[i * 3 + static_cast<std::size_t>(k)] = ee.p_WE[k];
        nrm.mutable_data()[i * 3 + static_cast<std::size_t>(k)] = ee.n_W[k];
      }
    }
    if (q.ndim() == 1) return py::make_tuple(p.reshape({3}), nrm.reshape({3}));
    return py::make_tuple(p, nrm);
  }, py::arg("model"), py::arg("q"));

  m.def("inverse_kinematics", [](const RobotModel& model, const InArray& position, const InArray& normal, Real x_b,
                                 Real y_b, std::optional<Real> q6) {
    IkTarget target{vector_of<3>(position, "position"), vector_of<3>(normal, "normal"), x_b, y_b};
    if (!std::isfinite(x_b) || !std::isfinite(y_b)) throw InputError("base position must be finite");
    const IkSolutions s = q6 ? solve_ik(model, target, *q6) : solve_ik(model, target);
    Array out({static_cast<py::ssize_t>(s.count), static_cast<py::ssize_t>(kArmDof)});
    for (int b = 0; b < s.count; ++b)
      for (int j = 0; j < kArmDof; ++j)
        out.mutable_data()[b * kArmDof + j] = s.q[static_cast<std::size_t>(b)][j];
    return out;
  }, py::arg("model"), py::arg("position"), py::arg("normal"), py::arg("base_x") = 0.0, py::arg("base_y") = 0.0,
     py::arg("q6") = py::none());
}

/// Planner specs, plug-ins and Python planners, and the checks of a catch a planner of one's own needs.
void define_specs_and_checks(py::module_& m) {
  m.def("register_python_planner", &register_python_planner, py::arg("name"), py::arg("planner"));
  m.def(
      "verify_catch",
      [](const RobotModel& model, const CatchProblem& problem, const InArray& q_f, Real t_f) {
        const CatchVerification v = verify_catch(model, problem, vector_of<kDof>(q_f, "q_f"), t_f);
        py::dict d;
        d["ok"] = v.ok;
        d["position_error"] = v.position_error;
        d["normal_error"] = v.normal_error;
        d["failure"] = v.failure;
        return d;
      },
      py::arg("model"), py::arg("problem"), py::arg("q_f"), py::arg("t_f"),
      "An independent check of a catch (q_f at t_f from now): forward kinematics against the predicted ball, "
      "the trapezoids solved anew, every limit. {ok, position_error (m), normal_error (rad), failure}.");
  m.def(
      "check_feasibility",
      [](const RobotModel& model, const CatchProblem& problem, const InArray& q_f, Real t_f) {
        const Feasibility f = check_feasibility(model, problem, vector_of<kDof>(q_f, "q_f"), t_f);
        py::dict d;
        d["ok"] = f.ok();
        d["violation"] = std::string(to_string(f.violation));
        d["joint"] = f.joint;
        return d;
      },
      py::arg("model"), py::arg("problem"), py::arg("q_f"), py::arg("t_f"),
      "Eqn 3's inequalities (Eqns 6 and 7) for a catch configuration: {ok, violation (none, time, position_limit, "
      "ramp, catch_space), joint (-1 when none)}.");
  m.def("planner_spec_help", &planner_spec_help);
  m.def("controller_spec_help", &controller_spec_help);
  m.def("load_plugin", &load_plugin, py::arg("path"),
        "Loads a plug-in (a shared library built with CATCHSIM_PLUGIN): its planners and controllers are then "
        "usable wherever a spec is. Once per file; InputError naming the file when it cannot be loaded.");
  m.def("loaded_plugins", &loaded_plugins);
}

}  // namespace

PYBIND11_MODULE(_catchsim, m) {
  m.doc() = "catchsim's C++ core: the robot model, kinematics and the catch planners";
  py::register_exception<InputError>(m, "InputError", PyExc_ValueError);
  // The machine refused a read or write (a full disk, permissions): Python's own kind for it.
  py::register_exception<IoError>(m, "IoError", PyExc_OSError);
  // A plug-in's planner or controller failed in a trial.
  py::register_exception<PluginError>(m, "PluginError", PyExc_RuntimeError);

  py::class_<RobotModel>(m, "RobotModel")
      .def_property_readonly("q_start", [](const RobotModel& r) { return Eigen::Matrix<double, kDof, 1>(r.q_start); })
      .def_property_readonly("joint_names", [](const RobotModel& r) {
        std::vector<std::string> names;
        for (const auto& j : r.joints) names.push_back(j.name);
        return names;
      })
      .def_property_readonly("limits", [](const RobotModel& r) {
        Eigen::Matrix<double, kDof, 4> l;
        for (int i = 0; i < kDof; ++i) l.row(i) << r.limits(i).q_min, r.limits(i).q_max, r.limits(i).qd_max, r.limits(i).qdd_max;
        return l;
      });
  m.def("load_robot_model", &load_robot_model, py::arg("path"));

  bind_kinematics(m);

  bind_problem(m);

  py::class_<Plan>(m, "Plan")
      .def(py::init([](const InArray& q_f, Real t_f, std::optional<Real> cost) {
             Plan p;
             p.status = "success";
             p.success = true;
             p.q_f = vector_of<kDof>(q_f, "q_f");
             p.t_f = t_f;
             p.cost = cost ? *cost : std::numeric_limits<double>::quiet_NaN();
             return p;
           }),
           py::arg("q_f"), py::arg("t_f"), py::arg("cost") = py::none(),
           "A successful plan of your own: q_f (8,) at t_f s from the planning instant; the cost, when not given, "
           "is the problem's (Eqn 9) for q_f.")
      .def_readonly("status", &Plan::status)
      .def_readonly("success", &Plan::success)
      .def_readonly("q_f", &Plan::q_f)
      .def_readonly("t_f", &Plan::t_f)
      .def_readonly("cost", &Plan::cost)
      .def_readonly("compute_ms", &Plan::compute_ms)
      .def_readonly("evaluations", &Plan::evaluations)
      .def_readonly("grid_samples", &Plan::grid_samples)
      .def("__repr__", [](const Plan& p) {
        return "Plan(status='" + p.status + "', t_f=" + format_value(p.t_f) + ", cost=" + format_value(p.cost) + ")";
      });

  py::class_<PlannerHandle>(m, "Planner")
      .def(py::init<const RobotModel&, const std::string&>(), py::arg("model"), py::arg("spec"))
      .def_property_readonly("name", &PlannerHandle::name)
      .def("plan", &PlannerHandle::plan, py::arg("problem"), py::call_guard<py::gil_scoped_release>())
      .def("plan_batch", &PlannerHandle::plan_batch, py::arg("states"), py::arg("q0") = py::none());

  define_specs_and_checks(m);

  python::register_engine(m);
}
