# Project-wide settings shared by every stage of the pipelines (pipelines/Makefile passes it
# with -c). Each tool checks its own sections and accepts the others. Print what a tool will
# use, defaults included, with:  build/bin/TOOL -c configs/project.yaml --print-config
synth_ct:
  seed: 1
