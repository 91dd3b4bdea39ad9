#!/usr/bin/env bash
# Smoke tests of the catchsim command line: help, the main job on a small input, bad input.
# Usage: cli_test.sh CATCHSIM_BINARY
set -u
bin=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fails=0
passes=0

# expect CODE PATTERN -- command...: the exit code must be CODE and the output must match PATTERN.
expect() {
  local code=$1 pattern=$2
  shift 3
  local out rc
  out=$("$@" 2>&1)
  rc=$?
  if [[ $rc -ne $code ]] || ! grep -qE -- "$pattern" <<<"$out"; then
    echo "FAIL: $* -> exit $rc (want $code), output lacks /$pattern/:"
    sed 's/^/    /' <<<"$out" | head -20
    fails=$((fails + 1))
  else
    passes=$((passes + 1))
  fi
}

expect 0 "bench-planners" -- "$bin" --help
expect 0 "--throws INT:FLOAT in \[1 - 1e\+08\]=9000" -- "$bin" bench-planners --help
expect 0 "--seed UINT=1" -- "$bin" bench-planners --help
expect 0 "ds\(DX,DY,DT\)" -- "$bin" bench-planners --help
expect 2 "" -- "$bin"
expect 2 "--bogus" -- "$bin" bench-planners --bogus
expect 2 "throws" -- "$bin" bench-planners --throws -5
expect 2 "unknown planner 'rrt'" -- "$bin" bench-planners --throws 5 --planner ds --planner rrt
expect 2 "none.json: cannot open robot description" -- "$bin" bench-planners --robot "$tmp/none.json" --throws 5

# The main job on a small set: a table with every planner and the paper's numbers beside them.
expect 0 "DS\(0.05,0.05,0.05\) .*99.49 %" -- "$bin" bench-planners --throws 100 --json "$tmp/b.json"
expect 0 "\"planner\": \"SQP\"" -- cat "$tmp/b.json"
expect 0 "\"throws\": 100" -- cat "$tmp/b.json"
# Matching's plan-time target, printed beside plain DS's median.
expect 0 "median plan against DS\(0.05,0.05,0.05\)'s: DS\(0.05,0.05,0.05 match=1\) +[0-9]+\.[0-9]+x \(matching's target: at most 2x\)" -- \
  "$bin" bench-planners --throws 20 --planner ds --planner ds:match=1

# The user's own throws; bad lines are reported by number and nothing is run.
printf 'px,py,pz,vx,vy,vz\n2.0,2.2,1.4,-2.2,-2.4,3.3\n' >"$tmp/good.csv"
expect 0 "bench-planners: 1 throw, from" -- "$bin" bench-planners --throws-file "$tmp/good.csv" --planner ds
printf 'px,py,pz,vx,vy,vz\n2.0,2.2,1.4,-2.2,-2.4,3.3\n1,2,x,4,5,6\n1,2,3\n' >"$tmp/bad.csv"
expect 2 "bad.csv:3: column pz: 'x' is not a finite number" -- "$bin" bench-planners --throws-file "$tmp/bad.csv"
expect 2 "bad.csv:4: expected 6 values, got 3" -- "$bin" bench-planners --throws-file "$tmp/bad.csv"
printf 'x,y,z\n' >"$tmp/hdr.csv"
expect 2 "hdr.csv:1: expected the header" -- "$bin" bench-planners --throws-file "$tmp/hdr.csv"
expect 2 "nan' is not a finite number" -- "$bin" bench-planners --throws-file "$tmp/good.csv" --planner "sqp:t_init=nan"

# A JSON path that cannot be written fails clearly and leaves nothing behind.
expect 2 "cannot write" -- "$bin" bench-planners --throws 3 --planner ds --json "$tmp/no/such/dir/b.json"

