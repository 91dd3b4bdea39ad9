#include "option_catalog.hpp"

#include "catchsim/robot/types.hpp"

#include <cctype>

namespace catchsim::app {
namespace {

/// The long name of "-o,--out" style names.
std::string long_name(const std::string& names) {
  std::size_t start = 0;
  while (start <= names.size()) {
    const std::size_t comma = names.find(',', start);
    const std::string n = names.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    if (n.compare(0, 2, "--") == 0) return n;
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return names;
}

}  // namespace

std::string keyword_of(const std::string& flag) {
  std::string k = flag.compare(0, 2, "--") == 0 ? flag.substr(2) : flag;
  for (char& c : k) c = c == '-' ? '_' : static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return k;
}

Options& OptionCatalog::add(const std::string& names, Kind kind, void* target, const std::string& help,
                            bool positional, const std::string& shown) {
  Definition d;
  d.flag = positional ? names : long_name(names);
  d.keyword = keyword_of(d.flag);
  d.kind = kind;
  d.target = target;
  d.help = help;
  d.positional = positional;
  d.shown_default = shown;
  defs_.push_back(std::move(d));
  return *this;
}

Options& OptionCatalog::option(const std::string& names, std::string& v, const std::string& help) {
  return add(names, Kind::Text, &v, help, false, v);
}
Options& OptionCatalog::option(const std::string& names, double& v, const std::string& help) {
  return add(names, Kind::Number, &v, help, false, format_value(v));
}
Options& OptionCatalog::option(const std::string& names, int& v, const std::string& help) {
  return add(names, Kind::Integer, &v, help, false, std::to_string(v));
}
Options& OptionCatalog::option(const std::string& names, std::uint64_t& v, const std::string& help) {
  return add(names, Kind::Unsigned, &v, help, false, std::to_string(v));
}
Options& OptionCatalog::option(const std::string& names, std::vector<std::string>& v, const std::string& help) {
  return add(names, Kind::List, &v, help, false, "");
}
Options& OptionCatalog::flag(const std::string& names, bool& v, const std::string& help) {
  return add(names, Kind::Flag, &v, help, false, v ? "True" : "False");
}
Options& OptionCatalog::positional(const std::string& name, std::string& v, const std::string& help) {
  return add(name, Kind::Text, &v, help, true, "");
}
Options& OptionCatalog::positional(const std::string& name, std::vector<std::string>& v, const std::string& help) {
  return add(name, Kind::List, &v, help, true, "");
}
Options& OptionCatalog::required() {
  defs_.back().required = true;
  return *this;
}
Options& OptionCatalog::choices(const std::vector<std::string>& allowed) {
  defs_.back().choices = allowed;
  return *this;
}
Options& OptionCatalog::range(double lo, double hi) {
  defs_.back().has_range = true;
  defs_.back().lo = lo;
  defs_.back().hi = hi;
  return *this;
}
Options& OptionCatalog::group(const std::string& heading) {
  defs_.back().heading = heading;
  return *this;
}
Options& OptionCatalog::excludes(const std::string& other) {
  defs_.back().excludes.push_back(other);
  return *this;
}
Options& OptionCatalog::needs(const std::string& other) {
  defs_.back().needs.push_back(other);
  return *this;
}
Options& OptionCatalog::shown_default(const std::string& text) {
  defs_.back().shown_default = text;
  return *this;
}

}  // namespace catchsim::app
