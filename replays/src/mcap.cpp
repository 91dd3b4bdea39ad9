#include "catchsim/replays/mcap.hpp"
#include "catchsim/core/fields.hpp"

#include <zstd.h>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>
#include <sstream>
#include <utility>

namespace catchsim::mcap {
namespace {

constexpr char kMagic[8] = {'\x89', 'M', 'C', 'A', 'P', '0', '\r', '\n'};

enum Op : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kAttachment = 0x09,
  kAttachmentIndex = 0x0A,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

const char* op_name(std::uint8_t op) {
  switch (op) {
    case kHeader: return "Header";
    case kFooter: return "Footer";
    case kSchema: return "Schema";
    case kChannel: return "Channel";
    case kMessage: return "Message";
    case kChunk: return "Chunk";
    case kMessageIndex: return "Message Index";
    case kChunkIndex: return "Chunk Index";
    case kAttachment: return "Attachment";
    case kAttachmentIndex: return "Attachment Index";
    case kStatistics: return "Statistics";
    case kMetadata: return "Metadata";
    case kMetadataIndex: return "Metadata Index";
    case kSummaryOffset: return "Summary Offset";
    case kDataEnd: return "Data End";
  }
  return "unknown";
}

// ---- Little-endian encoding ----

struct Out : detail::LeBytes {
  void str(const std::string& s) {
    u32(static_cast<std::uint32_t>(s.size()));
    b += s;
  }
  void bytes64(const std::string& s) {
    u64(s.size());
    b += s;
  }
  void kv(const KeyValues& m) {
    Out inner;
    for (const auto& [k, v] : m) {
      inner.str(k);
      inner.str(v);
    }
    str(inner.b);
  }
  void counts(const std::map<std::uint16_t, std::uint64_t>& m) {
    Out inner;
    for (const auto& [k, v] : m) {
      inner.u16(k);
      inner.u64(v);
    }
    str(inner.b);
  }
};

std::string record(std::uint8_t op, const std::string& content) {
  Out o;
  o.u8(op);
  o.u64(content.size());
  o.b += content;
  return o.b;
}

std::string schema_content(const Schema& s) {
  Out o;
  o.u16(s.id);
  o.str(s.name);
  o.str(s.encoding);
  o.str(s.data);
  return o.b;
}

std::string channel_content(const Channel& c) {
  Out o;
  o.u16(c.id);
  o.u16(c.schema_id);
  o.str(c.topic);
  o.str(c.message_encoding);
  o.kv(c.metadata);
  return o.b;
}

/// Slicing-by-8 tables: table[k][b] is the CRC of byte b followed by k zero bytes.
std::array<std::array<std::uint32_t, 256>, 8> make_crc_tables() {
  std::array<std::array<std::uint32_t, 256>, 8> t{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    t[0][i] = c;
  }
  for (std::size_t k = 1; k < 8; ++k)
    for (std::size_t i = 0; i < 256; ++i) t[k][i] = (t[k - 1][i] >> 8) ^ t[0][t[k - 1][i] & 0xffu];
  return t;
}

}  // namespace

FormatError::FormatError(const std::string& file, std::uint64_t offset, const std::string& what)
    : InputError(file + ": offset " + std::to_string(offset) + ": " + what), offset_(offset) {}

namespace {

/// Slicing-by-8 over the internal (inverted) CRC state.
std::uint32_t crc32_table(const unsigned char* p, std::size_t size, std::uint32_t crc) {
  static const std::array<std::array<std::uint32_t, 256>, 8> t = make_crc_tables();
  // Eight bytes per step, assembled little-endian whatever the host's byte order.
  for (; size >= 8; size -= 8, p += 8) {
    const std::uint32_t lo = crc ^ (static_cast<std::uint32_t>(p[0]) | static_cast<std::uint32_t>(p[1]) << 8 |
                                    static_cast<std::uint32_t>(p[2]) << 16 | static_cast<std::uint32_t>(p[3]) << 24);
    crc = t[7][lo & 0xffu] ^ t[6][(lo >> 8) & 0xffu] ^ t[5][(lo >> 16) & 0xffu] ^ t[4][lo >> 24] ^ t[3][p[4]] ^
          t[2][p[5]] ^ t[1][p[6]] ^ t[0][p[7]];
  }
  for (; size > 0; --size, ++p) crc = t[0][(crc ^ *p) & 0xffu] ^ (crc >> 8);
  return crc;
}

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define CATCHSIM_CRC32_CLMUL 1
#define CATCHSIM_CLMUL_TARGET __attribute__((target("pclmul,sse4.1")))

CATCHSIM_CLMUL_TARGET inline __m128i load16(const unsigned char* q) {
  return _mm_loadu_si128(reinterpret_cast<const __m128i*>(q));
}

/// x carried 128 bits further (by k's distance) and xor-ed into the next block.
CATCHSIM_CLMUL_TARGET inline __m128i fold(__m128i x, __m128i k, __m128i next) {
  return _mm_xor_si128(_mm_xor_si128(_mm_clmulepi64_si128(x, k, 0x11), _mm_clmulepi64_si128(x, k, 0x00)), next);
}

/// Carry-less multiplication folding (Gopal et al., "Fast CRC Computation for Generic Polynomials
/// Using PCLMULQDQ Instruction", Intel 2009) for the reflected polynomial 0xEDB88320: four 128-bit
/// lanes folded 512 bits at a time, then to 128, 64 and by Barrett reduction to 32 bits. The
/// constants are x^k mod P for the fold distances, and P and floor(x^64 / P). Needs size >= 64 and
/// a multiple of 16; works on the internal (inverted) state like crc32_table, and gives exactly its
/// result (tested) at about ten times its speed.
CATCHSIM_CLMUL_TARGET std::uint32_t crc32_clmul(const unsigned char* p, std::size_t size, std::uint32_t crc) {
  const __m128i k1k2 = _mm_set_epi64x(0x01c6e41596, 0x0154442bd4);
  const __m128i k3k4 = _mm_set_epi64x(0x00ccaa009e, 0x01751997d0);
  const __m128i k5 = _mm_set_epi64x(0, 0x0163cd6124);
  const __m128i poly = _mm_set_epi64x(0x01f7011641, 0x01db710641);
  const __m128i low32 = _mm_setr_epi32(~0, 0, ~0, 0);

  __m128i x1 = _mm_xor_si128(load16(p), _mm_cvtsi32_si128(static_cast<int>(crc)));
  __m128i x2 = load16(p + 16), x3 = load16(p + 32), x4 = load16(p + 48);
  p += 64;
  size -= 64;
  for (; size >= 64; size -= 64, p += 64) {
    x1 = fold(x1, k1k2, load16(p));
    x2 = fold(x2, k1k2, load16(p + 16));
    x3 = fold(x3, k1k2, load16(p + 32));
    x4 = fold(x4, k1k2, load16(p + 48));
  }
  x1 = fold(x1, k3k4, x2);
  x1 = fold(x1, k3k4, x3);
  x1 = fold(x1, k3k4, x4);
  for (; size >= 16; size -= 16, p += 16) x1 = fold(x1, k3k4, load16(p));

  // 128 -> 64 bits.
  __m128i x = _mm_xor_si128(_mm_srli_si128(x1, 8), _mm_clmulepi64_si128(x1, k3k4, 0x10));
  x = _mm_xor_si128(_mm_clmulepi64_si128(_mm_and_si128(x, low32), k5, 0x00), _mm_srli_si128(x, 4));
  // Barrett reduction to 32 bits.
  __m128i t = _mm_clmulepi64_si128(_mm_and_si128(x, low32), poly, 0x10);
  t = _mm_clmulepi64_si128(_mm_and_si128(t, low32), poly, 0x00);
  return static_cast<std::uint32_t>(_mm_extract_epi32(_mm_xor_si128(x, t), 1));
}

bool have_clmul() {
  static const bool yes = [] {
    __builtin_cpu_init();
    return __builtin_cpu_supports("pclmul") && __builtin_cpu_supports("sse4.1");
  }();
  return yes;
}
#endif

}  // namespace

std::uint32_t crc32(const void* data, std::size_t size, std::uint32_t crc) {
  const auto* p = static_cast<const unsigned char*>(data);
  crc = ~crc;
#ifdef CATCHSIM_CRC32_CLMUL
  if (size >= 64 && have_clmul()) {
    const std::size_t bulk = size & ~static_cast<std::size_t>(15);
    crc = crc32_clmul(p, bulk, crc);
    p += bulk;
    size -= bulk;
  }
#endif
  return ~crc32_table(p, size, crc);
}

std::uint32_t crc32_portable(const void* data, std::size_t size, std::uint32_t crc) {
  return ~crc32_table(static_cast<const unsigned char*>(data), size, ~crc);
}

const Channel* File::channel(const std::string& topic) const {
  for (const auto& [id, c] : channels)
    if (c.topic == topic) return &c;
  return nullptr;
}

// ---- Writer ----

namespace {

/// The chunk buffers and zstd context of the thread's last writer, handed to its next: a campaign
/// writes a replay per trial, and fresh buffers and zstd tables (zeroed, page by page) cost about
/// as much as compressing a chunk.
struct Spare {
  void* zstd = nullptr;
  std::string chunk, compressed;
  ~Spare() { ZSTD_freeCCtx(static_cast<ZSTD_CCtx*>(zstd)); }
};
thread_local Spare spare;

}  // namespace

Writer::Writer(const std::string& path, Options options)
    : path_(path), tmp_(path + ".tmp"), options_(std::move(options)) {
  fields::require_regular_target(path);
  file_ = std::fopen(tmp_.c_str(), "wb");
  if (file_ == nullptr) throw_file_error(path + ": cannot create the replay file", errno);
  Out h;
  h.str(options_.profile);
  h.str(options_.library);
  try {
    emit(std::string(kMagic, 8));
    emit(record(kHeader, h.b));
  } catch (...) {
    std::fclose(file_);  // the destructor does not run for a constructor that throws
    std::remove(tmp_.c_str());
    throw;
  }
  // Last, so that nothing taken is lost if the constructor throws.
  zstd_ = std::exchange(spare.zstd, nullptr);
  chunk_.b = std::move(spare.chunk);
  chunk_.b.clear();
  compressed_ = std::move(spare.compressed);
}

Writer::~Writer() {
  if (!closed_) {
    try {
      close();
    } catch (const std::exception&) {
      // Destructors must not throw; the caller that wants the error calls close().
    }
  }
  if (file_ != nullptr) {
    std::fclose(file_);  // close() failed: nothing put in place
    std::remove(tmp_.c_str());
  }
  if (spare.zstd == nullptr) {
    spare.zstd = zstd_;
    spare.chunk = std::move(chunk_.b);
    spare.compressed = std::move(compressed_);
  } else {
    ZSTD_freeCCtx(static_cast<ZSTD_CCtx*>(zstd_));
  }
}

void Writer::emit(const char* bytes, std::size_t size, bool data_section) {
  if (std::fwrite(bytes, 1, size, file_) != size)
    throw IoError(path_ + ": write failed at offset " + std::to_string(offset_) + ": " + std::strerror(errno));
  if (data_section) data_crc_ = crc32(bytes, size, data_crc_);
  offset_ += size;
}

std::uint16_t Writer::add_schema(const std::string& name, const std::string& encoding, const std::string& data) {
  Schema s{static_cast<std::uint16_t>(schemas_.size() + 1), name, encoding, data};
  emit(record(kSchema, schema_content(s)));
  schemas_.push_back(s);
  return s.id;
}

std::uint16_t Writer::add_channel(std::uint16_t schema_id, const std::string& topic,
                                  const std::string& message_encoding, const KeyValues& metadata) {
  Channel c{static_cast<std::uint16_t>(channels_.size()), schema_id, topic, message_encoding, metadata};
  emit(record(kChannel, channel_content(c)));
  channels_.push_back(c);
  return c.id;
}

void Writer::write(std::uint16_t channel_id, std::uint64_t log_time, std::uint64_t publish_time,
                   const std::string& data) {
  if (channel_id >= channels_.size())
    throw std::logic_error("mcap::Writer::write: channel " + std::to_string(channel_id) + " was never added");
  if (chunk_.b.empty()) chunk_start_ = chunk_end_ = log_time;
  chunk_start_ = std::min(chunk_start_, log_time);
  chunk_end_ = std::max(chunk_end_, log_time);
  chunk_index_[channel_id].push_back({log_time, chunk_.b.size()});
  // Messages are most of a file: their records are assembled in place in the chunk, one copy of
  // the payload, into a buffer that keeps its capacity from chunk to chunk.
  if (chunk_.b.capacity() < options_.chunk_size) chunk_.b.reserve(options_.chunk_size + 64 * 1024);
  chunk_.u8(kMessage);
  chunk_.u64(2 + 4 + 8 + 8 + data.size());
  chunk_.u16(channel_id);
  chunk_.u32(sequence_[channel_id]++);
  chunk_.u64(log_time);
  chunk_.u64(publish_time);
  chunk_.b += data;

  if (!any_message_) stats_.message_start_time = stats_.message_end_time = log_time;
  any_message_ = true;
  stats_.message_start_time = std::min(stats_.message_start_time, log_time);
  stats_.message_end_time = std::max(stats_.message_end_time, log_time);
  ++stats_.message_count;
  ++stats_.channel_message_counts[channel_id];
  if (chunk_.b.size() >= options_.chunk_size) flush_chunk();
}

void Writer::flush_chunk() {
  const std::string& records = chunk_.b;
  if (records.empty()) return;
  const char* compressed = records.data();
  std::size_t compressed_size = records.size();
  const char* compression = "";
  if (options_.compression == Compression::Zstd) {
    if (zstd_ == nullptr) zstd_ = ZSTD_createCCtx();
    if (zstd_ == nullptr) throw InputError(path_ + ": cannot allocate a zstd context");
    const std::size_t bound = ZSTD_compressBound(records.size());
    if (compressed_.size() < bound) compressed_.resize(bound);
    compressed_size = ZSTD_compressCCtx(static_cast<ZSTD_CCtx*>(zstd_), compressed_.data(), compressed_.size(),
                                        records.data(), records.size(), options_.zstd_level);
    if (ZSTD_isError(compressed_size))
      throw InputError(path_ + ": zstd compression failed: " + ZSTD_getErrorName(compressed_size));
    compressed = compressed_.data();
    compression = "zstd";
  }
  Out c;
  c.u64(chunk_start_);
  c.u64(chunk_end_);
  c.u64(records.size());
  c.u32(crc32(records.data(), records.size()));
  c.str(compression);
  c.u64(compressed_size);
  Out head;
  head.u8(kChunk);
  head.u64(c.b.size() + compressed_size);
  head.b += c.b;
  const std::uint64_t record_size = head.b.size() + compressed_size;
  ChunkIndex index{chunk_start_, chunk_end_, offset_, record_size, {}, 0, compressed_size, records.size()};
  emit(head.b);
  emit(compressed, compressed_size);
  const std::uint64_t index_start = offset_;
  for (const auto& [channel, entries] : chunk_index_) {
    Out m;
    m.u16(channel);
    Out list;
    for (const auto& [t, off] : entries) {
      list.u64(t);
      list.u64(off);
    }
    m.str(list.b);
    index.index_offsets[channel] = offset_;
    emit(record(kMessageIndex, m.b));
  }
  index.index_length = offset_ - index_start;
  chunk_indexes_.push_back(index);
  ++stats_.chunk_count;
  chunk_.b.clear();
  chunk_index_.clear();
  // A finished chunk reaches the file now: a crash later keeps it.
  if (std::fflush(file_) != 0) throw IoError(path_ + ": write failed: " + std::strerror(errno));
}

void Writer::add_attachment(const Attachment& a) {
  Out o;
  o.u64(a.log_time);
  o.u64(a.create_time);
  o.str(a.name);
  o.str(a.media_type);
  o.bytes64(a.data);
  o.u32(crc32(o.b.data(), o.b.size()));
  const std::string rec = record(kAttachment, o.b);
  attachment_indexes_.push_back({offset_, rec.size(), a.log_time, a.create_time, a.data.size(), a.name, a.media_type});
  emit(rec);
  ++stats_.attachment_count;
}

void Writer::add_metadata(const Metadata& m) {
  Out o;
  o.str(m.name);
  o.kv(m.values);
  const std::string rec = record(kMetadata, o.b);
  metadata_indexes_.push_back({offset_, rec.size(), m.name});
  emit(rec);
  ++stats_.metadata_count;
}

std::vector<std::pair<std::uint8_t, std::vector<std::string>>> Writer::summary_groups() {
  std::vector<std::pair<std::uint8_t, std::vector<std::string>>> groups(6);
  groups[0].first = kSchema;
  for (const Schema& s : schemas_) groups[0].second.push_back(schema_content(s));
  groups[1].first = kChannel;
  for (const Channel& c : channels_) groups[1].second.push_back(channel_content(c));
  {
    stats_.schema_count = static_cast<std::uint16_t>(schemas_.size());
    stats_.channel_count = static_cast<std::uint32_t>(channels_.size());
    Out o;
    o.u64(stats_.message_count);
    o.u16(stats_.schema_count);
    o.u32(stats_.channel_count);
    o.u32(stats_.attachment_count);
    o.u32(stats_.metadata_count);
    o.u32(stats_.chunk_count);
    o.u64(stats_.message_start_time);
    o.u64(stats_.message_end_time);
    o.counts(stats_.channel_message_counts);
    groups[2] = {kStatistics, {o.b}};
  }
  groups[3].first = kChunkIndex;
  for (const ChunkIndex& c : chunk_indexes_) {
    Out o;
    o.u64(c.start_time);
    o.u64(c.end_time);
    o.u64(c.offset);
    o.u64(c.length);
    o.counts(c.index_offsets);
    o.u64(c.index_length);
    o.str(options_.compression == Compression::Zstd ? "zstd" : "");
    o.u64(c.compressed_size);
    o.u64(c.uncompressed_size);
    groups[3].second.push_back(o.b);
  }
  groups[4].first = kAttachmentIndex;
  for (const AttachmentIndex& a : attachment_indexes_) {
    Out o;
    o.u64(a.offset);
    o.u64(a.length);
    o.u64(a.log_time);
    o.u64(a.create_time);
    o.u64(a.data_size);
    o.str(a.name);
    o.str(a.media_type);
    groups[4].second.push_back(o.b);
  }
  groups[5].first = kMetadataIndex;
  for (const MetadataIndex& m : metadata_indexes_) {
    Out o;
    o.u64(m.offset);
    o.u64(m.length);
    o.str(m.name);
    groups[5].second.push_back(o.b);
  }
  return groups;
}

void Writer::close() {
  if (closed_) return;
  closed_ = true;
  flush_chunk();
  Out end;
  end.u32(data_crc_);
  emit(record(kDataEnd, end.b), false);

  // Summary: one group per record type, then the offsets of the groups, then the footer.
  const std::uint64_t summary_start = offset_;
  std::string summary;
  std::vector<std::array<std::uint64_t, 3>> groups;  // opcode, start, length
  auto group = [&](std::uint8_t op, const std::vector<std::string>& contents) {
    if (contents.empty()) return;
    const std::uint64_t start = summary_start + summary.size();
    for (const std::string& c : contents) summary += record(op, c);
    groups.push_back({op, start, summary_start + summary.size() - start});
  };
  for (const auto& [op, contents] : summary_groups()) group(op, contents);

  const std::uint64_t summary_offset_start = summary_start + summary.size();
  for (const auto& [op, start, length] : groups) {
    Out o;
    o.u8(static_cast<std::uint8_t>(op));
    o.u64(start);
    o.u64(length);
    summary += record(kSummaryOffset, o.b);
  }
  Out footer;
  footer.u8(kFooter);
  footer.u64(20);
  footer.u64(summary_start);
  footer.u64(summary_offset_start);
  summary += footer.b;
  Out crc;
  crc.u32(crc32(summary.data(), summary.size()));
  summary += crc.b;
  summary.append(kMagic, 8);
  emit(summary, false);
  if (std::fflush(file_) != 0) throw IoError(path_ + ": write failed: " + std::strerror(errno));
  const int closed = std::fclose(std::exchange(file_, nullptr));
  if (closed != 0 || std::rename(tmp_.c_str(), path_.c_str()) != 0) {
    const int err = errno;
    std::remove(tmp_.c_str());
    throw IoError(path_ + ": write failed (" + (closed != 0 ? "closing " : "renaming ") + tmp_ +
                     "): " + std::strerror(err));
  }
}

// ---- Reader ----

namespace {

/// Bounds-checked reads over [pos, end) of a buffer; offsets in errors are absolute file offsets.
struct In {
  const std::string& b;
  std::size_t pos, end;
  const std::string& file;
  std::uint64_t base;  ///< file offset of b[0]; inside a chunk, the chunk record's offset
  const char* what;    ///< the record being read
  bool in_chunk = false;

