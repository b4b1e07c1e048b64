#!/usr/bin/env bash
# Checks that every include of the library goes down the layers of
# docs/architecture.md: for each source file under common/, systems/, diagrams/,
# planning/ and learning/, every "safedock/..." include must start with one of the
# prefixes its folder may use (the table below, the same as the architecture doc's),
# and no public header may include a heavy library (SUNDIALS, Boost, yaml-cpp,
# CLI11, OMPL, Ipopt, FCL, nlohmann-json, MPI, pybind11/Python). Headers under an `internal/` folder are
# private (not installed): their includes are layer-checked, the heavy ones allowed. apps/, bench/ and tests/ may use
# everything. python/ (the Python module) sits on top: it may include every public header but no
# private (internal/) one, since it builds against the installed interface, and only
# python/ may include pybind11 or Python.h: nothing depends on the Python layer. Prints each offending include as file:line and exits 1 if any.
# Usage: check-layers.sh [SOURCE_DIR]
set -euo pipefail
root=${1:-$(cd "$(dirname "$0")/.." && pwd)}
cd "$root"

# folder (longest match wins) -> the prefixes it may include, below "safedock/".
# A prefix ending in ".h" allows one header.
declare -A allowed=(
  [common]="common/"
  [common/internal]="common/"
  [common/trajectories]="common/"
  [systems/framework]="common/ systems/framework/"
  [systems/primitives]="common/ systems/framework/ systems/primitives/"
  [systems/satellite]="common/ systems/framework/ systems/primitives/ systems/satellite/"
  [systems/pendulum]="common/ systems/framework/ systems/primitives/ systems/pendulum/"
  [systems/control]="common/ systems/framework/ systems/primitives/ systems/control/"
  [systems/docking]="common/ systems/"
  [diagrams]="common/ systems/framework/ diagrams/diagram diagrams/simulator diagrams/open_loop diagrams/integrators/"
  [diagrams/integrators]="common/ systems/framework/ diagrams/simulator_config.h diagrams/integrators/"
  [diagrams/docking]="common/ systems/ diagrams/"
  [planning]="common/ systems/framework/ systems/primitives/ systems/control/ systems/satellite/ planning/"
  [planning/docking]="common/ systems/ diagrams/ planning/"
  [learning/nn]="learning/nn/"
  [learning/rl]="common/ learning/nn/ learning/rl/ learning/environments/environment.h learning/environments/vector_environment.h"
  [learning/environments]="common/ systems/framework/ diagrams/diagram diagrams/simulator learning/nn/ learning/environments/"
  [learning/pendulum]="common/ systems/framework/ systems/primitives/ systems/pendulum/ diagrams/diagram learning/nn/ learning/rl/ learning/environments/ learning/pendulum/"
  [learning/docking]="common/ systems/ diagrams/ learning/nn/ learning/rl/ learning/environments/ learning/docking/"
)
heavy='^#include <(sundials|cvode|arkode|nvector|sunmatrix|sunlinsol|boost/|yaml-cpp/|CLI/|ompl/|coin/|Ip[A-Z]|fcl/|nlohmann/|mpi\.h>|pybind11/|Python\.h>)'

folder_of() {  # the longest key of `allowed` that is a folder prefix of $1
  local dir best=""
  dir=$(dirname "$1")
  for key in "${!allowed[@]}"; do
    if [[ "$dir" == "$key" || "$dir" == "$key"/* ]] && [ ${#key} -gt ${#best} ]; then best=$key; fi
  done
  echo "$best"
}

status=0
checked=0
while IFS= read -r file; do
  folder=$(folder_of "$file")
  if [ -z "$folder" ]; then
    echo "check-layers: $file: its folder has no row in the layer table (scripts/check-layers.sh)" >&2
    status=1
    continue
  fi
  checked=$((checked + 1))
  while IFS=: read -r line target; do
    ok=0
    for prefix in ${allowed[$folder]}; do
      if [[ "$target" == "$prefix"* ]]; then ok=1; break; fi
    done
    if [ $ok -eq 0 ]; then
      echo "check-layers: $file:$line includes safedock/$target; $folder/ may include only: ${allowed[$folder]}" >&2
      status=1
    fi
  done < <(grep -n -o -E '^#include "safedock/[^"]+"' "$file" | sed -E 's/^([0-9]+):#include "safedock\/([^"]+)"/\1:\2/')
  if [[ "$file" == *.h ]] && [ "$(basename "$file")" != sundials_support.h ] && [[ "/$file" != */internal/* ]]; then
    while IFS= read -r hit; do
      echo "check-layers: $file:${hit%%:*} is a public header and includes a private dependency: ${hit#*:}" >&2
      status=1
    done < <(grep -n -E "$heavy" "$file" || true)
  fi
done < <(find $(ls -d common systems diagrams planning learning 2>/dev/null) -type f \( -name '*.h' -o -name '*.cc' \) | sort)

# MPI lives in one file of the command: apps/mpi_session.cc (docs/cluster.md).
while IFS= read -r hit; do
  echo "check-layers: $hit includes MPI; only apps/mpi_session.cc may (the rest sees apps/mpi_session.h)" >&2
  status=1
done < <(grep -rn -E '^#include <mpi\.h>' --include='*.h' --include='*.cc' $(ls -d common systems diagrams planning learning apps bench 2>/dev/null) | grep -v '^apps/mpi_session.cc:' || true)

# The Python layer (python/): public headers only; pybind11 and Python.h nowhere else.
if [ -d python ]; then
  while IFS= read -r hit; do
    echo "check-layers: $hit includes a private header; python/ may include only installed (public) headers" >&2
    status=1
  done < <(grep -rn -E '^#include "safedock/([^"]+/)?internal/' --include='*.h' --include='*.cc' python || true)
fi
while IFS= read -r hit; do
  echo "check-layers: $hit includes pybind11 or Python; only python/ may (nothing depends on the Python layer)" >&2
  status=1
done < <(grep -rn -E '^#include <(pybind11/|Python\.h>)' --include='*.h' --include='*.cc' $(ls -d common systems diagrams planning learning apps bench tests 2>/dev/null) || true)

if [ $checked -eq 0 ]; then
  echo "check-layers: no sources found under $root" >&2
  exit 1
fi
[ $status -eq 0 ] && echo "check-layers: $checked files, every include goes down the layers"
exit $status
