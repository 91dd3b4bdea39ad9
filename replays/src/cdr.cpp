#include "catchsim/replays/cdr.hpp"

#include <cstdio>
#include <cstring>
#include <set>
#include <utility>

namespace catchsim::cdr {
namespace {

/// Bytes a TransformStamped takes at the least: stamp, two empty strings' lengths, seven float64.
constexpr std::size_t kMinTransformStamped = 8 + 4 + 4 + 7 * 8;
/// Trailing bytes allowed after the last field: writers pad the payload to a multiple of 4.
constexpr std::size_t kMaxTrailing = 3;

/// Reads one message, keeping the path of the field being read for the messages.
class In {
 public:
  In(const std::string& bytes, const char* type) : b_(bytes), type_(type) {
    if (b_.size() < 4)
      fail(0, "encapsulation", "a message needs its 4-byte encapsulation header, got " + std::to_string(b_.size()) +
                                   " byte" + (b_.size() == 1 ? "" : "s"));
    const unsigned kind = byte(0) << 8 | byte(1);
    if (kind == 0x0001) {
      big_ = false;
    } else if (kind == 0x0000) {
      big_ = true;
    } else {
      char hex[8];
      std::snprintf(hex, sizeof hex, "0x%04x", kind);
      fail(0, "encapsulation",
           std::string("representation ") + hex +
               (kind == 2 || kind == 3 ? " is parameter-list CDR"
                : kind >= 6 && kind <= 11 ? " is XCDR version 2"
                                          : " is not one of CDR") +
               "; this reader takes plain CDR, 0x0000 (big-endian) or 0x0001 (little-endian)");
    }
    pos_ = 4;
  }

  [[noreturn]] void fail(std::size_t at, const std::string& field, const std::string& what) const {
    throw InputError(std::string("CDR ") + type_ + ": offset " + std::to_string(at) + ": " + prefix_ + field + ": " +
                     what);
  }

  /// Names the fields read until it is destroyed as members of `name`.
  class Scope {
   public:
    Scope(In& in, const std::string& name) : in_(in), size_(in.prefix_.size()) { in_.prefix_ += name + "."; }
    ~Scope() { in_.prefix_.resize(size_); }
    Scope(const Scope&) = delete;
    Scope& operator=(const Scope&) = delete;

   private:
    In& in_;
    std::size_t size_;
  };

  std::uint32_t u32(const char* field) { return static_cast<std::uint32_t>(unsigned_of(4, field)); }
  std::int32_t i32(const char* field) {
    const std::uint32_t u = u32(field);
    std::int32_t v;
    std::memcpy(&v, &u, sizeof v);
    return v;
  }
  double f64(const char* field) {
    const std::uint64_t u = unsigned_of(8, field);
    double v;
    std::memcpy(&v, &u, sizeof v);
    return v;
  }

  std::string str(const char* field) {
    aligned(4, field);
    const std::size_t at = pos_;
    const std::uint32_t n = u32(field);
    if (n == 0) return "";  // some writers give an empty string no NUL
    if (n > left())
      fail(at, field,
           "string length " + std::to_string(n) + " is more than the " + std::to_string(left()) + " bytes left");
    const std::string s = b_.substr(pos_, n - 1);
    if (b_[pos_ + n - 1] != '\0')
      fail(at, field, "string of length " + std::to_string(n) + " does not end in a NUL");
    if (s.find('\0') != std::string::npos) fail(at, field, "string of length " + std::to_string(n) + " holds a NUL");
    pos_ += n;
    return s;
  }

  /// A sequence's count, refused when its elements (each at least `min_size` bytes) cannot fit.
  std::uint32_t count(const char* field, std::size_t min_size) {
    aligned(4, field);
    const std::size_t at = pos_;
    const std::uint32_t n = u32(field);
    if (n > left() / min_size)
      fail(at, field,
           "sequence count " + std::to_string(n) + " needs at least " + std::to_string(min_size) +
               " bytes each, only " + std::to_string(left()) + " bytes are left");
    return n;
  }

  void finish() {
    if (left() > kMaxTrailing)
      fail(pos_, "end", std::to_string(left()) + " bytes after the last field (at most " +
                            std::to_string(kMaxTrailing) + " of padding are allowed)");
  }

 private:
  const std::string& b_;
  const char* type_;
  std::string prefix_;
  std::size_t pos_ = 0;
  bool big_ = false;

  unsigned byte(std::size_t i) const { return static_cast<unsigned char>(b_[i]); }
  std::size_t left() const { return b_.size() - pos_; }

  /// Skips the padding before a primitive of `size` bytes.
  void aligned(std::size_t size, const char* field) {
    const std::size_t pad = (size - (pos_ - 4) % size) % size;
    if (pad > left()) fail(pos_, field, "the message ends inside the padding before it");
    pos_ += pad;
  }

