"""Every shell command in the README and the user guide runs as written (in a scratch directory).

The commands are the code lines (indented code blocks and non-Python fences) that start with
``rotalign``, ``make``, ``pip`` or ``mkdir``, with backslash continuations joined, run in README
order, then the guide's (later ones read what earlier ones wrote) in a temporary directory that
links the repository's ``tests``, ``docs`` and ``examples`` so relative paths resolve. Skipped,
each for a stated reason: ``make test`` and ``make demo`` (they run this suite, and the paper
report, which take minutes), ``make wheel`` and the wheel's pip install (``test_wheel.py`` does
exactly that), and synopsis lines with ``[optional]`` parts, which are not commands.
"""

from __future__ import annotations

import os
import re
import shlex
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
BIN = Path(sys.executable).parent

SKIP = {
    "make test": "runs this test suite (recursion)",
    "make demo": "reproduces the whole paper report (minutes)",
    "make wheel": "tests/test_wheel.py builds the wheel",
    "pip install": "tests/test_wheel.py installs the wheel into a fresh venv",
}
_COMMAND = re.compile(r"^ {4,}(rotalign|make|pip|mkdir)(?: |$)")


DOCUMENTS = ("README.md", "docs/guide.md")


def readme_commands() -> list[str]:
    """Return the shell commands of the README, then of the guide, continuations joined."""
    return [c for doc in DOCUMENTS for c in _commands(ROOT / doc)]


def test_the_readme_is_a_door() -> None:
    # The README says what rotalign is, how to install it, the two commands and a first run;
    # the reference lives in docs/guide.md and docs/cli.md.
    text = (ROOT / "README.md").read_text()
    assert len(text.splitlines()) < 200
    for target in ("docs/guide.md", "docs/cli.md", "docs/alignment.md", "docs/formats.md"):
        assert f"]({target})" in text and (ROOT / target).is_file(), target


def _commands(path: Path) -> list[str]:
    commands: list[str] = []
    fence: str | None = None
    lines = path.read_text().splitlines()
    i = 0
    while i < len(lines):
        line = lines[i]
        if line.lstrip().startswith("```"):
            fence = None if fence is not None else line.strip()[3:] or "text"
            i += 1
            continue
        if fence != "python" and (
            _COMMAND.match(line) or (fence and _COMMAND.match("    " + line))
        ):
            cmd = line.strip()
            while cmd.endswith("\\") and i + 1 < len(lines):
                i += 1
                cmd = cmd[:-1].rstrip() + " " + lines[i].strip()
            commands.append(cmd)
        i += 1
    return commands


def _skip_reason(cmd: str) -> str | None:
    if "[" in cmd:
        return "a synopsis with [optional] parts, not a command"
    words = shlex.split(cmd, comments=True)
    return SKIP.get(" ".join(words[:2]))


def test_the_readme_has_the_walkthrough_commands() -> None:
    cmds = readme_commands()
    assert any(c.startswith("rotalign align docs/examples/frd_rates.csv") for c in cmds)
    assert any(c.startswith("rotalign montecarlo") for c in cmds)
    assert "make wheel" in cmds


def test_every_readme_command_runs(tmp_path: Path) -> None:
    for name in ("tests", "docs", "examples"):
        (tmp_path / name).symlink_to(ROOT / name)
    env = {**os.environ, "PATH": f"{BIN}{os.pathsep}{os.environ.get('PATH', '')}"}
    ran = 0
    for cmd in readme_commands():
        if _skip_reason(cmd) is not None:
            continue
        r = subprocess.run(
            shlex.split(cmd, comments=True),
            cwd=tmp_path,
            env=env,
            capture_output=True,
            text=True,
        )
        assert r.returncode == 0, f"{cmd}\n{r.stderr}"
        ran += 1
    # analyze, simulate, two aligns, the walkthrough's align, twin simulate + align, Monte Carlo
    assert ran >= 8
    assert (tmp_path / "out" / "mine" / "attitude.svg").is_file()
    assert (tmp_path / "out" / "mc" / "montecarlo.png").is_file()


def test_skipped_commands_have_reasons() -> None:
    skipped = {c: _skip_reason(c) for c in readme_commands() if _skip_reason(c)}
    assert any(c.startswith("make test ") for c in skipped)
    assert all(skipped.values())
