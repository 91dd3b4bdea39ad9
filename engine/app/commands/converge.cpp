// catchsim converge: does a campaign's every outcome survive a finer physics step?

#include "commands.hpp"

#include "catchsim/throws/limits.hpp"

#include "../recording_flags.hpp"
#include "../scenario_flags.hpp"

#include "catchsim/experiments/campaign.hpp"
#include "catchsim/throws/stats.hpp"
#include "catchsim/viz/camera_render.hpp"
#include "catchsim/planners/planner.hpp"
#include "catchsim/planners/registry.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <map>
#include <ostream>

namespace catchsim::app {
namespace {

struct ConvergeOptions {
  int throws = 100;
  std::vector<std::string> planners;
  int refine = 4;
  double min_agreement = 0.99;
  bool rates = false;
  int jobs = 0;
  std::string out = "convergence";
  bool resume = false;
  std::string progress = "auto";
  std::vector<std::string> recorded;
};

/// One planner's trials compared between the two steps.
struct Agreement {
  int trials = 0, agree = 0, caught_coarse = 0, caught_fine = 0;
  std::vector<std::string> differing;  ///< "index: coarse -> fine"
};

std::string pct(double fraction) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f %%", 100.0 * fraction);
  return buf;
}

std::string step_text(const WorldParams& w) {
  return format_value(1e3 * w.contact.physics_dt) + " ms (" + format_value(1e3 * w.contact.finest_physics_dt) +
         " ms near the robot, " + format_value(1e3 * w.contact.penetration_budget) + " mm a step)";
}

class ConvergeCommand final : public Command {
 public:
  explicit ConvergeCommand(const Context& context) : flags_(context) {}
  const char* name() const override { return "converge"; }
  const char* summary() const override {
    return "The convergence check: the same campaign at the scenario's physics step and at one --refine times finer "
           "(OUT/coarse, OUT/fine), and how many trials end the same way. Exit 1 when a planner's agreement is "
           "below --min-agreement, or with --rates when the 95 % interval of the difference between a planner's "
           "success rates at the two steps does not hold 0.";
  }
  void define(Options& o) override {
    o.option("--throws", opt_.throws, "throws: trial indices 0..N-1").group("Throws");
    o.option("--planner", opt_.planners, "planner spec, repeat for several").shown_default("ds and sqp").group("Planning");
    flags_.define(o, ScenarioFlags::kSimulation | ScenarioFlags::kDistribution | ScenarioFlags::kThrowsFile);
    o.option("--recorded", opt_.recorded, "recorded throws instead of the distribution: a recording (CSV or ROS 2 "
                                          "bag) or a directory of them, repeat for several")
        .group("Throws");
    recording_.define(o);
    o.option("--refine", opt_.refine, "how many times finer every physics step (and the penetration budget) is")
        .range(2, 16)
        .group("Convergence");
    o.option("--min-agreement", opt_.min_agreement, "the share of trials that must end the same way")
        .range(0.0, 1.0)
        .group("Convergence");
    o.flag("--rates", opt_.rates,
           "judge the success rates, not the trials: the 95 % interval of the difference between each planner's rates "
           "at the two steps (Newcombe's) must hold 0 (where bounces make single trials chaotic, the rate is the "
           "result); agreement is reported")
        .excludes("--min-agreement")
        .group("Convergence");
    o.option("--jobs", opt_.jobs, "worker threads (0 = all cores); results do not depend on it")
        .range(0, kMaxJobs).group("Running");
    o.option("--out", opt_.out, "output directory").group("Running");
    o.flag("--resume", opt_.resume, "continue both campaigns in --out").group("Running");
    define_progress(o, opt_.progress);
    o.footer(planner_spec_help() + controller_spec_help());
  }
  int run(const Context& ctx, const Options& o) override {
    ScenarioFlags::Setup setup = flags_.resolve(o);
    CampaignSettings& c = setup.scenario.campaign;
    if (o.given("--throws")) c.throws = opt_.throws;
    if (!opt_.planners.empty()) c.planners = opt_.planners;
    const std::vector<RecordedFlight> flights =
        recording_.campaign_flights(o, opt_.recorded, setup.scenario, "converge", ctx.err);
    const std::vector<ResolvedThrow> listed =
        campaign_listed_throws(flags_, setup, o.given("--throws"), !opt_.recorded.empty());
    const ThrowDistribution distribution = flags_.distribution(setup);
    flags_.hash_inputs(setup);

    CampaignConfig coarse;
    coarse.scenario = setup.scenario;
    coarse.jobs = checked_jobs(ctx, opt_.jobs);
    coarse.resume = opt_.resume;
    coarse.notes = &ctx.err;
    coarse.out_dir = opt_.out + "/coarse";
    coarse.cameras = [&setup](const TrialConfig& tc) { return thread_world_cameras(setup.description, tc); };
    std::ostream* progress = progress_stream(ctx, opt_.progress, coarse.progress_style);
    CampaignConfig fine = coarse;
    fine.out_dir = opt_.out + "/fine";
    fine.scenario.trial.world.contact = coarse.scenario.trial.world.contact.refined(opt_.refine);
    fine.scenario.trial.validate();
    for (const CampaignConfig* run : {&coarse, &fine}) {
      if (!flights.empty()) run_campaign(setup.model, setup.description, flights, *run, progress).get();
      else if (!listed.empty()) run_campaign(setup.model, setup.description, listed, *run, progress).get();
      else run_campaign(setup.model, setup.description, distribution, *run, progress).get();
    }
    return report(ctx, coarse, fine);
  }