  std::uint64_t unsigned_of(std::size_t size, const char* field) {
    aligned(size, field);
    if (size > left())
      fail(pos_, field,
           "needs " + std::to_string(size) + " bytes, only " + std::to_string(left()) + " left (the message is cut short)");
    std::uint64_t v = 0;
    for (std::size_t i = 0; i < size; ++i) {
      const std::uint64_t b = byte(pos_ + i);
      v |= big_ ? b << (8 * (size - 1 - i)) : b << (8 * i);
    }
    pos_ += size;
    return v;
  }
};

class Out {
 public:
  explicit Out(Endian endian) : big_(endian == Endian::Big) {
    b_.push_back('\0');
    b_.push_back(big_ ? '\0' : '\1');
    b_.append(2, '\0');
  }
  void u32(std::uint32_t v) { put(v, 4); }
  void i32(std::int32_t v) {
    std::uint32_t u;
    std::memcpy(&u, &v, sizeof u);
    put(u, 4);
  }
  void f64(double v) {
    std::uint64_t u;
    std::memcpy(&u, &v, sizeof u);
    put(u, 8);
  }
  void str(const std::string& s) {
    if (s.size() >= 0xffffffffu || s.find('\0') != std::string::npos)
      throw InputError("CDR: a string must be shorter than 4 GiB and hold no NUL");
    u32(static_cast<std::uint32_t>(s.size() + 1));
    b_ += s;
    b_.push_back('\0');
  }
  std::string take() { return std::move(b_); }

 private:
  std::string b_;
  bool big_;

