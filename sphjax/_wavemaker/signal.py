"""Paddle signals: the prescribed displacement of a paddle in time, as differentiable PyTrees.

A signal has ``kinematics(t) -> (x, v, a)``: displacement [m], velocity [m/s] and
acceleration [m/s^2] at time t [s], and ``accumulate(t, x, v, a)``, which adds its own to
running totals (how ``Sum`` chains its parts, so that a sum adds its terms in the same
order as a single loop over them would: the regular wave's results stay bitwise the same).

- ``Harmonics``: R(t) sum_k a_k sin(omega_k t + phi_k) with a smooth start-up ramp R = r^p,
  in closed form; the amplitudes, frequencies and phases are array leaves (one signal holds
  many components), the ramp duration is a leaf too.
- ``Sampled``: a displacement record on a time grid, interpolated by the C2 cubic spline that
  starts and ends at rest (velocity and acceleration continuous across every knot),
  differentiable with respect to the samples.
- ``Sum``: a sum of signals (e.g. Madsen's second-order term, whose ramp is squared).

Signals are PyTrees of dynamic leaves: vmapping over a leaf (say, the amplitudes of a batch)
or differentiating with respect to it does not recompile.
"""

from __future__ import annotations

import dataclasses
import math
from functools import partial

import jax
import jax.numpy as jnp
import numpy as np
from jax.lax.linalg import tridiagonal_solve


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


class _Signal:
    """What every signal offers on top of its ``accumulate``."""

    def kinematics(self, t):
        """(displacement [m], velocity [m/s], acceleration [m/s^2]) at time t [s]."""
        return self.accumulate(t, 0.0, 0.0, 0.0)

    def displacement(self, t):
        """Displacement [m] at time t [s]."""
        return self.kinematics(t)[0]

    def velocity(self, t):
        """Velocity [m/s] at time t [s]."""
        return self.kinematics(t)[1]

    def acceleration(self, t):
        """Acceleration [m/s^2] at time t [s]."""
        return self.kinematics(t)[2]


@partial(
    jax.tree_util.register_dataclass,
    data_fields=["amplitude", "frequency", "phase", "ramp_time"],
    meta_fields=["ramp_power"],
)
@dataclasses.dataclass(frozen=True)
class Harmonics(_Signal):
    """x(t) = R(t) sum_k a_k sin(omega_k t + phi_k), R = r^p, r the start-up ramp.

    amplitude: a_k, shape (..., K) [m]; frequency: angular frequencies omega_k, (..., K)
    [rad/s]; phase: phi_k, (..., K) [rad]; ramp_time: duration T_r of the ramp
    r = (1 - cos(pi t / T_r)) / 2 (1 after it; 0 means no ramp), shape (...) [s];
    ramp_power: p, 1 or 2 (static). Leading axes are batch axes.
    """

    amplitude: jnp.ndarray
    frequency: jnp.ndarray
    phase: jnp.ndarray
    ramp_time: jnp.ndarray
    ramp_power: int = 1

    @classmethod
    def create(cls, amplitude, frequency, phase=0.0, ramp_time=0.0, ramp_power=1, dtype=None):
        """Components from scalars or sequences (broadcast to one shape (K,)), cast to
        ``dtype`` (default JAX's float)."""
        dtype = dtype or jnp.zeros(()).dtype
        a, w, p = np.broadcast_arrays(*(np.atleast_1d(v) for v in (amplitude, frequency, phase)))
        leaves = (jnp.asarray(v, dtype) for v in (a, w, p))
        return cls(*leaves, jnp.asarray(ramp_time, dtype), ramp_power)

    def __post_init__(self):
        if self.ramp_power not in (1, 2):
            raise ValueError(f"Harmonics.ramp_power = {self.ramp_power!r}: must be 1 or 2")

    def accumulate(self, t, x, v, a):
        big_r, dr, ddr = (
            jnp.expand_dims(q, -1) for q in _ramp_power(*_ramp(t, self.ramp_time), self.ramp_power)
        )
        amp, w = self.amplitude, self.frequency
        arg = w * t + self.phase
        sin, cos = jnp.sin(arg), jnp.cos(arg)
        # Term by term as the regular wave's single-component loop adds them (bitwise equal).
        x = x + jnp.sum(big_r * amp * sin, -1)
        v = v + jnp.sum(big_r * amp * w * cos, -1) + jnp.sum(dr * amp * sin, -1)
        a = a + jnp.sum(amp * ((ddr - big_r * w**2) * sin + 2.0 * dr * w * cos), -1)
        return x, v, a

    def max_excursion(self):
        """Bound on |x| [m]: sum_k |a_k| (the ramp never exceeds 1)."""
        return jnp.sum(jnp.abs(self.amplitude), -1)

    def max_speed(self):
        """Bound on |v| [m/s] once the ramp is over: sum_k |a_k omega_k| (the ramp's own rate
        is left out, as the regular wave's sizing always has)."""
        return jnp.sum(jnp.abs(self.amplitude * self.frequency), -1)

    def min_period(self):
        """Shortest period 2 pi / max omega_k [s] (inf for a signal of no frequency)."""
        top = jnp.max(jnp.abs(self.frequency), -1)
        return jnp.where(top > 0, 2.0 * math.pi / jnp.where(top > 0, top, 1.0), jnp.inf)


