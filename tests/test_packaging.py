"""flightlib installs from a clean archive: the wheel of ``git archive HEAD`` holds every module.

The wheel is built from the committed tree (not the working copy), installed without
dependencies into a scratch folder, and every module and every explorer is imported from there
in a fresh interpreter whose path has the scratch folder first and not the checkout.
"""

from __future__ import annotations

import io
import json
import subprocess
import sys
import tarfile
import zipfile
from pathlib import Path

import pytest

from tests.helpers import ROOT

pytestmark = pytest.mark.slow

_IMPORT_ALL = """
import importlib, json, pkgutil, sys
scratch = sys.argv[1]
sys.path.insert(0, scratch)
import flightlib
from flightlib import explorers
modules = ["flightlib"] + [m.name for m in pkgutil.walk_packages(flightlib.__path__, "flightlib.")]
files = {name: importlib.import_module(name).__file__ for name in modules}
print(json.dumps({"files": files,
                  "explorers": [c.__module__ + "." + c.__name__ for c in explorers.all_explorers()],
                  "path": sys.path}))
"""


def _git(*args: str) -> bytes:
    return subprocess.run(["git", *args], cwd=ROOT, capture_output=True, check=True).stdout


def _committed_modules() -> list[str]:
    names = _git("ls-files", "flightlib").decode().split()
    return sorted(n[:-3].removesuffix("/__init__").replace("/", ".") for n in names
                  if n.endswith(".py"))


@pytest.fixture(scope="module")
def installed(tmp_path_factory):
    """The wheel built from HEAD's archive, and the scratch folder it was installed into."""
    src = tmp_path_factory.mktemp("archive")
    with tarfile.open(fileobj=io.BytesIO(_git("archive", "--format=tar", "HEAD"))) as tar:
        tar.extractall(src, filter="data")
    dist, scratch = tmp_path_factory.mktemp("dist"), tmp_path_factory.mktemp("scratch")
    pip = [sys.executable, "-m", "pip", "--disable-pip-version-check", "-q"]
    built = subprocess.run([*pip, "wheel", "--no-deps", "-w", str(dist), str(src)],
                           capture_output=True, text=True)
    assert built.returncode == 0, f"pip wheel failed:\n{built.stderr[-3000:]}"
    assert "deprecated" not in built.stderr.lower(), f"the build warns:\n{built.stderr[-3000:]}"
    (wheel,) = dist.glob("flightlib-*.whl")
    done = subprocess.run([*pip, "install", "--no-deps", "--no-index", "--target", str(scratch),
                           str(wheel)], capture_output=True, text=True)
    assert done.returncode == 0, f"pip install --target failed:\n{done.stderr[-3000:]}"
    return wheel, scratch


def test_wheel_holds_every_committed_module(installed):
    wheel, _ = installed
    with zipfile.ZipFile(wheel) as zf:
        in_wheel = {n[:-3].removesuffix("/__init__").replace("/", ".") for n in zf.namelist()
                    if n.endswith(".py")}
    missing = sorted(set(_committed_modules()) - in_wheel)
    assert not missing, f"the wheel lacks {missing}"
    assert not {n for n in in_wheel if not n.startswith("flightlib")}, (
        f"the wheel installs more than flightlib: {sorted(in_wheel)}")


def test_every_module_and_explorer_imports_from_the_installed_wheel(installed):
    _, scratch = installed
    # -I: no PYTHONPATH, no user site, and neither the current folder nor the script's on the
    # path; cwd is the scratch folder, so the checkout is nowhere on sys.path.
    done = subprocess.run([sys.executable, "-I", "-c", _IMPORT_ALL, str(scratch)], cwd=scratch,
                          capture_output=True, text=True, env={"MPLBACKEND": "Agg"})
    assert done.returncode == 0, f"import from the wheel failed:\n{done.stderr[-3000:]}"
    found = json.loads(done.stdout)
    assert not any(str(ROOT) == p or p.startswith(f"{ROOT}/flightlib") for p in found["path"])
    assert sorted(found["files"]) == _committed_modules()
    outside = {m: f for m, f in found["files"].items() if not f.startswith(str(scratch))}
    assert not outside, f"imported from outside the installed wheel: {outside}"
    assert len(found["explorers"]) >= 6, f"explorers found: {found['explorers']}"


