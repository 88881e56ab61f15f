#!/bin/bash
# cavity_vs_icofoam.sh [OUT_DIR]: the lid-driven cavity benchmark of idem's fluid solver, with
# OpenFOAM's icoFoam on the same grids in the same run when it is installed
# (apt-get install openfoam; see scripts/peer-packages.txt). Writes into OUT_DIR (default
# out/bench):
#
#   cfd_cavity_vs_icofoam.csv  solver,re,n,threads,steps,sim_time_s,wall_s,cell_updates_per_s,
#                              u_error,v_error,max_div_rel,repeat,u_error_ref,v_error_ref
#       Each CASE (RE:N) from rest to steady state: idem stops when max|∂u/∂t| < STEADY m/s²,
#       which fixes the simulated time T; icoFoam then runs to the same T with Δt = 1/N
#       (Courant number 1 at the lid speed), its tutorial schemes and PISO settings and GAMG for
#       the pressure. wall_s: the time loop alone (idem's solver set-up, icoFoam's blockMesh
#       excluded). u_error, v_error: max |centreline − Ghia et al. 1982| in m/s over Ghia's
#       points, computed by the same code for both (bench_cfd ghia). Ghia's table is itself
#       second order on 129² and off by up to ~0.008 at Re 100, so u_error_ref, v_error_ref give
#       the same maxima against a converged reference instead: the Richardson extrapolation
#       (4 f_256 − f_128)/3 of idem's two finest Re-100 grids of GRIDS, and at Re 1000 of idem on
#       REF1000² and its half.
#       max_div_rel: idem's max|∇·u|·h/U at the end (icoFoam: empty). Both single-threaded.
#   cfd_cavity_throughput.csv  same columns: a fixed number of steps on N² for THREADS.
#   cfd_cavity_time_vs_error.csv  same columns: Re 100 to steady state on each of GRIDS (idem;
#       icoFoam too up to ICO_MAX_N).
#   cfd_cavity_summary.csv     solver,re,n,threads,runs,wall_best_s,wall_median_s,u_error,v_error,
#                              u_error_ref,v_error_ref,speedup_best,speedup_median  (speedup: icoFoam wall / idem wall
#                              on the same case, 1 thread)
#
# Timings on a shared machine are noisy: every idem case runs REPEAT times (icoFoam
# ICO_REPEAT times) and the summary gives the best and the median.
# Variables: BIN (built tools, default build/bin), CASES ("100:128 1000:128"), GRIDS
# ("32 64 128 256"), THREADS ("1 2"), STEADY (1e-5), REPEAT (3), ICO_REPEAT (2), ICO_MAX_N (128),
# EXTRA_CFL ("1.3": idem also at these Courant numbers, as solver idem_cflC; the default is 0.8),
# REF1000 (256: the Re-1000 reference from idem on 256² and 128²; empty: none).
set -euo pipefail
HERE=$(cd "$(dirname "$0")" && pwd)
ROOT=$(cd "$HERE/.." && pwd)
BIN=${BIN:-$ROOT/build/bin}
OUT=${1:-$ROOT/out/bench}
CASES=${CASES:-"100:128 1000:128"}
GRIDS=${GRIDS:-"32 64 128 256"}
THREADS=${THREADS:-"1 2"}
STEADY=${STEADY:-1e-5}
REPEAT=${REPEAT:-3}
ICO_REPEAT=${ICO_REPEAT:-2}
ICO_MAX_N=${ICO_MAX_N:-128}
EXTRA_CFL=${EXTRA_CFL:-1.3}
REF1000=${REF1000-256}
mkdir -p "$OUT"
WORK=$(mktemp -d "${TMPDIR:-/tmp}/idem_cavity_bench.XXXXXX")
trap 'rm -rf "$WORK"' EXIT
HEADER="solver,re,n,threads,steps,sim_time_s,wall_s,cell_updates_per_s,u_error,v_error,max_div_rel,repeat,u_error_ref,v_error_ref"
HAVE_FOAM=0
if command -v icoFoam >/dev/null && command -v blockMesh >/dev/null; then HAVE_FOAM=1; fi
[ $HAVE_FOAM = 1 ] || echo "cavity_vs_icofoam: icoFoam not installed (apt-get install openfoam): idem rows only" >&2

