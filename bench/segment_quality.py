#!/usr/bin/python3
"""Segmentation quality against the truth (issue 17): the same matching for idem's `segment` and
its peers. For each true grain A (a label of TRUTH.h5 /labels), the segmented label B with the
largest overlap; IoU = |A∩B| / |A∪B|; A is found when IoU >= 0.8.

Usage: segment_quality.py TRUTH.h5 LABELS.h5 TOOL SECONDS [SMALL_VOXELS]
LABELS.h5: any file with /labels ([z][y][x], 0 = background) of TRUTH's shape (idem's labels.h5,
skimage_segment.py's output). Prints one CSV row:
  tool,true_grains,labels,matched_iou08,fraction,fraction_large,fraction_small,seconds,
  true_large,true_small,over_segmented,under_segmented,mean_iou,under_segmented_large
fraction_large / fraction_small: the fraction found among the true grains of at least / fewer
than SMALL_VOXELS (300) voxels; over_segmented: true grains that hold the majority (> 50 %) of
the voxels of two or more segmented labels (split grains); under_segmented: segmented labels
that hold the majority of the voxels of two or more true grains (merged grains; a grain swallowing a dust fragment
counts); under_segmented_large: the same counting only true grains of at least SMALL_VOXELS;
mean_iou: the mean best IoU over the true grains (0 for a grain no label touches)."""
import sys

import h5py
import numpy as np

truth_path, labels_path, tool, seconds = sys.argv[1:5]
small = int(sys.argv[5]) if len(sys.argv) > 5 else 300
with h5py.File(truth_path, "r") as f:
    truth = f["labels"][...].astype(np.int64).ravel()
with h5py.File(labels_path, "r") as f:
    seg = f["labels"][...].astype(np.int64).ravel()
if truth.shape != seg.shape:
    sys.exit(f"segment_quality: {labels_path} has {seg.size} voxels, {truth_path} {truth.size}")

t_ids, t_size = np.unique(truth[truth > 0], return_counts=True)
s_ids, s_size = np.unique(seg[seg > 0], return_counts=True)
both = (truth > 0) & (seg > 0)
pair = truth[both] * (int(seg.max()) + 1) + seg[both]
p_ids, p_count = np.unique(pair, return_counts=True)
p_t = p_ids // (int(seg.max()) + 1)
p_s = p_ids % (int(seg.max()) + 1)
t_index = {int(t): i for i, t in enumerate(t_ids)}
s_index = {int(s): i for i, s in enumerate(s_ids)}
ti = np.array([t_index[int(t)] for t in p_t], dtype=np.int64)
si = np.array([s_index[int(s)] for s in p_s], dtype=np.int64)
iou = p_count / (t_size[ti] + s_size[si] - p_count)

best = np.zeros(len(t_ids))
np.maximum.at(best, ti, iou)
found = best >= 0.8
large = t_size >= small

# Split grains: a true grain holding the majority of two or more labels.
major_of_label = p_count > 0.5 * s_size[si]
split = np.bincount(ti[major_of_label], minlength=len(t_ids))
# Merged grains: a label holding the majority of two or more true grains.
major_of_truth = p_count > 0.5 * t_size[ti]
merged = np.bincount(si[major_of_truth], minlength=len(s_ids))
merged_large = np.bincount(si[major_of_truth & large[ti]], minlength=len(s_ids))


def frac(m):
    return f"{m.mean():.4f}" if m.size else ""


print(f"{tool},{len(t_ids)},{len(s_ids)},{int(found.sum())},{frac(found)},{frac(found[large])},{frac(found[~large])},"
      f"{float(seconds):.3f},{int(large.sum())},{int((~large).sum())},{int((split >= 2).sum())},"
      f"{int((merged >= 2).sum())},{best.mean():.4f},{int((merged_large >= 2).sum())}")
