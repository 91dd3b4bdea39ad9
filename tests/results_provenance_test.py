"""Every measured block of README.md and docs/ (scripts/results.sh writes them) says when, at which
commit, on which machine and by which command it was measured, and is closed."""

import re
import sys
from pathlib import Path

OPEN = re.compile(r"^<!-- results(\(markdown\))?: (.*) -->$")
STAMP = re.compile(r"^\*Measured (\d{4}-\d{2}-\d{2}) at commit ([0-9a-f]{7,40})( with local changes)? on "
                   r"(\d+ cores, .+), by `(.*)`:\*$")

root = Path(sys.argv[1])
problems, blocks = [], 0
for page in [root / "README.md"] + sorted((root / "docs").rglob("*.md")):
    lines = page.read_text(encoding="utf-8").splitlines()
    i = 0
    while i < len(lines):
        m = OPEN.match(lines[i])
        if m:
            blocks += 1
            where = f"{page.relative_to(root)}:{i + 1}"
            stamp = STAMP.match(lines[i + 1]) if i + 1 < len(lines) else None
            if stamp is None:
                problems.append(f"{where}: no 'Measured DATE at commit C on MACHINE, by `COMMAND`:' line "
                                "(bash scripts/results.sh writes it)")
            elif stamp.group(5) != m.group(2):
                problems.append(f"{where}: measured by `{stamp.group(5)}`, the block runs `{m.group(2)}`")
            end = next((k for k in range(i + 1, len(lines)) if lines[k] == "<!-- /results -->"), None)
            if end is None:
                problems.append(f"{where}: not closed by <!-- /results -->")
                break
            i = end
        i += 1
for p in problems:
    print("FAIL:", p)
if blocks == 0:
    print("FAIL: no measured block in README.md or docs/")
print(f"{blocks} measured blocks checked")
sys.exit(1 if problems or blocks == 0 else 0)
