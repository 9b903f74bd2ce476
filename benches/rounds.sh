#!/bin/bash
# The speed of `gaitkit analyze` against its peers, in rounds on one file: each round
# runs the pandas + scipy pipeline once and Python polars' read_csv three times (both
# timed in-process by their scripts: Python's start and imports excluded), then
# `gaitkit analyze` three times (wall time of the whole process), and prints the
# round's medians and ratios. Rounds interleave the tools, so a change in the machine's
# speed (a busy neighbour on a shared host) reaches every tool of a round alike.
#
# Usage: bash benches/rounds.sh DIR ROUNDS [GAITKIT]
#   DIR holds legs.csv and kinematics.csv (e.g. `gaitkit synth --out DIR --seed 11
#   --scale 18`); GAITKIT defaults to target/release/gaitkit.
# Needs: python3 with pandas, numpy, scipy and polars; bc.
set -euo pipefail
DIR=$1
ROUNDS=$2
GAITKIT=${3:-target/release/gaitkit}
HERE=$(cd "$(dirname "$0")" && pwd)
echo "# $DIR, $(date -u +%FT%TZ), load $(cut -d' ' -f1-3 /proc/loadavg)"
for r in $(seq "$ROUNDS"); do
  pandas=$(python3 "$HERE/analyze_pandas.py" "$DIR" --runs 1 | awk '/^run 1/ {print $3}' | tr -d s)
  polars=$(python3 "$HERE/read_polars.py" "$DIR" --runs 3 | awk '/^median_s/ {print $2}')
  runs=()
  for _ in 1 2 3; do
    t0=$(date +%s%N)
    "$GAITKIT" analyze --legs "$DIR/legs.csv" --kinematics "$DIR/kinematics.csv" --format json >/dev/null
    t1=$(date +%s%N)
    runs+=($(( (t1 - t0) / 1000000 )))
  done
  median=$(printf '%s\n' "${runs[@]}" | sort -n | sed -n 2p)
  echo "round $r: pandas+scipy ${pandas} s, polars read_csv ${polars} s, analyze ${runs[*]} ms (median ${median}):" \
    "$(echo "scale=2; $pandas * 1000 / $median" | bc)x faster than pandas," \
    "$(echo "scale=2; $median / ($polars * 1000)" | bc)x polars' read"
done