  [[noreturn]] void fail(const std::string& msg) const {
    if (in_chunk)
      throw FormatError(file, base,
                        std::string(what) + " record at byte " + std::to_string(pos) + " of the chunk's records: " + msg);
    throw FormatError(file, base + pos, std::string(what) + " record: " + msg);
  }
  void need(std::size_t n) const {
    if (end - pos < n)
      fail("field runs past the end of the record (needs " + std::to_string(n) + " bytes, " +
           std::to_string(end - pos) + " left)");
  }
  template <typename T>
  T le() {
    need(sizeof(T));
    T v = 0;
    for (std::size_t i = 0; i < sizeof(T); ++i)
      v = static_cast<T>(v | static_cast<T>(static_cast<T>(static_cast<unsigned char>(b[pos + i])) << (8 * i)));
    pos += sizeof(T);
    return v;
  }
  std::uint8_t u8() { return le<std::uint8_t>(); }
  std::uint16_t u16() { return le<std::uint16_t>(); }
  std::uint32_t u32() { return le<std::uint32_t>(); }
  std::uint64_t u64() { return le<std::uint64_t>(); }
  std::string take(std::uint64_t n) {
    if (n > end - pos)
      fail("length " + std::to_string(n) + " runs past the end of the record (" + std::to_string(end - pos) + " left)");
    std::string s = b.substr(pos, static_cast<std::size_t>(n));
    pos += static_cast<std::size_t>(n);
    return s;
  }
  std::string str() { return take(u32()); }
  KeyValues kv() {
    const std::uint32_t n = u32();
    if (n > end - pos) fail("map length " + std::to_string(n) + " runs past the end of the record");
    In inner{b, pos, pos + n, file, base, what, in_chunk};
    KeyValues m;
    while (inner.pos < inner.end) {
      std::string k = inner.str();
      m[k] = inner.str();
    }
    pos += n;
    return m;
  }
  std::map<std::uint16_t, std::uint64_t> counts() {
    const std::uint32_t n = u32();
    if (n > end - pos || n % 10 != 0) fail("bad map length " + std::to_string(n));
    std::map<std::uint16_t, std::uint64_t> m;
    for (std::uint32_t i = 0; i < n; i += 10) {
      const std::uint16_t k = u16();
      m[k] = u64();
    }
    return m;
  }
};

struct Parser {
  const std::string& bytes;
  const std::string& name;
  const ReadOptions& options;
  File f;
  int chunk_count = 0;
  std::uint64_t decompressed = 0;  ///< uncompressed bytes of the chunks so far

