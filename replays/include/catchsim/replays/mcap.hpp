#pragma once
/// An MCAP writer and reader (https://mcap.dev/spec, major version 0), written from the public
/// specification because no C++ MCAP library is packaged in Debian.
///
/// The writer appends chunks (zstd or uncompressed) with CRCs, a message index per chunk, and at
/// close a summary (schemas, channels, statistics, chunk, attachment and metadata indexes), the
/// summary offsets and the footer. Schemas and channels are written to the data section as they are
/// added, and each finished chunk is flushed to the file, so a file cut short by a crash holds every
/// chunk completed before it.
///
/// The reader walks the whole file from the start, checking every record's bounds and every CRC,
/// and then cross-checks the summary against what it read. With `salvage` it returns what precedes
/// the first damaged record instead of throwing.

#include <cstdint>
#include <cstdio>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "catchsim/robot/types.hpp"

namespace catchsim::mcap {

/// A damaged or unsupported file: the message names the file, the byte offset and the record.
class FormatError : public InputError {
 public:
  FormatError(const std::string& file, std::uint64_t offset, const std::string& what);
  std::uint64_t offset() const { return offset_; }

 private:
  std::uint64_t offset_;
};

/// CRC-32 (IEEE 802.3, as zlib), continued from `crc` (0 to start).
std::uint32_t crc32(const void* data, std::size_t size, std::uint32_t crc = 0);
/// The same CRC by table lookups only (what crc32 does on CPUs without carry-less multiply).
std::uint32_t crc32_portable(const void* data, std::size_t size, std::uint32_t crc = 0);

enum class Compression { None, Zstd };

using KeyValues = std::map<std::string, std::string>;

struct Schema {
  std::uint16_t id = 0;
  std::string name, encoding, data;
};

struct Channel {
  std::uint16_t id = 0;
  std::uint16_t schema_id = 0;  ///< 0: no schema
  std::string topic, message_encoding;
  KeyValues metadata;
};

struct Message {
  std::uint16_t channel_id = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time = 0, publish_time = 0;  ///< ns
  std::string data;
};

struct Attachment {
  std::uint64_t log_time = 0, create_time = 0;
  std::string name, media_type, data;
};

struct Metadata {
  std::string name;
  KeyValues values;
};

struct Statistics {
  std::uint64_t message_count = 0;
  std::uint16_t schema_count = 0;
  std::uint32_t channel_count = 0, attachment_count = 0, metadata_count = 0, chunk_count = 0;
  std::uint64_t message_start_time = 0, message_end_time = 0;
  std::map<std::uint16_t, std::uint64_t> channel_message_counts;
};

namespace detail {
/// Little-endian integers appended to a byte string, whatever the host's byte order.
struct LeBytes {
  std::string b;
  void u8(std::uint8_t v) { b.push_back(static_cast<char>(v)); }
  template <typename T>
  void le(T v) {
    char bytes[sizeof(T)];
    for (std::size_t i = 0; i < sizeof(T); ++i) bytes[i] = static_cast<char>((v >> (8 * i)) & 0xff);
    b.append(bytes, sizeof(T));
  }
  void u16(std::uint16_t v) { le(v); }
  void u32(std::uint32_t v) { le(v); }
  void u64(std::uint64_t v) { le(v); }
};
}  // namespace detail

class Writer {
 public:
  struct Options {
    std::string profile;
    std::string library = "catchsim";
    Compression compression = Compression::Zstd;
    std::size_t chunk_size = 256 * 1024;  ///< uncompressed bytes before a chunk is closed
    /// zstd's fastest level: higher ones shrink a replay by a few percent at several times the cost.
    int zstd_level = 1;
  };

  /// Writes PATH.tmp and puts it at `path` when closed, so that a reader never sees half a file and
  /// a failed write leaves `path` as it was; InputError naming it when it cannot be written or is
  /// not a regular file where one exists (a device such as /dev/full).
  Writer(const std::string& path, Options options);
  Writer(const std::string& path) : Writer(path, Options{}) {}
  /// Closes the file if close() was not called; errors are swallowed here (the temporary is then
  /// removed), so call close().
  ~Writer();
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  std::uint16_t add_schema(const std::string& name, const std::string& encoding, const std::string& data);
  std::uint16_t add_channel(std::uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                            const KeyValues& metadata = {});
  /// Sequence numbers count per channel from 0. Times are ns.
  void write(std::uint16_t channel_id, std::uint64_t log_time, std::uint64_t publish_time, const std::string& data);
  void add_attachment(const Attachment& attachment);
  void add_metadata(const Metadata& metadata);

