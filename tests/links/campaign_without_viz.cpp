// Links catchsim::experiments and nothing above it: a campaign runs without the viz target (no EGL,
// OpenGL or libpng). needed_libs.sh then checks the binary's dynamic dependencies.
#include "catchsim/experiments/campaign.hpp"

#include <cstdio>
#include <filesystem>
#include <iostream>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s ASSETS_DIR\n", argv[0]);
    return 2;
  }
  const std::string assets = argv[1];
  const catchsim::RobotModel model = catchsim::load_robot_model(assets + "/robot/ur10_ridgeback.json");
  const catchsim::RobotDescription description = catchsim::load_robot_description(assets + "/robot/ur10_ridgeback.urdf");
  catchsim::CampaignConfig c;
  c.scenario.campaign.throws = 2;
  c.scenario.campaign.planners = {"ds"};
  c.jobs = 1;
  c.out_dir = (std::filesystem::temp_directory_path() / "catchsim_campaign_without_viz").string();
  std::filesystem::remove_all(c.out_dir);
  c.scenario.trial.world.ball = catchsim::load_ball_params(assets + "/balls/tennis.json");
  c.scenario.trial.cup = catchsim::load_cup(assets + "/cups/lined_cup.json");
  catchsim::resolve_surfaces(catchsim::load_pair_table(assets + "/contact/pairs.json"), c.scenario.trial.world,
                             c.scenario.trial.cup);
  const catchsim::CampaignSummary s = catchsim::run_campaign(
      model, description, catchsim::load_throw_distribution(assets + "/throws/fig5.json", model), c, nullptr).get();
  catchsim::print_campaign_summary(s, std::cout);
  std::filesystem::remove_all(c.out_dir);
  return s.throws == 2 && s.planners.size() == 1 && s.planners[0].trials == 2 ? 0 : 1;
}
