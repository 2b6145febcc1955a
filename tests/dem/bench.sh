#!/usr/bin/env bash
# DEM speed, side by side, on the settled bed of validation/dem/bench (20,825 spheres, 2000 steps
# at 5 us, Hertz-Mindlin + constant-torque rolling friction, frictional floor, periodic x and y):
# terra (`terra dem bench`, 1 and 2 threads), LIGGGHTS (`rolling_friction cdt`, 1 and 2 MPI ranks)
# and LAMMPS (`pair granular`, in.bench, 1 and 2 ranks). Prints particle-steps per second (the
# median of --repeats runs, and the best) and the ratios terra / LIGGGHTS per core.
#
# usage: tests/dem/bench.sh [--terra BIN] [--steps N] [--repeats R] [--no-install] [--scaling]
#   --terra BIN    terra binary (default: build-dem/terra, then build/terra)
#   --no-install   do not apt-get install lammps / liggghts / openmpi-bin when they are missing
#   --scaling      also time terra on the bed tiled 1x1 .. 4x2 (20.8k .. 167k spheres)
# A code that is missing and cannot be installed is skipped, and the script says so. Each timed
# run first waits for an idle machine (TERRA_BENCH_QUIET_MAX seconds at most, default 180).
set -u
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
bench_dir=$root/validation/dem/bench
terra=""
steps=2000
repeats=3
install=1
scaling=0
while [ $# -gt 0 ]; do
  case "$1" in
    --terra) terra=$2; shift 2 ;;
    --steps) steps=$2; shift 2 ;;
    --repeats) repeats=$2; shift 2 ;;
    --no-install) install=0; shift ;;
    --scaling) scaling=1; shift ;;
    -h|--help) sed -n '2,14p' "$0"; exit 0 ;;
    *) echo "bench.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done
if [ -z "$terra" ]; then
  for t in "$root/build-dem/terra" "$root/build/terra"; do [ -x "$t" ] && terra=$t && break; done
fi
[ -f "$bench_dir/settled.data" ] || { echo "bench.sh: $bench_dir/settled.data not found" >&2; exit 2; }

work=$(mktemp -d "${TMPDIR:-/tmp}/terra_dem_bench.XXXXXX")
trap 'rm -rf "$work"' EXIT
# LIGGGHTS 3.8 does not take the '# sphere' style tag on the Atoms line.
sed 's/^Atoms # sphere/Atoms/' "$bench_dir/settled.data" > "$work/settled_liggghts.data"
cp "$bench_dir/settled.data" "$work/settled.data"
natoms=$(awk '$2 == "atoms" { print $1; exit }' "$work/settled.data")

export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_btl_vader_single_copy_mechanism=none
have() { command -v "$1" > /dev/null 2>&1; }
try_install() {  # try_install BINARY PACKAGE...
  have "$1" && return 0
  if [ "$install" = 1 ] && have apt-get && [ "$(id -u)" = 0 ]; then
    echo "# installing ${*:2} (apt-get) ..." >&2
    DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends "${@:2}" > "$work/apt.log" 2>&1 ||
      { apt-get update > /dev/null 2>&1 && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends "${@:2}" >> "$work/apt.log" 2>&1; }
  fi
  have "$1"
}
# Wait (up to $quiet_max s) until the machine is idle: the CPUs are shared, and a timing taken
# while another process computes says little (above all for 2 threads: a descheduled thread
# stalls every barrier). Runs that found no idle window are counted and reported.
quiet_max=${TERRA_BENCH_QUIET_MAX:-180}
busy_runs=0
idle_percent() {
  python3 -c '
import time
def snap():
    with open("/proc/stat") as f:
        v = [int(x) for x in f.readline().split()[1:]]
    return v[3] + v[4], sum(v)
a = snap(); time.sleep(1.0); b = snap()
print("%.0f" % (100.0 * (b[0] - a[0]) / max(1, b[1] - a[1])))'
}
wait_quiet() {
  local waited=0
  while [ "$(idle_percent)" -lt 90 ]; do
    waited=$((waited + 1))
    if [ "$waited" -ge "$quiet_max" ]; then busy_runs=$((busy_runs + 1)); return 0; fi
  done
}
median() { sort -g | awk '{ a[NR] = $1 } END { if (NR == 0) print ""; else if (NR % 2) print a[(NR + 1) / 2]; else print (a[NR / 2] + a[NR / 2 + 1]) / 2 }'; }
best() { sort -g | tail -1; }

