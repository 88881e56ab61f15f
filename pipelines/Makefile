# idem pipelines: the tools chained by make (README.md; the files in docs/file-formats.md).
#
#   make -C pipelines demo        the main job on data_samples/: segment, edt-build, the column in
#                                 three morphologies (M01, M10, M20), short dry collapses, analyze
#   make -C pipelines dry-sweep   M01..M20 dry collapses (0.45 s each), then analyze
#   make -C pipelines wet-sweep   M01..M20 dry and wet collapses, then analyze with both side by side
#   make -C pipelines mpi-sweep   the same runs and analyze over MPI ranks (NP, MPIRUN_FLAGS; issue 8)
#   make -C pipelines grid-sweep  the runs for every combination of GRID's settings, then analyze
#   make -C pipelines dry-law-study  what sets the dry law: each setting family against the defaults
#   make -C pipelines bench       benchmarks writing CSV files into $(OUT)/bench
#
# Variables: SAMPLE (CT slices), VOXEL_SIZE (m), OUT (output folder), MORPHS (e.g. "1 10 20",
# default 1-20), END_TIME (s), THREADS (per tool; 0: all cores), BIN (the built tools),
# WET_CONFIG (the wet runs' extra configuration, after CONFIG: the water and the coupling).
# `make -j` runs independent runs in parallel (then THREADS=1 is the sensible choice).

ROOT       := $(abspath $(dir $(lastword $(MAKEFILE_LIST)))..)
BIN        ?= $(ROOT)/build/bin
SAMPLE     ?= $(ROOT)/data_samples/sand_ct/slices
VOXEL_SIZE ?= 40e-6
OUT        ?= $(ROOT)/out
MORPHS     ?= $(shell seq 1 20)
END_TIME   ?= 0.45
THREADS    ?= 0
CONFIG     ?= $(ROOT)/configs/project.yaml
WET_CONFIG ?= $(ROOT)/configs/wet.yaml

IDS        := $(foreach m,$(MORPHS),$(shell printf 'M%02d' $(m)))
MORPH_LIST := [$(shell echo $(MORPHS) | tr ' ' ',')]
TOOLFLAGS  := -c $(CONFIG) --threads $(THREADS)
DRY_RUNS   := $(foreach i,$(IDS),$(OUT)/runs/$(i)_dry.h5)
WET_RUNS   := $(foreach i,$(IDS),$(OUT)/runs/$(i)_wet.h5)

empty :=
space := $(empty) $(empty)
.PHONY: demo sample labels grains assemblies dry-sweep wet-sweep wet-runs bench clean grid-sweep
.DELETE_ON_ERROR:

# ---------------------------------------------------------------------------------- stages
$(OUT)/labels.h5: $(SAMPLE)
	$(BIN)/segment $(TOOLFLAGS) $(SAMPLE) --voxel-size $(VOXEL_SIZE) -o $@

$(OUT)/grains.h5: $(OUT)/labels.h5
	$(BIN)/edt-build $(TOOLFLAGS) $< -o $@

# One assemble-column call writes every member asked for (they share the selection and layout).
$(OUT)/assemblies/series-$(subst $(space),-,$(IDS)).stamp: $(OUT)/grains.h5
	$(BIN)/assemble-column $(TOOLFLAGS) $< --set 'assemble.morphologies=$(MORPH_LIST)' -o $(OUT)/assemblies
	touch $@
$(foreach i,$(IDS),$(OUT)/assemblies/$(i).h5): $(OUT)/assemblies/series-$(subst $(space),-,$(IDS)).stamp

$(OUT)/runs/%_dry.h5: $(OUT)/assemblies/%.h5
	$(BIN)/simulate $(TOOLFLAGS) $< --set simulate.end_time=$(END_TIME) -o $@

$(OUT)/runs/%_wet.h5: $(OUT)/assemblies/%.h5 $(WET_CONFIG)
	$(BIN)/simulate $(TOOLFLAGS) -c $(WET_CONFIG) $< --set simulate.end_time=$(END_TIME) -o $@

$(OUT)/results/runout.csv: $(DRY_RUNS)
	$(BIN)/analyze $(TOOLFLAGS) $^ -o $(OUT)/results

# Dry and wet side by side: one analyze over both (fit.csv gets a dry and a wet row).
$(OUT)/results/wet-sweep.stamp: $(DRY_RUNS) $(WET_RUNS)
	$(BIN)/analyze $(TOOLFLAGS) $(DRY_RUNS) $(WET_RUNS) -o $(OUT)/results
	touch $@

