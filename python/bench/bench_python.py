#!/usr/bin/python3
"""What a control law written in Python costs, and what two threads give (the GIL is released
while stepping). Run from a Release build:

    PYTHONPATH=build/python /usr/bin/python3 python/bench/bench_python.py [--smoke]

Prints the paper scenario's wall time with the built-in finite-time law and with the same law
written in Python (and their largest trajectory difference), then steps/s of one thread and of
two threads stepping two models."""

import argparse
import multiprocessing
import os
import pathlib
import threading
import time

import numpy as np

import bfsim

SCENARIO = pathlib.Path(__file__).resolve().parents[2] / "scenarios" / "paper_square.yaml"


class FiniteTime:
    """Eq. (9): u_i = (a + b mu_dot/mu) U_i sum_j (g_ij - g*_ij), as the built-in law."""

    def bind(self, info):
        self.a, self.b, self.h, self.T, self.U, self.d = info.a, info.b, info.h, info.T, info.U, info.d

    def command(self, slot, measurements, t):
        s = np.zeros(self.d)
        for _j, g, g_star in measurements:
            if g is not None:
                s += g - g_star
        mdm = 0.0 if t >= self.T - 1e-9 * self.T else self.h / (self.T - t)
        return (self.a + self.b * mdm) * (self.U[slot] * s)


def timed(f):
    t0 = time.perf_counter()
    r = f()
    return time.perf_counter() - t0, r


def cpu_timed(f):
    """(wall s, this process's CPU s, result): CPU time is steadier on a busy machine."""
    c0, t0 = time.process_time(), time.perf_counter()
    r = f()
    return time.perf_counter() - t0, time.process_time() - c0, r


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--smoke", action="store_true", help="a short run (CI proves it works)")
    args = ap.parse_args()
    sets = {"duration": 2} if args.smoke else {}
    sc = bfsim.load(SCENARIO, set=sets)

    bfsim.run(sc)  # warm up
    best = {}
    for _ in range(1 if args.smoke else 3):  # the best of three of each, alternated
        for name, law in (("builtin", None), ("python", FiniteTime())):
            w, c, r = cpu_timed(lambda: bfsim.run(sc, law=law))
            if name not in best or c < best[name][1]:
                best[name] = (w, c, r)
    (wb, cb, builtin), (wp, cp, python) = best["builtin"], best["python"]
    diff = float(np.max(np.abs(builtin.trajectory - python.trajectory)))
    ticks = builtin.summary["ticks"] + 1
    calls = ticks * len(builtin.model.followers)
    print("paper_square, %g s simulated, %d ticks, %d command() calls" % (sc.duration, ticks, calls))
    print("  built-in finite_time law : %.3f s wall, %.3f s CPU" % (wb, cb))
    print("  same law in Python       : %.3f s wall, %.3f s CPU  (CPU x%.2f, wall x%.2f; %.1f us CPU per call)" %
          (wp, cp, cp / cb, wp / wb, 1e6 * (cp - cb) / calls))
    print("  largest trajectory difference: %.3g" % diff)

    model = bfsim.Model(sc)
    n = 2000 if args.smoke else 40000

    def work():
        s = bfsim.State(model)
        bfsim.step(model, s, n=n)

    def together(make):
        workers = [make(target=work) for _ in range(2)]
        for w in workers:
            w.start()
        for w in workers:
            w.join()

    t1, _ = timed(work)
    t2, _ = timed(lambda: together(threading.Thread))
    # Two processes: what the machine gives two workers when no GIL is shared at all.
    t3, _ = timed(lambda: together(multiprocessing.get_context("fork").Process))
    print("stepping (%d physics steps per worker; %d CPUs, load average %.1f)" %
          (n, os.cpu_count(), os.getloadavg()[0]))
    print("  one thread    : %.0f steps/s" % (n / t1))
    print("  two threads   : %.0f steps/s in total (x%.2f)" % (2 * n / t2, t1 * 2 / t2))
    print("  two processes : %.0f steps/s in total (x%.2f)" % (2 * n / t3, t1 * 2 / t3))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
