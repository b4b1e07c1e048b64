#!/usr/bin/env bash
# check-layers.sh must fail on an upward include and name it: a tiny tree with one
# block that includes the learning layer.
set -euo pipefail
script=$1
tree=$(mktemp -d)
trap 'rm -rf "$tree"' EXIT
mkdir -p "$tree/systems/control" "$tree/learning/rl"
printf '#pragma once\n' > "$tree/learning/rl/ppo_trainer.h"
printf '#pragma once\n#include "safedock/systems/control/policy.h"\n' > "$tree/systems/control/ok.h"
printf '#pragma once\n\n#include "safedock/learning/rl/ppo_trainer.h"\n' > "$tree/systems/control/bad.h"
if out=$(bash "$script" "$tree" 2>&1); then
  echo "check-layers accepted an upward include:"; echo "$out"; exit 1
fi
grep -q 'systems/control/bad.h:3 includes safedock/learning/rl/ppo_trainer.h' <<<"$out" || { echo "$out"; exit 1; }
if grep -q 'ok.h' <<<"$out"; then echo "check-layers flagged a legal include:"; echo "$out"; exit 1; fi
rm "$tree/systems/control/bad.h"
bash "$script" "$tree"
# A private header under internal/ may include a heavy library; a public one may not,
# and an internal header's safedock includes still go down the layers.
mkdir -p "$tree/common/internal"
printf '#pragma once\n#include <yaml-cpp/yaml.h>\n' > "$tree/common/internal/reader.h"
bash "$script" "$tree"
printf '#pragma once\n#include <yaml-cpp/yaml.h>\n' > "$tree/common/public.h"
if out=$(bash "$script" "$tree" 2>&1); then
  echo "check-layers accepted yaml-cpp in a public header:"; echo "$out"; exit 1
fi
grep -q 'common/public.h:2 is a public header' <<<"$out" || { echo "$out"; exit 1; }
if grep -q 'internal/reader.h' <<<"$out"; then echo "check-layers flagged a private header:"; echo "$out"; exit 1; fi
rm "$tree/common/public.h"
printf '#pragma once\n#include "safedock/systems/control/policy.h"\n' > "$tree/common/internal/up.h"
if out=$(bash "$script" "$tree" 2>&1); then
  echo "check-layers accepted an upward include from internal/:"; echo "$out"; exit 1
fi
grep -q 'common/internal/up.h:2 includes safedock/systems/control/policy.h' <<<"$out" || { echo "$out"; exit 1; }
# The Python layer: python/ may include public headers, not private ones; no other
# folder may include pybind11.
rm "$tree/common/internal/up.h"
mkdir -p "$tree/python/src"
printf '#include <pybind11/pybind11.h>\n#include "safedock/systems/control/policy.h"\n' > "$tree/python/src/ok.cc"
bash "$script" "$tree"
printf '#include "safedock/common/internal/reader.h"\n' > "$tree/python/src/private.cc"
if out=$(bash "$script" "$tree" 2>&1); then
  echo "check-layers accepted a private header in python/:"; echo "$out"; exit 1
fi
grep -q 'python/src/private.cc:1:.*includes a private header' <<<"$out" || { echo "$out"; exit 1; }
rm "$tree/python/src/private.cc"
printf '#pragma once\n#include <pybind11/pybind11.h>\n' > "$tree/systems/control/py.h"
if out=$(bash "$script" "$tree" 2>&1); then
  echo "check-layers accepted pybind11 in the library:"; echo "$out"; exit 1
fi
grep -q 'systems/control/py.h:2:.*includes pybind11' <<<"$out" || { echo "$out"; exit 1; }
