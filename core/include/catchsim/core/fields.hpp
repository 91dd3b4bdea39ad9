#pragma once
/// One field list per configuration struct (Drake's `Serialize(Archive*)` idea). A struct names its
/// fields once, in `void fields(fields::Archive& a)`, with each field's key, range and whether it
/// is required; JSON writing, strict JSON reading, validation and flattening (for comparisons and
/// printing) all walk that one list, so they cannot disagree.
///
///   void MocapParams::fields(fields::Archive& a) {
///     a.number("rate_hz", rate_hz, fields::positive());
///     a.vector3("bias", bias_W, fields::closed(-1.0, 1.0));
///   }
///
/// Keys nest with '.' and index with [i] in messages: "mocap.rate_hz", "joints[3].qd_max_deg".

#include "catchsim/core/errors.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace catchsim::fields {

/// What a number may be: finite, and within lo..hi with each end open or closed.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;

  bool contains(double v) const;
  /// "finite", "finite and > 0", "finite and >= 0", "finite and <= 5", "in [0, 1]", "in (0, 10]".
  std::string describe() const;
};

inline Range finite() { return {}; }
inline Range positive() { return {0.0, std::numeric_limits<double>::infinity(), true, false}; }
inline Range non_negative() { return {0.0, std::numeric_limits<double>::infinity(), false, false}; }
inline Range closed(double lo, double hi) { return {lo, hi, false, false}; }
/// (lo, hi]
inline Range above_up_to(double lo, double hi) { return {lo, hi, true, false}; }

/// Whether a reader requires the field. In an overriding read (Mode::Overrides) none is required.
/// An optional field given as JSON null is absent.
enum class Need { Required, Optional };

class Archive;
using FieldList = std::function<void(Archive&)>;

/// The visitor a field list is walked with. An empty key inside a list element means the element
/// itself (a list of number pairs: `numbers("", xy, 2)`).
class Archive {
 public:
  virtual ~Archive() = default;

  /// `scale` converts the file's unit to the struct's, value = file value * scale (degrees to
  /// radians); the range applies to the file's value.
  virtual void number(std::string_view key, double& v, const Range& range = {}, Need need = Need::Required,
                      double scale = 1.0) = 0;
  /// Exactly n numbers, each within the range.
  virtual void numbers(std::string_view key, double* v, std::size_t n, const Range& range = {},
                       Need need = Need::Required, double scale = 1.0) = 0;
  /// Any number of numbers, each within the range (a reader sets the size from the file).
  virtual void number_list(std::string_view key, std::vector<double>& v, const Range& range = {},
                           Need need = Need::Required) {
    numbers(key, v.data(), v.size(), range, need);
  }
  virtual void integer64(std::string_view key, long long& v, long long lo, long long hi, Need need = Need::Required) = 0;
  virtual void unsigned64(std::string_view key, std::uint64_t& v, Need need = Need::Required) = 0;
  virtual void boolean(std::string_view key, bool& v, Need need = Need::Required) = 0;
  /// A string; with `allowed` non-empty, one of those.
  virtual void text(std::string_view key, std::string& v, Need need = Need::Required,
                    const std::vector<std::string>& allowed = {}) = 0;
  virtual void texts(std::string_view key, std::vector<std::string>& v, Need need = Need::Required) = 0;
  /// A nested object. With `present`: a reader sets it to whether the object was there, a writer
  /// writes the object only when it is true, and the other archives visit it only then.
  virtual void nested(std::string_view key, const FieldList& fields, Need need = Need::Required,
                      bool* present = nullptr) = 0;
  /// A nested object read as a patch: every field in it is optional, whatever the mode (a partial
  /// configuration inside a strict file). Writers, validators and flatteners treat it as nested().
  virtual void patch(std::string_view key, const FieldList& fields) = 0;
  /// A list of between min_size and max_size elements; a reader sets `size` from the file before
  /// visiting element 0.
  virtual void sequence(std::string_view key, std::size_t& size, std::size_t min_size, std::size_t max_size,
                        const std::function<void(std::size_t, Archive&)>& element, Need need = Need::Required) = 0;
  /// A key the struct may not hold as it stands (a setting another field makes meaningless): a
  /// reader fails naming it and `why` when the file has it; the other archives ignore it.
  virtual void refuse(std::string_view /*key*/, const std::string& /*why*/) {}
  /// True while a field list fills its struct from a file.
  virtual bool reading() const { return false; }
  /// True while it fills it from a complete file (Mode::Strict), where a missing optional field
  /// can mean an older format rather than "keep what is there".
  virtual bool reading_whole() const { return false; }

