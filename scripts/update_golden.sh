#!/usr/bin/env bash
# Rewrites the golden images (tests/data/golden/*.png) from the current renderer. Look at them
# before committing: they are what the render tests compare with.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
"$root/scripts/build.sh" "$root/build"
cd "$root"
GEARSIM_UPDATE_GOLDEN=1 "$root/build/tests/render_test" --gtest_filter='*Golden*'
git -C "$root" status --short tests/data/golden
