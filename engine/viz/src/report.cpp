#include "catchsim/viz/report.hpp"

#include "catchsim/experiments/sweep.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "catchsim/experiments/campaign.hpp"
#include "catchsim/viz/plot.hpp"
#include "catchsim/viz/thumbnail.hpp"
#include "catchsim/planners/ball.hpp"

namespace catchsim {
namespace {

namespace fs = std::filesystem;

constexpr double kRadToDeg = 180.0 / kPi;

std::string html_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else if (c == '&') out += "&amp;";
    else if (c == '"') out += "&quot;";
    else out += c;
  }
  return out;
}

std::string img_tag(const Image& img, const std::string& alt) {
  return "<img alt=\"" + html_escape(alt) + "\" width=\"" + std::to_string(img.width) + "\" height=\"" +
         std::to_string(img.height) + "\" src=\"data:image/png;base64," + base64(encode_png(img)) + "\">";
}

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

/// The command that reruns one trial of the campaign exactly: its manifest holds every setting.
std::string rerun_command(const std::string& dir, const TrialRecord& r) {
  const CampaignPlanner p = parse_campaign_planner(r.planner);
  return "catchsim run --config " + (fs::path(dir) / "manifest.json").string() + " --index " + std::to_string(r.index) +
         " --planner '" + p.spec + "'" + (p.oracle ? " --oracle" : "");
}

bool numeric(const std::string& s) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  return !s.empty() && end == s.c_str() + s.size() && std::isfinite(v);
}

/// The end of a report page: a script that lets a headless browser check it (the title counts the
/// images that decoded), and the closing tags.
std::string page_end() {
  return "<script>window.addEventListener('load',function(){var im=document.images,ok=0;for(var i=0;i<im.length;i++)"
         "if(im[i].complete&&im[i].naturalWidth>0)ok++;document.title='catchsim report: '+ok+' of '+im.length+"
         "' images loaded';});</script>\n</body></html>\n";
}

Rgb outcome_color(const std::string& outcome) {
  return outcome == "caught" ? Rgb{40, 160, 70} : Rgb{210, 50, 40};
}

/// The report page, written section by section.
struct Page {
  const std::string& dir;
  const Scenario& manifest;
  const std::vector<TrialRecord>& rows;
  const CampaignSummary& summary;
  ReportSummary& out;
  std::string html;

  const std::vector<std::string>& planners() const { return manifest.campaign.planners; }
  void add(const std::string& s) { html += s; }
  void image(const Image& img, const std::string& alt) {
    add(img_tag(img, alt));
    ++out.images;
  }

  void header() {
    add("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>catchsim report</title>\n"
        "<style>body{font-family:sans-serif;margin:24px;color:#222;max-width:1400px}"
        "table{border-collapse:collapse;margin:8px 0}td,th{border:1px solid #bbb;padding:4px 10px;text-align:right}"
        "th{background:#eef}td:first-child,th:first-child{text-align:left}figure{display:inline-block;margin:6px}"
        "figcaption{font-size:12px;color:#555}img{border:1px solid #ddd}</style></head><body>\n");
    add("<h1>catchsim campaign report</h1>\n<p>" + html_escape(dir) + ": distribution <b>" +
        html_escape(manifest.campaign.distribution) + "</b>, " + std::to_string(summary.throws) + " throws, seed " +
        std::to_string(manifest.campaign.seed) + ", drag " + (manifest.trial.world.ball.drag ? "on" : "off") +
        ", estimator " + to_string(manifest.trial.estimator.model) + ", mocap noise " +
        fmt("%.4g", manifest.trial.mocap.noise_sigma) + " m.</p>\n");
  }

