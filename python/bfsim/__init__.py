"""bfsim from Python: finite-time bearing-only formation control.

    import bfsim
    sc = bfsim.load("scenarios/paper_square.yaml", set={"controller.T": 30})
    bfsim.check(sc)                      # the keys of `bfsim check --json`
    run = bfsim.run(sc, out="runs/x")    # the CLI's run folder, byte for byte
    run.summary, run.metrics["error"], run.trajectory, run.t

    model = bfsim.Model(sc, law=MyLaw())  # any object with command(slot, measurements, t)
    state = bfsim.State(model)
    bfsim.step(model, state, n=100)      # releases the GIL
    state.p, state.v, state.u            # read-only numpy views, shape (robots, 3)

A control law in Python is an object with
    command(self, slot, measurements, t) -> vector of length d (or 3)
where `slot` indexes the followers, `measurements` is a list of
(neighbour_index, bearing or None, target_bearing) with bearings as numpy arrays of length d,
and optionally
    bind(self, info)
called once with the design data (info.d, info.n, info.followers, info.U, info.a, info.b,
info.h, info.T, info.tick, info.law) -- never with positions.
"""

import json as _json
import os as _os

from . import _bfsim
from ._bfsim import InputError, Model, Scenario, State, step

__version__ = _bfsim.__version__
for _c in (InputError, Model, Scenario, State):
    try:
        _c.__module__ = "bfsim"
    except (AttributeError, TypeError):
        pass

__all__ = [
    "InputError", "Model", "Scenario", "State", "Run", "RecordedRun",
    "load", "loads", "check", "run", "step", "load_run",
]

# Columns of Run.trajectory's last axis: the order of trajectory.csv after t, robot.
TRAJECTORY_COLUMNS = ("x", "y", "z", "vx", "vy", "vz", "ux", "uy", "uz")

# metrics.csv's columns after t, from the C++ table (bfsim/io/metric_columns.hpp): per column a
# dict of name, unit, doc and when (which runs have it). Run.metrics and RecordedRun.metrics hold
# t and each column the run has, under its name.
METRIC_COLUMNS = tuple(_bfsim.metric_columns())


def _yaml_value(v):
    """A Python value as the YAML text of a --set override (strings are YAML text as given)."""
    if isinstance(v, str):
        return v
    if isinstance(v, bool):
        return "true" if v else "false"
    if hasattr(v, "tolist"):  # numpy scalars and arrays
        v = v.tolist()
    return _json.dumps(v)  # JSON is YAML: numbers, lists, mappings


def _overrides(set):
    if set is None:
        return []
    if isinstance(set, dict):
        return ["%s=%s" % (k, _yaml_value(v)) for k, v in set.items()]
    if isinstance(set, str):
        return [set]
    return [str(s) for s in set]


def load(path, set=None):
    """Parse and validate a scenario file. `set`: {"dotted.path": value} (or "k=v" strings),
    as the CLI's --set. Raises bfsim.InputError (with .file, .line, .column, .field)."""
    return _bfsim.load_scenario(_os.fspath(path), _overrides(set))


def loads(text, source="<string>", set=None):
    """Parse and validate a scenario from YAML text; `source` names it in messages."""
    return _bfsim.parse_scenario(text, source, _overrides(set))


def check(sc):
    """Assumption 1 and conditions (13), (14): a dict with the keys of `bfsim check --json`."""
    return _json.loads(_bfsim.check_json(sc))


class Run:
    """A finished run: summary (dict, as summary.json), metrics (dict of arrays per tick: t and
    every metrics.csv column the run has, see METRIC_COLUMNS), trajectory ([records, robots, 9] in the
    columns TRAJECTORY_COLUMNS) at the times t, and the folder written (out) if any."""

    def __init__(self, model, summary, metrics, t, trajectory, out):
        self.model = model
        self.summary = summary
        self.metrics = metrics
        self.t = t
        self.trajectory = trajectory
        self.out = out

    @property
    def status(self):
        return self.summary["status"]

    def __repr__(self):
        return "<bfsim.Run '%s': %s, %d records>" % (
            self.summary.get("scenario"), self.summary.get("status"), len(self.t))


def run(sc, out=None, law=None, seed=None, force=False, allow_nonunique=False):
    """Simulate a scenario (or a Model) to its duration, as `bfsim run` does.

    out: a run folder to write (the CLI's files, byte for byte); None writes nothing.
    law: a Python control law used instead of controller.law. seed: overrides the scenario's.
    force: replace a previous run in `out`. The GIL is released while simulating."""
    if isinstance(sc, Model):
        if law is not None or seed is not None or allow_nonunique:
            raise ValueError("bfsim.run: pass law/seed/allow_nonunique when making the Model")
        model = sc
    else:
        model = Model(sc, law=law, allow_nonunique=allow_nonunique, seed=seed)
    folder = "" if out is None else _os.fspath(out)
    text, metrics, t, traj = _bfsim.run_model(model, folder, bool(force))
    return Run(model, _json.loads(text), metrics, t, traj, None if out is None else folder)


class RecordedRun:
    """A run folder read back: scenario, t (record times), p ([records, robots, 3]) and
    metrics (dict of arrays per tick: t and every metrics.csv column of the folder)."""

    def __init__(self, dir, scenario, t, p, metrics):
        self.dir = dir
        self.scenario = scenario
        self.t = t
        self.p = p
        self.metrics = metrics
        path = _os.path.join(dir, "summary.json")
        self.summary = None
        if _os.path.exists(path):
            with open(path, encoding="utf-8") as f:
                self.summary = _json.load(f)

    def __repr__(self):
        return "<bfsim.RecordedRun %r: %d records>" % (self.dir, len(self.t))


def load_run(dir):
    """Read a run folder (scenario.yaml, trajectory, metrics.csv, summary.json)."""
    dir = _os.fspath(dir)
    scenario, t, p, metrics = _bfsim.load_run(dir)
    return RecordedRun(dir, scenario, t, p, metrics)
