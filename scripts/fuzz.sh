#!/usr/bin/env bash
# Bounded coverage-guided fuzzing of every loader and parser of untrusted input (tests/fuzz/).
#
#   bash scripts/fuzz.sh [SECONDS_PER_TARGET]     (default 60)
#
# Installs what is missing (clang and its libFuzzer runtime, the project's packages), builds the
# asan preset (build/asan, which holds the fuzz targets), runs every seed and every reproducer in
# tests/fuzz/regressions/ once (the CTest tests fuzz_*_inputs), then fuzzes each target for
# SECONDS_PER_TARGET on a scratch copy of its seed corpus (the committed corpus is never grown), two
# targets at a time on two or more cores. Exits 1 if a reproducer or a fuzzing run fails, printing
# the reproducer path. FUZZ_TARGETS="fuzz_mcap fuzz_urdf" restricts the set. A run stops at its
# first finding; FUZZ_KEEP_GOING=1 runs libFuzzer's fork mode instead (-fork=1 -ignore_crashes=1
# ...), which uses the whole time budget and keeps every crash it finds.
#
# Scratch corpora, logs and the inputs libFuzzer saves go to build/asan/fuzz-run/ and
# build/asan/fuzz-findings/<target>/ (crash-*, leak-*, timeout-*, oom-*). To reproduce one:
#   build/asan/tests/fuzz/<target> FILE
# To minimise it:
#   build/asan/tests/fuzz/<target> -minimize_crash=1 -runs=10000 -exact_artifact_path=OUT FILE
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD

SECONDS_PER_TARGET=${1:-60}
if ! [[ $SECONDS_PER_TARGET =~ ^[0-9]+$ ]] || [[ $SECONDS_PER_TARGET -lt 1 ]]; then
  echo "usage: $0 [SECONDS_PER_TARGET]" >&2
  exit 2
fi
read -r -a TARGETS <<<"${FUZZ_TARGETS:-fuzz_mcap fuzz_replay_tools fuzz_urdf fuzz_mesh fuzz_config fuzz_recording_csv fuzz_cdr fuzz_campaign_files}"

# Longest input per target: above every seed, small enough to keep each run fast.
declare -A MAX_LEN=([fuzz_mcap]=131072 [fuzz_replay_tools]=131072 [fuzz_urdf]=32768 [fuzz_mesh]=16384
                    [fuzz_config]=4096 [fuzz_recording_csv]=65536 [fuzz_cdr]=65536
                    [fuzz_campaign_files]=16384)
declare -A DICT=([fuzz_mcap]=mcap [fuzz_replay_tools]=mcap [fuzz_urdf]=urdf [fuzz_mesh]=mesh [fuzz_config]=json
                 [fuzz_recording_csv]=recording_csv [fuzz_cdr]=ros2
                 [fuzz_campaign_files]=json)

source scripts/deps.sh
catchsim_install_deps
# clang++ and libclang_rt.fuzzer-x86_64.a (/usr/lib/llvm-14/lib/clang/14.0.6/lib/linux/).
catchsim_install_packages clang libclang-rt-14-dev

cmake --preset asan >/dev/null
# The command-line pass (below) also needs the sanitized program and its fuzzer.
cli_targets=()
[[ ${FUZZ_CLI:-1} == 1 ]] && cli_targets=(catchsim catchsim_cli_fuzz)
cmake --build --preset asan -j"$(nproc)" --target catchsim_fuzzers "${cli_targets[@]}"

BIN=$ROOT/build/asan/tests/fuzz
RUN=$ROOT/build/asan/fuzz-run
FINDINGS=$ROOT/build/asan/fuzz-findings
rm -rf "$RUN"
mkdir -p "$RUN/tmp"
# The targets' scratch files (mesh and config inputs written to disk) stay under the run directory.
export TMPDIR=$RUN/tmp
# Leaks inside urdfdom and assimp on input they reject are not findings (tests/fuzz/lsan.supp).
export LSAN_OPTIONS="suppressions=$ROOT/tests/fuzz/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
export ASAN_OPTIONS="${ASAN_OPTIONS:-}${ASAN_OPTIONS:+:}detect_leaks=1"

COMMON=(-timeout=10 -rss_limit_mb=2048)
MODE=()
[[ ${FUZZ_KEEP_GOING:-0} == 1 ]] && MODE=(-fork=1 -ignore_crashes=1 -ignore_timeouts=1 -ignore_ooms=1)
failures=()

# The sanitizer's or libFuzzer's verdict and the top frames, the project's first.
explain() {
  grep -m1 -E "ERROR: |runtime error|invariant violated|ai_assert|terminate called|what\(\):" "$1" | sed "s/^/$2/" || true
  grep -m1 -A1 -E "terminate called" "$1" | tail -n1 | sed "s/^/$2/" || true
  grep -m2 -E "^ +#[0-9]+ .* in [^_]|^ +#[0-9]+ .*lib(assimp|urdfdom|tinyxml|zstd)" "$1" |
    grep -v -E "fuzzer::|__sanitizer|pthread_kill|raise|abort" | sed "s/^/$2/" || true
  grep -E "^ +#[0-9]+ .* in catchsim::" "$1" | head -n3 | sed "s/^/$2/" || true
}

