#!/usr/bin/env bash
# One command from a fresh Debian 12 machine: install what is missing, build, run the main job.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/deps.sh
catchsim_install_deps
catchsim_build
./build/release/engine/catchsim bench-planners "$@"
