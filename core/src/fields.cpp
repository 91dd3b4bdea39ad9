#include "catchsim/core/fields.hpp"

#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <utility>

namespace catchsim::fields {
namespace {

using nlohmann::json;
using nlohmann::ordered_json;

std::string join_key(const std::string& path, std::string_view key) {
  if (key.empty()) return path;
  return path.empty() ? std::string(key) : path + "." + std::string(key);
}
std::string indexed(const std::string& path, std::size_t i) { return path + "[" + std::to_string(i) + "]"; }

/// `"a"`, `"a" or "b"`, `"a", "b" or "c"`.
std::string one_of(const std::vector<std::string>& allowed) {
  std::string s;
  for (std::size_t i = 0; i < allowed.size(); ++i) {
    if (i > 0) s += i + 1 == allowed.size() ? " or " : ", ";
    s += "\"" + allowed[i] + "\"";
  }
  return s;
}
bool allowed_value(const std::vector<std::string>& allowed, const std::string& v) {
  if (allowed.empty()) return true;
  for (const std::string& a : allowed)
    if (a == v) return true;
  return false;
}
std::string integer_bounds(long long lo, long long hi) {
  if (hi == std::numeric_limits<long long>::max()) return "an integer >= " + std::to_string(lo);
  return "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
}
std::string size_bounds(std::size_t lo, std::size_t hi) {
  if (lo == hi) return std::to_string(lo) + " entries";
  if (hi == std::numeric_limits<std::size_t>::max()) return "at least " + std::to_string(lo) + " entries";
  return "between " + std::to_string(lo) + " and " + std::to_string(hi) + " entries";
}

// ---------------------------------------------------------------------------------------------
// Writing: JSON text in field-list order, straight into a string (objects one key a line when
// indented, lists of scalars on one line).

/// Length of the UTF-8 sequence that starts at text[i] (RFC 3629: no overlong forms, no
/// surrogates, nothing above U+10FFFF, as the JSON reader demands), or 0 when none does.
std::size_t utf8_sequence(std::string_view text, std::size_t i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned c = byte(i);
  if (c < 0x80) return 1;
  std::size_t n = 0;
  unsigned lo = 0x80, hi = 0xBF;  // the allowed range of the second byte
  if (c >= 0xC2 && c <= 0xDF) n = 2;
  else if (c == 0xE0) n = 3, lo = 0xA0;
  else if (c >= 0xE1 && c <= 0xEC) n = 3;
  else if (c == 0xED) n = 3, hi = 0x9F;
  else if (c >= 0xEE && c <= 0xEF) n = 3;
  else if (c == 0xF0) n = 4, lo = 0x90;
  else if (c >= 0xF1 && c <= 0xF3) n = 4;
  else if (c == 0xF4) n = 4, hi = 0x8F;
  else return 0;
  if (i + n > text.size()) return 0;
  if (byte(i + 1) < lo || byte(i + 1) > hi) return 0;
  for (std::size_t k = 2; k < n; ++k)
    if (byte(i + k) < 0x80 || byte(i + k) > 0xBF) return 0;
  return n;
}

std::string json_string(const std::string& v) {
  std::string out = "\"";
  for (const char c : v) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(c));
      out += buf;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

/// A double as JSON: its shortest round-trip decimal, and "-0.0" for negative zero (a reader takes
/// "-0" for the integer 0); JSON has no NaN or infinity, so null.
std::string number_text(double v) {
  if (!std::isfinite(v)) return "null";
  if (v == 0.0 && std::signbit(v)) return "-0.0";
  return format_value(v);
}

class Writer final : public Archive {
 public:
  Writer(std::string& out, int indent, int depth) : out_(out), indent_(indent), depth_(depth) {}

  void number(std::string_view key, double& v, const Range&, Need, double scale) override {
    put(key, number_text(v / scale));
  }
  void numbers(std::string_view key, double* v, std::size_t n, const Range&, Need, double scale) override {
    std::string a = "[";
    for (std::size_t i = 0; i < n; ++i) a += (i > 0 ? separator() : "") + number_text(v[i] / scale);
    put(key, a + "]");
  }
  void integer64(std::string_view key, long long& v, long long, long long, Need) override { put(key, std::to_string(v)); }
  void unsigned64(std::string_view key, std::uint64_t& v, Need) override { put(key, std::to_string(v)); }
  void boolean(std::string_view key, bool& v, Need) override { put(key, v ? "true" : "false"); }
  // Values are checked for UTF-8, which JSON demands; keys are the code's own.
  void text(std::string_view key, std::string& v, Need, const std::vector<std::string>&) override {
    require_utf8(v, std::string(key));
    put(key, json_string(v));
  }
  void texts(std::string_view key, std::vector<std::string>& v, Need) override {
    std::string a = "[";
    for (std::size_t i = 0; i < v.size(); ++i) {
      require_utf8(v[i], std::string(key));
      a += (i > 0 ? separator() : "") + json_string(v[i]);
    }
    put(key, a + "]");
  }
  void nested(std::string_view key, const FieldList& fields, Need, bool* present) override {
    if (present != nullptr && !*present) return;
    put(key, object_text(fields));
  }
  void patch(std::string_view key, const FieldList& fields) override { nested(key, fields, Need::Required, nullptr); }
  void sequence(std::string_view key, std::size_t& size, std::size_t, std::size_t,
                const std::function<void(std::size_t, Archive&)>& element, Need) override {
    std::string list = "[";
    for (std::size_t i = 0; i < size; ++i) {
      list += (i > 0 ? "," : "") + newline(depth_ + 1);
      list += element_text([&](Archive& a) { element(i, a); });
    }
    put(key, list + (size > 0 ? newline(depth_) : "") + "]");
  }

