// catchsim_gen_assets: regenerates the robot URDF and meshes (see gen_assets.cpp).

#include "catchsim/tools/gen_assets.hpp"

int main(int argc, char** argv) { return catchsim::assetgen::run_cli(argc, argv); }
