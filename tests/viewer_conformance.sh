#!/usr/bin/env bash
# Replays open in Foxglove and Lichtblick: tests/viewer_conformance/check.mjs runs the viewers' own
# channel parser (from the published @foxglove/studio-base bundle), ajv with @foxglove/schemas'
# published schemas, and three.js's OBJ loader over every golden replay and three fresh recordings
# (a synthetic throw, a recorded one, and a camera's trial with its frames), and must reject the
# version 1 replay kept in replays/legacy/, whose stub schemas the viewers drop.
# Usage: viewer_conformance.sh CATCHSIM_BINARY BUILD_DIR
# The npm packages (tests/viewer_conformance/package-lock.json) and the studio-base bundle are
# fetched into BUILD_DIR/viewer_conformance once; later runs reuse them (no network).
# Exit 77 (skipped) without node or npm, unless CATCHSIM_REQUIRE_NODE=1 (then 1).
set -u

if [[ $# -ne 2 ]]; then
  echo "usage: $0 CATCHSIM_BINARY BUILD_DIR" >&2
  exit 2
fi
bin=$1
build_dir=$2
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(dirname "$here")"

source "$here/npm_harness.sh"
need_node viewer_conformance
dest="$build_dir/viewer_conformance"
install_harness viewer_conformance "$here/viewer_conformance" "$dest"

# Foxglove's parseChannel and parseJsonSchema (from its mcap-support package, which is not
# published alone) as bundled in studio-base 1.48.0, the last studio-base on npm; its package.json
# has workspace dependencies npm cannot install, so the tarball is fetched and checked by hash.
studio_version=1.48.0
studio_integrity=sha512-EY8cYoHUm6VyTSVZBdfn5EJK2bRwTfAjH92H5wgAEcnKyeCUyKkxjgwbqO2jKwRJGa+7VPaEHHF167BzFh+N4A==
studio_chunk=package/assets/8790.5c6f3a8be23824eb6d67.js
bundle="$dest/studio-base-$studio_version-parser.js"
if [[ ! -s $bundle ]]; then
  tarball="$dest/foxglove-studio-base-$studio_version.tgz"
  if [[ ! -s $tarball ]] &&
    ! (cd "$dest" && npm pack "@foxglove/studio-base@$studio_version" --silent >"$dest/npm-pack.log" 2>&1); then
    echo "viewer_conformance: npm pack @foxglove/studio-base@$studio_version failed:" >&2
    sed 's/^/    /' "$dest/npm-pack.log" >&2
    exit 1
  fi
  got=$(node -e 'const c = require("node:crypto"), fs = require("node:fs");
    process.stdout.write("sha512-" + c.createHash("sha512").update(fs.readFileSync(process.argv[1])).digest("base64"));' "$tarball")
  if [[ $got != "$studio_integrity" ]]; then
    echo "viewer_conformance: $tarball: integrity $got, expected $studio_integrity" >&2
    rm -f "$tarball"
    exit 1
  fi
  tar -xzf "$tarball" -O "$studio_chunk" >"$bundle.tmp" && mv "$bundle.tmp" "$bundle" && rm -f "$tarball" || exit 1
fi

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
if ! "$bin" run --record "$tmp/fresh_synthetic.mcap" >"$tmp/run.txt" 2>&1 ||
  ! "$bin" run --profile lab --recorded "$root/assets/recordings/synthetic_fig5_10throws.csv" --throw-id 4 \
    --record "$tmp/fresh_recorded.mcap" >>"$tmp/run.txt" 2>&1 ||
  ! "$bin" run --camera d435_848x100 --record "$tmp/fresh_camera.mcap" --record-camera-frames 30 >>"$tmp/run.txt" 2>&1; then
  echo "viewer_conformance: catchsim run --record failed:" >&2
  sed 's/^/    /' "$tmp/run.txt" >&2
  exit 1
fi

node "$dest/check.mjs" "$bundle" "$root"/replays/golden/*.mcap "$tmp"/fresh_*.mcap \
  --expect-fail "$root"/replays/legacy/*.mcap