  void keep(Message&& m) {
    ++f.message_count;
    if (options.on_message) options.on_message(m, f);
    else f.messages.push_back(std::move(m));
  }

  // One record at [pos, pos + 9 + len) of buf; returns its opcode and content bounds.
  struct Rec {
    std::uint8_t op;
    std::size_t start, content, end;
  };
  Rec next(const std::string& buf, std::size_t pos, std::size_t limit, std::uint64_t base, const char* where) const {
    // Inside a chunk, base is the chunk's offset and pos counts within its records.
    const std::uint64_t at = base == 0 ? pos : base;
    if (limit - pos < 9)
      throw FormatError(name, at,
                        std::string("truncated: ") + std::to_string(limit - pos) + " bytes left " + where +
                            ", a record header needs 9");
    In h{buf, pos, limit, name, base, "record header"};
    const std::uint8_t op = h.u8();
    const std::uint64_t len = h.u64();
    if (len > limit - h.pos)
      throw FormatError(name, at,
                        std::string("truncated ") + op_name(op) + " record (opcode 0x" + hex(op) + "): its length " +
                            std::to_string(len) + " runs past the end " + where + " (" +
                            std::to_string(limit - h.pos) + " bytes left)");
    return {op, pos, h.pos, h.pos + static_cast<std::size_t>(len)};
  }
  static std::string hex(unsigned v) {
    char buf[8];
    std::snprintf(buf, sizeof buf, "%02x", v);
    return buf;
  }

