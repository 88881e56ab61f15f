#!/bin/bash
# dem_step_convergence.sh OUT_DIR: does the automatic DEM step change the collapse's results
# beyond what an equivalent column changes them? (issue 19). For each morphology of MORPHS and
# each assembly seed of SEEDS (assemble.seed: another draw of grains and orientations from the
# same scan, i.e. a repeat of the experiment) the dry 0.45 s collapse runs at each
# simulate.safety of SAFETIES (the automatic step as a fraction of the critical 2/ω). Runs are
# kept in OUT_DIR/dem_step_work and skipped when present, so a stopped study resumes; a full
# study is long (a run at safety 0.25 takes ~5 min on 2 cores, ~10-20 min at one thread beside
# another run; RUNS_IN_PARALLEL (2) runs go at once, one thread each).
#
# Writes (each file under a .part name, renamed when complete):
#   dem_step_convergence.csv          one row per run: morphology,seed,safety,time_step_s,steps,
#                                     wall_s,x_disp,z_disp,runout,ex_max,ez_max
#   dem_step_convergence_summary.csv  per morphology and safety: runs, and for x_disp, runout
#                                     and ex_max the mean and sample standard deviation over
#                                     seeds, the mean change from the reference safety REF on
#                                     the same seed (paired: *_shift) and its standard error
#                                     (*_shift_se, the changes' standard deviation / √pairs).
# Variables: BIN (build/bin), GRAINS (a grains.h5; default out/grains.h5), MORPHS ("1 20"),
# SEEDS ("1 2 3"), SAFETIES ("0.25 0.5 1"), REF (0.25: the default before issue 19), END_TIME (0.45), CONFIG, COLLECT_ONLY
# (1: run nothing, only tabulate the runs already in dem_step_work).
set -euo pipefail
HERE=$(cd "$(dirname "$0")" && pwd)
ROOT=$(cd "$HERE/.." && pwd)
OUT=${1:?usage: dem_step_convergence.sh OUT_DIR}
BIN=${BIN:-$ROOT/build/bin}
GRAINS=${GRAINS:-$ROOT/out/grains.h5}
MORPHS=${MORPHS:-"1 20"}
SEEDS=${SEEDS:-"1 2 3"}
SAFETIES=${SAFETIES:-"0.25 0.5 1"}
REF=${REF:-0.25}
END_TIME=${END_TIME:-0.45}
CONFIG=${CONFIG:-$ROOT/configs/project.yaml}
RUNS_IN_PARALLEL=${RUNS_IN_PARALLEL:-2}
WORK="$OUT/dem_step_work"
mkdir -p "$WORK"
log() { echo "dem_step_convergence: $*" >&2; }
list="[$(echo $MORPHS | tr ' ' ',')]"

jobs_file="$WORK/jobs.txt"
: > "$jobs_file"
for s in $SEEDS; do
  [ -n "${COLLECT_ONLY:-}" ] && continue
  [ -f "$WORK/seed$s/stamp" ] || {
    log "assembling seed $s"
    "$BIN/assemble-column" -q -c "$CONFIG" "$GRAINS" --set "assemble.morphologies=$list" --set assemble.seed="$s" \
      -o "$WORK/seed$s"
    touch "$WORK/seed$s/stamp"
  }
  for m in $MORPHS; do
    id=$(printf 'M%02d' "$m")
    for f in $SAFETIES; do
      name="${id}_s${s}_sf$f"
      [ -f "$WORK/$name.h5" ] || echo "$name $WORK/seed$s/$id.h5 $f" >> "$jobs_file"
    done
  done