  void vector3(std::string_view key, Eigen::Vector3d& v, const Range& range = {}, Need need = Need::Required) {
    numbers(key, v.data(), 3, range, need);
  }
  template <class Int>
  void integer(std::string_view key, Int& v, long long lo, long long hi, Need need = Need::Required) {
    long long x = static_cast<long long>(v);
    integer64(key, x, lo, hi, need);
    v = static_cast<Int>(x);
  }
  /// A struct with its own `fields(Archive&)`.
  template <class T>
  void object(std::string_view key, T& sub, Need need = Need::Required) {
    nested(key, [&](Archive& a) { sub.fields(a); }, need);
  }
  /// An enum written as one of its names.
  template <class E>
  void enumeration(std::string_view key, E& v, std::initializer_list<std::pair<const char*, E>> names,
                   Need need = Need::Required) {
    enumeration<E, std::initializer_list<std::pair<const char*, E>>>(key, v, names, need);
  }
  /// The same with the names in a table of (name, value) pairs, the one an enum keeps beside it.
  template <class E, class Names>
  void enumeration(std::string_view key, E& v, const Names& names, Need need = Need::Required) {
    std::string name;
    std::vector<std::string> allowed;
    for (const auto& [n, e] : names) {
      allowed.emplace_back(n);
      if (e == v) name = n;
    }
    text(key, name, need, allowed);
    for (const auto& [n, e] : names)
      if (name == n) v = e;
  }
  /// A list of structs with their own `fields(Archive&)`.
  template <class T>
  void objects(std::string_view key, std::vector<T>& v, std::size_t min_size = 0,
               std::size_t max_size = std::numeric_limits<std::size_t>::max(), Need need = Need::Required) {
    std::size_t n = v.size();
    sequence(key, n, min_size, max_size, [&](std::size_t i, Archive& a) {
      if (v.size() <= i) v.resize(i + 1);
      v[i].fields(a);
    }, need);
    v.resize(n);
  }
};

/// How a reader treats fields the file leaves out.
enum class Mode {
  Strict,     ///< every Required field must be present
  Overrides,  ///< missing fields keep their current values (scenario files, patches)
};

/// The fields as one JSON object, in field-list order; indent < 0 writes one line.
std::string write_json(const FieldList& fields, int indent = -1);
/// How deep a JSON document read here may nest: catchsim's own files nest under ten levels.
constexpr int kMaxJsonDepth = 64;
/// Reads a JSON object (text) into the fields. A malformed document, one nested deeper than
/// kMaxJsonDepth, a key twice in one object, an unknown key, a wrong type, a missing required
/// field or a value outside its range is an InputError "where: path: what"; a bad value is shown
/// cut to about 100 bytes.
void read_json(const std::string& text, const std::string& where, const FieldList& fields, Mode mode = Mode::Strict);
/// The JSON Schema of what read_json accepts in Mode::Strict: each field's type, its range, array
/// sizes, allowed strings, required keys, and no others. Walks the fields as a writer does; a
/// sequence's element schema comes from element 0, so pass a struct its lists may grow in.
std::string json_schema(const FieldList& fields, const std::string& title, const std::string& description = "");
/// Checks every value against its field's range, bounds and choices: InputError
/// "what: path: must be finite and > 0, got -1".
void validate(const FieldList& fields, const std::string& what);

/// Every value as (path, text), in field-list order, numbers with all their digits.
using Flat = std::vector<std::pair<std::string, std::string>>;
Flat flatten(const FieldList& fields);
/// The fields as a CSV header (their paths) and as a CSV row (their values: numbers in their
/// shortest exact form, text as it is), in field-list order; each cell as csv_cell makes it.
std::string csv_header(const FieldList& fields);
std::string csv_row(const FieldList& fields);
/// A CSV cell (RFC 4180): as it is, or in double quotes with each quote doubled when it holds a
/// comma, a quote or a line break.
std::string csv_cell(std::string_view text);
struct Difference {
  std::string path, a, b;  ///< "(absent)" for a field only one side has
};
/// Every field whose value differs, in field-list order; a field only one side has counts.
std::vector<Difference> differences(const Flat& a, const Flat& b);
/// The first of them.
std::optional<Difference> first_difference(const Flat& a, const Flat& b);

/// The JSON object {"a":{"b":VALUE}} that sets the field at `path` "a.b" to `value_json` when read
/// in Mode::Overrides: how a flag, a sweep parameter or a keyword sets one field through its
/// struct's field list, as a scenario file would. InputError "where: ..." (with the path as its
/// field) for a path that is not names joined by dots.
std::string path_patch(const std::string& path, const std::string& value_json, const std::string& where);
/// The same for a path that indexes a list ("cameras[0].rate_hz"): every field as `fields` holds
/// it now, with the one at `path` set, so that a list's element changes and not the list.
/// InputError "where: path: ..." for a name or index that is not there.
std::string path_set(const FieldList& fields, const std::string& path, const std::string& value_json,
                     const std::string& where);

