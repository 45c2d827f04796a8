#!/usr/bin/env bash
# Runs one libFuzzer target of fuzz/ (built with clang, ASan + UBSan, in build-fuzz/) for a
# given time, starting from its seed corpus fuzz/corpus/TARGET/ (read, never written) and the
# inputs earlier runs found (build-fuzz/fuzz/corpus/TARGET/). A crash, a sanitizer report, a
# timeout or running out of memory stops it with the input in build-fuzz/fuzz/artifacts/
# TARGET/ and exit status 1: reproduce with `build-fuzz/devel/lib/stand_in_line/TARGET_fuzz
# FILE`. Runs at nice 19 so that other builds on the machine keep their cores.
#
#   bash scripts/fuzz.sh TARGET SECONDS [libFuzzer options, e.g. -jobs=2]
#   bash scripts/fuzz.sh --smoke [SECONDS]   every target over its seeds, then SECONDS (default 5)
#   bash scripts/fuzz.sh --list              the targets
#   SIL_FUZZ_NO_BUILD=1 bash scripts/fuzz.sh TARGET SECONDS   without building first
# An input that runs longer than SIL_FUZZ_TIMEOUT seconds (default 1200: libFuzzer counts wall
# time, and at nice 19 on a busy machine a 0.2 s input took 11 s) is reported as a hang.
#
# Targets: options scenario scene camera_info map people_json image (fuzz/<target>_fuzz.cpp).
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
SIL_BUILD="${SIL_ROOT}/build-fuzz"
targets=$(cd "${SIL_ROOT}/fuzz" && ls -- *_fuzz.cpp | sed 's/_fuzz\.cpp$//')

usage() { sed -n '2,17p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//' >&2; exit 2; }
[[ $# -ge 1 ]] || usage
if [[ "$1" == "--list" ]]; then echo "${targets}"; exit 0; fi

# SIL_FUZZ_NO_BUILD=1: run what is built (several targets at once share one build dir).
build() {
  [[ -n "${SIL_FUZZ_NO_BUILD:-}" ]] && return 0
  CC=clang CXX=clang++ SIL_CMAKE_ARGS="-DSIL_FUZZ=ON" sil_configure_and_build "$@"
}

# One run: TARGET SECONDS [options...]; returns libFuzzer's status.
run() {
  local target="$1" seconds="$2"
  shift 2
  local exe="${SIL_BUILD}/devel/lib/stand_in_line/${target}_fuzz"
  local work="${SIL_BUILD}/fuzz/corpus/${target}" artifacts="${SIL_BUILD}/fuzz/artifacts/${target}/"
  mkdir -p "${work}" "${artifacts}"
  # Leaks are not findings here (libFuzzer would report every cached static); UBSan is fatal.
  ASAN_OPTIONS="detect_leaks=0:allocator_may_return_null=1" \
    UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1" \
    nice -n 19 "${exe}" -max_total_time="${seconds}" -timeout="${SIL_FUZZ_TIMEOUT:-1200}" -rss_limit_mb=2048 \
    -artifact_prefix="${artifacts}" -print_final_stats=1 "$@" \
    "${work}" "${SIL_ROOT}/fuzz/corpus/${target}"
}

if [[ "$1" == "--smoke" ]]; then
  seconds="${2:-5}"
  build $(for t in ${targets}; do echo "${t}_fuzz"; done)
  for t in ${targets}; do
    echo "fuzz.sh: ${t} for ${seconds} s"
    run "${t}" "${seconds}" > "${SIL_BUILD}/logs/fuzz_${t}.log" 2>&1 ||
      { tail -40 "${SIL_BUILD}/logs/fuzz_${t}.log"; echo "fuzz.sh: ${t} found a failure" >&2; exit 1; }
    grep -E '^stat::number_of_executed_units' "${SIL_BUILD}/logs/fuzz_${t}.log" || true
  done
  echo "fuzz.sh: every target ran clean"
  exit 0
fi

[[ $# -ge 2 ]] || usage
target="$1"
seconds="$2"
shift 2
grep -qx "${target}" <<<"${targets}" || { echo "fuzz.sh: no target '${target}' (${targets//$'\n'/ })" >&2; exit 2; }
build "${target}_fuzz"
run "${target}" "${seconds}" "$@"
