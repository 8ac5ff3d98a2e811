"""The solitary wave: Goring's (1978) piston trajectory and the Boussinesq profile.

A solitary wave of height H in still-water depth d (Boussinesq 1872; Goring 1978, Tsunamis:
the propagation of long waves onto a shelf, W. M. Keck Lab. Rep. KH-R-38, Caltech, ch. 3):

    eta(x, t) = H sech^2(K (x - c t - x0)),   K = sqrt(3 H / (4 d^3)),   c = sqrt(g (d + H)).

A piston whose face moves with the depth-averaged velocity of the wave at the face,
dX/dt = c eta(X, t) / (d + eta(X, t)), generates it. With theta = K (c tau - X) that ODE
integrates to the implicit trajectory

    X(tau) = (H / (K d)) tanh(K (c tau - X(tau))),

(differentiate: X' = (H/d) sech^2 theta (c - X'), so X' = c eta / (d + eta)), of total stroke
S = 2 H / (K d) = sqrt(16 H d / 3) as tau goes from -inf to inf. The motion is cut where
|theta| reaches ``phase_limit`` (Goring's 3.8: tanh 3.8 = 0.999), which gives the duration
2 (phase_limit + H/d) / (K c), and shifted to start at rest at the paddle's rest position at
t = 0. All of it is in JAX: differentiable in H (and d).
"""

from __future__ import annotations

from typing import NamedTuple

import jax.numpy as jnp

from .._theory import GRAVITY, _xp
from .signal import Sampled

PHASE_LIMIT = 3.8  # Goring (1978): |K (c t - X)| at the start and the end of the motion


def solitary_wavenumber(height, depth):
    """K = sqrt(3 H / (4 d^3)) [1/m] of a solitary wave of height H [m] in depth d [m]."""
    return _xp(height, depth).sqrt(0.75 * height / depth**3)


def solitary_celerity(height, depth, g: float = GRAVITY):
    """Celerity c = sqrt(g (d + H)) [m/s] (Boussinesq's; height H [m], depth d [m])."""
    return _xp(height, depth).sqrt(g * (depth + height))


def goring_stroke(height, depth):
    """Goring's total piston stroke S = 2 H / (K d) = sqrt(16 H d / 3) [m]."""
    return _xp(height, depth).sqrt(16.0 * height * depth / 3.0)


def goring_duration(height, depth, phase_limit: float = PHASE_LIMIT, g: float = GRAVITY):
    """Duration [s] of Goring's motion cut at |theta| = phase_limit:
    2 (phase_limit + (H/d) tanh(phase_limit)) / (K c)."""
    xp = _xp(height, depth)
    k, c = solitary_wavenumber(height, depth), solitary_celerity(height, depth, g)
    return 2.0 * (phase_limit + height / depth * xp.tanh(phase_limit)) / (k * c)


def solitary_elevation(height, depth, x, t, x0, g: float = GRAVITY):
    """Boussinesq's solitary wave eta = H sech^2(K (x - c t - x0)) [m] at x [m] and t [s]
    (broadcast together); x0: the crest's position at t = 0 [m] (``SolitaryPaddle.x0`` for
    the wave Goring's piston makes). NumPy or JAX."""
    xp = _xp(height, depth, x, t, x0)
    k, c = solitary_wavenumber(height, depth), solitary_celerity(height, depth, g)
    return height / xp.cosh(k * (xp.asarray(x) - c * xp.asarray(t) - x0)) ** 2


