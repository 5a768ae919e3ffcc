"""Build the whole report: sections a-f, ``summary.json``, ``index.html``, ``figures/``.

Everything is written into a temporary directory beside the destination and moved into place
at the end, so a failure never leaves a half-written report (an earlier report stays as it
was). ``summary.json`` holds every number shown, the exact configuration and the seed, with
sorted keys and no timestamps, paths or durations: the same seed gives the same bytes.

API
---
build_report(config, out_dir, progress=None) -> pathlib.Path
    Run the sections and write the report; returns the path of ``index.html``.
summary_bytes(sections, config) -> bytes
    The ``summary.json`` content for built sections.
"""

from __future__ import annotations

import json
import os
import shutil
import tempfile
from pathlib import Path
from typing import Any

from rotalign import __version__
from rotalign._errors import ConfigError
from rotalign.align import Tuning
from rotalign.io import atomic_write
from rotalign.paper import (
    comparison,
    frontmatter,
    html,
    modulation,
    single_factor,
    theory,
    tradeoff,
    turntable,
    verdicts,
    versus,
)
from rotalign.paper.common import (
    Context,
    PaperConfig,
    Progress,
    Section,
    Table,
    clean,
    paper_sensor,
)

__all__ = ["CITATION", "build_report", "summary_bytes"]

CITATION = (
    "He Changjiu, Zou Zhiqin, Zou Ying, Gao Weixi: Initial Alignment of Rotation-modulation "
    "Strapdown Inertial Navigation System. Navigation and Control, 2016(02), "
    "2095-8110(2016)02-0001-06 (in Chinese, with an English abstract)."
)

_REPORT_FILES = ("index.html", "summary.json", theory.THEORY_HTML, theory.THEORY_MD)

_SUMMARY_LEAD = (
    "Each claim of the paper by its number, the verdict after rerunning it, and the numbers "
    "that settle it. Every verdict follows from those numbers by the rule stated under the "
    "table, and each row names what it rests on: a closed form, or rotalign's 12-state filter "
    "with a named tuning (the paper describes no filter, so a verdict that depends on one is "
    "a verdict on rotalign's filter in the paper's configuration). 'Aid' is rotalign's encoder "
    "heading-constancy measurement, which the paper does not have (defined below); every "
    "verdict on the paper's own numbers runs the filter without it. The sections a–f show "
    "the derivations and runs behind each row."
)


def _command(config: PaperConfig) -> str:
    return f"rotalign paper --runs {config.runs} --seed {config.seed}" + (
        " --quick" if config.quick else ""
    )


def _assumptions_table() -> Table:
    return Table(
        "Assumptions: what the paper does not state and we had to choose",
        ["topic", "assumed", "why, and what changes with it"],
        [list(r) for r in frontmatter.ASSUMPTIONS],
    )


def summary_bytes(
    sections: list[Section], config: PaperConfig, front: dict[str, Any] | None = None
) -> bytes:
    """Return ``summary.json``: configuration, seed, sensor, tuning and every section's numbers.

    Parameters
    ----------
    sections : list of Section
        The built sections a-f.
    config : PaperConfig
        The report's configuration.
    front : dict, optional
        Front-matter numbers: ``verdicts`` (rows) and ``schemes_timing``.

    Returns
    -------
    bytes
        Sorted-key JSON, floats rounded to 7 significant digits, NaN refused, newline-ended.
    """
    sens = paper_sensor(config)
    data: dict[str, Any] = {
        "paper": CITATION,
        "command": _command(config),
        "seed": config.seed,
        "config": config.to_dict(),
        "sensor": sens.model_dump(mode="json"),
        "tuning": {
            k: v for k, v in Tuning.navigation_grade().__dict__.items() if not k.startswith("_")
        },
        "tuning_name": "navigation-grade (Tuning.navigation_grade())",
        "second_tuning": {
            "name": "sensor-derived (Tuning.from_sensor of the paper's set; the sweep study's)",
            "values": {
                k: v for k, v in Tuning.from_sensor(sens).__dict__.items() if not k.startswith("_")
            },
        },
        "versions": {"rotalign": __version__},
        "conventions": (
            "n East-North-Up; IMU and carrier right-front-up; theta counter-clockwise about up; "
            "heading clockwise from north; errors are estimate minus truth in arcsec, a heading "
            "error is +phi_U"
        ),
        "verdicts": (front or {}).get("verdicts", []),
        "schemes_timing": (front or {}).get("schemes_timing", {}),
        "assumptions": [
            {"topic": t, "assumed": a, "why": w} for t, a, w in frontmatter.ASSUMPTIONS
        ],
        "theory": f"{theory.THEORY_HTML} and {theory.THEORY_MD} in this folder: rotalign's "
        "docs/theory.md, the derivations behind every closed form in this report",
        "sections": {
            s.key: {
                "title": s.title,
                "figures": [f.stem for f in s.figures],
                "tables": [
                    {
                        "title": t.title,
                        "columns": list(t.columns),
                        "rows": [list(r) for r in t.rows],
                    }
                    for t in s.tables
                ],
                "notes": list(s.notes),
                "results": s.summary,
            }
            for s in sections
        },
    }
    text = json.dumps(clean(data), indent=1, sort_keys=True, ensure_ascii=False, allow_nan=False)
    return (text + "\n").encode("utf-8")