  /// `{...}` of the fields, one level deeper.
  std::string object_text(const FieldList& fields) const {
    std::string body;
    Writer w(body, indent_, depth_ + 1);
    fields(w);
    return "{" + body + (body.empty() ? "" : newline(depth_)) + "}";
  }

 private:
  /// A list element: an object of its fields, or the value its empty key names.
  std::string element_text(const FieldList& fields) const {
    std::string body;
    Writer w(body, indent_, depth_ + 2);  // its fields one level inside the element's own
    w.element_ = true;
    fields(w);
    return w.value_.empty() ? "{" + body + (body.empty() ? "" : newline(depth_ + 1)) + "}" : w.value_;
  }
  std::string newline(int depth) const {
    return indent_ < 0 ? "" : "\n" + std::string(static_cast<std::size_t>(indent_ * depth), ' ');
  }
  std::string separator() const { return indent_ < 0 ? "," : ", "; }
  void put(std::string_view key, const std::string& value) {
    if (key.empty() && element_) {
      value_ = value;
      return;
    }
    out_ += (out_.empty() ? "" : ",") + newline(depth_) + json_string(std::string(key)) + (indent_ < 0 ? ":" : ": ") + value;
  }
  std::string& out_;
  int indent_, depth_;
  bool element_ = false;
  std::string value_;
};

// ---------------------------------------------------------------------------------------------
// Reading: bounded. A message shows at most kShown bytes of a bad value, written without
// recursion; a document nested deeper than kMaxJsonDepth, or with a key twice in one object, is
// refused while it is parsed, so that nothing later walks a hostile depth.

constexpr std::size_t kShown = 96;

/// The longest prefix of text within n bytes that does not cut a UTF-8 sequence.
std::string_view utf8_prefix(std::string_view text, std::size_t n) {
  if (text.size() <= n) return text;
  while (n > 0 && (static_cast<unsigned char>(text[n]) & 0xC0) == 0x80) --n;
  return text.substr(0, n);
}

void quoted(std::string& out, std::string_view text) {
  const std::string_view head = utf8_prefix(text, kShown);
  out += json(std::string(head)).dump(-1, ' ', false, json::error_handler_t::replace);
  if (head.size() < text.size()) out.insert(out.size() - 1, "...");
}

/// A value as JSON text, cut at about kShown bytes with "...": iterative, so any depth is safe.
std::string brief(const json& root) {
  struct Frame {
    const json* node;
    json::const_iterator it;
    bool first;
  };
  std::string out;
  std::vector<Frame> open;
  const auto start = [&](const json& v) {
    if (v.is_string()) quoted(out, v.get_ref<const std::string&>());
    else if (!v.is_structured()) out += v.dump();
    else {
      out += v.is_object() ? '{' : '[';
      open.push_back({&v, v.cbegin(), true});
    }
  };
  start(root);
  while (!open.empty() && out.size() <= kShown) {
    Frame& f = open.back();
    if (f.it == f.node->cend()) {
      out += f.node->is_object() ? '}' : ']';
      open.pop_back();
      continue;
    }
    if (!f.first) out += ',';
    f.first = false;
    const json& v = *f.it;
    if (f.node->is_object()) {
      quoted(out, f.it.key());
      out += ':';
    }
    ++f.it;  // before start(), which may grow (and move) the stack
    start(v);
  }
  if (!open.empty()) out = std::string(utf8_prefix(out, kShown)) + "...";
  return out;
}
std::string brief_text(std::string_view text) {
  std::string out;
  quoted(out, text);
  return out;
}

json parse_bounded(const std::string& text, const std::string& where) {
  std::vector<std::set<std::string>> keys;  // per open object
  std::vector<std::string> path;            // the key each open object is at, "" for array elements
  std::string pending;                      // the key just read, for the container it opens
  const json::parser_callback_t check = [&](int depth, json::parse_event_t event, json& parsed) {
    using E = json::parse_event_t;
    if ((event == E::object_start || event == E::array_start) && depth >= kMaxJsonDepth)
      throw InputError(where + ": nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
    if (event == E::object_start) keys.emplace_back();
    if (event == E::object_start || event == E::array_start) path.push_back(std::exchange(pending, ""));
    if (event == E::object_end || event == E::array_end) path.pop_back();
    if (event == E::object_end) keys.pop_back();
    if (event == E::key) {
      pending = parsed.get<std::string>();
      if (!keys.back().insert(pending).second) {
        std::string at;
        for (const std::string& k : path)
          if (!k.empty()) at += std::string(utf8_prefix(k, kShown)) + ".";
        throw InputError(where + ": " + at + std::string(utf8_prefix(pending, kShown)) +
                         ": appears twice in one object");
      }
    }
    if (event == E::value) pending.clear();
    return true;
  };
  try {
    return json::parse(text, check);
  } catch (const json::exception& e) {
    // Parse errors, and numbers beyond double range such as 1e999.
    throw InputError(where + ": malformed JSON: " + e.what());
  }
}



class Reader final : public Archive {
 public:
  Reader(const json& node, const std::string& where, std::string path, Mode mode)
      : node_(node), where_(where), path_(std::move(path)), mode_(mode) {}

  bool reading() const override { return true; }
  bool reading_whole() const override { return mode_ == Mode::Strict; }

  void number(std::string_view key, double& v, const Range& range, Need need, double scale) override {
    const json* j = find(key, need);
    if (j == nullptr) return;
    v = read_number(*j, join_key(path_, key), range) * scale;
  }
  void numbers(std::string_view key, double* v, std::size_t n, const Range& range, Need need, double scale) override {
    const json* j = find(key, need);
    if (j == nullptr) return;
    const std::string p = join_key(path_, key);
    if (!j->is_array() || j->size() != n)
      fail(p, "must be an array of " + std::to_string(n) + " numbers, got " + brief(*j));
    for (std::size_t i = 0; i < n; ++i) v[i] = read_number((*j)[i], indexed(p, i), range) * scale;
  }
  void number_list(std::string_view key, std::vector<double>& v, const Range& range, Need need) override {
    const json* j = find(key, need);
    if (j == nullptr) return;
    const std::string p = join_key(path_, key);
    if (!j->is_array()) fail(p, "must be a list of numbers, got " + brief(*j));
    std::vector<double> out(j->size());
    for (std::size_t i = 0; i < out.size(); ++i) out[i] = read_number((*j)[i], indexed(p, i), range);
    v = std::move(out);
  }
  void integer64(std::string_view key, long long& v, long long lo, long long hi, Need need) override {
    const json* j = find(key, need);
    if (j == nullptr) return;
    const std::string p = join_key(path_, key);
    if (!j->is_number_integer()) fail(p, "must be " + integer_bounds(lo, hi) + ", got " + brief(*j));
    const bool fits = j->is_number_unsigned() ? j->get<std::uint64_t>() <= static_cast<std::uint64_t>(hi)
                                              : j->get<long long>() >= lo && j->get<long long>() <= hi;
    if (!fits) fail(p, "must be " + integer_bounds(lo, hi) + ", got " + brief(*j));
    v = j->get<long long>();
  }
  void unsigned64(std::string_view key, std::uint64_t& v, Need need) override {
    const json* j = find(key, need);
    if (j == nullptr) return;
    if (!j->is_number_unsigned())
      fail(join_key(path_, key), "must be a non-negative integer, got " + brief(*j));
    v = j->get<std::uint64_t>();
  }
  void boolean(std::string_view key, bool& v, Need need) override {
    const json* j = find(key, need);
    if (j == nullptr) return;
    if (!j->is_boolean()) fail(join_key(path_, key), "must be true or false, got " + brief(*j));
    v = j->get<bool>();
  }
  void text(std::string_view key, std::string& v, Need need, const std::vector<std::string>& allowed) override {
    const json* j = find(key, need);
    if (j == nullptr) return;
    const std::string p = join_key(path_, key);
    if (!j->is_string())
      fail(p, allowed.empty() ? "must be a string, got " + brief(*j) : "must be " + one_of(allowed) + ", got " + brief(*j));
    const std::string s = j->get<std::string>();
    if (!allowed_value(allowed, s)) fail(p, "must be " + one_of(allowed) + ", got " + brief_text(s));
    v = s;
  }
  void texts(std::string_view key, std::vector<std::string>& v, Need need) override {
    const json* j = find(key, need);
    if (j == nullptr) return;
    const std::string p = join_key(path_, key);
    if (!j->is_array()) fail(p, "must be a list of strings, got " + brief(*j));
    std::vector<std::string> out;
    for (std::size_t i = 0; i < j->size(); ++i) {
      if (!(*j)[i].is_string()) fail(indexed(p, i), "must be a string, got " + brief((*j)[i]));
      out.push_back((*j)[i].get<std::string>());
    }
    v = std::move(out);
  }
  void nested(std::string_view key, const FieldList& fields, Need need, bool* present) override {
    const json* j = find(key, need);
    if (present != nullptr) *present = j != nullptr;
    if (j == nullptr) return;
    visit(*j, join_key(path_, key), fields);
  }
  void patch(std::string_view key, const FieldList& fields) override {
    const json* j = find(key, Need::Optional);
    if (j == nullptr) return;
    Reader patching(node_, where_, path_, Mode::Overrides);
    patching.visit(*j, join_key(path_, key), fields);
  }
  void sequence(std::string_view key, std::size_t& size, std::size_t min_size, std::size_t max_size,
                const std::function<void(std::size_t, Archive&)>& element, Need need) override {
    const json* j = find(key, need);
    if (j == nullptr) return;
    const std::string p = join_key(path_, key);
    if (!j->is_array()) fail(p, "must be a list of " + size_bounds(min_size, max_size) + ", got " + brief(*j));
    if (j->size() < min_size || j->size() > max_size)
      fail(p, "must be a list of " + size_bounds(min_size, max_size) + ", got " + std::to_string(j->size()));
    size = j->size();
    for (std::size_t i = 0; i < size; ++i) {
      const json& e = (*j)[i];
      visit_element(e, indexed(p, i), [&](Archive& a) { element(i, a); });
    }
  }

  void refuse(std::string_view key, const std::string& why) override {
    if (!node_.is_object()) return;
    const std::string k(key);
    const auto it = node_.find(k);
    if (it == node_.end() || it->is_null()) return;
    seen_.insert(k);
    fail(join_key(path_, key), why);
  }

  /// Visits an object's fields, then refuses any key the field list did not ask for.
  void visit(const json& node, const std::string& path, const FieldList& fields) const {
    if (!node.is_object()) fail(path.empty() ? "(top level)" : path, "must be an object, got " + brief(node));
    Reader r(node, where_, path, mode_);
    fields(r);
    r.refuse_unknown();
  }

 private:
  /// A list element: an object visited by its keys, or a value named by the empty key.
  void visit_element(const json& node, const std::string& path, const FieldList& fields) const {
    Reader r(node, where_, path, mode_);
    fields(r);
    r.refuse_unknown();
  }

  /// An unknown key first: a misspelt key is why its field is missing.
  void refuse_unknown() const {
    if (node_.is_object())
      for (auto it = node_.begin(); it != node_.end(); ++it)
        if (seen_.count(it.key()) == 0) fail(join_key(path_, utf8_prefix(it.key(), kShown)), "unknown field");
    if (!missing_.empty()) fail(missing_, "missing");
  }

  const json* find(std::string_view key, Need need) {
    if (key.empty()) return &node_;
    if (!node_.is_object()) fail(path_, "must be an object, got " + brief(node_));
    const std::string k(key);
    seen_.insert(k);
    const auto it = node_.find(k);
    // JSON has no NaN: an optional field written as null is absent.
    if (it != node_.end() && !(it->is_null() && need == Need::Optional)) return &*it;
    if (need == Need::Required && mode_ == Mode::Strict && missing_.empty()) missing_ = join_key(path_, key);
    return nullptr;
  }

  double read_number(const json& j, const std::string& path, const Range& range) const {
    if (!j.is_number()) fail(path, "must be a number, got " + brief(j));
    const double d = j.get<double>();
    if (!range.contains(d)) fail(path, "must be " + range.describe() + ", got " + format_value(d));
    return d;
  }

  [[noreturn]] void fail(const std::string& path, const std::string& what) const {
    throw InputError(where_ + ": " + path + ": " + what, path);
  }

  const json& node_;
  const std::string& where_;
  std::string path_;
  Mode mode_;
  std::set<std::string> seen_;
  std::string missing_;  ///< the first required field not there, reported once the keys are checked
};

// ---------------------------------------------------------------------------------------------
// Validation of values set in code or by flags, against the same ranges the readers apply.

class Validator final : public Archive {
 public:
  Validator(const std::string& what, std::string path) : what_(what), path_(std::move(path)) {}

  void number(std::string_view key, double& v, const Range& range, Need, double scale) override {
    check(join_key(path_, key), v / scale, range);
  }
  void numbers(std::string_view key, double* v, std::size_t n, const Range& range, Need, double scale) override {
    for (std::size_t i = 0; i < n; ++i) check(indexed(join_key(path_, key), i), v[i] / scale, range);
  }
  void integer64(std::string_view key, long long& v, long long lo, long long hi, Need) override {
    if (v < lo || v > hi) fail(join_key(path_, key), "must be " + integer_bounds(lo, hi) + ", got " + std::to_string(v));
  }
  void unsigned64(std::string_view, std::uint64_t&, Need) override {}
  void boolean(std::string_view, bool&, Need) override {}
  void text(std::string_view key, std::string& v, Need, const std::vector<std::string>& allowed) override {
    if (!allowed_value(allowed, v)) fail(join_key(path_, key), "must be " + one_of(allowed) + ", got \"" + v + "\"");
  }
  void texts(std::string_view, std::vector<std::string>&, Need) override {}
  void nested(std::string_view key, const FieldList& fields, Need, bool* present) override {
    if (present != nullptr && !*present) return;
    Validator v(what_, join_key(path_, key));
    fields(v);
  }
  void patch(std::string_view key, const FieldList& fields) override { nested(key, fields, Need::Required, nullptr); }
  void sequence(std::string_view key, std::size_t& size, std::size_t min_size, std::size_t max_size,
                const std::function<void(std::size_t, Archive&)>& element, Need) override {
    const std::string p = join_key(path_, key);
    if (size < min_size || size > max_size)
      fail(p, "must be a list of " + size_bounds(min_size, max_size) + ", got " + std::to_string(size));
    for (std::size_t i = 0; i < size; ++i) {
      Validator v(what_, indexed(p, i));
      element(i, v);
    }
  }

 private:
  void check(const std::string& path, double v, const Range& range) const {
    if (!range.contains(v)) fail(path, "must be " + range.describe() + ", got " + format_value(v));
  }
  [[noreturn]] void fail(const std::string& path, const std::string& what) const {
    throw InputError(what_ + ": " + path + ": " + what, path);
  }
  const std::string& what_;
  std::string path_;
};

// ---------------------------------------------------------------------------------------------
// Flattening: every value with its path, for comparisons and printing.

class Flattener final : public Archive {
 public:
  /// `quoted`: text in double quotes, as a comparison shows it; else as it is (a CSV cell).
  Flattener(Flat& out, std::string path, bool quoted = true) : out_(out), path_(std::move(path)), quoted_(quoted) {}

  void number(std::string_view key, double& v, const Range&, Need, double scale) override {
    add(key, format_value(v / scale));
  }
  void numbers(std::string_view key, double* v, std::size_t n, const Range&, Need, double scale) override {
    for (std::size_t i = 0; i < n; ++i) out_.emplace_back(indexed(join_key(path_, key), i), format_value(v[i] / scale));
  }
  void integer64(std::string_view key, long long& v, long long, long long, Need) override { add(key, std::to_string(v)); }
  void unsigned64(std::string_view key, std::uint64_t& v, Need) override { add(key, std::to_string(v)); }
  void boolean(std::string_view key, bool& v, Need) override { add(key, v ? "true" : "false"); }
  void text(std::string_view key, std::string& v, Need, const std::vector<std::string>&) override {
    add(key, quoted_ ? "\"" + v + "\"" : v);
  }
  void texts(std::string_view key, std::vector<std::string>& v, Need) override {
    std::string s = "[";
    for (std::size_t i = 0; i < v.size(); ++i) s += (i > 0 ? ", \"" : "\"") + v[i] + "\"";
    add(key, s + "]");
  }
  void nested(std::string_view key, const FieldList& fields, Need, bool* present) override {
    if (present != nullptr && !*present) return;
    Flattener f(out_, join_key(path_, key), quoted_);
    fields(f);
  }
  void patch(std::string_view key, const FieldList& fields) override { nested(key, fields, Need::Required, nullptr); }
  void sequence(std::string_view key, std::size_t& size, std::size_t, std::size_t,
                const std::function<void(std::size_t, Archive&)>& element, Need) override {
    const std::string p = join_key(path_, key);
    out_.emplace_back(p + ".size", std::to_string(size));
    for (std::size_t i = 0; i < size; ++i) {
      Flattener f(out_, indexed(p, i), quoted_);
      element(i, f);
    }
  }

 private:
  void add(std::string_view key, std::string value) { out_.emplace_back(join_key(path_, key), std::move(value)); }
  Flat& out_;
  std::string path_;
  bool quoted_ = true;
};


// ---------------------------------------------------------------------------------------------
// JSON Schema (draft 2020-12 keywords that every draft since 4 shares): what the strict reader
// accepts, so that viewers and validators know each field's type, range and whether it is required.

class SchemaWriter final : public Archive {
 public:
  explicit SchemaWriter(bool element = false) : element_(element) {}

  void number(std::string_view key, double&, const Range& range, Need need, double scale) override {
    put(key, number_schema(range, scale), need);
  }
  void numbers(std::string_view key, double*, std::size_t n, const Range& range, Need need, double scale) override {
    put(key, {{"type", "array"}, {"items", number_schema(range, scale)}, {"minItems", n}, {"maxItems", n}}, need);
  }
  void number_list(std::string_view key, std::vector<double>&, const Range& range, Need need) override {
    put(key, {{"type", "array"}, {"items", number_schema(range, 1.0)}}, need);
  }
  void integer64(std::string_view key, long long&, long long lo, long long hi, Need need) override {
    ordered_json s{{"type", "integer"}};
    if (lo != std::numeric_limits<long long>::min()) s["minimum"] = lo;
    if (hi != std::numeric_limits<long long>::max()) s["maximum"] = hi;
    put(key, s, need);
  }
  void unsigned64(std::string_view key, std::uint64_t&, Need need) override {
    put(key, {{"type", "integer"}, {"minimum", 0}, {"maximum", std::numeric_limits<std::uint64_t>::max()}}, need);
  }
  void boolean(std::string_view key, bool&, Need need) override { put(key, {{"type", "boolean"}}, need); }
  void text(std::string_view key, std::string&, Need need, const std::vector<std::string>& allowed) override {
    ordered_json s{{"type", "string"}};
    if (!allowed.empty()) s["enum"] = allowed;
    put(key, s, need);
  }
  void texts(std::string_view key, std::vector<std::string>&, Need need) override {
    put(key, {{"type", "array"}, {"items", {{"type", "string"}}}}, need);
  }
  void nested(std::string_view key, const FieldList& fields, Need need, bool*) override {
    put(key, object_schema(fields), need);
  }
  void patch(std::string_view key, const FieldList& fields) override { put(key, object_schema(fields), Need::Optional); }
  void sequence(std::string_view key, std::size_t&, std::size_t min_size, std::size_t max_size,
                const std::function<void(std::size_t, Archive&)>& element, Need need) override {
    SchemaWriter item(true);
    element(0, item);
    ordered_json s{{"type", "array"}, {"items", item.value_.is_null() ? item.object() : item.value_}};
    if (min_size > 0) s["minItems"] = min_size;
    if (max_size != std::numeric_limits<std::size_t>::max()) s["maxItems"] = max_size;
    put(key, s, need);
  }

  static ordered_json object_schema(const FieldList& fields) {
    SchemaWriter w;
    fields(w);
    return w.object();
  }
  ordered_json object() const {
    ordered_json s{{"type", "object"}, {"properties", properties_}};
    if (!required_.empty()) s["required"] = required_;
    s["additionalProperties"] = false;
    return s;
  }

 private:
  static ordered_json number_schema(const Range& r, double scale) {
    ordered_json s{{"type", "number"}};
    // The file holds value / scale (scale > 0 for every field that has one).
    if (std::isfinite(r.lo)) s[r.lo_open ? "exclusiveMinimum" : "minimum"] = r.lo / scale;
    if (std::isfinite(r.hi)) s[r.hi_open ? "exclusiveMaximum" : "maximum"] = r.hi / scale;
    return s;
  }
  void put(std::string_view key, ordered_json schema, Need need) {
    if (key.empty() && element_) {
      value_ = std::move(schema);
      return;
    }
    properties_[std::string(key)] = std::move(schema);
    if (need == Need::Required) required_.push_back(std::string(key));
  }
  bool element_;
  ordered_json properties_ = ordered_json::object();
  ordered_json required_ = ordered_json::array();
  ordered_json value_;
};

}  // namespace

bool Range::contains(double v) const {
  if (!std::isfinite(v)) return false;
  if (lo_open ? !(v > lo) : !(v >= lo)) return false;
  if (hi_open ? !(v < hi) : !(v <= hi)) return false;
  return true;
}

std::string Range::describe() const {
  const bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
  if (has_lo && has_hi)
    return std::string("in ") + (lo_open ? "(" : "[") + format_value(lo) + ", " + format_value(hi) + (hi_open ? ")" : "]");
  if (has_lo) return std::string("finite and ") + (lo_open ? "> " : ">= ") + format_value(lo);
  if (has_hi) return std::string("finite and ") + (hi_open ? "< " : "<= ") + format_value(hi);
  return "finite";
}

std::string write_json(const FieldList& fields, int indent) {
  std::string unused;
  return Writer(unused, indent, 0).object_text(fields);
}

void read_json(const std::string& text, const std::string& where, const FieldList& fields, Mode mode) {
  const json root = parse_bounded(text, where);
  const Reader top(root, where, "", mode);
  top.visit(root, "", fields);
}

std::string shown_text(std::string_view text) { return brief_text(text); }

std::string shown_word(std::string_view text) {
  const std::string_view head = utf8_prefix(text, kShown);
  return std::string(head) + (head.size() < text.size() ? "..." : "");
}

std::size_t invalid_utf8_at(std::string_view text) {
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t n = utf8_sequence(text, i);
    if (n == 0) return i;
    i += n;
  }
  return std::string_view::npos;
}

std::string printable_utf8(std::string_view text) {
  std::string out;
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t n = utf8_sequence(text, i);
    if (n > 0) {
      out.append(text.substr(i, n));
      i += n;
    } else {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02X", static_cast<unsigned>(static_cast<unsigned char>(text[i])));
      out += buf;
      ++i;
    }
  }
  return out;
}