  Schema schema(In in) {
    Schema s;
    s.id = in.u16();
    s.name = in.str();
    s.encoding = in.str();
    s.data = in.str();
    if (s.id == 0) in.fail("schema id 0 is reserved");
    return s;
  }
  Channel channel(In in) {
    Channel c;
    c.id = in.u16();
    c.schema_id = in.u16();
    c.topic = in.str();
    c.message_encoding = in.str();
    c.metadata = in.kv();
    return c;
  }
  void define(std::map<std::uint16_t, Schema>& schemas, const Schema& s, const In& in) {
    const auto it = schemas.find(s.id);
    if (it != schemas.end() && (it->second.name != s.name || it->second.data != s.data))
      in.fail("schema " + std::to_string(s.id) + " redefined differently");
    schemas[s.id] = s;
  }
  void define(std::map<std::uint16_t, Channel>& channels, const std::map<std::uint16_t, Schema>& schemas,
              const Channel& c, const In& in) {
    if (c.schema_id != 0 && !schemas.count(c.schema_id))
      in.fail("channel " + std::to_string(c.id) + " ('" + c.topic + "') refers to schema " +
              std::to_string(c.schema_id) + ", which is not defined before it");
    const auto it = channels.find(c.id);
    if (it != channels.end() && it->second.topic != c.topic)
      in.fail("channel " + std::to_string(c.id) + " redefined with topic '" + c.topic + "'");
    channels[c.id] = c;
  }
  Message message(In in, const std::map<std::uint16_t, Channel>& channels) {
    Message m;
    m.channel_id = in.u16();
    m.sequence = in.u32();
    m.log_time = in.u64();
    m.publish_time = in.u64();
    m.data = in.take(in.end - in.pos);
    if (!channels.count(m.channel_id))
      in.fail("refers to channel " + std::to_string(m.channel_id) + ", which is not defined before it");
    return m;
  }

