#!/usr/bin/env python3
"""PNG plots of a bfsim sweep folder (bfsim sweep / bfsim sweep gather call it).

Usage: /usr/bin/python3 tools/sweep_plots.py SWEEP_DIR
Reads SWEEP_DIR/aggregate.csv and results.csv; writes SWEEP_DIR/plots/:
  METRIC_vs_AXIS.png   mean per value of AXIS (other axes averaged per point: one line per
                       value of the other axis when there are two), with the 95 % interval band
  METRIC_heatmap.png   mean over the first two axes (when the grid has at least two)
  min_separation_over_gamma_hist.png  histogram, split by whether condition (13) holds
Exit codes: 0 ok, 2 bad sweep folder, 3 matplotlib/numpy missing (Debian: python3-matplotlib).
"""
import csv
import json
import os
import sys
import warnings

try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
except ImportError as exc:  # pragma: no cover - depends on the machine
    print(f"sweep_plots.py: {exc}: install the Debian package python3-matplotlib", file=sys.stderr)
    sys.exit(3)

def fail(msg):
    print(f"sweep_plots.py: {msg}", file=sys.stderr)
    sys.exit(2)


def num(s):
    try:
        return float(s)
    except (TypeError, ValueError):
        return float("nan")


def axis_value(s):
    v = num(s)
    return v if v == v else s


def main():
    warnings.simplefilter("ignore", category=RuntimeWarning)  # nanmean of empty cells
    if len(sys.argv) != 2:
        fail("usage: sweep_plots.py SWEEP_DIR")
    d = sys.argv[1]
    try:
        with open(os.path.join(d, "sweep.json")) as f:
            info = json.load(f)
        with open(os.path.join(d, "aggregate.csv")) as f:
            agg = list(csv.DictReader(f))
        with open(os.path.join(d, "results.csv")) as f:
            res = list(csv.DictReader(f))
    except (OSError, ValueError) as exc:
        fail(f"{d}: {exc}")
    style = os.path.join(os.path.dirname(os.path.abspath(__file__)), "bfsim.mplstyle")
    if os.path.exists(style):
        plt.style.use(style)
    out = os.path.join(d, "plots")
    os.makedirs(out, exist_ok=True)
    header = list(agg[0].keys()) if agg else []
    axes = header[1:1 + int(info.get("axes", 0))]
    # The aggregated metrics, as aggregate.csv names them (bfsim's summary-metric table), less the
    # wall time.
    metrics = [c[:-len("_mean")] for c in header[1 + len(axes):]
               if c.endswith("_mean") and c != "wall_seconds_mean"]

    for m in metrics:
        if not any(r.get(f"{m}_mean") for r in agg):
            continue
        for ax in axes:
            others = [a for a in axes if a != ax]
            groups = {}
            for r in agg:
                key = r[others[0]] if len(others) == 1 else ""
                groups.setdefault(key, []).append(r)
            fig, p = plt.subplots(figsize=(6, 4))
            for key, rows in groups.items():
                if len(others) > 1:  # more than two axes: average the points' means per value
                    vals = {}
                    for r in rows:
                        vals.setdefault(axis_value(r[ax]), []).append(r)
                    xs = list(vals.keys())
                    mean = [np.nanmean([num(r[f"{m}_mean"]) for r in vals[x]]) for x in xs]
                    lo = [np.nanmean([num(r[f"{m}_ci95_lo"]) for r in vals[x]]) for x in xs]
                    hi = [np.nanmean([num(r[f"{m}_ci95_hi"]) for r in vals[x]]) for x in xs]
                else:
                    xs = [axis_value(r[ax]) for r in rows]
                    mean = [num(r[f"{m}_mean"]) for r in rows]
                    lo = [num(r[f"{m}_ci95_lo"]) for r in rows]
                    hi = [num(r[f"{m}_ci95_hi"]) for r in rows]
                numeric = all(isinstance(x, float) for x in xs)
                pos = xs if numeric else list(range(len(xs)))
                label = f"{others[0]} = {key}" if len(others) == 1 else None
                p.plot(pos, mean, marker="o", label=label)
                p.fill_between(pos, lo, hi, alpha=0.2)
                if not numeric:
                    p.set_xticks(pos)
                    p.set_xticklabels([str(x) for x in xs])
            p.set_xlabel(ax)
            p.set_ylabel(f"{m} (mean, 95 % interval)")
            if len(others) == 1:
                p.legend()
            fig.tight_layout()
            fig.savefig(os.path.join(out, f"{m}_vs_{ax}.png"))
            plt.close(fig)
        if len(axes) >= 2:
            a0, a1 = axes[0], axes[1]
            v0 = sorted({axis_value(r[a0]) for r in agg}, key=str if not all(isinstance(x, float) for x in {axis_value(r[a0]) for r in agg}) else None)
            v1 = sorted({axis_value(r[a1]) for r in agg}, key=str if not all(isinstance(x, float) for x in {axis_value(r[a1]) for r in agg}) else None)
            grid = np.full((len(v1), len(v0)), np.nan)
            cells = {}
            for r in agg:
                cells.setdefault((axis_value(r[a0]), axis_value(r[a1])), []).append(num(r[f"{m}_mean"]))
            for (x, y), vs in cells.items():
                grid[v1.index(y), v0.index(x)] = np.nanmean(vs)
            fig, p = plt.subplots(figsize=(6, 4.5))
            im = p.imshow(grid, origin="lower", aspect="auto", cmap="viridis")
            p.set_xticks(range(len(v0)))
            p.set_xticklabels([str(x) for x in v0])
            p.set_yticks(range(len(v1)))
            p.set_yticklabels([str(y) for y in v1])
            p.set_xlabel(a0)
            p.set_ylabel(a1)
            for i in range(len(v1)):
                for j in range(len(v0)):
                    if grid[i, j] == grid[i, j]:
                        p.text(j, i, f"{grid[i, j]:.3g}", ha="center", va="center", color="w", fontsize=8)
            fig.colorbar(im, label=f"{m} (mean)")
            fig.tight_layout()
            fig.savefig(os.path.join(out, f"{m}_heatmap.png"))
            plt.close(fig)

    ratio = [(num(r["min_separation_over_gamma"]), r["condition13_holds"] == "1") for r in res
             if r.get("status") == "completed" and r.get("min_separation_over_gamma")]
    if ratio:
        fig, p = plt.subplots(figsize=(6, 4))
        held = [x for x, h in ratio if h]
        failed = [x for x, h in ratio if not h]
        bins = np.histogram_bin_edges([x for x, _ in ratio], bins=min(30, max(5, len(ratio) // 3)))
        if held:
            p.hist(held, bins=bins, alpha=0.6, label=f"(13) holds ({len(held)} runs)")
        if failed:
            p.hist(failed, bins=bins, alpha=0.6, label=f"(13) fails ({len(failed)} runs)")
        p.axvline(1.0, color="k", linestyle="--", linewidth=1, label="min separation = gamma")
        p.set_xlabel("min separation / gamma")
        p.set_ylabel("runs")
        p.legend()
        fig.tight_layout()
        fig.savefig(os.path.join(out, "min_separation_over_gamma_hist.png"))
        plt.close(fig)
    return 0


if __name__ == "__main__":
    sys.exit(main())
