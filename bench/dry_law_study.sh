#!/usr/bin/env bash
# What sets the dry collapse law x_disp = β exp(α S) (issue 20): the 288-grain column of
# members MORPHS, run dry once per setting family, each family against the defaults.
#
#   bench/dry_law_study.sh OUT [FAMILY ...]        (make -C pipelines dry-law-study)
#
# OUT holds grains.h5 and assemblies/Mxx.h5 of MORPHS (the pipeline's stages). Each family goes
# to OUT/study/FAMILY/ (a sweep's folder: runs/ or KEY=V/runs/, and results/); finished runs are
# kept, so a stopped study resumes. At the end bench/dry_law_study.py gathers every family into
# OUT/study/study.csv (one row per run), OUT/study/study_fit.csv (one α, β per setting) and
# OUT/study/study.png (x_disp against S per family, the paper's law beside it).
#
# The families (the defaults are the `base` runs: the assembly's material, global damping 20 1/s
# on both motions, safety 0.5, per-node law, side walls with the grains' friction, the lattice):
#   base                 the defaults
#   damping              global_damping 0, 5, 10 1/s on translation and rotation
#   damping_translation  global_damping 5, 10, 20 with rotational_damping 0 (translation only)
#   friction             one friction for every member, 0.25 and 0.5 (the assemblies: 0.5 -> 0.25)
#   safety               the DEM step's safety factor 0.25 and 0.75 (default 0.5)
#   side_walls           the side walls' friction 0, 0.1, 0.25 (scene.wall_friction.side_*)
#   settled              the column settled under gravity behind its gate for SETTLE s first
#   channel_gap          side walls CHANNEL_GAPS d apart (assemble.channel_gap; default: 1.05 x the
#                        widest grain across, about 1.5 d for the sample)
#   node_spacing         surface nodes NODE_SPACINGS x d apart (assemble.node_spacing; default 0.1)
#   contact_law          the traction law (node stiffness = k_n per area x the node's area, k_n per
#                        area from k_n at d/10) at the default spacing and at NODE_SPACINGS: the
#                        per-node law's contact stiffness grows with the node count, the
#                        traction law's does not
#   analytic             the last member (spheres) with analytic sphere contacts, damping 20 and 0
#   seed                 the defaults on columns of other grain draws and poses (assemble.seed
#                        SEEDS): the run-to-run noise every other family is read against
#
# Environment: BIN (built tools), CONFIG, MORPHS ("1 10 20"), NP (ranks, 2), THREADS (per run,
# 1), END_TIME (0.45 s of collapse), SETTLE (0.2 s), CHANNEL_GAPS ("1.75 2"), NODE_SPACINGS
# ("0.05 0.2"), SEEDS ("2 3"), MPIRUN (mpirun), MPIRUN_FLAGS. Python (/usr/bin/python3 with matplotlib) only for the summary.
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
OUT="${1:?usage: dry_law_study.sh OUT [FAMILY ...]}"
shift
BIN="${BIN:-$ROOT/build/bin}"
CONFIG="${CONFIG:-$ROOT/configs/project.yaml}"
MORPHS="${MORPHS:-1 10 20}"
NP="${NP:-2}"
THREADS="${THREADS:-1}"
END_TIME="${END_TIME:-0.45}"
SETTLE="${SETTLE:-0.2}"
CHANNEL_GAPS="${CHANNEL_GAPS:-1.75 2}"
NODE_SPACINGS="${NODE_SPACINGS:-0.05 0.2}"
SEEDS="${SEEDS:-2 3}"
MPIRUN="${MPIRUN:-mpirun}"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
ALL="base damping damping_translation friction safety side_walls settled channel_gap node_spacing contact_law analytic seed"
FAMILIES="${*:-$ALL}"

[ -f "$OUT/grains.h5" ] || { echo "dry_law_study: no $OUT/grains.h5 (make -C pipelines OUT=$OUT assemblies)" >&2; exit 1; }
list() { echo "[$(echo $1 | tr ' ' ',')]"; }
LAST=$(echo $MORPHS | tr ' ' '\n' | sort -n | tail -1)
STUDY="$OUT/study"
mkdir -p "$STUDY"

