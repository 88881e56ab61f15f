#!/usr/bin/env bash
# Throughput of segment and edt-build (issue 3) on the sample and a generated 256³ volume, on 1
# and 2 threads. Usage: bench/stages.sh BIN_DIR OUT_DIR     -> OUT_DIR/stages.csv
# CSV: stage,case,voxels,threads,seconds,mvoxels_per_s,grains
set -euo pipefail
BIN=$1
OUT=$2
ROOT=$(cd "$(dirname "$0")/.." && pwd)
work="$OUT/stages-work"
mkdir -p "$work"
csv="$OUT/stages.csv"
[ -f "$work/big/truth.h5" ] || "$BIN/synth-ct" -q --set 'synth_ct.size=[256,256,256]' --set synth_ct.grain_count=1600 -o "$work/big"
echo "stage,case,voxels,threads,seconds,mvoxels_per_s,grains" > "$csv"
now() { date +%s.%N; }
for case in sample big; do
  slices="$ROOT/data_samples/sand_ct/slices"; voxels=$((128 * 128 * 128))
  [ "$case" = big ] && { slices="$work/big/slices"; voxels=$((256 * 256 * 256)); }
  for t in 1 2; do
    t0=$(now)
    "$BIN/segment" -q --threads $t "$slices" --voxel-size 40e-6 -o "$work/${case}_labels.h5"
    t1=$(now)
    "$BIN/edt-build" -q --threads $t "$work/${case}_labels.h5" -o "$work/${case}_grains.h5"
    t2=$(now)
    grains=$(/usr/bin/python3 -c "import h5py,sys; print(len(h5py.File(sys.argv[1])['grains/id']))" "$work/${case}_grains.h5" 2>/dev/null || echo "")
    awk -v c=$case -v n=$voxels -v t=$t -v a=$t0 -v b=$t1 -v g="$grains" 'BEGIN{s=b-a; printf "segment,%s,%d,%d,%.3f,%.3f,%s\n", c, n, t, s, n/s/1e6, g}' >> "$csv"
    awk -v c=$case -v n=$voxels -v t=$t -v a=$t1 -v b=$t2 -v g="$grains" 'BEGIN{s=b-a; printf "edt-build,%s,%d,%d,%.3f,%.3f,%s\n", c, n, t, s, n/s/1e6, g}' >> "$csv"
  done
done
cat "$csv"
