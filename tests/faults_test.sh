#!/usr/bin/env bash
# Load and faults while a campaign runs. A soak campaign with its memory sampled; then a full disk,
# the results file made read-only, a second campaign in the same directory, and SIGKILL, each while
# trials are being written; memory, descriptors and threads running out; a full disk in a sweep and
# in a report. Every fault must end with a clear message, and --resume must complete the campaign
# with exactly the trials of an uninterrupted run: none lost, none twice, every line parsing.
# Usage: faults_test.sh CATCHSIM_BINARY [SOAK_THROWS]
set -u
bin=$(realpath "$1")
# CATCHSIM_SOAK_THROWS overrides the count (CI makes it smaller under the sanitizers).
soak_throws=${CATCHSIM_SOAK_THROWS:-${2:-300}}
tmp=$(mktemp -d)
mounts=()
cleanup() {
  for m in "${mounts[@]}"; do umount "$m" 2>/dev/null; done
  chattr -R -i "$tmp" 2>/dev/null
  rm -rf "$tmp"
}
trap cleanup EXIT
fails=0
faults=0
fail() {
  echo "FAIL: $*"
  fails=$((fails + 1))
}

source "$(dirname "$0")/results_lib.sh"
parses() { python3 -c 'import json,sys; [json.loads(l) for l in open(sys.argv[1])]' "$1" 2>/dev/null; }
# same_as_reference DIR: the campaign in DIR holds exactly the reference's trials.
same_as_reference() {
  parses "$1/results.jsonl" || { fail "$1/results.jsonl has a line that does not parse"; return 1; }
  [[ "$(strip_measured "$1/results.jsonl")" == "$(strip_measured "$tmp/reference/results.jsonl")" ]] ||
    { fail "$1 differs from the uninterrupted run ($(wc -l <"$1/results.jsonl") lines)"; return 1; }
}

# ---- Soak: memory sampled while it runs; every trial must end in a recorded outcome.
"$bin" campaign --throws "$soak_throws" --jobs 2 --progress none --out "$tmp/soak" >/dev/null 2>"$tmp/soak.err" &
pid=$!
samples=()
while kill -0 "$pid" 2>/dev/null; do
  rss=$(awk '/VmRSS/ {print $2}' "/proc/$pid/status" 2>/dev/null)
  [[ -n "$rss" ]] && samples+=("$rss")
  sleep 0.2