  /// Writes the last chunk, the summary and the footer. InputError naming the file on a failed write.
  void close();

  std::uint64_t bytes_written() const { return offset_; }

 private:
  std::string path_, tmp_;
  Options options_;
  std::FILE* file_ = nullptr;
  void* zstd_ = nullptr;  ///< ZSTD_CCtx, kept across chunks
  std::uint64_t offset_ = 0;
  std::uint32_t data_crc_ = 0;
  bool closed_ = false;

  std::vector<Schema> schemas_;
  std::vector<Channel> channels_;
  std::map<std::uint16_t, std::uint32_t> sequence_;
  Statistics stats_;
  bool any_message_ = false;

  struct ChunkIndex {
    std::uint64_t start_time, end_time, offset, length;
    std::map<std::uint16_t, std::uint64_t> index_offsets;
    std::uint64_t index_length, compressed_size, uncompressed_size;
  };
  std::vector<ChunkIndex> chunk_indexes_;
  struct AttachmentIndex {
    std::uint64_t offset, length, log_time, create_time, data_size;
    std::string name, media_type;
  };
  std::vector<AttachmentIndex> attachment_indexes_;
  struct MetadataIndex {
    std::uint64_t offset, length;
    std::string name;
  };
  std::vector<MetadataIndex> metadata_indexes_;

  /// The open chunk's records, and the buffer its compressed form goes to; both keep their capacity.
  detail::LeBytes chunk_;
  std::string compressed_;
  std::uint64_t chunk_start_ = 0, chunk_end_ = 0;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index_;

  void emit(const char* bytes, std::size_t size, bool data_section = true);
  void emit(const std::string& bytes, bool data_section = true) { emit(bytes.data(), bytes.size(), data_section); }
  void flush_chunk();
  /// The summary section's records, group by group in the order the summary holds them (schemas,
  /// channels, statistics, chunk, attachment and metadata indexes); an empty group is left out.
  std::vector<std::pair<std::uint8_t, std::vector<std::string>>> summary_groups();
};

/// Everything a file holds, in file order.
struct File {
  std::string profile, library;
  std::map<std::uint16_t, Schema> schemas;
  std::map<std::uint16_t, Channel> channels;
  std::vector<Message> messages;
  std::vector<Attachment> attachments;
  std::vector<Metadata> metadata;
  bool has_statistics = false;
  Statistics statistics;
  int chunks = 0;
  /// False when salvaged: the file ended (or broke) before its footer.
  bool complete = true;
  /// With salvage, what was wrong and where reading stopped.
  std::string salvage_note;
  std::uint64_t message_count = 0;  ///< messages read, kept in `messages` or handed to on_message

  const Channel* channel(const std::string& topic) const;  ///< nullptr when absent
};

struct ReadOptions {
  bool salvage = false;
  std::uint64_t max_file_bytes = 1ull << 30;
  std::uint64_t max_chunk_bytes = 256ull << 20;  ///< uncompressed
  /// All chunks of one read together, uncompressed: a chunk of 8 KB may claim 256 MiB, so without
  /// it 64 such chunks (half a megabyte on disk) made a reader hold 16 GiB.
  std::uint64_t max_decompressed_bytes = 1ull << 30;
  /// When set, each message goes here as it is read (a chunk's once the whole chunk checks out),
  /// with the file so far (its schemas and channels), instead of into File::messages, which stays
  /// empty: reading then holds the file's bytes and one chunk, not every message at once.
  std::function<void(const Message&, const File&)> on_message;
};

/// Reads and checks a whole file; FormatError naming the offset and record on any damage.
File read_file(const std::string& path, const ReadOptions& options = {});
/// The same from bytes already in memory; `name` is used in messages.
File read_bytes(const std::string& bytes, const std::string& name, const ReadOptions& options = {});

}  // namespace catchsim::mcap