  /// A chunk is taken whole or not at all.
  void chunk(In in) {
    const std::uint64_t chunk_offset = in.base + in.pos - 9;
    in.u64();
    in.u64();
    const std::uint64_t size = in.u64();
    const std::uint32_t crc = in.u32();
    const std::string compression = in.str();
    const std::string records = in.take(in.u64());
    if (size > options.max_chunk_bytes)
      in.fail("uncompressed size " + std::to_string(size) + " exceeds the limit of " +
              std::to_string(options.max_chunk_bytes) + " bytes");
    if (size > options.max_decompressed_bytes - std::min(decompressed, options.max_decompressed_bytes))
      in.fail("uncompressed size " + std::to_string(size) + " would take the file's chunks past " +
              std::to_string(options.max_decompressed_bytes) + " bytes in all (" + std::to_string(decompressed) +
              " so far), the limit of one read");
    decompressed += size;
    std::string raw;
    if (compression.empty()) {
      raw = records;
    } else if (compression == "zstd") {
      raw.resize(static_cast<std::size_t>(size));
      const std::size_t n = ZSTD_decompress(raw.data(), raw.size(), records.data(), records.size());
      if (ZSTD_isError(n)) in.fail(std::string("zstd data is damaged: ") + ZSTD_getErrorName(n));
      raw.resize(n);
    } else {
      in.fail("unsupported compression '" + compression + "' (this reader has zstd and none)");
    }
    if (raw.size() != size)
      in.fail("uncompressed size is " + std::to_string(raw.size()) + " bytes, the record says " + std::to_string(size));
    if (crc != 0 && crc32(raw.data(), raw.size()) != crc)
      in.fail("CRC mismatch (stored " + std::to_string(crc) + ", computed " +
              std::to_string(crc32(raw.data(), raw.size())) + ")");
    auto schemas = f.schemas;
    auto channels = f.channels;
    std::vector<Message> messages;
    std::size_t pos = 0;
    while (pos < raw.size()) {
      const Rec r = next(raw, pos, raw.size(), chunk_offset, "inside the chunk");
      In rin{raw, r.content, r.end, name, chunk_offset, op_name(r.op), true};
      if (r.op == kSchema) define(schemas, schema(rin), rin);
      else if (r.op == kChannel) define(channels, schemas, channel(rin), rin);
      else if (r.op == kMessage) messages.push_back(message(rin, channels));
      else if (r.op < 0x80)
        rin.fail("not allowed inside a chunk");
      pos = r.end;
    }
    f.schemas = std::move(schemas);
    f.channels = std::move(channels);
    for (Message& m : messages) keep(std::move(m));
    ++chunk_count;
  }

