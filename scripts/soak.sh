#!/usr/bin/env bash
# The long soak: RENDERS renders in one process (default 1,000), every committed scene with the
# phong, gouraud and flat methods by turns, then PROCESSES runs of `phongcl render` (default
# 200) over the same scenes; it prints the resident memory after the warm-up and at the end,
# the open descriptors and the files left behind, and exits 1 when the memory grows more than
# 5% after the warm-up, a descriptor or a temporary file is left, or a render fails.
#   scripts/soak.sh                 1,000 and 200 (docs/robustness.md, "Soak", has the figures)
#   scripts/soak.sh 200 40          shorter
#   BUILD=build-asan scripts/soak.sh    another build folder (default build)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${BUILD:-build}
nice cmake --build "$build" -j2 --target phongcl_soak >/dev/null
exec nice "$build/phongcl_soak" "${1:-1000}" "${2:-200}"
