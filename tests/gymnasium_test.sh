#!/usr/bin/env bash
# catchsim.envs against Gymnasium's own code (python/tests_gymnasium): the pinned gymnasium of
# tests/gymnasium/requirements.txt (hashes checked, no other packages: NumPy is Debian's) is
# installed from PyPI into HARNESS once, and reused while the file is unchanged (no network).
# Exit 77 (skipped) without pip, unless CATCHSIM_REQUIRE_PYTHON_EXTRAS=1 (then 1).
# Usage: gymnasium_test.sh PYTHON SOURCE_DIR PYTHONPATH HARNESS
set -u
python=$1 src=$2 pythonpath=$3 harness=$4
requirements=$src/tests/gymnasium/requirements.txt
if ! "$python" -m pip --version >/dev/null 2>&1; then
  echo "gymnasium_test: $python has no pip (Debian: apt-get install python3-pip)"
  [[ ${CATCHSIM_REQUIRE_PYTHON_EXTRAS:-0} == 1 ]] && exit 1
  exit 77
fi
source "$src/scripts/pip_target.sh"
catchsim_pip_target "$python" "$requirements" "$harness" || exit 1
cd "$(mktemp -d)" || exit 1
PYTHONPATH="$harness:$pythonpath" PYTHONDONTWRITEBYTECODE=1 \
  exec "$python" -m pytest -q -p no:cacheprovider "$src/python/tests_gymnasium"