void require_utf8(std::string_view text, const std::string& where) {
  const std::size_t at = invalid_utf8_at(text);
  if (at == std::string_view::npos) return;
  char buf[64];
  std::snprintf(buf, sizeof buf, "byte 0x%02X at offset %zu", static_cast<unsigned>(static_cast<unsigned char>(text[at])), at);
  throw InputError(where + ": '" + printable_utf8(text) + "' is not UTF-8 text (" + buf + "), which JSON cannot hold");
}

std::string path_patch(const std::string& path, const std::string& value_json, const std::string& where) {
  std::string open, close;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = path.find('.', start);
    const std::string key = path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (key.empty()) throw InputError(where + ": '" + path + "' is not a field path (names joined by dots)", path);
    open += "{" + json(key).dump() + ":";
    close += "}";
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return open + value_json + close;
}

std::string path_set(const FieldList& fields, const std::string& path, const std::string& value_json,
                     const std::string& where) {
  json root = parse_bounded(write_json(fields), where);
  json* at = &root;
  std::size_t i = 0;
  const auto fail = [&](const std::string& what) { return InputError(where + ": " + path + ": " + what, path); };
  while (i < path.size()) {
    if (path[i] == '[') {
      const std::size_t close = path.find(']', i);
      const std::string digits = close == std::string::npos ? "" : path.substr(i + 1, close - i - 1);
      if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos || digits.size() > 6)
        throw fail("'" + path.substr(i) + "' is not an index [N]");
      const std::size_t n = std::stoul(digits);
      if (!at->is_array() || n >= at->size())
      {
        const std::size_t size = at->is_array() ? at->size() : 0;
        throw fail("no [" + digits + "]: " + path.substr(0, i) + " has " + std::to_string(size) +
                   (size == 1 ? " element" : " elements"));
      }
      at = &(*at)[n];
      i = close + 1;
      if (i < path.size() && path[i] == '.') ++i;
      continue;
    }
    const std::size_t end = path.find_first_of(".[", i);
    const std::string key = path.substr(i, end == std::string::npos ? std::string::npos : end - i);
    if (key.empty() || !at->is_object() || !at->contains(key)) throw fail("no field '" + key + "' there");
    at = &(*at)[key];
    i = end == std::string::npos ? path.size() : end + (path[end] == '.' ? 1 : 0);
  }
  *at = parse_bounded(value_json, where);
  return root.dump();
}