labels: $(OUT)/labels.h5
grains: $(OUT)/grains.h5
assemblies: $(foreach i,$(IDS),$(OUT)/assemblies/$(i).h5)
dry-sweep: $(OUT)/results/runout.csv

wet-sweep: $(OUT)/results/wet-sweep.stamp
wet-runs: $(WET_RUNS)

# The sweep over MPI ranks (tools/sweep, lib/sweep): mpirun starts NP ranks, on this machine or on
# the hosts of MPIRUN_FLAGS (e.g. "--hostfile hosts"); each takes whole runs (CONDITIONS of
# MORPHS) at MPI_THREADS threads and writes $(OUT)/runs/Mxx_{dry,wet}.h5, then rank 0 analyzes
# them into $(OUT)/results: the files of dry-sweep / wet-sweep (bit for bit at the same thread
# count). Finished runs are kept, so a stopped sweep resumes. As root, Open MPI also wants
# OMPI_ALLOW_RUN_AS_ROOT=1 and OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 in the environment.
NP          ?= 2
MPIRUN      ?= mpirun
MPIRUN_FLAGS ?=
MPI_THREADS ?= 1
CONDITIONS  ?= dry wet
comma := ,
.PHONY: mpi-sweep
mpi-sweep: assemblies
	$(MPIRUN) $(MPIRUN_FLAGS) -n $(NP) $(BIN)/sweep -c $(CONFIG) --threads $(MPI_THREADS) \
	  --assemblies $(OUT)/assemblies --morphologies '$(MORPH_LIST)' \
	  --conditions '[$(subst $(space),$(comma),$(strip $(CONDITIONS)))]' --end-time $(END_TIME) \
	  --wet-config $(WET_CONFIG) -o $(OUT)

# A sweep over any settings (tools/sweep --grid): every combination of the GRID values crossed
# with CONDITIONS of MORPHS, over NP ranks as mpi-sweep; each combination's runs in
# $(OUT)/grid/KEY=V/.../runs, then one analyze into $(OUT)/grid/results with a column per key
# (runout.csv, fit.csv, dry_vs_wet.csv) and a fit per condition and combination. GRID holds
# KEY=[V1,V2,...] words (no spaces inside a word), e.g.
#   make -C pipelines grid-sweep MORPHS="1 10 20" CONDITIONS=dry \
#     GRID="scene.material.global_damping=[0,5,10,20] simulate.safety=[0.25,0.5]"
# Finished runs are kept, so a stopped grid sweep resumes.
#
# What sets the dry collapse law (issue 20; bench/dry_law_study.sh lists the families): the
# column's members STUDY_MORPHS run dry for every setting family (FAMILIES, default all) against
# the defaults, over NP ranks; $(OUT)/study/study.csv, study_fit.csv and study.png. Resumable.
STUDY_MORPHS ?= 1 10 20
FAMILIES ?=
.PHONY: dry-law-study
dry-law-study:
	$(MAKE) -f $(firstword $(MAKEFILE_LIST)) MORPHS="$(STUDY_MORPHS)" assemblies
	BIN=$(BIN) CONFIG=$(CONFIG) MORPHS="$(STUDY_MORPHS)" NP=$(NP) THREADS=$(MPI_THREADS) END_TIME=$(END_TIME) \
	  MPIRUN=$(MPIRUN) MPIRUN_FLAGS="$(MPIRUN_FLAGS)" bash $(ROOT)/bench/dry_law_study.sh $(OUT) $(FAMILIES)

GRID ?=
.PHONY: grid-sweep
grid-sweep: assemblies
	@[ -n "$(strip $(GRID))" ] || { echo "grid-sweep: give GRID, e.g. GRID=\"scene.material.global_damping=[0,20]\"" >&2; exit 1; }
	$(MPIRUN) $(MPIRUN_FLAGS) -n $(NP) $(BIN)/sweep -c $(CONFIG) --threads $(MPI_THREADS) \
	  --assemblies $(OUT)/assemblies --morphologies '$(MORPH_LIST)' \
	  --conditions '[$(subst $(space),$(comma),$(strip $(CONDITIONS)))]' --end-time $(END_TIME) \
	  --wet-config $(WET_CONFIG) $(foreach g,$(GRID),--grid '$(g)') -o $(OUT)/grid

