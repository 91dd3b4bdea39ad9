// catchsim recording: a lab's motion-capture recording (CSV or ROS 2 bag) read into the world and cut
// into throws.

#include "commands.hpp"

#include "../recording_flags.hpp"

#include "catchsim/recordings/recording_ros2.hpp"

#include <cstdio>
#include <sstream>

namespace catchsim::app {
namespace {

class RecordingCommand final : public Command {
 public:
  const char* name() const override { return "recording"; }
  const char* summary() const override {
    return "Read a motion-capture recording of thrown balls (CSV: t,x,y,z, optional frame and throw_id; or a topic "
           "of a ROS 2 bag (MCAP, CDR): PointStamped, PoseStamped, TransformStamped or TFMessage) into the world, "
           "cut it into throws where the ball flies free, and print each throw's fitted release state and what was "
           "skipped and why; optionally write the throws as the CSV bench-planners --throws-file reads, and the "
           "samples as CSV or as a ROS 2 bag.";
  }
  void define(Options& o) override {
    o.positional("FILE", file_, "the recording: a ROS 2 bag (.mcap, or MCAP content), else CSV").required();
    recording_.define(o);
    o.option("--out", out_, "write index,px,py,pz,vx,vy,vz of each throw (its fitted release) to this CSV")
        .group("Output");
    o.option("--samples-out", samples_out_, "write every sample read as t,x,y,z[,throw_id] (world, m, %.17g) to this CSV")
        .group("Output");
    o.option("--bag-out", bag_out_, "write every sample read (world, m) to this ROS 2 bag").group("Output");
    o.option("--bag-type", bag_.type, "the message type of --bag-out")
        .choices({"geometry_msgs/msg/PointStamped", "geometry_msgs/msg/PoseStamped",
                  "geometry_msgs/msg/TransformStamped", "tf2_msgs/msg/TFMessage"})
        .needs("--bag-out")
        .group("Output");
    o.option("--bag-topic", bag_.topic, "the topic of --bag-out").needs("--bag-out").group("Output");
    o.option("--bag-frame-id", bag_.frame_id, "the header.frame_id of --bag-out").needs("--bag-out").group("Output");
    o.option("--bag-child-frame", bag_.child_frame, "the child_frame_id of --bag-out's TF types")
        .needs("--bag-out")
        .group("Output");
    o.option("--bag-t-offset", bag_.t_offset, "added to each sample's t for its --bag-out stamp, s")
        .range(-2147483648.0, 2147483648.0)
        .needs("--bag-out")
        .group("Output");
  }
  int run(const Context& ctx, const Options& o) override {
    const RecordedSource source = recording_.apply(o, RecordedSource{});
    const Recording r = read_source_recording(file_, source);
    if (!samples_out_.empty()) write_recording_csv(samples_out_, r.samples, r.has_throw_ids);
    if (!bag_out_.empty()) write_recording_ros2(bag_out_, r.samples, bag_);
    const Segmentation seg = segment_throws(r, source.segment);
    char line[256];
    ctx.out << "recording " << file_ << ": " << r.samples.size() << " samples, " << r.samples.front().t << " to "
            << r.samples.back().t << " s; " << seg.throws.size() << " throws, " << seg.skipped.size()
            << " stretches skipped\n";
    ctx.out << "throw        t0 s      t1 s  samples   release p (world, m)          release v (m/s)        fit rms mm\n";
    for (const RecordedThrow& t : seg.throws) {
      std::snprintf(line, sizeof line, "%5lld  %9.3f %9.3f  %7zu   (%6.3f, %6.3f, %6.3f)   (%6.3f, %6.3f, %6.3f)   %7.2f\n",
                    static_cast<long long>(t.id), t.t0, t.t1, t.last - t.first + 1, t.release.p.x(), t.release.p.y(),
                    t.release.p.z(), t.release.v.x(), t.release.v.y(), t.release.v.z(), 1e3 * t.rms_residual);
      ctx.out << line;
    }
    for (const SkippedStretch& s : seg.skipped) {
      std::snprintf(line, sizeof line, "skipped %9.3f to %9.3f s", s.t0, s.t1);
      ctx.out << line << (s.id >= 0 && r.has_throw_ids ? " (throw_id " + std::to_string(s.id) + ")" : "") << ": "
              << s.why << "\n";
    }
    if (!out_.empty()) {
      if (seg.throws.empty()) throw InputError(file_ + ": no throws to write to " + out_);
      std::ostringstream csv;
      csv.precision(17);
      csv << "index,px,py,pz,vx,vy,vz\n";
      for (const RecordedThrow& t : seg.throws)
        csv << t.id << "," << t.release.p.x() << "," << t.release.p.y() << "," << t.release.p.z() << ","
            << t.release.v.x() << "," << t.release.v.y() << "," << t.release.v.z() << "\n";
      fields::write_file(out_, csv.str());  // whole or not at all
    }
    return 0;
  }

 private:
  std::string file_, out_, samples_out_, bag_out_;
  RecordingFlags recording_;
  Ros2WriteOptions bag_;
};

}  // namespace

std::unique_ptr<Command> recording_command(const Context&) { return std::make_unique<RecordingCommand>(); }

}  // namespace catchsim::app
