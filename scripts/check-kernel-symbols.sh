#!/usr/bin/env bash
# Checks that each instruction-set-specific kernel object exports only its table
# function (safedock::nn::detail::DenseKernels*) and symbols of its own renamed
# Eigen namespace (safedock_eigen_*): anything else (a std:: template, say) could be
# merged by the linker with the baseline build's copy and run AVX code on a CPU
# without AVX, or the reverse. Usage: check-kernel-symbols.sh OBJECT...
set -euo pipefail
status=0
for object in "$@"; do
  leaked=$(nm -C --defined-only --extern-only "$object" | cut -d' ' -f3- |
           grep -v -E '^safedock::nn::detail::DenseKernels[A-Za-z0-9_]+\(\)$|safedock_eigen_|^DW\.ref\.__gxx_personality_v0$' || true)
  if [ -n "$leaked" ]; then
    echo "check-kernel-symbols: $object exports symbols outside its private namespace:" >&2
    echo "$leaked" >&2
    status=1
  else
    echo "check-kernel-symbols: $object: ok ($(nm --defined-only --extern-only "$object" | wc -l) symbols)"
  fi
done
exit $status
