"""Records that pin the engine's results across refactoring.

    python tests/pinned_records.py OUT.npz

computes, through the public API only, the records of a set of small runs and writes them to
``OUT.npz``; ``tests/test_pinned_records.py`` runs it in a fresh process (no x64 switched on,
the dtypes users get) and compares with ``tests/data/pinned_records.npz``, recorded at the
commit named in that file's ``commit`` entry. The runs:

- ``tiny``: the tiny flume (``experiments/tiny_flume.toml``);
- ``default``: the default case cut to 0.4 s;
- ``adami``: the tiny flume with Adami walls (three layers);
- ``verlet``: the tiny flume with the Verlet integrator;
- ``sweep``: a 2 x 2 sweep of the tiny flume over periods 0.8/1.0 s and strokes 0.03/0.04 m
  (the case's own stroke is the largest and its period the shortest, so the sweep's shared
  set-up is the case's own);
- ``gradient``: a float64 rollout's value and reverse- and forward-mode derivatives of the
  mean square elevation at a gauge with respect to stroke and period.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
TINY = ROOT / "experiments" / "tiny_flume.toml"
DEFAULT = ROOT / "experiments" / "default.toml"
RECORDS = ("eta", "u", "w", "p", "paddle_x", "paddle_force", "kinetic_energy")


def _records(ds, prefix: str) -> dict:
    return {f"{prefix}/{k}": np.asarray(ds[k].values) for k in RECORDS if k in ds}


def gradient_case():
    import sphjax

    return sphjax.Case.from_dict(
        {
            "tank": {"length": 1.5, "depth": 0.2, "dp": 0.025},
            "wavemaker": {"period": 0.8, "stroke": 0.03, "ramp_periods": 1.0},
            "gauges": {"x": [0.3, 0.6]},
            "run": {"t_end": 0.6, "output_dt": 0.02, "progress": False},
            "solver": {"dtype": "float64", "artificial_viscosity": 0.1},
        }
    )


def _gradient() -> dict:
    import jax

    import sphjax

    with jax.enable_x64(True):  # a float64 rollout traced under jax.grad needs x64
        return _gradient_records(sphjax.make_rollout(gradient_case()))


def _gradient_records(rollout) -> dict:
    import jax
    import jax.numpy as jnp

    def objective(stroke, period):
        obs, _ = rollout(rollout.with_params(stroke=stroke, period=period))
        return jnp.mean(obs["eta"][:, 1] ** 2)

    f = jax.jit(objective)
    value, (d_stroke, d_period) = jax.value_and_grad(f, argnums=(0, 1))(0.03, 0.8)
    _, fwd_stroke = jax.jvp(lambda s: f(s, 0.8), (0.03,), (1.0,))
    return {
        "gradient/value": np.asarray(value),
        "gradient/d_stroke": np.asarray(d_stroke),
        "gradient/d_period": np.asarray(d_period),
        "gradient/fwd_stroke": np.asarray(fwd_stroke),
    }


def compute() -> dict:
    import sphjax

    out = {}
    out |= _records(sphjax.run(TINY), "tiny")
    out |= _records(
        sphjax.run(DEFAULT, overrides={"run.t_end": 0.4, "run.progress": False}), "default"
    )
    adami = {"solver.boundary": "adami", "tank.boundary_layers": 3}
    out |= _records(sphjax.run(TINY, overrides=adami), "adami")
    out |= _records(sphjax.run(TINY, overrides={"solver.integrator": "verlet"}), "verlet")
    ds = sphjax.sweep(TINY, period=[0.8, 1.0], stroke=[0.03, 0.04])
    out |= _records(ds, "sweep")
    out |= _gradient()
    return out


def main(argv) -> int:
    if len(argv) != 2:
        print(__doc__)
        return 2
    np.savez_compressed(argv[1], **compute())
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
