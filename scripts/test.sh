#!/usr/bin/env bash
# Runs every test: installs what is missing, builds (warnings are errors), runs CTest.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/deps.sh
catchsim_install_deps
catchsim_build
ctest --preset release -j"$(nproc)" "$@"
