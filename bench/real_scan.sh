#!/usr/bin/env bash
# A real-like 300³ micro-CT scan end to end (issue 17): synth-ct makes it from
# configs/synth_real.yaml (cached in OUT_DIR/real-work), then `segment` on its slices and
# `edt-build` on the segmented labels at the defaults, on 2 threads (the issue's goal: the whole
# scan through edt-build in at most 60 s on a 2-core machine) and on 1 thread.
# Usage: bench/real_scan.sh BIN_DIR OUT_DIR         -> OUT_DIR/real_scan.csv
# Variables: THREADS_LIST (default "2 1", the order the rows are run in); VPD_LIST (default
# "24 32 48"): edt-build again on 2 threads (the first of THREADS_LIST) with
# --set edt_build.max_voxels_per_diameter=V for each V, the whole-scan time behind that default
# (edt_resolution.csv has the errors); FRESH=1 remakes the scan.
# CSV: stage,threads,wall_s,labels,grains,skipped,failed,resampled,grains_per_s,max_vpd
#   wall_s: the whole process (reading and writing included); labels: labels in labels.h5
#   (segment's) or in its input (edt-build's); grains, skipped, failed, resampled: edt-build's
#   summary line; grains_per_s: its "built in S s: G grains/s" (building only, no I/O); segment
#   rows leave the edt-build columns empty; max_vpd: edt_build.max_voxels_per_diameter, `default`
#   for the rows at the configuration's default.
set -euo pipefail
BIN=$1
OUT=$2
ROOT=$(cd "$(dirname "$0")/.." && pwd)
CONFIG=${CONFIG:-$ROOT/configs/synth_real.yaml}
THREADS_LIST=${THREADS_LIST:-"2 1"}
VPD_LIST=${VPD_LIST-"24 32 48"}
work="$OUT/real-work"
mkdir -p "$work"
csv="$OUT/real_scan.csv"
part="$csv.part"
[ "${FRESH:-0}" = 1 ] && rm -rf "$work/scan"
if [ ! -f "$work/scan/truth.h5" ]; then
  "$BIN/synth-ct" -q -c "$CONFIG" -o "$work/scan"
fi
voxel=$(awk '/^[[:space:]]*voxel_size:/ {print $2; exit}' "$CONFIG")
now() { date +%s.%N; }
count_labels() {  # labels listed in a labels.h5 (/grains/id), or empty without h5py
  /usr/bin/python3 -c "import h5py,sys; print(len(h5py.File(sys.argv[1],'r')['grains/id']))" "$1" 2>/dev/null || echo ""
}
echo "stage,threads,wall_s,labels,grains,skipped,failed,resampled,grains_per_s,max_vpd" > "$part"
edt_build_row() {  # threads labels.h5 tag labels-count [--set ...]
  local t=$1 labels=$2 tag=$3 nl=$4
  shift 4
  local log="$work/edt_build_t${t}_$tag.log"
  local t0 t1 summary built grains skipped failed resampled gps
  t0=$(now)
  "$BIN/edt-build" --threads "$t" "$labels" "$@" -o "$work/grains_t${t}_$tag.h5" 2> "$log"
  t1=$(now)
  # "wrote ...: N grains, K surface nodes, M skipped (a by the size rules, b on the border, c failed
  # to build; ...); R resampled; ..." and "built in S s: G grains/s, ..."
  summary=$(grep -E ' grains, [0-9]+ surface nodes, ' "$log" | tail -1)
  built=$(grep -E 'built in [0-9.e+-]+ s: ' "$log" | tail -1)
  grains=$(sed -E 's/.*: ([0-9]+) grains, [0-9]+ surface nodes.*/\1/' <<< "$summary")
  skipped=$(sed -E 's/.* ([0-9]+) skipped \(.*/\1/' <<< "$summary")
  failed=$(sed -E 's/.* ([0-9]+) failed to build.*/\1/' <<< "$summary")
  resampled=$(sed -E 's/.*; ([0-9]+) resampled.*/\1/' <<< "$summary")
  gps=$(sed -E 's/.*built in [0-9.e+-]+ s: ([0-9.e+-]+) grains\/s.*/\1/' <<< "$built")
  awk -v t="$t" -v a="$t0" -v b="$t1" -v n="$nl" -v g="$grains" -v s="$skipped" -v f="$failed" -v r="$resampled" -v p="$gps" -v v="$tag" \
    'BEGIN{printf "edt-build,%d,%.3f,%s,%s,%s,%s,%s,%.4g,%s\n", t, b-a, n, g, s, f, r, p, v}' >> "$part"
  grep -E 'skipped|resampled|built in|warn' "$log" | sed "s/^/edt-build --threads $t ($tag): /" >&2 || true
}
first=""
for t in $THREADS_LIST; do
  labels="$work/labels_t$t.h5"
  t0=$(now)
  "$BIN/segment" -q --threads "$t" "$work/scan/slices" --voxel-size "$voxel" -o "$labels"
  t1=$(now)
  nl=$(count_labels "$labels")
  awk -v t="$t" -v a="$t0" -v b="$t1" -v n="$nl" 'BEGIN{printf "segment,%d,%.3f,%s,,,,,,\n", t, b-a, n}' >> "$part"
  edt_build_row "$t" "$labels" default "$nl"
  [ -n "$first" ] || first=$t
done
for v in $VPD_LIST; do
  labels="$work/labels_t$first.h5"
  edt_build_row "$first" "$labels" "$v" "$(count_labels "$labels")" --set "edt_build.max_voxels_per_diameter=$v"
done
mv "$part" "$csv"
cat "$csv"
