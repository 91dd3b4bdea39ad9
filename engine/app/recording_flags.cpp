#include "recording_flags.hpp"

namespace catchsim::app {

void RecordingFlags::define(Options& o) {
  o.option("--unit", unit_, "the recording's length unit").choices({"m", "mm"}).group("Recording");
  o.flag("--y-up", y_up_, "the recording's y axis points up (x, y, z) -> (x, -z, y)").group("Recording");
  o.option("--recording-transform", placement_, "where the recording's origin is in the world: x,y,z,yaw_deg, or a file holding that line")
      .shown_default("0,0,0,0")
      .group("Recording");
  o.option("--frame", frame_, "every sample's frame (CSV frame column, bag header frame_id) must be this one")
      .group("Recording");
  o.option("--max-gap", max_gap_, "longest gap between samples of one throw_id (CSV), s").range(1e-6, 3600).group("Recording");
  o.option("--topic", topic_, "ROS 2 bags: the topic holding the ball").group("Recording");
  o.option("--child-frame", child_frame_, "ROS 2 bags of transforms: the ball's child frame").group("Recording");
  o.flag("--log-time", log_time_, "ROS 2 bags: stamp samples with the log times instead of the header stamps")
      .group("Recording");
  o.option("--recording-noise", segment_.noise_sigma,
           "the recording's position noise sigma, m (the scale of the free-flight test that cuts throws)")
      .range(1e-6, 1.0)
      .group("Segmentation");
  o.option("--window", segment_.window, "how long one free-flight test spans, s").range(1e-3, 10.0).group("Segmentation");
  o.option("--min-speed", segment_.min_speed, "slower fits are the ball in the hand, m/s")
      .range(0.0, 100.0)
      .group("Segmentation");
  o.option("--min-duration", segment_.min_duration, "shorter free flights are skipped, s")
      .range(0.0, 100.0)
      .group("Segmentation");
}

std::string RecordingFlags::any_given(const Options& o) const {
  for (const char* f : {"--unit", "--y-up", "--recording-transform", "--frame", "--max-gap", "--topic", "--child-frame",
                        "--log-time", "--recording-noise", "--window", "--min-speed", "--min-duration"})
    if (o.given(f)) return f;
  return "";
}

std::vector<RecordedFlight> RecordingFlags::campaign_flights(const Options& o, const std::vector<std::string>& given,
                                                             Scenario& scenario, const std::string& command,
                                                             std::ostream& report) const {
  RecordedSource& recorded = scenario.recorded;
  if (!given.empty()) {
    recorded = apply(o, recorded);
    resolve_recordings(given, recorded);
  } else if (recorded.files.empty() && !any_given(o).empty()) {
    throw InputError(command + ": " + any_given(o) + " applies to recorded throws (--recorded)");
  }
  if (recorded.files.empty()) return {};
  if (o.given("--distribution")) throw InputError(command + ": --recorded and --distribution exclude each other");
  if (o.given("--throws")) throw InputError(command + ": --throws: a recorded campaign runs every throw recorded");
  std::vector<RecordedFlight> flights = load_recorded_flights(recorded, &report);
  scenario.campaign.throws = static_cast<int>(flights.size());
  return flights;
}

RecordedSource RecordingFlags::apply(const Options& o, RecordedSource s) const {
  if (o.given("--unit")) s.frame.unit = unit_ == "mm" ? 0.001 : 1.0;
  if (o.given("--y-up")) s.frame.y_up = y_up_;
  if (o.given("--recording-transform")) s.frame = with_placement(s.frame, placement_, "--recording-transform");
  if (o.given("--frame")) s.frame.frame = frame_;
  if (o.given("--max-gap")) s.frame.max_gap = max_gap_;
  if (o.given("--topic")) s.topic = topic_;
  if (o.given("--child-frame")) s.child_frame = child_frame_;
  if (o.given("--log-time")) s.log_time = log_time_;
  if (o.given("--recording-noise")) s.segment.noise_sigma = segment_.noise_sigma;
  if (o.given("--window")) s.segment.window = segment_.window;
  if (o.given("--min-speed")) s.segment.min_speed = segment_.min_speed;
  if (o.given("--min-duration")) s.segment.min_duration = segment_.min_duration;
  return s;
}

}  // namespace catchsim::app
