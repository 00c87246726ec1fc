#!/usr/bin/env bash
# THE demo command: installs what is missing, builds the host-release preset's
# loom_sim and runs it with its defaults (the shared recordings); any arguments
# are passed on to loom_sim.
set -euo pipefail

repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$repo"
jobs="${LOOM_JOBS:-$(nproc)}"

bash toolchains/install_deps.sh
cmake --preset host-release
cmake --build --preset host-release -j "$jobs" --target loom_sim
exec "$repo/build/release/bin/loom_sim" "$@"
