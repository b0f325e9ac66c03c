#!/usr/bin/env bash
# Fails if any C++ file differs from what clang-format (.clang-format at the root) would write.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root"
git ls-files '*.h' '*.cc' | xargs clang-format --dry-run --Werror
