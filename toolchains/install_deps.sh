#!/usr/bin/env bash
# Installs from Debian the build dependencies that are missing, and only those.
#
#   toolchains/install_deps.sh           host build: OpenCV, Eigen, doctest, cmake, g++, python3, node and npm,
#                                        valgrind, clang and libFuzzer
#   toolchains/install_deps.sh --cross   also the ARM cross compilers, qemu-user and mmdebstrap
#
# Every machine (developer or CI) may start fresh, so the project installs what
# it needs itself. When everything is present this only asks dpkg and returns
# in well under a second: no `apt-get update`, no network.
set -euo pipefail

usage() {
  echo "usage: $0 [--cross]" >&2
  exit 2
}

want_cross=0
for arg in "$@"; do
  case "$arg" in
    --cross) want_cross=1 ;;
    -h | --help) usage ;;
    *) echo "install_deps: unknown argument '$arg'" >&2; usage ;;
  esac
done

# libopencv-dev, not the per-module -dev packages: only it ships OpenCV's CMake
# configuration (OpenCVConfig.cmake). make: cmake's default generator needs it,
# and with --no-install-recommends nothing else brings it.
# nodejs and npm: the node-mavlink peer of the MAVLink codec test
# (tests/interop/run_node_peer.sh; npm installs node-mavlink into the build folder).
# valgrind: loom_sim budget-check counts instructions under callgrind (and
# its <valgrind/callgrind.h>). clang and libclang-rt-14-dev (libFuzzer's
# runtime, not pulled in without recommends): the fuzz targets (docs/fuzzing.md).
packages=(libopencv-dev libeigen3-dev doctest-dev cmake make g++ python3 nodejs npm valgrind clang libclang-rt-14-dev)
if [[ $want_cross -eq 1 ]]; then
  # file: cross_test.sh checks that the binaries really are for the target.
  packages+=(g++-aarch64-linux-gnu g++-arm-linux-gnueabihf qemu-user-static mmdebstrap file)
fi

is_installed() {
  [[ "$(dpkg-query -W -f='${db:Status-Status}' "$1" 2>/dev/null || true)" == "installed" ]]
}

# node and npm may come from NodeSource's nodejs package, which bundles npm
# and conflicts with Debian's npm package: the command on PATH counts, so
# apt is never asked to replace that nodejs.
is_present() {
  case "$1" in
    nodejs) command -v node >/dev/null 2>&1 && return 0 ;;
    npm) command -v npm >/dev/null 2>&1 && return 0 ;;
  esac
  is_installed "$1"
}

missing=()
for pkg in "${packages[@]}"; do
  if ! is_present "$pkg"; then
    missing+=("$pkg")
  fi
done

if [[ ${#missing[@]} -eq 0 ]]; then
  echo "install_deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "install_deps: installing ${missing[*]}"
as_root=()
if [[ $(id -u) -ne 0 ]]; then
  if command -v sudo >/dev/null 2>&1; then
    as_root=(sudo --non-interactive)
  else
    echo "install_deps: not root and no sudo; run as root: apt-get install ${missing[*]}" >&2
    exit 1
  fi
fi

export DEBIAN_FRONTEND=noninteractive
# Wait for another apt/dpkg (another agent, unattended-upgrades) instead of failing.
apt_opts=(-o DPkg::Lock::Timeout=600 -o Dpkg::Use-Pty=0)
"${as_root[@]}" env DEBIAN_FRONTEND=noninteractive apt-get "${apt_opts[@]}" -qq update </dev/null
# No recommends: libopencv-dev would otherwise pull in Java and large data packages.
"${as_root[@]}" env DEBIAN_FRONTEND=noninteractive apt-get "${apt_opts[@]}" -y -q \
  --no-install-recommends install "${missing[@]}" </dev/null

for pkg in "${missing[@]}"; do
  if ! is_present "$pkg"; then
    echo "install_deps: $pkg is still not installed" >&2
    exit 1
  fi
done
echo "install_deps: installed ${missing[*]}"