  void summary_table() {
    // Summary table, with the paper's Table III beside it.
    add("<h2>Summary</h2>\n<table><tr><th>planner</th><th>trials</th><th>caught</th><th>95 % interval</th>"
        "<th>plan ms mean</th><th>p50</th><th>p99</th><th>cost</th><th>failures</th></tr>\n");
    for (const PlannerSummary& p : summary.planners) {
      std::string reasons;
      for (const auto& [reason, n] : p.reasons) reasons += (reasons.empty() ? "" : ", ") + reason + " " + std::to_string(n);
      add("<tr><td>" + html_escape(p.planner) + "</td><td>" + std::to_string(p.trials) + "</td><td>" +
          fmt("%.2f %%", 100.0 * p.rate) + "</td><td>" + fmt("%.2f", 100.0 * p.ci_low) + "&ndash;" +
          fmt("%.2f %%", 100.0 * p.ci_high) + "</td><td>" + fmt("%.3f", p.plan_ms_mean) + "</td><td>" +
          fmt("%.3f", p.plan_ms_p50) + "</td><td>" + fmt("%.3f", p.plan_ms_p99) + "</td><td>" + fmt("%.4f", p.cost_mean) +
          "</td><td>" + (reasons.empty() ? "&ndash;" : html_escape(reasons)) + "</td></tr>\n");
    }
    add("</table>\n");
    if (summary.planners.size() >= 2)
      add("<p>Paired on the same throws: both caught " + std::to_string(summary.both) + ", only " +
          html_escape(summary.planners[0].planner) + " " + std::to_string(summary.only_first) + ", only " +
          html_escape(summary.planners[1].planner) + " " + std::to_string(summary.only_second) + ".</p>\n");
    add("<p>" + html_escape(kPaperTableIII) + ".</p>\n");
  }

  void throws_3d() {
    // The throws in 3D, coloured by the first planner's outcome, beside the campaign's robot.
    add("<h2>The throws (Fig. 5)</h2>\n");
    try {
      const RobotModel model = load_robot_model(manifest.inputs.robot.path);
      const RobotDescription description = load_robot_description(manifest.inputs.urdf.path);
      TrialTrace start;
      replay::State s{};
      for (int k = 0; k < kDof; ++k) s[static_cast<std::size_t>(7 + k)] = model.q_start[k];
      s[3] = -10.0;  // the ball out of sight
      start.states.push_back(s);
      RenderScene scene = trial_scene(start, model, description, 0.0, 900, 560);
      scene.spheres.clear();
      scene.lines.clear();
      std::vector<Eigen::Vector3d> frame_points;
      int drawn = 0;
      for (const TrialRecord& r : rows) {
        if (r.planner != planners().front() || drawn >= 400) continue;
        ++drawn;
        const BallParabola b = BallParabola::ballistic(r.release.p, r.release.v);
        RenderLine line{{}, 0.006, outcome_color(r.result.outcome), false};
        for (int k = 0; k <= 24; ++k) line.points.push_back(b.position(r.flight_time * k / 24.0));
        frame_points.insert(frame_points.end(), line.points.begin(), line.points.end());
        scene.lines.push_back(line);
        scene.spheres.push_back({r.release.p, 0.03, {90, 90, 200}});
      }
      for (const RenderMesh& m : scene.meshes) frame_points.push_back(m.pose.translation());
      frame_points.emplace_back(0, 0, 0);
      scene.camera = Camera::framing(frame_points, -115.0, 28.0, 900, 560);
      const auto renderer = make_renderer();
      image(renderer->render(scene, 900, 560), "throws in 3D");
      out.rendered_3d = true;
      add("<p>" + std::to_string(drawn) + " throws of " + html_escape(planners().front()) +
          ": green caught, red not; blue dots are the release points.</p>\n");
    } catch (const InputError& e) {  // no EGL here, or the campaign's robot files are gone
      out.note = e.what();
      add("<p><i>No 3D picture: " + html_escape(e.what()) + "</i></p>\n");
    }
  }

