#include "catchsim/planners/planner.hpp"
#include "catchsim/planners/registry.hpp"

#include "catchsim/planners/discrete_search.hpp"
#include "catchsim/planners/hybrid.hpp"
#include "catchsim/planners/sqp.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <chrono>
#include <deque>
#include <map>
#include <mutex>
#include <stdexcept>
#include <vector>

namespace catchsim {

const char* to_string(PlanStatus status) {
  switch (status) {
    case PlanStatus::Success: return "success";
    case PlanStatus::NoSolution: return "no_solution";
    case PlanStatus::NotConverged: return "not_converged";
  }
  return "unknown";
}

namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t") - b + 1);
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s) {
    if (c == sep) {
      out.push_back(trim(cur));
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(trim(cur));
  return out;
}

/// Splits "name:key=value,..." or "name(a,b,c)" into its name, positional and keyed parameters.
struct Spec {
  std::string name;
  std::vector<std::string> positional;
  std::vector<std::pair<std::string, std::string>> keyed;
};

Spec parse_spec(const std::string& text) {
  Spec spec;
  const std::string t = trim(text);
  const auto paren = t.find('(');
  const auto colon = t.find(':');
  if (paren != std::string::npos && (colon == std::string::npos || paren < colon)) {
    if (t.back() != ')') throw InputError("planner spec '" + fields::shown_word(text) + "': missing ')'");
    spec.name = lower(trim(t.substr(0, paren)));
    const std::string inner = t.substr(paren + 1, t.size() - paren - 2);
    if (!trim(inner).empty()) spec.positional = split(inner, ',');
  } else {
    spec.name = lower(trim(t.substr(0, colon)));
    if (colon != std::string::npos) {
      for (const std::string& kv : split(t.substr(colon + 1), ',')) {
        const auto eq = kv.find('=');
        if (eq == std::string::npos)
          throw InputError("planner spec '" + fields::shown_word(text) + "': expected key=value, got '" + fields::shown_word(kv) + "'");
        std::string key = lower(trim(kv.substr(0, eq)));
        for (const auto& [k, v] : spec.keyed)
          if (k == key)
            throw InputError("planner spec '" + fields::shown_word(text) + "': " + fields::shown_word(key) +
                             " is given twice");
        spec.keyed.emplace_back(std::move(key), trim(kv.substr(eq + 1)));
      }
    }
  }
  return spec;
}

double parse_number(const std::string& planner, const std::string& key, const std::string& text) {
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE || !std::isfinite(v))
    throw InputError(planner + ": " + key + ": '" + fields::shown_word(text) + "' is not a finite number");
  return v;
}

using fields::Flat;

/// Sets the parameters a spec names, through the parameter struct's field list; every value must
/// be a finite number (and an integer where the field is one). Ranges are the struct's validate().
class SpecReader final : public fields::Archive {
 public:
  SpecReader(std::string planner, std::map<std::string, std::string>& values)
      : planner_(std::move(planner)), values_(values) {}

  void number(std::string_view key, double& v, const fields::Range&, fields::Need, double scale) override {
    if (const std::string* text = take(key)) v = parse_number(planner_, std::string(key), *text) * scale;
  }
  void integer64(std::string_view key, long long& v, long long lo, long long hi, fields::Need) override {
    const std::string* text = take(key);
    if (text == nullptr) return;
    const double d = parse_number(planner_, std::string(key), *text);
    if (d != std::floor(d) || d < static_cast<double>(lo) || d > static_cast<double>(hi))
      throw InputError(planner_ + ": " + std::string(key) + ": must be an integer in [" + std::to_string(lo) + ", " +
                       std::to_string(hi) + "], got '" + fields::shown_word(*text) + "'");
    v = static_cast<long long>(d);
  }
  void numbers(std::string_view, double*, std::size_t, const fields::Range&, fields::Need, double) override {}
  void unsigned64(std::string_view, std::uint64_t&, fields::Need) override {}
  void boolean(std::string_view key, bool& v, fields::Need) override {
    const std::string* text = take(key);
    if (text == nullptr) return;
    if (*text != "true" && *text != "false")
      throw InputError(planner_ + ": " + std::string(key) + ": must be true or false, got '" + fields::shown_word(*text) + "'");
    v = *text == "true";
  }
  void text(std::string_view key, std::string& v, fields::Need, const std::vector<std::string>& allowed) override {
    const std::string* text = take(key);
    if (text == nullptr) return;
    if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), *text) == allowed.end()) {
      std::string list;
      for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
      throw InputError(planner_ + ": " + std::string(key) + ": must be one of " + list + ", got '" + fields::shown_word(*text) + "'");
    }
    v = *text;
  }
  void texts(std::string_view, std::vector<std::string>&, fields::Need) override {}
  void nested(std::string_view, const fields::FieldList&, fields::Need, bool*) override {}
  void patch(std::string_view, const fields::FieldList&) override {}
  void sequence(std::string_view, std::size_t&, std::size_t, std::size_t,
                const std::function<void(std::size_t, fields::Archive&)>&, fields::Need) override {}
  bool reading() const override { return true; }

 private:
  const std::string* take(std::string_view key) {
    const auto it = values_.find(std::string(key));
    if (it == values_.end()) return nullptr;
    taken_.push_back(it->second);
    values_.erase(it);
    return &taken_.back();
  }
  std::string planner_;
  std::map<std::string, std::string>& values_;
  std::deque<std::string> taken_;
};

