#!/usr/bin/env bash
# The bad-input corpus: every file in tests/bad_inputs/expected.tsv, replay files damaged in ten
# ways, oversized files, and bad command lines. Each must exit 2 with a message naming the file and
# what is wrong, within 30 s, and never crash.
# Usage: bad_inputs_test.sh CATCHSIM_BINARY GOLDEN_REPLAY SPOILED REGISTER_THROWS NAME_TAKEN WRONG_ABI NO_ENTRY
# (the test plug-ins of tests/plugins; SPOILED registers the planners throws and nan)
set -u
bin=$(realpath "$1")
golden=$(realpath "$2")
spoiled=$3 register_throws=$4 name_taken=$5 wrong_abi=$6 no_entry=$7
here=$(cd "$(dirname "$0")" && pwd)
corpus=$here/bad_inputs
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
tried=0
fails=0

# check CODE FILE_IN_MESSAGE PATTERN -- command...
check() {
  local code=$1 name=$2 pattern=$3
  shift 4
  local out rc
  out=$(timeout 30 "$@" 2>&1)
  rc=$?
  tried=$((tried + 1))
  if [[ $rc -ne $code ]] || ! grep -qF -- "$name" <<<"$out" || ! grep -qE -- "$pattern" <<<"$out"; then
    echo "FAIL: $* -> exit $rc (want $code), message must name '$name' and match /$pattern/:"
    sed 's/^/    /' <<<"$out" | head -5
    fails=$((fails + 1))
  fi
}

# bounded CODE NAME PATTERN -- command...: check, and the command's peak RSS under 300 MB.
bounded() {
  local code=$1 name=$2 pattern=$3
  shift 4
  local rss_file=$tmp/rss
  check "$code" "$name" "$pattern" -- /usr/bin/time -o "$rss_file" -f %M "$@"
  local rss
  rss=$(tail -1 "$rss_file")
  if [[ ! $rss =~ ^[0-9]+$ ]] || ((rss > 300000)); then
    echo "FAIL: $* peaked at ${rss} KB"
    fails=$((fails + 1))
  fi
}