 private:
  int report(const Context& ctx, const CampaignConfig& coarse, const CampaignConfig& fine) const {
    std::map<std::pair<int, std::string>, Outcome> outcome;
    for (const TrialRecord& r : read_results(coarse.out_dir + "/results.jsonl"))
      outcome[{r.index, r.planner}] = r.result.outcome;
    std::map<std::string, Agreement> by_planner;
    for (const TrialRecord& r : read_results(fine.out_dir + "/results.jsonl")) {
      const auto it = outcome.find({r.index, r.planner});
      if (it == outcome.end()) continue;
      Agreement& a = by_planner[r.planner];
      ++a.trials;
      a.caught_coarse += it->second == Outcome::Caught;
      a.caught_fine += r.result.outcome == Outcome::Caught;
      if (it->second == r.result.outcome)
        ++a.agree;
      else
        a.differing.push_back(std::to_string(r.index) + ": " + to_string(it->second) + " -> " + to_string(r.result.outcome));
    }
    ctx.out << "physics step " << step_text(coarse.scenario.trial.world) << "\nagainst      "
            << step_text(fine.scenario.trial.world) << "\n";
    nlohmann::json doc = {{"coarse", coarse.out_dir}, {"fine", fine.out_dir}, {"refine", opt_.refine},
                          {"criterion", opt_.rates ? "rates" : "agreement"}, {"planners", nlohmann::json::array()}};
    if (!opt_.rates) doc["min_agreement"] = opt_.min_agreement;
    bool holds = true;
    for (const std::string& planner : coarse.scenario.campaign.planners) {
      const Agreement& a = by_planner[planner];
      const Proportion p = wilson_interval(a.agree, a.trials);
      const Proportion rc = wilson_interval(a.caught_coarse, a.trials), rf = wilson_interval(a.caught_fine, a.trials);
      const Proportion diff = difference_interval(a.caught_coarse, a.trials, a.caught_fine, a.trials);
      const bool rates_agree = diff.low <= 0.0 && diff.high >= 0.0;
      const bool ok = a.trials > 0 && (opt_.rates ? rates_agree : p.rate >= opt_.min_agreement);
      holds = holds && ok;
      ctx.out << "  " << planner << ": " << a.agree << "/" << a.trials << " trials end the same ("
              << pct(p.rate) << ", 95 % CI " << pct(p.low) << "-" << pct(p.high)
              << "); caught " << a.caught_coarse << " coarse, " << a.caught_fine << " fine" << (ok ? "" : "  BELOW")
              << "\n";
      if (opt_.rates)
        ctx.out << "    success " << pct(rc.rate) << " (" << pct(rc.low) << "-" << pct(rc.high) << ") coarse, "
                << pct(rf.rate) << " (" << pct(rf.low) << "-" << pct(rf.high) << ") fine; the difference "
                << pct(diff.rate) << " (" << pct(diff.low) << " to " << pct(diff.high) << ")"
                << (rates_agree ? " holds 0" : " does NOT hold 0") << "\n";
      for (const std::string& d : a.differing) ctx.out << "    index " << d << "\n";
      doc["planners"].push_back({{"planner", planner}, {"trials", a.trials}, {"agree", a.agree},
                                 {"agreement", p.rate}, {"ci_low", p.low}, {"ci_high", p.high},
                                 {"caught_coarse", a.caught_coarse}, {"caught_fine", a.caught_fine},
                                 {"rate_coarse", {rc.rate, rc.low, rc.high}}, {"rate_fine", {rf.rate, rf.low, rf.high}},
                                 {"rate_difference", {diff.rate, diff.low, diff.high}}, {"rates_agree", rates_agree},
                                 {"differing", a.differing}});
    }
    doc["holds"] = holds;
    fields::write_file(opt_.out + "/convergence.json", doc.dump(1) + "\n");
    ctx.out << (holds ? "converged" : "NOT converged") << ": "
            << (opt_.rates ? std::string("every planner's rates agree (their difference's 95 % interval holds 0)")
                           : "every planner needs " + pct(opt_.min_agreement))
            << " (" << opt_.out << "/convergence.json)\n";
    return holds ? 0 : 1;
  }

  ConvergeOptions opt_;
  ScenarioFlags flags_;
  RecordingFlags recording_;
};

}  // namespace

std::unique_ptr<Command> converge_command(const Context& context) { return std::make_unique<ConvergeCommand>(context); }

}  // namespace catchsim::app
