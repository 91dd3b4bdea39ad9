// The MCAP writer and reader: round trips, the summary, CRCs, and damaged files (truncated,
// wrong magic, wrong version, flipped bytes), with and without salvage.

#include "catchsim/replays/mcap.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <random>
#include <sstream>

namespace catchsim::mcap {
namespace {

using ::testing::HasSubstr;

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Writes 3 channels x 400 messages in small chunks, an attachment and a metadata record.
std::string write_sample(const std::string& name, Compression compression) {
  const std::string path = ::testing::TempDir() + name;
  Writer::Options options;
  options.compression = compression;
  options.chunk_size = 4096;
  Writer w(path, options);
  const std::uint16_t schema = w.add_schema("foxglove.Vector3", "jsonschema", R"({"type":"object"})");
  const std::uint16_t a = w.add_channel(schema, "/a", "json", {{"unit", "m"}});
  const std::uint16_t b = w.add_channel(0, "/b", "catchsim.f64le");
  w.add_metadata({"catchsim", {{"format_version", "1"}}});
  w.add_attachment({0, 0, "robot.urdf", "application/xml", "<robot name=\"r\"/>"});
  for (int i = 0; i < 400; ++i) {
    const auto t = static_cast<std::uint64_t>(i) * 1000000;
    w.write(a, t, t, R"({"x":)" + std::to_string(i) + "}");
    w.write(b, t, t, std::string(16, static_cast<char>(i)));
  }
  w.close();
  return path;
}

TEST(Mcap, RoundTripsMessagesSchemasChannelsAttachmentsAndMetadata) {
  for (Compression c : {Compression::None, Compression::Zstd}) {
    const File f = read_file(write_sample("rt.mcap", c));
    EXPECT_TRUE(f.complete);
    ASSERT_EQ(f.messages.size(), 800u);
    EXPECT_GT(f.chunks, 3);
    ASSERT_NE(f.channel("/a"), nullptr);
    EXPECT_EQ(f.channel("/a")->metadata.at("unit"), "m");
    EXPECT_EQ(f.schemas.at(f.channel("/a")->schema_id).name, "foxglove.Vector3");
    EXPECT_EQ(f.channel("/b")->schema_id, 0);
    EXPECT_EQ(f.messages[2].data, R"({"x":1})");
    EXPECT_EQ(f.messages[2].sequence, 1u);
    EXPECT_EQ(f.messages[799].log_time, 399000000u);
    ASSERT_EQ(f.attachments.size(), 1u);
    EXPECT_EQ(f.attachments[0].data, "<robot name=\"r\"/>");
    ASSERT_EQ(f.metadata.size(), 1u);
    EXPECT_EQ(f.metadata[0].values.at("format_version"), "1");
    ASSERT_TRUE(f.has_statistics);
    EXPECT_EQ(f.statistics.message_count, 800u);
    EXPECT_EQ(f.statistics.channel_message_counts.at(f.channel("/b")->id), 400u);
  }
}

TEST(Mcap, MessagesHandedOverAsTheyAreReadAreTheMessagesKept) {
  for (Compression c : {Compression::None, Compression::Zstd}) {
    const std::string path = write_sample("stream.mcap", c);
    const File kept = read_file(path);
    std::vector<Message> handed;
    std::vector<std::string> topics;
    ReadOptions o;
    o.on_message = [&](const Message& m, const File& so_far) {
      handed.push_back(m);
      topics.push_back(so_far.channels.at(m.channel_id).topic);  // its channel is known by then
    };
    const File streamed = read_file(path, o);
    EXPECT_TRUE(streamed.messages.empty());
    EXPECT_EQ(streamed.message_count, 800u);
    EXPECT_EQ(kept.message_count, 800u);
    ASSERT_EQ(handed.size(), kept.messages.size());
    for (std::size_t i = 0; i < handed.size(); ++i) {
      EXPECT_EQ(handed[i].data, kept.messages[i].data) << i;
      EXPECT_EQ(handed[i].log_time, kept.messages[i].log_time) << i;
      EXPECT_EQ(topics[i], i % 2 == 0 ? "/a" : "/b") << i;
    }
  }
  // Statistics are still held to what was read: a cut file salvaged counts what it handed over.
  const std::string cut = ::testing::TempDir() + "stream_cut.mcap";
  const std::string bytes = slurp(write_sample("stream_full.mcap", Compression::Zstd));
  std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  std::size_t n = 0;
  ReadOptions o;
  o.salvage = true;
  o.on_message = [&](const Message&, const File&) { ++n; };
  const File f = read_file(cut, o);
  EXPECT_FALSE(f.complete);
  EXPECT_EQ(f.message_count, n);
  EXPECT_GT(n, 0u);
}

TEST(Mcap, ChunksThatDecompressPastTheBudgetAreRefused) {
  // Eight chunks of 1 MiB of zeros each: zstd makes them a few hundred bytes apiece, the shape of a
  // decompression bomb. A 4 MiB budget takes four of them and refuses the fifth.
  const std::string path = ::testing::TempDir() + "bomb.mcap";
  {
    Writer::Options options;
    options.chunk_size = 1 << 20;
    Writer w(path, options);
    const std::uint16_t c = w.add_channel(0, "/zeros", "catchsim.f64le");
    for (std::uint64_t i = 0; i < 8; ++i) w.write(c, i, i, std::string(1 << 20, '\0'));
    w.close();
  }
  ASSERT_LT(slurp(path).size(), 64u * 1024);
  EXPECT_EQ(read_file(path).message_count, 8u);
  ReadOptions o;
  o.max_decompressed_bytes = 4ull << 20;
  try {
    read_file(path, o);
    ADD_FAILURE() << "read past its budget";
  } catch (const FormatError& e) {
    EXPECT_THAT(e.what(), HasSubstr("bomb.mcap"));
    EXPECT_THAT(e.what(), HasSubstr("past 4194304 bytes in all"));
  }
  o.salvage = true;
  const File f = read_file(path, o);
  EXPECT_FALSE(f.complete);
  EXPECT_LE(f.message_count, 4u);
  EXPECT_GE(f.message_count, 3u);
}

TEST(Mcap, Crc32MatchesTheStandardCheckValue) {
  EXPECT_EQ(crc32("123456789", 9), 0xCBF43926u);
  EXPECT_EQ(crc32("6789", 4, crc32("12345", 5)), 0xCBF43926u);
  EXPECT_EQ(crc32_portable("123456789", 9), 0xCBF43926u);
}

// The carry-less-multiply path (taken from 64 bytes on) against the table at every length and
// alignment around its block sizes, continued from a running CRC, and over a whole chunk's worth.
TEST(Mcap, Crc32AgreesWithTheTableAtEveryLengthAndAlignment) {
  std::mt19937 rng(7);
  std::string data(300000, '\0');
  for (char& c : data) c = static_cast<char>(rng());
  int mismatches = 0;
  for (std::size_t offset = 0; offset < 16; ++offset)
    for (std::size_t n = 0; n <= 300; ++n) {
      const auto seed = static_cast<std::uint32_t>(rng());
      mismatches += crc32(data.data() + offset, n, seed) != crc32_portable(data.data() + offset, n, seed);
    }
  EXPECT_EQ(mismatches, 0);
  for (std::size_t n : {1000u, 4096u, 65537u, 262144u, 299999u})
    EXPECT_EQ(crc32(data.data() + 1, n), crc32_portable(data.data() + 1, n)) << n;
  EXPECT_EQ(crc32(data.data() + 100, 5000, crc32(data.data(), 100)), crc32_portable(data.data(), 5100));
}

TEST(Mcap, ATruncatedFileIsAnErrorAndSalvageKeepsItsCompleteChunks) {
  const std::string bytes = slurp(write_sample("cut.mcap", Compression::Zstd));
  const File whole = read_bytes(bytes, "whole");
  std::size_t previous = 0;
  for (double fraction : {0.02, 0.3, 0.6, 0.9, 0.999}) {
    const std::string cut = bytes.substr(0, static_cast<std::size_t>(fraction * static_cast<double>(bytes.size())));
    try {
      (void)read_bytes(cut, "cut.mcap");
      ADD_FAILURE() << "a file cut at " << cut.size() << " bytes was accepted";
    } catch (const FormatError& e) {
      EXPECT_THAT(e.what(), HasSubstr("cut.mcap: offset "));
      EXPECT_THAT(e.what(), HasSubstr("truncated"));
    }
    ReadOptions salvage;
    salvage.salvage = true;
    const File f = read_bytes(cut, "cut.mcap", salvage);
    EXPECT_FALSE(f.complete);
    EXPECT_THAT(f.salvage_note, HasSubstr("complete chunk(s)"));
    EXPECT_GE(f.messages.size(), previous);
    EXPECT_LE(f.messages.size(), whole.messages.size());
    // What survives is an exact prefix of the whole file's messages.
    for (std::size_t i = 0; i < f.messages.size(); ++i) ASSERT_EQ(f.messages[i].data, whole.messages[i].data);
    previous = f.messages.size();
  }
  EXPECT_GT(previous, 700u);  // cut in the summary: every chunk survives
}

TEST(Mcap, DamagedBytesAreFoundAndNamed) {
  const std::string bytes = slurp(write_sample("bad.mcap", Compression::None));
  auto error = [](const std::string& b) {
    try {
      (void)read_bytes(b, "bad.mcap");
    } catch (const FormatError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  std::string b = bytes;
  b[1] = 'X';
  EXPECT_THAT(error(b), HasSubstr("offset 0: not an MCAP file (bad magic)"));
  b = bytes;
  b[5] = '1';
  EXPECT_THAT(error(b), HasSubstr("unsupported MCAP major version '1'"));
  // A flipped byte inside a message of the first chunk breaks the chunk's CRC.
  b = bytes;
  const std::size_t at = b.find(R"({"x":3})");
  ASSERT_NE(at, std::string::npos);
  b[at + 5] = '9';
  EXPECT_THAT(error(b), HasSubstr("Chunk record: CRC mismatch"));
  // A flipped byte in the summary breaks the summary CRC.
  b = bytes;
  b[b.size() - 40] = static_cast<char>(b[b.size() - 40] ^ 0x55);
  EXPECT_THAT(error(b), ::testing::AnyOf(HasSubstr("summary CRC mismatch"), HasSubstr("Summary Offset"),
                                         HasSubstr("Footer")));
  EXPECT_THAT(error(""), HasSubstr("bad magic"));
  EXPECT_THAT(error(std::string("\x89MCAP0\r\n", 8)), HasSubstr("truncated"));
}

TEST(Mcap, UnwritablePathIsAnInputError) {
  EXPECT_THROW(Writer("/nonexistent-dir/x.mcap"), InputError);
}

}  // namespace
}  // namespace catchsim::mcap
