#!/usr/bin/env bash
# Benchmarks of the 2D cone model (issue 3; not a test): the cost of one right-hand side against N
# and of whole realisations (bench/coarsen2d_bench.cpp), then the
# wall time of the ensembles of the issue on all cores: 100 x N0 = 49 (the thesis's grid), and with
# --full also 100 x N0 = 400 (random layout; about half an hour on two cores). Each ensemble's figure of merit is
# its summary.json wall_time_s. Usage: bench/coarsen2d_bench.sh [--quick | --full]
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
nvs=${NVS:-$root/build/cli/nvs}
bench=${NVS_COARSEN2D_BENCH:-$root/build/bench/nvs_coarsen2d_bench}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mode=${1:-}

wall() {  # seconds of wall time reported in summary.json by one ensemble
  "$nvs" coarsen2d ensemble "$@" --out "$work/e" --json 2>/dev/null |
    sed -n 's/.*"wall_time_s":\([0-9.e+-]*\).*/\1/p'
}

"$bench"
echo
printf '%-52s %12s\n' "ensemble (all cores)" "seconds"
if [ "$mode" = "--quick" ]; then
  printf '%-52s %12s\n' "10 x N0=49, grid, index-reduced" "$(wall --runs 10 --heaps 49 --seed 1)"
else
  printf '%-52s %12s\n' "100 x N0=49, grid, index-reduced" "$(wall --runs 100 --heaps 49 --seed 1)"
  printf '%-52s %12s\n' "100 x N0=49, grid, newton" "$(wall --runs 100 --heaps 49 --seed 1 --heights newton)"
fi
if [ "$mode" = "--full" ]; then
  printf '%-52s %12s\n' "100 x N0=400, random, index-reduced" "$(wall --runs 100 --heaps 400 --seed 1 --layout random --fit-range 3:400)"
fi
