#pragma once
// A command's options from Python keyword arguments: the command declares its flags through the
// same Options interface the command line uses, and each keyword sets the flag of its name
// (throws= is --throws, record_replays= is --record-replays), with the flag's type, choices, range,
// exclusions and requirements checked as the command line checks them.

#include "cli.hpp"

#include <pybind11/pybind11.h>

#include <set>
#include <string>
#include <vector>

namespace catchsim::python {

class KeywordOptions final : public app::Options {
 public:
  enum class Kind { Text, Number, Integer, Unsigned, List, Flag };
  /// One declared flag, for checking and for the Python docstrings.
  struct Definition {
    std::string flag;     ///< "--record-replays", or the positional's name ("FILE")
    std::string keyword;  ///< "record_replays", "file"
    Kind kind = Kind::Text;
    void* target = nullptr;
    std::string help, heading, shown_default;
    std::vector<std::string> choices, excludes, needs;
    bool has_range = false, required = false, positional = false;
    double lo = 0.0, hi = 0.0;
  };

  /// `command` names the command in errors ("campaign: ...").
  explicit KeywordOptions(std::string command) : command_(std::move(command)) {}

  Options& option(const std::string& names, std::string& v, const std::string& help) override;
  Options& option(const std::string& names, double& v, const std::string& help) override;
  Options& option(const std::string& names, int& v, const std::string& help) override;
  Options& option(const std::string& names, std::uint64_t& v, const std::string& help) override;
  Options& option(const std::string& names, std::vector<std::string>& v, const std::string& help) override;
  Options& flag(const std::string& names, bool& v, const std::string& help) override;
  Options& positional(const std::string& name, std::string& v, const std::string& help) override;
  Options& positional(const std::string& name, std::vector<std::string>& v, const std::string& help) override;
  Options& required() override;
  Options& choices(const std::vector<std::string>& allowed) override;
  Options& range(double lo, double hi) override;
  Options& group(const std::string& heading) override;
  Options& excludes(const std::string& other) override;
  Options& needs(const std::string& other) override;
  Options& shown_default(const std::string& text) override;
  bool given(const std::string& name) const override { return given_.count(name) > 0; }
  void footer(const std::string& /*text*/) override {}

  /// Sets every keyword's flag, then checks the whole (required, excludes, needs); InputError
  /// naming the command, the keyword and its flag.
  void apply(const pybind11::dict& keywords);
  /// Keyword names to leave out of the command's (the binding sets them itself).
  void reserve(const std::string& keyword) { reserved_.insert(keyword); }

  const std::vector<Definition>& definitions() const { return defs_; }

 private:
  Options& add(const std::string& names, Kind kind, void* target, const std::string& help, bool positional,
               const std::string& shown);
  void set(Definition& d, pybind11::handle value);
  std::string where(const Definition& d) const;

  std::string command_;
  std::vector<Definition> defs_;
  std::set<std::string> given_, reserved_;
};

}  // namespace catchsim::python
