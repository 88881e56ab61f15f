#!/usr/bin/env python3
"""dem_cross_code.py IDEM_RUN.h5 LIGGGHTS_POSITIONS META GAMMA OUT_CSV [OUT_PNG]: the same collapse in
idem and in LIGGGHTS, grain by grain (bench/dem_cross_code.sh).

IDEM_RUN.h5 is simulate's run file (/particles/grains/position, first and last frame);
LIGGGHTS_POSITIONS the dump bench/liggghts_column.sh writes with POSITIONS= (steps 0 and the
last, `id radius x y z`; atom i is idem's grain i − 1, as bench_dem export-spheres numbers them);
META its meta.txt (mean_diameter d, time_step); GAMMA the global damping both ran with (1/s). Per grain, x_disp = (x_end −
x_0)/d and z_disp = (z_0 − z_end)/d; the CSV has a row per code (mean, median, 90th percentile
and the largest x_disp, mean z_disp), then a row `liggghts_over_idem` of their ratios with the
goal (median x_disp within 5 %). The PNG (with matplotlib) shows each grain's x_disp in both
codes, and both distributions.
"""
import sys

import h5py
import numpy as np


def meta(path):
    out = {}
    for line in open(path):
        parts = line.split()
        if len(parts) == 2:
            out[parts[0]] = parts[1]
    return out


def liggghts_frames(path):
    """The dump's frames as {step: array [n][3] ordered by atom id}."""
    frames, lines = {}, open(path).read().split("\n")
    i = 0
    while i < len(lines):
        if lines[i].startswith("ITEM: TIMESTEP"):
            step = int(lines[i + 1])
            n = int(lines[i + 3])
            rows = np.array([[float(v) for v in lines[i + 9 + k].split()] for k in range(n)])
            rows = rows[np.argsort(rows[:, 0])]
            frames[step] = rows[:, 2:5]
            i += 9 + n
        else:
            i += 1
    return frames


def stats(x, z):
    return [x.mean(), np.median(x), np.percentile(x, 90), x.max(), z.mean()]


def main():
    run, dump, meta_path, gamma, out_csv = sys.argv[1:6]
    png = sys.argv[6] if len(sys.argv) > 6 else ""
    m = meta(meta_path)
    d = float(m["mean_diameter"])
    with h5py.File(run, "r") as f:
        pos = f["particles/grains/position/value"]
        t_end = float(f["particles/grains/position/time"][-1])
        ix0, ix1 = pos[0], pos[-1]
    frames = liggghts_frames(dump)
    steps = sorted(frames)
    if len(steps) < 2:
        sys.exit("dem_cross_code: the LIGGGHTS dump holds fewer than two frames")
    lx0, lx1 = frames[steps[0]], frames[steps[-1]]
    if lx0.shape != ix0.shape:
        sys.exit(f"dem_cross_code: {lx0.shape[0]} LIGGGHTS atoms for {ix0.shape[0]} idem grains")
    start_gap = np.abs(lx0 - ix0).max()
    if start_gap > 1e-9 * d:
        sys.exit(f"dem_cross_code: the two codes do not start from the same positions ({start_gap:.3g} m apart)")
    t_lig = steps[-1] * float(m["time_step"])
    ix, iz = (ix1[:, 0] - ix0[:, 0]) / d, (ix0[:, 2] - ix1[:, 2]) / d
    lx, lz = (lx1[:, 0] - lx0[:, 0]) / d, (lx0[:, 2] - lx1[:, 2]) / d
    si, sl = stats(ix, iz), stats(lx, lz)
    head = "solver,case,end_time_s,global_damping,grains,x_disp_mean,x_disp_median,x_disp_p90,x_disp_max,z_disp_mean,goal,goal_met"
    rows = [
        ["idem_analytic", "M20", f"{t_end:.6g}", gamma, ix.size] + [f"{v:.6g}" for v in si] + ["", ""],
        ["liggghts", "M20", f"{t_lig:.6g}", gamma, lx.size] + [f"{v:.6g}" for v in sl] + ["", ""],
    ]
    ratio = [b / a if a != 0 else float("nan") for a, b in zip(si, sl)]
    met = "yes" if abs(ratio[1] - 1) <= 0.05 else "no"
    rows.append(["liggghts_over_idem", "M20", "", "", ""] + [f"{v:.6g}" for v in ratio] +
                ["median x_disp within 5 %", met])
    with open(out_csv, "w") as f:
        f.write(head + "\n")
        for r in rows:
            f.write(",".join(str(v) for v in r) + "\n")
    print(f"dem_cross_code: x_disp median idem {si[1]:.4g} d, LIGGGHTS {sl[1]:.4g} d (ratio {ratio[1]:.4f}); "
          f"mean {si[0]:.4g} d, {sl[0]:.4g} d (ratio {ratio[0]:.4f}); goal {met}", file=sys.stderr)
    if not png:
        return
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("dem_cross_code: no matplotlib (apt-get install python3-matplotlib): no figure", file=sys.stderr)
        return
    fig, (a, b) = plt.subplots(1, 2, figsize=(12, 5))
    hi = max(ix.max(), lx.max()) * 1.05
    a.plot([min(ix.min(), lx.min()), hi], [min(ix.min(), lx.min()), hi], color="0.6", lw=1, label="equal")
    a.scatter(ix, lx, s=10, color="tab:blue")
    a.set_xlabel("idem (analytic spheres): x_disp of each grain / d")
    a.set_ylabel("LIGGGHTS: x_disp of the same grain / d")
    a.set_title(f"M20 column, no damping, t = {t_end:.3g} s: grain by grain")
    a.legend(loc="upper left")
    for x, label, color in ((ix, "idem", "tab:blue"), (lx, "LIGGGHTS", "tab:orange")):
        xs = np.sort(x)
        b.plot(xs, np.arange(1, xs.size + 1) / xs.size, color=color,
               label=f"{label}: median {np.median(x):.3g} d, mean {x.mean():.3g} d")
    b.axhline(0.5, color="0.7", lw=0.8)
    b.set_xlabel("x_disp / d")
    b.set_ylabel("fraction of grains")
    b.set_title(f"distribution; median ratio LIGGGHTS/idem {ratio[1]:.3f} (goal: within 5 %)")
    b.legend(loc="lower right")
    fig.tight_layout()
    fig.savefig(png + ".part.png", dpi=110)
    import os
    os.replace(png + ".part.png", png)


if __name__ == "__main__":
    main()
