#!/usr/bin/env bash
# Local speedup of bfsim sweep: a 40-run Monte-Carlo sweep of the paper scenario (followers'
# starts perturbed by 0.5 m) with --jobs 1 and with --jobs 2; prints both wall times and the
# ratio (best of REPEAT tries each, alternating). Not a timed test: run it on a quiet machine.
#
#   tools/bench_sweep.sh [BFSIM] [DURATION] [REPEAT]   (defaults: build/bfsim, the scenario's 60 s, 3)
set -euo pipefail
src=$(cd "$(dirname "$0")/.." && pwd)
bfsim=${1:-$src/build/bfsim}
duration=${2:-}
repeat=${3:-3}
tmp=$(mktemp -d /tmp/bfsim-bench-sweep.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
{
  echo "sweep: bench"
  echo "scenario: $src/scenarios/paper_square.yaml"
  [[ -n "$duration" ]] && echo "set: {duration: $duration}"
  echo "random: {replicates: 40, seed: 1, perturb_starts: 0.5}"
} > "$tmp/bench.yaml"

t() {
  local start end
  rm -rf "$tmp/j$1"
  start=$(date +%s.%N)
  "$bfsim" sweep "$tmp/bench.yaml" --out "$tmp/j$1" --jobs "$1" --no-plots > /dev/null
  end=$(date +%s.%N)
  awk -v a="$start" -v b="$end" 'BEGIN { print b - a }'
}
echo "load before: $(cut -d' ' -f1-3 /proc/loadavg), $(nproc) CPUs"
min() { awk -v a="$1" -v b="$2" 'BEGIN { print (a == "" || b < a) ? b : a }'; }
t1=""
t2=""
for _ in $(seq 1 "$repeat"); do
  t1=$(min "$t1" "$(t 1)")
  t2=$(min "$t2" "$(t 2)")
done
printf 'jobs 1: %.2f s\njobs 2: %.2f s\nspeedup: %.2fx\n' "$t1" "$t2" "$(awk -v a="$t1" -v b="$t2" 'BEGIN { print a / b }')"
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)"
