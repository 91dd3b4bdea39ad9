#!/usr/bin/env bash
# Conformance of our MCAP files with the official JavaScript MCAP library, @mcap/core:
#  (a) each MCAP FILE given must be accepted by @mcap/core (indexed and streaming reads, CRCs checked)
#      and give the same structure as `catchsim mcap-dump FILE`;
#  (b) a file written by @mcap/core's McapWriter must be read by `catchsim mcap-dump` with the
#      structure @mcap/core reads back from it.
# Usage: mcap_conformance.sh CATCHSIM_BINARY BUILD_DIR [MCAP FILES...]
# The npm packages (tests/mcap_conformance/package-lock.json) are installed into
# BUILD_DIR/mcap_conformance, once: later runs reuse them while the lock is unchanged (no network).
# Exit 77 (skipped) without node or npm, unless CATCHSIM_REQUIRE_NODE=1 (then 1).
set -u

if [[ $# -lt 2 ]]; then
  echo "usage: $0 CATCHSIM_BINARY BUILD_DIR [MCAP FILES...]" >&2
  exit 2
fi
bin=$1
build_dir=$2
shift 2
src="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/mcap_conformance"

source "$(dirname "${BASH_SOURCE[0]}")/npm_harness.sh"
need_node mcap_conformance
if [[ ! -x $bin ]]; then
  echo "mcap_conformance: $bin is not an executable" >&2
  exit 1
fi

# The harness and its node_modules live in the build directory.
dest="$build_dir/mcap_conformance"
install_harness mcap_conformance "$src" "$dest"

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# same_json A B: A and B hold the same JSON value (object key order ignored); else print the paths that differ.
same_json() {
  node - "$1" "$2" <<'EOF'
const fs = require("node:fs");
const [a, b] = process.argv.slice(2).map((f) => JSON.parse(fs.readFileSync(f, "utf8")));
const diffs = [];
(function walk(x, y, path) {
  if (x && y && typeof x === "object" && typeof y === "object" && Array.isArray(x) === Array.isArray(y)) {
    for (const k of new Set([...Object.keys(x), ...Object.keys(y)])) {
      walk(x[k], y[k], Array.isArray(x) ? `${path}[${k}]` : `${path}.${k}`);
    }
  } else if (JSON.stringify(x) !== JSON.stringify(y)) {
    diffs.push(`    ${path || "."}: catchsim ${JSON.stringify(x)}, @mcap/core ${JSON.stringify(y)}`);
  }
})(a, b, "");
if (diffs.length) console.log(diffs.join("\n"));
process.exit(diffs.length ? 1 : 0);
EOF
}
messages_in() { node -e 'console.log(JSON.parse(require("fs").readFileSync(process.argv[1], "utf8")).messages)' "$1"; }

checked=0
failed=0
messages=0
# compare LABEL MCAP_FILE MCAP_CORE_JSON: `catchsim mcap-dump` of the file against @mcap/core's structure.
compare() {
  local label=$1 file=$2 expected=$3
  checked=$((checked + 1))
  if ! "$bin" mcap-dump "$file" >"$tmp/catchsim.json" 2>"$tmp/catchsim.err"; then
    echo "FAIL: $label: catchsim mcap-dump rejected it:"
    sed 's/^/    /' "$tmp/catchsim.err"
    echo "  @mcap/core read: $(cat "$expected")"
    failed=$((failed + 1))
    return
  fi
  if ! same_json "$tmp/catchsim.json" "$expected" >"$tmp/diff.txt" 2>&1; then
    echo "FAIL: $label: catchsim and @mcap/core read different structures:"
    cat "$tmp/diff.txt"
    echo "  catchsim mcap-dump: $(cat "$tmp/catchsim.json")"
    echo "  @mcap/core:         $(cat "$expected")"
    failed=$((failed + 1))
    return
  fi
  messages=$((messages + $(messages_in "$expected")))
}

# (a) our files, read by @mcap/core and by catchsim
for file in "$@"; do
  if ! node "$dest/read.mjs" "$file" >"$tmp/mcap_core.json" 2>"$tmp/mcap_core.err"; then
    checked=$((checked + 1))
    echo "FAIL: $file: not accepted by read.mjs (@mcap/core):"
    sed 's/^/    /' "$tmp/mcap_core.err"
    failed=$((failed + 1))
    continue
  fi
  compare "$file" "$file" "$tmp/mcap_core.json"
done

# (b) a file written by @mcap/core, read by catchsim
written="$tmp/written_by_mcap_core.mcap"
if ! node "$dest/write.mjs" "$written" >"$tmp/written.json" 2>"$tmp/written.err"; then
  checked=$((checked + 1))
  echo "FAIL: write.mjs could not write (or read back) its file with @mcap/core:"
  sed 's/^/    /' "$tmp/written.err"
  failed=$((failed + 1))
else
  compare "the file written by @mcap/core McapWriter" "$written" "$tmp/written.json"
fi

version=$(node -p 'require(process.argv[1]).version' "$dest/node_modules/@mcap/core/package.json" 2>/dev/null)
if [[ $failed -eq 0 ]]; then
  echo "mcap_conformance: $checked files checked ($# given, 1 written by @mcap/core $version), $messages messages compared, all match"
  exit 0
fi
echo "mcap_conformance: $checked files checked ($# given, 1 written by @mcap/core $version), $messages messages compared in matching files, $failed FAILED"
exit 1
