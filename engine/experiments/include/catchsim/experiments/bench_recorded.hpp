#pragma once
/// `catchsim bench-recorded`: a campaign over recorded throws against the same throws drawn, so
/// that reading, cutting and flying recordings shows what it costs.

#include "catchsim/experiments/campaign.hpp"

#include <iosfwd>
#include <string>

namespace catchsim {

struct RecordedBenchReport {
  int throws = 0;
  std::string planner;
  std::size_t samples = 0;      ///< in the recording written
  double synthetic_s = 0.0;     ///< wall seconds of the synthetic campaign, one worker
  double read_s = 0.0;          ///< reading, hashing and cutting the recording
  double recorded_s = 0.0;      ///< the recorded campaign's trials, one worker
  int caught_synthetic = 0, caught_recorded = 0;
  int same_outcome = 0;         ///< throws whose two trials came to the same outcome
};

/// Draws `throws` throws of `distribution`, runs them as a campaign, writes what the campaign's
/// motion capture saw of them as a CSV recording in work_dir, and runs that as a recorded
/// campaign with the same configuration; both on one worker, into work_dir.
RecordedBenchReport run_bench_recorded(const RobotModel& model, const RobotDescription& description,
                                       const ThrowDistribution& distribution, const Scenario& scenario,
                                       const std::string& planner, int throws, const std::string& work_dir);

void print_bench_recorded(const RecordedBenchReport& report, std::ostream& out);

}  // namespace catchsim
