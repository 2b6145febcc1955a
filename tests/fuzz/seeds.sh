#!/usr/bin/env bash
# The seed corpora of the fuzz targets, built into OUT/<target>/ (never into the repository):
# copies of models/, validation/ and tests/fuzz/corpus/<target>/, whole models made of one soil,
# wheel and contact file each, a small LAMMPS bed cut from validation/dem/bench/settled.data (when it
# is there), the DEM sweeps of validation/dem, and the run stores, checkpoints and bevameter runs
# that terra_fuzz_seeds and terra_fuzz_seeds_dem write.
#   bash tests/fuzz/seeds.sh OUT [SEED_WRITER...]
set -euo pipefail
out=${1:?usage: seeds.sh OUT [terra_fuzz_seeds terra_fuzz_seeds_dem]}
shift
root=$(cd "$(dirname "$0")/../.." && pwd)
targets=(model_toml diagnose_csv diagnose_batch rsm_runs calibrate_store sweep_csv bevameter_csv runtime_store dem_lammps dem_checkpoint dem_stl dem_point_store
         dem_bevameter_run dem_liggghts_monitor)

rm -rf "$out"
for t in "${targets[@]}"; do mkdir -p "$out/$t"; done

# copy TARGET FILE...: each under a name made of its path (models/soils/x.toml -> models_soils_x.toml)
copy() {
  local t=$1
  shift
  for f in "$@"; do
    [ -f "$f" ] || continue
    local rel=${f#"$root"/}
    cp "$f" "$out/$t/${rel//\//_}"
  done
}

for t in "${targets[@]}"; do copy "$t" "$root"/tests/fuzz/corpus/"$t"/*; done
copy model_toml $(find "$root/models" "$root/validation" -name '*.toml' | sort)
copy diagnose_csv $(find "$root/validation/diagnose" -name '*.csv' | sort)
copy rsm_runs $(find "$root/validation/calibrate" -name '*.csv' | sort)
copy sweep_csv $(find "$root/validation/dem" -name 'sweep.csv' | sort)

# Whole models: every soil with every wheel and contact rule (one TOML text, as parse_model reads it).
for s in "$root"/models/soils/*.toml; do
  for w in "$root"/models/wheels/*.toml; do
    for c in "$root"/models/contact/*.toml; do
      cat "$s" "$w" "$c" >"$out/model_toml/whole_$(basename "$s" .toml)_$(basename "$w" .toml)_$(basename "$c" .toml).toml"
    done
  done
done
cat "$root"/validation/diagnose/cmu_smooth_wheel_soil.toml "$root"/validation/diagnose/cmu_smooth_wheel_wheel.toml \
  >"$out/model_toml/whole_cmu_smooth_wheel.toml"

# 16 spheres of the benchmark bed with their velocities (the whole file is 4.7 MB: too big a seed).
bed="$root/validation/dem/bench/settled.data"
if [ -f "$bed" ]; then
  awk -v n=16 '
    /^Atoms/ { sec = "a"; print; next }
    /^Velocities/ { sec = "v"; print ""; print; next }
    /^[A-Z]/ { sec = "" }
    sec == "" && / atoms$/ { print n " atoms"; next }
    sec == "" { if (NR < 20) print; next }
    sec == "a" && NF == 0 { if (!header_blank++) print; next }
    sec == "a" && kept < n { print; ids[$1] = 1; kept++; next }
    sec == "v" && NF == 0 { if (!vblank++) print; next }
    sec == "v" && ($1 in ids) { print }
  ' "$bed" >"$out/dem_lammps/shared_settled_16.data"
fi

for writer in "$@"; do "$writer" "$out"; done
for t in "${targets[@]}"; do echo "$t: $(find "$out/$t" -type f | wc -l) seeds"; done
