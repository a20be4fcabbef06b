#!/usr/bin/env bash
# The main job (`make demo`): the demo campaign (campaigns/demo.yaml: all seven strategies on the
# bundled `small` scenario, 1 and 3 robots, EKF SLAM, 2 seeds), every step recorded in
# DIR/demo.db, then its HTML and PDF report with final-map thumbnails, one video and a viewer
# page per representative trial (docs/viewer.md) under DIR/report. A rerun resumes: trials
# already in the database are not run again.
set -euo pipefail
explora=$1
dir=$2
here=$(cd "$(dirname "$0")/.." && pwd)
mkdir -p "$dir"
db="$dir/demo.db"
start=$SECONDS
"$explora" campaign run "$here/campaigns/demo.yaml" --db "$db"
"$explora" summary "$db"
"$explora" report "$db" -o "$dir/report" --title "explora demo: seven strategies on small (EKF)"
echo
echo "demo done in $((SECONDS - start)) s:"
echo "  $db (every step of every trial)"
echo "  $dir/report/index.html, $dir/report/report.pdf, $dir/report/report.json"
ls "$dir/report/pictures" 2>/dev/null | sed -n '/\.\(webm\|mp4\)$/s|^|  '"$dir"'/report/pictures/|p'
# one replay page per representative trial; the report's thumbnails link to them
for page in "$dir"/report/viewer/*/index.html; do
  if [ -f "$page" ]; then echo "  $page"; fi
done
