#pragma once
/// `catchsim bench-render`: EGL start-up, one thumbnail's cost, and what thumbnails add to a trial.

#include <iosfwd>
#include <string>

#include "catchsim/throws/throws.hpp"
#include "catchsim/sim/trial.hpp"

namespace catchsim {

struct RenderBenchReport {
  std::string renderer;
  double init_s = 0.0;
  double render_ms_median = 0.0, render_ms_p90 = 0.0;  ///< scene + draw + readback, 320x240
  double png_ms_median = 0.0;
  int trials = 0;
  double trial_s = 0.0, with_thumbnail_s = 0.0;  ///< summed wall seconds, interleaved per throw
};

/// Renders the first throw's thumbnail (its explaining moment, with the overlay) `renders` times,
/// then runs `trials` fig5 throws alone and with a thumbnail (trace, render, write the PNG),
/// interleaved.
RenderBenchReport run_bench_render(const RobotModel& model, const RobotDescription& description,
                                   const ThrowDistribution& distribution, const TrialConfig& config, int renders,
                                   int trials, const std::string& dir);
void print_bench_render(const RenderBenchReport& r, std::ostream& out);

}  // namespace catchsim
