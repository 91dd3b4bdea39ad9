#!/usr/bin/env bash
# The installed package, as a project outside catchsim uses it: `cmake --install` into a temporary
# prefix, then tests/consumer (find_package(catchsim), catchsim::planners) configured, built and run
# against it, and the example plug-in built against it and run by the installed program; then the
# same with a core-only build (robot, planners, replays), which must configure,
# build and install with nothing of the engine's dependencies.
# Usage: install_test.sh SOURCE_DIR BUILD_DIR
set -euo pipefail
src=$1 build=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

consume() {  # PREFIX LABEL
  local out=$tmp/consumer-$2
  cmake -S "$src/tests/consumer" -B "$out" -DCMAKE_PREFIX_PATH="$1" -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_EXPORT_COMPILE_COMMANDS=ON >"$tmp/$2-configure.log" 2>&1 || { cat "$tmp/$2-configure.log"; fail "$2: configure"; }
  cmake --build "$out" -j"$(nproc)" >"$tmp/$2-build.log" 2>&1 || { cat "$tmp/$2-build.log"; fail "$2: build"; }
  grep -q -- "-ffp-contract=off" "$out/compile_commands.json" || fail "$2: -ffp-contract=off did not reach the consumer"
  if grep -qE -- "-Werror|-Wconversion|-fsanitize" "$out/compile_commands.json"; then
    fail "$2: catchsim's private flags reached the consumer: $(grep -oE -- '-Werror|-Wconversion|-fsanitize[^ ]*' "$out/compile_commands.json" | sort -u | tr '\n' ' ')"
  fi
  "$out/plan_one_catch" || fail "$2: the consumer did not plan a verified catch"
  echo "$2: $(readelf -d "$out/plan_one_catch" | sed -n 's/.*(NEEDED).*\[\(.*\)\]/\1/p' | tr '\n' ' ')"
}

cmake --install "$build" --prefix "$tmp/full" >/dev/null
[[ -x $tmp/full/bin/catchsim ]] || fail "no bin/catchsim installed"
for f in lib/cmake/catchsim/catchsimConfig.cmake share/catchsim/assets/robot/ur10_ridgeback.urdf \
         include/catchsim/planners/planner.hpp lib/libcatchsim_viz.a; do
  [[ -e $tmp/full/$f ]] || fail "not installed: $f"
done
# The installed program finds its own assets, with no path into the source tree.
(cd "$tmp" && env -u CATCHSIM_ASSETS "$tmp/full/bin/catchsim" run |
  grep -q "outcome: caught") || fail "the installed catchsim did not run the nominal catch"
if strings "$tmp/full/bin/catchsim" | grep -qF "$src/assets"; then fail "the program bakes the source path $src/assets"; fi
# The installed Python package imports from the prefix's site-packages and finds the prefix's assets
# (the robot's URDF and meshes too: a trial runs).
if [[ -f $build/python/catchsim/__init__.py ]]; then
  site=$(ls -d "$tmp"/full/lib/python3*/site-packages)
  (cd "$tmp" && env -u CATCHSIM_ASSETS PYTHONPATH="$site" /usr/bin/python3 -c '
import catchsim, sys
assert str(catchsim.assets_dir()).startswith(sys.argv[1]), catchsim.assets_dir()
p = catchsim.problem([2.0, 2.0, 1.5], [-2.3, -2.3, 3.9])
assert catchsim.plan(p, "ds").success
assert catchsim.run_trial(planner="ds").outcome == "caught"' "$tmp/full") ||
    fail "the installed Python package did not plan and catch"
fi
consume "$tmp/full" full

# A plug-in built against the installed package (examples/plugin), run by the installed program: its
# wrapped DS gives DS's results bit for bit, its controller at scale 1 PD's.
cmake -S "$src/examples/plugin" -B "$tmp/plugin" -DCMAKE_PREFIX_PATH="$tmp/full" -DCMAKE_BUILD_TYPE=Release \
  >"$tmp/plugin-configure.log" 2>&1 || { cat "$tmp/plugin-configure.log"; fail "plug-in: configure"; }
cmake --build "$tmp/plugin" -j"$(nproc)" >"$tmp/plugin-build.log" 2>&1 || { cat "$tmp/plugin-build.log"; fail "plug-in: build"; }
exports=$(nm -D --defined-only "$tmp/plugin/libcatch_plugin.so" | awk '$2 == "T" { print $3 }' | tr '\n' ' ')
[[ $exports == "catchsim_plugin_v1 " ]] || fail "plug-in: exports more than its entry point: $exports"
(cd "$tmp" && env -u CATCHSIM_ASSETS "$tmp/full/bin/catchsim" campaign --plugin "$tmp/plugin/libcatch_plugin.so" \
  --planner wrapped --planner ds --controller scaled_pd --throws 6 --progress none --out "$tmp/plugin-campaign" \
  >"$tmp/plugin-campaign.log" 2>&1) || { cat "$tmp/plugin-campaign.log"; fail "plug-in: the campaign"; }
of() { grep "\"planner\":\"$1\"" "$tmp/plugin-campaign/results.jsonl" | sed 's/"planner":"[^"]*",//; s/,"mean_plan_ms".*//' | sort; }
[[ -n $(of ds) && "$(of wrapped)" == "$(of ds)" ]] || fail "plug-in: the wrapped DS's results are not DS's"
echo "plug-in: built against the package, its wrapped DS and scaled PD ran a campaign with DS's results"

cmake -S "$src" -B "$tmp/core-build" -DCATCHSIM_CORE_ONLY=ON -DCMAKE_BUILD_TYPE=Release >"$tmp/core.log" 2>&1 ||
  { cat "$tmp/core.log"; fail "core-only configure"; }
if grep -qiE "bullet|assimp|urdfdom|CLI11|OpenGL|EGL" "$tmp/core-build/CMakeCache.txt"; then
  fail "a core-only configure looked for the engine's dependencies: $(grep -ioE 'bullet|assimp|urdfdom|cli11|opengl|egl' "$tmp/core-build/CMakeCache.txt" | sort -u | tr '\n' ' ')"
fi
cmake --build "$tmp/core-build" -j"$(nproc)" >"$tmp/core-build.log" 2>&1 || { tail -30 "$tmp/core-build.log"; fail "core-only build"; }
cmake --install "$tmp/core-build" --prefix "$tmp/core" >/dev/null
libs=$(cd "$tmp/core/lib" && ls *.a | tr '\n' ' ')
[[ $libs == "libcatchsim_core.a libcatchsim_planners.a libcatchsim_recordings.a libcatchsim_replays.a libcatchsim_robot.a " ]] || fail "core-only installed: $libs"
consume "$tmp/core" core
echo "install: the full and the core-only package both consumed"