def _header(config: PaperConfig) -> dict[str, Any]:
    sens = paper_sensor(config)
    g, a = sens.gyro, sens.accel
    cfg = [
        ("command", _command(config)),
        ("seed", str(config.seed)),
        ("Monte Carlo runs per scheme", str(config.runs)),
        ("site", f"latitude {config.lat_deg:g}°N, height {config.height_m:g} m"),
        ("alignment window", f"{config.duration_s:g} s (8 min)"),
        (
            "scheme defaults",
            f"{config.rate_dps:g} °/s, dwell T_s = {config.dwell_s:g} s, acceleration from "
            "J = 1.4043 kg·m², τ = 1.4 N·m (57.12 °/s²)",
        ),
        ("IMU rate", f"{config.imu_rate_hz:g} Hz"),
        (
            "gyro (paper §3.1.5, code frame x right, y front, z up)",
            f"bias {list(g.bias_dph)} °/h; ramp 0 → {g.ramp.delta_dph[0] if g.ramp else 0:g} °/h "
            f"over {g.ramp.duration_s if g.ramp else 0:g} s; ARW {g.arw_dpsh[0]:g} °/√h; scale "
            f"factor {list(g.scale_factor_ppm)} ppm; asymmetry k_a {list(g.k_a_ppm)} ppm; "
            f'misalignment {g.misalignment_arcsec.xy:g}" (all six)',
        ),
        (
            "accelerometers (assumed: the paper gives none; docs/theory.md §5)",
            f"bias {list(a.bias_ug)} µg; VRW {a.vrw_ug_per_sqrt_hz[0]:g} µg/√Hz",
        ),
        (
            "turn-on spread (sections c, d)",
            f"{config.turn_on_gyro_dph:g} °/h, {config.turn_on_accel_ug:g} µg (1σ per axis)",
        ),
        (
            "filter",
            "rotalign's 12-state Kalman filter (the paper describes none), navigation-grade "
            "tuning (docs/theory.md §7; values in summary.json 'tuning'); the sensor-derived "
            "tuning for the comparisons in the verdict table; coarse alignment in the inertial "
            "frame",
        ),
        (
            "encoder aid",
            'heading-constancy measurement from the logged encoder angle, σ 2" (defined below; '
            "docs/theory.md §2.4); 'off' rows are the paper's configuration",
        ),
        (
            "turntable test (section d)",
            f"{config.installations} installations × {len(config.table_headings_deg)} headings; "
            f'mounting 1σ {config.mounting_level_arcsec:g}" pitch/roll, '
            f'{config.mounting_heading_arcsec:g}" heading; table tilt 1σ '
            f'{config.table_tilt_arcsec:g}"',
        ),
        (
            "rate/dwell sweep (section e)",
            f"rates {', '.join(f'{r:g}' for r in config.sweep_rates_dps)} °/s; dwells "
            f"{', '.join(f'{d:g}' for d in config.sweep_dwells_s)} s",
        ),
        ("rotalign", __version__),
    ]
    return {
        "title": "The paper reproduced: initial alignment of a rotation-modulated FOG SINS",
        "citation": CITATION,
        "intro": (
            "This report reruns every study of the paper with rotalign: the modulation "
            "analysis of its section 1 (a), the single-factor simulations of figs. 2–5 (b), the "
            "scheme comparison of fig. 6 (c), the turntable test of table 1 (d), the rate "
            "choice of section 2 (e), and sets each number the paper reports beside ours with "
            "the reason for every difference (f).\n\n"
            "Conventions: navigation frame East-North-Up; IMU and carrier right-front-up; the "
            "IMU turns about up by the encoder angle θ, counter-clockwise positive; headings "
            'clockwise from north; errors are estimate minus truth in arcsec ("), a heading '
            "error is +φ_U. The paper's front-up-right axes map to ours as paper x → y, "
            "y → z, z → x.\n\n"
            "Every closed form used here (the noise bound, the period averages, the filter "
            "model, the asymmetry, tilt coupling and misalignment) is derived in the project's "
            "docs/theory.md, cited by section as 'docs/theory.md §n'; the appendix at the end "
            "carries what a reader needs without it."
        ),
        "config": cfg,
        "footer": (
            f"Generated by rotalign {__version__} with `{_command(config)}`. The same command "
            "gives byte-identical summary.json. Figures are also in figures/ as PNG and SVG."
        ),
    }


