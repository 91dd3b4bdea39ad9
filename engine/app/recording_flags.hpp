#pragma once
// How a recording is read into the world and cut into throws: one set of flags shared by every
// command that reads recordings (`recording`, `run --recorded`, `campaign --recorded`).

#include "cli.hpp"

#include "catchsim/experiments/store.hpp"

#include <string>

namespace catchsim::app {

class RecordingFlags {
 public:
  void define(Options& o);
  /// `base` (the defaults, or a manifest's) with the flags given applied over it.
  RecordedSource apply(const Options& o, RecordedSource base) const;
  /// The first of these flags given, or "".
  std::string any_given(const Options& o) const;

 private:
  std::string unit_ = "m", placement_, frame_, topic_, child_frame_;
  bool y_up_ = false, log_time_ = false;
  double max_gap_ = RecordingFrame{}.max_gap;
  SegmentParams segment_;
};

}  // namespace catchsim::app
