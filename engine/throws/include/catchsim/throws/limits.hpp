#pragma once
/// Limits on what a user can ask of one command, beside the envelopes of the values in the files
/// (each field list's ranges) and of a ball's state (planners/ball.hpp): how much memory the
/// results a command keeps may take, and how many threads it starts.

#include <cstddef>
#include <cstdint>
#include <string>

namespace catchsim {

/// The most memory one command's kept results may take (per-throw results of bench-planners, the
/// records a campaign's summary reads back): a count beyond it is refused before any work, naming
/// the flag and the largest count that fits, instead of growing until the machine runs out.
inline constexpr std::uint64_t kMemoryBudgetBytes = 2ull << 30;

/// What one campaign trial costs in memory at its most (its record read back for the summary, its
/// pending item and its entry in the done set on --resume), rounded up from their sizes.
inline constexpr std::uint64_t kTrialBytes = 512;
/// The most trials one campaign directory (one shard) may hold: kMemoryBudgetBytes / kTrialBytes.
inline constexpr std::uint64_t kMaxCampaignTrials = kMemoryBudgetBytes / kTrialBytes;

/// The most planners one command compares (--planner, repeated): each keeps its own grids.
inline constexpr std::size_t kMaxPlanners = 64;

/// The most worker threads --jobs may ask for: more is a typo on any machine catchsim runs on.
/// Within it, a request beyond the machine's hardware threads is capped at them, with a note.
inline constexpr int kMaxJobs = 1024;

/// The worker threads to run `work` items on: `requested` (0: every hardware thread) capped at
/// the machine's hardware threads and at the work, at least 1.
int worker_threads(int requested, std::size_t work);
/// The machine's hardware threads (at least 1).
int hardware_threads();

}  // namespace catchsim