/// The spec's values by key: positional ones given their keys, aliases expanded, unknown keys
/// refused with the list of known ones.
std::map<std::string, std::string> spec_values(const PlannerKind& kind, const Spec& spec, const std::string& text) {
  std::map<std::string, std::string> values;
  const std::string& name = kind.info.name;
  if (!spec.positional.empty()) {
    if (kind.positional.empty())
      throw InputError(name + ": takes key=value parameters, got '" + fields::shown_word(text) + "'");
    if (spec.positional.size() != kind.positional.size()) {
      std::string form;
      for (const std::string& k : kind.positional) form += (form.empty() ? "" : ",") + k;
      throw InputError(name + ": expected " + name + "(" + form + "), got " +
                       std::to_string(spec.positional.size()) + " values in '" + fields::shown_word(text) + "'");
    }
    for (std::size_t i = 0; i < spec.positional.size(); ++i) values[kind.positional[i]] = spec.positional[i];
  }
  std::vector<std::string> known;
  for (const auto& [key, value] : kind.info.defaults()) known.push_back(key);
  for (const auto& [alias, targets] : kind.aliases) known.push_back(alias);
  for (const auto& kv : spec.keyed) {
    const std::string& key = kv.first;
    const std::string& value = kv.second;
    const auto word = std::find_if(kind.words.begin(), kind.words.end(),
                                   [&](const PlannerKind::Word& w) { return w.key == key && w.word == value; });
    if (word != kind.words.end()) {
      values[word->target] = word->value;
      continue;
    }
    std::vector<std::string> targets{key};
    for (const auto& [alias, to] : kind.aliases)
      if (alias == key) targets = to;
    for (const std::string& t : targets) {
      if (std::find(known.begin(), known.end(), t) == known.end()) {
        std::string list;
        for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
        throw InputError(name + ": unknown parameter '" + fields::shown_word(key) + "' (known: " +
                         (list.empty() ? std::string("none") : list) + ")");
      }
      values[t] = value;
    }
  }
  return values;
}

/// A built-in kind: its parameters start from Params::defaults(model), the robot's.
template <class Params, class Impl>
PlannerKind builtin(std::string name, std::string summary, std::vector<std::string> positional = {}) {
  PlannerKind k;
  k.info = {std::move(name), std::move(summary), [] { return fields::flatten(fields::of(Params{})); }};
  k.positional = std::move(positional);
  k.make = [](const RobotModel& model, const ParamReader& read) -> std::unique_ptr<Planner> {
    Params params = Params::defaults(model);
    read(fields::of(params));
    return std::make_unique<Impl>(model, params);
  };
  return k;
}

/// Every kind by name: the built-in ones, then what programs and plug-ins register. A kind is
/// never removed (a plug-in's code stays loaded), so a reference to one stays valid.
template <class Kind>
class Registry {
 public:
  explicit Registry(std::vector<Kind> builtin) {
    for (Kind& k : builtin) kinds_.push_back(std::make_unique<Kind>(std::move(k)));
  }
  void add(Kind kind, const char* what) {
    const std::string& name = kind.info.name;
    const bool plain = !name.empty() && std::all_of(name.begin(), name.end(), [](unsigned char c) {
      return std::islower(c) || std::isdigit(c) || c == '_' || c == '+' || c == '-';
    });
    if (!plain || name == "oracle")
      throw InputError(std::string(what) + " name '" + fields::shown_word(name) + "' (from " + kind.info.origin +
                       "): must be lower-case letters, digits, '_', '+' or '-', and not 'oracle'");
    if (!kind.make || !kind.info.defaults)
      throw InputError(std::string(what) + " '" + name + "' (from " + kind.info.origin + "): has no make or defaults");
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& k : kinds_)
      if (k->info.name == name)
        throw InputError(std::string(what) + " '" + name + "' (from " + kind.info.origin + ") is registered already (from " +
                         k->info.origin + ")");
    kinds_.push_back(std::make_unique<Kind>(std::move(kind)));
  }
  /// The kind, or nullptr.
  const Kind* find(const std::string& name) const {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& k : kinds_)
      if (k->info.name == name) return k.get();
    return nullptr;
  }
  std::vector<const Kind*> all() const {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<const Kind*> out;
    for (const auto& k : kinds_) out.push_back(k.get());
    return out;
  }
  std::string names() const {
    std::string known;
    for (const Kind* k : all()) known += (known.empty() ? "" : ", ") + k->info.name;
    return known;
  }

 private:
  mutable std::mutex mutex_;
  std::vector<std::unique_ptr<Kind>> kinds_;
};

