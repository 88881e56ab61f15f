#!/usr/bin/env bash
# edt-build against the script a user would otherwise write (issue 17), per sample-sized grain:
# data_samples/sand_ct/truth.h5 (200 grains, ~22 voxels across), one thread each.
# Usage: bench/edt_build_vs_scipy.sh BIN_DIR OUT_DIR       -> OUT_DIR/edt_build_vs_scipy.csv
# CSV: tool,grains,threads,ms_per_grain,what
#   scipy_edt_gaussian: bench/scipy_grain_levelset.py (crop, two exact EDTs, signed distance,
#     Gaussian σ 1 voxel; best of 3 passes), when python3-scipy and python3-h5py are installed;
#   edt-build: `edt-build --threads 1` at the defaults, ms per grain from its "built in S s" line
#     (building only: reading labels.h5 and writing grains.h5/.vdb excluded);
#   edt-build_process: the same run's whole-process wall time per grain.
# edt-build does per grain the exact signed EDT, smoothing, re-distancing, mass properties, the
# principal frame and body grid, surface nodes and morphology; the SciPy script only the first two.
# REPEAT (3): edt-build runs; the row is the fastest.
set -euo pipefail
BIN=$1
OUT=$2
ROOT=$(cd "$(dirname "$0")/.." && pwd)
LABELS=${LABELS:-$ROOT/data_samples/sand_ct/truth.h5}
REPEAT=${REPEAT:-3}
work="$OUT/vs-scipy-work"
mkdir -p "$work"
csv="$OUT/edt_build_vs_scipy.csv"
part="$csv.part"
echo "tool,grains,threads,ms_per_grain,what" > "$part"
if /usr/bin/python3 -c 'import scipy, h5py' 2>/dev/null; then
  /usr/bin/python3 "$ROOT/bench/scipy_grain_levelset.py" "$LABELS" 10 3 >> "$part"
else
  echo "edt_build_vs_scipy: python3-scipy/h5py not installed; SciPy row skipped" >&2
fi
now() { date +%s.%N; }
best_build="" best_wall="" grains=""
for r in $(seq 1 "$REPEAT"); do
  log="$work/edt_build_$r.log"
  t0=$(now)
  "$BIN/edt-build" --threads 1 "$LABELS" -o "$work/grains.h5" 2> "$log"
  t1=$(now)
  built=$(grep -E 'built in [0-9.e+-]+ s: ' "$log" | tail -1)
  s=$(sed -E 's/.*built in ([0-9.e+-]+) s: .*/\1/' <<< "$built")
  grains=$(grep -E ' grains, [0-9]+ surface nodes, ' "$log" | tail -1 | sed -E 's/.*: ([0-9]+) grains, [0-9]+ surface nodes.*/\1/')
  wall=$(awk -v a="$t0" -v b="$t1" 'BEGIN{printf "%.4f", b-a}')
  best_build=$(awk -v a="$best_build" -v b="$s" 'BEGIN{print (a=="" || b<a) ? b : a}')
  best_wall=$(awk -v a="$best_wall" -v b="$wall" 'BEGIN{print (a=="" || b<a) ? b : a}')
done
awk -v g="$grains" -v s="$best_build" -v n="$REPEAT" 'BEGIN{printf "edt-build,%d,1,%.3f,build only (\"built in\" line; EDT + smoothing + re-distancing + mass properties + body grid + nodes + morphology; best of %d runs)\n", g, 1000*s/g, n}' >> "$part"
awk -v g="$grains" -v s="$best_wall" -v n="$REPEAT" 'BEGIN{printf "edt-build_process,%d,1,%.3f,whole process wall time (reading labels.h5 and writing grains.h5 + .vdb + sizes CSV/PNG included; best of %d runs)\n", g, 1000*s/g, n}' >> "$part"
mv "$part" "$csv"
cat "$csv"
