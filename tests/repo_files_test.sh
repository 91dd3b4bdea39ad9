#!/usr/bin/env bash
# Only sources in the repository: no tracked file over 1 MiB unless tests/large_files.txt allows it
# (golden replays, recordings), so that a command's output committed by mistake fails here.
# Usage: repo_files_test.sh SOURCE_DIR. Exit 77 (CTest: skipped) outside a git checkout.
set -u
src=$1
if ! git -C "$src" rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  echo "repo_files_test: $src is not a git checkout"
  exit 77
fi
mapfile -t allowed < <(grep -v '^#' "$src/tests/large_files.txt" | sed '/^$/d')
bad=0 largest=0 largest_name=
while IFS= read -r -d '' f; do
  [[ -f "$src/$f" ]] || continue
  size=$(stat -c %s "$src/$f")
  ((size > largest)) && largest=$size largest_name=$f
  ((size > 1048576)) || continue
  ok=0
  for pattern in "${allowed[@]}"; do
    # shellcheck disable=SC2053
    [[ $f == $pattern ]] && ok=1
  done
  if ((ok == 0)); then
    echo "FAIL: $f is $size bytes, over 1 MiB and not in tests/large_files.txt (a command's output? see .gitignore)"
    bad=1
  fi
done < <(git -C "$src" ls-files -z)
echo "tracked files: the largest is $largest_name ($largest bytes)"
exit $bad