# One closed-loop trial.
expect 0 "--planner TEXT=the configuration's first planner, else ds" -- "$bin" run --help
expect 0 "outcome: caught" -- "$bin" run
expect 0 "\"outcome\":\"caught\"" -- "$bin" run --planner sqp --json
expect 0 "outcome: no_plan" -- "$bin" run --throw 6,-6,1.5,1,-1,2
expect 2 "value 3 'x' is not a finite number" -- "$bin" run --throw 1,2,x,4,5,6
expect 0 "outcome: caught \(planner ds, estimator drag" -- "$bin" run --drag --estimator drag
expect 2 "--estimator: 'ekf' is not one of parabola,drag" -- "$bin" run --estimator ekf
expect 0 "outcome: hit_rim" -- "$bin" run --mocap-bias 0.07,0,0
expect 2 "--mocap-bias: expected 3 comma-separated values" -- "$bin" run --mocap-bias 0.04,0
expect 2 "mocap.bias\[0\]: must be in \[-1, 1\], got 5" -- "$bin" run --mocap-bias 5,0,0
expect 2 "mocap.rate_hz: must be in \\(0, 10000\\], got -5" -- "$bin" run --rate -5
expect 2 "none.urdf: cannot open" -- "$bin" run --urdf "$tmp/none.urdf"
# The physics step, apart from the control step.
expect 0 "outcome: caught" -- "$bin" run --dt 0.002
expect 2 "--physics-dt: world.contact.physics_dt: must divide world.dt = 0.001 into 1 to 1000 whole steps, got 3e-04" \
  -- "$bin" run --physics-dt 0.0003
expect 2 "--finest-physics-dt: world.contact.finest_physics_dt: must be at most world.contact.physics_dt" \
  -- "$bin" run --physics-dt 0.0005 --finest-physics-dt 0.001
expect 2 "--penetration-budget: trial: world.contact.penetration_budget: must be in \(0, 0.1\], got 0" \
  -- "$bin" run --penetration-budget 0
# Sensing as in a lab: bursts, ghosts, the gate.
expect 2 "--dropout-burst: mocap.dropout_burst: must be 0 \(independent\) or at least 1 sample, got 0.5" \
  -- "$bin" run --dropout-burst 0.5
expect 2 "--outliers: trial: mocap.outlier_rate: must be in \[0, 1\], got 2" -- "$bin" run --outliers 2
expect 0 "outcome: caught" -- "$bin" run --outliers 0.05 --estimator-gate 16.27 --dropout 0.2 --dropout-burst 5
# Profiles: a scenario file, named or given; the manifest holds what it resolved to.
expect 0 "outcome: (caught|bounced_out|hit_rim)" -- "$bin" run --profile lab
expect 2 "--profile: 'nope' is neither ideal, lab nor a .json file" -- "$bin" run --profile nope
expect 2 "none.json: cannot" -- "$bin" run --profile "$tmp/none.json"
expect 0 "ok: .*lab.json \(scenario\)" -- "$bin" check "$(dirname "$bin")/../share/catchsim/assets/profiles/lab.json"
expect 0 "" -- "$bin" campaign --profile lab --throws 2 --planner ds --progress none --out "$tmp/lab"
expect 0 '"rate_hz": 125' -- cat "$tmp/lab/manifest.json"
expect 0 '"kind": "bottle_top"' -- cat "$tmp/lab/manifest.json"
expect 0 '"path": "[^"]*/balls/tennis.json"' -- cat "$tmp/lab/manifest.json"
expect 2 "--arm-rate: actuation.arm.rate_hz: must divide the control rate \(1000 Hz\) into whole steps, got 300" \
  -- "$bin" run --arm-rate 300
expect 0 "physics steps: [0-9]+ \(1\.[0-9]+ a step\)" -- "$bin" bench-trial --throws 1 --json "$tmp/bt.json"
expect 0 '"real_time_factor": [0-9.]+' -- cat "$tmp/bt.json"
expect 0 '"physics_us_per_step": [0-9.]+' -- cat "$tmp/bt.json"
expect 1 "sqp: ([0-9]|1[01])/12 trials end the same.*BELOW" -- "$bin" converge --throws 12 --planner sqp --mocap-bias 0.05,0,0 --penetration-budget 0.0008 \
  --finest-physics-dt 0.0001 --progress none --out "$tmp/conv"
expect 0 '"holds": false' -- cat "$tmp/conv/convergence.json"

# Throw distributions and campaigns.
expect 0 "release speed   mean" -- "$bin" throws --throws 100
expect 2 "unknown throw distribution 'nope'" -- "$bin" throws --distribution nope
expect 0 "paired on the same throws" -- "$bin" campaign --throws 4 --out "$tmp/camp"
expect 2 "exists: pass --resume" -- "$bin" campaign --throws 4 --out "$tmp/camp"
expect 0 "ds .* 4 " -- "$bin" summarize "$tmp/camp"
expect 2 "none/manifest.json: missing \(not a campaign directory\?\)" -- "$bin" summarize "$tmp/none"
expect 0 "oracle:ds .* 3 " -- "$bin" campaign --throws 3 --planner oracle:ds --planner ds --out "$tmp/oracle"
expect 0 "cost_mean" -- cat "$tmp/oracle/summary.json"

