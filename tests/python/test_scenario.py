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

def cube_obj(h):
    """An OBJ cube of half-edge h about the body origin."""
    v = ["v %g %g %g" % (x, y, z) for x in (-h, h) for y in (-h, h) for z in (-h, h)]
    quads = [(1, 2, 4, 3), (5, 7, 8, 6), (1, 5, 6, 2), (3, 4, 8, 7), (1, 3, 7, 5), (2, 6, 8, 4)]
    return "\n".join(v + ["f %d %d %d %d" % q for q in quads]) + "\n"


def test_regression_a_mesh_rewritten_on_disk_is_read_again(tmp_path):
    """regression: a mesh file changed between two loads was not re-read (cached by path)."""
    mesh = tmp_path / "cube.obj"
    text = GOOD
    for name in ("L1", "L2", "F1", "F2"):
        text = text.replace("{name: %s," % name, "{name: %s, shape: mesh, mesh: '%s'," % (name, mesh))
    path = tmp_path / "cubes.yaml"
    path.write_text(text.replace("duration: 1", "duration: 0.01"))

    def first_clearance():
        # Surface to surface at t = 0: the nearest boxes are L2 (5, 0) and F2 (7.5, -1.5), axis-aligned
        # cubes of half-edge h: sqrt((2.5 - 2h)^2 + (1.5 - 2h)^2).
        return bfsim.run(bfsim.load(path)).metrics["min_clearance"][0]

    mesh.write_text(cube_obj(0.2))
    assert first_clearance() == pytest.approx((2.1 ** 2 + 1.1 ** 2) ** 0.5, rel=1e-6)
    mesh.write_text(cube_obj(0.5))  # a bigger cube, written in place (same inode)
    assert first_clearance() == pytest.approx((1.5 ** 2 + 0.5 ** 2) ** 0.5, rel=1e-6)
    mesh.write_text(cube_obj(0.3))  # same size in bytes as 0.2's, at once: same length, maybe same mtime
    assert len(cube_obj(0.3)) == len(cube_obj(0.2))
    assert first_clearance() == pytest.approx((1.9 ** 2 + 0.9 ** 2) ** 0.5, rel=1e-6)


@pytest.mark.parametrize("text, field, line", [
    (GOOD.replace("duration: 1", "duration: [1"), None, 5),            # an unclosed list: seen on the next line
    (GOOD.replace("duration: 1", "duration: abc"), "duration", 4),     # a number that is not one
    (GOOD.replace("graph: complete", "graph: complete\ngraph: ring"), None, 8),  # a key twice
    (GOOD.replace("T: 0.5", "T: 0.5, T2: 1"), "controller.T2", 5),     # an unknown key
])
def test_loads_of_malformed_text_raises_a_located_input_error(text, field, line):
    """Malformed YAML text given to loads raises InputError with its line, as the CLI reports it."""
    with pytest.raises(bfsim.InputError) as info:
        bfsim.loads(text, source="bad.yaml")
    e = info.value
    assert e.file == "bad.yaml" and e.line == line and e.column > 0
    if field is not None:
        assert e.field == field
    assert str(e).startswith("bad.yaml:%d:%d: " % (line, e.column)) and "\n" not in str(e)
