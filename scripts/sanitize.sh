#!/usr/bin/env bash
# The core, the simulator and the CLI built with AddressSanitizer + UndefinedBehaviorSanitizer
# (gcc, the compiler of scripts/test.sh, so that every seeded outcome the gtests assert is the
# one they were written against; build-sanitize/, no ROS target), then: every gtest that links
# no ROS (test/*/ but test/ros/), each fuzz target's replay over its seed corpus
# (<target>_replay, the same LLVMFuzzerTestOneInput without libFuzzer), and a short batch of
# trials and a coffee run through the sanitized `sil`. Any sanitizer report fails the run, and
# so does any failing assertion. .ci/run runs it after scripts/test.sh (bench/RESULTS.md: 1692 s
# alone from a clean clone, without ccache).
#
# Fuzzing itself (libFuzzer, clang) is scripts/fuzz.sh, in build-fuzz/: `--fuzz-smoke [S]` here
# also runs `fuzz.sh --smoke S` (a second, clang build).
#
#   bash scripts/sanitize.sh                  build, gtests, replays, trials
#   bash scripts/sanitize.sh --fuzz-smoke [S] and every fuzz target for S s (default 3)
#   SIL_SANITIZE_GTEST_FILTER=PATTERN          a gtest --gtest_filter for each suite (debugging)
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
SIL_BUILD="${SIL_ROOT}/build-sanitize"
fuzz_smoke=""
case "${1:-}" in
  "") ;;
  --fuzz-smoke) fuzz_smoke="${2:-3}" ;;
  -h | --help) sed -n '2,16p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
  *) echo "sanitize.sh: unknown argument '$1' (--help)" >&2; exit 2 ;;
esac
start=$(date +%s)
# A build dir configured by clang (this script's earlier form) cannot switch compiler in place.
if grep -qs '^CMAKE_CXX_COMPILER:.*clang' "${SIL_BUILD}/CMakeCache.txt"; then rm -rf "${SIL_BUILD}"; fi

gtests=$(cd "${SIL_ROOT}/test" && find . -name '*_test.cpp' -not -path './ros/*' -printf '%f\n' |
  sed 's/\.cpp$//' | sort)
replays=$(cd "${SIL_ROOT}/fuzz" && ls -- *_fuzz.cpp | sed 's/\.cpp$/_replay/')
echo "sanitize.sh: building sil, $(wc -w <<<"${gtests}") gtests and $(wc -w <<<"${replays}") fuzz replays in ${SIL_BUILD}"
# shellcheck disable=SC2086
CC=gcc CXX=g++ SIL_CMAKE_ARGS="-DSIL_SANITIZE=ON -DSIL_FUZZ=OFF" \
  sil_configure_and_build sil ${gtests} ${replays}
echo "sanitize.sh: built in $(($(date +%s) - start)) s"

# Every finding is fatal; leaks count (suppressed: third-party caches, fuzz/lsan.supp).
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:strict_string_checks=1:detect_stack_use_after_return=1"
export LSAN_OPTIONS="suppressions=${SIL_ROOT}/fuzz/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
[[ -n "${SIL_SANITIZE_GTEST_FILTER:-}" ]] && export GTEST_FILTER="${SIL_SANITIZE_GTEST_FILTER}"
status=0
cd "${SIL_BUILD}"
names="$(tr '\n' '|' <<<"${gtests}")$(tr '\n' '|' <<<"${replays}" | sed 's/|$//')"
regex="^(_ctest_stand_in_line_gtest_)?(${names})\$"
t0=$(date +%s)
ctest -j"$(nproc)" --output-on-failure -R "${regex}" || status=1
echo "sanitize.sh: gtests and replays in $(($(date +%s) - t0)) s"

sil="${SIL_BUILD}/devel/lib/stand_in_line/sil"
out="${SIL_BUILD}/logs/sanitize_trials"
rm -rf "${out}"
mkdir -p "${out}"
t0=$(date +%s)
# Two line trials in parallel (threads: the trials' shared state under ASan), a coffee run.
"${sil}" trials --scenario "${SIL_ROOT}/data/scenarios/straight_2.yaml" --trials 2 --jobs 2 \
  --json "${out}/straight_2.json" > "${out}/straight_2.log" 2>&1 || {
  rc=$?; [[ ${rc} -eq 3 ]] || { tail -40 "${out}/straight_2.log"; status=1; }; }
"${sil}" coffee-run --scenario "${SIL_ROOT}/data/scenarios/coffee_short.yaml" \
  > "${out}/coffee_short.log" 2>&1 || {
  rc=$?; [[ ${rc} -eq 3 ]] || { tail -40 "${out}/coffee_short.log"; status=1; }; }
if grep -l "ERROR: AddressSanitizer\|runtime error:\|ERROR: LeakSanitizer" "${out}"/*.log; then
  status=1
fi
tail -n 1 "${out}/straight_2.log"
tail -n 1 "${out}/coffee_short.log" | cut -c1-120
echo "sanitize.sh: trials in $(($(date +%s) - t0)) s"

if [[ -n "${fuzz_smoke}" ]]; then
  t0=$(date +%s)
  bash "${SIL_ROOT}/scripts/fuzz.sh" --smoke "${fuzz_smoke}" || status=1
  echo "sanitize.sh: fuzz smoke in $(($(date +%s) - t0)) s"
fi
echo "sanitize.sh: $(($(date +%s) - start)) s wall in all; $([[ ${status} -eq 0 ]] && echo clean || echo FAILED)"
exit ${status}