# The committed corpus: recording/ files through `catchsim recording FILE FLAGS...` (FLAGS from
# an optional third column), the others through `catchsim check FILE`.
cd "$corpus" || exit 1
while IFS=$'\t' read -r file pattern flags; do
  [[ -z "$file" || "$file" == \#* ]] && continue
  if [[ $file == recording/* ]]; then
    read -r -a extra <<<"$flags"
    check 2 "$file" "$pattern" -- "$bin" recording "$file" "${extra[@]}"
  else
    check 2 "$file" "$pattern" -- "$bin" check "$file"
  fi
done <"$corpus/expected.tsv"

# Oversized inputs, made here rather than committed: a 200 MB mesh (sparse) and a 5 MB URDF.
truncate -s 200M "$tmp/huge.obj"
check 2 "huge.obj" "over the cap|too large|exceeds" -- "$bin" check "$tmp/huge.obj"
printf '<robot name="%s"/>\n' "$(head -c 5000000 /dev/zero | tr '\0' 'x')" >"$tmp/huge.urdf"
check 2 "huge.urdf" "URDF of 5000017 bytes exceeds the limit of 4194304" -- "$bin" check "$tmp/huge.urdf"
sed -e "s|meshes/forearm.obj|$tmp/huge.obj|" -e "s|\"meshes/|\"$here/../assets/robot/meshes/|g" \
  "$here/../assets/robot/ur10_ridgeback.urdf" >"$tmp/huge_mesh.urdf"
check 2 "huge.obj" "over the cap|too large|exceeds" -- "$bin" check "$tmp/huge_mesh.urdf"

# OBJ polygons under the size cap that assimp's triangulation took minutes over (issue 29, class 7):
# 150 faces of 32,767 vertices (28 MB) took 7 minutes. A face is bounded, and so is the file's
# triangulation work (the sum of its faces' vertices squared).
python3 - "$tmp" <<'PY'
import math, sys
def obj(name, faces, n):
    with open(f"{sys.argv[1]}/{name}", "w") as f:
        for i in range(n): f.write(f"v {math.cos(2 * math.pi * i / n):.6f} {math.sin(2 * math.pi * i / n):.6f} 0\n")
        for _ in range(faces): f.write("f " + " ".join(str(i + 1) for i in range(n)) + "\n")
obj("huge_face.obj", 2, 32767)
obj("many_faces.obj", 300, 1024)
with open(f"{sys.argv[1]}/continued_face.obj", "w") as f:  # a face hidden behind line continuations
    for i in range(2000): f.write(f"v {math.cos(i):.6f} {math.sin(i):.6f} 0\n")
    f.write("f " + " \\\n".join(str(i + 1) for i in range(2000)) + "\n")
PY
bounded 2 "huge_face.obj:32768" "a face of 32767 vertices, over the limit of 1024" -- "$bin" check "$tmp/huge_face.obj"
bounded 2 "many_faces.obj:1281" "would take 269484032 steps to triangulate .* over the limit of 268435456" -- \
  "$bin" check "$tmp/many_faces.obj"
bounded 2 "continued_face.obj:2001" "a face of 2000 vertices, over the limit of 1024" -- "$bin" check "$tmp/continued_face.obj"

# Hostile JSON (issue 29): 100,000 levels of nesting once overflowed the stack of the message's
# printer; a key twice kept the last value; a 1 MB value filled the message. Each reader refuses
# them while parsing, with a message of bounded size.
python3 -c "print('{\"trial\":{\"max_time\":' + '['*100000 + ']'*100000 + '}}')" >"$tmp/deep.json"
check 2 "deep.json" "nested deeper than 64 levels" -- "$bin" check "$tmp/deep.json"
check 2 "deep.json" "nested deeper than 64 levels" -- "$bin" run --config "$tmp/deep.json"
# Inline, within the 128 KiB an argument may have: 30,000 levels.
check 2 "--config" "nested deeper than 64 levels" -- "$bin" run --config "$(python3 -c "print('{\"trial\":{\"max_time\":' + '['*30000 + ']'*30000 + '}}')")"
python3 -c "print('{\"kind\":' + '['*100000 + ']'*100000 + '}')" >"$tmp/deep_throws.json"
check 2 "deep_throws.json" "nested deeper than 64 levels" -- "$bin" throws --distribution "$tmp/deep_throws.json"
printf '{"trial":{"max_time":2.5,"max_time":0.3}}\n' >"$tmp/twice.json"
check 2 "twice.json" "trial.max_time: appears twice in one object" -- "$bin" run --config "$tmp/twice.json"
python3 -c "print('{\"trial\":{\"max_time\":\"' + 'x'*1000000 + '\"}}')" >"$tmp/long_value.json"
out=$(timeout 30 "$bin" check "$tmp/long_value.json" 2>&1)
rc=$?
tried=$((tried + 1))
if [[ $rc -ne 2 || ${#out} -gt 400 ]] || ! grep -q 'x\.\.\."' <<<"$out"; then
  echo "FAIL: a 1 MB value gave a message of ${#out} bytes: ${out:0:300}"
  fails=$((fails + 1))
fi
mkdir -p "$tmp/deep_results"
"$bin" campaign --throws 2 --planner ds --out "$tmp/deep_results" --progress none >/dev/null 2>&1
# 20,000 levels: a results line may be 64 KiB at most (below).
python3 -c "print('{\"index\":' + '['*20000 + ']'*20000 + '}')" >>"$tmp/deep_results/results.jsonl"
echo '{}' >>"$tmp/deep_results/results.jsonl"
check 2 "results.jsonl" "nested deeper than 64 levels" -- "$bin" summarize "$tmp/deep_results"

# Devices and FIFOs taken for files (issue 29): results.jsonl symlinked to /dev/zero once summarized
# as "0 throws" (rewriting the summary) and took a resumed campaign's every trial; a FIFO blocked
# forever. Every reader opens without blocking and reads only regular files, and the results are
# appended to only as one; what was written before stays as it was.
mkdir -p "$tmp/devnull_campaign"
"$bin" campaign --throws 2 --planner ds --out "$tmp/devnull_campaign" --progress none >/dev/null 2>&1
before=$(md5sum <"$tmp/devnull_campaign/summary.json")
mv "$tmp/devnull_campaign/results.jsonl" "$tmp/devnull_results.jsonl"
ln -s /dev/zero "$tmp/devnull_campaign/results.jsonl"
check 2 "results.jsonl" "not a regular file" -- "$bin" summarize "$tmp/devnull_campaign"
check 2 "results.jsonl" "not a regular file" -- "$bin" check "$tmp/devnull_campaign"
check 2 "results.jsonl" "not a regular file" -- "$bin" campaign --throws 2 --planner ds --resume --out "$tmp/devnull_campaign"
tried=$((tried + 1))
if [[ $(md5sum <"$tmp/devnull_campaign/summary.json") != "$before" ]]; then
  echo "FAIL: a refused summarize rewrote summary.json"
  fails=$((fails + 1))
fi
mkfifo "$tmp/fifo.json" "$tmp/fifo.mcap" "$tmp/fifo.csv" "$tmp/fifo.urdf"
check 2 "fifo.urdf" "URDF is not a regular file" -- "$bin" check "$tmp/fifo.urdf"
check 2 "fifo.json" "not a regular file" -- "$bin" check "$tmp/fifo.json"
check 2 "fifo.json" "not a regular file" -- "$bin" run --config "$tmp/fifo.json"
check 2 "fifo.mcap" "not a regular file" -- "$bin" replay "$tmp/fifo.mcap" --info
check 2 "fifo.csv" "not a regular file" -- "$bin" recording "$tmp/fifo.csv"
check 2 "zero" "not a regular file" -- "$bin" replay /dev/zero --info

# Results that do not belong to their campaign (issue 29): a line twice, an index past the throws
# and a planner it did not run were each once summarized (5 trials of a 4-throw campaign, or the
# record dropped silently); an interrupted campaign was not called incomplete.
mkdir -p "$tmp/records"
"$bin" campaign --throws 2 --planner ds --out "$tmp/records" --progress none >/dev/null 2>&1
cp "$tmp/records/results.jsonl" "$tmp/records.jsonl"
edit_records() {
  python3 - "$tmp/records.jsonl" "$tmp/records/results.jsonl" "$1" <<'PY'
import json, sys
lines = open(sys.argv[1]).read().splitlines()
first = json.loads(lines[0])
if sys.argv[3] == "twice": lines.append(lines[0])
if sys.argv[3] == "index": first["index"] = 7; lines[0] = json.dumps(first)
if sys.argv[3] == "planner": first["planner"] = "sqp"; lines[0] = json.dumps(first)
if sys.argv[3] == "cut": lines = lines[:1]
open(sys.argv[2], "w").write("\n".join(lines) + "\n")
PY
}
edit_records twice
check 2 "results.jsonl" "record 3 \\(trial [01] of \"ds\"\\): appears twice" -- "$bin" summarize "$tmp/records"
check 2 "results.jsonl" "appears twice" -- "$bin" check "$tmp/records"
edit_records index
check 2 "results.jsonl" "trial 7 of \"ds\"\\): its index is not one of the campaign's throws \\(2\\)" -- "$bin" summarize "$tmp/records"
edit_records planner
check 2 "results.jsonl" "its planner is not one of the campaign's" -- "$bin" report "$tmp/records"
edit_records cut
out=$("$bin" summarize "$tmp/records" 2>&1)
rc=$?
tried=$((tried + 1))
if [[ $rc -ne 0 ]] || ! grep -q "incomplete: 1 of its 2 trials have finished" <<<"$out" ||
  ! "$bin" check "$tmp/records" 2>&1 | grep -q "1 trial records of its 2: incomplete"; then
  echo "FAIL: an interrupted campaign was not called incomplete (exit $rc): $out"
  fails=$((fails + 1))
fi

# A resume without --throws keeps the campaign's own count (it once grew a 2-throw campaign to
# the default 300).
mkdir -p "$tmp/keep"
"$bin" campaign --throws 2 --planner ds --out "$tmp/keep" --progress none >/dev/null 2>&1
out=$("$bin" campaign --planner ds --resume --out "$tmp/keep" --progress none 2>&1)
tried=$((tried + 1))
if ! grep -q "campaign summary: 2 throws" <<<"$out" || [[ $(wc -l <"$tmp/keep/results.jsonl") -ne 2 ]]; then
  echo "FAIL: a resume without --throws changed the campaign's throws: $out"
  fails=$((fails + 1))
fi

# A result that cannot reach standard output is a failure (it once exited 0 into /dev/full).
out=$("$bin" run --json 2>&1 >/dev/full)
rc=$?
tried=$((tried + 1))
if [[ $rc -eq 0 ]] || ! grep -q "cannot write the output to standard output" <<<"$out"; then
  echo "FAIL: run --json > /dev/full exited $rc: $out"
  fails=$((fails + 1))
fi

# Replay files damaged in ten ways (python3 does the byte surgery on a golden replay).
python3 - "$golden" "$tmp" <<'PY' || { echo "FAIL: could not make the damaged replays"; exit 1; }
import struct, sys, zlib
src, out = sys.argv[1], sys.argv[2]
b = open(src, "rb").read()
def put(name, data): open(f"{out}/{name}", "wb").write(data)
# Walk the top-level records to find the first chunk and the Data End record.
pos, chunk, data_end, meta = 8, None, None, None
while pos + 9 <= len(b):
    op = b[pos]; n = struct.unpack_from("<Q", b, pos + 1)[0]
    if op == 0x06 and chunk is None: chunk = (pos, n)
    if op == 0x0C and meta is None: meta = (pos, n)
    if op == 0x0F: data_end = pos; break
    pos += 9 + n
put("empty.mcap", b"")
put("cut_in_magic.mcap", b[:5])
put("cut_in_header.mcap", b[:20])
put("cut_in_chunk.mcap", b[:chunk[0] + chunk[1] // 2])
put("cut_in_summary.mcap", b[:len(b) - 30])
put("wrong_magic.mcap", b"\x89MCAX0\r\n" + b[8:])
put("mcap_version_1.mcap", b[:5] + b"1" + b[6:])
flip = bytearray(b); flip[chunk[0] + chunk[1] // 2] ^= 0x40; put("flipped_chunk_byte.mcap", bytes(flip))
put("trailing_garbage.mcap", b + b"garbage")
# A replay format version this build does not know, with the data section CRC made right again.
v = bytearray(b)
k = v.find(b"format_version", meta[0])
v[k + len("format_version") + 4] = ord("9")
struct.pack_into("<I", v, data_end + 9, zlib.crc32(bytes(v[:data_end])))
put("format_version_9.mcap", bytes(v))
PY
check 2 "empty.mcap" "offset 0: not an MCAP file \(bad magic\)" -- "$bin" replay "$tmp/empty.mcap"
check 2 "cut_in_magic.mcap" "bad magic" -- "$bin" replay "$tmp/cut_in_magic.mcap"
check 2 "cut_in_header.mcap" "offset 8: truncated Header record" -- "$bin" replay "$tmp/cut_in_header.mcap"
check 2 "cut_in_chunk.mcap" "offset [0-9]+: truncated Chunk record" -- "$bin" replay "$tmp/cut_in_chunk.mcap"
check 2 "cut_in_summary.mcap" "offset [0-9]+: truncated" -- "$bin" replay "$tmp/cut_in_summary.mcap"
check 2 "wrong_magic.mcap" "bad magic" -- "$bin" replay "$tmp/wrong_magic.mcap"
check 2 "mcap_version_1.mcap" "unsupported MCAP major version '1'" -- "$bin" replay "$tmp/mcap_version_1.mcap"
check 2 "flipped_chunk_byte.mcap" "Chunk record: (CRC mismatch|zstd data is damaged)" -- "$bin" replay "$tmp/flipped_chunk_byte.mcap"
check 2 "trailing_garbage.mcap" "followed by the closing magic and nothing else" -- "$bin" replay "$tmp/trailing_garbage.mcap"
check 2 "format_version_9.mcap" "unknown format_version 9 \(this catchsim reads 1 to 3\)" -- "$bin" replay "$tmp/format_version_9.mcap"
# --salvage reads what is intact of the cut one.
out=$("$bin" replay "$tmp/cut_in_summary.mcap" --info --salvage 2>&1)
tried=$((tried + 1))
grep -q "salvaged" <<<"$out" || { echo "FAIL: --salvage did not read the cut file: $out"; fails=$((fails + 1)); }

# A decompression bomb (issue 29): chunks of a few kilobytes that claim 256 MiB each, zeros in
# zstd's RLE blocks. mcap-dump once held every chunk (3.7 GB, then out of memory) and `recording`
# ran past 60 s; one read now decompresses at most 1 GiB in all, so the fifth chunk is refused.
python3 - "$tmp/bomb.mcap" <<'PY'
import struct, sys
def rec(op, content): return bytes([op]) + struct.pack("<Q", len(content)) + content
def s(b): return struct.pack("<I", len(b)) + b
block = 128 * 1024
def zstd_zeros(head, total):
    # A single-segment frame (content size given): one raw block `head`, then RLE blocks of zeros.
    out = struct.pack("<I", 0xFD2FB528) + bytes([0xE0]) + struct.pack("<Q", total)
    out += (len(head) << 3 | 0).to_bytes(3, "little") + head
    left = total - len(head)
    while left:
        k = min(block, left); left -= k
        out += ((k << 3) | (1 << 1) | (left == 0)).to_bytes(3, "little") + b"\0"
    return out
total = 256 << 20  # the largest chunk a read takes
head = bytes([0x05]) + struct.pack("<Q", total - 9) + struct.pack("<HIQQ", 1, 0, 0, 0)
z = zstd_zeros(head, total)
chunk = struct.pack("<QQQI", 0, 0, total, 0) + s(b"zstd") + struct.pack("<Q", len(z)) + z
out = b"\x89MCAP0\r\n" + rec(0x01, s(b"") + s(b"bomb"))
out += rec(0x04, struct.pack("<HH", 1, 0) + s(b"/zeros") + s(b"catchsim.f64le") + struct.pack("<I", 0))
out += rec(0x06, chunk) * 8 + rec(0x02, struct.pack("<QQI", 0, 0, 0)) + b"\x89MCAP0\r\n"
open(sys.argv[1], "wb").write(out)
PY
for cmd in "mcap-dump" "recording --topic /ball"; do
  read -r -a argv <<<"$cmd"
  check 2 "bomb.mcap" "would take the file's chunks past 1073741824 bytes in all" -- \
    /usr/bin/time -o "$tmp/rss" -f %M "$bin" "${argv[0]}" "$tmp/bomb.mcap" "${argv[@]:1}"
  rss=$(tail -1 "$tmp/rss")
  if [[ ! $rss =~ ^[0-9]+$ ]] || ((rss > 1600000)); then
    echo "FAIL: $cmd on a decompression bomb peaked at ${rss} KB"
    fails=$((fails + 1))
  fi
done

# Paths from data files and scratch directories (issue 29, class 5). A golden case named
# ../../escaped was written outside --dir; a case's recording ../../../../etc/shadow was opened and
# its first line printed; a manifest's recording and distribution could name any file; the
# benchmarks removed DIR/synthetic and DIR/campaign whoever made them; a report's rerun command ran
# what a hostile directory name held when pasted.
mkdir -p "$tmp/gold"
python3 - "$here/../replays/golden/cases.json" "$tmp/gold" <<'PY'
import json, sys
cases = json.load(open(sys.argv[1]))
def put(name, edit):
    c = json.loads(json.dumps(cases)); c["cases"] = c["cases"][:2]; edit(c["cases"][0])
    json.dump(c, open(f"{sys.argv[2]}/{name}.json", "w"))
put("escape", lambda k: k.update(name="../../escaped"))
def shadow(k):
    k.pop("throw", None); k.pop("distribution", None); k.update(recorded="../../../../../../../../etc/shadow", throw_id=1)
put("shadow", shadow)
put("ball_path", lambda k: k.update(ball="/etc/passwd"))
put("twice", lambda k: k.update(name=cases["cases"][1]["name"]))
put("measured", lambda k: k.update(config={"measured_plan_latency": True}))
PY
check 2 "escape.json" "cases\\[0\\].name: must be a plain name .*got \"../../escaped\"" -- "$bin" check "$tmp/gold/escape.json"
mkdir -p "$tmp/gold/update" && cp "$tmp/gold/escape.json" "$tmp/gold/update/cases.json"
check 2 "cases.json" "must be a plain name" -- "$bin" golden --update --dir "$tmp/gold/update"
check 2 "shadow.json" "recorded: \"../../../../../../../../etc/shadow\" leads out of" -- "$bin" check "$tmp/gold/shadow.json"
check 2 "ball_path.json" "ball: must be a plain name .*got \"/etc/passwd\"" -- "$bin" check "$tmp/gold/ball_path.json"
check 2 "twice.json" "the name is cases\\[0\\]'s too" -- "$bin" check "$tmp/gold/twice.json"
check 2 "measured.json" "measured_plan_latency: true: a golden replay must reproduce" -- "$bin" check "$tmp/gold/measured.json"
# Cameras a trial cannot have: faster than the control step, on a link the URDF lacks, sensing by
# camera with none, motion blur on a depth camera (modelled for colour only) or shorter than a step.
python3 - "$here/../assets/cameras/d435_848x480.json" "$tmp" <<'PY'
import json, sys
cam = json.load(open(sys.argv[1]))
def put(name, trial):
    json.dump({"trial": trial}, open(f"{sys.argv[2]}/{name}.json", "w"))
put("cam_rate", {"sensing": "cameras", "cameras": [dict(cam, rate_hz=2000)]})
put("cam_link", {"sensing": "cameras", "cameras": [dict(cam, link="no_such_link")]})
put("cam_none", {"sensing": "cameras"})
put("cam_blur", {"sensing": "cameras", "cameras": [dict(cam, exposure=0.005)]})
put("cam_blink", {"sensing": "cameras", "cameras": [dict(cam, depth=False, exposure=0.0005)]})
PY
check 2 "cam_rate.json" "cameras\[0\].rate_hz: 2000 Hz is above the control rate" -- "$bin" check "$tmp/cam_rate.json"
check 2 "no_such_link" "cameras\[0\].link: .* has no link named 'no_such_link'" -- "$bin" run --config "$tmp/cam_link.json"
check 2 "cam_none.json" "sensing: \"cameras\" with no cameras" -- "$bin" check "$tmp/cam_none.json"
check 2 "cam_blur.json" "cameras\[0\].exposure: motion blur is modelled for colour cameras" -- "$bin" check "$tmp/cam_blur.json"
check 2 "cam_blink.json" "cameras\[0\].exposure: .* at least world.dt = 0.001 s, got 5e-04" -- "$bin" check "$tmp/cam_blink.json"
"$bin" run --set measured_plan_latency=true --record "$tmp/measured.mcap" >/dev/null 2>&1
check 2 "measured.mcap" "recorded with measured_plan_latency: .* nothing to verify" -- "$bin" replay "$tmp/measured.mcap"
[[ -e $tmp/escaped.mcap || -e $tmp/gold/escaped.mcap ]] && { echo "FAIL: a golden case wrote outside --dir"; fails=$((fails + 1)); }
if grep -q "root:" <<<"$("$bin" check "$tmp/gold/shadow.json" 2>&1)"; then
  echo "FAIL: a golden case's recording printed /etc/shadow"
  fails=$((fails + 1))
fi
mkdir -p "$tmp/rec_campaign"
"$bin" campaign --recorded "$here/../assets/recordings/synthetic_fig5_10throws.csv" --planner ds \
  --out "$tmp/rec_campaign" --progress none >/dev/null 2>&1
edit_manifest() {
  python3 - "$1" "$2" <<'PY'
import json, sys
m = json.load(open(sys.argv[1] + "/manifest.json"))
if sys.argv[2] == "nohash": m["recorded"]["files"][0] = {"path": "/etc/shadow"}
if sys.argv[2] == "otherfile": m["recorded"]["files"][0]["path"] = "/etc/passwd"
if sys.argv[2] == "distribution": m["inputs"]["distribution"] = {"path": m["inputs"]["distribution"]["path"].replace("fig5", "hard")}
json.dump(m, open(sys.argv[1] + "/manifest.json", "w"))
PY
}
cp "$tmp/rec_campaign/manifest.json" "$tmp/rec_manifest.json"
edit_manifest "$tmp/rec_campaign" nohash
check 2 "shadow" "recorded.files: no hash; a scenario names each recording with the hash its campaign wrote" -- \
  "$bin" campaign --config "$tmp/rec_campaign/manifest.json" --resume --out "$tmp/rec_campaign" --progress none
cp "$tmp/rec_manifest.json" "$tmp/rec_campaign/manifest.json"
edit_manifest "$tmp/rec_campaign" otherfile
out=$("$bin" campaign --config "$tmp/rec_campaign/manifest.json" --resume --out "$tmp/rec_campaign" --progress none 2>&1)
tried=$((tried + 1))
if ! grep -q "/etc/passwd: the recording changed: it hashes to" <<<"$out" || grep -q "root" <<<"${out//\/etc\/passwd/}"; then
  echo "FAIL: a manifest's recording was read unchecked: $out"
  fails=$((fails + 1))
fi
mkdir -p "$tmp/dist_campaign"
"$bin" campaign --throws 2 --planner ds --out "$tmp/dist_campaign" --progress none >/dev/null 2>&1
edit_manifest "$tmp/dist_campaign" distribution
check 2 "manifest.json" "inputs.distribution.path: .*hard.json is not the file campaign.distribution \"fig5\" names" -- \
  "$bin" campaign --config "$tmp/dist_campaign/manifest.json" --resume --out "$tmp/dist_campaign" --progress none
mkdir -p "$tmp/users_dir" && echo "keep me" >"$tmp/users_dir/notes.txt"
check 2 "users_dir" "holds files bench-recorded did not make \\(there is no .catchsim-scratch in it\\)" -- \
  "$bin" bench-recorded --throws 2 --dir "$tmp/users_dir"
check 2 "users_dir" "holds files bench-report did not make" -- "$bin" bench-report --throws 4 --dir "$tmp/users_dir"
tried=$((tried + 1))
[[ $(cat "$tmp/users_dir/notes.txt") == "keep me" ]] || { echo "FAIL: a benchmark removed a file it did not make"; fails=$((fails + 1)); }
hostile="$tmp/a b;\$(touch $tmp/PWNED)'"
"$bin" campaign --profile lab --throws 3 --planner ds --out "$hostile" --thumbnails --progress none >/dev/null 2>&1
"$bin" report "$hostile" >/dev/null 2>&1
command=$(python3 -c "import html, re, sys; print(html.unescape(re.findall(r'<code>(catchsim run [^<]*)</code>', open(sys.argv[1]).read())[0]))" "$hostile/report.html")
(cd "$tmp" && PATH="$(dirname "$bin"):$PATH" bash -c "$command --json" >/dev/null 2>&1)
rc=$?
tried=$((tried + 1))
if [[ $rc -ne 0 || -e $tmp/PWNED ]]; then
  echo "FAIL: the report's rerun command ($command) exited $rc or ran what the directory's name held"
  fails=$((fails + 1))
fi

# Weak spots of issue 29: messages that echoed a whole input or stopped at its NUL byte, a UTF-8
# byte-order mark taken for part of a column's name, a bag's non-UTF-8 topic as an internal error,
# and outputs written over devices, over the input being read, or over a campaign's own files.
printf 't,x,y\x00z,q\n0,1,2,3\n' >"$tmp/nul.csv"
check 2 "nul.csv:1" "unknown column 'y\\\\x00z'" -- "$bin" recording "$tmp/nul.csv"
printf '\xef\xbb\xbft,x,y,z\n0,1,2,nan\n' >"$tmp/bom.csv"
check 2 "bom.csv:2" "column z: 'nan' is not a finite number" -- "$bin" recording "$tmp/bom.csv"
long_spec="ds:$(head -c 131000 /dev/zero | tr '\0' 'x')"
out=$("$bin" run --planner "$long_spec" 2>&1)
rc=$?
tried=$((tried + 1))
if [[ $rc -ne 2 || ${#out} -gt 600 ]] || ! grep -q "expected key=value" <<<"$out"; then
  echo "FAIL: a 131 KB planner spec gave exit $rc and a message of ${#out} bytes"
  fails=$((fails + 1))
fi
python3 -c "print('t,x,y,z\n0,' + 'x' * 500000 + ',0,0')" >"$tmp/wide_cell.csv"
out=$("$bin" recording "$tmp/wide_cell.csv" 2>&1)
rc=$?
tried=$((tried + 1))
if [[ $rc -ne 2 || ${#out} -gt 600 ]] || ! grep -q "wide_cell.csv:2: column x: 'x*\\.\\.\\.' is not a finite number" <<<"$out"; then
  echo "FAIL: a 500 KB CSV cell gave exit $rc and a message of ${#out} bytes: ${out:0:300}"
  fails=$((fails + 1))
fi
# one_channel_bag FILE TOPIC: an MCAP of one channel and no messages, TOPIC a Python bytes expression.
one_channel_bag() {
  python3 - "$1" "$2" <<'PY'
import struct, sys
def rec(op, content): return bytes([op]) + struct.pack("<Q", len(content)) + content
def s(b): return struct.pack("<I", len(b)) + b
out = b"\x89MCAP0\r\n" + rec(0x01, s(b"ros2") + s(b"t"))
out += rec(0x04, struct.pack("<HH", 1, 0) + s(eval(sys.argv[2])) + s(b"cdr") + struct.pack("<I", 0))
out += rec(0x02, struct.pack("<QQI", 0, 0, 0)) + b"\x89MCAP0\r\n"
open(sys.argv[1], "wb").write(out)
PY
}
one_channel_bag "$tmp/latin1_topic.mcap" 'b"/b\xe9ll"'
out=$("$bin" mcap-dump "$tmp/latin1_topic.mcap" 2>&1)
rc=$?
tried=$((tried + 1))
if [[ $rc -ne 0 ]] || ! grep -qF '"topic":"/b\\xE9ll"' <<<"$out"; then
  echo "FAIL: mcap-dump of a non-UTF-8 topic exited $rc: $out"
  fails=$((fails + 1))
fi
one_channel_bag "$tmp/long_topic.mcap" 'b"/" + b"t" * 1000000'
python3 -c "print('t,x,y,z\n0,' + 'x' * 10000000 + ',0,0')" >"$tmp/huge_cell.csv"
for probe in "long_topic.mcap:no topic '/ball' in the bag; it has /t+\\.\\.\\. \\(no schema, 0 messages\\)" \
  "huge_cell.csv:huge_cell.csv:2: a line over 1048576 bytes"; do
  file=${probe%%:*} pattern=${probe#*:}
  flags=(--topic /ball)
  [[ $file == *.csv ]] && flags=()
  out=$("$bin" recording "$tmp/$file" "${flags[@]}" 2>&1)
  rc=$?
  tried=$((tried + 1))
  if [[ $rc -ne 2 || ${#out} -gt 600 ]] || ! grep -qE -- "$pattern" <<<"$out"; then
    echo "FAIL: $file (a 1 MB topic, a 10 MB cell) gave exit $rc and a message of ${#out} bytes: ${out:0:300}"
    fails=$((fails + 1))
  fi
done
check 2 "/dev/full" "not a regular file \\(a directory or a device\\); catchsim writes only files" -- \
  "$bin" run --record /dev/full
check 2 "/dev/null" "--out: /dev/null is not a regular file" -- "$bin" plot "$golden" --out /dev/null
cp "$golden" "$tmp/input.mcap"
before=$(md5sum <"$tmp/input.mcap")
check 2 "--record" "is the replay being read" -- "$bin" replay "$tmp/input.mcap" --planner sqp --record "$tmp/input.mcap"
tried=$((tried + 1))
[[ $(md5sum <"$tmp/input.mcap") == "$before" ]] || { echo "FAIL: replay --record replaced its input"; fails=$((fails + 1)); }
check 2 "summary.csv" "the figure would replace .*summary.csv, which is no figure's" -- \
  "$bin" plot "$golden" --out "$tmp/records/summary.png"
[[ -e $tmp/records/summary.png ]] && { echo "FAIL: a refused plot wrote its PNG"; fails=$((fails + 1)); }

# Bad command lines: exit 2 and say what is wrong.
check 2 "bogus" "unknown command 'bogus'" -- "$bin" bogus
# Unsigned values read strictly (issue 29): -5 wrapped and 2^64 saturated to trial 18446744073709551615.
check 2 "--seed" "must be an integer in \\[0, 18446744073709551615\\], got '18446744073709551616'" -- "$bin" run --seed 18446744073709551616
check 2 "--seed" "must be an integer in \\[0, 18446744073709551615\\], got '-5'" -- "$bin" run --seed -5
check 2 "--index" "must be an integer in \\[0, 18446744073709551615\\], got '-1'" -- "$bin" run --index -1
# Found by the command-line fuzzer (seed 37): CLI11's range check passes NaN, so `bounce --height
# nan` was refused without naming the flag and `converge --min-agreement nan` exited 1 saying nothing.
check 2 "--height" "--height: 'nan' is not a finite number" -- "$bin" bounce --height nan
check 2 "--min-agreement" "--min-agreement: 'nan' is not a finite number" -- "$bin" converge --throws 2 --min-agreement nan --out "$tmp/conv"
check 2 "--max-time" "--max-time: '1e999' is not a finite number" -- "$bin" run --max-time 1e999
check 2 "--planner ds" "is given twice; each planner once" -- "$bin" campaign --throws 2 --planner ds --planner ds --out "$tmp/twice"
check 2 "--throws" "throws" -- "$bin" campaign --throws abc
check 2 "--jobs" "Value -1 not in range" -- "$bin" campaign --jobs -1 --out "$tmp/j"
check 2 "--shard" "expected I/N with 0 <= I < N" -- "$bin" campaign --shard 3/2 --out "$tmp/s"
check 2 "ds(0.1)" "ds\(0.1\)" -- "$bin" run --planner "ds(0.1)"
check 2 "--noise" "--noise: trial: mocap.noise_sigma: must be in \\[0, 1\\], got -1" -- "$bin" run --noise -1
check 2 "--throw" "expected 6 comma-separated values" -- "$bin" run --throw 1,2,3
check 2 "--width" "width" -- "$bin" thumbnail "$golden" --width 0
check 2 "--estimator" "--estimator: 'kalman' is not one of parabola,drag" -- "$bin" campaign --estimator kalman --out "$tmp/e"
check 2 "nan" "nan' is not a finite number" -- "$bin" run --mocap-bias nan,0,0
check 2 "unknown throw distribution" "unknown throw distribution 'nowhere'" -- "$bin" campaign --distribution nowhere --out "$tmp/d"
# Balls, cups and contact pairs that cannot make the catch they name.
check 2 "unknown ball 'nosuch'" "the shipped ones: lacrosse, table_tennis, tennis" -- "$bin" run --ball nosuch
check 2 "unknown cup 'nosuch'" "the shipped ones: bottle_bottom, bottle_top, lined_cup" -- "$bin" run --cup nosuch
check 2 "cup.inner_radius" "0.02 m leaves no room for the ball \\(radius 0.0335 m\\)" -- \
  "$bin" run --profile lab --cup "$corpus/config/cup_narrower_than_ball.json"
check 2 "cup.inner_radius" "0.02 m leaves no room for the ball" -- \
  "$bin" run --profile lab --config '{"trial":{"cup":{"inner_radius":0.02}}}'
check 2 "cup.surface.restitution_slope" "takes the restitution past 1 at approach speeds above 9.165 m/s" -- \
  "$bin" run --profile lab --config '{"trial":{"cup":{"surface":{"restitution_slope":0.1}}}}'
check 2 "--cup-restitution" "cup.surface.restitution: must be in \\[0, 1\\], got 1.5" -- "$bin" run --cup-restitution 1.5
sed 's/"material": "tennis"/"material": "rubber"/' "$here/../assets/balls/tennis.json" >"$tmp/rubber.json"
check 2 "pairs.json" "no pair for the ball material 'rubber' on the surface 'rigid'" -- \
  "$bin" run --profile lab --ball "$tmp/rubber.json"
check 2 "no_pairs.json" "cannot open contact pair table" -- "$bin" run --pairs "$tmp/no_pairs.json"
check 2 "pairs.json" "no pair for the ball material 'tennis' on the surface 'nosuch'" -- "$bin" bounce --surface nosuch
mkdir -p "$tmp/ro" && touch "$tmp/ro/results.jsonl"
check 2 "results.jsonl" "exists: pass --resume" -- "$bin" campaign --throws 2 --out "$tmp/ro"

# Numbers a hostile user types: each refused at once, naming the flag or field, in bounded memory
# (peak RSS under 300 MB), and leaving no campaign directory behind.
bounded 2 "--jobs" "Value 100000 not in range" -- "$bin" campaign --throws 5 --jobs 100000 --out "$tmp/jobs"
bounded 2 "--throws" "above the 2 GiB budget: at most [0-9]+ throws" -- "$bin" bench-planners --throws 100000000
bounded 2 "--throws" "trials in one directory, above the limit of 4194304" -- \
  "$bin" campaign --throws 100000000 --out "$tmp/huge"
bounded 2 "--rate" "mocap.rate_hz: must be in \\(0, 10000\\], got 1e\\+09" -- "$bin" run --rate 1e9
bounded 2 "--rate" "5000 Hz is above the control rate 1/world.dt = 1000 Hz" -- "$bin" run --rate 5000
printf 'px,py,pz,vx,vy,vz\n2,2,1.5,-2,-2,4\n2,2,1.5,0,1e308,0\n' >"$tmp/fast.csv"
bounded 2 "fast.csv:3" "v\\[1\\] must be in \\[-100, 100\\] m/s, got 1e\\+308" -- "$bin" bench-planners --throws-file "$tmp/fast.csv"
bounded 2 "--throw" "v\\[2\\] must be in \\[-100, 100\\] m/s, got 1e\\+308" -- "$bin" run --throw 2,2,1.5,0,0,1e308
bounded 2 "--max-time" "max_time: must be in \\(0, 60\\], got 1e\\+308" -- "$bin" run --max-time 1e308
bounded 2 "--physics-dt" "physics_dt: must be in \\[1e-06, 0.1\\], got 1e-300" -- "$bin" run --physics-dt 1e-300
# Large outputs (issue 29, class 7): `throws --out` held the whole file (2 GB and growing at 10^8
# throws); it now streams, and a recording, which its writers take whole, is refused from its first
# throw's count when it would pass 2 GiB, before anything is written.
bounded 0 "" "" -- "$bin" throws --throws 1000000 --out "$tmp/million.csv"
tried=$((tried + 1))
[[ $(wc -l <"$tmp/million.csv") -eq 1000001 && ! -e $tmp/million.csv.tmp ]] ||
  { echo "FAIL: throws --out did not write 1,000,001 lines"; fails=$((fails + 1)); }
bounded 2 "--throws" "100000000 throws make about [0-9]+ samples, above the 2 GiB a recording may hold" -- \
  "$bin" throws --throws 100000000 --format csv --out "$tmp/huge_recording.csv"
[[ -e $tmp/huge_recording.csv ]] && { echo "FAIL: a refused recording was written"; fails=$((fails + 1)); }
# Sweep specs (--param) and profiles: refused before the first trial, and no sweep directory made.
sweep_bad() {
  local name=$1 pattern=$2
  shift 2
  bounded 2 "$name" "$pattern" -- "$bin" sweep --throws 2 --out "$tmp/sweep" "$@"
}
sweep_bad "--param" "--param: expected NAME=V1,V2,... or NAME=LO:HI:N, got 'mocap.latency='" --param mocap.latency=
sweep_bad "--param mocap.latency" "LO:HI:N needs N a whole number from 2 to 1000, got 1001" --param mocap.latency=0:1:1001
sweep_bad "--param mocap.latency" "LO:HI:N needs HI above LO, got 1:0" --param mocap.latency=1:0:5
sweep_bad "--param mocap.latency" "the value 0.1 is given twice" --param mocap.latency=0.1,0.1
sweep_bad "--param mocap.latency" "--param mocap.latency: given twice" --param mocap.latency=0.1 --param mocap.latency=0.2
sweep_bad "--param mocap.latncy=0.1" "trial: mocap.latncy: unknown field" --param mocap.latncy=0.1
sweep_bad "--param mocap.latency=-1" "trial: mocap.latency: must be in \\[0, 2\\], got -1" --param mocap.latency=-1
sweep_bad "--param mocap.latency=nan" "mocap.latency: must be a number, got \"nan\"" --param mocap.latency=nan
sweep_bad "--param world.contact.physics_dt=1e-300" "physics_dt: must be in \\[1e-06, 0.1\\], got 1e-300" \
  --param world.contact.physics_dt=1e-300
sweep_bad "--param planner=ds(0.1)" "ds: expected ds\\(dx,dy,dt\\), got 1 values" --param "planner=ds(0.1)"
sweep_bad "--param distribution.flight_time.mean=1e308" "flight_time.mean: must be in \\(0, 10\\], got 1e\\+308" \
  --param distribution.flight_time.mean=1e308
sweep_bad "--param distribution.nothing=1" "distribution: nothing: unknown field" --param distribution.nothing=1
sweep_bad "sweep" "more than 10000 points in the grid" --param mocap.latency=0:1:200 --param mocap.noise_sigma=0:0.01:100
sweep_bad "--profile" "--profile: 'nosuch' is neither ideal, lab nor a .json file" --profile nosuch --param mocap.latency=0.1
sweep_bad "--param" "--param: 'mocap.latency=\\\\x92' is not UTF-8 text \\(byte 0x92 at offset 14\\)" --param "mocap.latency=$(printf '\x92')"
# A file whose name is not UTF-8: a manifest (JSON) cannot name it, so the campaign is refused before
# it makes its directory.
latin1=$tmp/fig$(printf '\xe9').json
cp "$here/../assets/throws/fig5.json" "$latin1"
bounded 2 "fig\\xE9.json" "is not UTF-8 text \\(byte 0xE9 at offset [0-9]+\\), which JSON cannot hold" -- \
  "$bin" campaign --throws 2 --distribution "$latin1" --out "$tmp/latin1"
for d in jobs huge sweep latin1; do
  [[ -e $tmp/$d ]] && { echo "FAIL: a refused campaign left $tmp/$d"; fails=$((fails + 1)); }
done

# Reads bounded before they begin and line by line (issue 29): a 3 GB results.jsonl of one line
# was read whole (27 s, 3.1 GB, then "out of memory" naming no file), and a 20 GB CSV to the
# memory limit. Sparse files, so that nothing is written to disk.
mkdir -p "$tmp/big_results"
"$bin" campaign --throws 2 --planner ds --out "$tmp/big_results" --progress none >/dev/null 2>&1
truncate -s 3G "$tmp/big_results/results.jsonl"
bounded 2 "results.jsonl:3" "a line over 65536 bytes, which no trial record is" -- "$bin" summarize "$tmp/big_results"
bounded 2 "results.jsonl" "its last line is over 65536 bytes" -- \
  "$bin" campaign --throws 2 --planner ds --resume --out "$tmp/big_results" --progress none
truncate -s 5G "$tmp/big_results/results.jsonl"
bounded 2 "results.jsonl" "results file of 5368709120 bytes exceeds the limit of 4294967296" -- \
  "$bin" check "$tmp/big_results"
truncate -s 20G "$tmp/huge.csv"
bounded 2 "huge.csv" "recording of 21474836480 bytes exceeds the limit of 1073741824" -- "$bin" recording "$tmp/huge.csv"
bounded 2 "huge.csv" "throws file of 21474836480 bytes exceeds the limit of 1073741824" -- \
  "$bin" bench-planners --throws-file "$tmp/huge.csv"
{ echo "t,x,y,z"; head -c 2000000 /dev/zero | tr '\0' '1'; echo; } >"$tmp/long_line.csv"
bounded 2 "long_line.csv:2" "a line over 1048576 bytes" -- "$bin" recording "$tmp/long_line.csv"

# Plug-ins that go wrong (issue 32): loading refused (exit 2) naming the file and why, nothing
# left behind; a planner that throws or returns NaN while planning stops the campaign (exit 6)
# with its message.
pl=(--throws 6 --progress none)
check 2 "missing.so" "plug-in: no such file" -- "$bin" campaign --plugin "$tmp/missing.so" "${pl[@]}" --out "$tmp/p1"
echo "not a library" >"$tmp/text.so"
check 2 "text.so" "plug-in: cannot load it: " -- "$bin" campaign --plugin "$tmp/text.so" "${pl[@]}" --out "$tmp/p2"
check 2 "$(basename "$no_entry")" "plug-in: no catchsim_plugin_v1 entry point: not a catchsim plug-in" -- \
  "$bin" campaign --plugin "$no_entry" "${pl[@]}" --out "$tmp/p3"
check 2 "$(basename "$wrong_abi")" "plug-in: built for plug-in ABI 99, this catchsim has ABI 1 \(rebuild it against this catchsim\)" -- \
  "$bin" campaign --plugin "$wrong_abi" "${pl[@]}" --out "$tmp/p4"
check 2 "$(basename "$register_throws")" "plug-in: it threw while registering its kinds: cannot register today" -- \
  "$bin" campaign --plugin "$register_throws" "${pl[@]}" --out "$tmp/p5"
check 2 "$(basename "$name_taken")" "plug-in: planner 'ds' \(from .*\) is registered already \(from built in\)" -- \
  "$bin" campaign --plugin "$name_taken" "${pl[@]}" --out "$tmp/p6"
check 2 "missing.so" "plug-in: no such file" -- "$bin" replay "$golden" --plugin "$tmp/missing.so"
for d in p1 p2 p3 p4 p5 p6; do
  [[ -e $tmp/$d ]] && { echo "FAIL: a refused plug-in left $tmp/$d"; fails=$((fails + 1)); }
done
check 6 "$(basename "$spoiled")" "trial 0 \(throws\): .*planner throws: the plug-in's own failure" -- \
  "$bin" campaign --plugin "$spoiled" --planner throws --jobs 1 "${pl[@]}" --out "$tmp/boom"
check 6 "planner nan" "a successful plan with a non-finite or negative q_f, t_f or cost \(t_f nan" -- \
  "$bin" campaign --plugin "$spoiled" --planner nan --jobs 1 "${pl[@]}" --out "$tmp/nan"

echo "bad inputs: $tried tried, $((tried - fails)) rejected with the expected message, $fails wrong"
[[ $fails -eq 0 ]]
