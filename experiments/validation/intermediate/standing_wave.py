"""How fast does the SPH damp a wave with no paddle? A linear standing wave in a closed tank.

    python experiments/validation/intermediate/standing_wave.py VARIANT[,VARIANT...] [DP] [PERIODS]

The regular-wave height deficit grows along the flume (README § "The energy flux falls").
This study takes the paddle and the wave's travel out of it. A tank exactly one wavelength
long (L = 0.888 m: the first full-mode case's T = 0.8 s in d = 0.2 m, kd = 1.42) holds the
linear standing wave eta = a cos(kx) sin(sigma t) between its two walls (a = 0.02 m, so the
height at the antinodes is the case's H = 0.04 m). It starts at sigma t = 0: a flat surface,
hydrostatic density, and the linear-theory velocity field

    u = -a sigma cosh k(z + d) / sinh kd sin kx,    w = a sigma sinh k(z + d) / sinh kd cos kx,

so that its energy, rho g a^2 L / 4 per metre width, is all kinetic. The tank is small, so the
case's finest spacing (H/dp = 8 at DP = 0.005 m) costs minutes, not hours.

It prints one JSON line per VARIANT (the ``[solver]``/``[tank]`` overrides of
``wave_damping_study.py``, plus "inviscid": no artificial viscosity and no density diffusion):

- the period of the antinode elevation over linear theory's 0.8 s (from its up-crossings);
- its amplitude per cycle over a, and the amplitude decay per period [%] fitted to them;
- the mechanical energy (kinetic + potential + elastic) per period over the theory's initial
  energy, and its decay per period [%];
- the temporal decay that the flume's measured spatial decay means, for comparison: a
  progressive wave losing D % of its height per wavelength decays by D cg T / L % per period
  at a fixed phase (cg T / L = 0.67 here);
- Lamb's viscous decay for the artificial viscosity's equivalent kinematic viscosity
  nu = alpha h c0 / 8 (2-D, Monaghan 2005): 2 nu k^2 T per period in amplitude, bulk only.

It is a study, not a check. The lines measured on this project's 2-core CPU are in
``standing_wave.jsonl`` next to this script; the README next to it sums them up.
"""

from __future__ import annotations

import json
import math
import sys
import time

import jax
import jax.numpy as jnp
import numpy as np
from wave_damping_study import VARIANTS as DAMPING_VARIANTS

import sphjax
from sphjax._integrator import STATUS_MESSAGES
from sphjax._neighbors import did_overflow
from sphjax._simulate import make_chunk, prepare

PERIOD, DEPTH, AMPLITUDE, ALPHA = 0.8, 0.2, 0.02, 0.003
VARIANTS = {**DAMPING_VARIANTS, "inviscid": {"solver.artificial_viscosity": 0.0,
                                             "solver.density_diffusion": 0.0}}  # fmt: skip
RECORDS_PER_PERIOD = 40


def tank_length(dp: float) -> float:
    """One wavelength, rounded to whole particle spacings (the lattice fills the tank) [m]."""
    return round(float(sphjax.wavelength(PERIOD, DEPTH)) / dp) * dp


def standing_wave_case(name: str, dp: float, periods: float):
    length = tank_length(dp)
    case = sphjax.Case.from_dict(
        {
            "tank": {"length": length, "depth": DEPTH, "dp": dp},
            "gauges": {"x": [0.5 * length, 0.25 * length]},  # antinode, node
            "run": {"t_end": periods * PERIOD, "output_dt": PERIOD / RECORDS_PER_PERIOD,
                    "progress": False, "snapshot_dt": None},
            "solver": {"artificial_viscosity": ALPHA},
        }
    )  # fmt: skip
    return case.with_overrides(VARIANTS[name])


def initial_velocity(position, length: float):
    """The linear standing wave's velocity at sigma t = 0 [m/s], (N, 2)."""
    k = 2 * math.pi / length
    sigma = math.sqrt(9.81 * k * math.tanh(k * DEPTH))
    x, z = position[:, 0], position[:, 1]
    scale = AMPLITUDE * sigma / math.sinh(k * DEPTH)
    u = -scale * np.cosh(k * (z + DEPTH)) * np.sin(k * x)
    w = scale * np.sinh(k * (z + DEPTH)) * np.cos(k * x)
    return np.stack([u, w], axis=1)