def _prepare(out_dir: Path) -> None:
    if out_dir.exists():
        if not out_dir.is_dir():
            raise ConfigError(f"{out_dir}: expected a directory for the report, found a file")
        entries = {p.name for p in out_dir.iterdir()}
        if entries and not entries & set(_REPORT_FILES):
            raise ConfigError(
                f"{out_dir}: expected an empty directory or an earlier report (it holds other "
                "files; choose another --out)"
            )
    out_dir.parent.mkdir(parents=True, exist_ok=True)


def build_report(
    config: PaperConfig, out_dir: str | os.PathLike[str], progress: Progress | None = None
) -> Path:
    """Run sections a-f and write the report into ``out_dir``.

    Parameters
    ----------
    config : PaperConfig
        Settings (the paper's by default).
    out_dir : str or path-like
        The report directory: created, or replaced if it holds an earlier report.
    progress : callable, optional
        ``progress(step, done, total)`` for every step.

    Returns
    -------
    pathlib.Path
        The path of ``index.html``.
    """
    if not (isinstance(config.runs, int) and config.runs >= 2):
        raise ConfigError(f"runs: expected an integer >= 2, got {config.runs!r}")
    if not (isinstance(config.seed, int) and 0 <= config.seed < 2**63):
        raise ConfigError(f"seed: expected an integer in [0, 2^63), got {config.seed!r}")
    out = Path(out_dir)
    _prepare(out)
    tmp = Path(tempfile.mkdtemp(prefix=f".{out.name}.", suffix=".tmp", dir=out.parent))
    try:
        figures = tmp / "figures"
        figures.mkdir()
        ctx = Context(config, figures, progress or (lambda step, done, total: None))
        sections: list[Section] = []
        for mod in (modulation, single_factor, comparison, turntable, tradeoff):
            sections.append(mod.run(ctx))
        sections.append(versus.run(ctx, {s.key: s for s in sections}))
        by_key = {s.key: s for s in sections}
        schemes_fig, timing = frontmatter.scheme_figure(ctx)
        ctx.progress("writing the report", 0, 1)
        rows = verdicts.verdict_rows(by_key)
        versus.with_verdicts(by_key["f"], rows)
        summary = summary_bytes(sections, config, {"verdicts": rows, "schemes_timing": timing})
        atomic_write(tmp / "summary.json", lambda fh: fh.write(summary))
        header = _header(config)
        header["front"] = {
            "summary_lead": _SUMMARY_LEAD,
            "verdicts": verdicts.verdict_table(by_key),
            "schemes": schemes_fig,
            "assumptions": _assumptions_table(),
            "encoder_aid": frontmatter.ENCODER_AID,
            "appendix_lead": (
                "Short statements of the results this report relies on. The derivations are "
                f"in docs/theory.md, shipped with this report as {theory.THEORY_HTML} (and "
                f"{theory.THEORY_MD}), section by section."
            ),
            "appendix": frontmatter.appendix(by_key),
        }
        theory.write_theory(tmp)
        page = html.render(sections, header, figures).encode("utf-8")
        atomic_write(tmp / "index.html", lambda fh: fh.write(page))
        os.chmod(tmp, 0o777 & ~_umask())
        old = None
        if out.exists():
            old = out.with_name(f".{out.name}.old")
            if old.exists():
                shutil.rmtree(old)
            os.replace(out, old)
        os.replace(tmp, out)
        if old is not None:
            shutil.rmtree(old, ignore_errors=True)
        ctx.progress("writing the report", 1, 1)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return out / "index.html"


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask
