#include "catchsim/experiments/sweep.hpp"

#include "catchsim/planners/planner.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <optional>
#include <ostream>
#include <set>
#include <sstream>

namespace catchsim {
namespace {

namespace fs = std::filesystem;
constexpr const char* kSweepFormat = "catchsim-sweep-1";
constexpr const char* kDistributionPrefix = "distribution.";

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t"), b = s.find_last_not_of(" \t");
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

bool whole_number(const std::string& s, double& v) {
  if (s.empty()) return false;
  char* end = nullptr;
  v = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size() && std::isfinite(v);
}

struct SweepFile {
  std::vector<SweepParam> params;
  void fields(fields::Archive& a) {
    std::string format = kSweepFormat;
    a.text("format", format, fields::Need::Required, {kSweepFormat});
    a.objects("params", params, 1, 64);
  }
};

std::string point_dir(const std::string& dir, std::size_t k) {
  char name[32];
  std::snprintf(name, sizeof name, "%03zu", k);
  return (fs::path(dir) / "points" / name).string();
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& x : v) s += (s.empty() ? "" : ",") + x;
  return s;
}

}  // namespace

void SweepParam::fields(fields::Archive& a) {
  a.text("name", name);
  a.texts("values", values);
}

SweepParam parse_sweep_param(const std::string& text) {
  // A sweep's manifest holds its parameters, and JSON holds only UTF-8.
  fields::require_utf8(text, "--param");
  const std::string usage = "--param: expected NAME=V1,V2,... or NAME=LO:HI:N, got '" + text + "'";
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos) throw InputError(usage);
  SweepParam p;
  p.name = trim(text.substr(0, eq));
  const std::string rhs = trim(text.substr(eq + 1));
  if (p.name.empty() || rhs.empty()) throw InputError(usage);
  const std::string where = "--param " + p.name;

  // LO:HI:N, when it is three numbers.
  std::vector<std::string> parts;
  for (std::size_t start = 0;;) {
    const std::size_t colon = rhs.find(':', start);
    parts.push_back(trim(rhs.substr(start, colon == std::string::npos ? std::string::npos : colon - start)));
    if (colon == std::string::npos) break;
    start = colon + 1;
  }
  double lo = 0.0, hi = 0.0, n = 0.0;
  if (parts.size() == 3 && whole_number(parts[0], lo) && whole_number(parts[1], hi) && whole_number(parts[2], n)) {
    if (n != std::floor(n) || n < 2 || n > 1000)
      throw InputError(where + ": LO:HI:N needs N a whole number from 2 to 1000, got " + parts[2]);
    if (!(hi > lo)) throw InputError(where + ": LO:HI:N needs HI above LO, got " + parts[0] + ":" + parts[1]);
    for (int i = 0; i < static_cast<int>(n); ++i) {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.12g", lo + (hi - lo) * i / (n - 1.0));
      p.values.emplace_back(buf);
    }
    return p;
  }
  // Values split at the commas outside parentheses and brackets, so that ds(0.05,0.05,0.05) and
  // a vector [1,2,3] stay one; for planners, a piece that is a key=value alone continues the spec before it (ds:match=1,soft=1),
  // since every spec starts with a name.
  std::vector<std::string> pieces;
  int depth = 0;
  std::string value;
  for (char c : rhs) {
    if (c == '(' || c == '[') ++depth;
    if (c == ')' || c == ']') --depth;
    if (c == ',' && depth == 0) {
      pieces.push_back(trim(value));
      value.clear();
    } else {
      value += c;
    }
  }
  pieces.push_back(trim(value));
  for (const std::string& piece : pieces) {
    if (piece.empty()) throw InputError(where + ": an empty value in '" + rhs + "'");
    const bool continues = p.name == "planner" && !p.values.empty() && piece.find('=') != std::string::npos &&
                           piece.find_first_of(":(") == std::string::npos &&
                           p.values.back().find(':') != std::string::npos;
    if (continues) {
      p.values.back() += "," + piece;
      continue;
    }
    p.values.push_back(piece);
  }
  for (std::size_t i = 0; i < p.values.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (p.values[i] == p.values[j]) throw InputError(where + ": the value " + p.values[i] + " is given twice");
  return p;
}

