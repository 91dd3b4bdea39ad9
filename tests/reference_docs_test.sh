#!/usr/bin/env bash
# The reference pages in docs/reference/ are what `catchsim reference` generates from the code now,
# and the scenario schema is one that JSON Schema's own validator (python3-jsonschema) accepts, that
# a campaign's manifest meets and that a wrong value breaks.
# Usage: reference_docs_test.sh CATCHSIM_BINARY SOURCE_DIR
# The schema half exits 77 (CTest: skipped) without jsonschema, unless CATCHSIM_REQUIRE_PYTHON_EXTRAS=1 (CI).
set -u
bin=$1
docs=$2/docs/reference
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for page in commands:commands.md scenario:scenario.schema.json; do
  "$bin" reference "${page%%:*}" >"$tmp/page" || { echo "FAIL: catchsim reference ${page%%:*}"; exit 1; }
  if ! diff -u "$docs/${page#*:}" "$tmp/page" >"$tmp/diff"; then
    head -40 "$tmp/diff"
    echo "FAIL: docs/reference/${page#*:} is stale: regenerate it with catchsim reference ${page%%:*} > docs/reference/${page#*:}"
    exit 1
  fi
done
echo "docs/reference: both pages are what the code generates"
if ! /usr/bin/python3 -c "import jsonschema" 2>/dev/null; then
  echo "reference_docs_test: python3-jsonschema not found (Debian: apt-get install python3-jsonschema)"
  [[ "${CATCHSIM_REQUIRE_PYTHON_EXTRAS:-0}" == 1 ]] && exit 1
  exit 77
fi
"$bin" campaign --throws 2 --planner ds --progress none --out "$tmp/c" >/dev/null || { echo "FAIL: campaign"; exit 1; }
"$bin" campaign --throws 1 --planner "ds:match=1" --profile lab --progress none --out "$tmp/lab" >/dev/null ||
  { echo "FAIL: lab campaign"; exit 1; }
/usr/bin/python3 - "$docs/scenario.schema.json" "$tmp/c/manifest.json" "$tmp/lab/manifest.json" <<'PY'
import copy, importlib.metadata, json, sys
import jsonschema
schema = json.load(open(sys.argv[1]))
jsonschema.Draft202012Validator.check_schema(schema)
validator = jsonschema.Draft202012Validator(schema)
manifest = json.load(open(sys.argv[2]))
for path in sys.argv[2:]:
    errors = list(validator.iter_errors(json.load(open(path))))
    if errors:
        sys.exit(f"FAIL: {path} breaks the schema: " + "; ".join(e.message for e in errors[:3]))
for path, value in ((("trial", "mocap", "latency"), "soon"), (("trial", "mocap", "latency"), -1.0),
                    (("campaign", "no_such_field"), 1)):
    bad = copy.deepcopy(manifest)
    node = bad
    for key in path[:-1]:
        node = node[key]
    node[path[-1]] = value
    if validator.is_valid(bad):
        sys.exit(f"FAIL: the schema accepts {'.'.join(path)} = {value!r}")
print(f"scenario schema: a valid draft 2020-12 schema (jsonschema {importlib.metadata.version('jsonschema')}); "
      "the default and the lab campaigns' manifests meet it, three wrong values do not")
PY
