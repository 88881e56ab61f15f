#!/usr/bin/python3
"""The per-grain level set as a user would script it with SciPy (issue 17's peer for edt-build):
for every grain of a labels.h5 (idem/labels), crop its bounding box with a pad of PAD voxels,
exact EDT inside and outside (scipy.ndimage.distance_transform_edt), the signed distance
phi = d_out - d_in shifted by half a voxel (negative inside, zero level half a voxel beyond the
inside voxel centres, as idem's), and a Gaussian of sigma 1 voxel (scipy.ndimage.gaussian_filter,
truncate 4). One thread (SciPy's ndimage is single-threaded; BLAS threads pinned to 1).

Only that: no re-distancing, mass properties, principal frame, nodes or morphology, which
edt-build also does per grain.

Usage: scipy_grain_levelset.py LABELS.h5 [PAD] [REPEAT]
Prints one CSV row: tool,grains,threads,ms_per_grain,what  (ms_per_grain: the best of REPEAT
passes over all grains, divided by the grains; reading the file and finding the bounding boxes
excluded). Runs only where python3-scipy and python3-h5py are installed; it is a peer, not part
of idem."""
import os

for v in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[v] = "1"

import sys
import time

import h5py
import numpy as np
from scipy import ndimage

path = sys.argv[1]
pad = int(sys.argv[2]) if len(sys.argv) > 2 else 10
repeat = int(sys.argv[3]) if len(sys.argv) > 3 else 3
with h5py.File(path, "r") as f:
    labels = f["labels"][...]
    ids = [int(i) for i in f["grains/id"][...]]
boxes = ndimage.find_objects(labels)  # index label-1


def one_pass():
    n = 0
    checksum = 0.0
    for gid in ids:
        sl = boxes[gid - 1] if gid - 1 < len(boxes) else None
        if sl is None:
            continue
        lo = [max(s.start - pad, 0) for s in sl]
        hi = [min(s.stop + pad, labels.shape[a]) for a, s in enumerate(sl)]
        sub = labels[lo[0]:hi[0], lo[1]:hi[1], lo[2]:hi[2]] == gid
        # pad where the crop met the volume's border
        padw = [(pad - (s.start - l), pad - (h - s.stop)) for s, l, h in zip(sl, lo, hi)]
        mask = np.pad(sub, padw)
        d_out = ndimage.distance_transform_edt(~mask)
        d_in = ndimage.distance_transform_edt(mask)
        phi = np.where(mask, 0.5 - d_in, d_out - 0.5)
        phi = ndimage.gaussian_filter(phi, sigma=1.0, truncate=4.0)
        checksum += float(phi.min())
        n += 1
    return n, checksum


times = []
n = 0
for _ in range(repeat):
    t0 = time.perf_counter()
    n, _ = one_pass()
    times.append(time.perf_counter() - t0)
best = min(times)
print(f"scipy_edt_gaussian,{n},1,{1000 * best / n:.3f},crop pad {pad} + 2 exact EDTs + signed distance + Gaussian sigma 1 "
      f"(best of {repeat} passes)")
