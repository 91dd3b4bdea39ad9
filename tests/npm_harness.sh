# Sourced by the tests that run foreign code from npm (mcap_conformance.sh, ros2_bag_test.sh):
# node and npm present or a skip, and a harness installed from its committed lock file.

# need_node NAME: exits 77 (skipped) without node or npm, unless CATCHSIM_REQUIRE_NODE=1 (then 1).
need_node() {
  local tool
  for tool in node npm; do
    if ! command -v "$tool" >/dev/null 2>&1; then
      if [[ ${CATCHSIM_REQUIRE_NODE:-0} == 1 ]]; then
        echo "$1: $tool is not installed, and CATCHSIM_REQUIRE_NODE=1" >&2
        exit 1
      fi
      echo "$1: skipped: $tool is not installed (set CATCHSIM_REQUIRE_NODE=1 to fail instead)"
      exit 77
    fi
  done
}

# install_harness NAME SRC DEST: copies SRC's package.json, package-lock.json and *.mjs to DEST and
# installs the lock's packages there, once: later runs reuse them while the lock is unchanged (no
# network). Exits 1, showing npm's log, when npm ci fails.
install_harness() {
  local name=$1 src=$2 dest=$3
  mkdir -p "$dest" || exit 1
  cp "$src/package.json" "$src/package-lock.json" "$src"/*.mjs "$dest/" || exit 1
  local stamp="$dest/node_modules/.catchsim-installed-lock"
  if [[ -d $dest/node_modules && -f $stamp ]] && cmp -s "$stamp" <(cat "$src/package.json" "$src/package-lock.json"); then
    return 0  # installed from this very lock: nothing to do
  fi
  rm -rf "$dest/node_modules"
  if ! npm ci --prefix "$dest" --ignore-scripts --no-audit --no-fund --prefer-offline --loglevel=error \
    >"$dest/npm-ci.log" 2>&1; then
    echo "$name: npm ci --prefix $dest failed:" >&2
    sed 's/^/    /' "$dest/npm-ci.log" >&2
    exit 1
  fi
  cat "$src/package.json" "$src/package-lock.json" >"$stamp"
}