done
run_one() {
  name=$1 asm=$2 sf=$3
  /usr/bin/time -f "wall %e" "$BIN/simulate" -c "$CONFIG" --threads 1 "$asm" --set simulate.end_time="$END_TIME" \
    --set simulate.safety="$sf" -o "$WORK/$name.h5.tmp" > "$WORK/$name.log" 2>&1 &&
    mv "$WORK/$name.h5.tmp" "$WORK/$name.h5" || log "run $name failed: see $WORK/$name.log"
}
export -f run_one log
export BIN CONFIG END_TIME WORK
log "$(wc -l < "$jobs_file") runs to do"
xargs -r -P "$RUNS_IN_PARALLEL" -L 1 bash -c 'run_one "$@"' _ < "$jobs_file"

# The results of every run, analysed one at a time (a run's row does not depend on the others).
C="$OUT/dem_step_convergence.csv"
echo "morphology,seed,safety,time_step_s,steps,wall_s,x_disp,z_disp,runout,ex_max,ez_max" > "$C.part"
col() { awk -F, -v c="$2" 'NR == 1 { for (i = 1; i <= NF; ++i) if ($i == c) k = i } NR == 2 { print $k }' "$1"; }
for s in $SEEDS; do
  for m in $MORPHS; do
    id=$(printf 'M%02d' "$m")
    for f in $SAFETIES; do
      name="${id}_s${s}_sf$f"
      [ -f "$WORK/$name.h5" ] || continue
      [ -f "$WORK/${name}_results/runout.csv" ] ||
        "$BIN/analyze" -q -c "$CONFIG" "$WORK/$name.h5" -o "$WORK/${name}_results" > /dev/null 2>&1
      r="$WORK/${name}_results/runout.csv"
      dt=$(sed -nE 's/.*time step ([0-9.e+-]+) s \(critical.*/\1/p' "$WORK/$name.log" | head -1)
      steps=$(sed -nE 's/.*frames, ([0-9]+) steps in .*/\1/p' "$WORK/$name.log" | tail -1)
      wall=$(sed -nE 's/^wall ([0-9.]+)$/\1/p' "$WORK/$name.log" | tail -1)
      echo "$id,$s,$f,$dt,$steps,$wall,$(col "$r" x_disp),$(col "$r" z_disp),$(col "$r" runout),$(col "$r" ex_max),$(col "$r" ez_max)" >> "$C.part"
    done
  done
done
mv "$C.part" "$C"

S="$OUT/dem_step_convergence_summary.csv"
awk -F, -v ref="$REF" '
  NR == 1 { next }
  { key = $1 "," $3; n[key]++; m[$1] = 1; f[$3] = 1; seedlist[$2] = 1
    for (q = 0; q < 3; ++q) { v = $(q == 0 ? 7 : (q == 1 ? 9 : 10)); s1[key, q] += v; s2[key, q] += v * v; val[$1, $2, $3, q] = v } }
  function sd(k, a, b) { return k > 1 ? sqrt(max0((b - a * a / k) / (k - 1))) : "" }
  function max0(x) { return x > 0 ? x : 0 }
  END {
    printf "morphology,safety,runs"
    split("x_disp runout ex_max", name, " ")
    for (q = 1; q <= 3; ++q) printf ",%s_mean,%s_sd,%s_shift,%s_shift_se", name[q], name[q], name[q], name[q]
    print ",paired_seeds"
    for (mm in m) for (ff in f) {
      key = mm "," ff; if (!(key in n)) continue
      line = mm "," ff "," n[key]
      for (q = 0; q < 3; ++q) {
        line = line "," s1[key, q] / n[key] "," sd(n[key], s1[key, q], s2[key, q])
        d1 = 0; d2 = 0; p = 0
        for (s in seedlist) if (((mm, s, ff, q) in val) && ((mm, s, ref, q) in val)) {
          d = val[mm, s, ff, q] - val[mm, s, ref, q]; d1 += d; d2 += d * d; p++ }
        se = p > 1 ? sd(p, d1, d2) / sqrt(p) : ""
        line = line "," (p > 0 ? d1 / p : "") "," se
      }
      print line "," p
    }
  }' "$C" | { read -r header; echo "$header"; sort -t, -k1,1 -k2,2g; } > "$S.part"
mv "$S.part" "$S"
log "wrote $C and $S"
