#!/usr/bin/env bash
# Peak memory (maximum resident set size, from /usr/bin/time -v) of one whole trial per line,
# next to the estimate the memory budget checks (explora's --memory-budget refusal message),
# recorded into a scratch database. Usage: bench/peak_memory.sh [BUILD_DIR]  (figures in
# docs/benchmarks.md)
set -euo pipefail
build=${1:-build}
explora="$build/cli/explora"
[ -x /usr/bin/time ] || { echo "peak_memory: /usr/bin/time is missing (Debian package time)" >&2; exit 2; }
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT

# the estimate: a budget of 1e-6 MiB refuses every trial and prints the estimate it was refused with
estimate() {
  { "$explora" run "$@" --memory-budget 0.000001 --db "$scratch/estimate.db" 2>&1 || true; } |
    grep -o 'would need about [0-9]* MiB' | grep -o '[0-9]*' || echo '?'
}

printf '%-44s %12s %14s %8s\n' "trial" "peak RSS MiB" "estimate MiB" "wall s"
while read -r label args; do
  [ -z "$label" ] && continue
  # shellcheck disable=SC2086
  /usr/bin/time -v -o "$scratch/time.txt" "$explora" run $args --db "$scratch/$label.db" > /dev/null
  rss_kb=$(grep 'Maximum resident set size' "$scratch/time.txt" | grep -o '[0-9]*$')
  wall=$(grep 'Elapsed (wall clock)' "$scratch/time.txt" | grep -o '[0-9:.]*$')
  # shellcheck disable=SC2086
  printf '%-44s %12.1f %14s %8s\n' "$label" "$(awk -v kb="$rss_kb" 'BEGIN { print kb / 1024 }')" "$(estimate $args)" "$wall"
done <<'TRIALS'
small-nearest-1-none      small --robots 1
blocks-nearest-5-none     blocks --robots 5
blocks-nearest-5-ekf      blocks --robots 5 --slam ekf
blocks-nearest-5-pf100    blocks --robots 5 --slam pf
blocks-hybrid-5-ekf       blocks --robots 5 --slam ekf --planner hybrid
rooms-market-3-pf100      rooms --robots 3 --slam pf --planner market
blocks-nearest-1-none-2cm blocks --robots 1 --set grid.resolution=0.02
TRIALS
