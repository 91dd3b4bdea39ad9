#include "catchsim/experiments/bench_recorded.hpp"

#include "catchsim/sim/synthetic_recording.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <ostream>

namespace catchsim {
namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

/// Outcome by trial index.
std::map<int, Outcome> outcomes(const std::string& dir) {
  std::map<int, Outcome> out;
  for (const TrialRecord& r : read_results(dir + "/results.jsonl")) out[r.index] = r.result.outcome;
  return out;
}

}  // namespace

RecordedBenchReport run_bench_recorded(const RobotModel& model, const RobotDescription& description,
                                       const ThrowDistribution& distribution, const Scenario& scenario,
                                       const std::string& planner, int throws, const std::string& work_dir) {
  if (throws < 1) throw InputError("bench-recorded: --throws must be >= 1, got " + std::to_string(throws));
  namespace fs = std::filesystem;
  RecordedBenchReport r;
  r.throws = throws;
  r.planner = planner;
  CampaignConfig config;
  config.scenario = scenario;
  config.scenario.campaign.throws = throws;
  config.scenario.campaign.planners = {planner};
  config.scenario.campaign.shard_index = 0;
  config.scenario.campaign.shard_count = 1;
  config.scenario.recorded = RecordedSource{};
  config.jobs = 1;
  make_scratch_dir(work_dir, "bench-recorded");

  config.out_dir = (fs::path(work_dir) / "synthetic").string();
  auto t0 = Clock::now();
  r.caught_synthetic = run_campaign(model, description, distribution, config, nullptr).get().planners[0].caught;
  r.synthetic_s = since(t0);

  // What each trial's motion capture saw, throw i from i * spacing, every trial index's own draws.
  const double spacing = config.scenario.trial.max_time + 1.0;
  std::vector<RecordedSample> samples;
  TrialConfig tc = config.scenario.trial;
  tc.seed = config.scenario.campaign.seed;
  for (int i = 0; i < throws; ++i) {
    tc.index = static_cast<std::uint64_t>(i);
    const auto one = synthetic_recording(resolve_throw(distribution, tc.seed, tc.index).release, tc, spacing * i, i);
    samples.insert(samples.end(), one.begin(), one.end());
  }
  r.samples = samples.size();
  if (samples.empty())
    throw InputError("bench-recorded: the motion capture recorded no sample of " + std::to_string(throws) +
                     " throws: its settings (occlusion_after_release " +
                     format_value(tc.mocap.occlusion_after_release) + " s, occlusion_near_cup " +
                     format_value(tc.mocap.occlusion_near_cup) + " m, dropout " + format_value(tc.mocap.dropout) +
                     ") hide every one");
  const std::string csv = (fs::path(work_dir) / "recording.csv").string();
  write_recording_csv(csv, samples);

  t0 = Clock::now();
  resolve_recordings({csv}, config.scenario.recorded);
  const std::vector<RecordedFlight> flights = load_recorded_flights(config.scenario.recorded, nullptr);
  r.read_s = since(t0);
  if (static_cast<int>(flights.size()) != throws)
    throw InputError("bench-recorded: the recording of " + std::to_string(throws) + " throws was cut into " +
                     std::to_string(flights.size()));
  config.out_dir = (fs::path(work_dir) / "recorded").string();
  t0 = Clock::now();
  r.caught_recorded = run_campaign(model, description, flights, config, nullptr).get().planners[0].caught;
  r.recorded_s = since(t0);

  const auto a = outcomes((fs::path(work_dir) / "synthetic").string()), b = outcomes(config.out_dir);
  for (const auto& [i, o] : a) r.same_outcome += b.count(i) && b.at(i) == o;
  return r;
}

void print_bench_recorded(const RecordedBenchReport& r, std::ostream& out) {
  char buf[256];
  const double syn = r.throws / r.synthetic_s, rec = r.throws / (r.read_s + r.recorded_s);
  out << "bench-recorded: " << r.throws << " throws, planner " << r.planner << ", one worker\n";
  std::snprintf(buf, sizeof buf, "  synthetic campaign:  %8.3f s  %7.2f trials/s  caught %d\n", r.synthetic_s, syn,
                r.caught_synthetic);
  out << buf;
  std::snprintf(buf, sizeof buf,
                "  recorded campaign:   %8.3f s  %7.2f trials/s  caught %d  (reading and cutting %zu samples: %.3f s)\n",
                r.read_s + r.recorded_s, rec, r.caught_recorded, r.samples, r.read_s);
  out << buf;
  std::snprintf(buf, sizeof buf, "recorded / synthetic trials per second: %.3f (target >= 0.90); same outcome on %d of %d throws\n",
                rec / syn, r.same_outcome, r.throws);
  out << buf;
}

}  // namespace catchsim