mkdir -p "$WORK/curves"
# idem TAG LABEL RE N THREADS REPEAT_INDEX [extra bench_cfd flags]: one CSV row (solver column
# LABEL); centrelines saved under a name unique to TAG.
idem() {
  local tag=$1 label=$2 re=$3 n=$4 t=$5 r=$6; shift 6
  local save="$WORK/curves/${tag}_idem_${re}_${n}_${t}_${r}"
  local row; row=$("$BIN/bench_cfd" cavity --re "$re" --n "$n" --threads "$t" --save "$save" "$@")
  echo "$label,${row#idem,},$r|$save"
}
# foam TAG RE N T_END REPEAT_INDEX: one CSV row; centrelines saved.
foam() {
  local tag=$1 re=$2 n=$3 tend=$4 r=$5
  local dt; dt=$(awk -v n="$n" 'BEGIN{printf "%.17g", 1.0/n}')
  # The end time rounded up to a whole number of steps.
  tend=$(awk -v t="$tend" -v d="$dt" 'BEGIN{s=int(t/d); if (s*d < t - 1e-12) s++; printf "%.12g", s*d}')
  local case="$WORK/foam_${re}_${n}"
  read -r wall steps < <(bash "$HERE/icofoam_cavity.sh" "$n" "$re" "$tend" "$dt" "$case")
  local save="$WORK/curves/${tag}_icoFoam_${re}_${n}_1_${r}"
  cp "$case/centreline_u.txt" "${save}_u.txt"
  cp "$case/centreline_v.txt" "${save}_v.txt"
  local err; err=$("$BIN/bench_cfd" ghia --re "$re" --u "${save}_u.txt" --v "${save}_v.txt")
  local rate; rate=$(awk -v n="$n" -v s="$steps" -v w="$wall" 'BEGIN{printf "%.4g", n*n*s/w}')
  echo "icoFoam,$re,$n,1,$steps,$tend,$wall,$rate,$err,,$r|$save"
}
# finish LIST CSV: writes the rows of LIST with their errors against the converged references.
finish() {
  echo "$HEADER" > "$2"
  while IFS='|' read -r row save; do
    local ref=",,"
    local re; re=$(echo "$row" | cut -d, -f2)
    if [ -f "$WORK/ref${re}_u.txt" ]; then
      ref=",$("$BIN/bench_cfd" compare --re "$re" --u "${save}_u.txt" --v "${save}_v.txt" --ref "$WORK/ref${re}")"
    fi
    echo "$row$ref"
  done < "$1" >> "$2"
}
show() { echo "$1" | cut -d'|' -f1 >&2; }

# 1. Time against error at Re 100 (and the converged reference from the two finest grids).
L3="$WORK/time_vs_error.txt"; : > "$L3"
for n in $GRIDS; do
  row=$(idem tve idem 100 "$n" 1 1 --steady "$STEADY" --t-end 400); show "$row"; echo "$row" >> "$L3"
  if [ $HAVE_FOAM = 1 ] && [ "$n" -le "$ICO_MAX_N" ]; then
    row=$(foam tve 100 "$n" "$(echo "$row" | cut -d, -f6)" 1); show "$row"; echo "$row" >> "$L3"
  fi