/// A value given as text (a flag's, a sweep parameter's) as JSON: a number, true, false, or a JSON
/// array or object as it is; anything else a JSON string, so that a field of another type names
/// the value it refuses.
std::string value_json(const std::string& text);
/// Whether `field` is `path` or a field inside it ("mocap.bias[2]" within "mocap.bias").
bool within_path(const std::string& field, const std::string& path);

/// The keys of a JSON object (text), to tell what kind of file it is; InputError "where: ..." when
/// it is not valid JSON or not an object.
std::vector<std::string> top_level_keys(const std::string& text, const std::string& where);

/// Where text stops being UTF-8 (a byte offset), or npos when all of it is: JSON holds only UTF-8,
/// so text bound for a JSON file (a manifest, a replay's header) is checked before it is written.
std::size_t invalid_utf8_at(std::string_view text);
/// Text for a message: quoted as JSON, cut to about 100 bytes with "..." (never inside a UTF-8
/// sequence), as every reader here shows a bad value.
std::string shown_text(std::string_view text);
/// Text for a message that quotes it its own way ('ds:dx=...'): as it is, cut to about 100 bytes
/// with "..." as shown_text cuts it.
std::string shown_word(std::string_view text);
/// The text with each byte that is not UTF-8 shown as \xNN, for messages.
std::string printable_utf8(std::string_view text);
/// InputError "where: 'text' is not UTF-8 text (byte 0xNN at offset K), which JSON cannot hold".
void require_utf8(std::string_view text, const std::string& where);

/// A file's bytes; InputError naming it when it cannot be read, is not a regular file (a
/// directory, a device such as /dev/zero, a FIFO: each refused, never read or waited on), or
/// exceeds max_bytes.
std::string read_file(const std::string& path, const std::string& what, std::uint64_t max_bytes = 64ull << 20);
/// The size of the regular file at path, for readers that stream it; refused as read_file does.
std::uint64_t regular_file_size(const std::string& path, const std::string& what);
/// One word of a POSIX shell command: as it is when it holds only characters no shell treats
/// specially, else in single quotes (each ' as '\''), so that a command printed for pasting runs
/// what it names and nothing else.
std::string shell_quoted(std::string_view word);
/// A name a data file gives to a file of catchsim's own (a golden case's replay, a shipped ball):
/// letters, digits, '_', '-' and '.', not starting with '.', at most 100 bytes, so that it can
/// name no other place; InputError "where: ..." otherwise.
void require_plain_name(const std::string& name, const std::string& where);
/// `relative`, a path a data file gives, taken under `dir` with links resolved; InputError
/// "where: ..." when it is absolute or leads out of `dir` (a data file names only what is beside it).
std::string confined_path(const std::string& dir, const std::string& relative, const std::string& where);
/// InputError naming `path` when something that is not a regular file is there (a directory, a
/// device): a write renamed over it would replace it (as root, /dev/zero once).
void require_regular_target(const std::string& path);
/// A file written as a stream through a temporary beside it (PATH.tmp) and put in place by
/// commit(), so that a reader never sees half of it and a large output is never held whole.
/// Without commit() (an error, an exception) the temporary is removed and PATH left as it was.
class FileWriter {
 public:
  /// InputError when `path` is not a regular file where one exists (a directory, a device).
  explicit FileWriter(std::string path);
  ~FileWriter();
  FileWriter(const FileWriter&) = delete;
  FileWriter& operator=(const FileWriter&) = delete;
  std::ostream& stream() { return out_; }
  /// InputError naming the file when a write failed (a full disk) or it cannot be put in place.
  void commit();

 private:
  std::string path_, tmp_;
  std::ofstream out_;
  bool done_ = false;
};
/// Writes a file whole through a FileWriter.
void write_file(const std::string& path, const std::string& text);

template <class T>
FieldList of(const T& v) {
  // Writers and validators only read; readers are given a non-const struct.
  return [&v](Archive& a) { const_cast<T&>(v).fields(a); };
}
template <class T>
std::string to_json(const T& v, int indent = -1) {
  return write_json(of(v), indent);
}
template <class T>
void from_json(const std::string& text, const std::string& where, T& v, Mode mode = Mode::Strict) {
  read_json(text, where, of(v), mode);
}

}  // namespace catchsim::fields