  Attachment attachment(In in) {
    const std::size_t start = in.pos;
    Attachment a;
    a.log_time = in.u64();
    a.create_time = in.u64();
    a.name = in.str();
    a.media_type = in.str();
    a.data = in.take(in.u64());
    const std::uint32_t computed = crc32(in.b.data() + start, in.pos - start);
    const std::uint32_t crc = in.u32();
    if (crc != 0 && crc != computed)
      in.fail("attachment '" + a.name + "': CRC mismatch (stored " + std::to_string(crc) + ", computed " +
              std::to_string(computed) + ")");
    return a;
  }

  Statistics statistics(In in) {
    Statistics s;
    s.message_count = in.u64();
    s.schema_count = in.u16();
    s.channel_count = in.u32();
    s.attachment_count = in.u32();
    s.metadata_count = in.u32();
    s.chunk_count = in.u32();
    s.message_start_time = in.u64();
    s.message_end_time = in.u64();
    s.channel_message_counts = in.counts();
    return s;
  }

  void run() {
    if (bytes.size() > options.max_file_bytes)
      throw FormatError(name, 0, "file is " + std::to_string(bytes.size()) + " bytes, over the limit of " +
                                     std::to_string(options.max_file_bytes));
    if (bytes.size() < 8 || bytes.compare(0, 5, kMagic, 5) != 0)
      throw FormatError(name, 0, "not an MCAP file (bad magic)");
    if (bytes[5] != '0' || bytes.compare(6, 2, kMagic + 6, 2) != 0)
      throw FormatError(name, 5, std::string("unsupported MCAP major version '") + bytes[5] + "' (this reader has 0)");
    std::size_t pos = 8;
    bool data_end = false;
    const std::size_t limit = bytes.size();
    // Records until the footer; the data section and then the summary.
    for (bool first = true;; first = false) {
      const Rec r = next(bytes, pos, limit, 0, "of the file (no footer: the writer did not finish)");
      In in{bytes, r.content, r.end, name, 0, op_name(r.op)};
      if (first && r.op != kHeader) in.fail("the first record must be a Header");
      switch (r.op) {
        case kHeader:
          if (!first) in.fail("a second Header");
          f.profile = in.str();
          f.library = in.str();
          break;
        case kSchema: define(f.schemas, schema(in), in); break;
        case kChannel: define(f.channels, f.schemas, channel(in), in); break;
        case kMessage:
          if (data_end) in.fail("message in the summary section");
          keep(message(in, f.channels));
          break;
        case kChunk:
          if (data_end) in.fail("chunk in the summary section");
          chunk(in);
          break;
        case kAttachment: f.attachments.push_back(attachment(in)); break;
        case kMetadata: {
          Metadata m;
          m.name = in.str();
          m.values = in.kv();
          f.metadata.push_back(m);
          break;
        }
        case kDataEnd: {
          if (data_end) in.fail("a second Data End");
          const std::uint32_t crc = in.u32();
          const std::uint32_t computed = crc32(bytes.data(), r.start);
          if (crc != 0 && crc != computed)
            in.fail("data section CRC mismatch (stored " + std::to_string(crc) + ", computed " +
                    std::to_string(computed) + ")");
          data_end = true;
          break;
        }
        case kStatistics:
          f.statistics = statistics(in);
          f.has_statistics = true;
          break;
        case kFooter: {
          const std::uint64_t summary_start = in.u64();
          in.u64();
          const std::size_t crc_end = in.pos;
          const std::uint32_t crc = in.u32();
          if (summary_start != 0 && crc != 0) {
            if (summary_start > r.start) in.fail("summary_start " + std::to_string(summary_start) + " is past the footer");
            const std::uint32_t computed =
                crc32(bytes.data() + summary_start, crc_end - static_cast<std::size_t>(summary_start));
            if (crc != computed)
              in.fail("summary CRC mismatch (stored " + std::to_string(crc) + ", computed " + std::to_string(computed) +
                      ")");
          }
          if (limit - r.end != 8 || bytes.compare(r.end, 8, kMagic, 8) != 0)
            throw FormatError(name, r.end, "the footer must be followed by the closing magic and nothing else");
          check_summary(r.end);
          return;
        }
        default: break;  // indexes are rebuilt from the records; private records (>= 0x80) are skipped
      }
      pos = r.end;
    }
  }

