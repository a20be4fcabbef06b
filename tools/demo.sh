#!/usr/bin/env bash
# The demo campaign: nearest frontier on `small` with 1 and 3 robots, 2 seeds each, every step
# recorded in DIR/demo.db, then a summary table read back from the database.
set -euo pipefail
explora=$1
dir=$2
mkdir -p "$dir"
db="$dir/demo.db"
for robots in 1 3; do
  for seed in 1 2; do
    "$explora" run small --planner nearest-frontier --robots "$robots" --seed "$seed" --db "$db" --json
  done
done
echo
"$explora" summary "$db"
