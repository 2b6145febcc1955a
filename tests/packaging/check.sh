#!/usr/bin/env bash
# terra as a user installs it, checked against the release build BUILD_DIR (.ci/test runs this
# after the release ctest):
#   pip  a clean clone of this repository (its HEAD, without ../shared) installed into a fresh
#        venv (/usr/bin/python3 -m venv --system-site-packages; pip install --no-build-isolation);
#        from outside the tree the package's Model.default().solve equals BUILD_DIR/terra solve
#        --json key by key, and importlib.metadata's version is terra.__version__ (check_installed.py)
#   deb  cpack -G DEB in BUILD_DIR, the .deb installed (dpkg -i): /usr/bin/terra --version and a
#        plot, tests/consumer built against the installed /usr package and run on its models,
#        /usr/bin/python3's terra checked as above (and the C API's terra_version()); the package
#        is removed again (dpkg --purge, in a trap) and nothing of it may be left under /usr
# Any mismatch fails, with the log of the step that failed.
# usage: tests/packaging/check.sh BUILD_DIR [pip] [deb]   (both by default)
set -euo pipefail
build=$(cd "$1" && pwd)
shift
stages=("$@")
((${#stages[@]})) || stages=(pip deb)
here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/../.." && pwd)
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO=sudo
version=$("$build/terra" --version)
soname=""  # the C API's, libterra_c.so.N (N its TERRA_API_VERSION), where the build has it
[ -e "$build/bindings/libterra_c.so" ] && soname=$(objdump -p "$build/bindings/libterra_c.so" | awk '$1 == "SONAME" {print $2}')
tmp=$(mktemp -d "${TMPDIR:-/tmp}/terra-packaging.XXXXXX")
installed=0
leftovers=(/usr/bin/terra /usr/share/terra /usr/include/terra /usr/include/terra.h /usr/lib/cmake/terra
           /usr/lib/libterra_c.so /usr/lib/libterra_io.a /usr/lib/python3/dist-packages/terra)

cleanup() {
  local rc=$?
  if ((installed)); then
    # --purge: dpkg -r alone leaves the package's record (state rc) behind
    if ! $SUDO dpkg --purge terra > "$tmp/dpkg-r.log" 2>&1; then
      echo "packaging: FAILED: dpkg --purge terra" >&2
      cat "$tmp/dpkg-r.log" >&2
      rc=1
    fi
    for p in "${leftovers[@]}"; do
      if [ -e "$p" ]; then
        echo "packaging: FAILED: $p left behind by dpkg --purge terra" >&2
        rc=1
      fi
    done
    if dpkg-query -W terra > /dev/null 2>&1; then
      echo "packaging: FAILED: dpkg still lists terra" >&2
      rc=1
    fi
  fi
  rm -rf "$tmp"
  exit $rc
}
trap cleanup EXIT

# step NAME COMMAND...: run it with its output in a log, shown when it fails
step() {
  local name=$1 log
  shift
  log="$tmp/$(echo "$name" | tr -c 'A-Za-z0-9\n' '_').log"
  local t0=$SECONDS
  if ! "$@" > "$log" 2>&1; then
    echo "packaging: FAILED: $name: $*" >&2
    tail -n 60 "$log" >&2
    exit 1
  fi
  echo "packaging: ok: $name ($((SECONDS - t0)) s)"
}

check_pip() {
  local src="$tmp/x/terra" venv="$tmp/venv"
  if git -C "$repo" rev-parse --git-dir > /dev/null 2>&1; then
    step "clone" git clone -q --no-hardlinks "$repo" "$src"
    echo "packaging: pip: a clean clone of $(git -C "$src" rev-parse --short HEAD)" \
         "$( [ -z "$(git -C "$repo" status --porcelain --untracked-files=no)" ] || echo '(HEAD: uncommitted changes are not in it)')"
  else  # not a git checkout: the tree less its build directories
    mkdir -p "$src"
    tar -C "$repo" --exclude='./build*' --exclude='./tests/consumer/build*' -cf - . | tar -C "$src" -xf -
  fi
  step "venv" /usr/bin/python3 -m venv --system-site-packages "$venv"
  step "pip install --no-build-isolation" env -u PYTHONPATH "$venv/bin/pip" install --no-build-isolation "$src"
  # the README's line, from outside the tree, then every key against the CLI
  (cd "$tmp" && env -u PYTHONPATH "$venv/bin/python" -c \
     "import terra; print(terra.Model.default().solve(load=1000, slip=0.2))")
  local clib=()
  [ -n "$soname" ] && clib=(--c-lib "$build/bindings/$soname")
  step "pip: the installed package against $build/terra" \
       bash -c 'cd "$1" && shift && exec env -u PYTHONPATH "$@"' _ "$tmp" \
       "$venv/bin/python" "$here/check_installed.py" "$build/terra" --pip "${clib[@]}" --not-under "$src"
}

check_deb() {
  local deb
  if dpkg-query -W -f='${Status}' terra 2> /dev/null | grep -q "install ok installed"; then
    echo "packaging: FAILED: a package terra is installed already; not replacing it (dpkg -r terra first)" >&2
    exit 1
  fi
  for p in "${leftovers[@]}"; do
    if [ -e "$p" ]; then
      echo "packaging: FAILED: $p exists already; the .deb would install over it" >&2
      exit 1
    fi
  done
  deb="$build/terra_${version}_$(dpkg --print-architecture).deb"
  rm -f "$deb"
  step "cpack -G DEB" bash -c 'cd "$1" && cpack -G DEB' _ "$build"
  test -f "$deb"
  echo "packaging: $(basename "$deb"): Depends: $(dpkg-deb --field "$deb" Depends)"
  installed=1
  step "dpkg -i" $SUDO dpkg -i "$deb"
  test "$(/usr/bin/terra --version)" = "$version" || { echo "packaging: FAILED: /usr/bin/terra --version" >&2; exit 1; }
  echo "packaging: ok: /usr/bin/terra --version is $version"
  step "the installed CLI: a sweep with its plot" \
       bash -c 'cd "$1" && /usr/bin/terra sweep --out sweep.csv --plot sweep.png && test -s sweep.png' _ "$tmp"
  local consumer="$tmp/consumer" models=/usr/share/terra/models
  step "consumer: configure against /usr" cmake -S "$repo/tests/consumer" -B "$consumer" -G Ninja \
       -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=/usr
  local found
  found=$(sed -n 's/^terra_DIR:PATH=//p' "$consumer/CMakeCache.txt")
  case $found in
    /usr/lib/*) echo "packaging: ok: the consumer found terra in $found" ;;
    *) echo "packaging: FAILED: the consumer found terra in '$found', not the .deb's /usr/lib" >&2; exit 1 ;;
  esac
  step "consumer: build" cmake --build "$consumer"
  step "consumer: run" bash -c 'set -e; "$1/consumer" "$2"; "$1/c_consumer" "$2"
                                "$1/runtime_consumer" "$1/durable.txt"; "$1/components_consumer" "$2"' _ "$consumer" "$models"
  local clib=()
  [ -n "$soname" ] && clib=(--c-lib "$soname")  # found by the dynamic loader: the postinst's ldconfig
  step "deb: /usr/bin/python3's terra against /usr/bin/terra" \
       bash -c 'cd "$1" && shift && exec env -u PYTHONPATH "$@"' _ "$tmp" \
       /usr/bin/python3 "$here/check_installed.py" /usr/bin/terra "${clib[@]}" --not-under "$repo"
}

t0=$SECONDS
for s in "${stages[@]}"; do
  case $s in
    pip) check_pip ;;
    deb) check_deb ;;
    *) echo "usage: $0 BUILD_DIR [pip] [deb]" >&2; exit 2 ;;
  esac
done
echo "packaging: ${stages[*]}: passed ($((SECONDS - t0)) s)"
