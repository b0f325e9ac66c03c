#!/usr/bin/env bash
# Configures and builds gearsim into a build folder. Usage: scripts/build.sh [DIR] [cmake args...]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
dir="${1:-$root/build}"
shift || true
cmake -S "$root" -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=Release -DGEARSIM_WERROR=ON "$@"
cmake --build "$dir" --parallel "$(nproc)"
