#include "catchsim/sim/bench_trial.hpp"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <ostream>

namespace catchsim {

TrialConfig contact_before_pairs(TrialConfig c) {
  using L = LegacyBodies;
  c.world.ball.material.clear();
  c.world.ball.inertia_factor = 0.4;
  c.world.ball.restitution = L::kBallRestitution;
  c.world.ball.friction = L::kBallFriction;
  c.world.floor = product_rule(L::kBallRestitution, L::kBallFriction, L::kFloorRestitution, L::kFloorFriction);
  c.world.links = product_rule(L::kBallRestitution, L::kBallFriction, L::kLinkRestitution, L::kLinkFriction);
  c.cup = CupDescription{};  // the lined cup, the former links.json's
  c.cup.surface = product_rule(L::kBallRestitution, L::kBallFriction, L::kLiningRestitution, L::kLiningFriction);
  ContactParams& contact = c.world.contact;
  contact.step_near_floor = contact.warm_start = contact.shape_tree = contact.merge_fixed_links =
      contact.direct_motors = false;
  contact.penetration_budget = 0.0002;  // the budget and margin before the bottle
  contact.reach_margin = 0.005;
  c.actuation.arm.lag_in_motor = c.actuation.base.lag_in_motor = false;
  return c;
}

std::vector<TrialBenchReport> run_bench_trials(const RobotModel& model, const RobotDescription& description,
                                               const std::vector<TrialConfig>& configs, int trials) {
  if (trials < 1) throw InputError("bench-trial: --trials must be >= 1, got " + std::to_string(trials));
  std::vector<TrialBenchReport> reports(configs.size());
  std::vector<std::vector<long>> steps(configs.size());
  const Throw t = nominal_throw(model);
  for (int i = 0; i < trials; ++i)
    for (std::size_t k = 0; k < configs.size(); ++k) {
      TrialBenchReport& r = reports[k];
      TrialConfig c = configs[k];
      c.index = static_cast<std::uint64_t>(i);
      const TrialResult res = run_trial(model, description, c, t);
      ++r.trials;
      r.caught += res.outcome == Outcome::Caught;
      r.loop.physics += res.timing.physics;
      r.loop.estimation += res.timing.estimation;
      r.loop.planning += res.timing.planning;
      r.loop.control += res.timing.control;
      r.loop.total += res.timing.total;
      r.loop.steps += res.timing.steps;
      r.loop.physics_steps += res.timing.physics_steps;
      steps[k].push_back(res.timing.steps);
    }
  // The floor: a fresh world per trial stepping as often, with the ball in flight and motors idle.
  for (int i = 0; i < trials; ++i)
    for (std::size_t k = 0; k < configs.size(); ++k) {
      const TrialConfig& c = configs[k];
      const auto start = std::chrono::steady_clock::now();
      World world(with_cup(description, c.cup, c.world.cup_link), model, c.world);
      world.set_ball_state(t.p, t.v);
      world.command_velocities(JointVector::Zero());
      for (long n = 0; n < steps[k][static_cast<std::size_t>(i)]; ++n) world.step();
      reports[k].physics_only += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    }
  for (std::size_t k = 0; k < configs.size(); ++k)
    reports[k].simulated = static_cast<double>(reports[k].loop.steps) * configs[k].world.dt;
  return reports;
}

void print_bench_trial(const TrialBenchReport& r, const TrialBenchReport* before, const TrialConfig& c,
                       std::ostream& out) {
  char buf[200];
  const double per_step = 1e6 / static_cast<double>(r.loop.steps);
  out << "bench-trial: " << r.trials << " nominal throws, planner " << c.planner << ", one thread; caught "
      << r.caught << "/" << r.trials << "\n";
  std::snprintf(buf, sizeof buf, "steps: %ld (%.2f s simulated at %.0f Hz); physics steps: %ld (%.2f a step)\n",
                r.loop.steps, r.simulated, 1.0 / c.world.dt, r.loop.physics_steps,
                static_cast<double>(r.loop.physics_steps) / static_cast<double>(r.loop.steps));
  out << buf;
  const std::pair<const char*, double> parts[] = {{"physics", r.loop.physics},
                                                  {"estimation", r.loop.estimation},
                                                  {"planning", r.loop.planning},
                                                  {"control", r.loop.control}};
  for (const auto& [name, s] : parts) {
    std::snprintf(buf, sizeof buf, "  %-11s %8.3f s  %7.2f us/step  %5.1f %%\n", name, s,
                  s * per_step, 100.0 * s / r.loop.total);
    out << buf;
  }
  std::snprintf(buf, sizeof buf, "  %-11s %8.3f s  %7.2f us/step\n", "trial loop", r.loop.total, r.loop.total * per_step);
  out << buf;
  std::snprintf(buf, sizeof buf, "  %-11s %8.3f s  %7.2f us/step  (fresh worlds, same steps, idle motors)\n",
                "bare physics", r.physics_only, r.physics_only * per_step);
  out << buf;
  std::snprintf(buf, sizeof buf, "trial / bare physics: %.2fx (target <= 1.5x); real-time factor: %.1fx (target >= 25x)\n",
                r.loop.total / r.physics_only, r.simulated / r.loop.total);
  out << buf;
  if (before == nullptr) return;
  std::snprintf(buf, sizeof buf,
                "the same throws, in turn, with the contact before the pair table (lined cup, product rule): "
                "real-time factor %.1fx, %.2f physics steps a step, caught %d/%d\n",
                before->simulated / before->loop.total,
                static_cast<double>(before->loop.physics_steps) / static_cast<double>(before->loop.steps), before->caught,
                before->trials);
  out << buf;
}

namespace {

nlohmann::json bench_json(const TrialBenchReport& r, const TrialConfig& c) {
  const double steps = static_cast<double>(r.loop.steps);
  return {
      {"trials", r.trials},
      {"planner", c.planner},
      {"caught", r.caught},
      {"steps", r.loop.steps},
      {"physics_steps", r.loop.physics_steps},
      {"simulated_s", r.simulated},
      {"real_time_factor", r.simulated / r.loop.total},
      {"trial_us_per_step", 1e6 * r.loop.total / steps},
      {"physics_us_per_step", 1e6 * r.loop.physics / steps},
      {"physics_us_per_physics_step", 1e6 * r.loop.physics / static_cast<double>(r.loop.physics_steps)},
      {"bare_physics_us_per_step", 1e6 * r.physics_only / steps},
      {"trial_over_physics", r.loop.total / r.physics_only},
      {"breakdown_s",
       {{"physics", r.loop.physics}, {"estimation", r.loop.estimation}, {"planning", r.loop.planning},
        {"control", r.loop.control}, {"total", r.loop.total}}}};
}

}  // namespace

void write_bench_trial_json(const TrialBenchReport& r, const TrialBenchReport* before, const TrialConfig& c,
                            const std::string& path) {
  nlohmann::json j = bench_json(r, c);
  if (before != nullptr) j["before_pairs"] = bench_json(*before, contact_before_pairs(c));
  fields::write_file(path, j.dump(2) + "\n");
}

}  // namespace catchsim
