"""Validation case 6: breaking on a sloping beach (thesis 4.5, tables 4.3-4.4).

Depth 0.2 m, T = 1.5 s, 1 m of flat bed then 6 m of slope at 1:100, 1:15 and 1:8, paddle
amplitudes 0.1, 0.1 and 0.05 m. The breaker type is predicted from the generated (Biesel)
height H with Grilli et al.'s slope parameter S0 = 1.521 s / sqrt(H / d) (as the thesis) and
with the surf similarity xi0 = s / sqrt(H0 / L0), H0 the deep-water height (H over the linear
shoaling coefficient).

The breaker type observed in the run comes from two measured quantities, taken from particle
snapshots every T / 30 where the still-water depth is at least H / 2 (seaward of the swash
zone), more than 0.5 m from the paddle and from the end wall:

- overturn length J: in columns of width dp, fluid lying above an air gap taller than 3 dp
  (with at least two particles above it, the gap above z = -H/2 so that voids deep in the
  disordered fluid do not count) marks an overhanging crest; J is the horizontal
  extent of the longest run of such columns, its largest value over the run;
- crest speed ratio B: the shoreward speed of the highest particle of each column over the
  local shallow-water wave speed sqrt(g h), h the local water depth; its largest value.

Observed type: **plunging** if J >= max(3 dp, 0.5 H) (a jet overturns ahead of the crest by at
least half the wave height); otherwise **spilling** if B >= 1 (the crest outruns the wave
and breaks without a jet); otherwise **surging** (no breaking before the shoreline).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from .._config import Case
from .._output import snapshots_to_dataset, write_netcdf
from .._theory import (
    GRAVITY,
    breaker_type_grilli,
    breaker_type_iribarren,
    grilli_slope_parameter,
    group_speed,
    iribarren,
    piston_height,
)
from ._common import Timer, pyplot, run_case_cached, run_facts, snapshot_scatter
from ._report import CaseReport, markdown_table

DEPTH, PERIOD, FLAT, SLOPE_LENGTH = 0.2, 1.5, 1.0, 6.0
BEACHES = (  # (slope, paddle amplitude [m], the thesis's type)
    ("1:100", 1 / 100, 0.1, "spilling"),
    ("1:15", 1 / 15, 0.1, "plunging"),
    ("1:8", 1 / 8, 0.05, "surging"),
)
SETTINGS = {"quick": {"dp": 0.04, "t_end": 8.0}, "full": {"dp": 0.01, "t_end": 8.0}}
SOLVER = {"artificial_viscosity": 0.05}
PADDLE_ZONE, WALL_ZONE = 0.5, 0.5  # [m] left out of the breaking measures


def build_case(label: str, slope: float, amplitude: float, mode: str) -> Case:
    s = SETTINGS[mode]
    output_dt = PERIOD / 30
    return Case.from_dict(
        {
            "name": f"beach_{label.replace(':', '_')}_{mode}",
            "tank": {
                "length": FLAT + SLOPE_LENGTH,
                "depth": DEPTH,
                "dp": s["dp"],
                "beach_start": FLAT,
                "beach_slope": slope,
            },
            "wavemaker": {"period": PERIOD, "stroke": 2 * amplitude, "ramp_periods": 1.0},
            "gauges": {"x": [0.5, FLAT, FLAT + 1.0, FLAT + 2.0, FLAT + 3.0]},
            "run": {
                "t_end": s["t_end"],
                "output_dt": output_dt,
                "snapshot_dt": output_dt,
                "progress": False,
            },
            "solver": SOLVER,
        }
    )


def predicted_types(slope: float, amplitude: float) -> dict:
    """Biesel height and the breaker types predicted by Grilli's S0 and by xi0."""
    h = float(piston_height(2 * amplitude, PERIOD, DEPTH))
    cg0 = GRAVITY * PERIOD / (4 * math.pi)
    shoaling = math.sqrt(cg0 / float(group_speed(PERIOD, DEPTH)))
    h0 = h / shoaling  # deep-water equivalent height
    s0 = grilli_slope_parameter(slope, h, DEPTH)
    xi0 = iribarren(slope, h0, PERIOD)
    return {
        "height": h,
        "relative_height": h / DEPTH,
        "deep_water_height": h0,
        "grilli_s0": s0,
        "grilli": breaker_type_grilli(s0),
        "iribarren_xi0": xi0,
        "iribarren": breaker_type_iribarren(xi0),
    }


