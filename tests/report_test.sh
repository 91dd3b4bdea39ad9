#!/usr/bin/env bash
# The campaign report, and a sweep's, opened in headless Chromium: each page loads and every image
# in it decodes.
# Usage: report_test.sh CATCHSIM_BINARY
# Exit 77 (CTest: skipped) without Chromium, unless CATCHSIM_REQUIRE_CHROMIUM=1 (CI).
set -u
bin=$1
browser=$(command -v chromium || command -v chromium-browser || true)
if [[ -z "$browser" ]]; then
  echo "report_test: chromium not found (Debian: apt-get install chromium)"
  [[ "${CATCHSIM_REQUIRE_CHROMIUM:-0}" == 1 ]] && exit 1
  exit 77
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# A calibration error that puts the rim under some balls, so that the report shows failure thumbnails.
"$bin" campaign --throws 12 --mocap-bias 0.06,0,0 --thumbnails --progress none --out "$tmp/c" >/dev/null || exit 1
out=$("$bin" report "$tmp/c") || { echo "FAIL: catchsim report: $out"; exit 1; }
echo "$out"
written=$(sed -nE 's/.*: ([0-9]+) images,.*/\1/p' <<<"$out")
# The page's own script writes how many images decoded into the title once it has loaded.
dom=$(timeout 120 "$browser" --headless --no-sandbox --disable-gpu --virtual-time-budget=10000 --dump-dom \
  "file://$tmp/c/report.html" 2>/dev/null)
title=$(grep -o '<title>[^<]*</title>' <<<"$dom")
echo "chromium: $title"
if ! [[ "$title" =~ catchsim\ report:\ ([0-9]+)\ of\ ([0-9]+)\ images\ loaded ]] ||
   ! [[ ${BASH_REMATCH[1]} == "${BASH_REMATCH[2]}" && ${BASH_REMATCH[2]} == "$written" && $written -ge 6 ]]; then
  echo "FAIL: expected all $written images to load, got '$title'"
  exit 1
fi
echo "report: all $written images load in $("$browser" --version 2>/dev/null)"

# A sweep's page: its figure decodes.
"$bin" sweep --param mocap.latency=0,0.5 --throws 3 --planner ds --progress none --out "$tmp/s" >/dev/null || exit 1
"$bin" report "$tmp/s" >/dev/null || { echo "FAIL: catchsim report of a sweep"; exit 1; }
title=$(timeout 120 "$browser" --headless --no-sandbox --disable-gpu --virtual-time-budget=10000 --dump-dom \
  "file://$tmp/s/report.html" 2>/dev/null | grep -o '<title>[^<]*</title>')
echo "chromium, sweep: $title"
if [[ "$title" != "<title>catchsim report: 1 of 1 images loaded</title>" ]]; then
  echo "FAIL: expected the sweep page's figure to load, got '$title'"
  exit 1
fi
