#!/usr/bin/env bash
# Closed-loop campaigns on the user's own throws: `campaign --throws-file` flies a throws CSV row by
# row, with the outcomes of the same throws drawn; the manifest holds the file's hash and --resume
# refuses a changed file; run and converge take it too; a CSV given as --distribution says where
# it belongs; a command that cannot fly listed throws refuses a manifest that lists them.
# Usage: throws_file_test.sh CATCHSIM_BINARY
set -u
bin=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
source "$(dirname "$0")/expect_lib.sh"

# Without the plan times, which are measured wall-clock.
outcomes() { sed 's/,"mean_plan_ms".*//' "$1/results.jsonl" | sort; }

expect 0 "" -- "$bin" throws --throws 6 --seed 3 --out "$tmp/six.csv"
expect 0 "campaign summary: 6 throws" -- \
  "$bin" campaign --distribution fig5 --throws 6 --seed 3 --planner ds --out "$tmp/drawn" --progress none
expect 0 "campaign summary: 6 throws" -- \
  "$bin" campaign --throws-file "$tmp/six.csv" --seed 3 --planner ds --out "$tmp/listed" --progress none
if ! diff <(outcomes "$tmp/drawn") <(outcomes "$tmp/listed") >/dev/null; then
  bad "the listed throws' outcomes differ from the same throws drawn:"
  diff <(outcomes "$tmp/drawn") <(outcomes "$tmp/listed") | head -6
fi
expect 0 '"throws_file": \{' -- cat "$tmp/listed/manifest.json"
expect 0 '"hash": "fnv1a64:' -- grep -A2 '"throws_file"' "$tmp/listed/manifest.json"

# Fewer throws than listed; more refused; a resume from the manifest keeps the file.
expect 0 "campaign summary: 2 throws" -- \
  "$bin" campaign --throws-file "$tmp/six.csv" --throws 2 --planner ds --out "$tmp/two" --progress none
expect 2 "--throws: 7, but --throws-file .*six.csv lists 6 throws" -- \
  "$bin" campaign --throws-file "$tmp/six.csv" --throws 7 --planner ds --out "$tmp/seven" --progress none
expect 0 "campaign summary: 4 throws" -- \
  "$bin" campaign --config "$tmp/two/manifest.json" --throws 4 --out "$tmp/two" --resume --progress none

# A changed file is refused on resume, naming it.
cp "$tmp/six.csv" "$tmp/edited.csv"
expect 0 "campaign summary: 3 throws" -- \
  "$bin" campaign --throws-file "$tmp/edited.csv" --throws 3 --planner ds --out "$tmp/edited" --progress none
awk -F, -v OFS=, 'NR == 3 { $2 = $2 + 0.01 } 1' "$tmp/six.csv" >"$tmp/edited.csv"
expect 2 "edited.csv: the throws file changed since the campaign was run" -- \
  "$bin" campaign --config "$tmp/edited/manifest.json" --out "$tmp/edited" --resume --progress none

# Aim and flight time are optional: without them, the closest approach to the start catch point.
cut -d, -f1-7 "$tmp/six.csv" >"$tmp/bare.csv"
expect 0 "campaign summary: 6 throws" -- \
  "$bin" campaign --throws-file "$tmp/bare.csv" --seed 3 --planner ds --out "$tmp/bare" --progress none
if ! diff <(outcomes "$tmp/drawn" | sed 's/"flight_time":[^,}]*//') \
          <(outcomes "$tmp/bare" | sed 's/"flight_time":[^,}]*//') >/dev/null; then
  bad "the outcomes depend on the file's aim columns"
fi

# run: the row at --index, as the campaign flew it.
expect 0 '"index":4' -- "$bin" run --throws-file "$tmp/six.csv" --index 4 --seed 3 --planner ds --json
want=$(grep '"index":4,' "$tmp/listed/results.jsonl" | grep -o '"outcome":"[a-z_]*"')
expect 0 "$want" -- "$bin" run --throws-file "$tmp/six.csv" --index 4 --seed 3 --planner ds --json
expect 2 "--index: 6, but --throws-file .*six.csv lists 6 throws \(rows 0..5\)" -- \
  "$bin" run --throws-file "$tmp/six.csv" --index 6
expect 2 "--throw and --throws-file exclude each other" -- \
  "$bin" run --throws-file "$tmp/six.csv" --throw 2.8,2.8,1.5,-3,-3,4

# converge flies them at both steps.
expect 0 "" -- "$bin" converge --throws-file "$tmp/six.csv" --throws 2 --planner ds --out "$tmp/conv" --progress none

# Where the file does not belong.
expect 2 "--distribution.*excludes|excludes.*--distribution" -- \
  "$bin" campaign --throws-file "$tmp/six.csv" --distribution fig5 --out "$tmp/x" --progress none
expect 2 "six.csv: not a throw distribution .*it is a throws CSV: campaign, converge and run take it as --throws-file" -- \
  "$bin" campaign --distribution "$tmp/six.csv" --throws 2 --out "$tmp/y" --progress none
expect 2 "throws_file: this command draws its throws from a distribution and cannot fly the ones .*six.csv lists" -- \
  "$bin" sweep --config "$tmp/listed/manifest.json" --param mocap.latency=0,0.1 --out "$tmp/z" --progress none
expect 2 "missing.csv: cannot open throws file" -- \
  "$bin" campaign --throws-file "$tmp/missing.csv" --out "$tmp/w" --progress none

echo "throws files: $pass passed, $fail failed"
[[ $fail -eq 0 ]]
