"""Validation results: checks with tolerances, per-case reports, Markdown and ``summary.json``.

A :class:`Check` is one headline number against its tolerance (``value <= tolerance`` for an
error, ``value >= tolerance`` for a bound from below); a :class:`CaseReport` collects a case's
checks, tables (Markdown), figures (PNG files) and notes. :func:`write_report` writes
``report.md`` and ``summary.json`` into the output directory.
"""

from __future__ import annotations

import dataclasses
import json
import math
import time
from pathlib import Path
from typing import Any


@dataclasses.dataclass(frozen=True)
class Check:
    """One validated number.

    name: short identifier (unique within a case); description: what is compared with what;
    value: the measured number; tolerance: the bound it must satisfy; unit: of both ("%", "m");
    sense: "<=" (value must not exceed tolerance) or ">=" (must reach it) or "==" (a label
    that must equal ``expected``, e.g. a breaker type); expected: the label for "==".
    """

    name: str
    description: str
    value: Any
    tolerance: Any
    unit: str = ""
    sense: str = "<="

    def __post_init__(self) -> None:
        if self.sense not in ("<=", ">=", "=="):
            raise ValueError(f"sense = {self.sense!r}: must be one of '<=', '>=', '=='")

    @property
    def passed(self) -> bool:
        if self.sense == "==":
            return bool(self.value == self.tolerance)
        value = _plain(self.value)
        if (
            isinstance(value, bool)
            or not isinstance(value, int | float)
            or not math.isfinite(value)
        ):
            return False
        return bool(value <= self.tolerance if self.sense == "<=" else value >= self.tolerance)

    def to_dict(self) -> dict:
        return {
            "description": self.description,
            "value": _plain(self.value),
            "tolerance": _plain(self.tolerance),
            "sense": self.sense,
            "unit": self.unit,
            "passed": self.passed,
        }


def _plain(value):
    if hasattr(value, "item") and not isinstance(value, (list, tuple, dict)):
        value = value.item()  # NumPy / JAX scalars
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    return value


@dataclasses.dataclass
class CaseReport:
    """What one validation case found.

    key: identifier ("hydrostatic"); title: heading; summary: a paragraph of set-up;
    checks, tables (Markdown strings), figures ((file name, caption) pairs, files in the output
    directory), notes (paragraphs); facts: run facts (particles, steps, wall time).
    """

    key: str
    title: str
    summary: str = ""
    checks: list[Check] = dataclasses.field(default_factory=list)
    tables: list[str] = dataclasses.field(default_factory=list)
    figures: list[tuple[str, str]] = dataclasses.field(default_factory=list)
    notes: list[str] = dataclasses.field(default_factory=list)
    facts: dict = dataclasses.field(default_factory=dict)
    error: str | None = None

    @property
    def passed(self) -> bool:
        return self.error is None and all(c.passed for c in self.checks)

    def check(self, *args, **kwargs) -> Check:
        """Add a :class:`Check` (same arguments) and return it."""
        c = Check(*args, **kwargs)
        if any(other.name == c.name for other in self.checks):
            raise ValueError(f"check {c.name!r} added twice to case {self.key!r}")
        self.checks.append(c)
        return c


def markdown_table(header: list[str], rows: list[list[Any]], digits: int = 4) -> str:
    """A Markdown table; floats with ``digits`` significant digits."""

    def cell(v):
        v = _plain(v)
        if v is None:
            return "nan"
        if isinstance(v, float):
            return "nan" if not math.isfinite(v) else f"{v:.{digits}g}"
        return str(v)

    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(cell(v) for v in row) + " |" for row in rows]
    return "\n".join(lines)


def _value_text(c: Check) -> str:
    value = _plain(c.value)
    return f"{value:.4g}" if isinstance(value, float) else str(value)


def _checks_table(checks: list[Check]) -> str:
    rows = [
        [
            c.name,
            c.description,
            f"{_value_text(c)} {c.unit}".strip(),
            f"{c.sense} {c.tolerance} {c.unit}".strip(),
            "pass" if c.passed else "**FAIL**",
        ]
        for c in checks
    ]
    return markdown_table(["check", "what", "measured", "tolerance", "result"], rows)


def _commit() -> str | None:
    """The git commit of the sphjax source the validation ran (with "-dirty" if the work tree
    has uncommitted changes), or None outside a git checkout (an installed wheel)."""
    import subprocess

    root = Path(__file__).resolve().parents[2]
    try:
        head = subprocess.run(
            ["git", "-C", str(root), "rev-parse", "HEAD"],
            capture_output=True,
            text=True,
            timeout=10,
            check=True,
        ).stdout.strip()
        dirty = subprocess.run(
            ["git", "-C", str(root), "status", "--porcelain", "--untracked-files=no"],
            capture_output=True,
            text=True,
            timeout=10,
            check=True,
        ).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return None
    return head + ("-dirty" if dirty else "") if head else None


def _environment() -> dict:
    from .._output import _versions

    return {
        **_versions(),
        "commit": _commit(),
        "date_utc": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
    }


def summary_dict(reports: list[CaseReport], mode: str, command: str) -> dict:
    """Every check of every case with its tolerance and pass/fail, as written to summary.json."""
    return {
        "mode": mode,
        "command": command,
        "passed": all(r.passed for r in reports),
        "environment": _environment(),
        "cases": {
            r.key: {
                "title": r.title,
                "passed": r.passed,
                "error": r.error,
                "facts": {k: _plain(v) for k, v in r.facts.items()},
                "checks": {c.name: c.to_dict() for c in r.checks},
            }
            for r in reports
        },
    }


def write_report(out: Path, reports: list[CaseReport], mode: str, command: str) -> dict:
    """Write ``out/report.md`` and ``out/summary.json``; returns the summary dict."""
    out = Path(out)
    summary = summary_dict(reports, mode, command)
    (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    env = summary["environment"]
    lines = [
        f"# sphjax validation report ({mode} mode)",
        "",
        f"Produced by `{command}` on {env['date_utc']} with sphjax {env['sphjax_version']}, "
        f"jax {env['jax_version']} on {env['platform']} ({env['device']}), commit "
        f"{env.get('commit') or 'unknown (not a git checkout)'}.",
        "",
        "## Summary",
        "",
        markdown_table(
            ["case", "checks passed", "result", "wall time [s]"],
            [
                [
                    f"[{r.title}](#{r.key})",
                    f"{sum(c.passed for c in r.checks)} / {len(r.checks)}",
                    "pass" if r.passed else "**FAIL**",
                    float(r.facts.get("wall_time_s", float("nan"))),
                ]
                for r in reports
            ],
        ),
        "",
    ]
    for r in reports:
        lines += [f'<a id="{r.key}"></a>', "", f"## {r.title}", ""]
        if r.summary:
            lines += [r.summary, ""]
        if r.error:
            lines += [f"**The case failed to run:** {r.error}", ""]
        if r.checks:
            lines += [_checks_table(r.checks), ""]
        for table in r.tables:
            lines += [table, ""]
        for name, caption in r.figures:
            lines += [f"![{caption}]({name})", "", f"*{caption}*", ""]
        for note in r.notes:
            lines += [note, ""]
    (out / "report.md").write_text("\n".join(lines))
    return summary
