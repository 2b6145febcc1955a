"""The installed Python package terra against a terra CLI (tests/packaging/check.sh).

usage: python check_installed.py TERRA_CLI [--pip] [--c-lib LIBTERRA_C] [--not-under DIR]

Run from outside the repository. Checks, failing loudly on any mismatch:
  - terra is imported from an installed package (not from DIR, the repository) whose own models/
    is terra.models_dir, and Model.default() reads it;
  - terra.Model.default().solve(load=1000, slip=0.2) equals `TERRA_CLI solve --load 1000 --slip 0.2
    --json --exact` key by key (numbers to a relative 1e-12, strings exactly);
  - terra.__version__ equals `TERRA_CLI --version`, with --pip importlib.metadata.version('terra'),
    with --c-lib the C API's terra_version() of that libterra_c.
"""
import argparse
import ctypes
import importlib.metadata
import json
import math
import os
import subprocess
import sys

import terra

p = argparse.ArgumentParser()
p.add_argument("cli")
p.add_argument("--pip", action="store_true")
p.add_argument("--c-lib")
p.add_argument("--not-under")
a = p.parse_args()

failures = []


def check(ok, what):
    print("%s: %s" % ("ok" if ok else "FAILED", what))
    if not ok:
        failures.append(what)


package = os.path.dirname(os.path.realpath(terra.__file__))
check(a.not_under is None or not package.startswith(os.path.realpath(a.not_under) + os.sep),
      "terra imported from an installed package: " + package)
check(os.path.realpath(terra.models_dir) == os.path.join(package, "models") and
      os.path.isfile(os.path.join(terra.models_dir, "soils", "dry_sand.toml")),
      "terra.models_dir is the package's own models/: " + terra.models_dir)

py = terra.Model.default().solve(load=1000, slip=0.2)
cli = json.loads(subprocess.run([a.cli, "solve", "--load", "1000", "--slip", "0.2", "--json", "--exact"],
                                check=True, capture_output=True, text=True).stdout)
check(len(cli) >= 10, "the CLI's JSON has %d keys" % len(cli))
for k, v in cli.items():
    w = py.get(k, "<missing>")
    if isinstance(v, (int, float)) and not isinstance(v, bool) and isinstance(w, (int, float)):
        same = v == w or (math.isfinite(v) and abs(w - v) <= 1e-12 * abs(v))
    else:
        same = v == w
    check(same, "solve %s: Python %r, CLI %r" % (k, w, v))

# the named soils without the repository: a bundled soil and tire by name, against the CLI on the
# installed package's own files
lete = terra.Model.named(soil="lete_sand", wheel="205_55_R16_treaded").solve(load=3000, slip=0.3)
files = [os.path.join(terra.models_dir, f) for f in ("soils/lete_sand.toml", "wheels/205_55_R16_treaded.toml",
                                                     "contact/seed_paper.toml")]
cli_lete = json.loads(subprocess.run([a.cli, "solve", "--model", *files, "--load", "3000", "--slip", "0.3", "--json",
                                      "--exact"], check=True, capture_output=True, text=True).stdout)
check(lete["drawbar_pull_N"] == cli_lete["drawbar_pull_N"] and "lete_sand" in terra.bundled()["soils"],
      "Model.named(soil='lete_sand', wheel='205_55_R16_treaded'): %r against the CLI's %r"
      % (lete["drawbar_pull_N"], cli_lete["drawbar_pull_N"]))

version = subprocess.run([a.cli, "--version"], check=True, capture_output=True, text=True).stdout.strip()
check(terra.__version__ == version, "terra.__version__ %s == terra --version %s" % (terra.__version__, version))
if a.pip:
    v = importlib.metadata.version("terra")
    check(v == terra.__version__, "importlib.metadata.version('terra') %s == terra.__version__" % v)
if a.c_lib:
    lib = ctypes.CDLL(a.c_lib)
    lib.terra_version.restype = ctypes.c_char_p
    v = lib.terra_version().decode()
    check(v == terra.__version__, "terra_version() of %s: %s == terra.__version__" % (a.c_lib, v))

print("installed python package (%s): %d failed" % (sys.executable, len(failures)))
sys.exit(1 if failures else 0)