# Replays: record, verify, inspect, what-if, diff, and damaged files.
expect 0 "outcome: caught" -- "$bin" run --record "$tmp/r.mcap"
expect 0 "outcome caught matches; the state stream matches" -- "$bin" replay "$tmp/r.mcap"
expect 0 "outcome: caught; closest approach" -- "$bin" replay "$tmp/r.mcap" --info
expect 0 "recorded: ds -> caught" -- "$bin" replay "$tmp/r.mcap" --planner sqp --record "$tmp/r_sqp.mcap"
expect 3 "config planner: \"ds\" -> \"sqp\"" -- "$bin" replay "$tmp/r.mcap" --diff "$tmp/r_sqp.mcap"
expect 0 "the same trial with the same result" -- "$bin" replay "$tmp/r.mcap" --diff "$tmp/r.mcap"
expect 2 "cannot open the replay file" -- "$bin" replay "$tmp/none.mcap"
head -c 120000 "$tmp/r.mcap" >"$tmp/cut.mcap"
expect 2 "cut.mcap: offset [0-9]+: truncated" -- "$bin" replay "$tmp/cut.mcap"
expect 0 "salvaged: .*complete chunk" -- "$bin" replay "$tmp/cut.mcap" --info --salvage
printf 'not an mcap file at all' >"$tmp/junk.mcap"
expect 2 "junk.mcap: offset 0: not an MCAP file \(bad magic\)" -- "$bin" replay "$tmp/junk.mcap"
expect 2 "--record-replays: 'some' is not one of all,failed,none" -- "$bin" campaign --throws 2 --record-replays some --out "$tmp/rs"
# Campaigns record every trial, or only the failures (none of these three fig5 throws fails with DS).
expect 0 "campaign summary: 3 throws" -- "$bin" campaign --throws 3 --planner ds --record-replays all --out "$tmp/rec_all"
expect 0 "^3$" -- sh -c "ls '$tmp/rec_all/replays' | grep -c '^00000[0-2]-ds.mcap$'"
expect 0 "outcome caught matches" -- "$bin" replay "$tmp/rec_all/replays/000002-ds.mcap"
expect 0 "campaign summary: 3 throws" -- "$bin" campaign --throws 3 --planner ds --record-replays failed --out "$tmp/rec_failed"
expect 0 "^0$" -- sh -c "ls '$tmp/rec_failed/replays' | wc -l"

# Thumbnails through EGL, and a plain error where EGL cannot start.
expect 0 "catchsim: thumbnail .*t.png" -- "$bin" run --thumbnail "$tmp/t.png"
expect 0 "^PNG$" -- sh -c "head -c 4 '$tmp/t.png' | tail -c 3"
expect 0 "thumbnail .*at.png \(EGL" -- "$bin" thumbnail "$tmp/r.mcap" --at 0.4 --out "$tmp/at.png"
expect 2 "rendering is unavailable: .*surfaceless" -- env __EGL_VENDOR_LIBRARY_DIRS=/nonexistent "$bin" thumbnail "$tmp/r.mcap" --out "$tmp/x.png"
expect 2 "--at: expected 'outcome', 'catch' or a time" -- "$bin" thumbnail "$tmp/r.mcap" --at later

