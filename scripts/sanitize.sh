#!/usr/bin/env bash
# Builds throwkit with sanitizers and runs the test suite under them (issue 24).
#
#   scripts/sanitize.sh                 ASan + UBSan in build-asan, every test
#   scripts/sanitize.sh thread          TSan in build-tsan (the threaded hedgehog build)
#   scripts/sanitize.sh address,undefined -R 'Registry|InputFile'   a ctest subset
#
# Extra arguments go to ctest. Prints the wall time of the build and of the tests. Exit status:
# ctest's (non-zero on any sanitizer report: halt_on_error / -fno-sanitize-recover).
set -euo pipefail
cd "$(dirname "$0")/.."
san="${1:-address,undefined}"
[[ $# -gt 0 ]] && shift
case "$san" in
  thread) dir=build-tsan ;;
  *) dir=build-asan ;;
esac
jobs="${JOBS:-2}"
launcher=()
command -v ccache > /dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
t0=$(date +%s)
CCACHE_BASEDIR="${CCACHE_BASEDIR:-$PWD}" cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DTHROWKIT_SANITIZE="$san" "${launcher[@]}"
CCACHE_BASEDIR="${CCACHE_BASEDIR:-$PWD}" cmake --build "$dir" -j"$jobs"
t1=$(date +%s)
# detect_leaks=0: plugin libraries stay loaded on purpose (the registry is never destroyed);
# MuJoCo and urdfdom keep static allocations. ODR checks are off: plugins share the core's types.
export ASAN_OPTIONS="${ASAN_OPTIONS:-halt_on_error=1:detect_leaks=0:detect_odr_violation=0:abort_on_error=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}"
export TSAN_OPTIONS="${TSAN_OPTIONS:-halt_on_error=1:second_deadlock_stack=1}"
status=0
ctest --test-dir "$dir" -j"$jobs" --output-on-failure --timeout 3000 "$@" || status=$?
t2=$(date +%s)
echo "sanitize.sh ($san): build $((t1 - t0)) s, tests $((t2 - t1)) s, ctest exit $status"
exit "$status"
