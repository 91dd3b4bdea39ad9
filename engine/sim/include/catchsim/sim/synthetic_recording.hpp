#pragma once
/// Synthetic throws as a lab's motion capture would record them: what `throws --format` exports,
/// so that a lab can feed catchsim's throws to its own stack, and catchsim can read them back.

#include "catchsim/recordings/recording.hpp"
#include "catchsim/sim/trial.hpp"

#include <cstdint>
#include <vector>

namespace catchsim {

/// The samples the motion capture of a trial with `config` (its seed and index) takes of `t`: at
/// its rate, with its noise, bias, dropouts, ghosts and stamp errors drawn exactly as the trial
/// draws them, of the ball flying free (gravity, and drag and the Magnus force when configured)
/// from release until its centre falls to the ball's radius or max_time passes. Occlusion near
/// the cup does not apply (there is no robot). Stamps are when each sample was taken (latency is
/// the consumer's), plus t_offset; each sample carries throw_id.
std::vector<RecordedSample> synthetic_recording(const Throw& t, const TrialConfig& config, double t_offset,
                                                std::int64_t throw_id);

}  // namespace catchsim
