"""Model and State from Python: stepping, numpy views without copies, copies, the GIL."""

import threading
import time

import numpy as np
import pytest

import bfsim


@pytest.fixture
def model(scenarios):
    return bfsim.Model(bfsim.load(scenarios / "paper_square.yaml"))


def test_a_new_state_is_at_the_starts(model):
    s = bfsim.State(model)
    assert s.t == 0 and s.tick == 0 and s.steps == 0
    assert s.p.shape == (4, 3) and s.v.shape == (4, 3) and s.u.shape == (4, 3)
    np.testing.assert_array_equal(s.p[2], [-1.5, -2, 0])
    np.testing.assert_array_equal(s.v, 0)
    assert model.n == 4 and model.d == 2 and model.followers == [2, 3]


def test_views_share_the_states_memory_across_steps(model):
    s = bfsim.State(model)
    p, v, u = s.p, s.v, s.u
    p0 = p.copy()
    bfsim.step(model, s, n=50)
    assert s.steps == 50 and s.t == pytest.approx(0.25)  # physics step 1/200 s
    assert s.tick == 25  # control tick 0.01 s: a tick before every second step
    for old, new in ((p, s.p), (v, s.v), (u, s.u)):
        assert np.shares_memory(old, new)
        assert old.ctypes.data == new.ctypes.data
    assert not np.array_equal(p, p0)  # the old view sees the new positions: no copy
    np.testing.assert_array_equal(p, s.p)
    assert np.any(u != 0)


def test_views_are_read_only(model):
    s = bfsim.State(model)
    for a in (s.p, s.v, s.u):
        assert not a.flags.writeable
        with pytest.raises(ValueError):
            a[0, 0] = 1.0
        with pytest.raises(ValueError):
            a.setflags(write=True)


def test_a_view_keeps_its_state_alive(model):
    s = bfsim.State(model)
    bfsim.step(model, s, n=10)
    p = s.p
    want = p.copy()
    del s
    import gc
    gc.collect()
    np.testing.assert_array_equal(p, want)
    assert isinstance(p.base, bfsim.State)


def test_copy_is_an_independent_snapshot(model):
    s = bfsim.State(model)
    bfsim.step(model, s, n=20)
    c = s.copy()
    assert not np.shares_memory(c.p, s.p)
    np.testing.assert_array_equal(c.p, s.p)
    bfsim.step(model, s, n=20)
    bfsim.step(model, c, n=20)
    # the copy continues exactly as the original (same values, same streams)
    np.testing.assert_array_equal(c.p, s.p)
    assert c.t == s.t


def test_stepping_matches_a_run(scenarios):
    sc = bfsim.load(scenarios / "paper_square.yaml", set={"duration": 1})
    model = bfsim.Model(sc)
    run = bfsim.run(model)
    s = bfsim.State(model)
    # the run's last record is tick `ticks`, taken before physics step ticks * steps_per_tick
    bfsim.step(model, s, n=model.ticks * model.steps_per_tick)
    np.testing.assert_array_equal(s.p, run.trajectory[-1, :, 0:3])
    bfsim.step(model, s)  # takes tick `ticks`, then moves
    np.testing.assert_array_equal(s.u, run.trajectory[-1, :, 6:9])
    assert s.error == run.metrics["error"][-1]


def test_regression_step_refuses_a_state_of_another_model_of_the_same_size(model, scenarios):
    """regression: a State made for another Model of as many robots was stepped (and could crash)."""
    # Same file, same robot count; only a gain differs: still another Model.
    other = bfsim.Model(bfsim.load(scenarios / "paper_square.yaml", set={"controller.T": 30}))
    assert other.n == model.n
    s = bfsim.State(other)
    with pytest.raises(ValueError, match="made for another model"):
        bfsim.step(model, s)
    assert s.steps == 0 and s.tick == 0  # refused before anything moved
    # A model built twice from one scenario is two models too; its own model steps it.
    twin = bfsim.Model(bfsim.load(scenarios / "paper_square.yaml"))
    with pytest.raises(ValueError, match="made for another model"):
        bfsim.step(twin, bfsim.State(model))
    # A copy belongs to the original's model.
    c = bfsim.State(model).copy()
    bfsim.step(model, c, n=3)
    assert c.steps == 3
    with pytest.raises(ValueError, match="made for another model"):
        bfsim.step(other, c)


