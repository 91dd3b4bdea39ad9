#pragma once
/// `catchsim bench-replay`: what recording costs a trial, how big replays are, and how fast a replay
/// verifies against the trial itself.

#include <iosfwd>
#include <string>

#include "catchsim/throws/throws.hpp"
#include "catchsim/sim/trial.hpp"

namespace catchsim {

struct ReplayBenchReport {
  int trials = 0;
  double plain_s = 0.0, recorded_s = 0.0, verify_s = 0.0;  ///< wall seconds summed over the trials
  double simulated_s = 0.0;                                ///< simulated seconds summed
  double bytes = 0.0, max_bytes = 0.0;
  /// What every file holds whatever its length (header, robot attachments, schemas, /robot's
  /// meshes, summary): the size of a recording of no time.
  double fixed_bytes = 0.0;
  /// The most any trial wrote per simulated second beyond the fixed part.
  double max_bytes_per_simulated_s = 0.0;
  int mismatches = 0;
};

/// For throws 0..trials-1 of the distribution: the trial alone, the trial recorded into dir, and
/// the recording read back and verified, interleaved per throw so that load drifts hit all three.
ReplayBenchReport run_bench_replay(const RobotModel& model, const RobotDescription& description,
                                   const ThrowDistribution& distribution, const TrialConfig& config, int trials,
                                   const std::string& dir, const std::string& mesh_dir);
void print_bench_replay(const ReplayBenchReport& r, std::ostream& out);

}  // namespace catchsim
