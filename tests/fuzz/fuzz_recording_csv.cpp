// fuzz_recording_csv: the CSV recording reader (catchsim::read_recording_csv, from a file) and, on
// what it accepts, the cutting into throws (segment_throws).
//
// Findings: any crash, sanitizer report, leak, hang, or exception other than InputError. Also the
// invariants of an accepted recording: at least one sample, every position finite, stamps
// increasing within a throw_id, each throw's samples inside the recording and its release finite,
// and the smooth path a trial would fly through each throw finite.

#include "catchsim/throws/recorded_flight.hpp"
#include "catchsim/throws/segmentation.hpp"
#include "fuzz_support.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

namespace {

constexpr const char* kTarget = "fuzz_recording_csv";

void check(const catchsim::Recording& r) {
  using catchsim::fuzz::invariant_failed;
  if (r.samples.empty()) invariant_failed(kTarget, "an accepted recording has no samples");
  for (std::size_t i = 0; i < r.samples.size(); ++i) {
    const catchsim::RecordedSample& s = r.samples[i];
    if (!std::isfinite(s.t) || !s.p_W.allFinite()) invariant_failed(kTarget, "a sample is not finite");
    if (i > 0 && s.throw_id == r.samples[i - 1].throw_id && !(s.t > r.samples[i - 1].t))
      invariant_failed(kTarget, "stamps do not increase within a throw");
  }
  const catchsim::Segmentation seg = catchsim::segment_throws(r, catchsim::SegmentParams{});
  for (const catchsim::RecordedThrow& t : seg.throws) {
    if (t.first > t.last || t.last >= r.samples.size() || !t.release.p.allFinite() || !t.release.v.allFinite())
      invariant_failed(kTarget, "a throw outside the recording, or with a release that is not finite");
    // What a recorded trial flies: the flight and its smooth path, finite wherever it is asked.
    const catchsim::RecordedFlight f = catchsim::recorded_flight(r, t, "fnv1a64:0");
    const catchsim::FlightPath path(f, 9.81);
    for (double at : {0.0, 0.5 * f.duration(), f.duration(), f.duration() + 0.3}) {
      Eigen::Vector3d p, v;
      path.state(at, p, v);
      if (!p.allFinite() || !v.allFinite() || !path.future(at).all_finite())
        invariant_failed(kTarget, "a recorded flight's path is not finite");
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = catchsim::fuzz::write_scratch("recording.csv", data, size);
  catchsim::RecordingFrame frame;
  frame.unit = 0.001;
  frame.y_up = true;
  try {
    check(catchsim::read_recording_csv(path, frame));
  } catch (const catchsim::InputError&) {
  }
  return 0;
}
