#pragma once
// How a recording is read into the world and cut into throws: one set of flags shared by every
// command that reads recordings (`recording`, `run --recorded`, `campaign --recorded`).

#include "cli.hpp"

#include "catchsim/experiments/store.hpp"

#include <iosfwd>
#include <string>
#include <vector>

namespace catchsim::app {

class RecordingFlags {
 public:
  void define(Options& o);
  /// `base` (the defaults, or a manifest's) with the flags given applied over it.
  RecordedSource apply(const Options& o, RecordedSource base) const;
  /// The first of these flags given, or "".
  std::string any_given(const Options& o) const;
  /// A campaign's recorded throws: from `given` (--recorded) with these flags, or from the
  /// scenario's own recorded source (a manifest); none when neither names any. Sets the scenario's
  /// source and throw count. InputError naming `command` for flags that do not go together.
  std::vector<RecordedFlight> campaign_flights(const Options& o, const std::vector<std::string>& given,
                                               Scenario& scenario, const std::string& command,
                                               std::ostream& report) const;

 private:
  std::string unit_ = "m", placement_, frame_, topic_, child_frame_;
  bool y_up_ = false, log_time_ = false;
  double max_gap_ = RecordingFrame{}.max_gap;
  SegmentParams segment_;
};

}  // namespace catchsim::app
