#!/usr/bin/env bash
# Runs every libFuzzer target of a build configured with -DEXPLORA_FUZZ=ON for a fixed time each,
# two at a time. Seeds: the regression inputs in tests/fuzz/<format>/ plus the project's own files
# of that format (and, for the store, a small database recorded here). A crash, a sanitizer
# report, a leak, a timeout or memory past the limit fails the run; the input is kept in
# OUT/<format>/ and the message says how to make it a regression input.
# Usage: tools/fuzz.sh BUILD_DIR [SECONDS_PER_TARGET] [OUT_DIR]
set -euo pipefail
build=$(cd "${1:?usage: tools/fuzz.sh BUILD_DIR [SECONDS] [OUT_DIR]}" && pwd)
seconds=${2:-15}
root=$(cd "$(dirname "$0")/.." && pwd)
out=${3:-$build/fuzz-out}
rm -rf "$out"
mkdir -p "$out"
out=$(cd "$out" && pwd)

shopt -s nullglob
targets=("$build"/fuzz/*_fuzz)
if [ ${#targets[@]} -eq 0 ]; then
  echo "fuzz: no fuzz targets in $build/fuzz (configure with -DEXPLORA_FUZZ=ON -DEXPLORA_SANITIZE=ON and clang)" >&2
  exit 2
fi

# a corpus per format, in a scratch copy: what the fuzzer adds never lands in the source tree
for t in "${targets[@]}"; do
  format=$(basename "$t" _fuzz)
  mkdir -p "$out/$format/corpus" "$out/$format/found"
  cp "$root/tests/fuzz/$format"/* "$out/$format/corpus/" 2>/dev/null || true
done
cp "$root"/scenarios/*.yaml "$out/scenario/corpus/"
cp "$root"/tests/data/*.map "$out/map_import/corpus/"
cp "$root"/campaigns/*.yaml "$out/campaign/corpus/"
"$build/cli/explora" run small --robots 2 --slam ekf --set simulation.max_steps=6 --set recording.grid_every=2 \
  --db "$out/store/corpus/seed.db" > /dev/null
# the store is read from one file: fold the WAL in, so the seed is a single self-contained file
sqlite3 "$out/store/corpus/seed.db" "PRAGMA wal_checkpoint(TRUNCATE); PRAGMA journal_mode = DELETE;" > /dev/null

run_one() {
  local t=$1 seconds=$2 out=$3
  local format max_len=65536
  format=$(basename "$t" _fuzz)
  [ "$format" = store ] && max_len=1048576  # whole database files
  (cd "$out/$format" &&
    "$t" corpus -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=$max_len \
      -artifact_prefix="$out/$format/found/" -print_final_stats=1 > log.txt 2>&1)
  local rc=$?
  local runs
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$out/$format/log.txt" | grep -o '[0-9]*$' || echo '?')
  if [ $rc -eq 0 ]; then
    echo "fuzz: $format: $runs inputs in ${seconds} s, no crash"
  else
    echo "fuzz: $format FAILED (exit $rc) after $runs inputs; the input is in $out/$format/found/:" >&2
    ls "$out/$format/found/" >&2
    tail -40 "$out/$format/log.txt" >&2
    echo "fuzz: fix it, then add the input under tests/fuzz/$format/ (ctest replays it on every build)" >&2
  fi
  return $rc
}
export -f run_one
printf '%s\n' "${targets[@]}" | xargs -P 2 -I{} bash -c 'run_one "$@"' _ {} "$seconds" "$out"
