#pragma once
/// Planners and controllers by name: the kinds a spec string ("ds(0.1,0.1,0.05)", "sqp:max_evals=200",
/// "mine:gain=2") can name. The built-in ones are registered here; a plug-in (plugin.hpp) or a
/// program registers its own, which are then usable wherever a spec is: run, campaign, sweep,
/// bench-planners, replay --planner and Python. A kind's parameters are a field list, so help,
/// the known keys and name() come from one list, for a plug-in's kinds as for the built-in ones.
///
/// Determinism, for every kind: a trial is a pure function of (configuration, seed, index), so a
/// planner or controller must be a pure function of its parameters and inputs: no wall clock in its
/// decisions, no global or unseeded random numbers, no state shared between instances (a campaign
/// runs one per trial, on several threads at once). make() may run on any thread.

#include "catchsim/planners/planner.hpp"
#include "catchsim/robot/controller.hpp"

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace catchsim {

/// Reads a spec's values into a parameter struct through its field list (number, integer, boolean
/// and text fields); InputError naming the kind and the key for a value that does not parse.
using ParamReader = std::function<void(const fields::FieldList& params)>;

/// What every kind declares: its name in specs (lower case: letters, digits, '_', '+', '-'), a line
/// of help, and its parameters' keys with their defaults (for help and "known:").
struct KindInfo {
  std::string name;
  std::string summary;
  std::function<fields::Flat()> defaults;
  std::string origin = "built in";  ///< or the plug-in's file
};

struct PlannerKind {
  KindInfo info;
  std::vector<std::string> positional;  ///< keys that name(a,b,c) sets, in order
  std::vector<std::pair<std::string, std::vector<std::string>>> aliases;  ///< one key setting several
  struct Word {
    std::string key, word, target, value;  ///< key=word in a spec sets target=value instead
  };
  std::vector<Word> words;
  std::function<std::unique_ptr<Planner>(const RobotModel& model, const ParamReader& read)> make;
};

/// What a controller is made with beside its parameters.
struct ControllerSetting {
  const RobotModel& model;
  const PdGains& gains;  ///< the trial's gains (trial.gains), for controllers that use them
  double dt;             ///< the control step, s
};

struct ControllerKind {
  KindInfo info;
  std::function<std::unique_ptr<Controller>(const ControllerSetting& setting, const ParamReader& read)> make;
};

/// A kind whose parameters are `Params` (default-constructible, with fields(Archive&)) and which
/// is made as Impl(model, params) / Impl(setting, params).
template <class Params, class Impl>
PlannerKind planner_kind(std::string name, std::string summary) {
  PlannerKind k;
  k.info = {std::move(name), std::move(summary), [] { return fields::flatten(fields::of(Params{})); }};
  k.make = [](const RobotModel& model, const ParamReader& read) -> std::unique_ptr<Planner> {
    Params p;
    read(fields::of(p));
    return std::make_unique<Impl>(model, p);
  };
  return k;
}
template <class Params, class Impl>
ControllerKind controller_kind(std::string name, std::string summary) {
  ControllerKind k;
  k.info = {std::move(name), std::move(summary), [] { return fields::flatten(fields::of(Params{})); }};
  k.make = [](const ControllerSetting& setting, const ParamReader& read) -> std::unique_ptr<Controller> {
    Params p;
    read(fields::of(p));
    return std::make_unique<Impl>(setting, p);
  };
  return k;
}

/// Registers a kind; InputError when its name is taken (by a built-in kind or an earlier
/// registration), is not a plain name, or is "oracle" (a campaign's prefix), or when it has no make.
void register_planner(PlannerKind kind);
void register_controller(ControllerKind kind);

/// The registered kinds' names, built-in ones first, then in registration order.
std::vector<std::string> planner_kind_names();
std::vector<std::string> controller_kind_names();

/// Builds a controller from its spec ("pd", or a registered kind's "name:key=value,..."): InputError
/// naming the unknown name or the bad parameter.
std::unique_ptr<Controller> make_controller(const std::string& spec, const ControllerSetting& setting);
/// Help text listing the controller specs and their parameters with defaults.
std::string controller_spec_help();

}  // namespace catchsim