def bed_z(x, slope):
    return -DEPTH + slope * np.maximum(np.asarray(x) - FLAT, 0.0)


def breaking_measures(snap, slope: float, dp: float, height: float) -> dict:
    """Overturn length J [m] and crest speed ratio B [-] of one snapshot (see module doc);
    height: the generated wave height H [m] (air gaps count above z = -H/2 only)."""
    active = snap["active"].astype(bool)
    x, z, u = snap["x"][active], snap["z"][active], snap["u"][active]
    x_shore = FLAT + DEPTH / slope  # still-water shoreline
    # Between the paddle's zone and the shoreline (or the end wall, where waves run up the
    # wall rather than break: WALL_ZONE is left out).
    # Only where the still-water depth is at least H/2 (the swash zone left out).
    x_deep = x_shore - 0.5 * height / slope
    keep = (x > PADDLE_ZONE) & (x < min(x_deep, FLAT + SLOPE_LENGTH - WALL_ZONE))
    x, z, u = x[keep], z[keep], u[keep]
    col = np.floor(x / dp).astype(int)
    order = np.lexsort((z, col))
    col, z, u, x = col[order], z[order], u[order], x[order]
    starts = np.flatnonzero(np.r_[True, col[1:] != col[:-1]])
    ends = np.r_[starts[1:], len(col)]
    overhang, ratios, cols = [], [], []
    for a, b in zip(starts, ends, strict=True):
        zc = z[a:b]
        gaps = np.diff(zc)
        big = np.flatnonzero((gaps > 3 * dp) & (zc[:-1] > -0.5 * height))
        overhang.append(bool(len(big)) and (b - a) - (big[-1] + 1) >= 2)
        h = zc[-1] - float(bed_z(x[b - 1], slope))
        ratios.append(max(u[b - 1], 0.0) / math.sqrt(GRAVITY * max(h, dp)) if h > 2 * dp else 0.0)
        cols.append(col[a])
    # Longest run of adjacent overhanging columns.
    best = run = 0
    prev = None
    for c, o in zip(cols, overhang, strict=True):
        run = run + 1 if o and prev is not None and c == prev + 1 and run > 0 else (1 if o else 0)
        best = max(best, run)
        prev = c
    return {"overturn": best * dp, "crest_ratio": max(ratios) if ratios else 0.0}


def classify(overturn: float, crest_ratio: float, height: float, dp: float) -> str:
    """The observed breaker type from J [m] and B [-] (module doc)."""
    if overturn >= max(3 * dp, 0.5 * height):
        return "plunging"
    return "spilling" if crest_ratio >= 1.0 else "surging"


