#!/usr/bin/env bash
# Checks what README command 1 (tools/paper.sh) promises in runs/paper_square/, as a newcomer
# would look at it: every file there and well-formed, the run completed and converged by T
# without a γ violation, the four figures real PNGs, and video.mp4 an H.264/yuv420p MP4 with
# the moov atom first (plays in a browser) lasting several seconds. .ci/run runs it right
# after command 1. Exit 0 when all hold; otherwise one line per failed check, exit 1.
set -euo pipefail
cd "$(dirname "$0")/.."
dir=${1:-runs/paper_square}
fail=0
bad() { echo "check-paper: $dir/$1: $2"; fail=1; }

for f in trajectory.csv metrics.csv events.csv summary.json scenario.yaml; do
  [ -s "$dir/$f" ] || bad "$f" "missing or empty"
done
[ "$(head -n1 "$dir/trajectory.csv" 2>/dev/null)" = "t,robot,x,y,z,vx,vy,vz,ux,uy,uz" ] ||
  bad trajectory.csv "header is not t,robot,x,y,z,vx,vy,vz,ux,uy,uz"
[ "$(head -n1 "$dir/metrics.csv" 2>/dev/null | cut -d, -f1-3)" = "t,error,min_separation" ] ||
  bad metrics.csv "header does not start t,error,min_separation"

# The run itself: completed, converged before T, no pair closer than γ, no NaN anywhere.
/usr/bin/python3 - "$dir" <<'PY' || fail=1
import json, math, sys
d = sys.argv[1]
try:
    s = json.load(open(f"{d}/summary.json"))
except Exception as e:
    print(f"check-paper: {d}/summary.json: not JSON ({e})"); sys.exit(1)
problems = []
if s.get("status") != "completed": problems.append(f"status {s.get('status')!r}, not 'completed'")
ct, T = s.get("convergence_time"), s.get("T")
if ct is None or T is None or not ct <= T: problems.append(f"convergence_time {ct} not <= T {T}")
e = s.get("error_at_T")
if e is None or not e <= s.get("tolerance", 0): problems.append(f"error_at_T {e} above the tolerance")
if s.get("gamma_violations") != 0: problems.append(f"gamma_violations {s.get('gamma_violations')}")
if not s.get("assumption1", {}).get("holds"): problems.append("assumption1 does not hold")
for k, v in s.items():
    if isinstance(v, float) and not math.isfinite(v): problems.append(f"{k} is {v}")
rows = open(f"{d}/trajectory.csv").read().splitlines()[1:]
last_t = float(rows[-1].split(",")[0]) if rows else -1.0
if abs(last_t - s.get("sim_seconds", -2.0)) > 1e-9: problems.append(
    f"trajectory.csv ends at t = {last_t}, summary says sim_seconds = {s.get('sim_seconds')}")
for p in problems: print(f"check-paper: {d}/summary.json: {p}")
sys.exit(1 if problems else 0)
PY

for f in fig1_trajectories fig2_controls fig3_error fig4_separation; do
  p="$dir/$f.png"
  if [ ! -s "$p" ] || [ "$(head -c 8 "$p" | od -An -tx1 | tr -d ' \n')" != "89504e470d0a1a0a" ]; then
    bad "$f.png" "missing or not a PNG"
  elif [ "$(stat -c %s "$p")" -lt 20000 ]; then
    bad "$f.png" "only $(stat -c %s "$p") bytes: an empty figure?"
  fi
done

v="$dir/video.mp4"
if [ ! -s "$v" ]; then
  bad video.mp4 "missing or empty"
else
  info=$(ffprobe -v error -select_streams v:0 -show_entries stream=codec_name,pix_fmt,nb_frames \
         -show_entries format=duration -of default=nw=1 "$v" 2>&1) || bad video.mp4 "ffprobe fails: $info"
  grep -qx "codec_name=h264" <<<"$info" || bad video.mp4 "not H.264 ($info)"
  grep -qx "pix_fmt=yuv420p" <<<"$info" || bad video.mp4 "not yuv420p ($info)"
  dur=$(sed -n 's/^duration=//p' <<<"$info")
  awk -v d="${dur:-0}" 'BEGIN { exit !(d >= 5) }' || bad video.mp4 "lasts ${dur:-?} s, expected >= 5 s"
  # +faststart: the moov atom comes before mdat, so a browser plays it while it loads.
  first=$(/usr/bin/python3 -c '
import struct, sys
f = open(sys.argv[1], "rb"); seen = []
while True:
    h = f.read(8)
    if len(h) < 8: break
    n, kind = struct.unpack(">I4s", h); seen.append(kind.decode("latin-1"))
    if n < 8: break
    f.seek(n - 8, 1)
print(" ".join(seen))' "$v")
  case " $first " in *" moov "*" mdat "*) ;; *) bad video.mp4 "moov does not precede mdat (atoms: $first)";; esac
fi

if [ $fail -eq 0 ]; then
  echo "check-paper: $dir: every promised file present and well-formed (run converged, 4 PNGs, H.264 video)"
fi
exit $fail
