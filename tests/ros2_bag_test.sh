#!/usr/bin/env bash
# ROS 2 bags both ways, against foreign writers and readers (tests/ros2_bag):
#  (a) a bag written by @mcap/core's McapWriter with CDR from @foxglove/rosmsg2-serialization
#      (write.mjs: four throws on /ball_point PointStamped, /ball_pose PoseStamped and /tf
#      TFMessage with a ball and a hand) is read by `catchsim recording` topic by topic: every
#      sample's stamp (and log time) and position within 1e-12, the throws found where they were
#      released (check.mjs);
#  (b) catchsim's own bags (--bag-out, each type) are read back by @mcap/core and MessageReader to
#      the same values (read.mjs).
# Usage: ros2_bag_test.sh CATCHSIM_BINARY BUILD_DIR
# The npm packages (tests/ros2_bag/package-lock.json) are installed into BUILD_DIR/ros2_bag, once:
# later runs reuse them while the lock is unchanged (no network).
# Exit 77 (skipped) without node or npm, unless CATCHSIM_REQUIRE_NODE=1 (then 1).
set -u

if [[ $# -ne 2 ]]; then
  echo "usage: $0 CATCHSIM_BINARY BUILD_DIR" >&2
  exit 2
fi
bin=$1
build_dir=$2
src="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/ros2_bag"

source "$(dirname "${BASH_SOURCE[0]}")/npm_harness.sh"
need_node ros2_bag
if [[ ! -x $bin ]]; then
  echo "ros2_bag: $bin is not an executable" >&2
  exit 1
fi

# The harness and its node_modules live in the build directory.
dest="$build_dir/ros2_bag"
install_harness ros2_bag "$src" "$dest"

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
passed=0
failed=0
# run LABEL COMMAND...: one check, its output shown either way.
run() {
  local label=$1
  shift
  if "$@" >"$tmp/out.txt" 2>&1; then
    passed=$((passed + 1))
    sed 's/^/  /' "$tmp/out.txt"
  else
    failed=$((failed + 1))
    echo "FAIL: $label:"
    sed 's/^/    /' "$tmp/out.txt"
  fi
}
# recording LABEL ARGS...: `catchsim recording ARGS` into $tmp/printed.txt, or a failure.
recording() {
  local label=$1
  shift
  if ! "$bin" recording "$@" >"$tmp/printed.txt" 2>&1; then
    failed=$((failed + 1))
    echo "FAIL: $label: catchsim recording $*:"
    sed 's/^/    /' "$tmp/printed.txt"
    return 1
  fi
}

bag="$tmp/written_by_mcap_core.mcap"
if ! node "$dest/write.mjs" "$bag" "$tmp/truth.json" >"$tmp/write.txt" 2>&1; then
  echo "FAIL: write.mjs could not write its bag:"
  sed 's/^/    /' "$tmp/write.txt"
  exit 1
fi
sed 's/^/  /' "$tmp/write.txt"

# (a) the foreign bag, each topic, by header stamp; /tf also by log time, and with --frame.
for topic in /ball_point /ball_pose /tf; do
  extra=()
  [[ $topic == /tf ]] && extra=(--child-frame ball)
  recording "$topic" "$bag" --topic "$topic" "${extra[@]}" --samples-out "$tmp/samples.csv" &&
    run "$topic" node "$dest/check.mjs" "$tmp/truth.json" "$topic" "$tmp/samples.csv" "$tmp/printed.txt"
done
recording "/tf --log-time" "$bag" --topic /tf --child-frame ball --frame world --log-time \
  --samples-out "$tmp/samples.csv" &&
  run "/tf --log-time" node "$dest/check.mjs" "$tmp/truth.json" /tf "$tmp/samples.csv" "$tmp/printed.txt" log-time

# (b) catchsim's bags of each type, from the samples it read, read back by the foreign reader.
for type in geometry_msgs/msg/PointStamped geometry_msgs/msg/PoseStamped tf2_msgs/msg/TFMessage \
  geometry_msgs/msg/TransformStamped; do
  recording "--bag-out $type" "$bag" --topic /ball_pose --samples-out "$tmp/samples.csv" \
    --bag-out "$tmp/exported.mcap" --bag-type "$type" --bag-topic /ball/exported &&
    run "read.mjs $type" node "$dest/read.mjs" "$tmp/exported.mcap" "$tmp/samples.csv" "$type" /ball/exported
done

echo "ros2_bag: $passed passed, $failed failed"
[[ $failed -eq 0 ]]
