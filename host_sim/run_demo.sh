#!/usr/bin/env bash
# THE demo command: installs what is missing, builds the host-release preset's
# loom_sim and runs its demo (a closed-loop flight around an obstacle, records
# in build/demo-flight); any arguments are passed on to loom_sim instead.
set -euo pipefail

repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$repo"
jobs="${LOOM_JOBS:-$(nproc)}"

bash toolchains/install_deps.sh
cmake --preset host-release
cmake --build --preset host-release -j "$jobs" --target loom_sim
# No arguments: the demo flight, its records in build/demo-flight.
if [[ $# -eq 0 ]]; then set -- --out "$repo/build/demo-flight"; fi
exec "$repo/build/release/bin/loom_sim" "$@"
