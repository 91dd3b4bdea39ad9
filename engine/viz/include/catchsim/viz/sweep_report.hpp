#pragma once
/// A sweep's figure and its HTML report (`catchsim report DIR` of a sweep directory).

#include "catchsim/viz/campaign_report.hpp"
#include "catchsim/viz/figure.hpp"

#include <string>

namespace catchsim {

struct SweepSummary;

/// Success (%) against a sweep's first parameter with 95 % interval bars, one line per planner and
/// combination of the others; grouped bars per point when the first parameter is not a number.
Figure sweep_figure(const SweepSummary& s);

/// The report of sweep DIR (its table and figure, inline SVG) to out_path, or DIR/report.html.
ReportSummary write_sweep_report(const std::string& dir, const std::string& out_path);

}  // namespace catchsim