def run_standing_wave(case):
    """(times [s], records, facts) of the standing wave: the engine's own step and observer,
    from the initial velocity field instead of rest."""
    setup = prepare(case)
    params, n_fluid = setup.params, setup.layout.n_fluid
    nbrs = setup.search.allocate(jnp.asarray(setup.layout.position, setup.dtype))
    state = jax.jit(setup.init_fn)(nbrs, params)
    vel = np.zeros_like(setup.layout.position)
    vel[:n_fluid] = initial_velocity(setup.layout.position[:n_fluid], case.tank.length)
    state = state.replace(velocity=jnp.asarray(vel, setup.dtype))
    state = jax.jit(setup.refresh_fn)(state, nbrs, params)  # rates of the moving state
    first = jax.jit(setup.observe)(state, params, 0.0)
    records = [jax.tree.map(lambda a: np.asarray(a)[None], first)]
    chunk = make_chunk(setup, RECORDS_PER_PERIOD)
    t0 = time.perf_counter()
    for _ in range(setup.n_outputs // RECORDS_PER_PERIOD):
        new_state, new_nbrs, obs = chunk(state, nbrs, params)
        if bool(did_overflow(new_nbrs)):
            raise RuntimeError("neighbour list overflowed: raise solver.neighbor_capacity")
        state, nbrs = new_state, new_nbrs
        records.append(jax.tree.map(np.asarray, obs))
        if int(state.status) != 0:
            reason = STATUS_MESSAGES[int(state.status)]
            raise RuntimeError(f"blow-up at t = {int(state.fail_step) * setup.dt:.3f} s: {reason}")
    wall = time.perf_counter() - t0
    recs = {k: np.concatenate([r[k] for r in records]) for k in records[0]}
    times = np.arange(len(recs["eta"])) * setup.steps_per_output * setup.dt
    steps = (len(times) - 1) * setup.steps_per_output
    facts = {"n": setup.layout.n_particles, "steps": steps, "wall": round(wall),
             "const": setup.const}  # fmt: skip
    return times, recs, facts


def cycles(times, eta):
    """Up-crossing times and the amplitude (crest - trough) / 2 of each whole cycle."""
    up = np.flatnonzero((eta[:-1] < 0) & (eta[1:] >= 0))
    t_up = times[up] - eta[up] * (times[up + 1] - times[up]) / (eta[up + 1] - eta[up])
    amps = [
        0.5 * (eta[a : b + 1].max() - eta[a : b + 1].min())
        for a, b in zip(up[:-1], up[1:], strict=True)
    ]
    return t_up, np.array(amps)


def decay_per_period(values) -> float:
    """Decay per period [%] of a sequence of per-period values (log-linear fit)."""
    slope = np.polyfit(np.arange(len(values)), np.log(values), 1)[0]
    return 100.0 * (1.0 - math.exp(slope))


def study(name: str, dp: float, periods: float) -> dict:
    case = standing_wave_case(name, dp, periods)
    times, rec, facts = run_standing_wave(case)
    length = case.tank.length
    k = 2 * math.pi / length
    sigma = math.sqrt(9.81 * k * math.tanh(k * DEPTH))
    period_th = 2 * math.pi / sigma
    # The antinode record is -a sin(sigma t): flip it so that it starts upwards.
    t_up, amps = cycles(times, -rec["eta"][:, 0])
    energy = rec["kinetic_energy"] + rec["potential_energy"] + rec["elastic_energy"]
    e0 = 1000.0 * 9.81 * AMPLITUDE**2 * length / 4
    per = RECORDS_PER_PERIOD
    e_period = [float(np.mean(energy[i * per : (i + 1) * per])) for i in range(len(energy) // per)]
    const = facts["const"]
    nu = const.alpha * const.h * const.c0 / 8
    cg_t_over_l = float(sphjax.group_speed(period_th, DEPTH)) * period_th / length
    return {
        "variant": name,
        "dp": dp,
        "H/dp": round(2 * AMPLITUDE / dp, 2),
        "period/linear": round(float(np.mean(np.diff(t_up))) / period_th, 4),
        "amplitude/a per cycle": [round(float(a) / AMPLITUDE, 4) for a in amps],
        "amplitude decay per period %": round(decay_per_period(amps), 3),
        "initial kinetic energy/theory": round(float(rec["kinetic_energy"][0]) / e0, 4),
        "energy/theory per period": [round(e / e0, 4) for e in e_period],
        "energy decay per period %": round(decay_per_period(e_period), 3),
        "Lamb viscous amplitude decay per period %": round(
            100 * (1 - math.exp(-2 * nu * k**2 * period_th)), 3
        ),
        "cg T / L": round(cg_t_over_l, 4),
        "n": facts["n"],
        "steps": facts["steps"],
        "wall": facts["wall"],
    }


def main(argv: list[str]) -> int:
    names = argv[0].split(",")
    unknown = [n for n in names if n not in VARIANTS]
    if unknown:
        raise SystemExit(f"variant(s) {unknown}: must be among {', '.join(VARIANTS)}")
    dp = float(argv[1]) if len(argv) > 1 else 0.02
    periods = float(argv[2]) if len(argv) > 2 else 8.0
    for name in names:
        print(json.dumps(study(name, dp, periods)), flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