std::string value_json(const std::string& text) {
  if (text == "true" || text == "false") return text;
  if (!text.empty() && (text.front() == '[' || text.front() == '{')) return text;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (!text.empty() && end == text.c_str() + text.size() && std::isfinite(v)) return text;
  return json(text).dump();
}

bool within_path(const std::string& field, const std::string& path) {
  if (path.empty() || field.compare(0, path.size(), path) != 0) return false;
  return field.size() == path.size() || field[path.size()] == '.' || field[path.size()] == '[';
}

std::vector<std::string> top_level_keys(const std::string& text, const std::string& where) {
  const json root = parse_bounded(text, where);
  if (!root.is_object()) throw InputError(where + ": must be a JSON object");
  std::vector<std::string> keys;
  for (auto it = root.begin(); it != root.end(); ++it) keys.push_back(it.key());
  return keys;
}

std::string json_schema(const FieldList& fields, const std::string& title, const std::string& description) {
  ordered_json s{{"$schema", "https://json-schema.org/draft/2020-12/schema"}, {"title", title}};
  if (!description.empty()) s["description"] = description;
  const ordered_json body = SchemaWriter::object_schema(fields);
  for (const auto& [k, v] : body.items()) s[k] = v;
  return s.dump();
}

void validate(const FieldList& fields, const std::string& what) {
  Validator v(what, "");
  fields(v);
}