std::vector<std::vector<std::string>> sweep_points(const std::vector<SweepParam>& params) {
  if (params.empty()) throw InputError("sweep: at least one --param is needed");
  std::size_t count = 1;
  std::set<std::string> names;
  for (const SweepParam& p : params) {
    if (p.values.empty()) throw InputError("--param " + p.name + ": no values");
    if (!names.insert(p.name).second) throw InputError("--param " + p.name + ": given twice");
    if (count > kMaxSweepPoints / p.values.size())
      throw InputError("sweep: more than " + std::to_string(kMaxSweepPoints) + " points in the grid");
    count *= p.values.size();
  }
  std::vector<std::vector<std::string>> points;
  for (std::size_t k = 0; k < count; ++k) {
    std::vector<std::string> values(params.size());
    std::size_t rest = k;
    for (std::size_t i = params.size(); i-- > 0;) {
      values[i] = params[i].values[rest % params[i].values.size()];
      rest /= params[i].values.size();
    }
    points.push_back(values);
  }
  return points;
}

void apply_sweep_point(const std::vector<SweepParam>& params, const std::vector<std::string>& values,
                       Scenario& scenario, ThrowDistribution& distribution, const PairTable* pairs,
                       const CameraNamed& camera_named) {
  auto where = [&](std::size_t i) { return "--param " + params[i].name + "=" + values.at(i); };
  std::vector<TrialConfig::FieldValue> trial;
  std::vector<std::size_t> trial_params;
  for (std::size_t i = 0; i < params.size(); ++i) {
    const std::string& name = params[i].name;
    const std::string& v = values.at(i);
    try {
      if (name == "planner") {
        scenario.campaign.planners = {v};
      } else if (name == "camera") {
        if (!camera_named) throw InputError("a camera by name needs the command's assets (catchsim sweep)", "camera");
        // First, so that a parameter of its fields (cameras[0].rate_hz) sets them on it.
        trial.insert(trial.begin(), {{"sensing", "\"cameras\""}, {"cameras", "[" + fields::write_json(fields::of(camera_named(v))) + "]"}});
        trial_params.push_back(i);
      } else if (name.compare(0, std::strlen(kDistributionPrefix), kDistributionPrefix) == 0) {
        const std::string field = name.substr(std::strlen(kDistributionPrefix));
        fields::read_json(fields::path_patch(field, fields::value_json(v), where(i)), "distribution", fields::of(distribution),
                          fields::Mode::Overrides);
        validate_distribution(distribution, "distribution");
      } else {
        fields::path_patch(name, "0", where(i));  // a path, before any is set
        trial.push_back({name, fields::value_json(v)});
        trial_params.push_back(i);
      }
    } catch (const InputError& e) {
      throw e.within(where(i) + ": ");
    }
  }
  // Together, so that the estimator follows the sensor's noise unless it is swept itself; an
  // error is the parameter's whose field it names (one under it, for a whole object swept).
  try {
    scenario.trial.set_fields(trial, "trial", pairs);
    scenario.trial.validate();
  } catch (const InputError& e) {
    for (std::size_t i : trial_params) {
      const std::string& name = params[i].name;
      if (fields::within_path(e.field(), name)) throw e.within(where(i) + ": ");
    }
    std::string all;
    for (std::size_t i : trial_params) all += (all.empty() ? "" : " ") + where(i);
    throw e.within(all + ": ");
  }
}

