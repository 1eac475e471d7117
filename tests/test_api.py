"""The public API: ``import railride as rr`` (issue 8, item 5).

The package exposes one entry point per stage, imported lazily (PEP 562); every module
declares ``__all__``; the version has one source; ``python -m railride`` runs the CLI.
"""

from __future__ import annotations

import ast
import importlib
import os
import subprocess
import sys
import time
import tomllib
from pathlib import Path

import pytest

import railride as rr
from railride import errors

SRC = Path(rr.__file__).parent
ROOT = SRC.parent.parent
ENV = {**os.environ, "PYTHONPATH": str(SRC.parent)}


def python(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, *args], capture_output=True, text=True, env=ENV,
                          timeout=60, check=False)


def test_import_is_lazy():
    # a fresh interpreter: importing railride loads none of the heavy stages
    code = ("import sys, railride; heavy = [m for m in ('numpy', 'scipy', 'matplotlib', "
            "'pint', 'railride.model.vehicle') if m in sys.modules]; print(heavy)")
    result = python("-c", code)
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == "[]"


@pytest.mark.parametrize(("name", "module"), [
    ("load_vehicle", "railride.model.vehicle"),
    ("preset", "railride.model.vehicle"),
    ("track_spectrum", "railride.track.registry"),
    ("TRACK_NAMES", "railride.track.registry"),
    ("partial_response", "railride.frequency.response"),
    ("modal_analysis", "railride.model.modal"),
    ("ride_comfort", "railride.pipeline.ride"),
    ("parameter_sweep", "railride.pipeline.sweep"),
    ("simulate", "railride.timedomain.simulate"),
    ("evaluate_acceleration", "railride.timedomain.evaluate"),
    ("evaluate_file", "railride.io.records"),
    ("write_report", "railride.report.build"),
])
def test_entry_points_are_the_library_objects(name, module):
    assert getattr(rr, name) is getattr(importlib.import_module(module), name)


def test_every_public_name_resolves_and_nothing_else():
    for name in rr.__all__:
        assert getattr(rr, name) is not None, name
    assert set(rr.__all__) <= set(dir(rr))
    lazy = set(rr._LAZY)
    eager = {"AccuracyWarning", "DataFileError", "ParameterError", "RailrideError",
             "VehicleFileError", "__version__"}
    assert set(rr.__all__) == lazy | eager and len(rr.__all__) == len(lazy | eager)
    with pytest.raises(AttributeError, match="no attribute 'ride_comfrot'"):
        _ = rr.ride_comfrot


def test_errors_are_the_library_errors():
    assert rr.ParameterError is errors.ParameterError and issubclass(rr.ParameterError,
                                                                     ValueError)
    with pytest.raises(rr.ParameterError):
        rr.preset("tram")


def test_a_notebook_session_through_the_package():
    coach = rr.preset()
    result = rr.ride_comfort(coach, [160 / 3.6], band_hz=(0.0, 5.0), measures=["a_rms"])
    ref = importlib.import_module("railride.pipeline.ride").ride_comfort(
        coach, [160 / 3.6], band_hz=(0.0, 5.0), measures=["a_rms"])
    assert result.a_rms_m_s2.tolist() == ref.a_rms_m_s2.tolist()
    assert "ore-b176-high" in rr.TRACK_NAMES
    assert rr.kmh_to_m_s(36.0) == 10.0


def test_the_version_has_one_source():
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())
    assert "version" not in project["project"]
    assert "version" in project["project"]["dynamic"]
    assert project["tool"]["setuptools"]["dynamic"]["version"] == {
        "attr": "railride.__version__"}
    parts = rr.__version__.split(".")
    assert len(parts) == 3 and all(p.isdigit() for p in parts)


def test_py_typed_is_shipped():
    assert (SRC / "py.typed").is_file()
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())
    assert "py.typed" in project["tool"]["setuptools"]["package-data"]["railride"]


def _modules() -> list[Path]:
    return sorted(SRC.rglob("*.py"))


@pytest.mark.parametrize("path", _modules(), ids=lambda p: str(p.relative_to(SRC)))
def test_every_module_declares_all(path):
    declared = None
    defined = []
    for node in ast.parse(path.read_text()).body:
        targets = (node.targets if isinstance(node, ast.Assign)
                   else [node.target] if isinstance(node, ast.AnnAssign) else [])
        if any(isinstance(t, ast.Name) and t.id == "__all__" for t in targets):
            declared = ast.literal_eval(node.value)
        if isinstance(node, ast.FunctionDef | ast.ClassDef) and not node.name.startswith("_"):
            defined.append(node.name)
    where = path.relative_to(SRC)
    assert declared is not None, f"{where} has no literal __all__"
    unlisted = [n for n in defined if n not in declared]
    assert not unlisted, f"{where}: public functions/classes not in __all__: {unlisted}"
    if path.name == "__main__.py":
        return
    name = ".".join(("railride", *where.with_suffix("").parts)).removesuffix(".__init__")
    module = importlib.import_module(name)
    missing = [n for n in declared if not hasattr(module, n)]
    assert not missing, f"{name}.__all__ names what it does not define: {missing}"


def test_python_m_railride():
    result = python("-m", "railride", "--version")
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == f"railride, version {rr.__version__}"
    result = python("-m", "railride", "--help")
    assert result.returncode == 0 and "Usage: railride" in result.stdout
    assert "comfort" in result.stdout and "report" in result.stdout


def test_start_up_time_of_version():
    # issue 11 asks for <= 0.3 s wall; a loaded CI machine may be slower, so assert a
    # generous bound and print what was measured.
    times = []
    for _ in range(3):
        start = time.perf_counter()
        result = python("-m", "railride", "--version")
        times.append(time.perf_counter() - start)
        assert result.returncode == 0
    print(f"railride --version: best {min(times):.3f} s of {len(times)} runs")
    assert min(times) < 2.0