@partial(jax.tree_util.register_dataclass, data_fields=["parts"], meta_fields=[])
@dataclasses.dataclass(frozen=True)
class Sum(_Signal):
    """The sum of signals ``parts`` (a tuple); each adds its terms in turn."""

    parts: tuple

    def accumulate(self, t, x, v, a):
        for part in self.parts:
            x, v, a = part.accumulate(t, x, v, a)
        return x, v, a

    def max_excursion(self):
        return sum(p.max_excursion() for p in self.parts)

    def max_speed(self):
        return sum(p.max_speed() for p in self.parts)

    def min_period(self):
        return jnp.min(jnp.stack([jnp.asarray(p.min_period()) for p in self.parts]), 0)


def _spline_moments(times, values):
    """Second derivatives M_i [m/s^2] at the knots of the cubic spline through (times,
    values) with zero slope at both ends (a paddle that starts and ends at rest)."""
    h = jnp.diff(times)
    slope = jnp.diff(values) / h
    zero = jnp.zeros_like(h[:1])
    # Row i: h_{i-1} M_{i-1} + 2 (h_{i-1} + h_i) M_i + h_i M_{i+1} = 6 (s_i - s_{i-1}), with
    # h_{-1} = h_n = 0 and s_{-1} = s_n = 0 (the clamped ends).
    h_lo, h_hi = jnp.concatenate([zero, h]), jnp.concatenate([h, zero])
    s_lo, s_hi = jnp.concatenate([zero, slope]), jnp.concatenate([slope, zero])
    rhs = 6.0 * (s_hi - s_lo)
    return tridiagonal_solve(h_lo, 2.0 * (h_lo + h_hi), h_hi, rhs[:, None])[:, 0]


@partial(jax.tree_util.register_dataclass, data_fields=["times", "samples"], meta_fields=[])
@dataclasses.dataclass(frozen=True)
class Sampled(_Signal):
    """A displacement record interpolated by a C2 cubic spline.

    times: increasing sample times t_i, shape (M,), M >= 2 [s]; samples: the displacements
    x_i there, (M,) [m].
    The spline passes through every sample, has continuous velocity and acceleration, and
    zero velocity at t_0 and t_{M-1}; before t_0 and after t_{M-1} the paddle rests at the
    end values (so, like the ramped harmonic signal, it starts from rest, its acceleration
    jumping at t_0 only). Differentiable with respect to the samples (and the times). The
    knots' second derivatives are solved for (a tridiagonal system, O(M)) at each evaluation,
    so that derivatives with respect to the samples go through them.
    """

    times: jnp.ndarray
    samples: jnp.ndarray

    @classmethod
    def create(cls, times, samples, dtype=None):
        """From sequences, checked on the host (increasing times, equal lengths >= 2)."""
        dtype = dtype or jnp.zeros(()).dtype
        t, x = np.asarray(times, float), np.asarray(samples, float)
        if t.ndim != 1 or t.shape != x.shape or t.size < 2:
            raise ValueError(
                f"Sampled: times {t.shape} and samples {x.shape} must be two 1-d arrays "
                "of one length >= 2"
            )
        if not np.all(np.diff(t) > 0):
            raise ValueError("Sampled.times: must be strictly increasing [s]")
        return cls(jnp.asarray(t, dtype), jnp.asarray(x, dtype))

    def accumulate(self, t, x, v, a):
        tk, yk = self.times, self.samples
        m = _spline_moments(tk, yk)
        n = tk.shape[-1]
        i = jnp.clip(jnp.searchsorted(tk, t, side="right") - 1, 0, n - 2)
        t0, t1, y0, y1, m0, m1 = tk[i], tk[i + 1], yk[i], yk[i + 1], m[i], m[i + 1]
        h = t1 - t0
        inside = (t >= tk[0]) & (t <= tk[-1])
        tc = jnp.clip(t, tk[0], tk[-1])  # outside: the end value, at rest
        p, q = t1 - tc, tc - t0
        c0, c1 = y0 / h - m0 * h / 6.0, y1 / h - m1 * h / 6.0
        xs = (m0 * p**3 + m1 * q**3) / (6.0 * h) + c0 * p + c1 * q
        vs = (m1 * q**2 - m0 * p**2) / (2.0 * h) + c1 - c0
        acc = (m0 * p + m1 * q) / h
        return x + xs, v + jnp.where(inside, vs, 0.0), a + jnp.where(inside, acc, 0.0)

    def _dense(self, per_interval: int = 16):
        """(x, v) on a fine grid of the record (host NumPy), for the sizing bounds."""
        tk = np.asarray(self.times, float)
        frac = np.linspace(0.0, 1.0, per_interval, endpoint=False)
        grid = np.append((tk[:-1, None] + np.diff(tk)[:, None] * frac).ravel(), tk[-1])
        x, v, _ = jax.vmap(self.kinematics)(jnp.asarray(grid, self.times.dtype))
        return np.asarray(x), np.asarray(v)

    def max_excursion(self):
        """Largest |x| [m] of the spline (on a fine grid: it may overshoot the samples)."""
        return float(np.max(np.abs(self._dense()[0])))

    def max_speed(self):
        """Largest |v| [m/s] of the spline (on a fine grid)."""
        return float(np.max(np.abs(self._dense()[1])))

    def min_period(self):
        """The shortest period the samples resolve: twice the smallest spacing [s]."""
        return float(2.0 * np.min(np.diff(np.asarray(self.times, float))))
