#pragma once
// The catchsim command line: each subcommand is a Command in its own file under commands/, with
// its own options struct, declaring its flags through Options; cli.cpp is the one translation unit
// that knows CLI11 (its header costs ~9 s of compile time per file).

#include <cstdint>
#include <functional>
#include <iosfwd>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace catchsim {
struct ProgressSnapshot;
}

namespace catchsim::app {

/// What every command runs with.
struct Context {
  std::string assets;  ///< the assets directory (CATCHSIM_ASSETS, else share/catchsim/assets)
  std::string data;    ///< share/catchsim beside the program
  std::ostream& out;
  std::ostream& err;
  bool err_is_terminal = false;
  /// Told of a campaign's or sweep's progress after every finished trial (the Python package's
  /// callback); returning false stops it, its finished trials kept for --resume. Empty: none.
  std::function<bool(const ProgressSnapshot&)> on_progress;
};

/// One subcommand's flags, declared by the command; modifiers apply to the last one declared.
class Options {
 public:
  virtual ~Options() = default;
  /// An option with a value; its current value is shown as the default in --help.
  virtual Options& option(const std::string& names, std::string& v, const std::string& help) = 0;
  virtual Options& option(const std::string& names, double& v, const std::string& help) = 0;
  virtual Options& option(const std::string& names, int& v, const std::string& help) = 0;
  virtual Options& option(const std::string& names, std::uint64_t& v, const std::string& help) = 0;
  /// Repeatable: every value given, in order.
  virtual Options& option(const std::string& names, std::vector<std::string>& v, const std::string& help) = 0;
  virtual Options& flag(const std::string& names, bool& v, const std::string& help) = 0;
  /// A positional argument (`name` in capitals in --help); the vector form takes the rest.
  virtual Options& positional(const std::string& name, std::string& v, const std::string& help) = 0;
  virtual Options& positional(const std::string& name, std::vector<std::string>& v, const std::string& help) = 0;

  virtual Options& required() = 0;
  virtual Options& choices(const std::vector<std::string>& allowed) = 0;
  /// The value must lie in [lo, hi].
  virtual Options& range(double lo, double hi) = 0;
  /// Shown under this heading in --help.
  virtual Options& group(const std::string& heading) = 0;
  /// Cannot be given together with the named option.
  virtual Options& excludes(const std::string& other) = 0;
  /// Means something only together with the named option.
  virtual Options& needs(const std::string& other) = 0;
  /// Shown in --help as the default instead of the current value.
  virtual Options& shown_default(const std::string& text) = 0;

  /// Whether the named option was given on the command line.
  virtual bool given(const std::string& name) const = 0;
  virtual void footer(const std::string& text) = 0;
};

class Command {
 public:
  virtual ~Command() = default;
  virtual const char* name() const = 0;
  virtual const char* summary() const = 0;
  /// Declares the command's flags, bound to its options struct.
  virtual void define(Options& options) = 0;
  /// Runs it: the exit code (0 done, 3 a replay or golden mismatch); InputError for bad input,
  /// IoError for a read or write the machine refused.
  virtual int run(const Context& context, const Options& options) = 0;
};

/// A command's exit code for a campaign or sweep its progress callback stopped.
inline constexpr int kExitStopped = 5;
/// A plug-in's planner or controller failed in a trial (PluginError).
inline constexpr int kExitPlugin = 6;

/// The exit codes dispatch returns, with their meaning (the reference page lists them).
inline constexpr std::pair<int, const char*> kExitCodes[] = {
    {0, "success"},
    {1, "an internal error (a bug: please report it with the command)"},
    {2, "bad input or usage (the message names the flag, file, field and value), or memory running out"},
    {3, "a replay or golden replay that does not match its re-simulation"},
    {4, "a read or write the machine refused (a full disk, a read-only file system, permissions, too many open "
        "files): the same command succeeds once there is room; a path that cannot be one is bad input"},
    {kExitStopped, "a campaign or sweep stopped by its progress callback (Python's, Ctrl-C there): its finished trials are "
        "kept for --resume"},
    {kExitPlugin, "a plug-in's planner or controller failed in a trial (threw, or answered with non-finite values): the "
        "message names the plug-in; the trials finished before are kept"},
};

/// Parses the command line, runs the command it names and returns the exit code (kExitCodes).
int dispatch(int argc, char** argv, const std::vector<std::unique_ptr<Command>>& commands, const Context& context,
             const std::string& version);

}  // namespace catchsim::app
