"""The release wheel: built by `make wheel`, installed into a fresh venv with no Rust on PATH.

Marked ``wheel`` (about 2 min: one release build, which reuses target/, a pip install per
interpreter from pip's cache, and the output tests under 3.10); ``pytest -m "not wheel"``
leaves it out. Python 3.10 is the oldest interpreter the package claims (abi3-py310): when a
Python 3.10 is found (on PATH or installed by pyenv) the same wheel is installed and run there
too, the Makefile's dependency list (which must work without tomllib) is read with it, and the
``tests/test_output_*.py`` suite runs against the installed wheel.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
from collections.abc import Callable
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
pytestmark = pytest.mark.wheel


def _no_rust_path(venv: Path) -> str:
    # Keep the system tools, drop every directory that holds a Rust toolchain.
    dirs = [d for d in os.environ.get("PATH", "").split(os.pathsep) if d]
    keep = [
        d for d in dirs if not (Path(d) / "cargo").exists() and not (Path(d) / "rustc").exists()
    ]
    return os.pathsep.join([str(venv / "bin"), *keep])


@pytest.fixture(scope="module")
def wheel(tmp_path_factory: pytest.TempPathFactory) -> Path:
    dist = tmp_path_factory.mktemp("dist")
    subprocess.run(
        ["make", "-s", "wheel", f"DIST={dist}"], cwd=ROOT, check=True, capture_output=True
    )
    wheels = sorted(dist.glob("rotalign-*.whl"))
    assert len(wheels) == 1, wheels
    # One wheel for every CPython >= 3.10 (abi3), for Linux distributions of its glibc or later.
    assert "-cp310-abi3-" in wheels[0].name
    assert "manylinux" in wheels[0].name or "linux" in wheels[0].name
    return wheels[0]


def _runs(python: str) -> bool:
    try:
        return subprocess.run([python, "-c", "pass"], capture_output=True).returncode == 0
    except OSError:
        return False


def _python310() -> str | None:
    """Return a working Python 3.10: on PATH, or one pyenv installed but has not activated."""
    candidates = [shutil.which("python3.10")]
    if shutil.which("pyenv"):
        root = subprocess.run(["pyenv", "root"], capture_output=True, text=True).stdout.strip()
        candidates += sorted(str(p) for p in Path(root).glob("versions/3.10*/bin/python3.10"))
    return next((c for c in candidates if c and _runs(c)), None)


PY310 = _python310()


def _interpreters() -> list[str]:
    return [sys.executable] + ([PY310] if PY310 is not None else [])


def _env(venv: Path) -> dict[str, str]:
    env = {k: v for k, v in os.environ.items() if not k.startswith(("CARGO", "RUSTUP", "VIRTUAL"))}
    env["PATH"] = _no_rust_path(venv)
    return env


@pytest.fixture(scope="module")
def venvs(wheel: Path, tmp_path_factory: pytest.TempPathFactory) -> Callable[[str], Path]:
    """Return ``get(python)``: a fresh venv of that interpreter with the wheel installed."""
    made: dict[str, Path] = {}

    def get(python: str) -> Path:
        if python not in made:
            venv = tmp_path_factory.mktemp("venv") / "venv"
            subprocess.run([python, "-m", "venv", str(venv)], check=True)
            pip = [str(venv / "bin" / "pip"), "install", "-q", str(wheel)]
            subprocess.run(pip, env=_env(venv), check=True, capture_output=True)
            made[python] = venv
        return made[python]

    return get


@pytest.mark.parametrize("python", _interpreters())
def test_wheel_installs_and_runs_without_rust(venvs, tmp_path: Path, python: str) -> None:
    venv = venvs(python)
    env = _env(venv)
    assert shutil.which("cargo", path=env["PATH"]) is None
    run = {"cwd": tmp_path, "env": env, "check": True, "capture_output": True, "text": True}
    where = subprocess.run(
        [str(venv / "bin" / "python"), "-c", "import rotalign, sys; print(rotalign.__file__)"],
        **run,
    ).stdout
    assert where.strip().startswith(str(venv)), where  # the wheel's copy, not the source tree
    rotalign = str(venv / "bin" / "rotalign")
    subprocess.run(
        [rotalign, "simulate", "--duration-s", "60", "--imu-rate-hz", "20", "--heading-deg",
         "30", "--out", "l.csv"],
        **run,
    )  # fmt: skip
    out = subprocess.run([rotalign, "align", "l.csv", "--lat-deg", "39.9", "--json", "-"], **run)
    doc = json.loads(out.stdout)
    # An ideal simulated sensor: the carrier heading is the simulated 30 deg within 5 sigma.
    h, s = doc["carrier"]["heading_deg"], doc["carrier"]["heading_sigma_arcsec"]
    assert abs(h - 30.0) * 3600.0 < 5.0 * s
    # The result schema ships in the wheel and names the version the result carries.
    schema = json.loads(subprocess.run([rotalign, "schema", "align"], **run).stdout)
    assert re.fullmatch(schema["$defs"]["schema_version"]["pattern"], doc["schema_version"])
    assert set(schema["required"]) <= set(doc)
    assert (ROOT / "LICENSE").read_text().startswith("MIT License")


needs_310 = pytest.mark.skipif(PY310 is None, reason="no Python 3.10 interpreter on this machine")


@needs_310
def test_makefile_reads_the_dependencies_without_tomllib(venvs) -> None:
    # The 3.10 venv has tomli (a dependency there) and no tomllib, as `make venv` prepares it.
    assert PY310 is not None
    py = str(venvs(PY310) / "bin" / "python")
    assert subprocess.run([py, "-c", "import tomllib"], capture_output=True).returncode != 0
    out = subprocess.run(
        ["make", "-s", "requirements", f"PYTHON={py}"],
        cwd=ROOT,
        check=True,
        capture_output=True,
        text=True,
    ).stdout.split()
    assert "numpy>=1.24" in out and "maturin>=1.5,<2" in out


@needs_310
def test_the_output_suite_passes_under_python_310(venvs) -> None:
    # The installed wheel under 3.10 with pytest and pandas: the user-facing tests (messages,
    # API, JSON, figures, which run simulate, align and Monte Carlo), so code that needs 3.11
    # fails here.
    assert PY310 is not None
    venv = venvs(PY310)
    pip = [str(venv / "bin" / "pip"), "install", "-q", "pytest>=7", "pandas>=1.5"]
    subprocess.run(pip, env=_env(venv), check=True, capture_output=True)
    files = sorted(p.name for p in (ROOT / "tests").glob("test_output_*.py"))
    assert len(files) >= 5
    r = subprocess.run(
        [str(venv / "bin" / "python"), "-m", "pytest", "-q", "-p", "no:cacheprovider"]
        + [f"tests/{f}" for f in files],
        cwd=ROOT,
        env=_env(venv),
        capture_output=True,
        text=True,
    )
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-2000:]
    assert (
        "passed" in r.stdout
        and "3.10"
        in subprocess.run(
            [str(venv / "bin" / "python"), "--version"], capture_output=True, text=True
        ).stdout
    )


def test_paper_report_from_the_wheel_ships_its_theory(venvs, tmp_path: Path) -> None:
    # `rotalign paper` from the installed wheel (no checkout: run in a temporary directory)
    # writes the theory notes beside the report, docs/theory.md byte for byte, and every link
    # of its pages resolves inside the report folder (files and #anchors).
    import re

    venv = venvs(sys.executable)
    env = _env(venv)
    run = {"cwd": tmp_path, "env": env, "check": True, "capture_output": True, "text": True}
    subprocess.run(
        [str(venv / "bin" / "rotalign"), "paper", "--quick", "--runs", "2", "--out", "rep"], **run
    )
    rep = tmp_path / "rep"
    theory = (ROOT / "docs" / "theory.md").read_text(encoding="utf-8")
    assert (rep / "theory.md").read_text(encoding="utf-8") == theory
    pages = {n: (rep / n).read_text(encoding="utf-8") for n in ("index.html", "theory.html")}
    ids = {n: set(re.findall(r'\bid="([^"]+)"', t)) for n, t in pages.items()}
    links = 0
    for name, text in pages.items():
        for link in re.findall(r'\b(?:href|src)="([^"]+)"', text):
            if link.startswith("data:"):
                continue
            target, _, frag = link.partition("#")
            target = target or name
            assert "://" not in link and (rep / target).is_file(), (name, link)
            assert not frag or frag in ids[target], (name, link)
            links += 1
    assert links > 20 and 'href="theory.html#s7-2"' in pages["index.html"]