# One grammar: every knob of run is a knob of campaign, and the manifest records it.
expect 0 "campaign summary: 3 throws" -- "$bin" campaign --throws 3 --planner ds --latency 0.02 --dropout 0.1 --out "$tmp/lat"
expect 0 '"latency": 0.02' -- cat "$tmp/lat/manifest.json"
expect 0 '"dropout": 0.1' -- cat "$tmp/lat/manifest.json"
# The manifest is a configuration: run --config reruns a campaign's trial exactly.
line=$(grep '"index":2,' "$tmp/lat/results.jsonl" | sed -E 's/.*"outcome":"([a-z_]+)".*"closest_distance":([^,]+),.*/\1 \2/')
expect 0 "\"outcome\":\"${line% *}\".*\"closest_distance\":${line#* }," -- "$bin" run --config "$tmp/lat/manifest.json" --index 2 --json
# Resuming with another setting names it; the manifest as --config resumes it as it was.
expect 2 "cannot resume: the campaign there has trial.mocap.latency = 0.02, this run 0" -- "$bin" campaign --throws 3 --planner ds --out "$tmp/lat" --resume
expect 0 "campaign summary: 4 throws" -- "$bin" campaign --config "$tmp/lat/manifest.json" --throws 4 --out "$tmp/lat" --resume
# A scenario file needs only what it changes.
printf '{"trial": {"mocap": {"latency": 0.03}}, "campaign": {"planners": ["sqp"]}}' >"$tmp/scenario.json"
expect 0 "sqp +2 " -- "$bin" campaign --config "$tmp/scenario.json" --throws 2 --out "$tmp/scen"
expect 0 '"latency": 0.03' -- cat "$tmp/scen/manifest.json"
printf '{"trial": {"mocap": {"latncy": 0.03}}}' >"$tmp/typo.json"
expect 2 "typo.json: trial.mocap.latncy: unknown field" -- "$bin" run --config "$tmp/typo.json"
# Help belongs to its command.
if "$bin" run --help | grep -q "lists the flags of each command"; then
  echo "FAIL: run --help ends with the top-level hint"; fails=$((fails + 1))
else passes=$((passes + 1)); fi
# The CSV one command writes, the other reads.
expect 0 "release speed" -- "$bin" throws --distribution table1 --throws 20 --out "$tmp/t.csv"
expect 0 "bench-planners: 20 throws, from" -- "$bin" bench-planners --throws-file "$tmp/t.csv" --planner ds
# Flags that would be ignored are refused.
expect 2 "--record requires --planner" -- "$bin" replay "$tmp/r.mcap" --record "$tmp/never.mcap"
expect 2 "--diff excludes --info|--info excludes --diff" -- "$bin" replay "$tmp/r.mcap" --info --diff "$tmp/r.mcap"
expect 2 "run: one --planner at a time" -- "$bin" run --planner ds --planner sqp
expect 2 "--at: 5 s is after the end of the recording \(1\.[0-9]+ s\)" -- "$bin" thumbnail "$tmp/r.mcap" --at 5
# explain: a campaign's trial through --config DIR, its JSON, a golden replay, and a replay with a
# trial flag refused.
expect 0 "estimate age .*|age ms" -- "$bin" explain --config "$tmp/lat" --index 2 --planner ds
expect 0 "^outcome: caught; cause: none: caught$" -- "$bin" explain --config "$tmp/lat" --index 2 --planner ds
expect 0 '^\{"outcome":"caught","cause":"none",.*"plans":\[\{"t":' -- "$bin" explain --config "$tmp/lat" --index 2 --json
golden_dir=$(dirname "$0")/../replays/golden
expect 0 "outcome: hit_rim; cause: estimation_error: the last plan, made at 0.940 s from an estimate 0 ms old, put the catch point 7.2 cm" -- \
  "$bin" explain "$golden_dir/hit_rim_calibration.mcap"
expect 2 "explain: --index with a replay file, which holds its own trial" -- \
  "$bin" explain "$golden_dir/hit_rim_calibration.mcap" --index 3
# check knows what it is given.
expect 2 "a directory, and neither a campaign directory \(no manifest.json\) nor a sweep's" -- "$bin" check "$tmp"
expect 0 "ok: .*lat \(campaign directory, 4 trial records\)" -- "$bin" check "$tmp/lat"
expect 0 "campaign results, 4 trial records" -- "$bin" check "$tmp/lat/results.jsonl"
expect 0 "scenario \(a campaign manifest\)" -- "$bin" check "$tmp/lat/manifest.json"
expect 2 "not a file catchsim knows \('.txt'" -- "$bin" check "$tmp/lat/summary.txt"
# Sweeps, throws files and the shipped recordings (the bag's one topic needs no --topic), each
# read and cut as a campaign would; several files at once, every bad one said and the exit 2.
expect 0 "ok: .*t.csv \(throws file, 20 throws\)" -- "$bin" check "$tmp/t.csv"
recordings=$(dirname "$bin")/../share/catchsim/assets/recordings
expect 0 "ok: .*synthetic_fig5_10throws.mcap \(recording \(ROS 2 bag topic /ball\), 1207 samples, 10 throws, 0 stretches skipped\)" -- \
  "$bin" check "$recordings/synthetic_fig5_10throws.mcap"