  void success_by_speed() {
    // Success rate against release speed, per planner.
    add("<h2>Success rate against throw speed</h2>\n");
    double vmin = 1e9, vmax = -1e9;
    for (const TrialRecord& r : rows) {
      vmin = std::min(vmin, r.release.v.norm());
      vmax = std::max(vmax, r.release.v.norm());
    }
    constexpr int kBins = 6;
    const double width = std::max((vmax - vmin) / kBins, 1e-6);
    for (const std::string& planner : planners()) {
      std::vector<int> caught(kBins, 0), total(kBins, 0);
      for (const TrialRecord& r : rows) {
        if (r.planner != planner) continue;
        const int bin = std::clamp(static_cast<int>((r.release.v.norm() - vmin) / width), 0, kBins - 1);
        ++total[static_cast<std::size_t>(bin)];
        caught[static_cast<std::size_t>(bin)] += r.result.outcome == "caught";
      }
      Bars bars;
      bars.title = planner;
      bars.x_label = "release speed [m/s]";
      bars.y_label = "caught [%]";
      bars.y_max = 100.0;
      for (int b = 0; b < kBins; ++b) {
        bars.categories.push_back(fmt("%.1f", vmin + width * b) + "-" + fmt("%.1f", vmin + width * (b + 1)));
        const auto n = static_cast<std::size_t>(b);
        bars.values.push_back(total[n] > 0 ? 100.0 * caught[n] / total[n] : std::nan(""));
        bars.annotations.push_back(std::to_string(caught[n]) + "/" + std::to_string(total[n]));
      }
      add("<figure>");
      image(bar_chart(bars, 560, 300), "success against speed, " + planner);
      add("</figure>\n");
    }
  }

  void arrival_points() {
    // Where the throws arrived (their aim point), by outcome, per planner.
    add("<h2>Success against arrival point</h2>\n");
    std::vector<Axes> scatter;
    for (const std::string& planner : planners()) {
      Series ok{"caught", {}, {}, outcome_color("caught"), Series::Style::Points, 1.5};
      Series bad{"not caught", {}, {}, outcome_color("missed"), Series::Style::Points, 2.0};
      for (const TrialRecord& r : rows) {
        if (r.planner != planner) continue;
        const BallParabola b = BallParabola::ballistic(r.release.p, r.release.v);
        const Eigen::Vector3d aim = b.position(r.flight_time);
        Series& s = r.result.outcome == "caught" ? ok : bad;
        s.x.push_back(aim.x());
        s.y.push_back(aim.y());
      }
      Axes a;
      a.title = planner + ": arrival point (world x, y)";
      a.x_label = "x [m]";
      a.y_label = "y [m]";
      a.series = {ok, bad};
      scatter.push_back(a);
    }
    image(plot_grid(scatter, std::min<int>(2, static_cast<int>(scatter.size())), 460, 380), "arrival points");
  }

  void compute_time() {
    // Planner compute time per planner.
    add("<h2>Planner compute time</h2>\n");
    std::vector<std::pair<std::string, std::vector<double>>> groups;
    for (const std::string& planner : planners()) {
      std::vector<double> ms;
      for (const TrialRecord& r : rows)
        if (r.planner == planner && r.result.mean_plan_ms > 0.0) ms.push_back(r.result.mean_plan_ms);
      groups.push_back({planner, ms});
    }
    image(histogram("mean compute time per plan, per trial", "ms (log scale)", groups, 30, 760, 320, true),
          "compute time");
  }

  void failure_thumbnails() {
    // The failures, as the campaign drew them.
    add("<h2>Failures</h2>\n");
    int failures = 0;
    for (const TrialRecord& r : rows) {
      if (r.result.outcome == "caught") continue;
      ++failures;
      const std::string png = thumbnail_path(dir, r.index, r.planner);
      std::error_code ec;
      if (!fs::exists(png, ec) || out.failure_thumbnails >= 60) continue;
      add("<figure>");
      image(read_png(png), r.planner + " " + std::to_string(r.index));
      // How to look closer: the replay when the campaign kept one, else the command that reruns it.
      const std::string replay_file = replay_path(dir, r.index, r.planner);
      const std::string rerun = fs::exists(replay_file, ec) ? "catchsim replay " + replay_file : rerun_command(dir, r);
      add("<figcaption>#" + std::to_string(r.index) + " " + html_escape(r.planner) + ": " + html_escape(r.result.outcome) +
          " &mdash; <code>" + html_escape(rerun) + "</code></figcaption></figure>\n");
      ++out.failure_thumbnails;
    }
    if (failures == 0) add("<p>None.</p>\n");
    else if (out.failure_thumbnails == 0)
      add("<p>" + std::to_string(failures) +
          " failures; run the campaign with <code>--thumbnails</code> (and <code>--record-replays failed</code>) to see them "
          "here.</p>\n");
  }

  void closing() { add(page_end()); }
};

}  // namespace

