#!/usr/bin/env bash
# Runs a program that links one catchsim target, then checks that the program does not depend on
# libraries that target must not need (its NEEDED entries, by readelf).
# Usage: needed_libs.sh BINARY FORBIDDEN_REGEX ARGS...
set -u
bin=$1 forbidden=$2
shift 2
"$bin" "$@" || { echo "FAIL: $bin exited $?"; exit 1; }
needed=$(readelf -d "$bin" | sed -n 's/.*(NEEDED).*\[\(.*\)\]/\1/p')
[[ -n $needed ]] || { echo "FAIL: readelf found no NEEDED entries in $bin"; exit 1; }
bad=$(grep -E "$forbidden" <<<"$needed")
if [[ -n $bad ]]; then
  echo "FAIL: $(basename "$bin") depends on: $bad"
  exit 1
fi
echo "$(basename "$bin") needs only: $(tr '\n' ' ' <<<"$needed")"
