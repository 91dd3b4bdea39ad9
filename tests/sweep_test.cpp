// catchsim sweep: parsing the parameters, the grid, applying a point, and resuming.

#include "catchsim/experiments/sweep.hpp"
#include "test_support.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace catchsim {
namespace {

namespace fs = std::filesystem;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

ThrowDistribution fig5() { return load_throw_distribution(testing::asset("throws/fig5.json"), testing::robot()); }

TEST(Sweep, ParsesListsRangesAndPlannerSpecs) {
  EXPECT_THAT(parse_sweep_param("mocap.latency=0,0.01, 0.02").values, ElementsAre("0", "0.01", "0.02"));
  EXPECT_THAT(parse_sweep_param("mocap.dropout=0:0.3:4").values, ElementsAre("0", "0.1", "0.2", "0.3"));
  const SweepParam p = parse_sweep_param("planner=ds(0.05,0.05,0.05),sqp");
  EXPECT_EQ(p.name, "planner");
  EXPECT_THAT(p.values, ElementsAre("ds(0.05,0.05,0.05)", "sqp"));
  // A keyed spec keeps its keys: a piece that is only key=value belongs to the spec before it.
  EXPECT_THAT(parse_sweep_param("planner=ds:match=0.5,match_steps=10,ds,sqp:match=1, soft=1").values,
              ElementsAre("ds:match=0.5,match_steps=10", "ds", "sqp:match=1,soft=1"));
  EXPECT_THAT([] { parse_sweep_param("planner=ds:match=1,ds:match=1"); },
              ThrowsMessage<InputError>(HasSubstr("the value ds:match=1 is given twice")));
  // A vector stays one value, and a name may index a list.
  const SweepParam v = parse_sweep_param("cameras[0].position=[-1,-3,1.2],[4,4,1.8]");
  EXPECT_EQ(v.name, "cameras[0].position");
  EXPECT_THAT(v.values, ElementsAre("[-1,-3,1.2]", "[4,4,1.8]"));
  // Elsewhere, or after a spec without keys, a key=value is a value of its own (and then refused).
  EXPECT_THAT(parse_sweep_param("planner=ds,match=1").values, ElementsAre("ds", "match=1"));
  EXPECT_THAT([] { parse_sweep_param("mocap.latency"); }, ThrowsMessage<InputError>(HasSubstr("expected NAME=V1,V2")));
  EXPECT_THAT([] { parse_sweep_param("mocap.latency="); }, ThrowsMessage<InputError>(HasSubstr("expected NAME=V1,V2")));
  EXPECT_THAT([] { parse_sweep_param("mocap.latency=0,,1"); },
              ThrowsMessage<InputError>(HasSubstr("--param mocap.latency: an empty value")));
  EXPECT_THAT([] { parse_sweep_param("mocap.latency=0,1,0"); },
              ThrowsMessage<InputError>(HasSubstr("the value 0 is given twice")));
  EXPECT_THAT([] { parse_sweep_param("mocap.latency=0:1:1.5"); },
              ThrowsMessage<InputError>(HasSubstr("N a whole number from 2 to 1000, got 1.5")));
  EXPECT_THAT([] { parse_sweep_param("mocap.latency=1:0:3"); }, ThrowsMessage<InputError>(HasSubstr("HI above LO")));
  // The sweep's manifest holds the parameters, and JSON holds only UTF-8 (a fuzz_config finding).
  EXPECT_THAT([] { parse_sweep_param("distribution.flight_time.mean=\x92.9,1.1"); },
              ThrowsMessage<InputError>(HasSubstr("--param: 'distribution.flight_time.mean=\\x92.9,1.1' is not UTF-8")));
}

TEST(Sweep, TheGridVariesTheLastParameterFastestAndIsBounded) {
  const std::vector<SweepParam> params = {{"a", {"1", "2"}}, {"b", {"x", "y", "z"}}};
  const auto points = sweep_points(params);
  ASSERT_EQ(points.size(), 6u);
  EXPECT_THAT(points[0], ElementsAre("1", "x"));
  EXPECT_THAT(points[1], ElementsAre("1", "y"));
  EXPECT_THAT(points[5], ElementsAre("2", "z"));
  std::vector<SweepParam> huge(3, SweepParam{"", std::vector<std::string>(100, "v")});
  huge[0].name = "a";
  huge[1].name = "b";
  huge[2].name = "c";
  EXPECT_THAT([&] { sweep_points(huge); }, ThrowsMessage<InputError>(HasSubstr("more than 10000 points")));
  EXPECT_THAT([] { sweep_points({{"a", {"1"}}, {"a", {"2"}}}); }, ThrowsMessage<InputError>(HasSubstr("given twice")));
  EXPECT_THAT([] { sweep_points({}); }, ThrowsMessage<InputError>(HasSubstr("at least one --param")));
}

TEST(Sweep, APointSetsItsFieldsAndNamesWhatItCannotSet) {
  Scenario s;
  ThrowDistribution d = fig5();
  const std::vector<SweepParam> params = {{"mocap.noise_sigma", {"0.005"}},
                                          {"cup.surface.restitution", {"0.2"}},
                                          {"planner", {"ds(0.1,0.1,0.05)"}},
                                          {"distribution.flight_time.mean", {"0.9"}}};
  apply_sweep_point(params, {"0.005", "0.2", "ds(0.1,0.1,0.05)", "0.9"}, s, d);
  EXPECT_EQ(s.trial.mocap.noise_sigma, 0.005);
  EXPECT_EQ(s.trial.estimator.noise_sigma, 0.005);  // the estimator assumes the sensor's noise, as --noise
  EXPECT_EQ(s.trial.cup.surface.restitution, 0.2);
  EXPECT_THAT(s.campaign.planners, ElementsAre("ds(0.1,0.1,0.05)"));
  EXPECT_EQ(d.flight_mean, 0.9);

  Scenario t;
  EXPECT_THAT([&] { apply_sweep_point({{"mocap.latncy", {"0.01"}}}, {"0.01"}, t, d); },
              ThrowsMessage<InputError>(HasSubstr("--param mocap.latncy=0.01: trial: mocap.latncy: unknown field")));
  EXPECT_THAT([&] { apply_sweep_point({{"mocap.latency", {"soon"}}}, {"soon"}, t, d); },
              ThrowsMessage<InputError>(HasSubstr("--param mocap.latency=soon: trial: mocap.latency: must be a number")));
  EXPECT_THAT([&] { apply_sweep_point({{"mocap.dropout", {"2"}}}, {"2"}, t, d); },
              ThrowsMessage<InputError>(HasSubstr("--param mocap.dropout=2: trial: mocap.dropout")));
  EXPECT_THAT([&] { apply_sweep_point({{"distribution.spin", {"1"}}}, {"1"}, t, d); },
              ThrowsMessage<InputError>(HasSubstr("distribution.spin=1: distribution: spin: unknown field")));
  EXPECT_THAT([&] { apply_sweep_point({{"distribution.flight_time.min", {"2"}}}, {"2"}, t, d); },
              ThrowsMessage<InputError>(HasSubstr("flight_time: min must be <= max, got 2 > 1.3")));
  EXPECT_THAT([&] { apply_sweep_point({{"mocap..latency", {"1"}}}, {"1"}, t, d); },
              ThrowsMessage<InputError>(HasSubstr("is not a field path")));
}

SweepConfig small_sweep(const std::string& dir) {
  SweepConfig c;
  c.scenario.campaign.throws = 4;
  c.scenario.campaign.planners = {"ds"};
  testing::use_ball_and_cup(c.scenario.trial);
  c.params = {parse_sweep_param("mocap.latency=0,0.6")};
  c.jobs = 2;
  c.out_dir = ::testing::TempDir() + dir;
  fs::remove_all(c.out_dir);
  return c;
}

std::vector<std::string> lines_of(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> out;
  for (std::string l; std::getline(in, l);) out.push_back(l.substr(0, l.find(",\"mean_plan_ms\"")));
  std::sort(out.begin(), out.end());
  return out;
}

TEST(Sweep, RunsEveryPointResumesWithoutLossAndRefusesOtherParameters) {
  SweepConfig c = small_sweep("sweep_resume");
  const SweepSummary s = run_sweep(testing::robot(), testing::robot_description(), fig5(), c, nullptr);
  ASSERT_EQ(s.rows.size(), 2u);
  EXPECT_THAT(s.rows[0].values, ElementsAre("0"));
  EXPECT_EQ(s.rows[0].summary.trials, 4);
  // 0.6 s of sensor latency leaves too little time: the sweep's variable moves the outcome.
  EXPECT_GT(s.rows[0].summary.caught, s.rows[1].summary.caught);
  const std::string second = c.out_dir + "/points/001/results.jsonl";
  const std::vector<std::string> full = lines_of(second);
  ASSERT_EQ(full.size(), 4u);
  {  // a kill after one trial of the second point, mid-line
    std::ifstream in(second);
    std::string first;
    std::getline(in, first);
    in.close();
    std::ofstream(second, std::ios::trunc) << first << "\n{\"index\":2,\"pla";
  }
  EXPECT_THAT([&] { run_sweep(testing::robot(), testing::robot_description(), fig5(), c, nullptr); },
              ThrowsMessage<InputError>(HasSubstr("sweep.json exists: pass --resume")));
  c.resume = true;
  run_sweep(testing::robot(), testing::robot_description(), fig5(), c, nullptr);
  EXPECT_EQ(lines_of(second), full);
  EXPECT_TRUE(fs::exists(c.out_dir + "/sweep.csv"));

  c.params = {parse_sweep_param("mocap.latency=0,0.2")};
  EXPECT_THAT([&] { run_sweep(testing::robot(), testing::robot_description(), fig5(), c, nullptr); },
              ThrowsMessage<InputError>(HasSubstr(
                  "cannot resume: the sweep there has --param mocap.latency=0,0.6, this run mocap.latency=0,0.2")));
  c.params = {parse_sweep_param("mocap.latency=0,0.6")};
  c.scenario.trial.mocap.noise_sigma = 0.004;
  EXPECT_THAT([&] { run_sweep(testing::robot(), testing::robot_description(), fig5(), c, nullptr); },
              ThrowsMessage<InputError>(HasSubstr("cannot resume: the campaign there has trial.mocap.noise_sigma")));
}

}  // namespace
}  // namespace catchsim
