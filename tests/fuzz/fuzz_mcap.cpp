// fuzz_mcap: the MCAP reader (catchsim::mcap::read_bytes), strict and with salvage, and on
// success the replay layer (catchsim::replay::parse).
//
// Findings: any crash, sanitizer report, leak, hang, or exception other than InputError
// (FormatError is one). Also two invariants of the reader's contract:
// - with salvage, read_bytes never throws (it returns what precedes the first damaged record);
// - a file the strict reader accepts, salvage reads as complete with the same records.

#include "catchsim/replays/mcap.hpp"
#include "catchsim/replays/replay.hpp"
#include "fuzz_support.hpp"

#include <cstddef>
#include <cstdint>
#include <exception>
#include <optional>
#include <string>
#include <utility>

namespace {

using catchsim::InputError;
namespace mcap = catchsim::mcap;

constexpr const char* kTarget = "fuzz_mcap";

mcap::ReadOptions options(bool salvage) {
  mcap::ReadOptions o;
  o.salvage = salvage;
  o.max_chunk_bytes = 16ull << 20;  // bounds what a zstd bomb can make the reader allocate
  o.max_decompressed_bytes = 64ull << 20;
  return o;
}

void parse_replay(mcap::File file) {
  try {
    (void)catchsim::replay::parse(std::move(file), "fuzz");
  } catch (const InputError&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes = catchsim::fuzz::as_string(data, size);

  std::optional<mcap::File> strict;
  try {
    strict = mcap::read_bytes(bytes, "fuzz", options(false));
  } catch (const InputError&) {
  }

  std::optional<mcap::File> salvaged;
  try {
    salvaged = mcap::read_bytes(bytes, "fuzz", options(true));
  } catch (const InputError& e) {
    catchsim::fuzz::invariant_failed(kTarget, std::string("read_bytes with salvage threw: ") + e.what());
  }

  if (strict) {
    if (!salvaged->complete || !salvaged->salvage_note.empty())
      catchsim::fuzz::invariant_failed(kTarget, "the strict reader accepted the file, salvage did not: " +
                                                    salvaged->salvage_note);
    if (salvaged->messages.size() != strict->messages.size() || salvaged->chunks != strict->chunks ||
        salvaged->attachments.size() != strict->attachments.size() ||
        salvaged->metadata.size() != strict->metadata.size())
      catchsim::fuzz::invariant_failed(kTarget, "strict and salvage reads of an intact file differ");
    parse_replay(std::move(*strict));
  } else {
    parse_replay(std::move(*salvaged));  // what `catchsim replay --salvage` would go on to read
  }
  return 0;
}
