"""`cmake --install` puts the package where Debian's python finds it."""

import os
import pathlib
import subprocess
import sys

import pytest

BUILD = os.environ.get("BFSIM_BUILD_DIR")
SITE = os.environ.get("BFSIM_PYTHON_INSTALL_DIR")
PREFIX = os.environ.get("BFSIM_INSTALL_PREFIX")

needs_build = pytest.mark.skipif(not BUILD or not SITE, reason="run by ctest (BFSIM_BUILD_DIR)")


@needs_build
def test_the_installed_package_imports_and_runs(tmp_path, scenarios):
    # The python component only (its own install_manifest_python.txt: install_and_consume may be
    # installing the whole build at the same time).
    subprocess.run(["cmake", "--install", BUILD, "--component", "python", "--prefix", str(tmp_path / "prefix")],
                   check=True, capture_output=True)
    site = tmp_path / "prefix" / SITE
    assert (site / "bfsim" / "__init__.py").is_file()
    assert list((site / "bfsim").glob("_bfsim*.so"))
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["PYTHONPATH"] = str(site)
    code = ("import bfsim, sys; sc = bfsim.load(sys.argv[1], set={'duration': 1}); "
            "r = bfsim.run(sc); print(bfsim.__file__, r.status)")
    out = subprocess.run([sys.executable, "-c", code, str(scenarios / "paper_square.yaml")], env=env, check=True,
                         capture_output=True, text=True, cwd=tmp_path).stdout
    assert out.startswith(str(site)) and out.split()[-1] == "completed"


@needs_build
def test_the_install_dir_is_on_debians_path_for_the_usual_prefixes():
    if PREFIX not in ("/usr", "/usr/local"):
        pytest.skip("prefix %s: PYTHONPATH=%s/%s is needed" % (PREFIX, PREFIX, SITE))
    assert str(pathlib.Path(PREFIX) / SITE) in sys.path
