#!/usr/bin/python3
"""bfsim from Python in one page: load, check, run, plot the error; then the same team driven by
a control law written in Python.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/quickstart.py [OUTPUT_FOLDER]

Writes quickstart_error.png (and the run folders) into OUTPUT_FOLDER, or into a temporary
folder. ctest runs it as python_quickstart."""

import os
import pathlib
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import bfsim  # noqa: E402

HERE = pathlib.Path(__file__).resolve().parent
SCENARIO = HERE.parents[1] / "scenarios" / "paper_square.yaml"


class Proportional:
    """Zhao & Zelazo's bearing-only law, u_i = -a U_i sum_j P_{g_ij} g*_ij."""

    def bind(self, info):  # design data only: gains, d, followers, U_i
        self.a, self.U = info.a, info.U

    def command(self, slot, measurements, t):
        s = 0.0
        for _j, g, g_star in measurements:
            if g is not None:  # a bearing may be missing (out of range, occluded, dropped)
                s = s + g_star - g * (g @ g_star)  # P_g g* = (I - g g^T) g*
        return -self.a * self.U[slot] * s


def main():
    out = pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 else pathlib.Path(tempfile.mkdtemp(prefix="bfsim-"))
    out.mkdir(parents=True, exist_ok=True)

    sc = bfsim.load(SCENARIO, set={"duration": 40, "controller.T": 30})
    report = bfsim.check(sc)
    print("%s: %d robots, Assumption 1 (unique formation): %s" % (sc.name, sc.n, report["assumption1"]["holds"]))

    # The built-in finite-time law, with the CLI's run folder.
    ft = bfsim.run(sc, out=out / "finite_time", force=True)
    print("finite time : error %.3g m -> %.3g m at T = 30 s, convergence at %s s" %
          (ft.summary["error_initial"], ft.summary["error_at_T"], ft.summary["convergence_time"]))

    # The same team with a law written in Python.
    py = bfsim.run(sc, law=Proportional())
    print("Python law  : error %.3g m -> %.3g m at the end" %
          (py.summary["error_initial"], py.summary["error_final"]))

    fig, ax = plt.subplots(figsize=(6, 3.5))
    ax.semilogy(ft.metrics["t"], np.maximum(ft.metrics["error"], 1e-12), label="finite time (built in)")
    ax.semilogy(py.metrics["t"], np.maximum(py.metrics["error"], 1e-12), label="proportional (Python)")
    ax.axvline(30, color="0.5", lw=0.8, ls="--")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("||p - p*|| [m]")
    ax.legend()
    fig.tight_layout()
    png = out / "quickstart_error.png"
    fig.savefig(png, dpi=100)
    print("wrote", png)
    assert ft.summary["error_at_T"] < 1e-3 and py.summary["error_final"] < py.summary["error_initial"]
    return 0


if __name__ == "__main__":
    sys.exit(main())
