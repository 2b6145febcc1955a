# Sourced by the run.sh scripts one folder down: `terra` (their first argument, or the build's)
# and run OUT.json OPTIONS... (one `terra dem repose --fill-settled --json --no-plot` call; a
# finished OUT.json is kept, a new one written whole or not at all). The caller cds to its folder.
terra="${1:-$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/../../../../build/terra}"
run() {
  local out="$1"; shift
  [ -s "$out" ] && return 0
  nice -n 8 "$terra" dem repose --fill-settled --json --no-plot "$@" > "$out.tmp"
  mv "$out.tmp" "$out"
}
