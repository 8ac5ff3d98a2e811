"""How fast does the SPH damp a wave with no paddle? A linear standing wave in a closed tank.

    python experiments/validation/intermediate/standing_wave.py VARIANT[,...] [DP] [PERIODS]
        [--wavelengths N] [--amplitude A] [--depth D] [--still]

The regular-wave height deficit grows along the flume (README § "The energy flux falls").
This study takes the paddle and the wave's travel out of it. A closed tank a whole number of
wavelengths long (``--wavelengths``, default 1: L = 0.888 m, the first full-mode case's
T = 0.8 s in d = 0.2 m, kd = 1.42) holds the linear standing wave
eta = a cos(kx) sin(sigma t) between its two walls (``--amplitude`` a, default 0.02 m, so
the height at the antinodes is the case's H = 0.04 m). It starts at sigma t = 0: a flat
surface, hydrostatic density, and the linear-theory velocity field

    u = -a sigma cosh k(z + d) / sinh kd sin kx,    w = a sigma sinh k(z + d) / sinh kd cos kx,

so that its energy, rho g a^2 (tank length) / 4 per metre width, is all kinetic. The tank is
small, so the case's finest spacing (H/dp = 8 at DP = 0.005 m) costs minutes, not hours.
A longer tank halves the walls' share of the damping per wavelength; a smaller amplitude
shows what is nonlinear; a deeper tank (``--depth``, same wavelength, so same k and nearly
the same period) takes the bed's share away: the orbital velocity at the bed falls as
1 / cosh kd. The speed of sound is held at the d = 0.2 m case's, c0 = 10 sqrt(g 0.2 m)
(times the variant's own coefficient over 10), so that only the depth changes.

It prints one JSON line per VARIANT (the ``[solver]``/``[tank]`` overrides of
``wave_damping_study.py``, plus "inviscid": no artificial viscosity and no density diffusion,
and "c4_h2.0" (Wendland C4 at h = 2 dp), "c4_h2.0_c7" (and c0 = 7 sqrt(g d))):

- the period of the antinode elevation over linear theory's for the tank's k (from its
  up-crossings);
- its amplitude per cycle over a, and the amplitude decay per period [%] fitted to them;
- the mechanical energy (kinetic + potential + elastic) per period over the theory's initial
  energy, and its decay per period [%]; with ``--still``, also the same tank at rest, whose
  lattice settles (its energy falls by about 0.06 J/m over the first three periods at
  dp = 0.01 m, 7 % of the wave's), and the wave's energy with the still tank's subtracted;
- the temporal decay that the flume's measured spatial decay means, for comparison: a
  progressive wave losing D % of its height per wavelength decays by D cg T / L % per period
  at a fixed phase (cg T / L = 0.67 here);
- Lamb's viscous decay for the artificial viscosity's equivalent kinematic viscosity
  nu = alpha h c0 / 8 (2-D, Monaghan 2005): 2 nu k^2 T per period in amplitude, bulk only.

It is a study, not a check. The lines measured on this project's 2-core CPU are in
``standing_wave.jsonl`` next to this script; the README next to it sums them up.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import sys

import numpy as np
from wave_damping_study import VARIANTS as DAMPING_VARIANTS

import sphjax
from sphjax import prepare, simulate

PERIOD, DEPTH, ALPHA = 0.8, 0.2, 0.003
VARIANTS = {
    **DAMPING_VARIANTS,
    "inviscid": {"solver.artificial_viscosity": 0.0, "solver.density_diffusion": 0.0},
    "c4_h2.0": {"solver.kernel": "wendland_c4", "solver.h_factor": 2.0},
    "c4_h2.0_c7": {"solver.kernel": "wendland_c4", "solver.h_factor": 2.0,
                   "solver.sound_speed_coefficient": 7.0},
}  # fmt: skip
RECORDS_PER_PERIOD = 40


@dataclasses.dataclass(frozen=True)
class StandingWave:
    """dp: particle spacing [m]; periods: run length [T]; wavelengths: tank length in
    wavelengths (whole, so that both walls are antinodes); amplitude: a [m]; depth: still
    water depth d [m] (the wavelength stays case 1's at d = 0.2 m)."""

    dp: float
    periods: float = 8.0
    wavelengths: int = 1
    amplitude: float = 0.02
    depth: float = DEPTH

    @property
    def length(self) -> float:
        """Tank length, rounded to whole particle spacings (the lattice fills the tank) [m]."""
        one = float(sphjax.wavelength(PERIOD, DEPTH))
        return round(self.wavelengths * one / self.dp) * self.dp

    @property
    def k(self) -> float:
        return 2 * math.pi * self.wavelengths / self.length

    @property
    def sigma(self) -> float:
        return math.sqrt(9.81 * self.k * math.tanh(self.k * self.depth))


def standing_wave_case(name: str, wave: StandingWave):
    length = wave.length
    antinode = 0.5 * length / wave.wavelengths  # the first interior antinode
    case = sphjax.Case.from_dict(
        {
            "tank": {"length": length, "depth": wave.depth, "dp": wave.dp},
            "gauges": {"x": [antinode, 0.5 * antinode]},  # antinode, node
            "run": {"t_end": wave.periods * PERIOD, "output_dt": PERIOD / RECORDS_PER_PERIOD,
                    "progress": False, "snapshot_dt": None},
            "solver": {"artificial_viscosity": ALPHA},
        }
    )  # fmt: skip
    case = case.with_overrides(VARIANTS[name])
    if wave.depth == DEPTH:
        return case
    # c0 = coefficient sqrt(g d): hold c0 at the d = 0.2 m value, so only the depth changes.
    held = case.solver.sound_speed_coefficient * math.sqrt(DEPTH / wave.depth)
    return case.with_overrides({"solver.sound_speed_coefficient": held})


def initial_velocity(position, wave: StandingWave):
    """The linear standing wave's velocity at sigma t = 0 [m/s], (N, 2)."""
    k = wave.k
    x, z = position[:, 0], position[:, 1]
    d = wave.depth
    scale = wave.amplitude * wave.sigma / math.sinh(k * d)
    u = -scale * np.cosh(k * (z + d)) * np.sin(k * x)
    w = scale * np.sinh(k * (z + d)) * np.cos(k * x)
    return np.stack([u, w], axis=1)


def run_standing_wave(case, wave: StandingWave):
    """(times [s], records, facts) of the standing wave: the engine's own run, from the
    initial velocity field instead of rest."""
    setup = prepare(case)
    fluid = setup.layout.position[: setup.layout.n_fluid]
    result = simulate(setup, initial_velocity=initial_velocity(fluid, wave))
    facts = result.facts
    if not facts["complete"]:
        raise RuntimeError(f"{case.name}: {facts['status_reason']}")
    summary = {"n": facts["n_particles"], "steps": facts["n_steps"],
               "wall": round(facts["wall_time_s"]), "const": setup.const}  # fmt: skip
    return result.times, result.records, summary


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


def energy_per_period(rec) -> list[float]:
    """Mean mechanical energy (kinetic + potential + elastic) of each period [J/m]."""
    energy = rec["kinetic_energy"] + rec["potential_energy"] + rec["elastic_energy"]
    per = RECORDS_PER_PERIOD
    return [float(np.mean(energy[i * per : (i + 1) * per])) for i in range(len(energy) // per)]


def study(name: str, wave: StandingWave, still: bool = False) -> dict:
    case = standing_wave_case(name, wave)
    times, rec, facts = run_standing_wave(case, wave)
    a, length, period_th = wave.amplitude, wave.length, 2 * math.pi / wave.sigma
    # The antinode record is cos(k x_g) a sin(sigma t) = -a sin(sigma t) at the first interior
    # antinode: flip it so that it starts upwards.
    t_up, amps = cycles(times, -rec["eta"][:, 0])
    e0 = 1000.0 * 9.81 * a**2 * length / 4
    e_period = energy_per_period(rec)
    extra = {}
    if still:  # the same tank at rest: its lattice settles, and its energy drifts with it
        rest = dataclasses.replace(wave, amplitude=0.0)
        e_still = energy_per_period(run_standing_wave(case, rest)[1])
        wave_energy = [e - r for e, r in zip(e_period, e_still, strict=True)]
        extra = {
            "still-tank energy per period [J/m]": [round(e, 5) for e in e_still],
            "energy - still tank, over theory, per period": [round(e / e0, 4) for e in wave_energy],
            "energy - still tank decay per period %": round(decay_per_period(wave_energy), 3),
        }
    const = facts["const"]
    nu = const.alpha * const.h * const.c0 / 8
    return {
        "variant": name,
        "dp": wave.dp,
        "wavelengths": wave.wavelengths,
        "a": a,
        "H/dp": round(2 * a / wave.dp, 2),
        "depth": wave.depth,
        "kd": round(wave.k * wave.depth, 3),
        "period/linear": round(float(np.mean(np.diff(t_up))) / period_th, 4),
        "amplitude/a per cycle": [round(float(v) / a, 4) for v in amps],
        "amplitude decay per period %": round(decay_per_period(amps), 3),
        "initial kinetic energy/theory": round(float(rec["kinetic_energy"][0]) / e0, 4),
        "energy/theory per period": [round(e / e0, 4) for e in e_period],
        "energy decay per period %": round(decay_per_period(e_period), 3),
        "energy change per period [J/m]": round(float(np.polyfit(np.arange(len(e_period)),
                                                                 e_period, 1)[0]), 6),
        "initial energy theory [J/m]": round(e0, 6),
        **extra,
        "Lamb viscous amplitude decay per period %": round(
            100 * (1 - math.exp(-2 * nu * wave.k**2 * period_th)), 3
        ),
        "cg T / L": round(float(sphjax.group_speed(period_th, wave.depth)) * period_th * wave.k
                          / (2 * math.pi), 4),
        "n": facts["n"],
        "steps": facts["steps"],
        "wall": facts["wall"],
    }  # fmt: skip


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("variants", help="VARIANT[,VARIANT...]")
    parser.add_argument("dp", nargs="?", type=float, default=0.02, help="spacing [m]")
    parser.add_argument("periods", nargs="?", type=float, default=8.0, help="run length [T]")
    parser.add_argument("--wavelengths", type=int, default=1, help="tank length [L]")
    parser.add_argument("--amplitude", type=float, default=0.02, help="a [m]")
    parser.add_argument("--depth", type=float, default=DEPTH, help="still-water depth d [m]")
    parser.add_argument(
        "--still", action="store_true", help="also run the tank at rest, and subtract its energy"
    )
    args = parser.parse_args(argv)
    names = args.variants.split(",")
    unknown = [n for n in names if n not in VARIANTS]
    if unknown:
        raise SystemExit(f"variant(s) {unknown}: must be among {', '.join(VARIANTS)}")
    wave = StandingWave(args.dp, args.periods, args.wavelengths, args.amplitude, args.depth)
    for name in names:
        print(json.dumps(study(name, wave, args.still)), flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
