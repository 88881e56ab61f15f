#!/usr/bin/env bash
# Installs dependencies, builds idem and runs the test suite with CTest.
# Usage: scripts/test.sh          the default suite (unit and CLI tests; slow validations excluded)
#        scripts/test.sh --all    everything, the slow validations included
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh
select=(-LE slow)
[ "${1:-}" = "--all" ] && select=()
ctest --test-dir build --output-on-failure -j "$(nproc)" "${select[@]}"