Registry<PlannerKind>& planners() {
  static Registry<PlannerKind> registry([] {
    std::vector<PlannerKind> k;
    k.push_back(builtin<DiscreteSearchParams, DiscreteSearchPlanner>("ds", "discrete search (Algorithm 1)", {"dx", "dy", "dt"}));
    k.back().aliases = {{"range", {"range_x", "range_y"}}};
    k.back().words = {{"range", "auto", "auto_range", "true"}};
    k.push_back(builtin<SqpParams, SqpPlanner>("sqp", "SLSQP baseline (NLopt)"));
    k.push_back(builtin<HybridParams, HybridPlanner>("ds+sqp", "DS polished by SQP; SLSQP when the grid has no catch",
                                                     {"dx", "dy", "dt"}));
    k.back().aliases = {{"range", {"range_x", "range_y"}}};
    k.back().words = {{"range", "auto", "auto_range", "true"}, {"range", "fixed", "auto_range", "false"}};
    return k;
  }());
  return registry;
}

/// No parameters: the trial's gains are PD's.
struct NoParams {
  void fields(fields::Archive&) {}
};

Registry<ControllerKind>& controllers() {
  static Registry<ControllerKind> registry([] {
    ControllerKind pd;
    pd.info = {"pd", "PD on the references (trial.gains; gains.predict: on the state when the command acts)",
               [] { return fields::flatten(fields::of(NoParams{})); }};
    pd.make = [](const ControllerSetting& s, const ParamReader&) -> std::unique_ptr<Controller> {
      return std::make_unique<PdController>(s.model, s.gains);
    };
    return std::vector<ControllerKind>{pd};
  }());
  return registry;
}

/// The kind's reader of the spec's values.
ParamReader reader_of(const std::string& kind, std::map<std::string, std::string>& values) {
  return [&kind, &values](const fields::FieldList& params) {
    SpecReader reader(kind, values);
    params(reader);
  };
}

/// A flattened value as a spec writes it: text without its JSON quotes.
std::string spec_value(const std::string& flat) {
  return flat.size() >= 2 && flat.front() == '"' && flat.back() == '"' ? flat.substr(1, flat.size() - 2) : flat;
}

/// 0.05 -> "0.05", 0.1 -> "0.10" (the paper's two decimals where they are exact), 0.025 -> "0.025".
std::string positional_number(double v) {
  char buf[32];
  const double hundredths = v * 100.0;
  if (std::abs(hundredths - std::round(hundredths)) < 1e-9 * std::max(1.0, std::abs(hundredths)))
    std::snprintf(buf, sizeof buf, "%.2f", v);
  else
    return format_value(v);
  return buf;
}

}  // namespace

void apply_matching(const RobotModel& model, const CatchProblem& problem, const CatchMatching& matching,
                    PlanResult& result) {
  result.softness = matching.softness;
  if (!matching.on() || result.status != PlanStatus::Success) return;
  const MatchedCatch m = match_catch(model, problem, result.q_f, result.t_f, matching);
  if (!m.ok) {
    result.status = PlanStatus::NoSolution;
    return;
  }
  result.matched = true;
  result.match = m;
  result.cost += m.cost;
}

std::string plan_result_problem(const PlanResult& r) {
  if (r.status != PlanStatus::Success ||
      (r.q_f.allFinite() && std::isfinite(r.t_f) && std::isfinite(r.cost) && r.t_f >= 0.0))
    return "";
  return "a successful plan with a non-finite or negative q_f, t_f or cost (t_f " + format_value(r.t_f) + ", cost " +
         format_value(r.cost) + ")";
}

PlanResult Planner::plan(const CatchProblem& problem) {
  const auto start = std::chrono::steady_clock::now();
  validate_problem(problem);
  PlanResult result = solve(problem);
  const std::string problem_with = plan_result_problem(result);
  if (!problem_with.empty()) throw std::runtime_error("planner " + name() + ": " + problem_with);
  result.stats.compute_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return result;
}

