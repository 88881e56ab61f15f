#!/usr/bin/python3
"""Times SciPy's exact EDT (scipy.ndimage.distance_transform_edt) on the mask saved by bench_edt,
and compares its distances with idem's. Prints one CSV row like bench_edt's, plus the largest
absolute difference from idem (voxels): tool,case,voxels,threads,best_s,median_s,mvoxels_per_s,max_abs_diff
Runs only where python3-scipy and python3-h5py are installed; it is a peer, not part of idem."""
import sys
import time

import h5py
import numpy as np
from scipy import ndimage

path, name = sys.argv[1], sys.argv[2]
repeat = int(sys.argv[3]) if len(sys.argv) > 3 else 3
with h5py.File(path, "r") as f:
    mask = f["mask"][...].astype(bool)
    ours = f["distance"][...]
times = []
for _ in range(repeat):
    t0 = time.perf_counter()
    d = ndimage.distance_transform_edt(mask)
    times.append(time.perf_counter() - t0)
times.sort()
diff = float(np.max(np.abs(d.astype(np.float64) - ours.astype(np.float64))))
print(f"scipy,{name},{mask.size},1,{times[0]:.6f},{times[len(times)//2]:.6f},{mask.size/times[0]/1e6:.3f},{diff:.3g}")