# -------------------------------------------------------------------------------------- demo
# The sample is regenerated from its recorded seed and compared with the shipped copy; then the
# reduced sweep (M01, M10, M20, DEMO_END_TIME simulated) runs end to end, two runs at a time, and
# M01 and M20 also in water for DEMO_WET_END_TIME (the start of the wet collapse: the full 0.45 s
# takes about as long as the whole demo per run); analyze then takes the five runs together.
DEMO_END_TIME ?= 0.2
DEMO_WET_END_TIME ?= 0.05
sample: $(OUT)/sample_check.txt
$(OUT)/sample_check.txt: $(ROOT)/data_samples/sand_ct/synth_ct.yaml
	$(BIN)/synth-ct -q -c $< -o $(OUT)/sand_ct
	diff -r $(ROOT)/data_samples/sand_ct/slices $(OUT)/sand_ct/slices
	echo "data_samples/sand_ct regenerated byte-identically from its seed" > $@

demo: sample
	$(MAKE) -f $(firstword $(MAKEFILE_LIST)) -j2 OUT=$(OUT) MORPHS="1 10 20" END_TIME=$(DEMO_END_TIME) THREADS=1 dry-sweep
	$(MAKE) -f $(firstword $(MAKEFILE_LIST)) -j2 OUT=$(OUT) MORPHS="1 20" END_TIME=$(DEMO_WET_END_TIME) THREADS=1 wet-runs
	$(BIN)/analyze $(TOOLFLAGS) $(foreach i,M01 M10 M20,$(OUT)/runs/$(i)_dry.h5) $(foreach i,M01 M20,$(OUT)/runs/$(i)_wet.h5) -o $(OUT)/results
	@echo "demo: results in $(OUT)/results (runout.csv, fit.csv, energy.csv, plots); runs in $(OUT)/runs (wet: + .xdmf for ParaView)"

# The fluid alone on the lid-driven cavity, beside OpenFOAM's icoFoam when installed (bench/).
.PHONY: bench-cfd
bench-cfd:
	@mkdir -p $(OUT)/bench
	BIN=$(BIN) bash $(ROOT)/bench/cavity_vs_icofoam.sh $(OUT)/bench

# The exact EDT against SciPy's distance_transform_edt (when installed); edt-build's per-grain
# pipeline on a sphere and an ellipsoid at 5-40 voxels per diameter against closed forms, with and
# without re-distancing (shape_error.csv); the throughput of segment and edt-build on the sample
# and a generated 256³ scan (issue 3).
.PHONY: bench-edt bench-stages
bench-edt:
	bash $(ROOT)/bench/edt_vs_scipy.sh $(BIN) $(OUT)/bench
	$(BIN)/bench_shape --header > $(OUT)/bench/.shape_error.csv.part
	$(BIN)/bench_shape --redistance 0 >> $(OUT)/bench/.shape_error.csv.part
	mv $(OUT)/bench/.shape_error.csv.part $(OUT)/bench/shape_error.csv
bench-stages:
	bash $(ROOT)/bench/stages.sh $(BIN) $(OUT)/bench

# The DEM (issue 4): throughput on the 288-grain column beside YADE's level-set DEM and LIGGGHTS
# (when installed), time against error, stability stress (bench/dem_bench.sh, bench/README.md).
.PHONY: bench-dem
bench-dem: $(OUT)/grains.h5
	@mkdir -p $(OUT)/bench
	BIN=$(BIN) GRAINS=$(OUT)/grains.h5 WORK=$(OUT)/bench/dem_work bash $(ROOT)/bench/dem_bench.sh $(OUT)/bench

# The same collapse in idem and LIGGGHTS (issue 20): the M20 column without damping, idem's
# analytic spheres against LIGGGHTS' spheres on the same scene, grain by grain
# (bench/dem_cross_code.sh: dem_cross_code.csv and .png; needs liggghts and python3-h5py).
.PHONY: bench-cross
bench-cross: $(OUT)/assemblies/M20.h5
	@mkdir -p $(OUT)/bench
	BIN=$(BIN) ASSEMBLY=$< WORK=$(OUT)/bench/cross_work bash $(ROOT)/bench/dem_cross_code.sh $(OUT)/bench

# CFD-iDEM (issue 7): the settling sphere's time against error, a fixed sphere's wake at Re 100 and 200, and the stability stress
# (bench/coupling_bench.sh, ~23 min on one core), and the wall time of one wet collapse of the
# 288-grain column (bench/wet_collapse.sh, WET_MORPH, default M01; 0.45 s simulated unless
# END_TIME says otherwise).
WET_MORPH ?= M01
.PHONY: bench-coupling bench-wet
bench-coupling:
	@mkdir -p $(OUT)/bench
	BIN=$(BIN) bash $(ROOT)/bench/coupling_bench.sh $(OUT)/bench
