#!/usr/bin/env bash
# Fuzzes the file readers with libFuzzer: builds tests/fuzz/'s targets with clang,
# ASan and UBSan (SAFEDOCK_FUZZ; the library and the targets only) in build-fuzz/,
# then runs each for SECONDS (default 30) from its seed corpus tests/fuzz/corpus/<reader>/.
# Fails on any finding (crash, sanitizer report, leak, an exception the reader does not
# document, an input running over 10 s); libFuzzer leaves the input in
# build-fuzz/artifacts/. New inputs go to build-fuzz/corpus/<reader>/, never the repo.
#   scripts/fuzz.sh [SECONDS]     SAFEDOCK_FUZZ_BUILD_DIR, SAFEDOCK_FUZZ_JOBS override the defaults
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-30}
build_dir=${SAFEDOCK_FUZZ_BUILD_DIR:-build-fuzz}
jobs=${SAFEDOCK_FUZZ_JOBS:-$(nproc)}
case "$seconds" in ''|*[!0-9]*) echo "fuzz: SECONDS must be a whole number, got '$seconds'" >&2; exit 2 ;; esac

bash scripts/install-deps.sh
build_start=$(date +%s)
# -O1 with line tables: fast to build, sanitizer reports name file and line.
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_CXX_FLAGS_RELEASE="-O1 -gline-tables-only" -DSAFEDOCK_FUZZ=ON \
  -DSAFEDOCK_BUILD_TESTS=OFF -DSAFEDOCK_BUILD_BENCH=OFF -DSAFEDOCK_BUILD_APPS=OFF >/dev/null
cmake --build "$build_dir" -j"$jobs" --target fuzz_targets
echo "fuzz: built the targets in $(( $(date +%s) - build_start )) s"

readers=()
for source in tests/fuzz/*_fuzz.cc; do readers+=("$(basename "$source" _fuzz.cc)"); done
mkdir -p "$build_dir/artifacts"
failed=()
for reader in "${readers[@]}"; do
  target="$build_dir/tests/fuzz/${reader}_fuzz"
  corpus="$build_dir/corpus/$reader"
  log="$build_dir/artifacts/$reader.log"
  mkdir -p "$corpus"
  echo "fuzz: $reader for $seconds s (corpus tests/fuzz/corpus/$reader, log $log)"
  if UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 "$target" -seed=1 -max_total_time="$seconds" -timeout=10 \
       -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$build_dir/artifacts/$reader-" \
       "$corpus" "tests/fuzz/corpus/$reader" >"$log" 2>&1; then
    runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")
    echo "fuzz: $reader: ${runs:-?} inputs, no finding"
  else
    echo "fuzz: $reader: FINDING (the end of $log follows; the input is in $build_dir/artifacts/$reader-*)"
    tail -n 40 "$log"
    failed+=("$reader")
  fi
done
if [ ${#failed[@]} -ne 0 ]; then
  echo "fuzz: findings in ${failed[*]}" >&2
  exit 1
fi
echo "fuzz: ${#readers[@]} targets, $seconds s each, no finding"
