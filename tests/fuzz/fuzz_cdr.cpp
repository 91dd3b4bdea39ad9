// fuzz_cdr: the CDR decoders (catchsim::cdr::decode) of every ROS 2 type catchsim reads, on the
// input as one message; and the ROS 2 bag reader (read_recording_ros2) on the input as an MCAP
// file, for a point topic "/ball" and a TF topic "/tf" with child frame "ball".
//
// Findings: any crash, sanitizer report, leak, hang, or exception other than InputError. Also the
// codec's round trip: a message that decodes, encoded again (either byte order) and decoded,
// encodes to the same bytes.

#include "catchsim/recordings/recording_ros2.hpp"
#include "catchsim/replays/cdr.hpp"
#include "fuzz_support.hpp"

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

namespace {

namespace cdr = catchsim::cdr;
constexpr const char* kTarget = "fuzz_cdr";

template <class T>
void round_trip(const std::string& bytes) {
  T m;
  try {
    cdr::decode(bytes, m);
  } catch (const catchsim::InputError&) {
    return;
  }
  for (cdr::Endian e : {cdr::Endian::Little, cdr::Endian::Big}) {
    std::string once;
    try {
      once = cdr::encode(m, e);
    } catch (const catchsim::InputError& error) {
      catchsim::fuzz::invariant_failed(kTarget, std::string("a decoded message does not encode: ") + error.what());
    }
    T again;
    try {
      cdr::decode(once, again);
    } catch (const catchsim::InputError& error) {
      catchsim::fuzz::invariant_failed(kTarget, std::string("an encoded message does not decode: ") + error.what());
    }
    if (cdr::encode(again, e) != once) catchsim::fuzz::invariant_failed(kTarget, "decode(encode(m)) differs from m");
  }
}

void read_bag(const std::string& path, const std::string& topic, const std::string& child) {
  catchsim::Ros2Options o;
  o.topic = topic;
  o.child_frame = child;
  try {
    (void)catchsim::read_recording_ros2(path, catchsim::RecordingFrame{}, o);
  } catch (const catchsim::InputError&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes = catchsim::fuzz::as_string(data, size);
  round_trip<cdr::Time>(bytes);
  round_trip<cdr::Header>(bytes);
  round_trip<cdr::PointStamped>(bytes);
  round_trip<cdr::PoseStamped>(bytes);
  round_trip<cdr::TransformStamped>(bytes);
  round_trip<cdr::TFMessage>(bytes);
  if (size >= 8 && std::memcmp(data, "\x89MCAP0\r\n", 8) == 0) {
    const std::string path = catchsim::fuzz::write_scratch("bag.mcap", data, size);
    read_bag(path, "/ball", "");
    read_bag(path, "/tf", "ball");
  }
  return 0;
}
