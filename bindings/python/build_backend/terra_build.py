"""terra's own PEP 517 build backend: `pip install --no-build-isolation .` at the repository root.

No setuptools: build_wheel configures CMake in a private build directory with only what the Python
module needs, builds the target terra_python, installs CMake's `python` component (the package
terra: __init__.py, _terra*.so, models/) into a staging directory and zips it into a wheel with
its METADATA, WHEEL and RECORD. The version is CMakeLists.txt's project(terra VERSION ...), the
wheel's tag that of the running interpreter. Everything comes from the machine: cmake, a compiler,
pybind11 (Debian's pybind11-dev) and the interpreter's headers (python3-dev); nothing is downloaded.

config_settings (pip: --config-settings KEY=VALUE):
  build-dir  the CMake build directory (default build-wheel/<tag> in the source tree, git-ignored;
             kept, so that a second pip install rebuilds only what changed)
  jobs       parallel build jobs (default: the CPUs this process may run on)
The environment variable TERRA_WHEEL_BUILD_DIR does what build-dir does.
"""
import base64
import hashlib
import io
import os
import re
import shutil
import subprocess
import sys
import sysconfig
import tarfile
import tempfile
import time
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[3]  # bindings/python/build_backend/terra_build.py
NAME = "terra"
# zip entries' time: SOURCE_DATE_EPOCH where set (reproducible builds), else 1980-01-01
_EPOCH = max(int(os.environ.get("SOURCE_DATE_EPOCH", "315532800")), 315532800)


def _project():
    """(version, description) from CMakeLists.txt's project(terra VERSION ... DESCRIPTION "...")."""
    text = (ROOT / "CMakeLists.txt").read_text(encoding="utf-8")
    m = re.search(r'project\(\s*terra\s+VERSION\s+([0-9][0-9.]*)(?:\s+DESCRIPTION\s+"([^"]*)")?', text)
    if not m:
        raise RuntimeError("terra_build: no project(terra VERSION ...) in " + str(ROOT / "CMakeLists.txt"))
    return m.group(1), m.group(2) or "Wheel-soil terramechanics"


def _tag():
    """The running interpreter's wheel tag, e.g. cp311-cp311-linux_x86_64."""
    if sys.implementation.name != "cpython":
        raise RuntimeError("terra_build: the module is built for CPython only, not " + sys.implementation.name)
    py = "cp%d%d" % sys.version_info[:2]
    abi = py + getattr(sys, "abiflags", "")
    plat = sysconfig.get_platform().replace("-", "_").replace(".", "_")
    return "%s-%s-%s" % (py, abi, plat)


def _dist_info():
    return "%s-%s.dist-info" % (NAME, _project()[0])


def _metadata():
    version, summary = _project()
    return (
        "Metadata-Version: 2.1\n"
        "Name: %s\n"
        "Version: %s\n"
        "Summary: %s\n"
        "Requires-Python: >=3.11\n"
        "Requires-Dist: numpy\n"
        "\n"
        "The terra Python module (pybind11) with its bundled model files: "
        "see bindings/README.md of the repository.\n" % (NAME, version, summary)
    )


def _wheel_file():
    return (
        "Wheel-Version: 1.0\n"
        "Generator: terra_build %s\n"
        "Root-Is-Purelib: false\n"
        "Tag: %s\n" % (_project()[0], _tag())
    )


def _setting(config_settings, key, env=None):
    value = (config_settings or {}).get(key)
    if value is None and env:
        value = os.environ.get(env)
    return value


def _run(cmd, cwd=None):
    print("terra_build: " + " ".join(str(c) for c in cmd), flush=True)
    subprocess.run([str(c) for c in cmd], cwd=cwd, check=True)


def _build_package(config_settings, staging):
    """Configure and build terra_python; install the component `python` into staging; return
    staging's package directory terra/."""
    tag = _tag()
    build_dir = Path(_setting(config_settings, "build-dir", "TERRA_WHEEL_BUILD_DIR") or ROOT / "build-wheel" / tag)
    try:
        jobs = len(os.sched_getaffinity(0))
    except AttributeError:
        jobs = os.cpu_count() or 1
    jobs = int(_setting(config_settings, "jobs") or jobs)
    cmake = shutil.which("cmake")
    if not cmake:
        raise RuntimeError("terra_build: cmake not found (Debian: apt-get install cmake)")
    configure = [cmake, "-S", ROOT, "-B", build_dir, "-DCMAKE_BUILD_TYPE=Release",
                 "-DTERRA_BUILD_CLI=OFF", "-DTERRA_BUILD_TESTS=OFF", "-DTERRA_BUILD_BENCH=OFF",
                 "-DTERRA_BUILD_C=OFF", "-DTERRA_BUILD_DEM=OFF", "-DTERRA_FUZZ=OFF", "-DTERRA_SANITIZE=OFF",
                 "-DTERRA_BUILD_PYTHON=ON", "-DTERRA_PYTHON=" + sys.executable,
                 "-DTERRA_PYTHON_INSTALL_DIR=site"]
    if not (build_dir / "CMakeCache.txt").exists() and shutil.which("ninja"):
        configure += ["-G", "Ninja"]
    _run(configure)
    _run([cmake, "--build", build_dir, "--target", "terra_python", "-j", str(jobs)])
    _run([cmake, "--install", build_dir, "--component", "python", "--prefix", staging, "--strip"])
    package = Path(staging) / "site" / NAME
    so = sorted(package.glob("_terra*" + (sysconfig.get_config_var("EXT_SUFFIX") or ".so")))
    if not (package / "__init__.py").is_file() or not so or not (package / "models" / "soils").is_dir():
        raise RuntimeError("terra_build: %s lacks __init__.py, _terra%s or models/" %
                           (package, sysconfig.get_config_var("EXT_SUFFIX")))
    return package


