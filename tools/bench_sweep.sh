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
# The program's start (dynamic linking) is serial in both: shown apart.
s0=""
for _ in $(seq 1 "$repeat"); do
  start=$(date +%s.%N)
  "$bfsim" --version > /dev/null
  s0=$(min "$s0" "$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { print b - a }')")
done
printf 'program start: %.2f s; speedup of the rest: %.2fx\n' "$s0" \
  "$(awk -v a="$t1" -v b="$t2" -v c="$s0" 'BEGIN { print (a - c) / (b - c) }')"
# What the machine gives two independent processes (the ceiling on a shared machine): two
# 20-run halves with --jobs 1, one after the other and then at the same time.
sed 's/replicates: 40/replicates: 20/' "$tmp/bench.yaml" > "$tmp/half.yaml"
seq_t=""
par_t=""
for _ in $(seq 1 "$repeat"); do
  rm -rf "$tmp"/h1 "$tmp"/h2
  start=$(date +%s.%N)
  "$bfsim" sweep "$tmp/half.yaml" --out "$tmp/h1" --no-plots > /dev/null
  "$bfsim" sweep "$tmp/half.yaml" --out "$tmp/h2" --no-plots > /dev/null
  seq_t=$(min "$seq_t" "$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { print b - a }')")
  rm -rf "$tmp"/h1 "$tmp"/h2
  start=$(date +%s.%N)
  "$bfsim" sweep "$tmp/half.yaml" --out "$tmp/h1" --no-plots > /dev/null &
  "$bfsim" sweep "$tmp/half.yaml" --out "$tmp/h2" --no-plots > /dev/null
  wait
  par_t=$(min "$par_t" "$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { print b - a }')")
done
printf 'machine ceiling (two processes at once vs in turn): %.2fx\n' "$(awk -v a="$seq_t" -v b="$par_t" 'BEGIN { print a / b }')"
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)"
