#pragma once
// Options that record what a command declares instead of parsing a command line: the flags, their
// kinds, defaults, choices, ranges and relations. The Python binding sets them from keyword
// arguments, and the command-line fuzzer builds hostile command lines from them.

#include "cli.hpp"

#include <set>
#include <string>
#include <vector>

namespace catchsim::app {

class OptionCatalog : public Options {
 public:
  enum class Kind { Text, Number, Integer, Unsigned, List, Flag };
  /// One declared flag or positional.
  struct Definition {
    std::string flag;     ///< "--record-replays", or the positional's name ("FILE")
    std::string keyword;  ///< "record_replays", "file"
    Kind kind = Kind::Text;
    void* target = nullptr;  ///< the command's variable
    std::string help, heading, shown_default;
    std::vector<std::string> choices, excludes, needs;
    bool has_range = false, required = false, positional = false;
    double lo = 0.0, hi = 0.0;
  };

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

  const std::vector<Definition>& definitions() const { return defs_; }

 protected:
  std::vector<Definition> defs_;
  std::set<std::string> given_;

 private:
  Options& add(const std::string& names, Kind kind, void* target, const std::string& help, bool positional,
               const std::string& shown);
};

/// "--record-replays" -> "record_replays"; "FILE" -> "file".
std::string keyword_of(const std::string& flag);

}  // namespace catchsim::app
