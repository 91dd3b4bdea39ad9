// Plug-ins that go wrong, by PLUGIN_CASE, for the loader's and the trial's handling of them
// (tests/plugin_test.sh): each must be refused, or contained, with a message that names it.
// 1: planners that fail in a trial; 3: registration throws; 4: a name taken; 5: another ABI.
#include <catchsim/planners/plugin.hpp>

#include <limits>
#include <stdexcept>

namespace {

struct NoParams {
  void fields(catchsim::fields::Archive&) {}
};

/// Plans as DS does, then spoils the answer: Throw's solve throws, Nan's answers t_f = NaN.
template <bool Throw>
class Spoiled final : public catchsim::Planner {
 public:
  Spoiled(const catchsim::RobotModel& model, const NoParams&) : ds_(catchsim::make_planner("ds", model)) {}
  std::string name() const override { return Throw ? "throws" : "nan"; }

 protected:
  catchsim::PlanResult solve(const catchsim::CatchProblem& problem) override {
    catchsim::PlanResult r = ds_->plan(problem);
    if (Throw) throw std::runtime_error("the plug-in's own failure");
    r.t_f = std::numeric_limits<double>::quiet_NaN();
    return r;
  }

 private:
  std::unique_ptr<catchsim::Planner> ds_;
};

[[maybe_unused]] void add_kinds([[maybe_unused]] catchsim::PluginHost& host) {
#if PLUGIN_CASE == 3
  throw std::runtime_error("cannot register today");
#elif PLUGIN_CASE == 4
  host.add_planner(catchsim::planner_kind<NoParams, Spoiled<true>>("ds", "a second ds"));
#else
  host.add_planner(catchsim::planner_kind<NoParams, Spoiled<true>>("throws", "DS that throws"));
  host.add_planner(catchsim::planner_kind<NoParams, Spoiled<false>>("nan", "DS that answers t_f = NaN"));
#endif
}

}  // namespace

#if PLUGIN_CASE == 5
// Built for another interface: the entry point's answer says so.
extern "C" __attribute__((visibility("default"))) const catchsim::PluginInfo* catchsim_plugin_v1() {
  static const catchsim::PluginInfo info{catchsim::kPluginAbi + 98, CATCHSIM_VERSION_STRING, CATCHSIM_PLUGIN_COMPILER,
                                         &add_kinds};
  return &info;
}
#else
CATCHSIM_PLUGIN(add_kinds)
#endif
