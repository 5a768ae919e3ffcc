"""Shared helpers: run the CLI in-process and capture its exit status and streams."""

from __future__ import annotations

import importlib.util
import sys
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from types import ModuleType

import pytest

from rotalign.cli import main

DATA = Path(__file__).parent / "data"
ROOT = Path(__file__).resolve().parents[1]


def load_script(relative: str) -> ModuleType:
    """Import one of the repository's scripts (``bench/``, ``tools/``) as a module.

    Registered in ``sys.modules`` under its file name, as dataclasses and pickling need.
    """
    path = ROOT / relative
    spec = importlib.util.spec_from_file_location(path.stem, path)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[path.stem] = module
    spec.loader.exec_module(module)
    return module


# `make test` runs pytest-xdist with whole files per worker (`--dist loadfile`), handed out in
# collection order: the longest files go first, so that none of them runs alone at the end.
_LONGEST_FIRST = ("test_wheel.py", "test_paper.py", "test_readme.py", "test_paper_browser.py")


def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    rank = {name: i for i, name in enumerate(_LONGEST_FIRST)}
    items.sort(key=lambda item: rank.get(item.path.name, len(rank)))  # stable: files stay whole


@dataclass
class Run:
    rc: int
    out: str
    err: str

    @property
    def err_lines(self) -> list[str]:
        return [line for line in self.err.splitlines() if line.strip()]


@pytest.fixture
def cli(capsys: pytest.CaptureFixture[str]) -> Callable[..., Run]:
    def run(*args: str) -> Run:
        capsys.readouterr()
        rc = main([str(a) for a in args])
        cap = capsys.readouterr()
        return Run(rc, cap.out, cap.err)

    return run


def assert_user_error(run: Run, *needles: str) -> str:
    """Exit 2, exactly one stderr line `rotalign: error: ...` containing every needle."""
    assert run.rc == 2, (run.rc, run.out, run.err)
    assert len(run.err_lines) == 1, run.err
    line = run.err_lines[0]
    assert line.startswith("rotalign: error: "), line
    for n in needles:
        assert n in line, (n, line)
    return line


def no_files_left(directory: Path) -> bool:
    return not any(directory.iterdir())
