#!/usr/bin/env bash
# Builds throwkit with sanitizers and runs tests under them (issue 24; docs/reliability.md).
#
#   scripts/sanitize.sh                       ASan + UBSan in build-asan, every target, every test
#   scripts/sanitize.sh thread                TSan in build-tsan, every target, every test
#   scripts/sanitize.sh address,undefined -R 'Registry|InputFile'   a ctest subset (extra args go to ctest)
#   SUBSET=1 scripts/sanitize.sh              the short subset: only the targets and tests below
#   SUBSET=1 scripts/sanitize.sh thread       (ASan+UBSan: readers, fuzz, CLI, cache, server,
#                                             conformance; TSan: the threaded hedgehog build, the
#                                             service, the server and the planner, then
#                                             `throwkit build hedgehog` with 4 threads and a fresh
#                                             cache folder)
#
# Environment: JOBS (build and ctest jobs, default 2); NICE (nice level of the build and the tests,
# default 0); SEED_CACHE (a test cache folder, e.g. build/test_cache, copied into the sanitizer
# build's test cache first so that the hedgehog and BRTs are not rebuilt under the sanitizer: the
# files are content-addressed and validated on load, so a copy is safe); FUZZ_SECONDS (the fuzz
# budget per target under the sanitizer, default 3); TARGETS (build only these targets, e.g.
# TARGETS=test_fuzz with -R '^(Fuzz|FuzzRegression)\.'). Prints the wall time of the build and of the
# tests. Exit status: ctest's (non-zero on any sanitizer report: halt_on_error / abort_on_error /
# -fno-sanitize-recover).
set -euo pipefail
cd "$(dirname "$0")/.."
san="${1:-address,undefined}"
[[ $# -gt 0 ]] && shift
case "$san" in
  thread) dir=build-tsan ;;
  *) dir=build-asan ;;
esac
jobs="${JOBS:-2}"
nice_cmd=(nice -n "${NICE:-0}")
launcher=()
command -v ccache > /dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)

targets=()
regex=()
if [[ -n "${SUBSET:-}" ]]; then
  if [[ "$san" == thread ]]; then
    targets=(test_hedgehog_build test_service test_serve_cli test_planner test_fuzz_service)
    regex=(-R '^(HedgehogBuild|Service|ServeCli|PlanCli|PlanTargetsCli|Planner|PlannerStatus|ServiceFuzz)\.')
  else
    targets=(throwkit throwkit-conformance test_fuzz test_input_files test_config test_robot_model
             test_object_model test_cache test_brt_cache test_registry test_cli_args test_service test_fuzz_service
             test_serve_cli test_hedgehog_build test_mounting_surface)
    regex=(-R '^(Fuzz|FuzzRegression|ServiceFuzz|InputFile|Config|YamlReader|RobotModel|RobotModelErrors|ObjectModel|Cache|Hasher|BrtCache|BrtCacheKey|BrtPollen|FlightDrag|Registry|RegistryCli|CliArgs|Service|PlanCli|PlanTargetsCli|ServeCli|HedgehogBuild|MountingSurface|PlannerQuery)\.|^conformance\.')
  fi
fi

# TARGETS="a b": build only these targets (and what they need), e.g. TARGETS=test_fuzz
[[ -n "${TARGETS:-}" ]] && read -r -a targets <<< "$TARGETS"

t0=$(date +%s)
CCACHE_BASEDIR="${CCACHE_BASEDIR:-$PWD}" cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DTHROWKIT_SANITIZE="$san" "${launcher[@]}"
if [[ ${#targets[@]} -gt 0 ]]; then
  CCACHE_BASEDIR="${CCACHE_BASEDIR:-$PWD}" "${nice_cmd[@]}" cmake --build "$dir" -j"$jobs" --target "${targets[@]}"
else
  CCACHE_BASEDIR="${CCACHE_BASEDIR:-$PWD}" "${nice_cmd[@]}" cmake --build "$dir" -j"$jobs"
fi
t1=$(date +%s)
if [[ -n "${SEED_CACHE:-}" && -d "${SEED_CACHE}" ]]; then
  mkdir -p "$dir/test_cache"
  cp -rn "${SEED_CACHE}/." "$dir/test_cache/"
fi
# detect_leaks=0: plugin libraries stay loaded on purpose (the registry is never destroyed);
# MuJoCo and urdfdom keep static allocations. ODR checks are off: plugins share the core's types.
export ASAN_OPTIONS="${ASAN_OPTIONS:-halt_on_error=1:detect_leaks=0:detect_odr_violation=0:abort_on_error=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}"
# scripts/tsan.supp: races TSan reports inside uninstrumented libraries (each entry says why)
export TSAN_OPTIONS="${TSAN_OPTIONS:-halt_on_error=1:second_deadlock_stack=1:suppressions=$PWD/scripts/tsan.supp}"
export THROWKIT_FUZZ_SECONDS="${FUZZ_SECONDS:-3}"
# the sanitizers reserve terabytes of virtual memory and slow every input down
export THROWKIT_FUZZ_INPUT_SECONDS="${THROWKIT_FUZZ_INPUT_SECONDS:-30}"
export THROWKIT_FUZZ_RSS_MB="${THROWKIT_FUZZ_RSS_MB:-4096}"
status=0
"${nice_cmd[@]}" ctest --test-dir "$dir" -j"$jobs" --output-on-failure --timeout 3000 "${regex[@]}" "$@" || status=$?
# TSan subset: the CLI's hedgehog build with 4 sampling threads and a progress bar, into an empty
# cache folder (the tests above build small hedgehogs; this is the shipped path end to end).
if [[ "$san" == thread && -n "${SUBSET:-}" && $status -eq 0 && -x "$dir/bin/throwkit" ]]; then
  hh_dir="$dir/tsan_hedgehog"
  rm -rf "$hh_dir" && mkdir -p "$hh_dir/cache"
  sed -e "s#\.\./#$PWD/#g" -e 's#- {alias: feasibility/hedgehog}#- {alias: feasibility/hedgehog, params: {threads: 4}}#' \
    configs/panda_ball.yaml > "$hh_dir/panda_ball_4threads.yaml"
  grep -q 'threads: 4' "$hh_dir/panda_ball_4threads.yaml" || { echo "sanitize.sh: could not set threads: 4"; exit 1; }
  THROWKIT_CACHE_DIR="$hh_dir/cache" "${nice_cmd[@]}" "$dir/bin/throwkit" build hedgehog \
    --config "$hh_dir/panda_ball_4threads.yaml" --samples "${HH_SAMPLES:-200000}" || status=$?
fi
t2=$(date +%s)
echo "sanitize.sh ($san${SUBSET:+, subset}): build $((t1 - t0)) s, tests $((t2 - t1)) s, ctest exit $status"
exit "$status"