def _record_hash(data):
    return "sha256=" + base64.urlsafe_b64encode(hashlib.sha256(data).digest()).rstrip(b"=").decode("ascii")


def _zip_write(zf, name, data, mode=0o644):
    info = zipfile.ZipInfo(name, date_time=_zip_time())
    info.compress_type = zipfile.ZIP_DEFLATED
    info.external_attr = (0o100000 | mode) << 16
    zf.writestr(info, data)


def _zip_time():
    return time.gmtime(_EPOCH)[:6]


# --- PEP 517 hooks ------------------------------------------------------------------------------------
def get_requires_for_build_wheel(config_settings=None):
    return []


def get_requires_for_build_sdist(config_settings=None):
    return []


def prepare_metadata_for_build_wheel(metadata_directory, config_settings=None):
    d = Path(metadata_directory) / _dist_info()
    d.mkdir(parents=True, exist_ok=True)
    (d / "METADATA").write_text(_metadata(), encoding="utf-8")
    (d / "WHEEL").write_text(_wheel_file(), encoding="utf-8")
    return d.name


def build_wheel(wheel_directory, config_settings=None, metadata_directory=None):
    version = _project()[0]
    wheel_name = "%s-%s-%s.whl" % (NAME, version, _tag())
    with tempfile.TemporaryDirectory(prefix="terra-wheel-") as staging:
        package = _build_package(config_settings, staging)
        files = []  # (name in the wheel, bytes, mode)
        for p in sorted(package.rglob("*")):
            if p.is_dir() or "__pycache__" in p.parts or p.suffix == ".pyc":
                continue
            mode = 0o755 if os.access(p, os.X_OK) else 0o644
            files.append((NAME + "/" + p.relative_to(package).as_posix(), p.read_bytes(), mode))
        dist = _dist_info()
        files.append((dist + "/METADATA", _metadata().encode("utf-8"), 0o644))
        files.append((dist + "/WHEEL", _wheel_file().encode("utf-8"), 0o644))
        record = io.StringIO()
        for name, data, _ in files:
            record.write("%s,%s,%d\n" % (name, _record_hash(data), len(data)))
        record.write(dist + "/RECORD,,\n")
        Path(wheel_directory).mkdir(parents=True, exist_ok=True)
        out = Path(wheel_directory) / wheel_name
        tmp = out.with_suffix(".tmp")
        with zipfile.ZipFile(tmp, "w") as zf:
            for name, data, mode in files:
                _zip_write(zf, name, data, mode)
            _zip_write(zf, dist + "/RECORD", record.getvalue().encode("utf-8"))
        os.replace(tmp, out)
    print("terra_build: wrote " + str(out), flush=True)
    return wheel_name


def build_sdist(sdist_directory, config_settings=None):
    """The tracked files (git ls-files; without git: the tree less build*/ and caches) plus PKG-INFO."""
    version = _project()[0]
    base = "%s-%s" % (NAME, version)
    try:
        out = subprocess.run(["git", "ls-files", "-z"], cwd=ROOT, check=True, capture_output=True).stdout
        names = [n for n in out.decode("utf-8").split("\0") if n]
    except (OSError, subprocess.CalledProcessError):
        names = []
        for p in sorted(ROOT.rglob("*")):
            rel = p.relative_to(ROOT)
            if p.is_file() and not rel.parts[0].startswith(("build", ".git")) and "__pycache__" not in rel.parts:
                names.append(rel.as_posix())
    name = base + ".tar.gz"
    Path(sdist_directory).mkdir(parents=True, exist_ok=True)  # pip makes it; a direct call may not
    path = Path(sdist_directory) / name

    def clean(ti):
        ti.uid = ti.gid = 0
        ti.uname = ti.gname = ""
        ti.mtime = _EPOCH
        return ti

    with tarfile.open(path, "w:gz", format=tarfile.PAX_FORMAT) as tf:
        for n in names:
            if (ROOT / n).is_file():  # a deleted, not yet committed file is listed but absent
                tf.add(ROOT / n, arcname=base + "/" + n, recursive=False, filter=clean)
        info = clean(tarfile.TarInfo(base + "/PKG-INFO"))
        data = _metadata().encode("utf-8")
        info.size = len(data)
        info.mode = 0o644
        tf.addfile(info, io.BytesIO(data))
    return name