echo "== seeds and regression reproducers, each run once (ctest -R fuzz_.*_inputs)"
regex="^($(IFS='|'; echo "${TARGETS[*]}"))_inputs\$"
ctest --preset asan -R "$regex" --output-on-failure -j"$(nproc)" | grep -E "Test +#|tests passed" ||
  failures+=("a seed or regression input fails: ctest --preset asan -R '$regex'")

# One target's bounded run; writes its summary row to $RUN/<target>.row and any failure to
# $RUN/<target>.failures.
fuzz_one() {
  local t=$1 corpus=$RUN/corpus/$1 log=$RUN/$1.log status=ok rc=0 out=""
  rm -rf "${FINDINGS:?}/$t"
  mkdir -p "$corpus" "$FINDINGS/$t"
  cp tests/fuzz/corpus/"$t"/* "$corpus"/
  : >"$RUN/$t.failures"
  "$BIN/$t" "${COMMON[@]}" "${MODE[@]}" -max_total_time="$SECONDS_PER_TARGET" -max_len="${MAX_LEN[$t]}" \
    -dict="tests/fuzz/dict/${DICT[$t]}.dict" -artifact_prefix="$FINDINGS/$t/" -print_final_stats=1 \
    "$corpus" >"$log" 2>&1 || rc=$?
  mapfile -t artifacts < <(find "$FINDINGS/$t" -type f | sort)
  if [[ $rc -ne 0 || ${#artifacts[@]} -gt 0 ]]; then
    status=FINDING
    out+="  FINDING in $t (exit $rc; log: $log)"$'\n'
    out+=$(explain "$log" "    ")$'\n'
    [[ ${#artifacts[@]} -gt 0 ]] || echo "$t: no reproducer written, see $log" >>"$RUN/$t.failures"
    for a in "${artifacts[@]}"; do
      out+="    reproducer: $a"$'\n'
      echo "$t: $a" >>"$RUN/$t.failures"
    done
  fi
  # Plain mode: "#N DONE cov: ..." and stat:: lines; fork mode: "#N: cov: ... exec/s E ...".
  local last cov ft corp execs eps rss
  last=$(grep -E "^#[0-9]+" "$log" | tail -n1 || true)
  cov=$(sed -n 's/.* cov: \([0-9]*\).*/\1/p' <<<"$last")
  ft=$(sed -n 's/.* ft: \([0-9]*\).*/\1/p' <<<"$last")
  corp=$(sed -n 's/.* corp: \([0-9]*\(\/[0-9a-zA-Z]*\)\{0,1\}\).*/\1/p' <<<"$last")
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n1)
  eps=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -n1)
  rss=$(sed -n 's/^stat::peak_rss_mb: *//p' "$log" | tail -n1)
  [[ -n $execs ]] || execs=$(sed -n 's/^#\([0-9]*\).*/\1/p' <<<"$last")
  [[ -n $eps ]] || eps=$(sed -n 's/.* exec\/s:\{0,1\} \([0-9]*\).*/\1/p' <<<"$last")
  printf '%-18s %-8s %10s %8s %7s %7s %12s %8s\n' "$t" "$status" "${execs:--}" "${eps:--}" "${cov:--}" \
    "${ft:--}" "${corp:--}" "${rss:--}" >"$RUN/$t.row"
  printf '== %s: %s s, %s\n%s' "$t" "$SECONDS_PER_TARGET" "$status" "$out"
}

# libFuzzer is single-threaded: one target per core.
slots=$(nproc)
for t in "${TARGETS[@]}"; do
  while [[ $(jobs -rp | wc -l) -ge $slots ]]; do wait -n || true; done
  fuzz_one "$t" &
done
wait

echo
echo "== summary (${SECONDS_PER_TARGET} s per target; logs in $RUN)"
printf '%-18s %-8s %10s %8s %7s %7s %12s %8s\n' target status execs exec/s cov ft corpus rss_mb
for t in "${TARGETS[@]}"; do
  cat "$RUN/$t.row"
  while IFS= read -r line; do failures+=("$line"); done <"$RUN/$t.failures"
done

# The command line, for as long again as one target: hostile command lines built from every
# command's own flags, run against the sanitized program (tests/cli_fuzz.cpp). FUZZ_CLI=0 skips it;
# FUZZ_CLI_SEED picks the cases (default 1, so that CI is reproducible; longer runs explore others).
if [[ ${FUZZ_CLI:-1} == 1 ]]; then
  echo
  echo "== the command line: ${SECONDS_PER_TARGET} s of grammar-built hostile command lines (catchsim_cli_fuzz)"
  seed=${FUZZ_CLI_SEED:-1}
  # The program is run as the asan test preset runs it, with the suite's suppressions
  # (tests/lsan.supp: fontconfig's process-lifetime font set), not the fuzz targets' ones.
  if ! LSAN_OPTIONS="suppressions=$ROOT/tests/lsan.supp:print_suppressions=0" MESA_SHADER_CACHE_DISABLE=true \
      build/asan/tests/catchsim_cli_fuzz --program build/asan/bin/catchsim --cases 100000000 \
      --seconds "$SECONDS_PER_TARGET" --seed "$seed" --timeout 240 --memory-mib 0; then
    failures+=("catchsim_cli_fuzz: findings with seed $seed (each printed above with its command line)")
  fi
fi
if [[ ${#failures[@]} -gt 0 ]]; then
  echo
  echo "fuzz: ${#failures[@]} failure(s):"
  printf '  %s\n' "${failures[@]}"
  exit 1
fi
echo "fuzz: no findings"
