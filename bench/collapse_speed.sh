#!/bin/bash
# collapse_speed.sh OUT_DIR: the wall time of whole 288-grain collapses beside their results
# (issue 19's goals: a dry 0.45 s M01 run in at most 60 s and a wet one in at most 5 minutes on
# 2 cores). Appends one row per run to OUT_DIR/collapse_speed.csv (created with its header when
# absent; each row written whole):
#   label,assembly,condition,threads,end_time_s,extra,steps,fluid_steps,wall_s,user_s,max_rss_kb,
#   x_disp,z_disp,runout,ex_max,ez_max
# label names the binaries (BINS), steps are the DEM steps, fluid_steps the fluid steps of a wet
# run (empty when dry), and x_disp … ez_max are analyze's runout.csv columns of the same run, so
# that time and result sit side by side.
#
# Variables: BINS ("LABEL=DIR ...", default "current=$BIN", BIN default build/bin; several
# labels run the same cases interleaved, so that a before/after pair sees the same load),
# ASSEMBLIES (the assembly
# files, default out/assemblies/M01.h5), CONDITIONS ("dry wet"), THREADS ("2"), END_TIME (0.45),
# CONFIG, WET_CONFIG, EXTRA (more simulate arguments for every run, e.g. --set ...), REPEAT (1).
# Timings on a shared machine are noisy: compare rows of one invocation only.
set -euo pipefail
HERE=$(cd "$(dirname "$0")" && pwd)
ROOT=$(cd "$HERE/.." && pwd)
OUT=${1:?usage: collapse_speed.sh OUT_DIR}
BINS=${BINS:-"current=${BIN:-$ROOT/build/bin}"}
ASSEMBLIES=${ASSEMBLIES:-$ROOT/out/assemblies/M01.h5}
CONDITIONS=${CONDITIONS:-"dry wet"}
THREADS=${THREADS:-2}
END_TIME=${END_TIME:-0.45}
CONFIG=${CONFIG:-$ROOT/configs/project.yaml}
WET_CONFIG=${WET_CONFIG:-$ROOT/configs/wet.yaml}
REPEAT=${REPEAT:-1}
WORK="$OUT/collapse_speed_work"
mkdir -p "$OUT" "$WORK"
CSV="$OUT/collapse_speed.csv"
[ -f "$CSV" ] || echo "label,assembly,condition,threads,end_time_s,extra,steps,fluid_steps,wall_s,user_s,max_rss_kb,x_disp,z_disp,runout,ex_max,ez_max" > "$CSV"

seconds() { awk -F: '{ s = 0; for (i = 1; i <= NF; ++i) s = s * 60 + $i; print s }' <<< "$1"; }
# One column of analyze's runout.csv by name.
column() { awk -F, -v c="$2" 'NR == 1 { for (i = 1; i <= NF; ++i) if ($i == c) k = i } NR == 2 { print $k }' "$1"; }

for r in $(seq 1 "$REPEAT"); do
  for asm in $ASSEMBLIES; do
    for cond in $CONDITIONS; do
      for t in $THREADS; do
        for entry in $BINS; do
          label=${entry%%=*}
          bin=${entry#*=}
          name="${label}_$(basename "$asm" .h5)_${cond}_t${t}_r${r}"
          run="$WORK/$name.h5"
          log="$WORK/$name.log"
          configs=(-c "$CONFIG")
          [ "$cond" = wet ] && configs+=(-c "$WET_CONFIG")
          echo "collapse_speed: $name" >&2
          /usr/bin/time -v "$bin/simulate" "${configs[@]}" "$asm" --threads "$t" --set simulate.end_time="$END_TIME" \
            ${EXTRA:-} -o "$run" > "$log" 2>&1 || { tail -5 "$log" >&2; exit 1; }
          "$bin/analyze" -q -c "$CONFIG" "$run" -o "$WORK/${name}_results" > /dev/null 2>&1 ||
            echo "collapse_speed: analyze failed on $run" >&2
          res="$WORK/${name}_results/runout.csv"
          wrote=$(grep 'simulate: wrote' "$log" | tail -1)
          steps=$(sed -nE 's/.* ([0-9]+) steps in .*/\1/p' <<< "$wrote")
          fluid_steps=""
          if [ "$cond" = wet ]; then
            fluid_steps=$(sed -nE 's/.* ([0-9]+) fluid steps \(([0-9.]+) DEM steps each\).*/\1/p' <<< "$wrote")
            substeps=$(sed -nE 's/.* fluid steps \(([0-9.]+) DEM steps each\).*/\1/p' <<< "$wrote")
            steps=$(awk -v a="$fluid_steps" -v b="$substeps" 'BEGIN { printf "%.0f", a * b }')
          fi
          wall=$(seconds "$(grep 'Elapsed (wall clock)' "$log" | sed -E 's/.*: ([0-9:.]+)$/\1/')")
          user=$(grep 'User time (seconds)' "$log" | sed -E 's/.*: //')
          rss=$(grep 'Maximum resident set size' "$log" | sed -E 's/.*: //')
          vals=""
          for c in x_disp z_disp runout ex_max ez_max; do
            v=""
            [ -f "$res" ] && v=$(column "$res" "$c")
            vals="$vals,$v"
          done
          row="$label,$(basename "$asm"),$cond,$t,$END_TIME,\"${EXTRA:-}\",$steps,$fluid_steps,$wall,$user,$rss$vals"
          echo "$row" >> "$CSV"
          echo "collapse_speed: $row" >&2
        done
      done
    done
  done
done