bench-wet: $(OUT)/assemblies/$(WET_MORPH).h5
	@mkdir -p $(OUT)/bench
	BIN=$(BIN) THREADS=$(if $(filter 0,$(THREADS)),2,$(THREADS)) END_TIME=$(END_TIME) CONFIG=$(CONFIG) WET_CONFIG=$(WET_CONFIG) \
	  bash $(ROOT)/bench/wet_collapse.sh $< $(OUT)/bench

# simulate decomposed over MPI ranks (issue 8): strong and weak scaling of a 5,000-grain dry column
# on 1 and 2 ranks, bit-for-bit against the 1-rank run, and the cost model projected to 64 and 512
# ranks; the wet tank of $(WET_MORPH) and a box of settling spheres, the DEM in blocks and the
# fluid in z-slabs (bench/mpi_scaling.sh, bench/mpi_wet_scaling.sh: mpi_scaling.csv,
# mpi_cost_model.csv, mpi_poisson.csv, mpi_wet_scaling.csv; MPIRUN as for mpi-sweep).
.PHONY: bench-mpi
bench-mpi: $(OUT)/grains.h5 $(OUT)/assemblies/$(WET_MORPH).h5
	@mkdir -p $(OUT)/bench
	BIN=$(BIN) MPIRUN="$(MPIRUN)" WET_ASSEMBLY=$(OUT)/assemblies/$(WET_MORPH).h5 bash $(ROOT)/bench/mpi_scaling.sh $< $(OUT)/bench

# Real micro-CT scans end to end (issue 17), on the real-like 300³ scan of configs/synth_real.yaml
# (made once in $(OUT)/bench/real-work): edt-build's time against error over
# max_voxels_per_diameter (bench/edt_resolution.sh: edt_resolution.csv), the scan through segment
# and edt-build on 2 and 1 threads (bench/real_scan.sh: real_scan.csv), edt-build per grain beside
# a SciPy EDT + Gaussian script on the sample (bench/edt_build_vs_scipy.sh: edt_build_vs_scipy.csv)
# and segment's matches against the truth beside a scikit-image h-maxima watershed
# (bench/segment_quality.sh: segment_quality.csv). The peers' rows need python3-scipy,
# python3-h5py, python3-skimage (scripts/peer-packages.txt) and are skipped without them.
.PHONY: bench-real
bench-real:
	@mkdir -p $(OUT)/bench
	bash $(ROOT)/bench/edt_resolution.sh $(BIN) $(OUT)/bench
	bash $(ROOT)/bench/real_scan.sh $(BIN) $(OUT)/bench
	bash $(ROOT)/bench/edt_build_vs_scipy.sh $(BIN) $(OUT)/bench
	bash $(ROOT)/bench/segment_quality.sh $(BIN) $(OUT)/bench

# Issue 19's speed goals: whole collapses timed beside their results (bench/collapse_speed.sh:
# collapse_speed.csv; BINS="before=DIR after=DIR" runs two builds interleaved), and the DEM step's
# convergence against the seed-to-seed noise (bench/dem_step_convergence.sh: long, resumable;
# dem_step_convergence.csv and _summary.csv).
.PHONY: bench-speed bench-dem-step
bench-speed: $(OUT)/assemblies/$(WET_MORPH).h5
	@mkdir -p $(OUT)/bench
	BIN=$(BIN) ASSEMBLIES=$< THREADS=$(if $(filter 0,$(THREADS)),2,$(THREADS)) END_TIME=$(END_TIME) CONFIG=$(CONFIG) \
	  WET_CONFIG=$(WET_CONFIG) $(if $(BINS),BINS="$(BINS)") bash $(ROOT)/bench/collapse_speed.sh $(OUT)/bench
bench-dem-step: $(OUT)/grains.h5
	@mkdir -p $(OUT)/bench
	BIN=$(BIN) GRAINS=$< END_TIME=$(END_TIME) CONFIG=$(CONFIG) bash $(ROOT)/bench/dem_step_convergence.sh $(OUT)/bench

bench: bench-cfd bench-edt bench-stages bench-dem bench-cross bench-coupling bench-wet bench-mpi bench-real bench-speed bench-dem-step
	@echo "bench: CSV files in $(OUT)/bench"

clean:
	rm -rf $(OUT)
