"""Cubic B-spline kernel (Monaghan & Lattanzio 1985) in 2-D, support 2h: "cubic"."""

from __future__ import annotations

import math

import jax.numpy as jnp

from ._base import Kernel, register_kernel


def _cubic_w(r, h):
    q = r / h
    a = 10.0 / (7.0 * math.pi * h**2)
    inner = 1.0 - 1.5 * q**2 + 0.75 * q**3
    outer = 0.25 * jnp.clip(2.0 - q, 0.0, None) ** 3
    return a * jnp.where(q < 1.0, inner, outer)


def _cubic_f(r, h):
    q = r / h
    a = 10.0 / (7.0 * math.pi * h**2)
    inner = -3.0 + 2.25 * q
    safe_q = jnp.where(q < 1.0, 1.0, q)
    outer = -0.75 * jnp.clip(2.0 - safe_q, 0.0, None) ** 2 / safe_q
    return a * jnp.where(q < 1.0, inner, outer) / h**2


CUBIC = register_kernel(Kernel("cubic", _cubic_w, _cubic_f))
