#!/usr/bin/env bash
# Plug-ins through the program: the example's planner that wraps DS gives DS's results bit for bit,
# its controller at scale 1 gives PD's; the manifest records the plug-in, and a resume or a rerun
# from it loads it again; unknown names and keys list what is known. The ways a plug-in goes wrong
# are in the bad-input corpus (bad_inputs_test.sh).
# Usage: plugin_test.sh CATCHSIM_BINARY EXAMPLE
set -u
bin=$1 example=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
source "$(dirname "$0")/expect_lib.sh"

# A planner's records without its name and the measured plan times.
of() { grep "\"planner\":\"$2\"" "$1/results.jsonl" | sed 's/"planner":"[^"]*",//; s/,"mean_plan_ms".*//' | sort; }
same() {  # LABEL A B
  if ! diff <(echo "$2") <(echo "$3") >/dev/null || [[ -z $2 ]]; then
    bad "$1"
    diff <(echo "$2") <(echo "$3") | head -4
  fi
}

run=(--throws 6 --progress none)
expect 0 "campaign summary: 6 throws" -- \
  "$bin" campaign --plugin "$example" --planner wrapped --planner ds "${run[@]}" --profile lab --out "$tmp/wrapped"
same "the plug-in's wrapped DS differs from DS" "$(of "$tmp/wrapped" wrapped)" "$(of "$tmp/wrapped" ds)"
expect 0 '"plugins": \{' -- cat "$tmp/wrapped/manifest.json"
expect 0 "campaign summary: 8 throws" -- \
  "$bin" campaign --config "$tmp/wrapped/manifest.json" --throws 8 --out "$tmp/wrapped" --resume --progress none
expect 0 "outcome: " -- "$bin" run --config "$tmp/wrapped/manifest.json" --index 2 --planner wrapped

# The controller: scale 1 is PD; another scale moves the trials.
expect 0 "" -- "$bin" campaign --planner ds "${run[@]}" --profile lab --out "$tmp/pd"
expect 0 "" -- "$bin" campaign --plugin "$example" --controller scaled_pd --planner ds "${run[@]}" --profile lab \
  --out "$tmp/scaled1"
expect 0 "" -- "$bin" campaign --plugin "$example" --controller scaled_pd:scale=0.5 --planner ds "${run[@]}" \
  --profile lab --out "$tmp/scaled05"
same "scaled_pd at scale 1 differs from PD" "$(of "$tmp/pd" ds)" "$(of "$tmp/scaled1" ds)"
if [[ "$(of "$tmp/pd" ds)" == "$(of "$tmp/scaled05" ds)" ]]; then
  bad "scaled_pd:scale=0.5 changed nothing"
fi
expect 0 '"spec": "scaled_pd:scale=0.5"' -- cat "$tmp/scaled05/manifest.json"

# What the program knows without the plug-in, and with it.
expect 2 "unknown planner 'wrapped' in spec 'wrapped' \(known: ds, sqp, ds\+sqp\)" -- \
  "$bin" campaign --planner wrapped "${run[@]}" --out "$tmp/unknown"
expect 2 "unknown planner 'nosuch' .*known: ds, sqp, ds\+sqp, wrapped\)" -- \
  "$bin" campaign --plugin "$example" --planner nosuch "${run[@]}" --out "$tmp/nosuch"
expect 2 "--controller nosuch: unknown controller 'nosuch' in spec 'nosuch' \(known: pd, scaled_pd\)" -- \
  "$bin" campaign --plugin "$example" --controller nosuch "${run[@]}" --out "$tmp/nosuch_controller"
expect 2 "scaled_pd: unknown parameter 'gain' \(known: scale\)" -- \
  "$bin" campaign --plugin "$example" --controller scaled_pd:gain=2 "${run[@]}" --out "$tmp/badkey"

echo "plug-ins: $pass passed, $fail failed"
[[ $fail -eq 0 ]]
