#!/usr/bin/env bash
# pip install . into a fresh venv without system site packages, as a user with any Python does:
# pip builds the package through pyproject.toml (scikit-build-core, the same CMake targets) and
# takes NumPy from the package registry. Then, outside the checkout: the package and NumPy come from
# the venv, a trial from Python and from the installed program equal the build tree's bit for bit
# (all but the measured compute times), and without NumPy `import catchsim` says so and how to fix it.
# Usage: pip_install_test.sh SOURCE_DIR BUILD_TREE [PIP_BUILD_DIR]
# PIP_BUILD_DIR: scikit-build-core's build directory. CI gives it the release build tree once its
# tests have run: the install reconfigures that tree for the package and reuses its compiled
# objects (a clean `pip install .` took 2 min 50 s and 3 min 35 s here). Not for a tree still in use.
set -u
src=$(realpath "$1") tree=$(realpath "$2") pip_build=${3:-}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
source "$src/tests/expect_lib.sh"

/usr/bin/python3 -m venv "$tmp/venv" || { echo "pip_install: python3 -m venv failed (Debian: apt-get install python3-venv)"; exit 1; }
py=$tmp/venv/bin/python
args=(--disable-pip-version-check --quiet)
if [[ -n $pip_build ]]; then
  args+=(--config-settings=build-dir="$(realpath "$pip_build")")
  export CMAKE_GENERATOR="Unix Makefiles"  # the tree's own
fi
if ! PIP_CONSTRAINT=$src/tests/pip/constraints.txt "$py" -m pip install "${args[@]}" "$src" >"$tmp/pip.log" 2>&1; then
  echo "pip_install: pip install $src failed:"
  tail -30 "$tmp/pip.log" | sed 's/^/    /'
  exit 1
fi
cd "$tmp" || exit 1
site=$("$py" -c "import sysconfig; print(sysconfig.get_paths()['purelib'])")
expect 0 "^$site/catchsim/__init__.py $site/numpy/__init__.py 2.4.6$" -- \
  "$py" -c "import catchsim, numpy; print(catchsim.__file__, numpy.__file__, numpy.__version__)"

# The same trial three ways: the venv's package, the build tree's, the venv's program.
trial='import catchsim, json; r = catchsim.run_trial(index=3, profile="lab").result
print(json.dumps({k: v for k, v in r.items() if not k.endswith("_plan_ms") and k != "slow_plans"}, sort_keys=True))'
venv_result=$("$py" -c "$trial" 2>&1)
tree_result=$(PYTHONPATH=$tree/python /usr/bin/python3 -c "$trial" 2>&1)
program_result=$("$tmp/venv/bin/catchsim" run --index 3 --profile lab --json 2>&1 |
  /usr/bin/python3 -c 'import json, sys; r = json.load(sys.stdin)
trial = ("planner", "oracle", "estimator", "seed", "index", "throw")  # run --json also says what ran
print(json.dumps({k: v for k, v in r.items() if k not in trial and not k.endswith("_plan_ms") and k != "slow_plans"}, sort_keys=True))' 2>&1)
if [[ $venv_result != "$tree_result" || $program_result != "$tree_result" || $tree_result != *'"outcome"'* ]]; then
  bad "the installed package's trial differs from the build tree's"
  printf '    venv:    %s\n    tree:    %s\n    program: %s\n' "$venv_result" "$tree_result" "$program_result"
else
  ok
fi

"$py" -m pip uninstall --quiet --yes numpy >/dev/null 2>&1
expect 1 "catchsim needs NumPy, which this interpreter \\($tmp/venv/bin/python\\) cannot import: $tmp/venv/bin/python -m pip install numpy" -- \
  "$py" -c "import catchsim"

echo "pip install: $pass passed, $fail failed"
[[ $fail -eq 0 ]]