expect 0 "ok: .*synthetic_fig5_10throws.csv \(recording \(CSV\), 1207 samples, 10 throws" -- \
  "$bin" check "$recordings/synthetic_fig5_10throws.csv"
expect 2 "needs --topic|no topic '/nothing'" -- "$bin" check "$recordings/synthetic_fig5_10throws.mcap" --topic /nothing
expect 0 "sweep summary: 2 rows" -- \
  "$bin" sweep --param mocap.latency=0,0.1 --throws 2 --planner ds --out "$tmp/sw" --progress none
expect 0 "ok: .*sw \(sweep directory over 1 parameter, 2 planner rows, 4 trial records\)" -- "$bin" check "$tmp/sw"
printf 't,x,y\n1,2,3\n' >"$tmp/no_z.csv"
out=$("$bin" check "$tmp/no_z.csv" "$tmp/lat" "$tmp/missing.json" 2>&1)
rc=$?
if [[ $rc -ne 2 ]] || ! grep -q "no_z.csv:1: expected the header naming t,x,y,z" <<<"$out" ||
  ! grep -q "missing.json: cannot open" <<<"$out" || ! grep -q "ok: .*lat (campaign directory" <<<"$out" ||
  ! grep -q "check: 2 of 3 files bad (each said above)" <<<"$out"; then
  echo "FAIL: check of three files, two bad (exit $rc):"; sed 's/^/    /' <<<"$out"; fails=$((fails + 1))
else passes=$((passes + 1)); fi
# A links file without the wrist's effort limit: the error alone, no "ok:" before it.
sed 's/"mass": 0.202, "effort": 56.0,/"mass": 0.202,/' "$(dirname "$bin")/../share/catchsim/assets/robot/links.json" >"$tmp/links.json"
expect 2 "^catchsim: error: .*links.json: arm.wrist_3.effort: missing" -- "$bin" check "$tmp/links.json"
# Hard stops inside the planner's limits: the arm would crash into them on a planned move.
sed 's/"shoulder_pan":  {"mass": 7.778, "effort": 330.0, "range_deg": \[-360, 360\]/"shoulder_pan":  {"mass": 7.778, "effort": 330.0, "range_deg": [-90, 90]/' \
  "$(dirname "$bin")/../share/catchsim/assets/robot/links.json" >"$tmp/links_range.json"
expect 2 "^catchsim: error: .*links_range.json: arm.shoulder_pan.range_deg: the hardware's range must hold the planner's limits" -- \
  "$bin" check "$tmp/links_range.json"
# The report's rerun command reproduces a failure exactly, oracle and settings included.
"$bin" campaign --throws 2 --planner oracle:ds --cup-restitution 1 --thumbnails --out "$tmp/fail" >/dev/null 2>&1
expect 0 "report .*fail.html" -- "$bin" report "$tmp/fail" --out "$tmp/fail.html"
rerun=$(grep -o "catchsim run --config [^<]* --oracle" "$tmp/fail.html" | head -n1 | sed "s/&#39;//g; s/'//g")
recorded=$(grep -o '<tr class="failure"><td>[0-9]*</td><td>oracle:ds</td><td>[a-z_]*' "$tmp/fail.html" | head -n1 | sed 's/.*<td>//')
if [[ -n $rerun && -n $recorded ]] && eval "\"$bin\" ${rerun#catchsim }" | grep -q "outcome: $recorded (planner ds from the true ball state"; then
  passes=$((passes + 1))
else
  echo "FAIL: the report's rerun command '$rerun' did not reproduce '$recorded'"; fails=$((fails + 1))
fi

# Progress: plain lines when stderr is not a terminal, a live bar on one (script gives a pty).
expect 0 "campaign: 6/6 trials, .* trials/s, ETA .*; ds 100.0% sqp" -- "$bin" campaign --throws 3 --out "$tmp/lines"
expect 2 "--progress: 'bogus' is not one of" -- "$bin" campaign --throws 3 --progress bogus --out "$tmp/p"
if command -v script >/dev/null; then
  expect 0 $'\r\\[#+\\] 100% 3/3 trials' -- script -qec "'$bin' campaign --throws 3 --planner ds --out '$tmp/bar'" /dev/null
