#include "keyword_options.hpp"

#include "catchsim/core/fields.hpp"

#include <cmath>
#include <limits>

namespace py = pybind11;

namespace catchsim::python {
namespace {

std::string shown(py::handle value) { return py::repr(value).cast<std::string>(); }

bool is_bool(py::handle v) { return py::isinstance<py::bool_>(v); }
bool is_int(py::handle v) { return py::isinstance<py::int_>(v) && !is_bool(v); }
bool is_number(py::handle v) { return (py::isinstance<py::float_>(v) || is_int(v)) && !is_bool(v); }
bool is_path(py::handle v) { return py::isinstance<py::str>(v) || py::hasattr(v, "__fspath__"); }

std::string text_of(py::handle v) { return py::module_::import("os").attr("fspath")(v).cast<std::string>(); }

/// A number as the command line would be given it: repr is Python's shortest round-trip form.
std::string number_text(py::handle v) { return py::str(py::float_(py::reinterpret_borrow<py::object>(v))).cast<std::string>(); }

}  // namespace

std::string KeywordOptions::where(const Definition& d) const {
  return command_ + ": " + d.keyword + (d.positional ? "" : " (" + d.flag + ")");
}

void KeywordOptions::set(Definition& d, py::handle value) {
  const std::string at = where(d);
  switch (d.kind) {
    case Kind::Flag:
      if (!is_bool(value)) throw InputError(at + ": expected True or False, got " + shown(value));
      *static_cast<bool*>(d.target) = value.cast<bool>();
      return;
    case Kind::Number: {
      if (!is_number(value)) throw InputError(at + ": expected a number, got " + shown(value));
      const double x = value.cast<double>();
      if (!std::isfinite(x)) throw InputError(at + ": must be finite, got " + format_value(x));
      if (d.has_range && (x < d.lo || x > d.hi))
        throw InputError(at + ": " + format_value(x) + " is not in [" + format_value(d.lo) + ", " + format_value(d.hi) + "]");
      *static_cast<double*>(d.target) = x;
      return;
    }
    case Kind::Integer:
    case Kind::Unsigned: {
      if (!is_int(value)) throw InputError(at + ": expected an integer, got " + shown(value));
      const py::int_ n = py::reinterpret_borrow<py::int_>(value);
      const bool negative = n < py::int_(0);
      const double lo = d.has_range ? d.lo : d.kind == Kind::Integer ? std::numeric_limits<int>::min() : 0.0;
      const double hi = d.has_range ? d.hi
                        : d.kind == Kind::Integer ? std::numeric_limits<int>::max()
                                                  : static_cast<double>(std::numeric_limits<std::uint64_t>::max());
      const double x = n.cast<double>();  // exact enough to compare with the bounds
      // 2**64 rounds to the bound in a double: the exact test is on Python's integers.
      const bool too_big = d.kind == Kind::Unsigned && n > py::int_(std::numeric_limits<std::uint64_t>::max());
      if ((d.kind == Kind::Unsigned && negative) || too_big || x < lo || x > hi)
        throw InputError(at + ": " + shown(value) + " is not in [" + format_value(lo) + ", " + format_value(hi) + "]");
      if (d.kind == Kind::Integer)
        *static_cast<int*>(d.target) = n.cast<int>();
      else
        *static_cast<std::uint64_t*>(d.target) = n.cast<std::uint64_t>();
      return;
    }
    case Kind::Text:
      set_text(d, value, at);
      return;
    case Kind::List:
      set_list(d, value, at);
      return;
  }
}

void KeywordOptions::set_text(Definition& d, py::handle value, const std::string& at) {
  std::string text;
  if (is_path(value)) {
    text = text_of(value);
  } else if (py::isinstance<py::dict>(value)) {
    // A scenario given whole (--config {...}): its JSON, read by the same field list.
    text = py::module_::import("json").attr("dumps")(value, py::arg("allow_nan") = false).cast<std::string>();
  } else if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value)) {
    // "x,y,z" vectors (--mocap-bias, --throw) as a sequence of numbers.
    for (py::handle item : value) {
      if (!is_number(item)) throw InputError(at + ": expected numbers, got " + shown(item) + " in " + shown(value));
      text += (text.empty() ? "" : ",") + number_text(item);
    }
  } else if (is_number(value)) {
    text = is_int(value) ? py::str(value).cast<std::string>() : number_text(value);
  } else {
    throw InputError(at + ": expected a string or path, got " + shown(value));
  }
  if (!d.choices.empty()) {
    bool ok = false;
    std::string allowed;
    for (const std::string& c : d.choices) {
      ok = ok || c == text;
      allowed += (allowed.empty() ? "" : ", ") + c;
    }
    if (!ok) throw InputError(at + ": '" + text + "' is not one of " + allowed);
  }
  *static_cast<std::string*>(d.target) = text;
}

void KeywordOptions::set_list(Definition& d, py::handle value, const std::string& at) {
  std::vector<std::string> list;
  if (is_path(value)) {
    list.push_back(text_of(value));
  } else if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value)) {
    for (py::handle item : value) {
      if (!is_path(item)) throw InputError(at + ": expected strings, got " + shown(item) + " in " + shown(value));
      list.push_back(text_of(item));
    }
  } else if (py::isinstance<py::dict>(value)) {
    // {"mocap.latency": 0.02} for NAME=VALUE items (set=): each value as its JSON.
    const py::object dumps = py::module_::import("json").attr("dumps");
    for (auto [k, v] : py::reinterpret_borrow<py::dict>(value)) {
      if (!py::isinstance<py::str>(k)) throw InputError(at + ": expected string keys, got " + shown(k));
      const std::string text = py::isinstance<py::str>(v) ? v.cast<std::string>()
                                                          : dumps(v, py::arg("allow_nan") = false).cast<std::string>();
      list.push_back(k.cast<std::string>() + "=" + text);
    }
  } else {
    throw InputError(at + ": expected a string or a list of them, got " + shown(value));
  }
  *static_cast<std::vector<std::string>*>(d.target) = list;
}

void KeywordOptions::apply(const py::dict& keywords) {
  for (auto [key, value] : keywords) {
    const std::string k = py::str(key).cast<std::string>();
    Definition* d = nullptr;
    for (Definition& def : defs_)
      if (def.keyword == k) d = &def;
    if (d == nullptr) {
      std::string known;
      for (const Definition& def : defs_) known += (known.empty() ? "" : ", ") + def.keyword;
      throw InputError(command_ + ": unknown option '" + k + "' (it takes " + known + ")");
    }
    if (value.is_none()) continue;  // None: the flag's default, as if not given
    set(*d, value);
    given_.insert(d->flag);
  }
  for (const Definition& d : defs_) {
    if (d.required && !given(d.flag)) throw InputError(where(d) + ": required");
    if (!given(d.flag)) continue;
    for (const std::string& other : d.excludes)
      if (given(other)) throw InputError(where(d) + ": excludes " + app::keyword_of(other) + " (" + other + ")");
    for (const std::string& other : d.needs)
      if (!given(other)) throw InputError(where(d) + ": needs " + app::keyword_of(other) + " (" + other + ")");
  }
}

}  // namespace catchsim::python