  void put(std::uint64_t v, std::size_t size) {
    while ((b_.size() - 4) % size != 0) b_.push_back('\0');
    for (std::size_t i = 0; i < size; ++i)
      b_.push_back(static_cast<char>((v >> (8 * (big_ ? size - 1 - i : i))) & 0xff));
  }
};

// ---- The fields of each type, in order ----

void read(In& in, Time& m) {
  m.sec = in.i32("sec");
  m.nanosec = in.u32("nanosec");
}
void write(Out& o, const Time& m) {
  o.i32(m.sec);
  o.u32(m.nanosec);
}

void read(In& in, Header& m) {
  {
    In::Scope s(in, "stamp");
    read(in, m.stamp);
  }
  m.frame_id = in.str("frame_id");
}
void write(Out& o, const Header& m) {
  write(o, m.stamp);
  o.str(m.frame_id);
}

void read(In& in, Point& m) {
  m.x = in.f64("x");
  m.y = in.f64("y");
  m.z = in.f64("z");
}
void write(Out& o, const Point& m) {
  o.f64(m.x);
  o.f64(m.y);
  o.f64(m.z);
}

void read(In& in, Quaternion& m) {
  m.x = in.f64("x");
  m.y = in.f64("y");
  m.z = in.f64("z");
  m.w = in.f64("w");
}
void write(Out& o, const Quaternion& m) {
  o.f64(m.x);
  o.f64(m.y);
  o.f64(m.z);
  o.f64(m.w);
}

template <class T>
void read_member(In& in, const char* name, T& m) {
  In::Scope s(in, name);
  read(in, m);
}

void read(In& in, PointStamped& m) {
  read_member(in, "header", m.header);
  read_member(in, "point", m.point);
}
void write(Out& o, const PointStamped& m) {
  write(o, m.header);
  write(o, m.point);
}

void read(In& in, PoseStamped& m) {
  read_member(in, "header", m.header);
  In::Scope s(in, "pose");
  read_member(in, "position", m.pose.position);
  read_member(in, "orientation", m.pose.orientation);
}
void write(Out& o, const PoseStamped& m) {
  write(o, m.header);
  write(o, m.pose.position);
  write(o, m.pose.orientation);
}

void read(In& in, TransformStamped& m) {
  read_member(in, "header", m.header);
  m.child_frame_id = in.str("child_frame_id");
  In::Scope s(in, "transform");
  read_member(in, "translation", m.transform.translation);
  read_member(in, "rotation", m.transform.rotation);
}
void write(Out& o, const TransformStamped& m) {
  write(o, m.header);
  o.str(m.child_frame_id);
  write(o, m.transform.translation);
  write(o, m.transform.rotation);
}

void read(In& in, TFMessage& m) {
  const std::uint32_t n = in.count("transforms", kMinTransformStamped);
  m.transforms.assign(n, TransformStamped{});
  for (std::uint32_t i = 0; i < n; ++i) read_member(in, ("transforms[" + std::to_string(i) + "]").c_str(), m.transforms[i]);
}
void write(Out& o, const TFMessage& m) {
  if (m.transforms.size() > 0xffffffffu) throw InputError("CDR: a sequence must hold fewer than 2^32 elements");
  o.u32(static_cast<std::uint32_t>(m.transforms.size()));
  for (const TransformStamped& t : m.transforms) write(o, t);
}

template <class T>
std::string encode_message(const T& m, Endian endian) {
  Out o(endian);
  write(o, m);
  return o.take();
}

template <class T>
void decode_message(const std::string& bytes, const char* type, T& m) {
  In in(bytes, type);
  read(in, m);
  in.finish();
}

// ---- The .msg definitions ----

struct Definition {
  const char* name;  ///< "pkg/Type", as a definition names the types it uses
  const char* text;
  std::vector<const char*> uses;
};

const std::vector<Definition>& definitions() {
  static const std::vector<Definition> defs = {
      {"builtin_interfaces/Time", "int32 sec\nuint32 nanosec\n", {}},
      {"std_msgs/Header", "builtin_interfaces/Time stamp\nstring frame_id\n", {"builtin_interfaces/Time"}},
      {"geometry_msgs/Point", "float64 x\nfloat64 y\nfloat64 z\n", {}},
      {"geometry_msgs/Vector3", "float64 x\nfloat64 y\nfloat64 z\n", {}},
      {"geometry_msgs/Quaternion", "float64 x 0\nfloat64 y 0\nfloat64 z 0\nfloat64 w 1\n", {}},
      {"geometry_msgs/Pose", "Point position\nQuaternion orientation\n",
       {"geometry_msgs/Point", "geometry_msgs/Quaternion"}},
      {"geometry_msgs/Transform", "Vector3 translation\nQuaternion rotation\n",
       {"geometry_msgs/Vector3", "geometry_msgs/Quaternion"}},
      {"geometry_msgs/PointStamped", "std_msgs/Header header\nPoint point\n",
       {"std_msgs/Header", "geometry_msgs/Point"}},
      {"geometry_msgs/PoseStamped", "std_msgs/Header header\nPose pose\n", {"std_msgs/Header", "geometry_msgs/Pose"}},
      {"geometry_msgs/TransformStamped", "std_msgs/Header header\nstring child_frame_id\nTransform transform\n",
       {"std_msgs/Header", "geometry_msgs/Transform"}},
      {"tf2_msgs/TFMessage", "geometry_msgs/TransformStamped[] transforms\n", {"geometry_msgs/TransformStamped"}},
  };
  return defs;
}

const Definition* find_definition(const std::string& name) {
  for (const Definition& d : definitions())
    if (name == d.name) return &d;
  return nullptr;
}

/// The types `d` uses, depth first in field order, each once.
void add_uses(const Definition& d, std::set<std::string>& seen, std::string& out) {
  for (const char* use : d.uses) {
    if (!seen.insert(use).second) continue;
    const Definition& u = *find_definition(use);
    out += "================================================================================\nMSG: ";
    out += u.name;
    out += "\n";
    out += u.text;
    add_uses(u, seen, out);
  }
}

}  // namespace

std::string encode(const Time& m, Endian endian) { return encode_message(m, endian); }
std::string encode(const Header& m, Endian endian) { return encode_message(m, endian); }
std::string encode(const PointStamped& m, Endian endian) { return encode_message(m, endian); }
std::string encode(const PoseStamped& m, Endian endian) { return encode_message(m, endian); }
std::string encode(const TransformStamped& m, Endian endian) { return encode_message(m, endian); }
std::string encode(const TFMessage& m, Endian endian) { return encode_message(m, endian); }

void decode(const std::string& bytes, Time& m) { decode_message(bytes, kTime, m); }
void decode(const std::string& bytes, Header& m) { decode_message(bytes, kHeader, m); }
void decode(const std::string& bytes, PointStamped& m) { decode_message(bytes, kPointStamped, m); }
void decode(const std::string& bytes, PoseStamped& m) { decode_message(bytes, kPoseStamped, m); }
void decode(const std::string& bytes, TransformStamped& m) { decode_message(bytes, kTransformStamped, m); }
void decode(const std::string& bytes, TFMessage& m) { decode_message(bytes, kTFMessage, m); }

std::string ros2msg_definition(const std::string& type) {
  // "pkg/msg/Type" as the schema names it, "pkg/Type" as definitions name each other.
  const std::size_t slash = type.find("/msg/");
  const Definition* d =
      slash == std::string::npos ? nullptr : find_definition(type.substr(0, slash) + "/" + type.substr(slash + 5));
  if (d == nullptr)
    throw InputError("ROS 2 message type '" + type + "': catchsim knows only " + kTime + ", " + kHeader + ", " +
                     kPointStamped + ", " + kPoseStamped + ", " + kTransformStamped + " and " + kTFMessage);
  std::string out = d->text;
  std::set<std::string> seen;
  add_uses(*d, seen, out);
  return out;
}

}  // namespace catchsim::cdr
