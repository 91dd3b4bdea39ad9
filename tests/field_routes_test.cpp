// Every field of a scenario's trial section is reached the same way by each route a user has to it:
// a scenario file (or --config), a sweep's --param and TrialConfig::set_fields, which the flags
// (--set and the named ones) and the Python keywords go through (python/tests/test_engine.py
// walks those). The fields come from the scenario's JSON Schema, the values from each field's range.

#include "catchsim/experiments/sweep.hpp"
#include "catchsim/sim/surfaces.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <optional>
#include <cmath>
#include <set>
#include <string>
#include <vector>

namespace catchsim {
namespace {

using nlohmann::json;

struct Leaf {
  std::string path;
  json schema;
};

void leaves(const json& node, const std::string& path, std::vector<Leaf>& out) {
  if (node.value("type", "") == "object" && node.contains("properties")) {
    for (const auto& [key, sub] : node["properties"].items()) leaves(sub, path.empty() ? key : path + "." + key, out);
    return;
  }
  out.push_back({path, node});
}

fields::FieldList shared(Scenario& s) {
  return [&s](fields::Archive& a) { s.trial.shared_fields(a); };
}

/// The trial's values as JSON, by path.
json trial_json(const Scenario& s) { return json::parse(fields::write_json(shared(const_cast<Scenario&>(s)))); }

json at(const json& j, const std::string& path) {
  json node = j;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = path.find('.', start);
    node = node.at(path.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (dot == std::string::npos) return node;
    start = dot + 1;
  }
}

/// Values other than `now` that the field's schema allows, nearest first; a text field may also be
/// one of `names` (the pair table's materials).
std::vector<json> candidates(const json& schema, const json& now, const std::set<std::string>& names) {
  std::vector<json> out;
  const std::string type = schema.value("type", "");
  auto number_candidates = [&](double v) {
    const double lo = schema.value("minimum", schema.value("exclusiveMinimum", -1e300));
    const double hi = schema.value("maximum", schema.value("exclusiveMaximum", 1e300));
    std::vector<double> c;
    for (double x : {v * 1.5, v * 0.5, v + 0.01, v - 0.01, v + 1.0, v + 0.001, v - 0.001, 2.0 * v, v + 10.0,
                     0.5 * (lo + hi), lo + 1e-3 * (hi - lo), hi})
      if (std::isfinite(x) && x != v && x > lo - 1e-300 && x <= hi &&
          !(schema.contains("exclusiveMinimum") && x <= lo) && !(schema.contains("exclusiveMaximum") && x >= hi))
        c.push_back(x);
    return c;
  };
  if (type == "number") {
    for (double x : number_candidates(now.get<double>())) out.emplace_back(x);
  } else if (type == "integer") {
    const long long v = now.get<long long>();
    for (long long x : {v + 1, v - 1, v + 2, v * 2, v + 10})
      if (x >= schema.value("minimum", -(1LL << 53)) && x <= schema.value("maximum", 1LL << 53) && x != v)
        out.emplace_back(x);
  } else if (type == "boolean") {
    out.emplace_back(!now.get<bool>());
  } else if (type == "string") {
    if (schema.contains("enum")) {
      for (const json& e : schema["enum"])
        if (e != now) out.push_back(e);
    } else {
      for (const std::string& n : names)
        if (n != now) out.emplace_back(n);
      out.emplace_back(now.get<std::string>() + "_probe");
    }
  } else if (type == "array" && now.is_array() && !now.empty() && now[0].is_number()) {
    for (double x : {0.01, -0.01, 0.1}) {
      json v = now;
      v[0] = v[0].get<double>() + x;
      out.push_back(v);
    }
  }
  return out;
}

/// The paths whose values differ, with list elements named by their list. A field that one side
/// has and the other has not (a bottle's neck, a pair's restitution once a ball names its material)
/// is the field list's own rule, not a value set: it does not count.
std::set<std::string> changed(const Scenario& a, const Scenario& b) {
  std::set<std::string> out;
  for (const fields::Difference& d : fields::differences(fields::flatten(shared(const_cast<Scenario&>(a))),
                                                         fields::flatten(shared(const_cast<Scenario&>(b)))))
    if (d.a != "(absent)" && d.b != "(absent)") out.insert(d.path.substr(0, d.path.find('[')));
  return out;
}

TEST(FieldRoutes, EveryTrialFieldIsReachedAlikeByAScenarioFileASweepAndSetFields) {
  const Scenario base;
  const json schema = json::parse(fields::json_schema(shared(const_cast<Scenario&>(base)), "trial"));
  std::vector<Leaf> all;
  leaves(schema, "", all);
  ASSERT_GT(all.size(), 80u);
  const json defaults = trial_json(base);
  const ThrowDistribution distribution;
  const PairTable pairs = load_pair_table(testing::asset("contact/pairs.json"));
  std::set<std::string> materials;
  for (const ContactPair& p : pairs.pairs) materials.insert({p.ball, p.surface});
  std::vector<std::string> unreachable;
  int checked = 0;
  for (const Leaf& leaf : all) {
    SCOPED_TRACE(leaf.path);
    // The cameras and the sensing that uses them are set together, never alone: the camera tests
    // (CameraTrial, Python's camera test against the CLI) set them through a scenario and keywords.
    if (leaf.path == "cameras" || leaf.path == "sensing") continue;
    // The first value other than the default that makes a valid trial, found through set_fields.
    std::optional<json> value;
    Scenario set;
    for (const json& v : candidates(leaf.schema, at(defaults, leaf.path), materials)) {
      Scenario s = base;
      try {
        s.trial.set_fields({{leaf.path, v.dump()}}, "trial", &pairs);
        s.trial.validate();
      } catch (const InputError&) {
        continue;
      }
      value = v;
      set = s;
      break;
    }
    if (!value) {
      unreachable.push_back(leaf.path);
      continue;
    }
    ++checked;
    EXPECT_EQ(at(trial_json(set), leaf.path), *value);
    // What changes besides the field itself: the estimator follows a sensor noise set on its own,
    // and an assumed noise set is every observation's.
    std::set<std::string> expected{leaf.path};
    if (leaf.path == "mocap.noise_sigma") expected.insert("estimator.noise_sigma");
    if (leaf.path == "estimator.noise_sigma") expected.insert("estimator.observation_noise");
    // A material brings its pair's coefficients, as a ball or cup file naming it does.
    const bool material = leaf.path.size() > 9 && leaf.path.compare(leaf.path.size() - 9, 9, ".material") == 0;
    if (!material) {
      EXPECT_EQ(changed(base, set), expected);
    }

    // A scenario file's "trial" section, as --config and --profile read it: the field alone.
    Scenario from_file = base;
    fields::from_json(json{{"trial", json::parse(fields::path_patch(leaf.path, value->dump(), "test"))}}.dump(),
                      "--config", from_file, fields::Mode::Overrides);
    EXPECT_EQ(at(trial_json(from_file), leaf.path), *value);
    if (!material) {
      EXPECT_EQ(changed(base, from_file), std::set<std::string>{leaf.path});
    }

    // A sweep's --param, given the value as text as the command line gives it.
    Scenario swept = base;
    ThrowDistribution d = distribution;
    const std::string text = value->is_string() ? value->get<std::string>() : value->dump();
    apply_sweep_point({SweepParam{leaf.path, {text}}}, {text}, swept, d, &pairs);
    EXPECT_EQ(at(trial_json(swept), leaf.path), *value);
    EXPECT_EQ(changed(base, swept), changed(base, set));
  }
  // A field that takes no other value (a name, a kind another field decides) is listed, not hidden.
  EXPECT_EQ(unreachable, std::vector<std::string>{}) << checked << " fields checked";
}

TEST(FieldRoutes, AnIndexedPathSetsOneElementOfAListAndNamesWhatIsNotThere) {
  TrialConfig c;
  c.cameras.resize(2);
  c.cameras[1].rate_hz = 90.0;
  c.cameras[1].name = "second";
  c.set_fields({{"cameras[1].rate_hz", "60"}, {"cameras[0].position", "[1,2,3]"}}, "trial");
  EXPECT_EQ(c.cameras.size(), 2u);
  EXPECT_EQ(c.cameras[1].rate_hz, 60.0);
  EXPECT_EQ(c.cameras[1].name, "second") << "the element's other fields stay";
  EXPECT_EQ(c.cameras[0].position, Eigen::Vector3d(1, 2, 3));
  for (const auto& [path, says] :
       {std::pair{"cameras[2].rate_hz", "cameras[2].rate_hz: no [2]: cameras has 2 elements"},
        std::pair{"cameras[x].rate_hz", "'[x].rate_hz' is not an index [N]"},
        std::pair{"cameras[0].rat", "no field 'rat' there"}, std::pair{"camera[0].rate_hz", "no field 'camera' there"}}) {
    try {
      c.set_fields({{path, "30"}}, "trial");
      ADD_FAILURE() << path << " was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
      EXPECT_EQ(e.field(), path);
    }
  }
}

}  // namespace
}  // namespace catchsim
