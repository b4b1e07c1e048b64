#!/usr/bin/env bash
# Data-parallel training from 1 to 2 MPI ranks on this machine: `safedock train` on the
# default configuration (67 environments x 60 steps, [256, 256] networks), each layout
# for ITERATIONS iterations, printing per layout the median iteration time (collect_s +
# update_s of progress.csv), its collect and update parts, and the command's wall time.
# Usage: bench/train_scaling.sh [ITERATIONS=6] [BUILD=build]
# (docs/performance.md quotes its output; run it on a quiet machine.)
set -euo pipefail
iterations=${1:-6}
build=${2:-build}
safedock="$build/bin/safedock"
mpirun=(mpirun --oversubscribe)
if [ "$(id -u)" -eq 0 ]; then mpirun+=(--allow-run-as-root); fi
work=$(mktemp -d /tmp/train_scaling.XXXXXX)
trap 'rm -rf "$work"' EXIT
# Evaluations only before and after (so the iterations are what is timed).
printf 'evaluate_every: 0\n' > "$work/config.yaml"

# Median of column $2 (+ column $3 if given) over the data rows of CSV $1.
median() {
  awk -F, -v a="$2" -v b="${3:-}" 'NR == 1 { for (i = 1; i <= NF; ++i) col[$i] = i; next }
    { v = $col[a]; if (b != "") v += $col[b]; print v }' "$1" | sort -g |
    awk '{ x[NR] = $1 } END { if (NR % 2) print x[(NR + 1) / 2]; else print (x[NR / 2] + x[NR / 2 + 1]) / 2 }'
}

run() {  # label, threads, launcher and safedock
  local label=$1 threads=$2; shift 2
  local out="$work/$label"
  local start end
  start=$(date +%s.%N)
  "$@" train --threads "$threads" --config "$work/config.yaml" --iterations "$iterations" --out "$out" > "$out.log" 2>&1 ||
    { cat "$out.log" >&2; exit 1; }
  end=$(date +%s.%N)
  printf '| %-24s | %8.3f | %8.3f | %8.3f | %8.1f |\n' "$label" \
    "$(median "$out/progress.csv" collect_s update_s)" "$(median "$out/progress.csv" collect_s)" \
    "$(median "$out/progress.csv" update_s)" "$(awk -v a="$start" -v b="$end" 'BEGIN { print b - a }')"
}

echo "| layout | iteration [s] | collect [s] | update [s] | command wall [s] |"
echo "|---|---:|---:|---:|---:|"
run "1 process x 1 thread" 1 "$safedock"
run "1 process x 2 threads" 2 "$safedock"
run "2 ranks x 1 thread" 1 "${mpirun[@]}" -np 2 "$safedock"
# The runs must agree (data-parallel training is bit-identical).
for l in "1 process x 2 threads" "2 ranks x 1 thread"; do
  cmp -s "$work/1 process x 1 thread/evaluation.csv" "$work/$l/evaluation.csv" ||
    { echo "train_scaling: $l's evaluation.csv differs from one process's" >&2; exit 1; }
done
echo "(evaluation.csv identical in all layouts; $iterations iterations each; load before: $(cut -d' ' -f1-3 /proc/loadavg))"
