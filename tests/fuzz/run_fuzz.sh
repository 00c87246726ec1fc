#!/usr/bin/env bash
# Runs every libFuzzer target of tests/fuzz (docs/fuzzing.md) on a copy of
# its seed corpus and says, per target, how many inputs it ran and whether
# it found anything. Exits 1 when any target crashed, hung, leaked or had
# a sanitizer report (or a build step failed), 2 on a bad command line.
#
#   tests/fuzz/run_fuzz.sh                   # short (CI): 5 s per target
#   tests/fuzz/run_fuzz.sh --seconds 600     # long: 10 min per target
#   tests/fuzz/run_fuzz.sh --runs 1000000    # a fixed number of inputs per target
#   tests/fuzz/run_fuzz.sh --runs 1000 mavlink pgm   # only these targets
#
# Builds the `fuzz` preset (build/fuzz) first when needed. A finding is
# saved as build/fuzz/findings/<target>/crash-*, leak-*, timeout-* or oom-*;
# the log of each run is build/fuzz/logs/<target>.log. The corpus in the
# repository is never written: new inputs go to a temporary copy. A
# target's dictionary (tests/fuzz/<target>.dict, the format's words) is used
# when there is one.
# Environment: LOOM_JOBS (default 2) is the build's parallelism.
set -euo pipefail

repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
all_targets=(pgm recording_lists scenario cli_args mavlink onboard_config)
seconds=5
runs=""
targets=()

usage() {
  echo "usage: tests/fuzz/run_fuzz.sh [--seconds S | --runs N] [TARGET...]" >&2
  echo "  --seconds S  fuzz each target for S seconds (1 to 86400; default 5)" >&2
  echo "  --runs N     fuzz each target for N inputs (1 to 1000000000)" >&2
  echo "  TARGET       one of: ${all_targets[*]} (default: all)" >&2
  exit 2
}

# whole_number VALUE MIN MAX OPTION: a decimal whole number in [MIN, MAX], or a usage error.
whole_number() {
  if ! [[ "$1" =~ ^[0-9]{1,10}$ ]] || (( 10#$1 < $2 || 10#$1 > $3 )); then
    echo "run_fuzz: $4 '$1': takes a whole number from $2 to $3" >&2
    usage
  fi
}

while [[ $# -gt 0 ]]; do
  case "$1" in
    --seconds)
      [[ $# -ge 2 ]] || { echo "run_fuzz: --seconds needs a value" >&2; usage; }
      whole_number "$2" 1 86400 --seconds; seconds=$((10#$2)); runs=""; shift 2 ;;
    --runs)
      [[ $# -ge 2 ]] || { echo "run_fuzz: --runs needs a value" >&2; usage; }
      whole_number "$2" 1 1000000000 --runs; runs=$((10#$2)); shift 2 ;;
    -h|--help) usage ;;
    -*) echo "run_fuzz: unknown option $1" >&2; usage ;;
    *)
      found=0
      for t in "${all_targets[@]}"; do [[ "$t" == "$1" ]] && found=1; done
      [[ $found -eq 1 ]] || { echo "run_fuzz: unknown target '$1'" >&2; usage; }
      targets+=("$1"); shift ;;
  esac
done
[[ ${#targets[@]} -gt 0 ]] || targets=("${all_targets[@]}")

build="$repo/build/fuzz"
cd "$repo"
if ! command -v clang++ >/dev/null; then
  echo "run_fuzz: clang++ not found; the fuzz targets need clang and libclang-rt-14-dev (toolchains/install_deps.sh)" >&2
  exit 1
fi
start=$(date +%s)
if [[ ! -f "$build/CMakeCache.txt" ]]; then
  cmake --preset fuzz >/dev/null || { echo "run_fuzz: cmake --preset fuzz failed" >&2; exit 1; }
fi
cmake --build --preset fuzz -j "${LOOM_JOBS:-2}" >/dev/null ||
  { echo "run_fuzz: the fuzz build failed (cmake --build --preset fuzz)" >&2; exit 1; }
echo "run_fuzz: built in $(($(date +%s) - start)) s; $([[ -n "$runs" ]] && echo "$runs inputs" || echo "$seconds s") per target"

work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
mkdir -p "$build/logs"
# Sanitizer reports are fatal (the build also has -fno-sanitize-recover).
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:${ASAN_OPTIONS:-}"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:${UBSAN_OPTIONS:-}"

failed=0
printf '%-16s %12s %8s  %s\n' target executions seconds result
for t in "${targets[@]}"; do
  corpus="$work/$t"
  findings="$build/findings/$t"
  mkdir -p "$corpus" "$findings"
  cp "$repo/tests/fuzz/corpus/$t/"* "$corpus/"
  log="$build/logs/$t.log"
  # -timeout: one input taking 10 s is a hang; -rss_limit_mb: a runaway allocation.
  limit=(-max_total_time="$seconds")
  [[ -n "$runs" ]] && limit=(-runs="$runs")
  # The format's words, where a target has them (tests/fuzz/<target>.dict).
  dict=()
  [[ -f "$repo/tests/fuzz/$t.dict" ]] && dict=(-dict="$repo/tests/fuzz/$t.dict")
  t0=$(date +%s)
  set +e
  "$build/bin/fuzz_$t" "${limit[@]}" "${dict[@]}" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="$findings/" "$corpus" >"$log" 2>&1
  rc=$?
  set -e
  elapsed=$(($(date +%s) - t0))
  executions=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  if [[ $rc -eq 0 ]]; then
    result=ok
  else
    failed=1
    artifact=$(sed -n 's/.*Test unit written to \(.*\)$/\1/p' "$log" | tail -1)
    result="FAILED (exit $rc): $(grep -m1 -E 'ERROR: |fuzz contract broken|SUMMARY' "$log" || echo 'see the log')"
    [[ -n "$artifact" ]] && result="$result; input $artifact"
  fi
  printf '%-16s %12s %8s  %s\n' "$t" "${executions:-?}" "$elapsed" "$result"
done
echo "run_fuzz: total $(($(date +%s) - start)) s; logs in build/fuzz/logs"
if [[ $failed -ne 0 ]]; then
  echo "run_fuzz: FAILED: a finding is a defect; fix it in the parser with a unit test (docs/fuzzing.md, \"Findings\")"
  exit 1
fi
echo "run_fuzz: no findings"
