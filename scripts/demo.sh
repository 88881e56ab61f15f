#!/usr/bin/env bash
# Installs dependencies, builds idem and runs the main job on data_samples/ (pipelines/Makefile,
# target demo). Results land in out/demo (or OUT=...).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh
make -C pipelines demo OUT="${OUT:-$PWD/out/demo}"
