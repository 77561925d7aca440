"""Whole runs from Python: the CLI's run folder byte for byte, the arrays the recorder writes,
control laws written in Python."""

import csv
import json

import numpy as np
import pytest

import bfsim

SHORT = {"duration": 8}  # the paper scenario, shortened to keep the test quick
FILES = ["trajectory.csv", "metrics.csv", "events.csv", "scenario.yaml"]
TIMING = {"wall_seconds", "real_time_factor"}


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


def sets(d):
    return [a for k, v in d.items() for a in ("--set", "%s=%s" % (k, v))]


def test_run_with_out_writes_the_cli_folder_byte_for_byte(scenarios, cli, tmp_path):
    path = scenarios / "paper_square.yaml"
    cli("run", path, "--out", tmp_path / "cli", "--quiet", *sets(SHORT))
    run = bfsim.run(bfsim.load(path, set=SHORT), out=tmp_path / "py")
    assert run.out == str(tmp_path / "py")
    for name in FILES:
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name
    mine = json.loads((tmp_path / "py" / "summary.json").read_text())
    theirs = json.loads((tmp_path / "cli" / "summary.json").read_text())
    assert mine.keys() == theirs.keys()
    assert {k: v for k, v in mine.items() if k not in TIMING} == {k: v for k, v in theirs.items() if k not in TIMING}
    assert run.summary.keys() == theirs.keys()
    assert {k: v for k, v in run.summary.items() if k not in TIMING} == \
        {k: v for k, v in theirs.items() if k not in TIMING}


