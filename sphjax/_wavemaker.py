"""Piston wavemaker motion: the dynamic parameters and the prescribed paddle kinematics."""

from __future__ import annotations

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


def paddle_motion(params: WavemakerParams, t):
    """Paddle displacement x_p - x0 [m] and velocity v_p [m/s] at time t [s].

    x_p = x0 + r(t) (S0/2) sin(sigma t + theta), with the start-up ramp r(t) over
    ``ramp_periods`` periods (thesis eq. 4-4, 4-5); the velocity includes dr/dt.
    """
    sigma = 2.0 * math.pi / params.period
    r, dr, _ = _ramp(t, params.ramp_periods * params.period)
    amp = 0.5 * params.stroke
    phase = sigma * t + params.phase
    x = r * amp * jnp.sin(phase)
    v = r * amp * sigma * jnp.cos(phase) + dr * amp * jnp.sin(phase)
    return x, v


def paddle_acceleration(params: WavemakerParams, t):
    """Paddle acceleration d2x_p/dt2 [m/s^2] at time t [s], the ramp's terms included."""
    sigma = 2.0 * math.pi / params.period
    r, dr, ddr = _ramp(t, params.ramp_periods * params.period)
    amp = 0.5 * params.stroke
    phase = sigma * t + params.phase
    sin, cos = jnp.sin(phase), jnp.cos(phase)
    return amp * ((ddr - r * sigma**2) * sin + 2.0 * dr * sigma * cos)