std::string planner_name(const std::string& label, const std::vector<std::string>& positional,
                         const fields::FieldList& params, const fields::FieldList& defaults) {
  const Flat now = fields::flatten(params), base = fields::flatten(defaults);
  std::string shown, others;
  for (const std::string& key : positional)
    for (const auto& [k, v] : now)
      if (k == key) shown += (shown.empty() ? "" : ",") + positional_number(std::strtod(v.c_str(), nullptr));
  for (std::size_t i = 0; i < now.size() && i < base.size(); ++i) {
    const bool is_positional = std::find(positional.begin(), positional.end(), now[i].first) != positional.end();
    if (!is_positional && now[i].second != base[i].second)
      others += " " + now[i].first + "=" + spec_value(now[i].second);
  }
  if (shown.empty() && others.empty()) return label;
  if (shown.empty()) others.erase(0, 1);
  return label + "(" + shown + others + ")";
}

std::unique_ptr<Planner> make_planner(const std::string& text, const RobotModel& model) {
  const Spec spec = parse_spec(text);
  const PlannerKind* kind = planners().find(spec.name);
  if (kind == nullptr)
    throw InputError("unknown planner '" + fields::shown_word(spec.name) + "' in spec '" + fields::shown_word(text) +
                     "' (known: " + planners().names() + ")");
  std::map<std::string, std::string> values = spec_values(*kind, spec, text);
  return kind->make(model, reader_of(kind->info.name, values));
}

void register_planner(PlannerKind kind) { planners().add(std::move(kind), "planner"); }
void register_controller(ControllerKind kind) { controllers().add(std::move(kind), "controller"); }

std::vector<std::string> planner_kind_names() {
  std::vector<std::string> out;
  for (const PlannerKind* k : planners().all()) out.push_back(k->info.name);
  return out;
}

std::vector<std::string> controller_kind_names() {
  std::vector<std::string> out;
  for (const ControllerKind* k : controllers().all()) out.push_back(k->info.name);
  return out;
}

std::unique_ptr<Controller> make_controller(const std::string& text, const ControllerSetting& setting) {
  const Spec spec = parse_spec(text);
  const ControllerKind* kind = controllers().find(spec.name);
  if (kind == nullptr)
    throw InputError("unknown controller '" + fields::shown_word(spec.name) + "' in spec '" + fields::shown_word(text) +
                     "' (known: " + controllers().names() + ")");
  PlannerKind as_spec;  // the same rules for a controller's values: keyed only
  as_spec.info = kind->info;
  std::map<std::string, std::string> values = spec_values(as_spec, spec, text);
  return kind->make(setting, reader_of(kind->info.name, values));
}

namespace {

/// One kind's lines of help: its forms, summary, defaults and origin.
std::string kind_help(const KindInfo& info, const std::vector<std::string>& positional,
                      const std::vector<std::pair<std::string, std::vector<std::string>>>& aliases,
                      const std::vector<PlannerKind::Word>& words) {
  std::string form = info.name;
  if (!positional.empty()) {
    std::string upper;
    for (const std::string& k : positional) {
      std::string u = k;
      std::transform(u.begin(), u.end(), u.begin(), [](unsigned char c) { return std::toupper(c); });
      upper += (upper.empty() ? "" : ",") + u;
    }
    form += " | " + info.name + "(" + upper + ")";
  }
  const fields::Flat defaults = info.defaults();
  if (!defaults.empty()) form += " | " + info.name + ":KEY=VALUE,...";
  char line[200];
  std::snprintf(line, sizeof line, "  %-38s %s%s\n", form.c_str(), info.summary.c_str(),
                info.origin == "built in" ? "" : (" [" + info.origin + "]").c_str());
  std::string s = line;
  std::string keys = "    ";
  for (const auto& [key, value] : defaults) keys += " " + key + "=" + spec_value(value);
  for (const auto& [alias, targets] : aliases) {
    std::string to;
    for (const std::string& t : targets) to += (to.empty() ? "" : " and ") + t;
    keys += " (" + alias + " sets " + to + ")";
  }
  for (const PlannerKind::Word& w : words) keys += " (" + w.key + "=" + w.word + " sets " + w.target + "=" + w.value + ")";
  return defaults.empty() ? s : s + keys + "\n";
}

}  // namespace

std::string planner_spec_help() {
  std::string s = "Planner specs:\n";
  for (const PlannerKind* k : planners().all()) s += kind_help(k->info, k->positional, k->aliases, k->words);
  return s;
}

std::string controller_spec_help() {
  std::string s = "Controller specs:\n";
  for (const ControllerKind* k : controllers().all()) s += kind_help(k->info, {}, {}, {});
  return s;
}

}  // namespace catchsim