done
set -- $(printf '%s\n' $GRIDS | sort -n | tail -2)
if [ $# = 2 ] && [ "$2" = $(( 2 * $1 )) ]; then
  "$BIN/bench_cfd" reference --re 100 --fine "$WORK/curves/tve_idem_100_${2}_1_1" \
    --coarse "$WORK/curves/tve_idem_100_${1}_1_1" --out "$WORK/ref100"
else
  echo "cavity_vs_icofoam: the two finest GRIDS are not h and 2h: no converged reference" >&2
fi
# The same reference at Re 1000 from idem on REF1000 and its half ("": none).
if [ -n "$REF1000" ]; then
  L4="$WORK/ref1000.txt"; : > "$L4"
  for n in $(( REF1000 / 2 )) "$REF1000"; do
    row=$(idem ref idem 1000 "$n" 1 1 --steady "$STEADY" --t-end 400); show "$row"; echo "$row" >> "$L4"
  done
  "$BIN/bench_cfd" reference --re 1000 --fine "$WORK/curves/ref_idem_1000_${REF1000}_1_1" \
    --coarse "$WORK/curves/ref_idem_1000_$(( REF1000 / 2 ))_1_1" --out "$WORK/ref1000"
fi

# 2. idem against icoFoam, to steady state on the same grid.
L1="$WORK/vs_icofoam.txt"; : > "$L1"
for c in $CASES; do
  re=${c%%:*}; n=${c##*:}
  tend=""
  for r in $(seq 1 "$REPEAT"); do
    row=$(idem cmp idem "$re" "$n" 1 "$r" --steady "$STEADY" --t-end 400); show "$row"; echo "$row" >> "$L1"
    tend=$(echo "$row" | cut -d, -f6)
  done
  for cfl in $EXTRA_CFL; do
    for r in $(seq 1 "$REPEAT"); do
      row=$(idem "cmp$cfl" "idem_cfl$cfl" "$re" "$n" 1 "$r" --steady "$STEADY" --t-end 400 --cfl "$cfl")
      show "$row"; echo "$row" >> "$L1"
    done
  done
  if [ $HAVE_FOAM = 1 ]; then
    for r in $(seq 1 "$ICO_REPEAT"); do row=$(foam cmp "$re" "$n" "$tend" "$r"); show "$row"; echo "$row" >> "$L1"; done
  fi
done

# 3. Throughput: cell-updates per second on 1 and 2 threads.
L2="$WORK/throughput.txt"; : > "$L2"
for n in 128 256; do
  steps=$(( 2000 * 128 * 128 / (n * n) ))
  for t in $THREADS; do
    for r in $(seq 1 "$REPEAT"); do row=$(idem thr idem 100 "$n" "$t" "$r" --steps "$steps"); show "$row"; echo "$row" >> "$L2"; done
  done
done

F1="$OUT/cfd_cavity_vs_icofoam.csv"; F2="$OUT/cfd_cavity_throughput.csv"; F3="$OUT/cfd_cavity_time_vs_error.csv"
finish "$L1" "$F1"
finish "$L2" "$F2"
finish "$L3" "$F3"

# Summary: best and median wall time per case, and icoFoam's time over idem's.
/usr/bin/awk -F, -v OFS=, '
  FNR == 1 { next }
  { key = $1 OFS $2 OFS $3 OFS $4; n[key]++; w[key, n[key]] = $7; ue[key] = $9; ve[key] = $10; ur[key] = $13; vr[key] = $14; keys[key] = 1 }
  function sort(k, m,   i, j, t) { for (i = 1; i <= m; i++) s[i] = w[k, i]
    for (i = 1; i <= m; i++) for (j = i + 1; j <= m; j++) if (s[j] + 0 < s[i] + 0) { t = s[i]; s[i] = s[j]; s[j] = t } }
  END {
    print "solver,re,n,threads,runs,wall_best_s,wall_median_s,u_error,v_error,u_error_ref,v_error_ref,speedup_best,speedup_median"
    for (k in keys) { sort(k, n[k]); best[k] = s[1]; med[k] = (n[k] % 2) ? s[(n[k] + 1) / 2] : (s[n[k] / 2] + s[n[k] / 2 + 1]) / 2 }
    for (k in keys) {
      split(k, p, OFS); sb = ""; sm = ""
      other = "icoFoam" OFS p[2] OFS p[3] OFS "1"
      if (p[1] ~ /^idem/ && p[4] == 1 && (other in keys)) { sb = sprintf("%.2f", best[other] / best[k]); sm = sprintf("%.2f", med[other] / med[k]) }
      print k, n[k], best[k], med[k], ue[k], ve[k], ur[k], vr[k], sb, sm
    }
  }' "$F1" | (read -r h; echo "$h"; sort -t, -k2,2n -k3,3n -k1,1 -k4,4n) > "$OUT/cfd_cavity_summary.csv"
echo "cavity_vs_icofoam: wrote $F1, $F2, $F3 and $OUT/cfd_cavity_summary.csv" >&2
cat "$OUT/cfd_cavity_summary.csv"