def test_run_arrays_are_the_recorded_rows(scenarios, tmp_path):
    sc = bfsim.load(scenarios / "paper_square.yaml", set={"duration": 3, "record.every": 7})
    run = bfsim.run(sc, out=tmp_path / "r")
    head, rows = read_csv(tmp_path / "r" / "trajectory.csv")
    assert head[2:] == list(bfsim.TRAJECTORY_COLUMNS)
    n = sc.n
    assert run.trajectory.shape == (len(rows) // n, n, 9)
    assert run.t.shape == (len(rows) // n,)
    want = np.array([[float(x) for x in r[2:]] for r in rows]).reshape(-1, n, 9)
    np.testing.assert_array_equal(run.trajectory, want)  # CSV numbers round-trip exactly
    np.testing.assert_array_equal(run.t, [float(r[0]) for r in rows[::n]])
    # every record_every ticks and the last
    assert run.t[-1] == pytest.approx(sc.duration)
    head, rows = read_csv(tmp_path / "r" / "metrics.csv")
    assert sorted(run.metrics) == sorted(head)
    for k, col in enumerate(head):
        np.testing.assert_array_equal(run.metrics[col], [float(r[k]) for r in rows])
    back = bfsim.load_run(tmp_path / "r")
    np.testing.assert_array_equal(back.p, run.trajectory[..., :3])
    np.testing.assert_array_equal(back.t, run.t)
    np.testing.assert_array_equal(back.metrics["error"], run.metrics["error"])
    assert back.scenario.name == sc.name and back.summary["ticks"] == run.summary["ticks"]


def test_every_metric_column_of_a_sensed_run_by_name(scenarios, tmp_path):
    # The metrics dicts come from the C++ column table: a sensed run has the sensing columns too,
    # in run() and load_run() alike, each equal to metrics.csv's column of that name.
    names = [c["name"] for c in bfsim.METRIC_COLUMNS]
    assert names[:3] == ["error", "min_separation", "min_clearance"]
    assert all(c["unit"] and c["doc"] and c["when"] for c in bfsim.METRIC_COLUMNS)
    run = bfsim.run(bfsim.load(scenarios / "paper_camera.yaml", set={"duration": 1}), out=tmp_path / "r")
    head, rows = read_csv(tmp_path / "r" / "metrics.csv")
    sensed = [c["name"] for c in bfsim.METRIC_COLUMNS if c["when"] in ("every run", "runs with a sensing block")]
    assert head == ["t"] + sensed  # every column a sensed run has, in the table's order
    assert "min_obstacle_clearance" in names and "min_obstacle_clearance" not in head
    arena = bfsim.run(bfsim.load(scenarios / "arena.yaml", set={"duration": 1}), out=tmp_path / "a")
    a_head, a_rows = read_csv(tmp_path / "a" / "metrics.csv")
    assert a_head == ["t"] + names  # the arena has obstacles and a sensing block: every column
    k = a_head.index("min_obstacle_clearance")
    np.testing.assert_array_equal(arena.metrics["min_obstacle_clearance"], [float(r[k]) for r in a_rows])
    assert 1.0 < arena.metrics["min_obstacle_clearance"].min() < 1.2  # the nearest body starts 1.1 m from a wall
    back = bfsim.load_run(tmp_path / "r")
    for k, col in enumerate(head):
        want = [float(r[k]) for r in rows]
        np.testing.assert_array_equal(run.metrics[col], want)
        np.testing.assert_array_equal(back.metrics[col], want)
    assert run.metrics["visible_edges"].max() > 0


def test_run_without_out_writes_nothing_and_seed_overrides(scenarios, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    run = bfsim.run(bfsim.load(scenarios / "paper_square.yaml", set={"duration": 1}), seed=7)
    assert run.out is None and run.status == "completed"
    assert run.summary["seed"] == 7
    assert list(tmp_path.iterdir()) == []


def test_out_folder_errors_are_input_errors(scenarios, tmp_path):
    sc = bfsim.load(scenarios / "paper_square.yaml", set={"duration": 0.5})
    bfsim.run(sc, out=tmp_path / "r")
    with pytest.raises(bfsim.InputError):
        bfsim.run(sc, out=tmp_path / "r")  # a previous run: needs force
    bfsim.run(sc, out=tmp_path / "r", force=True)


class Proportional:
    """Zhao & Zelazo's law u_i = -a U_i sum_j P_g g*_ij, from bearings only."""

    def __init__(self):
        self.info = None
        self.binds = 0

    def bind(self, info):
        self.info = info
        self.binds += 1

    def command(self, slot, measurements, t):
        s = np.zeros(self.info.d)
        for j, g, g_star in measurements:
            if g is not None:
                s += g_star - g * (g @ g_star)  # P_g g* = (I - g g^T) g*
        return -self.info.a * self.info.U[slot] * s


def test_a_python_proportional_law_gives_the_builtin_trajectory(scenarios, cli, tmp_path):
    path = scenarios / "paper_square.yaml"
    over = dict(SHORT, **{"controller.law": "proportional"})
    cli("run", path, "--out", tmp_path / "cli", "--quiet", *sets(over))
    sc = bfsim.load(path, set=over)
    law = Proportional()
    mine = bfsim.run(sc, law=law)
    builtin = bfsim.run(sc)
    assert law.binds == 1
    assert mine.trajectory.shape == builtin.trajectory.shape
    np.testing.assert_allclose(mine.trajectory, builtin.trajectory, rtol=0, atol=1e-12)
    np.testing.assert_allclose(mine.metrics["error"], builtin.metrics["error"], rtol=0, atol=1e-12)
    _, rows = read_csv(tmp_path / "cli" / "trajectory.csv")
    want = np.array([[float(x) for x in r[2:]] for r in rows]).reshape(mine.trajectory.shape)
    np.testing.assert_allclose(mine.trajectory, want, rtol=0, atol=1e-12)
    assert mine.summary["error_final"] < mine.summary["error_initial"]


def test_bind_gets_design_data_only(scenarios):
    law = Proportional()
    model = bfsim.Model(bfsim.load(scenarios / "paper_square.yaml"), law=law)
    info = law.info
    assert info.d == 2 and info.n == 4
    assert info.followers == [2, 3]
    assert len(info.U) == 2
    np.testing.assert_array_equal(info.U[1], [0.5, 0.5])  # S = 2I
    assert (info.a, info.b, info.h, info.T, info.tick) == (2, 5, 6, 50, 0.01)
    assert not any("p" == k or "start" in k or "target" in k for k in vars(info))
    assert model.law is law


def test_the_law_sees_bearings_of_length_d_and_targets(scenarios):
    seen = []

    class Spy:
        def command(self, slot, measurements, t):
            seen.append((slot, t, measurements))
            return (0.0, 0.0, 0.0)

    model = bfsim.Model(bfsim.load(scenarios / "paper_square.yaml", set={"duration": 0.02}), law=Spy())
    bfsim.run(model)
    slots = {s for s, _, _ in seen}
    assert slots == {0, 1}
    for _, _, ms in seen:
        assert len(ms) == 3  # complete graph of 4 robots
        for j, g, g_star in ms:
            assert isinstance(j, int)
            assert g.shape == (2,) and g_star.shape == (2,)
            assert np.linalg.norm(g) == pytest.approx(1) and np.linalg.norm(g_star) == pytest.approx(1)


def test_law_errors_reach_the_caller(scenarios):
    sc = bfsim.load(scenarios / "paper_square.yaml", set={"duration": 1})

    class Broken:
        def command(self, slot, measurements, t):
            raise RuntimeError("no law today")

    class WrongLength:
        def command(self, slot, measurements, t):
            return [1.0]

    with pytest.raises(RuntimeError, match="no law today"):
        bfsim.run(sc, law=Broken())
    with pytest.raises(ValueError, match="length 2"):
        bfsim.run(sc, law=WrongLength())
    with pytest.raises(TypeError):
        bfsim.Model(sc, law=object())


def test_ctrl_c_stops_a_run_as_it_stops_the_cli(scenarios, tmp_path):
    import os
    import signal
    import threading

    sc = bfsim.load(scenarios / "paper_square.yaml", set={"duration": 3000})
    timer = threading.Timer(0.5, os.kill, args=(os.getpid(), signal.SIGINT))
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        bfsim.run(sc, out=tmp_path / "r")
    timer.join()
    summary = json.loads((tmp_path / "r" / "summary.json").read_text())
    assert summary["status"] == "interrupted"
    assert 0 < summary["sim_seconds"] < 3000


class FiniteTime:
    """Eq. (9) as the built-in law computes it: u_i = (a + b mu_dot/mu) U_i sum_j (g_ij - g*_ij)."""

    def bind(self, info):
        self.info = info

    def command(self, slot, measurements, t):
        i = self.info
        s = np.zeros(i.d)
        for _j, g, g_star in measurements:
            if g is not None:
                s += g - g_star
        mdm = 0.0 if t >= i.T - 1e-9 * i.T else i.h / (i.T - t)
        return (i.a + i.b * mdm) * (i.U[slot] * s)


@pytest.mark.parametrize("name", ["paper_square.yaml", "tetra_3d.yaml"])
def test_a_python_finite_time_law_is_the_builtin_law(scenarios, name):
    sc = bfsim.load(scenarios / name, set={"duration": 5})
    mine, builtin = bfsim.run(sc, law=FiniteTime()), bfsim.run(sc)
    np.testing.assert_allclose(mine.trajectory, builtin.trajectory, rtol=0, atol=1e-12)
    assert {k: v for k, v in mine.summary.items() if k not in TIMING} == \
        {k: v for k, v in builtin.summary.items() if k not in TIMING}


def test_regression_load_run_refuses_a_trajectory_cut_at_a_record_boundary(scenarios, tmp_path):
    """regression (#23): a trajectory.csv cut after whole records read as a shorter run (the
    robots of a video froze); load_run names the file and its last line."""
    bfsim.run(bfsim.load(scenarios / "paper_square.yaml", set={"duration": 2}), out=tmp_path / "r")
    traj = tmp_path / "r" / "trajectory.csv"
    lines = traj.read_text().splitlines(keepends=True)
    assert len(lines) == 1 + 201 * 4
    traj.write_text("".join(lines[: 1 + 100 * 4]))
    with pytest.raises(bfsim.InputError) as info:
        bfsim.load_run(tmp_path / "r")
    assert str(info.value) == (
        f"{traj}:401:1: t: the trajectory ends at t = 0.99 s, the run at t = 2 s (metrics.csv): "
        "the file was cut or replaced"
    )

class InterruptAfter:
    """The finite-time law that gets Ctrl-C at its call number `calls` (0-based): the law raises
    KeyboardInterrupt itself, or signals the process and Python raises it at the next bytecode."""

    def __init__(self, calls, how):
        self.law, self.calls, self.how, self.n = FiniteTime(), calls, how, 0

    def bind(self, info):
        self.law.bind(info)

    def command(self, slot, measurements, t):
        if self.n == self.calls:
            if self.how == "raise":
                raise KeyboardInterrupt
            import os
            import signal
            os.kill(os.getpid(), signal.SIGINT)
        self.n += 1
        return self.law.command(slot, measurements, t)


@pytest.mark.parametrize("how", ["raise", "signal"])
def test_regression_ctrl_c_inside_a_python_law_still_writes_the_interrupted_folder(scenarios, tmp_path, how):
    """regression: KeyboardInterrupt in a Python law during run(out=...) left no run folder."""
    sc = bfsim.load(scenarios / "paper_square.yaml", set={"duration": 5, "record.every": 1})
    # 2 followers: calls 2k and 2k + 1 are tick k's. Call 201 is tick 100's second: ticks 0..99 stand.
    with pytest.raises(KeyboardInterrupt):
        bfsim.run(sc, out=tmp_path / "r", law=InterruptAfter(201, how))
    summary = json.loads((tmp_path / "r" / "summary.json").read_text())
    assert summary["status"] == "interrupted"
    assert summary["ticks"] == 99
    assert summary["sim_seconds"] == pytest.approx(0.99)
    back = bfsim.load_run(tmp_path / "r")
    assert len(back.metrics["t"]) == 100  # every tick 0..99, none of the tick that was cut
    assert back.metrics["t"][-1] == pytest.approx(summary["sim_seconds"])
    assert back.t[-1] == pytest.approx(summary["sim_seconds"])  # record.every 1: the last tick too
    assert back.p.shape == (100, 4, 3)
    # The ticks that stand are those of an uninterrupted run.
    whole = bfsim.run(sc, law=FiniteTime())
    np.testing.assert_array_equal(back.metrics["error"], whole.metrics["error"][:100])
    assert summary["error_final"] == whole.metrics["error"][99]
    assert {"trajectory.csv", "metrics.csv", "events.csv", "scenario.yaml", "summary.json"} <= \
        {p.name for p in (tmp_path / "r").iterdir()}
    assert not [p for p in (tmp_path / "r").iterdir() if p.name.endswith(".partial")]