Flat flatten(const FieldList& fields) {
  Flat out;
  Flattener f(out, "");
  fields(f);
  return out;
}

std::string csv_cell(std::string_view text) {
  if (text.find_first_of(",\"\r\n") == std::string_view::npos) return std::string(text);
  std::string out = "\"";
  for (char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

namespace {
std::string csv_line(const FieldList& fields, bool header) {
  Flat flat;
  Flattener f(flat, "", false);
  fields(f);
  std::string line;
  for (const auto& [path, value] : flat) line += (line.empty() ? "" : ",") + csv_cell(header ? path : value);
  return line;
}
}  // namespace

std::string csv_header(const FieldList& fields) { return csv_line(fields, true); }
std::string csv_row(const FieldList& fields) { return csv_line(fields, false); }

std::vector<Difference> differences(const Flat& a, const Flat& b) {
  std::vector<Difference> out;
  auto value_in = [](const Flat& f, const std::string& path) -> std::string {
    for (const auto& [p, v] : f)
      if (p == path) return v;
    return "(absent)";
  };
  for (const auto& [path, value] : a) {
    const std::string other = value_in(b, path);
    if (other != value) out.push_back({path, value, other});
  }
  for (const auto& [path, value] : b)
    if (value_in(a, path) == "(absent)") out.push_back({path, "(absent)", value});
  return out;
}

std::optional<Difference> first_difference(const Flat& a, const Flat& b) {
  const std::vector<Difference> all = differences(a, b);
  if (all.empty()) return std::nullopt;
  return all.front();
}

std::string shell_quoted(std::string_view word) {
  const bool safe = !word.empty() && std::all_of(word.begin(), word.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
           std::string_view("_@%+=:,./-").find(c) != std::string_view::npos;
  });
  if (safe) return std::string(word);
  std::string out = "'";
  for (char c : word) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

void require_plain_name(const std::string& name, const std::string& where) {
  const bool plain = !name.empty() && name.size() <= 100 && name.front() != '.' &&
                     std::all_of(name.begin(), name.end(), [](char c) {
                       return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
                              c == '-' || c == '.';
                     });
  if (!plain)
    throw InputError(where + ": must be a plain name (letters, digits, '_', '-' and '.', not starting with '.', "
                     "at most 100 bytes), got " + shown_text(name));
}

std::string confined_path(const std::string& dir, const std::string& relative, const std::string& where) {
  namespace fs = std::filesystem;
  const fs::path rel(relative);
  if (relative.empty() || rel.is_absolute())
    throw InputError(where + ": " + shown_text(relative) + " must be a path relative to " + shown_path(dir));
  std::error_code ec;
  const fs::path base = fs::weakly_canonical(dir, ec);
  if (ec) throw InputError(where + ": cannot resolve " + shown_path(dir));
  // Links resolved, so that neither "../" nor a symlink inside the directory leads out of it.
  const fs::path full = fs::weakly_canonical(base / rel, ec);
  if (ec) throw InputError(where + ": cannot resolve " + shown_text(relative) + " under " + shown_path(dir));
  const auto [b, f] = std::mismatch(base.begin(), base.end(), full.begin(), full.end());
  if (b != base.end())
    throw InputError(where + ": " + shown_text(relative) + " leads out of " + shown_path(base.string()) +
                     " (a path in a data file names only what is under its directory)");
  return full.string();
}

std::uint64_t regular_file_size(const std::string& path, const std::string& what) {
  // Opened without blocking, so that a FIFO is refused rather than waited on; the kind is that of
  // what was opened (a symlink followed), not of what a name pointed at a moment before.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) throw InputError(shown_path(path) + ": cannot open " + what);
  struct stat st {};
  const bool ok = ::fstat(fd, &st) == 0;
  ::close(fd);
  if (!ok || !S_ISREG(st.st_mode))
    throw InputError(shown_path(path) + ": " + what + " is not a regular file (a directory, a device or a FIFO); "
                     "catchsim reads only files");
  return static_cast<std::uint64_t>(st.st_size);
}

std::string read_file(const std::string& path, const std::string& what, std::uint64_t max_bytes) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) throw InputError(shown_path(path) + ": cannot open " + what);
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode))
    throw InputError(shown_path(path) + ": " + what + " is not a regular file (a directory, a device or a FIFO); "
                     "catchsim reads only files");
  const auto size = static_cast<std::uint64_t>(st.st_size);
  if (size > max_bytes)
    throw InputError(path + ": " + what + " of " + std::to_string(size) + " bytes exceeds the limit of " +
                     std::to_string(max_bytes));
  std::string text(static_cast<std::size_t>(size), '\0');
  std::size_t got = 0;
  while (got < text.size()) {
    const ssize_t n = ::read(fd, text.data() + got, text.size() - got);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw InputError(path + ": cannot read " + what);
    got += static_cast<std::size_t>(n);
  }
  return text;
}

