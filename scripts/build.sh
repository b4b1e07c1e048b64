#!/usr/bin/env bash
# Installs missing dependencies, configures and builds safedock in build/ (Release).
# Extra arguments go to cmake's configure step, e.g. -DSAFEDOCK_SANITIZE=ON.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
BUILD_DIR=${SAFEDOCK_BUILD_DIR:-build}
cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release "$@"
cmake --build "$BUILD_DIR" -j"$(nproc)"
