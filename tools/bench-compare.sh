#!/usr/bin/env bash
# Two builds of bench_sim side by side in one run: alternates OLD and NEW for ROUNDS rounds over
# the given cases and prints, per case, the best wall time of each and of the bare Bullet+FCL loop
# that both carry unchanged (the bare loop absorbs machine load, so NEW/OLD of bfsim/bare is the
# figure to read).
# Usage: tools/bench-compare.sh OLD/bench_sim NEW/bench_sim [CASES=paper,1000,10000] [ROUNDS=3]
set -euo pipefail
old=$1 new=$2 cases=${3:-paper,1000,10000} rounds=${4:-3}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for r in $(seq "$rounds"); do
  for v in old new; do
    exe=$old; [ "$v" = new ] && exe=$new
    "$exe" --cases "$cases" | tail -n +2 >> "$tmp/$v"
  done
done
printf "%-7s %12s %12s %12s %12s %14s\n" case old_wall_s new_wall_s old/bare new/bare new/old_ratio
for c in ${cases//,/ }; do
  label=$c; [ "$c" = 3d ] && label=3d-1000
  read -r ow ob < <(awk -v c="$label" '$1==c {w=$4; b=$9; if (bw==""||w<bw) bw=w; if (bb==""||b<bb) bb=b} END {print bw, bb}' "$tmp/old")
  read -r nw nb < <(awk -v c="$label" '$1==c {w=$4; b=$9; if (bw==""||w<bw) bw=w; if (bb==""||b<bb) bb=b} END {print bw, bb}' "$tmp/new")
  awk -v c="$label" -v ow="$ow" -v ob="$ob" -v nw="$nw" -v nb="$nb" \
    'BEGIN {printf "%-7s %12.3f %12.3f %12.3f %12.3f %14.3f\n", c, ow, nw, ow/ob, nw/nb, (nw/nb)/(ow/ob)}'
done