declare -A med bst note
record() {  # record KEY "rate rate ..."
  local key=$1 rates=$2
  med[$key]=$(echo "$rates" | tr ' ' '\n' | grep -v '^$' | median)
  bst[$key]=$(echo "$rates" | tr ' ' '\n' | grep -v '^$' | best)
}

# --- terra ----------------------------------------------------------------------------------
if [ -n "$terra" ] && [ -x "$terra" ]; then
  for t in 1 2; do
    rates=""
    for r in $(seq "$repeats"); do
      wait_quiet
      out=$("$terra" dem bench --data "$work/settled.data" --steps "$steps" --threads "$t" --json) || { echo "terra failed: $out" >&2; break; }
      rates="$rates $(echo "$out" | python3 -c 'import json,sys; print(json.load(sys.stdin)["particle_steps_per_second"])')"
      cpp=$(echo "$out" | python3 -c 'import json,sys; print("%.2f" % json.load(sys.stdin)["contacts_per_particle"])')
    done
    record "terra$t" "$rates"
    echo "# terra, $t thread(s): $rates  (contacts/particle $cpp)" >&2
  done
else
  note[terra]="terra binary not found (build it: cmake --build build-dem)"
fi

loop_rate() {  # loop_rate LOGFILE -> particle-steps per second from "Loop time of T on P procs for S steps with N atoms"
  awk -v n="$natoms" '/^Loop time of/ { t = $4; s = $9 } END { if (t > 0) printf "%.6g\n", n * s / t }' "$1"
}

# --- LIGGGHTS -------------------------------------------------------------------------------
if try_install liggghts liggghts; then
  sed 's/read_data       settled.data/read_data settled_liggghts.data/' "$bench_dir/liggghts/in.bench" > "$work/in.liggghts"
  grep -q settled_liggghts.data "$work/in.liggghts" || sed -i 's/settled\.data/settled_liggghts.data/' "$work/in.liggghts"
  sed -i "s/^run .*/run             $steps/" "$work/in.liggghts"
  for np in 1 2; do
    rates=""
    for r in $(seq "$repeats"); do
      wait_quiet
      if [ "$np" = 1 ]; then
        (cd "$work" && liggghts -in in.liggghts -var rf cdt -log none > lig.log 2>&1)
      elif have mpirun || try_install mpirun openmpi-bin; then
        (cd "$work" && mpirun -np 2 liggghts -in in.liggghts -var rf cdt -log none > lig.log 2>&1)
      else
        note[liggghts2]="mpirun missing: no 2-rank run"; break
      fi
      rate=$(loop_rate "$work/lig.log")
      [ -n "$rate" ] || { note[liggghts$np]="LIGGGHTS failed: $(tail -2 "$work/lig.log" | tr '\n' ' ')"; break; }
      rates="$rates $rate"
    done
    record "liggghts$np" "$rates"
    echo "# LIGGGHTS, $np rank(s): $rates" >&2
  done
else
  note[liggghts]="LIGGGHTS not installed and could not be installed: skipped (the README gives the figures measured here)"
fi

# --- LAMMPS ---------------------------------------------------------------------------------
if try_install lmp lammps; then
  # in.bench reads settled.restart (made by in.settle in minutes); read the data file instead
  # (contact history starts empty, as in LIGGGHTS and terra).
  sed -e 's/^read_restart.*/boundary        p p f\nnewton          off\nread_data       settled.data/' -e '/^newton/d' \
    -e "s/^run .*/run             $steps/" \
    "$bench_dir/lammps/in.bench" > "$work/in.lammps"
  for np in 1 2; do
    rates=""
    for r in $(seq "$repeats"); do
      wait_quiet
      if [ "$np" = 1 ]; then
        (cd "$work" && lmp -in in.lammps -log none > lmp.log 2>&1)
      elif have mpirun || try_install mpirun openmpi-bin; then
        (cd "$work" && mpirun -np 2 lmp -in in.lammps -log none > lmp.log 2>&1)
      else
        note[lammps2]="mpirun missing: no 2-rank run"; break
      fi
      rate=$(loop_rate "$work/lmp.log")
      [ -n "$rate" ] || { note[lammps$np]="LAMMPS failed: $(tail -2 "$work/lmp.log" | tr '\n' ' ')"; break; }
      rates="$rates $rate"
    done
    record "lammps$np" "$rates"
    echo "# LAMMPS, $np rank(s): $rates" >&2
  done
