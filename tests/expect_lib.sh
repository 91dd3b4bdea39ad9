# Sourced by the shell tests that count checks: ok, bad MESSAGE, and expect CODE REGEX -- CMD...
# (the exit code, and the extended regex somewhere in stdout+stderr), tallied in $pass and $fail.
pass=0
fail=0
ok() { pass=$((pass + 1)); }
bad() { echo "FAIL: $*"; fail=$((fail + 1)); }
expect() {
  local code=$1 regex=$2
  shift 3
  local out rc
  out=$("$@" 2>&1)
  rc=$?
  if [[ $rc -ne $code ]]; then bad "exit $rc (want $code): $*"; echo "$out" | sed 's/^/    /' | tail -5; return; fi
  if [[ -n $regex ]] && ! grep -Eq -- "$regex" <<<"$out"; then bad "no /$regex/ in: $*"; echo "$out" | sed 's/^/    /' | tail -5; return; fi
  ok
}
