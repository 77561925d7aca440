#!/usr/bin/env bash
# Exact instruction counts of simulate() (callgrind, nothing else counted) for one or more build
# trees, side by side: builds tools/count_sim.cpp against each tree's libbfsim_core.a (the link line
# of its bench_sim) and runs it under valgrind.
# Usage: tools/count-sim.sh ROBOTS SECONDS TREE... (TREE: a source tree with a Release build/ in it;
#        ROBOTS = 0 runs scenarios/paper_square.yaml of this tree)
# e.g.   tools/count-sim.sh 1000 5 /tmp/oldtree .
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
robots=$1 seconds=$2
shift 2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for tree in "$@"; do
  tree=$(cd "$tree" && pwd)
  libs=$(sed 's/.* -o bench_sim //' "$tree/build/CMakeFiles/bench_sim.dir/link.txt" | sed "s# libbfsim_core.a# $tree/build/libbfsim_core.a#")
  # shellcheck disable=SC2086
  c++ -O3 -DNDEBUG -DBT_USE_DOUBLE_PRECISION -std=c++20 -I"$tree/build/include" -I"$tree/include" \
    -isystem /usr/include/bullet -isystem /usr/include/eigen3 "$here/tools/count_sim.cpp" -o "$tmp/count" $libs
  ir=$(valgrind --tool=callgrind --callgrind-out-file="$tmp/cg.out" --toggle-collect='bfsim::simulate*' \
         "$tmp/count" "$robots" "$seconds" 1 "$here/scenarios/paper_square.yaml" 2>&1 | sed -n 's/.*I *refs: *//p')
  printf "%-40s robots %-6s %6s s  Ir %s\n" "$tree" "$robots" "$seconds" "$ir"
done
