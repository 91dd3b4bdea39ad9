// catchsim explain: why one trial came to its outcome, re-simulated with the explanation's observer.

#include "commands.hpp"

#include "catchsim/experiments/explain.hpp"
#include "catchsim/record/messages.hpp"
#include "catchsim/record/replay_tools.hpp"

#include <ostream>

namespace catchsim::app {
namespace {

class ExplainCommand final : public Command {
 public:
  explicit ExplainCommand(const Context& context) : flags_(context) {}
  const char* name() const override { return "explain"; }
  const char* summary() const override {
    return "Why a trial came to its outcome: every plan with the age of the estimate it was made from and where it "
           "put the catch against where the ball really was, the tracking at the catch, the ball's first contact "
           "with the cup, and one primary cause (no_estimate, no_feasible_plan, estimation_error, tracking_error, "
           "bounce_out, rim_geometry, missed). The trial is run's (--config DIR --index I --planner P for a "
           "campaign's), or a replay file's, re-simulated.";
  }
  void define(Options& o) override {
    o.positional("REPLAY", target_, "a replay file (.mcap), re-simulated; without it, the trial run's flags give");
    flags_.define(o);
    o.flag("--json", json_, "print the explanation as one JSON object").group("Output");
  }
  int run(const Context& ctx, const Options& o) override {
    if (!target_.empty()) return explain_replay(ctx, o);
    const RunFlags::Resolved r = flags_.resolve(o);
    ExplainObserver observer(r.setup.model, r.setup.description, r.trial);
    if (r.flight) run_trial(r.setup.model, r.setup.description, r.trial, *r.flight, &observer);
    else run_trial(r.setup.model, r.setup.description, r.trial, r.ball_throw, &observer);
    print(ctx, observer.explanation());
    return 0;
  }

 private:
  int explain_replay(const Context& ctx, const Options& o) {
    for (const char* flag : {"--config", "--index", "--planner", "--throw", "--recorded", "--profile"})
      if (o.given(flag))
        throw InputError(std::string("explain: ") + flag + " with a replay file, which holds its own trial");
    const replay::Replay r = replay::read(target_);
    const ReplayInputs in = replay_inputs(r, ctx.assets + "/robot");
    ExplainObserver observer(in.model, in.description, in.config);
    const TrialResult result = in.recorded ? run_trial(in.model, in.description, in.config, *in.recorded, &observer)
                                           : run_trial(in.model, in.description, in.config, in.ball_throw, &observer);
    const std::optional<TrialSummary> recorded = recorded_outcome(r);
    if (recorded && recorded->outcome != result.outcome)
      ctx.err << "catchsim: note: " << target_ << " recorded " << to_string(recorded->outcome)
              << "; this build re-simulates " << to_string(result.outcome) << " (catchsim replay says where it parts)\n";
    print(ctx, observer.explanation());
    return 0;
  }

  void print(const Context& ctx, const Explanation& e) const {
    if (json_) ctx.out << fields::to_json(e) << "\n";
    else print_explanation(e, ctx.out);
  }

  std::string target_;
  RunFlags flags_;
  bool json_ = false;
};

}  // namespace

std::unique_ptr<Command> explain_command(const Context& context) { return std::make_unique<ExplainCommand>(context); }

}  // namespace catchsim::app