SweepSummary run_sweep(const RobotModel& model, const RobotDescription& description,
                       const ThrowDistribution& distribution, const SweepConfig& config, std::ostream* progress) {
  const std::vector<std::vector<std::string>> points = sweep_points(config.params);
  // Every point is resolved before any runs: a bad value stops the sweep before its first trial.
  std::vector<std::pair<Scenario, ThrowDistribution>> resolved;
  std::optional<PairTable> pairs;
  if (!config.scenario.inputs.pairs.path.empty()) pairs = load_pair_table(config.scenario.inputs.pairs.path);
  for (const std::vector<std::string>& values : points) {
    Scenario s = config.scenario;
    ThrowDistribution d = distribution;
    apply_sweep_point(config.params, values, s, d, pairs ? &*pairs : nullptr, config.camera_named);
    for (std::size_t i = 0; i < config.params.size(); ++i) {
      if (config.params[i].name != "planner") continue;
      try {
        make_planner(parse_campaign_planner(values[i]).spec, model);
      } catch (const InputError& e) {
        throw InputError("--param planner=" + values[i] + ": " + e.what());
      }
    }
    resolved.emplace_back(std::move(s), std::move(d));
  }
  const fs::path file = fs::path(config.out_dir) / "sweep.json";
  std::error_code ec;
  SweepFile mine{config.params};
  if (fs::exists(file, ec)) {
    if (!config.resume)
      throw InputError(file.string() + " exists: pass --resume to continue that sweep, or another --out");
    SweepFile old;
    fields::from_json(fields::read_file(file.string(), "sweep"), file.string(), old);
    for (std::size_t i = 0; i < std::max(old.params.size(), mine.params.size()); ++i) {
      const std::string a = i < old.params.size() ? old.params[i].name + "=" + joined(old.params[i].values) : "(none)";
      const std::string b = i < mine.params.size() ? mine.params[i].name + "=" + joined(mine.params[i].values) : "(none)";
      if (a != b)
        throw InputError(file.string() + ": cannot resume: the sweep there has --param " + a + ", this run " + b);
    }
  } else {
    fs::create_directories(config.out_dir, ec);
    if (ec) throw_file_error(config.out_dir + ": cannot create the sweep directory", ec.value());
    fields::write_file(file.string(), fields::to_json(mine, 2) + "\n");
  }
  for (std::size_t k = 0; k < points.size(); ++k) {
    if (progress != nullptr) {
      *progress << "sweep: point " << k + 1 << "/" << points.size() << ":";
      for (std::size_t i = 0; i < config.params.size(); ++i)
        *progress << " " << config.params[i].name << "=" << points[k][i];
      *progress << "\n";
    }
    CampaignConfig c;
    c.scenario = resolved[k].first;
    c.jobs = config.jobs;
    c.out_dir = point_dir(config.out_dir, k);
    c.resume = config.resume;
    c.progress_style = config.progress_style;
    c.notes = config.notes;
    c.cameras = config.cameras;
    if (config.on_progress)
      c.on_progress = [&config, k, n = points.size()](const ProgressSnapshot& p) {
        ProgressSnapshot at = p;
        at.point = k;
        at.points = n;
        return config.on_progress(at);
      };
    run_campaign(model, description, resolved[k].second, c, progress).get();
  }
  const SweepSummary s = summarize_sweep(config.out_dir);
  write_sweep_summary(s, config.out_dir);
  return s;
}

SweepSummary summarize_sweep(const std::string& dir) {
  const std::string file = (fs::path(dir) / "sweep.json").string();
  SweepFile f;
  fields::from_json(fields::read_file(file, "sweep"), file, f);
  SweepSummary s;
  for (const SweepParam& p : f.params) s.params.push_back(p.name);
  const std::vector<std::vector<std::string>> points = sweep_points(f.params);
  for (std::size_t k = 0; k < points.size(); ++k) {
    const std::string d = point_dir(dir, k);
    std::error_code ec;
    if (!fs::exists(fs::path(d) / "manifest.json", ec)) continue;  // not reached yet
    if (s.rows.empty()) {
      const Scenario m = read_manifest(d);
      s.throws = m.campaign.throws;
      s.distribution = m.recorded.files.empty() ? m.campaign.distribution : "recorded";
      s.profile = m.profile;
      s.seed = m.campaign.seed;
    }
    for (const PlannerSummary& p : summarize_campaign(d).planners) s.rows.push_back({points[k], p});
  }
  return s;
}

