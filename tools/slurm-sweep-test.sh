#!/usr/bin/env bash
# End-to-end test of `bfsim sweep --slurm` on a real one-node Slurm cluster (tools/slurm-local.sh):
# a 4-run sweep through a 2-task job array and the dependent gather job must give the same
# results.csv as the local run (wall_seconds aside). No fake sbatch: if Slurm cannot start, this
# fails with the daemons' logs. Every daemon it started is stopped on exit (also on failure).
#
#   tools/slurm-sweep-test.sh BFSIM_EXE SOURCE_DIR
set -euo pipefail
bfsim=$1
src=$2
here=$(cd "$(dirname "$0")" && pwd)
tmp=$(mktemp -d /tmp/bfsim-slurm-test.XXXXXX)
cluster="$tmp/cluster"

cleanup() {
  local rc=$?
  if [[ $rc -ne 0 ]]; then
    echo "---- slurm-sweep-test failed (exit $rc); logs:" >&2
    "$here/slurm-local.sh" logs "$cluster" >&2 || true
    for f in "$tmp"/slurm/slurm/*.out; do [[ -f "$f" ]] && { echo "===== $f" >&2; cat "$f" >&2; }; done
  fi
  "$here/slurm-local.sh" stop "$cluster" || true
  rm -rf "$tmp"
  exit $rc
}
trap cleanup EXIT
trap 'exit 130' INT TERM

"$here/slurm-local.sh" start "$cluster"
# shellcheck disable=SC1091
source "$cluster/env.sh"

cat > "$tmp/s.yaml" <<EOF
sweep: slurmtest
scenario: $src/scenarios/paper_square.yaml
set: {duration: 2}
grid:
  controller.T: [1, 1.5]
random: {replicates: 2, seed: 5, perturb_starts: 0.3, fields: {controller.a: {uniform: [1, 3]}}}
EOF

"$bfsim" sweep "$tmp/s.yaml" --out "$tmp/local" --jobs 2 --no-plots
"$bfsim" sweep "$tmp/s.yaml" --out "$tmp/slurm" --slurm --array-max 2 --no-plots
read -r _ array < <(grep '^array ' "$tmp/slurm/slurm/jobs.txt")
read -r _ gather < <(grep '^gather ' "$tmp/slurm/slurm/jobs.txt")
echo "array job $array, gather job $gather"

state() { scontrol show job "$1" 2>/dev/null | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p' | sort -u | tr '\n' ' '; }
deadline=$((SECONDS + 240))
while true; do
  g=$(state "$gather")
  case "$g" in
    "COMPLETED ") break ;;
    *FAILED*|*CANCELLED*|*TIMEOUT*|*NODE_FAIL*) echo "gather job $gather: $g (array: $(state "$array"))" >&2; exit 1 ;;
  esac
  if (( SECONDS > deadline )); then
    echo "timed out waiting for the jobs: array $(state "$array"), gather $g" >&2
    squeue >&2 || true
    exit 1
  fi
  sleep 1
done
echo "array: $(state "$array"); gather: $(state "$gather")"
[[ "$(state "$array")" == "COMPLETED " ]] || { echo "array job did not complete" >&2; exit 1; }
grep -q "4 of 4 runs finished (0 failed, 0 missing)" "$tmp/slurm/slurm/gather.out"

/usr/bin/python3 - "$tmp/local/results.csv" "$tmp/slurm/results.csv" <<'EOF'
import csv, sys
def rows(p):
    with open(p) as f:
        r = list(csv.reader(f))
    w = r[0].index("wall_seconds")
    return [x[:w] + x[w + 1:] for x in r]
a, b = rows(sys.argv[1]), rows(sys.argv[2])
assert len(a) == 5, f"local results: {len(a)} lines"
assert a == b, "Slurm results differ from the local ones:\n" + "\n".join(
    f"local: {x}\nslurm: {y}" for x, y in zip(a, b) if x != y)
print("slurm-sweep-test: Slurm results.csv == local results.csv (wall_seconds aside), 4 runs")
EOF
