"""Shared pieces of the validation cases: running a case, figures, and resolution settings."""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from .._output import to_dataset
from .._simulate import SimulationError, prepare, simulate


def run_case(case, *, progress: bool = False, setup=None, params=None):
    """Run ``case`` (or a prepared ``setup``) forward: returns ``(RunResult, Dataset)``.

    A blow-up raises ``SimulationError`` naming the case, the time and the reason.
    """
    setup = prepare(case) if setup is None else setup
    result = simulate(setup, params=params, progress=progress)
    if result.facts["status"] != "complete":
        raise SimulationError(
            f"case {case.name!r}: {result.facts['status_reason']}", to_dataset(result)
        )
    return result, to_dataset(result)


def run_facts(result) -> dict:
    """The facts of a run worth reporting (particles, steps, time step, timings)."""
    keys = (
        "n_particles",
        "n_fluid",
        "n_steps",
        "dt",
        "compile_time_s",
        "stepping_time_s",
        "particle_steps_per_s",
        "n_escaped",
    )
    return {k: result.facts[k] for k in keys}


def pyplot():
    """matplotlib.pyplot on the non-interactive Agg backend (files only)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    plt.rcParams.update({"figure.dpi": 110, "axes.grid": True, "grid.alpha": 0.3})
    return plt


def save_figure(fig, out: Path, name: str) -> str:
    """Save ``fig`` as ``out/name`` (PNG), close it, and return ``name``."""
    fig.tight_layout()
    fig.savefig(Path(out) / name)
    pyplot().close(fig)
    return name


def snapshot_scatter(ax, snap, *, color_by: str = "u", dp: float, vmax: float | None = None):
    """Particles of one snapshot on ``ax``, coloured by ``color_by`` ("u" [m/s] or "p" [Pa])."""
    active = snap["active"].astype(bool)
    values = snap[color_by][active]
    vmax = vmax or float(np.nanmax(np.abs(values))) or 1.0
    cmap, vmin = ("coolwarm", -vmax) if color_by in ("u", "w") else ("viridis", 0.0)
    size = max(0.5, 400.0 * dp)  # points^2, roughly a particle's footprint on a wide figure
    return ax.scatter(
        snap["x"][active],
        snap["z"][active],
        c=values,
        s=size,
        cmap=cmap,
        vmin=vmin,
        vmax=vmax,
        linewidths=0,
    )


class Timer:
    """Wall-clock timer: ``with Timer() as t: ...``; ``t.seconds`` afterwards."""

    def __enter__(self):
        self._t0 = time.perf_counter()
        return self

    def __exit__(self, *exc):
        self.seconds = time.perf_counter() - self._t0
        return False
