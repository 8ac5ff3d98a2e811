"""Paddle motion from a file (``wavemaker.waves = "file"``): a displacement record.

``motion_file``: a CSV file (path relative to the case file; absolute paths as given) with a
header row, then rows of time [s] and paddle displacement from rest [m] (further columns are
ignored). The record is used as given, without a ramp: before its first row and after its
last the paddle holds the first / last value; in between a C2 cubic spline (``Sampled``:
velocity and acceleration continuous, at rest at both ends) interpolates it. Checked before
any step: a readable file, at least two rows, finite numbers, strictly increasing times, the
paddle at rest at its rest position at the first row (displacement 0, within ``START_TOL``),
and an excursion within the tank. The dynamic parameters: the ``Sampled`` signal (sample
times [s] and displacements [m]).
"""

from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np

from ..signal import Sampled
from ._base import WaveType, fail, register_wave

START_TOL = 1e-6  # [m]: the first displacement, |x_0|, must be below it


def read_motion(path) -> tuple[np.ndarray, np.ndarray, list[int]]:
    """(times [s], displacements [m], the rows' line numbers) of a motion file, checked; a
    ``CaseError`` naming the file and the row (its line number in the file) otherwise."""

    def bad(rule: str, row: int | None = None):
        where = f"{path}" if row is None else f"{path}, row {row}"
        return fail("motion_file", str(path), f"{where}: {rule}")

    try:
        with open(path, newline="") as handle:
            rows = list(csv.reader(handle))
    except FileNotFoundError:
        raise bad("no such file") from None
    except (OSError, UnicodeDecodeError) as error:
        raise bad(f"cannot read it: {error}") from None
    times, values = [], []
    for line, row in enumerate(rows[1:], start=2):
        if not row or all(not c.strip() for c in row):
            continue
        if len(row) < 2:
            raise bad(f"{row!r}: expected two columns, time [s] and displacement [m]", line)
        try:
            t, x = float(row[0]), float(row[1])
        except ValueError:
            raise bad(
                f"{row[:2]!r}: expected two numbers, time [s] and displacement [m]", line
            ) from None
        if not (math.isfinite(t) and math.isfinite(x)):
            raise bad(f"time {t!r}, displacement {x!r}: must be finite numbers", line)
        if times and not t > times[-1][0]:
            rule = f"time {t!r} s must be > the previous row's {times[-1][0]!r} s (increasing)"
            raise bad(rule, line)
        times.append((t, line))
        values.append(x)
    if len(times) < 2:
        raise bad("needs a header row and at least two rows of time [s], displacement [m]")
    if abs(values[0]) > START_TOL:
        rule = (
            f"displacement {values[0]!r} m: the paddle starts at its rest position, so the "
            f"first displacement must be 0 (within {START_TOL:g} m)"
        )
        raise bad(rule, times[0][1])
    return np.array([t for t, _ in times]), np.array(values), [line for _, line in times]


class File(WaveType):
    name = "file"
    keys = ("motion_file",)
    required = ("motion_file",)

    def check_section(self, wm) -> None:
        read_motion(wm.motion_file)

    def validate(self, wm, case) -> None:
        t, x, lines = read_motion(wm.motion_file)
        excursion = float(self.signal(case).max_excursion())
        if not excursion < case.tank.length:
            i = int(np.argmax(np.abs(x)))
            rule = (
                f"{wm.motion_file}, row {lines[i]}: the paddle's excursion {excursion:g} m "
                f"must be < tank.length = {case.tank.length:g} [m]"
            )
            raise fail("motion_file", wm.motion_file, rule)

    def signal(self, case, dtype=None):
        t, x, _ = read_motion(case.wavemaker.motion_file)
        return Sampled.create(t, x, dtype)

    params = signal

    def longest_period(self, case) -> float:
        t, _, _ = read_motion(case.wavemaker.motion_file)
        return max(1.0, 0.1 * float(t[-1] - t[0]))


def resolve_motion_file(data: dict, case_path) -> dict:
    """``data`` (a parsed case file) with a relative ``wavemaker.motion_file`` made relative
    to the directory of the case file at ``case_path``."""
    wm = data.get("wavemaker")
    if not isinstance(wm, dict) or not isinstance(wm.get("motion_file"), str):
        return data
    path = Path(wm["motion_file"])
    if path.is_absolute():
        return data
    return {**data, "wavemaker": {**wm, "motion_file": str(Path(case_path).parent / path)}}


FILE = register_wave(File())
__all__ = ["FILE", "File", "read_motion", "resolve_motion_file"]