else
  note[lammps]="LAMMPS not installed and could not be installed: skipped (the README gives the figures measured here)"
fi

# --- report ---------------------------------------------------------------------------------
fmt() { [ -n "${1:-}" ] && printf "%.3g" "$1" || printf "-"; }
ratio() { [ -n "${1:-}" ] && [ -n "${2:-}" ] && python3 -c "print('%.2f' % ($1 / $2))" || printf "-"; }
echo
echo "DEM bench: $natoms spheres, $steps steps at 5 us; particle-steps/s, median of $repeats (best)"
printf "%-44s %-22s %-22s\n" "code" "1 core" "2 cores"
printf "%-44s %-22s %-22s\n" "terra dem bench (threads)" "$(fmt "${med[terra1]:-}") ($(fmt "${bst[terra1]:-}"))" "$(fmt "${med[terra2]:-}") ($(fmt "${bst[terra2]:-}"))"
printf "%-44s %-22s %-22s\n" "LIGGGHTS 3.8 rolling_friction cdt (ranks)" "$(fmt "${med[liggghts1]:-}") ($(fmt "${bst[liggghts1]:-}"))" "$(fmt "${med[liggghts2]:-}") ($(fmt "${bst[liggghts2]:-}"))"
printf "%-44s %-22s %-22s\n" "LAMMPS pair granular, sds rolling (ranks)" "$(fmt "${med[lammps1]:-}") ($(fmt "${bst[lammps1]:-}"))" "$(fmt "${med[lammps2]:-}") ($(fmt "${bst[lammps2]:-}"))"
echo
echo "terra / LIGGGHTS per core: 1 core $(ratio "${med[terra1]:-}" "${med[liggghts1]:-}"), 2 cores $(ratio "${med[terra2]:-}" "${med[liggghts2]:-}")   (goal >= 2.0 on 1 core, issue 34)"
echo "terra / LAMMPS per core:   1 core $(ratio "${med[terra1]:-}" "${med[lammps1]:-}"), 2 cores $(ratio "${med[terra2]:-}" "${med[lammps2]:-}")"
echo "terra 2 threads / 1 thread: $(ratio "${med[terra2]:-}" "${med[terra1]:-}")   (goal >= 1.9)"
for k in "${!note[@]}"; do echo "note: ${note[$k]}"; done
[ "$busy_runs" -gt 0 ] && echo "note: $busy_runs run(s) found no idle window within ${quiet_max} s: their figures are low"

if [ "$scaling" = 1 ] && [ -n "$terra" ] && [ -x "$terra" ]; then
  echo
  echo "terra cost per particle-step against size (1 thread, best of $repeats):"
  printf "%-10s %-10s %-10s %-14s\n" "tiles" "spheres" "steps" "ns/particle-step"
  for rep in 1,1 2,1 2,2 4,2; do
    s=$(( steps * 2 / $(echo $rep | tr ',' '*') )); [ "$s" -lt 100 ] && s=100
    rates=""
    for r in $(seq "$repeats"); do
      wait_quiet
      out=$("$terra" dem bench --data "$work/settled.data" --steps "$s" --threads 1 --replicate "$rep" --json)
      rates="$rates $(echo "$out" | python3 -c 'import json,sys; print(json.load(sys.stdin)["particle_steps_per_second"])')"
      n=$(echo "$out" | python3 -c 'import json,sys; print(json.load(sys.stdin)["particles"])')
    done
    b=$(echo "$rates" | tr ' ' '\n' | grep -v '^$' | best)
    printf "%-10s %-10s %-10s %-14.4g\n" "$rep" "$n" "$s" "$(python3 -c "print(1e9 / $b)")"
  done
fi
