#pragma once
/// A trial's full resolved configuration and its throw as JSON, for replay files: every field is
/// written, and reading requires every field, so that a replay re-simulates exactly what ran.

#include <string>

#include "catchsim/sim/trial.hpp"

namespace catchsim {

std::string trial_config_json(const TrialConfig& config);
/// InputError naming `where` and the field on a missing, mistyped or non-finite value.
TrialConfig trial_config_from_json(const std::string& text, const std::string& where);

std::string throw_json(const Throw& t);
Throw throw_from_json(const std::string& text, const std::string& where);

}  // namespace catchsim
