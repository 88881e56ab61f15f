#!/usr/bin/env bash
# Segmentation quality on the real-like 300³ scan (issue 17): idem's `segment` at its defaults and,
# when python3-skimage is installed, a standard h-maxima marker watershed in scikit-image
# (bench/skimage_segment.py) at each h of H_LIST (voxels), both matched against the truth by
# bench/segment_quality.py (needs python3-h5py and python3-numpy; without them nothing is written).
# Usage: bench/segment_quality.sh BIN_DIR OUT_DIR          -> OUT_DIR/segment_quality.csv
# The scan is made (or reused) in OUT_DIR/real-work/scan, as by real_scan.sh.
# CSV: tool,true_grains,labels,matched_iou08,fraction,fraction_large,fraction_small,seconds,
#      true_large,true_small,over_segmented,under_segmented,mean_iou,under_segmented_large
#      (segment_quality.py's header)
# seconds: idem `segment --threads THREADS` (1) whole-process wall time (reading the slices and
# writing labels.h5 included); skimage: from the slices read to the labels ready (the script's
# own clock: imports and writing excluded, reading included). SMALL (300): the voxel count below
# which a true grain counts as small.
set -euo pipefail
BIN=$1
OUT=$2
ROOT=$(cd "$(dirname "$0")/.." && pwd)
CONFIG=${CONFIG:-$ROOT/configs/synth_real.yaml}
H_LIST=${H_LIST:-"0.5 1 2"}
THREADS=${THREADS:-1}
SMALL=${SMALL:-300}
work="$OUT/real-work"
mkdir -p "$work"
if ! /usr/bin/python3 -c 'import h5py, numpy' 2>/dev/null; then
  echo "segment_quality: python3-h5py/numpy not installed; segment_quality.csv not written" >&2
  exit 0
fi
[ -f "$work/scan/truth.h5" ] || "$BIN/synth-ct" -q -c "$CONFIG" -o "$work/scan"
voxel=$(awk '/^[[:space:]]*voxel_size:/ {print $2; exit}' "$CONFIG")
csv="$OUT/segment_quality.csv"
part="$csv.part"
q="/usr/bin/python3 $ROOT/bench/segment_quality.py"
echo "tool,true_grains,labels,matched_iou08,fraction,fraction_large,fraction_small,seconds,true_large,true_small,over_segmented,under_segmented,mean_iou,under_segmented_large" > "$part"
t0=$(date +%s.%N)
"$BIN/segment" -q --threads "$THREADS" "$work/scan/slices" --voxel-size "$voxel" -o "$work/quality_idem_labels.h5"
t1=$(date +%s.%N)
$q "$work/scan/truth.h5" "$work/quality_idem_labels.h5" "idem_segment_t$THREADS" "$(awk -v a="$t0" -v b="$t1" 'BEGIN{print b-a}')" "$SMALL" >> "$part"
if /usr/bin/python3 -c 'import skimage, scipy, tifffile' 2>/dev/null; then
  for h in $H_LIST; do
    s=$(/usr/bin/python3 "$ROOT/bench/skimage_segment.py" "$work/scan/slices" "$work/quality_skimage_h$h.h5" "$h")
    $q "$work/scan/truth.h5" "$work/quality_skimage_h$h.h5" "skimage_hmax_h$h" "$s" "$SMALL" >> "$part"
  done
else
  echo "segment_quality: python3-skimage not installed; the scikit-image rows are skipped" >&2
fi
mv "$part" "$csv"
cat "$csv"
