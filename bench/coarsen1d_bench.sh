#!/usr/bin/env bash
# Benchmarks of the 1D tau_N experiment (not a test): wall time of the thesis-size ensemble
# (10,000 x N0 = 100) and of 1,000 x N0 = 1,000 on all cores; CPU cost per realisation against N0
# on one thread; and the cost per realisation at rtol 1e-10 against the SciPy solve_ivp baseline
# (bench/scipy_baseline.py, run in this same script when python3-scipy is installed). Prints a
# table; ratios are measured in one script on one machine. Usage: bench/coarsen1d_bench.sh [--quick]
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
nvs=${NVS:-$root/build/cli/nvs}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
quick=${1:-}

wall() {  # seconds of wall time reported in summary.json by one ensemble
  "$nvs" coarsen1d ensemble "$@" --out "$work/e" --json 2>/dev/null |
    sed -n 's/.*"wall_time_s":\([0-9.e+-]*\).*/\1/p'
}

printf '%-44s %12s\n' "case" "seconds"
if [ "$quick" != "--quick" ]; then
  printf '%-44s %12s\n' "ensemble 10,000 x N0=100 (all cores)" "$(wall --runs 10000 --heaps 100 --seed 1)"
  printf '%-44s %12s\n' "ensemble 1,000 x N0=1,000 (all cores)" "$(wall --runs 1000 --heaps 1000 --seed 1)"
fi
echo
printf '%-10s %8s %22s\n' "N0" "runs" "s per realisation (1t)"
for case in "100 200" "300 60" "1000 16" "3000 4"; do
  set -- $case
  runs=$2
  [ "$quick" = "--quick" ] && runs=$(( (runs + 3) / 4 ))
  seconds=$(wall --runs "$runs" --heaps "$1" --seed 2 --threads 1)
  printf '%-10s %8s %22s\n' "$1" "$runs" "$(awk -v s="$seconds" -v r="$runs" 'BEGIN { printf "%.3g", s / r }')"
done
echo
printf '%-34s %22s\n' "rtol 1e-10, N0 = 100" "s per realisation (1t)"
for integrator in nvs-dopri5 gsl-rk8pd arkode-erk cvode-adams cvode-bdf; do
  seconds=$(wall --runs 20 --heaps 100 --seed 3 --threads 1 --rtol 1e-10 --integrator "$integrator")
  per=$(awk -v s="$seconds" 'BEGIN { printf "%.3g", s / 20 }')
  printf '%-34s %22s\n' "nvs $integrator" "$per"
  [ "$integrator" = nvs-dopri5 ] && best=$per
done
python=python3
[ -x /usr/bin/python3 ] && python=/usr/bin/python3
if "$python" -c "import scipy" 2>/dev/null; then
  scipy=$("$python" "$root/bench/scipy_baseline.py" 100 1e-10 3)
  printf '%-34s %22s\n' "SciPy solve_ivp DOP853 (CPU)" "$(awk -v s="$scipy" 'BEGIN { printf "%.3g", s }')"
  printf '%-34s %22s\n' "ratio SciPy / nvs-dopri5" "$(awk -v a="$scipy" -v b="$best" 'BEGIN { printf "%.0f", a / b }')"
else
  echo "python3-scipy not installed (scripts/install-deps.sh --bench installs it): no SciPy baseline"
fi
