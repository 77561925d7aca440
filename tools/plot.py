#!/usr/bin/env python3
"""PNG plots of a bfsim run folder: the paper's Fig. 1-3 and the minimum separation.

Usage: /usr/bin/python3 tools/plot.py RUN_DIR
Writes RUN_DIR/fig1_trajectories.png, fig2_controls.png, fig3_error.png, fig4_separation.png.
Exit codes: 0 ok, 2 bad run folder, 3 matplotlib/numpy missing (Debian: python3-matplotlib).
"""
import csv
import json
import os
import sys

try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
except ImportError as exc:  # pragma: no cover - depends on the machine
    print(f"plot.py: {exc}: install the Debian package python3-matplotlib", file=sys.stderr)
    sys.exit(3)


def fail(msg):
    print(f"plot.py: {msg}", file=sys.stderr)
    sys.exit(2)


def load(run):
    try:
        with open(os.path.join(run, "summary.json")) as f:
            summary = json.load(f)
        traj = {}
        binary = os.path.join(run, "trajectory.bin")
        if os.path.exists(binary):
            # "BFSIMTR1", uint32 robots, uint32 fields (9), then float64 records (see recorder.hpp)
            with open(binary, "rb") as f:
                head = f.read(16)
                if head[:8] != b"BFSIMTR1":
                    raise ValueError("trajectory.bin: bad magic")
                n, fields = np.frombuffer(head[8:], dtype="<u4")
                data = np.fromfile(f, dtype="<f8")
            data = data[: data.size - data.size % (1 + n * fields)].reshape(-1, 1 + n * fields)
            for i, r in enumerate(summary["team"]):
                cols = data[:, 1 + i * fields: 1 + (i + 1) * fields]
                traj[r["name"]] = np.column_stack([data[:, 0], cols[:, 0:3], cols[:, 6:9]]).tolist()
        else:
            with open(os.path.join(run, "trajectory.csv")) as f:
                for row in csv.DictReader(f):
                    traj.setdefault(row["robot"], []).append(
                        [float(row[k]) for k in ("t", "x", "y", "z", "ux", "uy", "uz")])
        with open(os.path.join(run, "metrics.csv")) as f:
            metrics = np.array([[float(r[k]) for k in ("t", "error", "min_separation")]
                                for r in csv.DictReader(f)])
    except (OSError, KeyError, ValueError, json.JSONDecodeError) as exc:
        fail(f"{run}: not a complete bfsim run folder ({exc})")
    return summary, {k: np.array(v) for k, v in traj.items()}, metrics


def at(track, t):
    return track[np.argmin(np.abs(track[:, 0] - t))]


def main():
    if len(sys.argv) != 2:
        fail("usage: plot.py RUN_DIR")
    run = sys.argv[1]
    summary, traj, metrics = load(run)
    team = summary["team"]
    edges = summary["graph_edges"]
    T = summary["T"]
    gamma = summary["gamma"]
    name = summary["scenario"]
    d = summary["dimension"]
    end = metrics[-1, 0]
    roles = {r["name"]: r["role"] for r in team}
    followers = [r["name"] for r in team if r["role"] == "follower"]
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    here = os.path.dirname(os.path.abspath(__file__))
    # Installed (share/bfsim/) the style sits beside this script; in the source tree, in assets/.
    for style in (os.path.join(here, "bfsim.mplstyle"), os.path.join(here, "..", "assets", "bfsim.mplstyle")):
        if os.path.exists(style):
            plt.style.use(style)
            break

    # Fig. 1: trajectories with the formation at t = 0, an intermediate time and T.
    fig, ax = plt.subplots(figsize=(7, 6))
    t_mid = min(10.0, T / 5) if T > 10 else T / 2
    for t, style, col, label in ((0.0, "--", "tab:blue", "t = 0 s"),
                                 (t_mid, "--", "tab:purple", f"t = {t_mid:g} s"),
                                 (min(T, end), "-", "tab:red", f"t = {min(T, end):g} s")):
        for k, (a, b) in enumerate(edges):
            pa, pb = at(traj[a], t), at(traj[b], t)
            ax.plot([pa[1], pb[1]], [pa[2], pb[2]], style, color=col, lw=1.2,
                    label=label if k == 0 else None)
    for i, r in enumerate(team):
        tr = traj[r["name"]]
        if r["role"] == "leader":
            ax.plot(tr[0, 1], tr[0, 2], "*", ms=16, color=colours[i % len(colours)], label=r["name"])
        else:
            ax.plot(tr[:, 1], tr[:, 2], ":", lw=2, color=colours[i % len(colours)], label=r["name"])
            ax.plot(tr[0, 1], tr[0, 2], "o", ms=8, color=colours[i % len(colours)])
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(f"{name}: positions" + (" (x-y projection)" if d == 3 else ""))
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="best")
    fig.tight_layout()
    fig.savefig(os.path.join(run, "fig1_trajectories.png"))
    plt.close(fig)

    # Fig. 2: control inputs per axis.
    axes_names = ["x", "y", "z"][:d]
    fig, axs = plt.subplots(d, 1, figsize=(8, 2.6 * d), sharex=True)
    for k, axis in enumerate(axes_names):
        for i, f in enumerate(followers):
            tr = traj[f]
            axs[k].plot(tr[:, 0], tr[:, 4 + k], lw=1.3, label=f)
        axs[k].axvline(T, color="gray", ls="--", lw=1)
        axs[k].set_ylabel(f"u_{axis}")
        axs[k].set_title(f"({chr(97 + k)}) along the {axis.upper()}-axis", fontsize=9)
        axs[k].grid(alpha=0.3)
    axs[0].legend(fontsize=8)
    axs[-1].set_xlabel("t [s]")
    fig.suptitle(f"{name}: control inputs of the followers")
    fig.tight_layout()
    fig.savefig(os.path.join(run, "fig2_controls.png"))
    plt.close(fig)

    # Fig. 3: formation error, linear and log.
    fig, axs = plt.subplots(1, 2, figsize=(10, 3.8))
    for ax, log in zip(axs, (False, True)):
        err = metrics[:, 1]
        ax.plot(metrics[:, 0], np.maximum(err, 1e-300) if log else err, lw=1.5)
        ax.axvline(T, color="tab:red", ls="--", lw=1, label=f"T = {T:g} s")
        ax.axhline(summary["tolerance"], color="gray", ls=":", lw=1, label="tolerance")
        if log:
            ax.set_yscale("log")
        ax.set_xlabel("t [s]")
        ax.set_ylabel("||p - p*|| [m]")
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=8)
    fig.suptitle(f"{name}: formation tracking error")
    fig.tight_layout()
    fig.savefig(os.path.join(run, "fig3_error.png"))
    plt.close(fig)

    # Fig. 4: minimum separation against gamma.
    fig, ax = plt.subplots(figsize=(8, 3.5))
    ax.plot(metrics[:, 0], metrics[:, 2], lw=1.5, label="min separation")
    ax.axhline(gamma, color="tab:red", ls="--", lw=1.2, label=f"gamma = {gamma:g} m")
    ax.axvline(T, color="gray", ls=":", lw=1)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("min_ij ||p_i - p_j|| [m]")
    ax.set_ylim(bottom=0)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title(f"{name}: minimum separation")
    fig.tight_layout()
    fig.savefig(os.path.join(run, "fig4_separation.png"))
    plt.close(fig)
    return 0


if __name__ == "__main__":
    sys.exit(main())