fi

# Cameras by name: --camera is the camera file given under trial.cameras, and sensing by it.
assets=$(dirname "$0")/../assets
cam_config="{\"trial\": {\"sensing\": \"cameras\", \"cameras\": [$(cat "$assets/cameras/d435_848x100.json")]}}"
# The plans' measured times (and so how many were slow) are the machine's, not the trial's.
untimed='s/"(mean|max)_plan_ms":[^,]*,//g; s/,"slow_plans":[0-9]+//g'
by_flag=$("$bin" run --camera d435_848x100 --json 2>&1 | sed -E "$untimed")
by_config=$("$bin" run --config "$cam_config" --json 2>&1 | sed -E "$untimed")
if [[ -n "$by_flag" && "$by_flag" == "$by_config" && "$by_flag" == *'"outcome":'* ]]; then
  passes=$((passes + 1))
else
  echo "FAIL: run --camera differs from the same camera under --config:"
  echo "    $by_flag"
  echo "    $by_config"
  fails=$((fails + 1))
fi
expect 2 "--camera: unknown camera 'nosuch' .*the shipped ones: .*d435_848x480" -- "$bin" run --camera nosuch
expect 2 "--set cameras\[1\].rate_hz: .*no \[1\]: cameras has 1 element" -- \
  "$bin" run --camera d435_848x100 --set 'cameras[1].rate_hz=30'
expect 2 "--camera-view: the trial sees the ball by motion capture" -- "$bin" run --camera-view "$tmp/v.png"
expect 2 "--record-camera-frames: needs --record and a trial that sees by camera" -- \
  "$bin" run --camera d435_848x100 --record-camera-frames 3
expect 0 "camera frames: [0-9]+ with what the detector found, 3 of them with their image and depth" -- bash -c \
  "'$bin' run --camera d435_848x100 --record '$tmp/cam.mcap' --record-camera-frames 1 --camera-frame-budget 1.7 &&
   '$bin' replay '$tmp/cam.mcap' --info"
expect 0 "camera view .*v.png \(d435_848x100 at t = 0.300 s, ball .* m away" -- \
  "$bin" run --camera d435_848x100 --camera-view "$tmp/v.png" --camera-view-time 0.3
expect 0 "^png 1704x124$" -- python3 -c 'import struct, sys; d = open(sys.argv[1], "rb").read(24)
print("png %dx%d" % struct.unpack(">II", d[16:24]) if d[:8] == b"\x89PNG\r\n\x1a\n" else "not a PNG")' "$tmp/v.png"
# A sweep over cameras by name and a field of theirs: one point each, named by the camera.
expect 0 "d435_848x100 .*30 .*ds" -- "$bin" sweep --param camera=d435_848x100 --param 'cameras[0].rate_hz=30' \
  --throws 1 --planner ds --progress none --out "$tmp/camsweep"

# A campaign killed with SIGKILL mid-run and resumed ends with exactly the trials of an
# uninterrupted run, and every line parses.
"$bin" campaign --throws 30 --planner ds --jobs 2 --out "$tmp/whole" >/dev/null 2>&1
"$bin" campaign --throws 30 --planner ds --jobs 2 --out "$tmp/killed" >/dev/null 2>&1 &
pid=$!
sleep 0.4
kill -9 "$pid" 2>/dev/null
wait "$pid" 2>/dev/null
before=$(wc -l <"$tmp/killed/results.jsonl" 2>/dev/null || echo 0)
expect 0 "campaign summary: 30 throws" -- "$bin" campaign --throws 30 --planner ds --jobs 2 --out "$tmp/killed" --resume
source "$(dirname "$0")/results_lib.sh"
if [[ "$(strip_measured "$tmp/whole/results.jsonl")" == "$(strip_measured "$tmp/killed/results.jsonl")" ]] &&
   python3 -c 'import json,sys; [json.loads(l) for l in open(sys.argv[1])]' "$tmp/killed/results.jsonl"; then
  passes=$((passes + 1))
  echo "kill+resume: $before trials were done when killed; resumed to 30, identical to the uninterrupted run"
else
  echo "FAIL: killed+resumed campaign differs from the uninterrupted run"
  fails=$((fails + 1))
fi

echo "cli: $passes passed, $fails failed"
[[ $fails -eq 0 ]]
