#!/usr/bin/env bash
# Quick start 1: set up, build and run the main job (the training experiment) with its built-in defaults.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
"${SAFEDOCK_BUILD_DIR:-build}/bin/safedock" experiment "$@"  # --out defaults to results/experiment
