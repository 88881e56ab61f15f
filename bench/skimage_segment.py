#!/usr/bin/python3
"""A standard h-maxima marker watershed in scikit-image, the peer of idem's `segment` (issue 17):
Otsu threshold (skimage.filters.threshold_otsu), hole filling (scipy.ndimage.binary_fill_holes),
exact EDT of the solid, h-maxima markers of the EDT (skimage.morphology.h_maxima, h in voxels,
labelled 26-connected), skimage.segmentation.watershed on -EDT masked by the solid (26-connected).
No denoising and no merging of fragments: the textbook pipeline.

Usage: skimage_segment.py SLICES_DIR OUT.h5 [H]
Reads the TIFF slices in natural name order, writes OUT.h5 with /labels (uint32, [z][y][x]) and
prints `seconds` (slices read to labels ready, imports and writing excluded) on stdout.
Runs only where python3-skimage (and python3-scipy, python3-h5py, python3-tifffile) are
installed; it is a peer, not part of idem."""
import os
import re
import sys
import time

import h5py
import numpy as np
import tifffile
from scipy import ndimage
from skimage.filters import threshold_otsu
from skimage.morphology import h_maxima
from skimage.segmentation import watershed

slices_dir, out_path = sys.argv[1], sys.argv[2]
h = float(sys.argv[3]) if len(sys.argv) > 3 else 1.0


def natural(s):
    return [int(t) if t.isdigit() else t for t in re.split(r"(\d+)", s)]


names = sorted((n for n in os.listdir(slices_dir) if n.lower().endswith((".tif", ".tiff"))), key=natural)
t0 = time.perf_counter()
vol = np.stack([tifffile.imread(os.path.join(slices_dir, n)) for n in names])
t = threshold_otsu(vol)
solid = ndimage.binary_fill_holes(vol > t)
dist = ndimage.distance_transform_edt(solid)
full = np.ones((3, 3, 3), bool)
markers, n_markers = ndimage.label(h_maxima(dist, h), structure=full)
labels = watershed(-dist, markers, mask=solid, connectivity=3).astype(np.uint32)
seconds = time.perf_counter() - t0
tmp = out_path + ".part"
with h5py.File(tmp, "w") as f:
    f.create_dataset("labels", data=labels, compression="gzip", compression_opts=1)
    f.attrs["h_voxels"] = h
    f.attrs["markers"] = n_markers
os.replace(tmp, out_path)
print(f"{seconds:.3f}")
