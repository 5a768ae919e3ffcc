"""Fuzzing the CSV, KF-GINS and PSINS readers: a broken file is one error line, never a crash.

Hypothesis mutates a valid file of each format (bytes replaced, inserted or deleted, drawn
from the characters that matter to a parser: digits, signs, points, exponents, delimiters,
line ends, comment marks, NaN, a byte-order mark, invalid UTF-8) and runs
``rotalign convert`` on it. The contract of every outcome: exit 0, or exit 2 with exactly one
stderr line ``rotalign: error: FILE ...`` and no output file; never exit 1 (an internal
error) or a traceback. Bounded: a fixed number of examples per reader, no deadline per
example, the database off (runs are reproducible from the derandomised seed).
"""

from __future__ import annotations

import contextlib
import io
import tempfile
from pathlib import Path

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from rotalign.cli import main

ROWS = 40
ALPHABET = b"0123456789.,;-+eE \t\r\n%#xNa\xff\xef\xbb\xbf"


def _rows() -> np.ndarray:
    k = np.arange(1, ROWS + 1, dtype=float)
    return np.column_stack(
        [k * 0.01, k * 1e-6, -k * 2e-7, np.full(ROWS, 3e-5), k * 0, k * 0, k * 0 + 0.098]
    )


def _csv() -> bytes:
    lines = ["# seed = 1", "t,dthx,dthy,dthz,dvx,dvy,dvz"]
    lines += [",".join(repr(float(v)) for v in r) for r in _rows()]
    return ("\n".join(lines) + "\n").encode()


def _kfgins() -> bytes:
    return ("".join(" ".join(repr(float(v)) for v in r) + "\n" for r in _rows())).encode()


def _psins() -> bytes:
    head = "% PSINS\n0 0 -90.6 0 0 0\n34.2 108.9 380 0 10 9.78\n0.1 0.1 0.1 125 125 125\n"
    body = "".join(f"{k % 7 - 3} {k % 5} 2 0 {k % 3} 80\n" for k in range(ROWS))
    return (head + body).encode()


BASES = {"csv": (_csv(), ".csv"), "kf-gins": (_kfgins(), ".txt"), "psins-imu": (_psins(), ".imu")}

edit = st.tuples(
    st.sampled_from(["replace", "insert", "delete"]),
    st.floats(0.0, 1.0),
    st.binary(min_size=1, max_size=4).map(lambda b: bytes(ALPHABET[x % len(ALPHABET)] for x in b)),
)


def _mutate(data: bytes, edits: list[tuple[str, float, bytes]]) -> bytes:
    buf = bytearray(data)
    for kind, where, chunk in edits:
        i = int(where * len(buf))
        if kind == "replace":
            buf[i : i + len(chunk)] = chunk
        elif kind == "insert":
            buf[i:i] = chunk
        else:
            del buf[i : i + len(chunk)]
    return bytes(buf)


def _run(args: list[str]) -> tuple[int, str]:
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        rc = main(args)
    return rc, err.getvalue()


@settings(
    max_examples=300,
    deadline=None,
    database=None,
    derandomize=True,
    suppress_health_check=[HealthCheck.too_slow],
)
@given(
    fmt=st.sampled_from(sorted(BASES)),
    edits=st.lists(edit, min_size=1, max_size=4),
)
def test_broken_files_give_one_error_line(fmt: str, edits: list[tuple[str, float, bytes]]) -> None:
    data, suffix = BASES[fmt]
    with tempfile.TemporaryDirectory() as d:
        src = Path(d) / f"in{suffix}"
        src.write_bytes(_mutate(data, edits))
        out = Path(d) / "out.csv"
        rc, err = _run(["convert", str(src), str(out), "--format", fmt])
        assert rc in (0, 2), err
        if rc == 2:
            lines = [x for x in err.splitlines() if x.strip()]
            assert len(lines) == 1, err
            assert lines[0].startswith(f"rotalign: error: {src}"), lines[0]
            assert not out.exists()
            assert "Traceback" not in err
        else:
            assert out.exists()
        # Never a temporary file left behind.
        assert not [p for p in Path(d).iterdir() if p.name.endswith(".tmp")]


def test_the_unmutated_bases_convert() -> None:
    for fmt, (data, suffix) in BASES.items():
        with tempfile.TemporaryDirectory() as d:
            src = Path(d) / f"in{suffix}"
            src.write_bytes(data)
            rc, err = _run(["convert", str(src), str(Path(d) / "o.csv"), "--format", fmt])
            assert rc == 0, (fmt, err)
