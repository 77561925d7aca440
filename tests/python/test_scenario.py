"""Scenarios from Python: load / loads with overrides, check, and located InputErrors."""

import json
import subprocess
import sys

import pytest

import bfsim

GOOD = """
name: tiny
dimension: 2
duration: 1
controller: {law: finite_time, a: 2, b: 5, h: 6, T: 0.5, tick: 0.01}
collision: {gamma: 0.5, radius: 0.2}
graph: complete
robots:
  - {name: L1, role: leader, start: [1, 0]}
  - {name: L2, role: leader, start: [5, 0]}
  - {name: F1, role: follower, start: [-1.5, -2], target: [1, -4]}
  - {name: F2, role: follower, start: [7.5, -1.5], target: [5, -4], S: [2, 2]}
"""


def test_import_gives_the_library_version():
    assert bfsim.__version__.count(".") == 2
    assert issubclass(bfsim.InputError, ValueError)


def test_load_applies_overrides_like_the_cli(scenarios):
    sc = bfsim.load(scenarios / "paper_square.yaml", set={"controller.T": 30, "seed": 11})
    assert sc.name == "paper_square"
    assert sc.controller["T"] == 30
    assert sc.seed == 11
    assert sc.n == 4 and sc.dimension == 2
    assert sc.robots == ["L1", "L2", "F1", "F2"]
    # "k=v" strings are accepted too; strings in a dict are YAML text.
    assert bfsim.load(scenarios / "paper_square.yaml", set=["controller.law=proportional"]).law == "proportional"
    assert bfsim.load(scenarios / "paper_square.yaml", set={"controller.law": "proportional"}).law == "proportional"


def test_loads_parses_text():
    sc = bfsim.loads(GOOD)
    assert sc.name == "tiny" and sc.source == "<string>"
    assert "name: tiny" in sc.to_yaml()


def test_check_has_the_keys_and_values_of_check_json(scenarios, cli):
    path = scenarios / "paper_square.yaml"
    mine = bfsim.check(bfsim.load(path))
    theirs = json.loads(cli("check", path, "--json").stdout)
    assert mine == theirs
    assert {"assumption1", "condition13", "condition14"} <= mine.keys()


def test_bad_file_raises_a_located_input_error(tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text(GOOD.replace("T: 0.5", "T: -3"))
    with pytest.raises(bfsim.InputError) as info:
        bfsim.load(path)
    e = info.value
    assert e.file == str(path)
    assert e.line == 5  # the controller line of GOOD (line 1 is empty)
    assert e.column > 0
    assert e.field == "controller.T"
    assert str(e) == "%s:%d:%d: %s: %s" % (e.file, e.line, e.column, e.field, e.problem)
    assert "\n" not in str(e)


def test_bad_set_raises_an_input_error_naming_the_override(scenarios):
    with pytest.raises(bfsim.InputError) as info:
        bfsim.load(scenarios / "paper_square.yaml", set={"controller.T": "abc"})
    e = info.value
    assert e.field == "controller.T"
    assert "controller.T=abc" in e.file
    assert str(e).startswith(e.file)


def test_loads_reports_its_source_in_errors():
    with pytest.raises(bfsim.InputError) as info:
        bfsim.loads(GOOD.replace("dimension: 2", "dimension: 7"), source="mine.yaml")
    assert info.value.file == "mine.yaml"
    assert info.value.field == "dimension"
    assert info.value.line == 3


LOOP = "a YAML alias inside this anchored value refers to it (a value that would contain itself)"


def test_regression_loads_of_an_alias_inside_its_own_anchor_is_an_input_error():
    """regression (#23): bfsim.loads("&a [*a]") overflowed the stack and took the interpreter
    down; it is a located bfsim.InputError. Run in a child interpreter, so that a crash is this
    test's failure (exit -11), not the end of the whole pytest run."""
    code = (
        "import bfsim\n"
        "for text in ('&a [*a]\\n', '&a {k: *a}\\n', 'name: x\\nrobots: &r\\n  - [*r]\\n'):\n"
        "    try:\n"
        "        bfsim.loads(text, source='loop.yaml')\n"
        "    except bfsim.InputError as e:\n"
        "        print(e)\n"
    )
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert r.stdout.splitlines() == [
        "loop.yaml:1:1: not valid YAML: " + LOOP,
        "loop.yaml:1:1: not valid YAML: " + LOOP,
        "loop.yaml:2:9: not valid YAML: " + LOOP,
    ]
