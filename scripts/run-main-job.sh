#!/usr/bin/env bash
# The main job: set-up, build, then the 1D tau_N experiment of thesis section 4.5 at its default
# size (10,000 realisations from N0 = 100, uniform slopes, periodic ring), writing its tables,
# summary.json and figures to out/coarsen1d-ensemble/ and printing the fitted exponent.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/scripts/build.sh"
out="$root/out/coarsen1d-ensemble"
"$root/build/cli/nvs" coarsen1d ensemble --runs 10000 --heaps 100 --seed 1 --out "$out"
echo "tables, summary.json and figures (PNG, SVG) in $out"