SweepSummary merge_sweeps(const std::vector<std::string>& shard_dirs, const std::string& out_dir) {
  if (shard_dirs.empty()) throw InputError("merge: no sweep shards given");
  std::vector<SweepFile> files;
  for (const std::string& d : shard_dirs) {
    const std::string file = (fs::path(d) / "sweep.json").string();
    SweepFile f;
    fields::from_json(fields::read_file(file, "sweep"), file, f);
    const SweepFile& first = files.empty() ? f : files.front();
    for (std::size_t i = 0; i < std::max(first.params.size(), f.params.size()); ++i) {
      const std::string a = i < first.params.size() ? first.params[i].name + "=" + joined(first.params[i].values) : "(none)";
      const std::string b = i < f.params.size() ? f.params[i].name + "=" + joined(f.params[i].values) : "(none)";
      if (a != b)
        throw InputError(file + ": not a shard of the same sweep: --param " + b + " there, " + a + " in " +
                         shard_dirs.front());
    }
    files.push_back(f);
  }
  std::error_code ec;
  if (fs::exists(fs::path(out_dir) / "sweep.json", ec)) throw InputError(out_dir + ": a sweep is already there");
  const std::vector<std::vector<std::string>> points = sweep_points(files.front().params);
  for (std::size_t k = 0; k < points.size(); ++k) {
    std::vector<std::string> parts;
    for (const std::string& d : shard_dirs) parts.push_back(point_dir(d, k));
    merge_campaigns(parts, point_dir(out_dir, k));
  }
  fields::write_file((fs::path(out_dir) / "sweep.json").string(), fields::to_json(files.front(), 2) + "\n");
  const SweepSummary s = summarize_sweep(out_dir);
  write_sweep_summary(s, out_dir);
  return s;
}

void print_sweep_summary(const SweepSummary& s, std::ostream& out) {
  out << "sweep summary: " << s.rows.size() << " rows\n";
  const std::vector<SummaryColumn>& columns = sweep_summary_columns();
  std::vector<std::string> head = s.params;
  std::vector<bool> left(s.params.size(), true);
  for (const SummaryColumn& c : columns) head.push_back(c.heading);
  const std::vector<bool> summary_left = left_aligned(columns);
  left.insert(left.end(), summary_left.begin(), summary_left.end());
  std::vector<std::vector<std::string>> rows;
  for (const SweepRow& r : s.rows) {
    std::vector<std::string> cells = r.values;
    const std::vector<std::string> summary = summary_cells(r.summary, columns);
    cells.insert(cells.end(), summary.begin(), summary.end());
    rows.push_back(std::move(cells));
  }
  out << text_table(head, rows, left);
}

void write_sweep_summary(const SweepSummary& s, const std::string& dir) {
  // The parameters' columns, then the planner summary's field list (as a campaign's summary.csv).
  std::string csv;
  for (const std::string& p : s.params) csv += fields::csv_cell(p) + ",";
  csv += fields::csv_header(fields::of(PlannerSummary{})) + "\n";
  nlohmann::json rows = nlohmann::json::array();
  for (const SweepRow& r : s.rows) {
    nlohmann::json row = nlohmann::json::object();
    row["values"] = nlohmann::json::object();
    for (std::size_t i = 0; i < s.params.size(); ++i) {
      csv += fields::csv_cell(r.values[i]) + ",";
      row["values"][s.params[i]] = r.values[i];
    }
    csv += fields::csv_row(fields::of(r.summary)) + "\n";
    row.update(nlohmann::json::parse(fields::to_json(r.summary)));
    rows.push_back(std::move(row));
  }
  std::ostringstream text;
  print_sweep_summary(s, text);
  fields::write_file((fs::path(dir) / "sweep.txt").string(), text.str());
  fields::write_file((fs::path(dir) / "sweep.csv").string(), csv);
  fields::write_file((fs::path(dir) / "sweep_summary.json").string(),
                     nlohmann::json{{"params", s.params}, {"rows", rows}}.dump(2) + "\n");
}

}  // namespace catchsim
