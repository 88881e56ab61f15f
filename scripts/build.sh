#!/usr/bin/env bash
# Installs missing Debian packages, then configures and builds idem (Release) in build/.
# Usage: scripts/build.sh [extra cmake arguments], e.g. -DIDEM_SANITIZE=address,undefined
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release "$@" >build-configure.log 2>&1 || { cat build-configure.log; exit 1; }
cmake --build build -j "$(nproc)"
