#include "catchsim/viz/bench_render.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <ostream>
#include <vector>

#include "catchsim/viz/thumbnail.hpp"

namespace catchsim {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point a) { return std::chrono::duration<double>(Clock::now() - a).count(); }

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

}  // namespace

RenderBenchReport run_bench_render(const RobotModel& model, const RobotDescription& description,
                                   const ThrowDistribution& distribution, const TrialConfig& config, int renders,
                                   int trials, const std::string& dir) {
  if (renders < 1 || trials < 1) throw InputError("bench-render: --renders and --trials must be >= 1");
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw_file_error(dir + ": cannot create", ec.value());
  RenderBenchReport r;
  Clock::time_point start = Clock::now();
  const std::unique_ptr<Renderer> renderer = make_renderer();
  r.init_s = since(start);
  r.renderer = renderer->description();

  const std::string png = dir + "/bench-render.png";
  // As a campaign with --thumbnails does it: trace the trial, render the moment that explains its
  // outcome, write the PNG.
  auto trial_with_thumbnail = [&](const TrialConfig& c, const Throw& t) {
    TraceObserver trace(c);
    run_trial(model, description, c, t, &trace);
    write_png(thumbnail(*renderer, trace.trace, model, description, explaining_moment(trace.trace, model, description)),
              png);
    return trace.trace;
  };

  TrialConfig c = config;
  const TrialTrace first = trial_with_thumbnail(c, resolve_throw(distribution, c.seed, 0).release);
  std::vector<double> render_ms, png_ms;
  for (int i = 0; i < renders; ++i) {
    start = Clock::now();
    const Image img = thumbnail(*renderer, first, model, description, explaining_moment(first, model, description));
    render_ms.push_back(1e3 * since(start));
    start = Clock::now();
    write_png(img, png);
    png_ms.push_back(1e3 * since(start));
  }
  r.render_ms_median = quantile(render_ms, 0.5);
  r.render_ms_p90 = quantile(render_ms, 0.9);
  r.png_ms_median = quantile(png_ms, 0.5);

  r.trials = trials;
  for (int i = 0; i < trials; ++i) {
    c.index = static_cast<std::uint64_t>(i);
    const Throw t = resolve_throw(distribution, c.seed, c.index).release;
    start = Clock::now();
    run_trial(model, description, c, t);
    r.trial_s += since(start);
    start = Clock::now();
    trial_with_thumbnail(c, t);
    r.with_thumbnail_s += since(start);
  }
  std::filesystem::remove(png, ec);
  return r;
}

void print_bench_render(const RenderBenchReport& r, std::ostream& out) {
  char buf[256];
  out << "bench-render: " << r.renderer << "\n";
  std::snprintf(buf, sizeof buf, "  EGL + context start-up   %8.1f ms (once per process or worker thread)\n", 1e3 * r.init_s);
  out << buf;
  std::snprintf(buf, sizeof buf, "  320x240 thumbnail        %8.2f ms median, %.2f ms p90 (scene, draw, readback; target <= 20 ms)\n",
                r.render_ms_median, r.render_ms_p90);
  out << buf;
  std::snprintf(buf, sizeof buf, "  PNG encoding             %8.2f ms median\n", r.png_ms_median);
  out << buf;
  std::snprintf(buf, sizeof buf,
                "  trial alone %.1f ms, with its thumbnail %.1f ms over %d fig5 throws: %+.1f %% (target <= 25 %%)\n",
                1e3 * r.trial_s / r.trials, 1e3 * r.with_thumbnail_s / r.trials, r.trials,
                100.0 * (r.with_thumbnail_s / r.trial_s - 1.0));
  out << buf;
}

}  // namespace catchsim