void require_regular_target(const std::string& path) {
  std::error_code ec;
  const std::filesystem::file_status st = std::filesystem::status(path, ec);
  if (std::filesystem::exists(st) && !std::filesystem::is_regular_file(st))
    throw InputError(shown_path(path) + ": not a regular file (a directory or a device); catchsim writes only files");
}

FileWriter::FileWriter(std::string path) : path_(std::move(path)), tmp_(path_ + ".tmp") {
  require_regular_target(path_);
  errno = 0;
  out_.open(tmp_, std::ios::binary | std::ios::trunc);
  if (!out_) {
    if (errno != 0) throw_file_error(path_ + ": cannot write (through " + tmp_ + ")", errno);
    throw IoError(path_ + ": cannot write (through " + tmp_ + ")");
  }
}

FileWriter::~FileWriter() {
  if (done_) return;
  out_.close();
  std::remove(tmp_.c_str());  // no half-written temporary left beside the file
}

void FileWriter::commit() {
  out_.flush();
  const bool written = static_cast<bool>(out_);
  out_.close();
  done_ = true;
  if (!written || out_.fail()) {
    std::remove(tmp_.c_str());  // a full disk
    throw IoError(path_ + ": cannot write (through " + tmp_ + ")");
  }
  if (std::rename(tmp_.c_str(), path_.c_str()) != 0) {
    std::remove(tmp_.c_str());
    throw IoError(path_ + ": cannot write (rename from " + tmp_ + " failed)");
  }
}

void write_file(const std::string& path, const std::string& text) {
  FileWriter out(path);
  out.stream() << text;
  out.commit();
}

}  // namespace catchsim::fields
