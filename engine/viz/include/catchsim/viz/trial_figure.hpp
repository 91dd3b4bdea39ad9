#pragma once
/// A trial's joints against their references (the paper's Fig. 6 and 7), from its replay. Every
/// figure is drawn once (figure.hpp) and written as PNG, SVG, PDF and CSV.

#include "catchsim/viz/figure.hpp"
#include "catchsim/replays/replay.hpp"

namespace catchsim {

/// Desired (dashed) against actual (solid) positions over the trial from the replay's exact states:
/// the six arm joints in degrees and the base's x and y in metres, one panel each, and the tracking
/// error (actual - desired) of the arm and of the base below them; the catch time (or the closest
/// approach) from the recorded outcome marked in every panel. Its data: every state's values.
Figure joint_tracking_figure(const replay::Replay& r);

}  // namespace catchsim
