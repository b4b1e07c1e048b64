#!/usr/bin/env bash
# catch_discover_tests splits a Catch2 test name at ';' into names that match no test
# case, and Catch2 exits 0 when no test case matches: such a test would never run
# under ctest, yet pass. Prints every TEST_CASE name with a ';' and exits 1 if any.
# Usage: check_test_names.sh TESTS_DIR
set -euo pipefail
hits=$(grep -rn --include='*.cc' -E 'TEST_CASE\("[^"]*;' "${1:?usage: check_test_names.sh TESTS_DIR}" || true)
if [ -n "$hits" ]; then
  echo "check_test_names: a ';' in a test name splits it under ctest (the case never runs):" >&2
  echo "$hits" >&2
  exit 1
fi
echo "check_test_names: no test name holds a ';'"
