#pragma once
// A command's options from Python keyword arguments: the command declares its flags through the
// same Options interface the command line uses, and each keyword sets the flag of its name
// (throws= is --throws, record_replays= is --record-replays), with the flag's type, choices, range,
// exclusions and requirements checked as the command line checks them.

#include "option_catalog.hpp"

#include <pybind11/pybind11.h>

#include <string>

namespace catchsim::python {

class KeywordOptions final : public app::OptionCatalog {
 public:
  /// `command` names the command in errors ("campaign: ...").
  explicit KeywordOptions(std::string command) : command_(std::move(command)) {}

  /// Sets every keyword's flag, then checks the whole (required, excludes, needs); InputError
  /// naming the command, the keyword and its flag.
  void apply(const pybind11::dict& keywords);

 private:
  void set(Definition& d, pybind11::handle value);
  void set_text(Definition& d, pybind11::handle value, const std::string& at);
  void set_list(Definition& d, pybind11::handle value, const std::string& at);
  std::string where(const Definition& d) const;

  std::string command_;
};

}  // namespace catchsim::python