  void check_summary(std::uint64_t at) {
    f.chunks = chunk_count;
    if (!f.has_statistics) return;
    const Statistics& s = f.statistics;
    if (s.message_count != f.message_count)
      throw FormatError(name, at, "Statistics say " + std::to_string(s.message_count) + " messages, the file holds " +
                                      std::to_string(f.message_count));
    if (s.chunk_count != static_cast<std::uint32_t>(chunk_count))
      throw FormatError(name, at, "Statistics say " + std::to_string(s.chunk_count) + " chunks, the file holds " +
                                      std::to_string(chunk_count));
    if (s.attachment_count != f.attachments.size())
      throw FormatError(name, at, "Statistics say " + std::to_string(s.attachment_count) +
                                      " attachments, the file holds " + std::to_string(f.attachments.size()));
  }
};

}  // namespace

File read_bytes(const std::string& bytes, const std::string& name, const ReadOptions& options) {
  Parser p{bytes, name, options, {}, 0};
  try {
    p.run();
  } catch (const FormatError& e) {
    if (!options.salvage) throw;
    p.f.complete = false;
    p.f.chunks = p.chunk_count;
    p.f.salvage_note = std::string(e.what()) + "; kept the " + std::to_string(p.chunk_count) +
                       " complete chunk(s) and " + std::to_string(p.f.message_count) + " message(s) before it";
  }
  return std::move(p.f);
}

File read_file(const std::string& path, const ReadOptions& options) {
  const std::uint64_t size = fields::regular_file_size(path, "the replay file");
  if (size > options.max_file_bytes)
    throw FormatError(path, 0, "file is " + std::to_string(size) + " bytes, over the limit of " +
                                   std::to_string(options.max_file_bytes));
  return read_bytes(fields::read_file(path, "the replay file", options.max_file_bytes), path, options);
}

}  // namespace catchsim::mcap
