#!/usr/bin/env bash
# README command (b): install, build with warnings as errors, run the whole test suite.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
"$root/scripts/install_deps.sh"
"$root/scripts/build.sh" "$root/build" -DGEARSIM_BUILD_TESTS=ON -DGEARSIM_BUILD_BENCH=ON \
  -DGEARSIM_REQUIRE_OCTAVE=ON -DGEARSIM_REQUIRE_SLURM=ON -DGEARSIM_REQUIRE_PYTHON=ON \
  -DGEARSIM_REQUIRE_BROWSER=ON
ctest --test-dir "$root/build" --output-on-failure --parallel "$(nproc)" --timeout 300