std::string base64(const std::string& bytes) {
  static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::uint32_t b0 = static_cast<unsigned char>(bytes[i]);
    const std::uint32_t b1 = i + 1 < bytes.size() ? static_cast<unsigned char>(bytes[i + 1]) : 0u;
    const std::uint32_t b2 = i + 2 < bytes.size() ? static_cast<unsigned char>(bytes[i + 2]) : 0u;
    const std::uint32_t n = b0 << 16 | b1 << 8 | b2;
    out += table[(n >> 18) & 63];
    out += table[(n >> 12) & 63];
    out += i + 1 < bytes.size() ? table[(n >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? table[n & 63] : '=';
  }
  return out;
}

Image joint_tracking_plot(const replay::Replay& r, int panel_width, int panel_height) {
  static const char* names[] = {"q1 shoulder pan", "q2 shoulder lift", "q3 elbow", "q4 wrist 1",
                                "q5 wrist 2",      "q6 wrist 3",       "base x",   "base y"};
  std::vector<Axes> panels;
  for (int k = 0; k < kDof; ++k) {
    const bool arm = k < kArmDof;
    const double scale = arm ? kRadToDeg : 1.0;
    Series desired{"desired", {}, {}, palette(1), Series::Style::DashedLine, 1.5};
    Series actual{"actual", {}, {}, palette(0), Series::Style::Line, 1.5};
    for (const replay::State& s : r.states) {
      desired.x.push_back(s[0]);
      desired.y.push_back(scale * s[static_cast<std::size_t>(23 + k)]);
      actual.x.push_back(s[0]);
      actual.y.push_back(scale * s[static_cast<std::size_t>(7 + k)]);
    }
    Axes a;
    a.title = names[k];
    a.x_label = "t [s]";
    a.y_label = arm ? "deg" : "m";
    a.series = {desired, actual};
    a.legend = k == 0;
    panels.push_back(a);
  }
  return plot_grid(panels, 4, panel_width, panel_height,
                   "Desired vs actual joint positions (" + r.header.planner + ", seed " + std::to_string(r.header.seed) +
                       ", index " + std::to_string(r.header.index) + ")");
}

ReportSummary write_campaign_report(const std::string& dir, const std::string& out_path) {
  ReportSummary out;
  out.path = out_path.empty() ? (fs::path(dir) / "report.html").string() : out_path;
  const Scenario manifest = read_manifest(dir);
  if (manifest.campaign.planners.empty()) throw InputError((fs::path(dir) / "manifest.json").string() + ": no planners");
  const std::vector<TrialRecord> rows = read_results((fs::path(dir) / "results.jsonl").string());
  if (rows.empty()) throw InputError((fs::path(dir) / "results.jsonl").string() + ": no trials yet");
  const CampaignSummary summary = summarize_results(rows, manifest.campaign.planners);
  Page page{dir, manifest, rows, summary, out, {}};
  page.header();
  page.summary_table();
  page.throws_3d();
  page.success_by_speed();
  page.arrival_points();
  page.compute_time();
  page.failure_thumbnails();
  page.closing();
  std::ofstream f(out.path, std::ios::trunc);
  if (!f) throw InputError(out.path + ": cannot write the report");
  f << page.html;
  if (!f.flush()) throw InputError(out.path + ": write failed");
  return out;
}

Image sweep_figure(const SweepSummary& s) {
  bool all_numeric = true;
  for (const SweepRow& r : s.rows) all_numeric = all_numeric && numeric(r.values[0]);
  if (!all_numeric) {
    Bars bars;
    bars.title = "success per point";
    bars.x_label = s.params[0];
    bars.y_label = "caught, %";
    bars.y_max = 100.0;
    for (const SweepRow& r : s.rows) {
      std::string label;
      for (const std::string& v : r.values) label += (label.empty() ? "" : " ") + v;
      bars.categories.push_back(label + " " + r.summary.planner);
      bars.values.push_back(100.0 * r.summary.rate);
      char a[48];
      std::snprintf(a, sizeof a, "%d/%d", r.summary.caught, r.summary.trials);
      bars.annotations.emplace_back(a);
    }
    return bar_chart(bars, 720, 360);
  }
  Axes axes;
  axes.title = "success against " + s.params[0] + " (dashed: 95 % interval)";
  axes.x_label = s.params[0];
  axes.y_label = "caught, %";
  axes.y_range = std::make_pair(0.0, 105.0);  // room above 100 % so that a line there shows
  std::map<std::string, int> line_of;
  std::vector<Series> mean, low, high;
  for (const SweepRow& r : s.rows) {
    std::string key = r.summary.planner;
    for (std::size_t i = 1; i < r.values.size(); ++i) key += ", " + s.params[i] + "=" + r.values[i];
    auto [it, fresh] = line_of.emplace(key, static_cast<int>(mean.size()));
    if (fresh) {
      const Rgb c = palette(it->second);
      mean.push_back({key, {}, {}, c, Series::Style::Line, 2.0});
      low.push_back({"", {}, {}, c, Series::Style::DashedLine, 1.0});
      high.push_back({"", {}, {}, c, Series::Style::DashedLine, 1.0});
    }
    const double x = std::strtod(r.values[0].c_str(), nullptr);
    const std::size_t k = static_cast<std::size_t>(it->second);
    mean[k].x.push_back(x);
    mean[k].y.push_back(100.0 * r.summary.rate);
    low[k].x.push_back(x);
    low[k].y.push_back(100.0 * r.summary.ci_low);
    high[k].x.push_back(x);
    high[k].y.push_back(100.0 * r.summary.ci_high);
  }
  for (std::size_t k = 0; k < mean.size(); ++k) {
    axes.series.push_back(mean[k]);
    Series dots = mean[k];  // each point marked, unlabelled
    dots.label.clear();
    dots.style = Series::Style::Points;
    axes.series.push_back(dots);
    axes.series.push_back(low[k]);
    axes.series.push_back(high[k]);
  }
  return plot(axes, 720, 420);
}

ReportSummary write_sweep_report(const std::string& dir, const std::string& out_path) {
  ReportSummary out;
  out.path = out_path.empty() ? (fs::path(dir) / "report.html").string() : out_path;
  const SweepSummary s = summarize_sweep(dir);
  if (s.rows.empty()) throw InputError((fs::path(dir) / "sweep.json").string() + ": no point has trials yet");
  std::string html = "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>catchsim sweep</title>\n"
                     "<style>body{font-family:sans-serif;margin:2em}table{border-collapse:collapse}"
                     "td,th{border:1px solid #ccc;padding:4px 8px;text-align:right}</style></head><body>\n";
  html += "<h1>catchsim sweep report</h1>\n<p>" + html_escape(dir) + ": " + std::to_string(s.rows.size()) +
          " rows. Each point is a campaign in <code>points/NNN/</code>; <code>catchsim report DIR/points/NNN</code> "
          "writes its own report.</p>\n";
  const Image figure = sweep_figure(s);
  html += img_tag(figure, "success against " + s.params[0]) + "\n";
  ++out.images;
  html += "<table><tr>";
  for (const std::string& p : s.params) html += "<th>" + html_escape(p) + "</th>";
  html += "<th>planner</th><th>trials</th><th>caught</th><th>95 % interval</th><th>p50 plan ms</th><th>failures</th></tr>\n";
  for (const SweepRow& row : s.rows) {
    const PlannerSummary& p = row.summary;
    html += "<tr>";
    for (const std::string& v : row.values) html += "<td>" + html_escape(v) + "</td>";
    std::string failures;
    for (const auto& [why, n] : p.reasons) failures += (failures.empty() ? "" : ", ") + why + " " + std::to_string(n);
    html += "<td>" + html_escape(p.planner) + "</td><td>" + std::to_string(p.trials) + "</td><td>" +
            fmt("%.2f %%", 100.0 * p.rate) + "</td><td>" + fmt("%.2f", 100.0 * p.ci_low) + "&ndash;" +
            fmt("%.2f %%", 100.0 * p.ci_high) + "</td><td>" + fmt("%.3f", p.plan_ms_p50) + "</td><td>" +
            html_escape(failures.empty() ? "-" : failures) + "</td></tr>\n";
  }
  html += "</table>\n" + page_end();
  fields::write_file(out.path, html);
  out.rendered_3d = true;  // a sweep's report has no 3D picture to miss
  return out;
}

}  // namespace catchsim
