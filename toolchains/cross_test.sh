#!/usr/bin/env bash
# One command for the cross build: dependencies, sysroot, configure, build, and
# the tests run under qemu-user.
#
#   toolchains/cross_test.sh [aarch64]              (CI) everything built; the
#                                                   tests labelled qemu run
#   toolchains/cross_test.sh armhf --unit-only      (CI) loom_flight and the unit
#                                                   and HAL test binaries; those run
#   toolchains/cross_test.sh TARGET --all-tests     everything built, the whole suite
#                                                   run under qemu (about 15 min for
#                                                   aarch64 here; not in CI)
#
# The label qemu (tests/CMakeLists.txt) is the unit, HAL and memory tests
# and the integration shards that exercise the target's C library, file
# reads and arithmetic; the closed-loop flights and the long rendered sets
# are the host builds' job (the same code, 10-30 times slower here).
# Every mode ends with loom_flight --self-test under qemu, prints the
# binary's size and its start-up pool bytes (docs/onboard.md), and replays a
# 20-frame recording written on the spot.
#
# The sysroot is cached (see make_sysroot.sh) and the build directory
# (build/aarch64 or build/armhf) is kept, so a rerun only rebuilds what changed.
# Environment: LOOM_JOBS (parallel jobs, default nproc), LOOM_SYSROOT_CACHE.
# Timings under emulation say nothing about the target's speed.
set -euo pipefail

repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$repo"

target="${1:-aarch64}"
usage="usage: $0 [aarch64|armhf] [--unit-only|--all-tests]"
tests=qemu
case "${2:-}" in
  "") ;;
  --unit-only) tests=unit ;;
  --all-tests) tests=all ;;
  *) echo "$usage" >&2; exit 2 ;;
esac
case "$target" in
  aarch64)
    debian_arch=arm64
    triplet=aarch64-linux-gnu
    qemu=qemu-aarch64-static
    preset=aarch64
    file_pattern='ELF 64-bit LSB .*ARM aarch64'
    ;;
  armhf)
    debian_arch=armhf
    triplet=arm-linux-gnueabihf
    qemu=qemu-arm-static
    preset=armhf
    file_pattern='ELF 32-bit LSB .*ARM, EABI5'
    ;;
  *)
    echo "$usage" >&2
    exit 2
    ;;
esac
jobs="${LOOM_JOBS:-$(nproc)}"
build_dir="$repo/build/$preset"

stage_names=()
stage_times=()
stage_start=0
begin() {
  echo "=== cross_test [$target]: $1"
  stage_start=$(date +%s)
}
end() {
  stage_names+=("$1")
  stage_times+=("$(($(date +%s) - stage_start))")
}
summary() {
  local i
  echo "=== cross_test [$target] summary"
  for i in "${!stage_names[@]}"; do
    printf '  %-22s %5s s\n' "${stage_names[$i]}" "${stage_times[$i]}"
  done
}
# On any failure say where, with the stages that did finish.
on_exit() {
  local rc=$?
  if [[ $rc -ne 0 ]]; then
    summary
    echo "=== cross_test [$target]: FAILED (exit $rc)"
  fi
}
trap on_exit EXIT

begin "dependencies"
bash "$repo/toolchains/install_deps.sh" --cross
end "dependencies"

begin "sysroot"
sysroot="$(bash "$repo/toolchains/make_sysroot.sh" "$debian_arch" | tail -n 1)"
# The toolchain file reads this on a first configure; an existing build
# directory keeps the LOOM_SYSROOT it was configured with.
export LOOM_SYSROOT="$sysroot"
end "sysroot"

begin "configure (preset $preset)"
cmake --preset "$preset"
end "configure"

if [[ $tests == unit ]]; then
  begin "build loom_flight and the unit tests (-j$jobs)"
  cmake --build --preset "$preset" -j "$jobs" --target loom_flight loom_unit_tests loom_hal_tests
  end "build"
else
  begin "build (-j$jobs)"
  cmake --build --preset "$preset" -j "$jobs"
  end "build"
fi

begin "check binaries are $target"
shopt -s nullglob
binaries=()
for f in "$build_dir"/bin/*; do
  if [[ -f "$f" && -x "$f" ]]; then
    binaries+=("$f")
  fi
done
if [[ ${#binaries[@]} -eq 0 ]]; then
  echo "no executables in $build_dir/bin" >&2
  exit 1
fi
for f in "${binaries[@]}"; do
  description="$(file -b "$f")"
  if ! grep -Eq "$file_pattern" <<<"$description"; then
    echo "NOT $target: ${f#"$repo"/}: $description" >&2
    exit 1
  fi
  echo "  ${f#"$repo"/}: ${description%%, BuildID*}"
done
end "file check"

begin "ctest under qemu: $tests (-j$jobs)"
# The test presets print output on failure; --no-tests=error turns an empty
# selection into a failure instead of a silent pass.
case "$tests" in
  qemu) ctest --preset "$preset" -j "$jobs" --no-tests=error -L '^qemu$' ;;
  unit) ctest --preset "$preset" -j "$jobs" --no-tests=error -R '^loom_(unit|hal)_tests$' ;;
  all) ctest --preset "$preset" -j "$jobs" --no-tests=error ;;
esac
end "ctest ($tests)"

begin "loom_flight --self-test under qemu"
flight="$build_dir/bin/loom_flight"
"$qemu" -L "$sysroot" "$flight" --self-test
echo "  loom_flight $target: $(stat -c %s "$flight") bytes on disk"
"$triplet-size" "$flight" | sed 's/^/  /'
end "flight self-test"

# A replay of a small recording written here (20 PGM frames of a growing
# square): the recorded camera's folder listing and file reads on the
# target's C library, which the self-test does not touch (on armhf a folder
# read without large-file support comes back empty).
begin "loom_flight replay under qemu"
recording="$(mktemp -d)"
python3 - "$recording" <<'PY'
import sys
folder = sys.argv[1]
w, h = 160, 120
for n in range(20):
    side = 20 + 3 * n
    x0, y0 = (w - side) // 2, (h - side) // 2
    rows = bytearray()
    for y in range(h):
        for x in range(w):
            inside = x0 <= x < x0 + side and y0 <= y < y0 + side
            u, v = (x - x0) * 8 // side, (y - y0) * 8 // side
            rows.append((60 + 140 * ((u + v) % 2)) if inside else 120)
    with open(f"{folder}/frame_{n}.pgm", "wb") as f:
        f.write(b"P5\n%d %d\n255\n" % (w, h) + bytes(rows))
PY
replay_log="$recording/replay.log"
if ! "$qemu" -L "$sysroot" "$flight" --mode replay --camera "frames:$recording" --width 160 --height 120 \
    >"$replay_log" 2>&1 || ! grep -q 'shutdown: end of the recording (20 frames)' "$replay_log" ||
    ! grep -q 'counters: frames_captured=20 ' "$replay_log"; then
  cat "$replay_log"
  rm -rf "$recording"
  echo "loom_flight replay under qemu failed" >&2
  exit 1
fi
grep -E '^(shutdown|loop):' "$replay_log" | sed 's/^/  /'
rm -rf "$recording"
end "flight replay"

summary
echo "=== cross_test [$target]: PASSED (${#binaries[@]} $target binaries, sysroot $sysroot)"
