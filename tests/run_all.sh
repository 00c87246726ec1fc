#!/usr/bin/env bash
# THE test command (README, CI): every build the project ships, each with its
# tests.
#   1. dependencies (only what is missing)
#   2. host-release: configure, build, ctest (every figure on the full sets)
#      and the unit, memory and integration tests again with LOOM_DATA_DIR at
#      an empty folder (no ../shared: the skips and procedural textures, on
#      the reduced sets, LOOM_REDUCED_RUN=1)
#      and loom_sim budget-check: instructions per task under callgrind, the
#      5 % regression gate against host_sim/budgets/instruction_baseline.csv
#   3. host-debug (AddressSanitizer + UndefinedBehaviorSanitizer): configure, build, ctest
#      (all but the frontal_eval and synthetic_approach shards, see below)
#      and the libFuzzer targets, built with clang and run 5 s each (tests/fuzz/run_fuzz.sh)
#   4. aarch64 cross build, the tests labelled qemu under qemu-user
#      (toolchains/cross_test.sh; tests/CMakeLists.txt says what the label holds)
#   5. armhf cross build of loom_flight and the unit and HAL tests, run under
#      qemu-arm (toolchains/cross_test.sh armhf --unit-only)
# Exits non-zero if any stage fails; later stages still run so that one CI run
# shows every failure. Elapsed time is printed per stage (budget: under 40
# minutes on 2 cores from a fresh machine).
# Environment: LOOM_SKIP_CROSS=1 skips stages 4 and 5 (quick local runs; CI does not
# set it). LOOM_JOBS overrides the parallelism (default nproc).
set -euo pipefail

repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$repo"
jobs="${LOOM_JOBS:-$(nproc)}"
export LOOM_JOBS="$jobs"

run_start=$(date +%s)
results=()
failed=0

# stage NAME COMMAND...: runs the command, records its time and outcome.
stage() {
  local name="$1" start rc
  shift
  echo
  echo "===== [$name] $*"
  start=$(date +%s)
  set +e
  "$@"
  rc=$?
  set -e
  local elapsed=$(($(date +%s) - start))
  if [[ $rc -eq 0 ]]; then
    results+=("$(printf '%-34s %-6s %5d s' "$name" ok "$elapsed")")
  else
    results+=("$(printf '%-34s %-6s %5d s  (exit %d)' "$name" FAILED "$elapsed" "$rc")")
    failed=1
  fi
  echo "===== [$name] $([[ $rc -eq 0 ]] && echo ok || echo "FAILED (exit $rc)") in ${elapsed} s"
  return "$rc"
}

# configure, build and test one host preset; a failed step skips the rest of
# it. Further arguments go to its ctest.
host_preset() {
  local preset="$1"
  shift
  stage "$preset: configure" cmake --preset "$preset" || return 0
  stage "$preset: build" cmake --build --preset "$preset" -j "$jobs" || return 0
  # --no-tests=error: an empty suite is a failure, not a silent pass.
  stage "$preset: ctest" ctest --preset "$preset" -j "$jobs" --no-tests=error "$@" || return 0
}

# Without the dependencies nothing else can run.
if ! stage "dependencies" bash toolchains/install_deps.sh; then
  echo "run_all: dependencies could not be installed" >&2
  exit 1
fi

host_preset host-release
# The same binaries as a clone without ../shared would run them: data tests
# skip, rendered tests use procedural textures (tests/support/data_dir.hpp).
no_shared_dir="$(mktemp -d)"
stage "host-release: ctest without ../shared" env LOOM_DATA_DIR="$no_shared_dir" LOOM_REDUCED_RUN=1 \
  ctest --preset host-release -j "$jobs" --no-tests=error -R '^loom_(unit|memory|integration)_tests' || true
rmdir "$no_shared_dir" 2>/dev/null || true
# Instruction counts per task under callgrind for the Pi 4 and Pi 5 boards
# (docs/timing-budget.md, "The gate"): fails on a task or frame more than
# 5 % above the committed baseline or newly over its budget. detect and
# motion are over both boards' budgets in the baseline too: printed as
# known misses until they are cut to fit, then the gate is --gate budget.
stage "budget-check (callgrind, gate: baseline)" build/release/bin/loom_sim budget-check --jobs "$(( jobs > 2 ? 2 : jobs ))" --gate baseline
# Under the sanitizers, all but the two rendered-approach shards: the same
# detector paths run sanitized in closed_loop, replay, dev_data, gap_timing
# and detector_robustness, and these two cost the stage 2.5 minutes of its
# incremental budget (the release build runs them in full).
host_preset host-debug -E '^loom_integration_tests_(frontal_eval|synthetic_approach)$'
# libFuzzer targets of the parsers (docs/fuzzing.md): clang, build/fuzz, a
# short run of each target on its corpus (5 s each).
stage "fuzz targets (short run)" bash tests/fuzz/run_fuzz.sh || true

if [[ "${LOOM_SKIP_CROSS:-0}" == "1" ]]; then
  results+=("$(printf '%-34s %-6s' "aarch64 cross build + qemu ctest" skipped) (LOOM_SKIP_CROSS=1)")
  results+=("$(printf '%-34s %-6s' "armhf unit tests under qemu" skipped) (LOOM_SKIP_CROSS=1)")
else
  stage "aarch64 cross build + qemu ctest" bash toolchains/cross_test.sh aarch64 || true
  stage "armhf unit tests under qemu" bash toolchains/cross_test.sh armhf --unit-only || true
fi

echo
echo "===== run_all summary (-j$jobs)"
for line in "${results[@]}"; do
  echo "  $line"
done
echo "  total $(($(date +%s) - run_start)) s"
if [[ $failed -ne 0 ]]; then
  echo "run_all: FAILED"
  exit 1
fi
echo "run_all: all stages passed"
