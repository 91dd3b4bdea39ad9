#!/usr/bin/env bash
# Regenerates the measured blocks of docs/results/*.md. A block is
#   <!-- results: COMMAND -->            (its output fenced as text)
#   <!-- results(markdown): COMMAND -->  (its output is Markdown, a table)
#   ...
#   <!-- /results -->
# and this runs COMMAND from the top of the checkout (`catchsim` is the build's program,
# CATCHSIM_BIN moves it), then writes the block again: a line naming the date, the commit, the
# machine and the command, then the output. The CTest test results_provenance checks that every
# block has that line.
#   bash scripts/results.sh [FILE.md...]     (default: every page of README.md and docs/ with a block)
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${CATCHSIM_BIN:-$PWD/build/release/bin/catchsim}
[[ -x $bin ]] || { echo "results.sh: $bin is not built (cmake --build --preset release)" >&2; exit 2; }
commit=$(git rev-parse --short HEAD)
git diff --quiet HEAD -- . ':!docs/results' || commit="$commit with local changes"
cpu=$(sed -n 's/^model name[[:space:]]*: //p' /proc/cpuinfo | head -1)
machine="$(nproc) cores, ${cpu:-$(uname -m)}, $(uname -s) $(uname -r)"
pages=("$@")
[[ ${#pages[@]} -gt 0 ]] || mapfile -t pages < <(grep -rl --include="*.md" "^<!-- results" README.md docs)

catchsim() { "$bin" "$@"; }
export -f catchsim
export bin

for page in "${pages[@]}"; do
  out=$(mktemp)
  in_block=0
  while IFS= read -r line || [[ -n $line ]]; do
    if [[ $line =~ ^'<!-- results'(\(markdown\))?': '(.*)' -->'$ ]]; then
      kind=${BASH_REMATCH[1]}
      command=${BASH_REMATCH[2]}
      echo "results.sh: $page: $command" >&2
      result=$(bash -c "$command")
      {
        echo "$line"
        echo "*Measured $(date -u +%Y-%m-%d) at commit $commit on $machine, by \`$command\`:*"
        echo
        if [[ -z $kind ]]; then
          echo '```'
          echo "$result"
          echo '```'
        else
          echo "$result"
        fi
      } >>"$out"
      in_block=1
      continue
    fi
    if [[ $line == '<!-- /results -->' ]]; then
      in_block=0
      echo "$line" >>"$out"
      continue
    fi
    ((in_block)) || echo "$line" >>"$out"
  done <"$page"
  ((in_block == 0)) || { echo "results.sh: $page: a block is not closed by <!-- /results -->" >&2; exit 2; }
  mv "$out" "$page"
done
