#!/usr/bin/env bash
# Quick start 1: set up, build and run the main job with its built-in default scenario.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
"${SAFEDOCK_BUILD_DIR:-build}/bin/safedock" simulate --out results/simulate "$@"
