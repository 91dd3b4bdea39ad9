// A catchsim plug-in: a planner and a controller of one's own, usable wherever a spec is
// (catchsim campaign --plugin libcatch_plugin.so --planner wrapped --controller scaled_pd:scale=0.9).
//   wrapped         plans with another planner (inner=, default "ds") and says so in its name: with
//                   the default it is DS, bit for bit, as the consumer test checks.
//   scaled_pd       PD with the trial's gains, its commands scaled by `scale` (1: PD itself).
#include <catchsim/planners/plugin.hpp>

#include <memory>
#include <string>

namespace {

struct WrappedParams {
  std::string inner = "ds";
  void fields(catchsim::fields::Archive& a) { a.text("inner", inner); }
};

class WrappedPlanner final : public catchsim::Planner {
 public:
  WrappedPlanner(const catchsim::RobotModel& model, const WrappedParams& p)
      : inner_(catchsim::make_planner(p.inner, model)) {}
  std::string name() const override { return "wrapped(" + inner_->name() + ")"; }

 protected:
  catchsim::PlanResult solve(const catchsim::CatchProblem& problem) override { return inner_->plan(problem); }

 private:
  std::unique_ptr<catchsim::Planner> inner_;
};

struct ScaledParams {
  double scale = 1.0;
  void fields(catchsim::fields::Archive& a) { a.number("scale", scale, catchsim::fields::closed(0.0, 2.0)); }
};

class ScaledPd final : public catchsim::Controller {
 public:
  ScaledPd(const catchsim::ControllerSetting& s, const ScaledParams& p) : pd_(s.model, s.gains), scale_(p.scale) {}
  std::string name() const override { return "scaled_pd"; }
  catchsim::JointVector command(const catchsim::ControlInput& in) override {
    return scale_ == 1.0 ? pd_.command(in) : catchsim::JointVector(scale_ * pd_.command(in));
  }

 private:
  catchsim::PdController pd_;
  double scale_;
};

void add_kinds(catchsim::PluginHost& host) {
  host.add_planner(catchsim::planner_kind<WrappedParams, WrappedPlanner>("wrapped", "another planner, named as wrapped"));
  host.add_controller(catchsim::controller_kind<ScaledParams, ScaledPd>("scaled_pd", "PD, its commands scaled"));
}

}  // namespace

CATCHSIM_PLUGIN(add_kinds)
