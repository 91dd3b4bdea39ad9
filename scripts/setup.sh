#!/usr/bin/env bash
# One command from a fresh Debian 12 machine: install what is missing, build, run the main job.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/deps.sh
catchsim_install_deps
catchsim_build
# The default campaign (300 fig5 throws, DS and SQP on the same throws); --resume makes a rerun
# of this command finish or reprint the same campaign instead of refusing an existing directory.
./build/release/bin/catchsim campaign --out build/default-campaign --resume "$@"
