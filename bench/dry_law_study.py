#!/usr/bin/python3
"""Gathers bench/dry_law_study.sh's families into one table, one fit table and one figure.

    dry_law_study.py STUDY        (STUDY = OUT/study)

Every FAMILY/.../results/ under STUDY is one analyze over that family's runs: runout.csv (one
row per run; a grid's keys are its last columns) and fit.csv (analyze's fit of x_disp = β exp(αS),
one row per group). A family made from assemblies of its own (channel_gap, node_spacing) has one
results/ per value, named by its folder (channel_gap=2). Nothing is fitted here: α and β are
analyze's.

Writes STUDY/study.csv (family, setting, morphology, mean_sphericity, friction, x_disp, z_disp,
runout, ex_max, t_ex_end, run), STUDY/study_fit.csv (family, setting, alpha, beta, r2, runs) and
STUDY/study.png (x_disp against S, one panel per family: its settings, the defaults, the paper's
dry law).
"""
import csv
import math
import os
import sys

PAPER_ALPHA, PAPER_BETA = 7.0649, 0.0117  # the paper's dry fit, x_disp = β exp(α S)
FIELDS = ["morphology", "mean_sphericity", "friction", "x_disp", "z_disp", "runout", "ex_max", "t_ex_end"]


def read(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


def key_columns(header, last_fixed):
    """The grid's key columns: those after `last_fixed` (analyze appends them last)."""
    return header[header.index(last_fixed) + 1:]


def short(key):
    return key.split(".")[-1]


def setting_of(row, header, keys, folder_setting):
    parts = [f"{short(k)}={row[header.index(k)]}" for k in keys]
    if folder_setting:
        parts.insert(0, folder_setting)
    return " ".join(parts) if parts else "default"


def gather(study):
    runs, fits = [], []
    for family in sorted(os.listdir(study)):
        fdir = os.path.join(study, family)
        if not os.path.isdir(fdir):
            continue
        for root, dirs, files in sorted(os.walk(fdir)):
            if os.path.basename(root) != "results" or "runout.csv" not in files:
                continue
            rel = os.path.relpath(os.path.dirname(root), fdir)
            folder_setting = "" if rel == "." else rel.replace(os.sep, " ")
            header, rows = read(os.path.join(root, "runout.csv"))
            keys = key_columns(header, "path")
            for r in rows:
                out = {"family": family, "setting": setting_of(r, header, keys, folder_setting),
                       "run": r[header.index("run")]}
                for f in FIELDS:
                    out[f] = r[header.index(f)]
                runs.append(out)
            if "fit.csv" in files:
                fh, frows = read(os.path.join(root, "fit.csv"))
                fkeys = key_columns(fh, "spearman_s_runout")
                for r in frows:
                    if r[fh.index("condition")] != "dry":
                        continue
                    fits.append({"family": family, "setting": setting_of(r, fh, fkeys, folder_setting),
                                 "alpha": r[fh.index("alpha")], "beta": r[fh.index("beta")],
                                 "r2": r[fh.index("r2")], "runs": r[fh.index("runs")]})
    return runs, fits


def write(path, rows, fields):
    tmp = path + ".part"
    with open(tmp, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields)
        w.writeheader()
        w.writerows(rows)
    os.replace(tmp, path)


def num(text):
    try:
        return float(text)
    except ValueError:
        return math.nan


def natural(text):
    """Sort key that orders the numbers in a setting by value (damping 5 before 10)."""
    import re
    return [(0, float(p), "") if re.fullmatch(r"[-+]?\d+(\.\d*)?([eE][-+]?\d+)?", p) else (1, 0.0, p)
            for p in re.split(r"([-+]?\d+(?:\.\d*)?(?:[eE][-+]?\d+)?)", text) if p]


def figure(path, runs, fits):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    families = sorted({r["family"] for r in runs}, key=lambda f: (f != "base", f))
    base = [r for r in runs if r["family"] == "base"]
    n = len(families)
    cols = min(4, n)
    rows = (n + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols, 3.4 * rows), squeeze=False, sharey=True)
    s_all = [num(r["mean_sphericity"]) for r in runs if math.isfinite(num(r["mean_sphericity"]))]
    s_lo, s_hi = (min(s_all), max(s_all)) if s_all else (0.78, 1.0)
    grid = [s_lo + (s_hi - s_lo) * i / 50 for i in range(51)]
    fit_of = {(f["family"], f["setting"]): f for f in fits}
    for ax, family in zip(axes.flat, families):
        ax.plot(grid, [PAPER_BETA * math.exp(PAPER_ALPHA * s) for s in grid], "k--", lw=1, label="paper (dry)")
        groups = [("default", base, "0.6")] if family != "base" else []
        settings = sorted({r["setting"] for r in runs if r["family"] == family}, key=natural)
        colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
        for i, s in enumerate(settings):
            groups.append((s, [r for r in runs if r["family"] == family and r["setting"] == s], colours[i % len(colours)]))
        for label, members, colour in groups:
            pts = sorted((num(r["mean_sphericity"]), num(r["x_disp"])) for r in members)
            ax.plot([p[0] for p in pts], [p[1] for p in pts], "o", color=colour, ms=4, label=label)
            f = fit_of.get(("base" if label == "default" else family, label))
            if f and math.isfinite(num(f["alpha"])):
                a, b = num(f["alpha"]), num(f["beta"])
                ax.plot(grid, [b * math.exp(a * s) for s in grid], "-", color=colour, lw=1)
        ax.set_title(family, fontsize=10)
        ax.set_xlabel("mean sphericity S (Krumbein)")
        ax.legend(fontsize=6, loc="upper left")
        ax.grid(alpha=0.3)
    for ax in axes[:, 0]:
        ax.set_ylabel("x_disp (d)")
    for ax in list(axes.flat)[n:]:
        ax.set_visible(False)
    fig.suptitle("What sets the dry collapse law: x_disp = beta exp(alpha S) per setting", fontsize=11)
    fig.tight_layout()
    tmp = path + ".part.png"
    fig.savefig(tmp, dpi=110)
    os.replace(tmp, path)


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: dry_law_study.py STUDY")
    study = sys.argv[1]
    runs, fits = gather(study)
    if not runs:
        sys.exit(f"dry_law_study.py: no FAMILY/results/runout.csv under {study}")
    write(os.path.join(study, "study.csv"), runs, ["family", "setting"] + FIELDS + ["run"])
    write(os.path.join(study, "study_fit.csv"), fits, ["family", "setting", "alpha", "beta", "r2", "runs"])
    try:
        figure(os.path.join(study, "study.png"), runs, fits)
    except ImportError:
        print("dry_law_study.py: no matplotlib (apt-get install python3-matplotlib): study.png not drawn", file=sys.stderr)
    print(f"dry_law_study.py: {len(runs)} runs, {len(fits)} fits -> {study}/study.csv, study_fit.csv, study.png",
          file=sys.stderr)


if __name__ == "__main__":
    main()
