#!/usr/bin/env bash
# Build the libFuzzer targets with clang (ASan + UBSan) in their own build directory and fuzz each
# reader for a while; any finding (crash, sanitizer report, hang, leak, out-of-memory, a broken
# contract of fuzz_common.hpp) fails the run and leaves its input in BUILD/findings/<target>/.
#   bash tests/fuzz/run.sh [--seconds S | --fixed] [--jobs J] [--build DIR] [TARGET...]
# Defaults: 60 s per target, one target per core at a time, build-fuzz, every target but those
# with known findings in tests/fuzz/pending/ (see there).
# --fixed (what CI runs): a reproducible run instead of a timed one: libFuzzer seed 1, a fixed
# number of inputs per target (about a minute each here, fixed_runs below), from a fresh corpus of
# the seeds and regressions only, so the same commit fuzzes the same inputs on every machine (a
# slower machine stops at 180 s per target, on a prefix of the same sequence).
# TERRA_FUZZ_CXX picks the compiler (default clang++-14, else clang++).
set -euo pipefail

# (all in one function: bash has read the whole script before it runs, so editing it mid-run is safe)
main() {
cd "$(dirname "$0")/../.."
root=$PWD
seconds=60
fixed=0
# inputs per target in a --fixed run: about 60 s each on the 2-core machine here (the last four
# about 20-30 s)
declare -A fixed_runs=([model_toml]=500000 [diagnose_csv]=600000 [rsm_runs]=300000 [calibrate_store]=500000
                       [dem_lammps]=150000 [dem_checkpoint]=150000 [dem_stl]=800000
                       [diagnose_batch]=80000 [sweep_csv]=80000 [bevameter_csv]=80000 [runtime_store]=200000 [dem_point_store]=40000 [dem_bevameter_run]=10000
                       [dem_liggghts_monitor]=80000)
jobs=$(nproc)
build=build-fuzz
targets=()
while (($#)); do
  case $1 in
    --seconds) seconds=$2; shift 2 ;;
    --fixed) fixed=1; shift ;;
    --jobs) jobs=$2; shift 2 ;;
    --build) build=$2; shift 2 ;;
    -h|--help) sed -n 2,8p "$0"; exit 0 ;;
    *) targets+=("$1"); shift ;;
  esac
done
if ((${#targets[@]} == 0)); then
  # every target, except one whose known findings still wait for a fix in a file this project's
  # fuzzing does not own (tests/fuzz/pending/TARGET/; named explicitly, it is fuzzed all the same)
  for t in model_toml diagnose_csv diagnose_batch rsm_runs calibrate_store sweep_csv bevameter_csv runtime_store dem_lammps dem_checkpoint dem_stl dem_point_store \
           dem_bevameter_run dem_liggghts_monitor; do
    if compgen -G "tests/fuzz/pending/$t/*" >/dev/null; then
      echo "$t: skipped: $(ls tests/fuzz/pending/$t | wc -l) known findings wait for their fix (tests/fuzz/pending/README.md)"
    else
      targets+=("$t")
    fi
  done
fi

cxx=${TERRA_FUZZ_CXX:-$(command -v clang++-14 || command -v clang++ || true)}
if [ -z "$cxx" ]; then
  echo "run.sh: no clang++ (install clang-14 libclang-rt-14-dev)" >&2
  exit 1
fi

start=$(date +%s)
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER="$cxx" \
  -DTERRA_FUZZ=ON -DTERRA_BUILD_TESTS=OFF -DTERRA_BUILD_CLI=OFF -DTERRA_BUILD_BENCH=OFF -DTERRA_BUILD_C=OFF \
  -DTERRA_BUILD_PYTHON=OFF -DCMAKE_DISABLE_FIND_PACKAGE_OpenMP=ON >/dev/null  # the harnesses run one thread
build_targets=(terra_fuzz_seeds)
seed_writers=("$build/tests/fuzz/terra_fuzz_seeds")
for t in "${targets[@]}"; do build_targets+=("terra_fuzz_$t"); done
if [[ " ${targets[*]} " == *" dem_checkpoint "* || " ${targets[*]} " == *" dem_bevameter_run "* ]]; then  # their seeds need the DEM library
  build_targets+=(terra_fuzz_seeds_dem)
  seed_writers+=("$build/tests/fuzz/terra_fuzz_seeds_dem")
fi
cmake --build "$build" -j "$jobs" --target "${build_targets[@]}"
echo "fuzz build: $(($(date +%s) - start)) s"

corpus=$build/corpus
if ((fixed)); then
  corpus=$build/corpus-fixed  # fresh each time: what is fuzzed depends on the commit alone
  rm -rf "$corpus"
  seconds=180
fi
findings=$build/findings
bash tests/fuzz/seeds.sh "$corpus" "${seed_writers[@]}" >/dev/null
mkdir -p "$build/logs"

export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1:allocator_may_return_null=1
export LSAN_OPTIONS=suppressions=$root/tests/lsan.supp:print_suppressions=0
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1

# fuzz TARGET: the corpus grows in BUILD/corpus/TARGET; regressions are read, never written
fuzz() {
  local t=$1 log=$build/logs/$t.log
  local dict=()
  [ -f "tests/fuzz/$t.dict" ] && dict=(-dict="tests/fuzz/$t.dict")
  mkdir -p "$findings/$t"
  local budget=(-max_total_time="$seconds")
  ((fixed)) && budget+=(-seed=1 -runs="${fixed_runs[$t]}")
  if "$build/tests/fuzz/terra_fuzz_$t" "${budget[@]}" -timeout=10 -rss_limit_mb=2048 -max_len=16384 "${dict[@]}" \
       -print_final_stats=1 -artifact_prefix="$findings/$t/" "$corpus/$t" "tests/fuzz/regressions/$t" >"$log" 2>&1; then
    if ((fixed)); then
      echo "$t: no finding in $(sed -n 's/^stat::number_of_executed_units: *//p' "$log") inputs (seed 1, ${fixed_runs[$t]} asked, $(sed -n 's/^Done [0-9]* runs in \([0-9]*\) second.*/\1/p' "$log") s)"
    else
      echo "$t: no finding in $seconds s, $(sed -n 's/^stat::number_of_executed_units: *//p' "$log") inputs run"
    fi
    echo ok >"$build/logs/$t.status"
  else
    echo "$t: FINDING (log $log, input in $findings/$t/)"
    grep -v '^#\|^INFO\|^  *\(NEW\|REDUCE\|pulse\)' "$log" | tail -n 40
    echo failed >"$build/logs/$t.status"
  fi
}

rm -f "$build"/logs/*.status
for t in "${targets[@]}"; do
  while (($(jobs -rp | wc -l) >= jobs)); do wait -n || true; done
  fuzz "$t" &
done
wait
echo "fuzzing: $(($(date +%s) - start)) s in all"
for t in "${targets[@]}"; do
  [ "$(cat "$build/logs/$t.status" 2>/dev/null)" = ok ] || exit 1
done
}
main "$@"
