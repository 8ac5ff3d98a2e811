"""Piston wavemaker motion: the dynamic parameters and the prescribed paddle kinematics.

The motion law has a static part (``PaddleLaw``: first order, or Madsen's (1971) second-order
correction, which needs the depth) and dynamic parameters (``WavemakerParams``: stroke,
period, phase, ramp), the PyTree leaves users vmap over or differentiate.
"""

from __future__ import annotations

import dataclasses
import math
from typing import NamedTuple

import jax.numpy as jnp


class WavemakerParams(NamedTuple):
    """Dynamic wavemaker parameters: PyTree leaves users vmap over or differentiate.

    stroke: full paddle stroke S0 [m] (0 for a still tank).
    period: wave period T [s].
    phase: phase theta [rad] of x_p = x0 + S0/2 sin(sigma t + theta).
    ramp_periods: length of the smooth start-up ramp, in wave periods [-].
    """

    stroke: jnp.ndarray
    period: jnp.ndarray
    phase: jnp.ndarray
    ramp_periods: jnp.ndarray

    @classmethod
    def create(cls, stroke, period, phase=0.0, ramp_periods=2.0, dtype=None):
        """Build parameters from scalars (cast to ``dtype``, default JAX's float)."""
        dtype = dtype or jnp.zeros(()).dtype
        return cls(*(jnp.asarray(v, dtype) for v in (stroke, period, phase, ramp_periods)))


@dataclasses.dataclass(frozen=True)
class PaddleLaw:
    """The static part of the paddle's motion law (hashable).

    order: 1, x_p = r (S0/2) sin(sigma t + theta) (thesis eq. 4-4, 4-5); or 2, Madsen's (1971)
        second-order correction added, r^2 e2 sin(2 sigma t + 2 theta), which cancels the free
        second harmonic a first-order motion also makes (``sphjax.madsen_second_order``; e2
        follows from the dynamic stroke and period, so it is differentiated with them).
    depth: still-water depth d [m] (order 2 only).
    gravity: g [m/s^2] (order 2 only).
    """

    order: int = 1
    depth: float | None = None
    gravity: float = 9.81

    def __post_init__(self):
        if self.order not in (1, 2):
            raise ValueError(f"PaddleLaw.order = {self.order!r}: must be 1 or 2")
        if self.order == 2 and not (self.depth is not None and self.depth > 0):
            raise ValueError(f"PaddleLaw.depth = {self.depth!r}: order 2 needs a depth > 0 [m]")

    def components(self, params: WavemakerParams):
        """(amplitude [m], harmonic n, ramp power p) of each term r^p A sin(n (sigma t + theta))."""
        terms = [(0.5 * params.stroke, 1, 1)]
        if self.order == 2:
            from ._theory import madsen_second_order

            e2 = madsen_second_order(
                params.stroke, params.period, self.depth, self.gravity, iterations=8
            )
            terms.append((e2, 2, 2))
        return terms


FIRST_ORDER = PaddleLaw()


def _ramp(t, ramp_time):
    """Smooth ramp 0 -> 1 over ``ramp_time`` [s], r = (1 - cos(pi t / T_r)) / 2, and dr/dt,
    d2r/dt2."""
    safe = jnp.maximum(ramp_time, 1e-12)
    inside = t < ramp_time
    arg = jnp.pi * jnp.clip(t / safe, 0.0, 1.0)
    r = jnp.where(inside, 0.5 * (1.0 - jnp.cos(arg)), 1.0)
    dr = jnp.where(inside, 0.5 * jnp.pi / safe * jnp.sin(arg), 0.0)
    ddr = jnp.where(inside, 0.5 * (jnp.pi / safe) ** 2 * jnp.cos(arg), 0.0)
    return r, dr, ddr


def _ramp_power(r, dr, ddr, p: int):
    """R = r^p and its first two time derivatives (p = 1 or 2)."""
    if p == 1:
        return r, dr, ddr
    return r * r, 2.0 * r * dr, 2.0 * (dr * dr + r * ddr)


def _kinematics(params: WavemakerParams, t, law: PaddleLaw):
    """Paddle displacement [m], velocity [m/s] and acceleration [m/s^2] at time t [s]."""
    sigma = 2.0 * math.pi / params.period
    ramp = _ramp(t, params.ramp_periods * params.period)
    phase = sigma * t + params.phase
    x = v = a = 0.0
    for amp, n, p in law.components(params):
        big_r, dr, ddr = _ramp_power(*ramp, p)
        sin, cos = jnp.sin(n * phase), jnp.cos(n * phase)
        w = n * sigma
        x = x + big_r * amp * sin
        v = v + big_r * amp * w * cos + dr * amp * sin  # first order: the thesis's rounding
        a = a + amp * ((ddr - big_r * w**2) * sin + 2.0 * dr * w * cos)
    return x, v, a


def paddle_motion(params: WavemakerParams, t, law: PaddleLaw = FIRST_ORDER):
    """Paddle displacement x_p - x0 [m] and velocity v_p [m/s] at time t [s].

    x_p = x0 + r(t) (S0/2) sin(sigma t + theta), with the start-up ramp r(t) over
    ``ramp_periods`` periods (thesis eq. 4-4, 4-5); the velocity includes dr/dt. With
    ``law = PaddleLaw(order=2, depth=d)`` Madsen's term r(t)^2 e2 sin(2 sigma t + 2 theta) is
    added (``PaddleLaw``).
    """
    x, v, _ = _kinematics(params, t, law)
    return x, v


def paddle_acceleration(params: WavemakerParams, t, law: PaddleLaw = FIRST_ORDER):
    """Paddle acceleration d2x_p/dt2 [m/s^2] at time t [s], the ramp's terms included."""
    return _kinematics(params, t, law)[2]
