#!/usr/bin/env bash
# The whole test suite under AddressSanitizer and UndefinedBehaviorSanitizer
# (-DSAFEDOCK_SANITIZE=ON, GCC) in build-asan/: too long for CI, so it is run before
# each merge into main and before stopping work on a branch (docs/testing.md).
# Extra arguments go to cmake's configure step.
set -euo pipefail
cd "$(dirname "$0")/.."
export SAFEDOCK_BUILD_DIR=${SAFEDOCK_BUILD_DIR:-build-asan}
start=$(date +%s)
bash scripts/test.sh -DSAFEDOCK_SANITIZE=ON "$@"
echo "sanitize: the suite passed under ASan and UBSan in $(( $(date +%s) - start )) s ($SAFEDOCK_BUILD_DIR)"
