#!/usr/bin/env bash
# Every test: installs what is needed, builds everything (library, CLI, tests, benchmarks),
# runs ctest and checks catkin's test results. Exits non-zero when any test fails.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
"${SIL_ROOT}/scripts/deps.sh"
sil_configure_and_build all tests
rm -rf "${SIL_BUILD}/test_results"
cd "${SIL_BUILD}"
status=0
ctest --output-on-failure || status=1
catkin_test_results "${SIL_BUILD}/test_results" || status=1
exit ${status}