def goring_displacement(
    height,
    depth,
    t,
    phase_limit: float = PHASE_LIMIT,
    g: float = GRAVITY,
    iterations: int = 12,
):
    """Goring's piston displacement from rest [m] at times t [s] (JAX, any shape).

    X solves X = A tanh(K (c tau - X)), A = H / (K d), tau = t - t_c, t_c = duration / 2
    (``goring_duration``); the displacement is X + A tanh(phase_limit), 0 at t = 0 and
    S tanh(phase_limit) at t = 2 t_c. Newton's method from X = A tanh(K c tau / (1 + H/d)):
    F(X) = X - A tanh(u), u = K (c tau - X), F' = 1 + (H/d) sech^2 u lies in [1, 1 + H/d],
    F is monotone, and ``iterations`` (unrolled, so differentiable) converge to round-off.
    Outside [0, duration] the formula goes on (the paddle's signal holds it at rest there).
    height H [m], depth d [m], g [m/s^2].
    """
    height, depth, t = jnp.asarray(height), jnp.asarray(depth), jnp.asarray(t)
    k, c = solitary_wavenumber(height, depth), solitary_celerity(height, depth, g)
    ratio = height / depth
    amp = ratio / k  # A = H / (K d)
    tau = t - 0.5 * goring_duration(height, depth, phase_limit, g)
    x = amp * jnp.tanh(k * c * tau / (1.0 + ratio))
    for _ in range(iterations):
        u = k * (c * tau - x)
        sech2 = 1.0 / jnp.cosh(u) ** 2
        x = x - (x - amp * jnp.tanh(u)) / (1.0 + ratio * sech2)
    return x + amp * jnp.tanh(phase_limit)


class SolitaryPaddle(NamedTuple):
    """Goring's piston motion for a solitary wave.

    signal: the displacement as a ``Sampled`` signal (at rest at 0 before t = 0, at
        ``excursion`` after ``duration``);
    stroke: Goring's total stroke S = 2 H / (K d) [m] (the motion's limit);
    excursion: the final displacement S tanh(phase_limit) [m] (the paddle's room);
    duration: of the motion [s];
    x0: the generated wave's crest position at t = 0 [m], for ``solitary_elevation``
        (the crest passes the paddle's mid-stroke, S tanh(phase_limit) / 2, at duration / 2).
    """

    signal: Sampled
    stroke: jnp.ndarray
    excursion: jnp.ndarray
    duration: jnp.ndarray
    x0: jnp.ndarray


def solitary_paddle(
    height,
    depth,
    n_samples: int = 401,
    phase_limit: float = PHASE_LIMIT,
    g: float = GRAVITY,
    dtype=None,
) -> SolitaryPaddle:
    """Goring's (1978) piston motion for a solitary wave of height H = ``height`` [m] in
    still-water depth d = ``depth`` [m], sampled at ``n_samples`` equally spaced times over
    its duration (``goring_displacement``) and interpolated by ``Sampled``'s C2 spline.

    The motion starts at rest at the paddle's rest position at t = 0, without a ramp (its
    velocity there, c H sech^2(phase_limit) / d, is 2e-3 of the crest's for Goring's 3.8;
    the spline's clamped ends set it to 0), and leaves the wave free once the paddle stops.
    Traceable: differentiable in H and d (the sample times move with the duration).
    dtype: of the signal's leaves (default JAX's float).
    """
    dtype = dtype or jnp.zeros(()).dtype
    height, depth = jnp.asarray(height, dtype), jnp.asarray(depth, dtype)
    duration = goring_duration(height, depth, phase_limit, g)
    times = duration * jnp.linspace(0.0, 1.0, int(n_samples), dtype=dtype)
    samples = goring_displacement(height, depth, times, phase_limit, g)
    stroke = goring_stroke(height, depth)
    excursion = stroke * jnp.tanh(phase_limit)
    c = solitary_celerity(height, depth, g)
    x0 = 0.5 * excursion - 0.5 * c * duration
    return SolitaryPaddle(Sampled(times, samples), stroke, excursion, duration, x0)


__all__ = [
    "PHASE_LIMIT",
    "SolitaryPaddle",
    "goring_displacement",
    "goring_duration",
    "goring_stroke",
    "solitary_celerity",
    "solitary_elevation",
    "solitary_paddle",
    "solitary_wavenumber",
]
