# Installs a requirements file (pinned, hashes checked, no dependencies beyond it) from PyPI into a
# directory once, and reuses it while the file is unchanged (no network then); sourced by
# tests/gymnasium_test.sh and bench/peers/run.sh.
#   catchsim_pip_target PYTHON REQUIREMENTS DIR   (prints pip's log and fails when pip does)
catchsim_pip_target() {
  local python=$1 requirements=$2 dir=$3
  local stamp=$dir/.catchsim-installed-requirements
  [[ -f $stamp ]] && cmp -s "$stamp" "$requirements" && return 0
  rm -rf "$dir"
  mkdir -p "$dir" || return 1
  if ! "$python" -m pip install --quiet --disable-pip-version-check --no-deps --require-hashes --target "$dir" \
    -r "$requirements" >"$dir.log" 2>&1; then
    echo "pip install -r $requirements failed:"
    sed 's/^/    /' "$dir.log"
    return 1
  fi
  cp "$requirements" "$stamp"
}
