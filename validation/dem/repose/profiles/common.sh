# Sourced by the run.sh scripts one folder down: `terra` (their first argument, or the build's)
# and run OUT.json OPTIONS... (one `terra dem repose --fill-settled --json --no-plot` call, on the
# steel floor unless OPTIONS name --floor or --coarse, whose floor is steel anyway; a
# finished OUT.json is kept, a new one written whole or not at all). The caller cds to its folder.
terra="${1:-$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/../../../../build/terra}"
run() {
  local out="$1"; shift
  [ -s "$out" ] && return 0
  local floor=(--floor steel)  # the floor of these studies, unless the caller names one
  case " $* " in *" --floor "*|*" --coarse "*) floor=() ;; esac
  nice -n 8 "$terra" dem repose --fill-settled --json --no-plot "${floor[@]}" "$@" > "$out.tmp"
  mv "$out.tmp" "$out"
}
