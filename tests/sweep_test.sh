#!/bin/bash
# catchsim sweep from the command line: the issue's sweep at small size with its table and figure;
# a sweep killed with SIGKILL mid-run and resumed ends with exactly the trials of an uninterrupted
# one, none lost or run twice; and each misuse exits 2 naming the field or flag.
set -u
bin=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
source "$(dirname "$0")/results_lib.sh"
source "$(dirname "$0")/expect_lib.sh"

expect 0 "0\.04 +ds +4 " -- "$bin" sweep --param mocap.latency=0,0.01,0.02,0.04 --throws 4 --planner ds --out "$tmp/s" --progress none
for f in sweep.txt sweep.csv sweep_summary.json sweep.png sweep.json points/003/results.jsonl; do
  if [[ -s $tmp/s/$f ]]; then ok; else bad "the sweep wrote no $f"; fi
done
if python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); assert len(d["rows"]) == 4 and d["params"] == ["mocap.latency"]' \
  "$tmp/s/sweep_summary.json"; then ok; else bad "sweep_summary.json does not hold the 4 points"; fi
expect 0 "report .*report.html: 1 images" -- "$bin" report "$tmp/s"
expect 0 "ds\(0.1,0.1,0.05\)" -- "$bin" sweep --param "planner=ds,ds(0.1,0.1,0.05)" --throws 2 --out "$tmp/p" --progress none

# Killed and resumed: every point's trials exactly once, as in the uninterrupted sweep.
args=(sweep --param mocap.dropout=0,0.2 --param mocap.latency=0,0.02 --throws 12 --planner ds --jobs 2 --progress none)
"$bin" "${args[@]}" --out "$tmp/whole" >/dev/null 2>&1
"$bin" "${args[@]}" --out "$tmp/killed" >/dev/null 2>&1 &
pid=$!
sleep 1
kill -9 "$pid" 2>/dev/null
wait "$pid" 2>/dev/null
done_before=$(cat "$tmp"/killed/points/*/results.jsonl 2>/dev/null | wc -l)
expect 0 "sweep summary: 4 rows" -- "$bin" "${args[@]}" --out "$tmp/killed" --resume
same=1
for k in 000 001 002 003; do
  [[ "$(strip_measured "$tmp/whole/points/$k/results.jsonl")" == "$(strip_measured "$tmp/killed/points/$k/results.jsonl")" ]] || same=0
done
if [[ $same == 1 ]]; then
  ok
  echo "kill+resume: $done_before of 48 trials were done when killed; resumed, identical to the uninterrupted sweep"
else
  bad "the killed and resumed sweep differs from the uninterrupted one"
fi

# Shards of a sweep merge point by point to the unsharded sweep.
for i in 0 1; do
  "$bin" "${args[@]}" --shard "$i/2" --out "$tmp/shard$i" >/dev/null 2>&1 || bad "sweep shard $i/2"
done
expect 0 "sweep summary: 4 rows" -- "$bin" merge --out "$tmp/merged" "$tmp/shard0" "$tmp/shard1"
same=1
for k in 000 001 002 003; do
  [[ "$(strip_measured "$tmp/whole/points/$k/results.jsonl")" == "$(strip_measured "$tmp/merged/points/$k/results.jsonl")" ]] || same=0
done
if [[ $same == 1 ]]; then ok; else bad "the merged shards differ from the unsharded sweep"; fi
expect 2 "not a shard of the same sweep" -- "$bin" merge --out "$tmp/merged2" "$tmp/shard0" "$tmp/s"

# Misuse, each named.
expect 2 "--param mocap.latncy=0: trial: mocap.latncy: unknown field" -- "$bin" sweep --param mocap.latncy=0,1 --throws 2 --out "$tmp/e1"
expect 2 "--param: expected NAME=V1,V2,... or NAME=LO:HI:N, got 'mocap.latency='" -- "$bin" sweep --param mocap.latency= --throws 2 --out "$tmp/e2"
expect 2 "--param mocap.latency=soon: trial: mocap.latency: must be a number" -- "$bin" sweep --param mocap.latency=0,soon --throws 2 --out "$tmp/e3"
expect 2 "cannot resume: the campaign there has trial.mocap.noise_sigma" -- "$bin" "${args[@]}" --out "$tmp/killed" --resume --noise 0.004
expect 2 "cannot resume: the sweep there has --param mocap.dropout=0,0.2, this run mocap.dropout=0,0.3" -- "$bin" sweep --param mocap.dropout=0,0.3 --param mocap.latency=0,0.02 --throws 12 --planner ds --out "$tmp/killed" --resume
expect 2 "sweep.json exists: pass --resume" -- "$bin" "${args[@]}" --out "$tmp/killed"
expect 2 "--param planner and --planner exclude each other" -- "$bin" sweep --param planner=ds,sqp --planner ds --out "$tmp/e4"
expect 2 "--param" -- "$bin" sweep --throws 2 --out "$tmp/e5"

echo "sweep: $pass passed, $fail failed"
[[ $fail -eq 0 ]]