def test_regression_a_state_of_a_model_with_other_followers_is_refused_not_a_crash(scenarios):
    """regression: stepping a State of a model whose followers differ (same robot count) crashed."""
    import subprocess
    import sys
    # The same four robots, but F1 made a leader: one follower instead of two, so the law's
    # slots, the commands and the sensors' memory all differ in size. In a child process, so a
    # crash fails the test instead of killing pytest.
    code = """
import bfsim, sys
path = sys.argv[1]
a = bfsim.Model(bfsim.load(path))
f1 = "{name: F1, role: follower, start: [-1.5, -2],  target: [1, -4], S: [1, 1]}"
text = open(path).read()
assert f1 in text
text = text.replace(f1, "{name: F1, role: leader, start: [-1.5, -2]}")
b = bfsim.Model(bfsim.loads(text, source=path))
assert (a.n, len(a.followers), b.n, len(b.followers)) == (4, 2, 4, 1), (a.followers, b.followers)
try:
    bfsim.step(a, bfsim.State(b), n=10)
except ValueError as e:
    print("refused:", e)
"""
    r = subprocess.run([sys.executable, "-c", code, str(scenarios / "paper_square.yaml")],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    assert "refused: bfsim.step: the state was made for another model" in r.stdout


def test_step_releases_the_gil(model):
    """Python keeps running while another thread steps in C++; two threads both progress."""
    a, b = bfsim.State(model), bfsim.State(model)
    done = threading.Event()

    def work(s):
        bfsim.step(model, s, n=20000)

    ta = threading.Thread(target=work, args=(a,))
    tb = threading.Thread(target=work, args=(b,))
    counter = 0
    ta.start()
    tb.start()
    while ta.is_alive() or tb.is_alive():
        counter += 1
        time.sleep(0.0005)
    ta.join()
    tb.join()
    done.set()
    assert a.steps == 20000 and b.steps == 20000
    np.testing.assert_array_equal(a.p, b.p)  # same model, same start: same result
    assert counter > 10  # the main thread ran Python code meanwhile


def test_a_python_law_steps_from_threads(scenarios):
    class Zero:
        def command(self, slot, measurements, t):
            return np.zeros(2)

    model = bfsim.Model(bfsim.load(scenarios / "paper_square.yaml"), law=Zero())
    states = [bfsim.State(model) for _ in range(2)]
    threads = [threading.Thread(target=bfsim.step, args=(model, s, 500)) for s in states]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for s in states:
        assert s.steps == 500
        np.testing.assert_array_equal(s.u, 0)


def test_two_threads_stepping_one_state_take_turns(model):
    s = bfsim.State(model)
    threads = [threading.Thread(target=bfsim.step, args=(model, s, 1000)) for _ in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert s.steps == 2000
    alone = bfsim.State(model)
    bfsim.step(model, alone, n=2000)
    np.testing.assert_array_equal(s.p, alone.p)


def test_ctrl_c_interrupts_stepping(model):
    import os
    import signal

    s = bfsim.State(model)
    timer = threading.Timer(0.3, os.kill, args=(os.getpid(), signal.SIGINT))
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        bfsim.step(model, s, n=10**9)
    timer.join()
    assert 0 < s.steps < 10**9 and s.steps % 8192 == 0


# A law that reaches for the State being stepped (its copy() or another step of it): in a child
# process with a timeout, so a deadlock fails the test instead of hanging the suite.
REENTRANT = """
import sys, bfsim
path, what = sys.argv[1], sys.argv[2]

class Law:
    state = None
    calls = 0
    def command(self, slot, measurements, t):
        self.calls += 1
        if self.calls == 3:
            if what == "copy":
                self.state.copy()
            else:
                bfsim.step(model, self.state)
        return (0.0, 0.0)

law = Law()
model = bfsim.Model(bfsim.load(path), law=law)
law.state = s = bfsim.State(model)
try:
    bfsim.step(model, s, n=10)
except RuntimeError as e:
    print("raised:", e)
print("steps", s.steps)
c = s.copy()  # after the step the State is free again
bfsim.step(model, c, n=2)
print("copy steps", c.steps)
"""


@pytest.mark.parametrize("what", ["copy", "step"])
def test_regression_a_law_reaching_for_its_own_state_raises_instead_of_deadlocking(scenarios, what):
    """regression: a Python law calling state.copy() (or step) on the State being stepped deadlocked."""
    import subprocess
    import sys
    r = subprocess.run([sys.executable, "-c", REENTRANT, str(scenarios / "paper_square.yaml"), what],
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    lines = r.stdout.splitlines()
    prefix = {"copy": "raised: bfsim.State.copy: ", "step": "raised: bfsim.step: "}[what]
    assert lines[0].startswith(prefix) and "being stepped" in lines[0], lines
    # The third call is tick 1's second follower, at physics step 2: the step that raised is not counted.
    assert lines[1:] == ["steps 2", "copy steps 4"]


def test_state_yaw_turns_for_unicycles_and_matches_the_recorded_column(scenarios, tmp_path):
    m = bfsim.Model(bfsim.load(scenarios / "paper_unicycle.yaml", set={"duration": 2}))
    s = bfsim.State(m)
    np.testing.assert_allclose(s.yaw[2:], np.radians([-38.66, -135]), rtol=0, atol=1e-12)
    assert s.yaw[0] == 0 and s.yaw[1] == 0  # leaders: no heading given
    bfsim.step(m, s, n=400)  # 2 s
    assert abs(s.yaw[2] - np.radians(-38.66)) > 0.01  # F1 turned
    run = bfsim.run(bfsim.load(scenarios / "paper_unicycle.yaml", set={"duration": 2}), out=tmp_path / "u")
    header = (tmp_path / "u" / "trajectory.csv").read_text().splitlines()[0]
    assert header.endswith(",yaw")
    last = [r.split(",") for r in (tmp_path / "u" / "trajectory.csv").read_text().splitlines()[-4:]]
    np.testing.assert_array_equal([float(r[11]) for r in last], s.yaw)