def validate(mode: str, out, progress: bool = False) -> CaseReport:
    dp = SETTINGS[mode]["dp"]
    report = CaseReport(
        key="beach",
        title="Breaking on a sloping beach",
        summary=(
            f"Depth {DEPTH:g} m, T = {PERIOD:g} s, {FLAT:g} m flat then {SLOPE_LENGTH:g} m of "
            f"slope; dp = {dp:g} m; artificial viscosity {SOLVER['artificial_viscosity']:g}. "
            "Observed type from the overturn length J and the crest speed ratio B "
            "(plunging: J >= max(3 dp, 0.5 H); spilling: B >= 1; else surging)."
        ),
    )
    rows, wall, plt = [], 0.0, pyplot()
    for label, slope, amplitude, thesis_type in BEACHES:
        case = build_case(label, slope, amplitude, mode)
        pred = predicted_types(slope, amplitude)
        with Timer() as timer:
            result, _ = run_case_cached(case, Path(out) / "runs" / case.name, progress=progress)
        wall += timer.seconds
        write_netcdf(
            snapshots_to_dataset(result),
            Path(out) / f"beach_{label.replace(':', '_')}_snapshots.nc",
        )
        measures = [breaking_measures(s, slope, dp, pred["height"]) for s in result.snapshots]
        overturn = np.array([m["overturn"] for m in measures])
        ratio = np.array([m["crest_ratio"] for m in measures])
        observed = classify(float(overturn.max()), float(ratio.max()), pred["height"], dp)
        tag = label.replace(":", "_")
        report.check(
            f"slope_{tag}_completed",
            f"slope {label}: ran to t_end without blow-up",
            result.facts["complete"],
            True,
            sense="==",
        )
        if mode == "full":
            report.check(
                f"slope_{tag}_type",
                f"slope {label}: observed breaker type = predicted (Grilli S0)",
                observed,
                pred["grilli"],
                sense="==",
            )
        rows.append(
            [
                label,
                2 * amplitude,
                pred["height"],
                pred["relative_height"],
                pred["grilli_s0"],
                pred["grilli"],
                pred["iribarren_xi0"],
                pred["iribarren"],
                thesis_type,
                float(overturn.max()),
                float(ratio.max()),
                observed,
                result.facts["n_escaped"],
            ]
        )
        report.figures.append(
            (
                _snapshot_figure(plt, out, result, overturn, ratio, label, dp),
                f"Slope {label}: snapshots through breaking",
            )
        )
    report.tables.append(
        markdown_table(
            [
                "slope",
                "S0 [m]",
                "H Biesel [m]",
                "H/d",
                "Grilli S0",
                "Grilli type",
                "xi0",
                "Iribarren type",
                "thesis type",
                "J max [m]",
                "B max",
                "observed",
                "escaped",
            ],
            rows,
            3,
        )
    )
    if mode == "quick":
        report.notes.append(
            "Quick mode (5 particles deep) reports the observed types without asserting them: "
            "an overturning jet is only a particle or two thick at this resolution."
        )
    report.facts = {**run_facts(result), "wall_time_s": wall}
    return report


def _snapshot_figure(plt, out, result, overturn, ratio, label, dp) -> str:
    """Four snapshots around the moment of strongest breaking, zoomed on the breaker."""
    snaps = result.snapshots
    key = int(np.argmax(overturn)) if overturn.max() > 0 else int(np.argmax(ratio))
    idx = sorted({max(0, key - 4), max(0, key - 2), key, min(len(snaps) - 1, key + 2)})
    slope = result.setup.case.tank.beach_slope
    # Zoom on the crest: the highest particle seaward of the shoreline at the key snapshot.
    s = snaps[key]
    wet = s["active"].astype(bool) & (s["x"] < FLAT + DEPTH / slope)
    x_crest = float(s["x"][wet][np.argmax(s["z"][wet])])
    x0, x1 = max(-0.2, x_crest - 1.2), min(FLAT + SLOPE_LENGTH, x_crest + 0.8)
    fig, axes = plt.subplots(len(idx), 1, figsize=(11, 2.0 * len(idx) + 0.8), sharex=True)
    axes = np.atleast_1d(axes)
    xs = np.linspace(x0, x1, 200)
    for ax, i in zip(axes, idx, strict=True):
        s = snaps[i]
        shown = {k: v for k, v in s.items() if k != "time"}
        inside = (s["x"] >= x0) & (s["x"] <= x1)
        shown = {k: v[inside] for k, v in shown.items()}
        art = snapshot_scatter(ax, shown, color_by="u", dp=4 * dp, vmax=1.5)
        ax.plot(xs, bed_z(xs, slope), "k-", lw=1.2, label="bed")
        ax.axhline(0.0, color="0.5", lw=0.8, ls=":", label="still-water level")
        ax.set_xlim(x0, x1)
        ax.set_ylim(-DEPTH - 0.02, 0.2)
        ax.set_ylabel("z [m]")
        ax.set_title(
            f"t = {s['time']:.2f} s: overturn J = {overturn[i]:.3f} m, crest ratio B = "
            f"{ratio[i]:.2f}",
            fontsize=9,
        )
    axes[0].legend(fontsize=7, loc="upper left")
    axes[-1].set_xlabel("x [m] (paddle at 0, beach toe at 1 m)")
    fig.colorbar(art, ax=list(axes), label="horizontal velocity u [m/s]", shrink=0.9)
    fig.suptitle(f"Slope {label}: snapshots through breaking")
    name = f"beach_{label.replace(':', '_')}.png"
    fig.savefig(Path(out) / name)
    plt.close(fig)
    return name
