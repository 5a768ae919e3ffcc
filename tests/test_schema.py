"""The result JSON follows the JSON Schema shipped in the package, and says which version.

Real outputs (an alignment through the API and the command line, a Monte Carlo, a sweep
summary) are validated against ``rotalign schema KIND``; documents broken on purpose are
rejected, so the validation is not vacuous.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path
from typing import Any

import jsonschema
import pytest

import rotalign
from rotalign.montecarlo import monte_carlo
from rotalign.schema import KINDS, SCHEMA_VERSION, schema
from rotalign.sweep import SweepSpec, run_sweep

BIN = Path(sys.executable).parent


def _validator(kind: str) -> jsonschema.Draft202012Validator:
    doc = schema(kind)
    jsonschema.Draft202012Validator.check_schema(doc)
    return jsonschema.Draft202012Validator(doc)


@pytest.fixture(scope="module")
def align_doc(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Any]:
    d = tmp_path_factory.mktemp("schema")
    log = rotalign.simulate("improved", duration_s=120.0, rate_hz=100.0, sensor="paper", seed=3)
    path = d / "s.csv"
    rotalign.write_log(path, log)
    out = d / "a.json"
    r = subprocess.run(
        [str(BIN / "rotalign"), "align", str(path), "--lat-deg", "39.9", "--json", str(out)],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 0, r.stderr
    doc: dict[str, Any] = json.loads(out.read_text())
    return doc


def test_every_schema_is_a_valid_draft_2020_12_schema() -> None:
    for kind in KINDS:
        _validator(kind)


def test_the_command_line_alignment_validates_and_carries_the_version(
    align_doc: dict[str, Any],
) -> None:
    _validator("align").validate(align_doc)
    assert align_doc["schema_version"] == SCHEMA_VERSION
    assert align_doc["base"]["model"] == "still"


def test_the_api_alignment_validates(tmp_path: Path) -> None:
    log = rotalign.simulate("static", duration_s=120.0, rate_hz=50.0, sensor="paper", seed=4)
    doc = rotalign.align(log, lat_deg=39.9).to_dict()
    # What the API returns is what the command writes: it must survive a JSON round trip.
    doc = json.loads(json.dumps(doc))
    _validator("align").validate(doc)
    assert "carrier" not in doc or doc["carrier"]["heading_sigma_arcsec"] > 0


def test_monte_carlo_and_sweep_summaries_validate() -> None:
    mc = monte_carlo("improved", runs=3, seed=1, sensor="paper", duration_s=60.0).to_dict()
    mc = json.loads(json.dumps(mc))
    _validator("montecarlo").validate(mc)
    assert mc["schema_version"] == SCHEMA_VERSION
    spec = SweepSpec(
        base={"sensor": "ideal", "scheme": "improved", "duration_s": 60.0},
        axes={"rate_dps": [9.0, 18.0]},
        seeds=1,
    )
    summary = json.loads(json.dumps(run_sweep(spec, executor="threads").summary))
    _validator("sweep").validate(summary)
    assert summary["schema_version"] == SCHEMA_VERSION


@pytest.mark.parametrize(
    ("path", "value"),
    [
        (("imu", "heading_deg"), 400.0),  # beyond [0, 360)
        (("imu", "pitch_sigma_arcsec"), -1.0),  # a negative 1-sigma
        (("base", "model"), "moving"),  # not a base model
        (("schema_version",), "1"),  # not MAJOR.MINOR
    ],
)
def test_a_broken_document_is_rejected(
    align_doc: dict[str, Any], path: tuple[str, ...], value: object
) -> None:
    doc = json.loads(json.dumps(align_doc))
    target = doc
    for key in path[:-1]:
        target = target[key]
    target[path[-1]] = value
    with pytest.raises(jsonschema.ValidationError):
        _validator("align").validate(doc)


def test_a_missing_required_field_is_rejected(align_doc: dict[str, Any]) -> None:
    for key in ("imu", "schema_version", "base"):
        doc = {k: v for k, v in align_doc.items() if k != key}
        with pytest.raises(jsonschema.ValidationError):
            _validator("align").validate(doc)


def test_rotalign_schema_prints_the_shipped_schema() -> None:
    r = subprocess.run([str(BIN / "rotalign"), "schema", "align"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout) == schema("align")
    bad = subprocess.run([str(BIN / "rotalign"), "schema", "nav"], capture_output=True, text=True)
    assert bad.returncode == 2
    assert len(bad.stderr.strip().splitlines()) == 1
    assert "align" in bad.stderr and "montecarlo" in bad.stderr
