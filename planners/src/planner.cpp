#include "catchsim/planners/planner.hpp"

#include "catchsim/planners/discrete_search.hpp"
#include "catchsim/planners/sqp.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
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

double parse_number(const std::string& planner, const std::string& key, const std::string& text) {
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE || !std::isfinite(v))
    throw InputError(planner + ": parameter " + key + ": '" + text + "' is not a finite number");
  return v;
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
    if (t.back() != ')') throw InputError("planner spec '" + text + "': missing ')'");
    spec.name = lower(trim(t.substr(0, paren)));
    const std::string inner = t.substr(paren + 1, t.size() - paren - 2);
    if (!trim(inner).empty()) spec.positional = split(inner, ',');
  } else {
    spec.name = lower(trim(t.substr(0, colon)));
    if (colon != std::string::npos) {
      for (const std::string& kv : split(t.substr(colon + 1), ',')) {
        const auto eq = kv.find('=');
        if (eq == std::string::npos)
          throw InputError("planner spec '" + text + "': expected key=value, got '" + kv + "'");
        spec.keyed.emplace_back(lower(trim(kv.substr(0, eq))), trim(kv.substr(eq + 1)));
      }
    }
  }
  return spec;
}

constexpr double kDeg = kPi / 180.0;

std::string short_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace

std::unique_ptr<Planner> make_planner(const std::string& text, const RobotModel& model) {
  const Spec spec = parse_spec(text);
  if (spec.name == "ds") {
    DiscreteSearchParams p;
    p.q6 = model.q6_fixed;
    if (!spec.positional.empty()) {
      if (spec.positional.size() != 3)
        throw InputError("ds: expected ds(dx,dy,dt), got " + std::to_string(spec.positional.size()) +
                         " values in '" + text + "'");
      p.dx = parse_number("ds", "dx", spec.positional[0]);
      p.dy = parse_number("ds", "dy", spec.positional[1]);
      p.dt = parse_number("ds", "dt", spec.positional[2]);
    }
    for (const auto& [k, v] : spec.keyed) {
      const double d = parse_number("ds", k, v);
      if (k == "dx") p.dx = d;
      else if (k == "dy") p.dy = d;
      else if (k == "dt") p.dt = d;
      else if (k == "range") p.range_x = p.range_y = d;
      else if (k == "range_x") p.range_x = d;
      else if (k == "range_y") p.range_y = d;
      else if (k == "t_cap") p.t_cap = d;
      else if (k == "q6_deg") p.q6 = d * kDeg;
      else throw InputError("ds: unknown parameter '" + k + "' (known: dx, dy, dt, range, range_x, range_y, t_cap, q6_deg)");
    }
    return std::make_unique<DiscreteSearchPlanner>(model, p);
  }
  if (spec.name == "sqp") {
    if (!spec.positional.empty()) throw InputError("sqp: takes key=value parameters, got '" + text + "'");
    SqpParams p;
    for (const auto& [k, v] : spec.keyed) {
      const double d = parse_number("sqp", k, v);
      if (k == "t_init") p.t_init = d;
      else if (k == "t_cap") p.t_cap = d;
      else if (k == "max_evals") {
        if (d != std::floor(d) || d < 1 || d > 1e9)
          throw InputError("sqp: parameter max_evals: '" + v + "' is not a positive integer");
        p.max_evals = static_cast<int>(d);
      } else if (k == "max_time_ms") p.max_time_ms = d;
      else if (k == "position_tol") p.position_tol = d;
      else if (k == "normal_tol_deg") p.normal_tol = d * kDeg;
      else throw InputError("sqp: unknown parameter '" + k + "' (known: t_init, t_cap, max_evals, max_time_ms, position_tol, normal_tol_deg)");
    }
    return std::make_unique<SqpPlanner>(model, p);
  }
  throw InputError("unknown planner '" + spec.name + "' in spec '" + text + "' (known: ds, sqp)");
}

std::string planner_spec_help() {
  const DiscreteSearchParams ds;
  const SqpParams sqp;
  std::string s;
  s += "Planner specs:\n";
  s += "  ds | ds(DX,DY,DT) | ds:KEY=VALUE,...   discrete search (Algorithm 1)\n";
  s += "     dx=" + short_number(ds.dx) + " dy=" + short_number(ds.dy) + " dt=" + short_number(ds.dt) +
       " range=" + short_number(ds.range_x) + " (or range_x, range_y) t_cap=" +
       short_number(ds.t_cap) + " q6_deg=<robot's q6_fixed_deg>\n";
  s += "  sqp | sqp:KEY=VALUE,...                 SLSQP baseline (NLopt)\n";
  s += "     t_init=" + short_number(sqp.t_init) + " t_cap=" + short_number(sqp.t_cap) +
       " max_evals=" + std::to_string(sqp.max_evals) + " max_time_ms=0 (off) position_tol=" +
       short_number(sqp.position_tol) + " normal_tol_deg=1\n";
  return s;
}

}  // namespace catchsim