# sweep DIR ASSEMBLIES MEMBERS [sweep args...]: the dry runs of MEMBERS into DIR, analysed there.
sweep() {
  local dir=$1 assemblies=$2 members=$3
  shift 3
  "$MPIRUN" ${MPIRUN_FLAGS:-} -n "$NP" "$BIN/sweep" -c "$CONFIG" --threads "$THREADS" --assemblies "$assemblies" \
    --morphologies "$(list "$members")" --conditions '[dry]' --end-time "$END_TIME" "$@" -o "$dir"
}

# assemble DIR KEY=VALUE: the members of MORPHS made again with one assemble setting changed.
assemble() {
  local dir=$1 set=$2
  [ -f "$dir/.done" ] && return 0
  "$BIN/assemble-column" -c "$CONFIG" --threads 0 "$OUT/grains.h5" --set "assemble.morphologies=$(list "$MORPHS")" \
    --set "$set" -o "$dir"
  touch "$dir/.done"
}

for f in $FAMILIES; do
  echo "dry_law_study: $f" >&2
  case $f in
    base) sweep "$STUDY/base" "$OUT/assemblies" "$MORPHS" ;;
    damping) sweep "$STUDY/damping" "$OUT/assemblies" "$MORPHS" --grid 'scene.material.global_damping=[0,5,10]' ;;
    damping_translation)
      sweep "$STUDY/damping_translation" "$OUT/assemblies" "$MORPHS" \
        --grid 'scene.material.global_damping=[5,10,20]' --grid 'scene.material.rotational_damping=[0]' ;;
    friction) sweep "$STUDY/friction" "$OUT/assemblies" "$MORPHS" --grid 'scene.material.friction=[0.25,0.5]' ;;
    safety) sweep "$STUDY/safety" "$OUT/assemblies" "$MORPHS" --grid 'simulate.safety=[0.25,0.75]' ;;
    side_walls) sweep "$STUDY/side_walls" "$OUT/assemblies" "$MORPHS" --grid 'scene.wall_friction.side_*=[0,0.1,0.25]' ;;
    settled)
      # The collapse itself lasts END_TIME after the gate opens (analyze measures from the opening).
      END_TIME=$(awk -v a="$END_TIME" -v b="$SETTLE" 'BEGIN { print a + b }') \
        sweep "$STUDY/settled" "$OUT/assemblies" "$MORPHS" --grid "scene.wall_release_time.gate=[$SETTLE]" ;;
    channel_gap | node_spacing | seed)
      key=$f values=$CHANNEL_GAPS
      [ "$f" = node_spacing ] && values=$NODE_SPACINGS
      [ "$f" = seed ] && values=$SEEDS
      for v in $values; do
        assemble "$STUDY/$f/$f=$v/assemblies" "assemble.$key=$v"
        sweep "$STUDY/$f/$f=$v" "$STUDY/$f/$f=$v/assemblies" "$MORPHS"
      done ;;
    contact_law)
      traction='scene.material.contact_law=[traction]'
      sweep "$STUDY/contact_law/node_spacing=0.1" "$OUT/assemblies" "$MORPHS" --grid "$traction"
      for v in $NODE_SPACINGS; do
        assemble "$STUDY/node_spacing/node_spacing=$v/assemblies" "assemble.node_spacing=$v"
        sweep "$STUDY/contact_law/node_spacing=$v" "$STUDY/node_spacing/node_spacing=$v/assemblies" "$MORPHS" --grid "$traction"
      done ;;
    analytic)
      sweep "$STUDY/analytic" "$OUT/assemblies" "$LAST" --grid 'simulate.analytic_spheres=[true]' \
        --grid 'scene.material.global_damping=[0,20]' ;;
    *) echo "dry_law_study: unknown family '$f' (families: $ALL)" >&2; exit 1 ;;
  esac
done
/usr/bin/python3 "$ROOT/bench/dry_law_study.py" "$STUDY"