# ---- the library alone: the wheel in an environment of its declared dependencies ---------
_CORE = """
import importlib, importlib.util, json, pkgutil, sys
import flightlib.propeller
# what the propeller module alone pulls in (python-control imports pyplot, and so
# matplotlib.widgets; the modules that use control are loaded next)
loaded = sorted(m for m in ("ipywidgets", "IPython", "matplotlib.widgets") if m in sys.modules)
names = [m.name for m in pkgutil.walk_packages(flightlib.__path__, "flightlib.")
         if not m.name.startswith("flightlib.explorers")]
for name in names:
    importlib.import_module(name)
from flightlib import aircraft, modes
lam = modes.classify_longitudinal_modes(modes.longitudinal_matrix(aircraft.b747_longitudinal()))
print(json.dumps({"modules": names, "modes": sorted(m.name for m in lam),
                  "loaded": loaded,
                  "installed": sorted(m for m in ("ipywidgets", "IPython")
                                      if importlib.util.find_spec(m) is not None)}))
"""
_EXPLORERS = """
import json
from flightlib import explorers
built = []
for cls in explorers.all_explorers():
    explorer = cls()
    box = explorer.widget()                  # ipywidgets
    assert explorer.jpeg()[:2] == b"\\xff\\xd8"  # Pillow encodes the live figure's drafts
    built.append(cls.__module__ + "." + cls.__name__)
print(json.dumps(built))
"""
_WIDGET = "from flightlib.explorers.modes import ModesExplorer; ModesExplorer().widget()"


def _scratch_environment(folder, wheel, extra: str = ""):
    """A fresh virtual environment in ``folder`` with the wheel (and ``extra``) installed from
    PyPI as its metadata declares, at the versions of environment.txt (uv, from its cache)."""
    uv = [str(Path(sys.executable).with_name("uv"))]
    folder.mkdir(parents=True, exist_ok=True)
    pins = folder / "pins.txt"
    pins.write_text("\n".join(line for line in (ROOT / "environment.txt").read_text()
                              .splitlines() if not line.startswith("-e ")))
    subprocess.run([*uv, "venv", "--quiet", "--python", sys.executable, str(folder / "venv")],
                   check=True, capture_output=True)
    python = folder / "venv" / "bin" / "python"
    done = subprocess.run([*uv, "pip", "install", "--quiet", "--python", str(python),
                           "-c", str(pins), f"{wheel}{extra}"], capture_output=True, text=True)
    assert done.returncode == 0, f"uv pip install failed:\n{done.stderr[-3000:]}"
    return python


def _run(python, code: str):
    done = subprocess.run([str(python), "-I", "-c", code], capture_output=True, text=True,
                          env={"MPLBACKEND": "Agg"}, cwd=python.parent)
    assert done.returncode == 0, done.stderr[-3000:]
    return json.loads(done.stdout)


def test_the_library_installs_and_computes_without_its_extras(installed, tmp_path):
    wheel, _ = installed
    found = _run(_scratch_environment(tmp_path, wheel), _CORE)
    assert "flightlib.propeller" in found["modules"] and len(found["modules"]) >= 18
    assert {"phugoid", "short period"} <= set(found["modes"])
    assert found["loaded"] == [] and found["installed"] == [], found


def test_the_explorers_extra_brings_what_the_explorers_import(installed, tmp_path):
    wheel, _ = installed
    core = _scratch_environment(tmp_path / "core", wheel)
    refused = subprocess.run([str(core), "-I", "-c", _WIDGET], capture_output=True, text=True,
                             env={"MPLBACKEND": "Agg"})
    assert refused.returncode != 0 and "No module named 'ipywidgets'" in refused.stderr, \
        refused.stderr[-2000:]
    found = _run(_scratch_environment(tmp_path / "extra", wheel, "[explorers]"), _EXPLORERS)
    assert len(found) >= 6 and all(name.startswith("flightlib.explorers.") for name in found)
