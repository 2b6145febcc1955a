#!/usr/bin/env python3
"""The README's error catalogue is true: every row with a reproducer is run (`terra` replaced by the
binary under test, STORE by a fresh directory; "`A`, then `B`" runs A, then checks B) and must exit with
the row's status and print a message matching the row's pattern (a regular expression). Rows
without a reproducer must say why. The catalogue must name every code of terra::errc.

usage: test_errors.py TERRA_BINARY README.md ERROR_HPP      (Python standard library only)
"""
import os
import re
import shlex
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from checks import check, finish  # noqa: E402

TERRA, README, ERROR_HPP = os.path.abspath(sys.argv[1]), sys.argv[2], sys.argv[3]


text = open(README).read()
block = text.split("<!-- errors:begin -->")[1].split("<!-- errors:end -->")[0]
rows = [line for line in block.strip().splitlines()[2:] if line.startswith("|")]
codes = set(re.findall(r"^\s+(\w+) = \d+,", open(ERROR_HPP).read(), re.M)) - {"ok"}
named = {row.split("|")[1].split()[0] for row in rows}
check("every error code is catalogued", codes <= named, (codes, named))

for row in rows:
    cells = [c.strip() for c in row.strip().strip("|").split("|")]
    code, status, pattern, repro = cells[0], int(cells[1]), cells[3].strip("`"), cells[5]
    commands = re.findall(r"`(terra [^`]*)`", repro)
    if not commands:
        check("%s: no reproducer is explained" % code, repro.startswith("(none"), repro)
        continue
    store = tempfile.mkdtemp(prefix="terra_err_")
    r = None
    for k, cmd in enumerate(commands):
        argv = [TERRA if a == "terra" else os.path.join(store, "s") if a == "STORE" else a for a in shlex.split(cmd)]
        r = subprocess.run(argv, capture_output=True, text=True, timeout=600, cwd=store)
        if k + 1 < len(commands):
            check("%s: the setup command succeeds" % code, r.returncode == 0, r.stderr[-500:])
    check("%s: exit %d" % (code, status), r.returncode == status, (cmd, r.returncode, r.stderr[-500:]))
    check("%s: message /%s/" % (code, pattern), re.search(pattern, r.stderr) is not None, (cmd, r.stderr[-500:]))
    if code != "usage":
        check("%s: the CLI's error prefix" % code, "terra: error:" in r.stderr, r.stderr[-300:])

finish()
