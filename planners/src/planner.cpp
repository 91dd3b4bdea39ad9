#include "catchsim/planners/planner.hpp"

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

/// A planner as a spec names it: its parameters are its parameter struct's field list.
struct PlannerKind {
  std::string name;      ///< in specs, lower case
  std::string summary;
  std::vector<std::string> positional;  ///< keys that name(a,b,c) sets, in order
  std::vector<std::pair<std::string, std::vector<std::string>>> aliases;  ///< one key setting several
  struct Word {
    std::string key, word, target, value;  ///< key=word in a spec sets target=value instead
  };
  std::vector<Word> words;
  std::unique_ptr<Planner> (*make)(const RobotModel&, const Spec&, const PlannerKind&, const std::string& text);
  Flat (*defaults)();  ///< the parameters' keys and defaults (for a default robot): help and "known:"
};

/// The spec's values by key: positional ones given their keys, aliases expanded, unknown keys
/// refused with the list of known ones.
std::map<std::string, std::string> spec_values(const PlannerKind& kind, const Spec& spec, const std::string& text) {
  std::map<std::string, std::string> values;
  if (!spec.positional.empty()) {
    if (kind.positional.empty())
      throw InputError(kind.name + ": takes key=value parameters, got '" + fields::shown_word(text) + "'");
    if (spec.positional.size() != kind.positional.size()) {
      std::string form;
      for (const std::string& k : kind.positional) form += (form.empty() ? "" : ",") + k;
      throw InputError(kind.name + ": expected " + kind.name + "(" + form + "), got " +
                       std::to_string(spec.positional.size()) + " values in '" + fields::shown_word(text) + "'");
    }
    for (std::size_t i = 0; i < spec.positional.size(); ++i) values[kind.positional[i]] = spec.positional[i];
  }
  std::vector<std::string> known;
  for (const auto& [key, value] : kind.defaults()) known.push_back(key);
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
        throw InputError(kind.name + ": unknown parameter '" + fields::shown_word(key) + "' (known: " + list + ")");
      }
      values[t] = value;
    }
  }
  return values;
}

template <class Params, class Impl>
std::unique_ptr<Planner> make_from_spec(const RobotModel& model, const Spec& spec, const PlannerKind& kind,
                                        const std::string& text) {
  Params params = Params::defaults(model);
  std::map<std::string, std::string> values = spec_values(kind, spec, text);
  SpecReader reader(kind.name, values);
  params.fields(reader);
  return std::make_unique<Impl>(model, params);
}

template <class Params>
Flat default_values() {
  Params p;
  return fields::flatten(fields::of(p));
}

const std::vector<PlannerKind>& planner_kinds() {
  static const std::vector<PlannerKind> kinds = [] {
    std::vector<PlannerKind> k;
    k.push_back({"ds", "discrete search (Algorithm 1)", {"dx", "dy", "dt"}, {{"range", {"range_x", "range_y"}}},
                 {{"range", "auto", "auto_range", "true"}},
                 make_from_spec<DiscreteSearchParams, DiscreteSearchPlanner>, default_values<DiscreteSearchParams>});
    k.push_back({"sqp", "SLSQP baseline (NLopt)", {}, {}, {}, make_from_spec<SqpParams, SqpPlanner>,
                 default_values<SqpParams>});
    k.push_back({"ds+sqp", "DS polished by SQP; SLSQP when the grid has no catch",
                 {"dx", "dy", "dt"}, {{"range", {"range_x", "range_y"}}},
                 {{"range", "auto", "auto_range", "true"}, {"range", "fixed", "auto_range", "false"}},
                 make_from_spec<HybridParams, HybridPlanner>, default_values<HybridParams>});
    return k;
  }();
  return kinds;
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

PlanResult Planner::plan(const CatchProblem& problem) {
  const auto start = std::chrono::steady_clock::now();
  validate_problem(problem);
  PlanResult result = solve(problem);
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
  for (const PlannerKind& kind : planner_kinds())
    if (kind.name == spec.name) return kind.make(model, spec, kind, text);
  std::string known;
  for (const PlannerKind& kind : planner_kinds()) known += (known.empty() ? "" : ", ") + kind.name;
  throw InputError("unknown planner '" + fields::shown_word(spec.name) + "' in spec '" + fields::shown_word(text) + "' (known: " + known + ")");
}

std::string planner_spec_help() {
  std::string s = "Planner specs:\n";
  for (const PlannerKind& kind : planner_kinds()) {
    std::string form = kind.name;
    if (!kind.positional.empty()) {
      std::string upper;
      for (const std::string& k : kind.positional) {
        std::string u = k;
        std::transform(u.begin(), u.end(), u.begin(), [](unsigned char c) { return std::toupper(c); });
        upper += (upper.empty() ? "" : ",") + u;
      }
      form += " | " + kind.name + "(" + upper + ")";
    }
    form += " | " + kind.name + ":KEY=VALUE,...";
    char line[160];
    std::snprintf(line, sizeof line, "  %-38s %s\n", form.c_str(), kind.summary.c_str());
    s += line;
    std::string defaults = "    ";
    for (const auto& [key, value] : kind.defaults()) defaults += " " + key + "=" + spec_value(value);
    for (const auto& [alias, targets] : kind.aliases) {
      std::string to;
      for (const std::string& t : targets) to += (to.empty() ? "" : " and ") + t;
      defaults += " (" + alias + " sets " + to + ")";
    }
    for (const PlannerKind::Word& w : kind.words) defaults += " (" + w.key + "=" + w.word + " sets " + w.target + "=" + w.value + ")";
    s += defaults + "\n";
  }
  return s;
}

}  // namespace catchsim