done
wait "$pid" || fail "soak campaign exited $?: $(cat "$tmp/soak.err")"
n=${#samples[@]}
if ((n >= 4)); then
  # Peak of the second half against the peak of the first: flat means no growth with trials.
  first=0 second=0
  for ((i = 0; i < n; i++)); do
    v=${samples[$i]}
    if ((i < n / 2)); then ((v > first)) && first=$v; else ((v > second)) && second=$v; fi
  done
  echo "soak: $soak_throws throws x 2 planners, $n memory samples, peak RSS first half $((first / 1024)) MB, second half $((second / 1024)) MB"
  ((second <= first + first / 10 + 2048)) || fail "memory grew during the soak: $first kB -> $second kB"
fi
lines=$(wc -l <"$tmp/soak/results.jsonl")
((lines == 2 * soak_throws)) || fail "soak: $lines results, expected $((2 * soak_throws))"
python3 - "$tmp/soak/results.jsonl" <<'PY' || fail "soak: a trial without a recorded outcome"
import json, sys
known = {"caught", "no_plan", "late", "hit_rim", "bounced_out", "missed", "numerical_failure"}
rows = [json.loads(l) for l in open(sys.argv[1])]
bad = [r for r in rows if r["outcome"] not in known]
sys.exit(1 if bad else 0)
PY

# ---- The uninterrupted run every fault is compared with.
campaign() { "$bin" campaign --throws 60 --planner ds --jobs 2 --progress none "$@"; }
campaign --out "$tmp/reference" >/dev/null 2>&1 || fail "reference campaign failed"

# ---- A full disk: a 24 KB tmpfs where the mount is allowed, else a 24 KB file-size limit.
mkdir -p "$tmp/full"
if mount -t tmpfs -o size=24k tmpfs "$tmp/full" 2>/dev/null; then
  mounts+=("$tmp/full")
  kind="a 24 KB tmpfs"
  out=$(campaign --out "$tmp/full/c" 2>&1)
  rc=$?
  mount -o remount,size=4m "$tmp/full"
else
  kind="a 24 KB file-size limit (ulimit -f)"
  out=$(bash -c "ulimit -f 24; trap '' XFSZ; exec '$bin' campaign --throws 60 --planner ds --jobs 2 --progress none --out '$tmp/full/c'" 2>&1)
  rc=$?
fi
faults=$((faults + 1))
if [[ $rc -ne 4 ]] || ! grep -qE "write failed|No space|cannot write" <<<"$out"; then
  fail "full disk ($kind): exit $rc, message: $out"
fi
campaign --out "$tmp/full/c" --resume >/dev/null 2>&1 || fail "resume after the full disk failed"
same_as_reference "$tmp/full/c" && echo "full disk ($kind): '${out##*error: }' -> resumed, identical to the uninterrupted run"

# ---- The results file made read-only mid-run. Root writes through file modes, so the file is made
# immutable (chattr +i), which stops even an open descriptor, where the file system allows it.
# wait_lines FILE N: until FILE holds N lines (at most 5 s).
wait_lines() {
  for _ in $(seq 1 100); do
    [[ -s "$1" ]] && (($(wc -l <"$1") >= $2)) && return 0
    sleep 0.05
  done
}
mkdir -p "$tmp/ro"
"$bin" campaign --throws 60 --planner ds --jobs 2 --progress none --out "$tmp/ro" >"$tmp/ro.out" 2>&1 &
pid=$!
wait_lines "$tmp/ro/results.jsonl" 5
if chattr +i "$tmp/ro/results.jsonl" 2>/dev/null; then
  wait "$pid"
  rc=$?
  chattr -i "$tmp/ro/results.jsonl"
  faults=$((faults + 1))
  if [[ $rc -eq 0 ]]; then
    echo "read-only: the campaign finished before the file was made read-only; nothing to check"
  elif [[ $rc -ne 4 ]] || ! grep -q "write failed" "$tmp/ro.out"; then
    fail "read-only results file: exit $rc, message: $(cat "$tmp/ro.out")"
  fi
  campaign --out "$tmp/ro" --resume >/dev/null 2>&1 || fail "resume after read-only failed"
  same_as_reference "$tmp/ro" &&
    echo "read-only results file: '$(sed -n 's/.*error: //p' "$tmp/ro.out" | head -c 100)...' -> resumed, identical"
else
  wait "$pid"
  echo "read-only results file: skipped (chattr +i is not supported here)"
fi

# ---- A second campaign in the same directory is refused while the first runs.
"$bin" campaign --throws 60 --planner ds --jobs 1 --progress none --out "$tmp/locked" >/dev/null 2>&1 &
pid=$!
wait_lines "$tmp/locked/results.jsonl" 1
out=$("$bin" campaign --throws 60 --planner ds --jobs 1 --progress none --out "$tmp/locked" --resume 2>&1)
rc=$?
wait "$pid"
faults=$((faults + 1))
[[ $rc -eq 2 ]] && grep -q "another catchsim campaign is running in this directory" <<<"$out" ||
  fail "a concurrent campaign in the same directory was not refused: exit $rc: $out"
same_as_reference "$tmp/locked" && echo "concurrent campaign in the same directory: refused; the first completed intact"

# ---- SIGKILL mid-run.
"$bin" campaign --throws 60 --planner ds --jobs 2 --progress none --out "$tmp/killed" >/dev/null 2>&1 &
pid=$!
wait_lines "$tmp/killed/results.jsonl" 5
kill -9 "$pid" 2>/dev/null
wait "$pid" 2>/dev/null
faults=$((faults + 1))
done_before=$(wc -l <"$tmp/killed/results.jsonl")
campaign --out "$tmp/killed" --resume >/dev/null 2>&1 || fail "resume after SIGKILL failed"
same_as_reference "$tmp/killed" && echo "SIGKILL after $done_before trials -> resumed, identical"

# ---- Memory running out (ulimit -v) and too few file descriptors (ulimit -n), at a range of
# limits: each run ends with exit 0, or exit 2 (memory) or 4 (a file refused) and a message, never a signal; then --resume with
# the limit lifted completes the campaign identically. Sanitizer builds reserve more address space
# than any such limit, so the memory fault runs only where the program starts under one.
limited() {  # limited "ulimit -v N" OUT: one campaign under the limit; prints "rc<TAB>message"
  local out rc
  out=$(bash -c "$1; exec '$bin' campaign --throws 60 --planner ds --planner sqp --jobs 2 --progress none \
    --record-replays all --out '$2'" 2>&1 >/dev/null)
  rc=$?
  printf '%s\t%s\n' "$rc" "$(grep -m1 'error' <<<"$out")"
}
campaign2() { "$bin" campaign --throws 60 --planner ds --planner sqp --jobs 2 --progress none --record-replays all "$@"; }
campaign2 --out "$tmp/reference2" >/dev/null 2>&1 || fail "reference campaign (two planners) failed"
same_as_reference2() {
  [[ "$(strip_measured "$1/results.jsonl")" == "$(strip_measured "$tmp/reference2/results.jsonl")" ]] ||
    { fail "$1 differs from the uninterrupted run ($(wc -l <"$1/results.jsonl") lines)"; return 1; }
}
# A sanitizer build does not start under a 300 MB address-space limit, and UBSan's own type checks
# report false errors once descriptors run out: both faults are for the plain build.
plain_build=1
bash -c "ulimit -v 300000; exec '$bin' --version" >/dev/null 2>&1 || plain_build=0
if [[ $plain_build -eq 0 ]]; then
  echo "memory (ulimit -v) and descriptors (ulimit -n): skipped (a sanitizer build)"
  fault_kinds=()
else
  fault_kinds=(memory files)
fi
for fault in "${fault_kinds[@]}"; do
  if [[ $fault == memory ]]; then
    limits=(120000 140000 160000 180000 200000 240000 280000); what="ulimit -v"
  else
    limits=(6 8 10 12 14 16 20 24); what="ulimit -n"
  fi
  faults=$((faults + 1))
  failed=0 messages=()
  for n in "${limits[@]}"; do
    dir=$tmp/$fault-$n
    IFS=$'\t' read -r rc message <<<"$(limited "$what $n" "$dir")"
    if [[ $rc -ne 0 && $rc -ne 2 && $rc -ne 4 ]] || [[ $rc -ne 0 && -z $message ]]; then
      fail "$what $n: exit $rc, message '$message'"
      continue
    fi
    [[ $rc -ne 0 ]] && failed=$((failed + 1)) && messages+=("$what $n: ${message#catchsim: error: }")
    [[ -d $dir ]] || continue
    campaign2 --out "$dir" --resume >/dev/null 2>&1 || { fail "resume after $what $n failed"; continue; }
    same_as_reference2 "$dir"
  done
  echo "$what at ${limits[*]}: $failed refused with a message, the rest finished; every one resumed identical"
  printf '    %s\n' "${messages[@]:0:3}"
done

# ---- Thread creation failing: RLIMIT_NPROC (ulimit -u) counts a user's threads, and root is exempt,
# so the program runs as a user id no one else uses, from a copy it can read. Under 1 task no worker
# thread starts, under 2 one does: the campaign says so and its trials are the reference's, as is a
# sweep's; a thumbnail (Mesa's llvmpipe starts its own threads) is the same image. LeakSanitizer
# needs a thread of its own at exit, so this too is for the plain build.
if [[ $plain_build -eq 0 ]]; then
  echo "thread creation refused: skipped (a sanitizer build)"
elif [[ $(id -u) -eq 0 ]] && command -v setpriv >/dev/null; then
  faults=$((faults + 1))
  box=$(mktemp -d)
  chmod 755 "$box"
  cp "$bin" "$box/catchsim" && cp -r "$(dirname "$0")/../assets" "$box/assets" && mkdir "$box/out" &&
    chown 64999:64999 "$box/out" || fail "could not set up the thread-limit sandbox"
  # as_user N COMMAND...: COMMAND as uid 64999 under ulimit -u N; prints its stderr
  as_user() {
    local n=$1
    shift
    setpriv --reuid=64999 --regid=64999 --clear-groups env CATCHSIM_ASSETS="$box/assets" \
      bash -c "ulimit -u $n; exec \"\$@\"" as_user "$@" 2>&1 >/dev/null
  }
  for n in 1 2; do
    out=$(as_user "$n" "$box/catchsim" campaign --throws 60 --planner ds --jobs 2 --progress none --out "$box/out/c$n")
    rc=$?
    [[ $rc -eq 0 ]] && grep -q "the system refused worker thread $n of 2" <<<"$out" ||
      fail "ulimit -u $n: exit $rc, stderr '$out'"
    same_as_reference "$box/out/c$n"
  done
  echo "thread creation refused (ulimit -u 1 and 2): '$(grep -m1 -o 'the system refused.*' <<<"$out")' -> every trial identical"
  out=$(as_user 1 "$box/catchsim" sweep --throws 20 --planner ds --param mocap.latency=0,0.1 --jobs 2 --progress none \
    --out "$box/out/s")
  rc=$?
  [[ $rc -eq 0 ]] && grep -q "the system refused worker thread 1 of 2" <<<"$out" || fail "sweep under ulimit -u 1: exit $rc: $out"
  sweep_ref=$tmp/sweep-threads-reference
  "$bin" sweep --throws 20 --planner ds --param mocap.latency=0,0.1 --jobs 2 --progress none --out "$sweep_ref" \
    >/dev/null 2>&1 || fail "reference sweep failed"
  for p in 000 001; do
    [[ "$(strip_measured "$box/out/s/points/$p/results.jsonl")" == "$(strip_measured "$sweep_ref/points/$p/results.jsonl")" ]] ||
      fail "sweep point $p differs under ulimit -u 1"
  done
  golden=$(ls "$(dirname "$0")"/../replays/golden/*.mcap | head -1)
  cp "$golden" "$box/g.mcap" && chmod 644 "$box/g.mcap"
  out=$(as_user 1 "$box/catchsim" thumbnail "$box/g.mcap" --out "$box/out/t.png") || fail "thumbnail under ulimit -u 1: $out"
  "$bin" thumbnail "$box/g.mcap" --out "$tmp/t.png" >/dev/null 2>&1 || fail "reference thumbnail failed"
  cmp -s "$box/out/t.png" "$tmp/t.png" || fail "the thumbnail under ulimit -u 1 differs"
  rm -rf "$box"
else
  echo "thread creation refused: skipped (needs root and setpriv to run as an unused user id)"
fi

# ---- A full disk during a sweep, and while a report or a thumbnail is written: a clear message,
# then the same command with room again finishes the work, the sweep identical to one that had room.
sweep() { "$bin" sweep --throws 20 --planner ds --param mocap.latency=0,0.1 --jobs 2 --progress none "$@"; }
sweep --out "$tmp/sweep-reference" >/dev/null 2>&1 || fail "reference sweep failed"
mkdir -p "$tmp/full2"
if mount -t tmpfs -o size=24k tmpfs "$tmp/full2" 2>/dev/null; then
  mounts+=("$tmp/full2")
  faults=$((faults + 1))
  out=$(sweep --out "$tmp/full2/s" 2>&1)
  rc=$?
  mount -o remount,size=8m "$tmp/full2"
  [[ $rc -eq 4 ]] && grep -qE "write failed|No space|cannot write" <<<"$out" || fail "full disk in a sweep: exit $rc: $out"
  sweep --out "$tmp/full2/s" --resume >/dev/null 2>&1 || fail "resume of the sweep after the full disk failed"
  for p in 000 001; do
    [[ "$(strip_measured "$tmp/full2/s/points/$p/results.jsonl")" == \
       "$(strip_measured "$tmp/sweep-reference/points/$p/results.jsonl")" ]] || fail "sweep point $p differs after the full disk"
  done
  echo "full disk in a sweep: '$(grep -m1 -oE 'error: .{0,90}' <<<"$out")...' -> resumed, every point identical"

  faults=$((faults + 1))
  cp -r "$tmp/reference" "$tmp/full2/r" && mount -o remount,size="$(( $(du -sk "$tmp/full2" | cut -f1) + 16 ))k" "$tmp/full2"
  out=$("$bin" report "$tmp/full2/r" 2>&1)
  rc=$?
  mount -o remount,size=64m "$tmp/full2"
  [[ $rc -eq 4 ]] && grep -q "error" <<<"$out" || fail "full disk while writing a report: exit $rc: $out"
  "$bin" report "$tmp/full2/r" >/dev/null 2>&1 && [[ -s $tmp/full2/r/report.html ]] ||
    fail "the report was not written once there was room"
  echo "full disk while writing a report: '$(grep -m1 -oE 'error: .{0,90}' <<<"$out")...' -> written once there was room"

  # A thumbnail (27 KB) on a disk with 8 KB left: no PNG, cut or whole, and no temporary is left.
  faults=$((faults + 1))
  golden=$(ls "$(dirname "$0")"/../replays/golden/*.mcap | head -1)
  mount -o remount,size="$(( $(du -sk "$tmp/full2" | cut -f1) + 8 ))k" "$tmp/full2"
  out=$("$bin" thumbnail "$golden" --out "$tmp/full2/t.png" 2>&1)
  rc=$?
  left=$(find "$tmp/full2" -maxdepth 1 -name 't.png*' | wc -l)
  mount -o remount,size=64m "$tmp/full2"
  [[ $rc -eq 4 ]] && grep -q "error" <<<"$out" && [[ $left -eq 0 ]] ||
    fail "full disk while writing a thumbnail: exit $rc, $left files left: $out"
  "$bin" thumbnail "$golden" --out "$tmp/full2/t.png" >/dev/null 2>&1 &&
    "$bin" thumbnail "$golden" --out "$tmp/t-room.png" >/dev/null 2>&1 && cmp -s "$tmp/full2/t.png" "$tmp/t-room.png" ||
    fail "the thumbnail written once there was room differs"
  echo "full disk while writing a thumbnail: '$(grep -m1 -oE 'error: .{0,90}' <<<"$out")' -> nothing left; the same PNG once there was room"
else
  echo "full disk in a sweep, a report and a thumbnail: skipped (mounting a tmpfs is not allowed here)"
fi

echo "faults: $faults injected, $fails failures; soak $soak_throws throws"
[[ $fails -eq 0 ]]
