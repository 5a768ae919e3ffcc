"""The release wheel: built by `make wheel`, installed into a fresh venv with no Rust on PATH.

Marked ``wheel`` (about 1-2 min: one release build, which reuses target/, and a pip install per
interpreter from pip's cache); ``pytest -m "not wheel"`` leaves it out. Python 3.10 is the
oldest interpreter the package claims (abi3-py310): when a Python 3.10 is found (on PATH or
installed by pyenv) the same wheel is installed and run there too, and the Makefile's
dependency list (which must work without tomllib) is read with it.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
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


@pytest.mark.parametrize("python", _interpreters())
def test_wheel_installs_and_runs_without_rust(wheel: Path, tmp_path: Path, python: str) -> None:
    venv = tmp_path / "venv"
    subprocess.run([python, "-m", "venv", str(venv)], check=True)
    env = {k: v for k, v in os.environ.items() if not k.startswith(("CARGO", "RUSTUP", "VIRTUAL"))}
    env["PATH"] = _no_rust_path(venv)
    assert shutil.which("cargo", path=env["PATH"]) is None
    run = {"cwd": tmp_path, "env": env, "check": True, "capture_output": True, "text": True}
    subprocess.run([str(venv / "bin" / "pip"), "install", "-q", str(wheel)], **run)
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
    assert (ROOT / "LICENSE").read_text().startswith("MIT License")


@pytest.mark.skipif(PY310 is None, reason="no Python 3.10 interpreter on this machine")
def test_makefile_reads_the_dependencies_without_tomllib(tmp_path: Path) -> None:
    # A 3.10 venv with only tomli, as `make venv` prepares it there.
    venv = tmp_path / "venv"
    assert PY310 is not None
    subprocess.run([PY310, "-m", "venv", str(venv)], check=True)
    subprocess.run([str(venv / "bin" / "pip"), "install", "-q", "tomli>=2"], check=True)
    py = str(venv / "bin" / "python")
    assert subprocess.run([py, "-c", "import tomllib"], capture_output=True).returncode != 0
    out = subprocess.run(
        ["make", "-s", "requirements", f"PYTHON={py}"],
        cwd=ROOT,
        check=True,
        capture_output=True,
        text=True,
    ).stdout.split()
    assert "numpy>=1.24" in out and "maturin>=1.5,<2" in out
