"""Wendland kernels (Wendland 1995) in 2-D, support 2h: C2 ("wendland") and C4
("wendland_c4"); and the 1-D C2 kernel of the free-surface gauges."""

from __future__ import annotations

import math

import jax.numpy as jnp

from ._base import Kernel, register_kernel


def _wendland_w(r, h):
    q = r / h
    a = 7.0 / (4.0 * math.pi * h**2)
    t = jnp.clip(1.0 - 0.5 * q, 0.0, None)
    return a * t**4 * (2.0 * q + 1.0)


def _wendland_f(r, h):
    # dW/dq = -5 a q (1 - q/2)^3, so (dW/dr)/r = -5 a (1 - q/2)^3 / h^2.
    q = r / h
    a = 7.0 / (4.0 * math.pi * h**2)
    t = jnp.clip(1.0 - 0.5 * q, 0.0, None)
    return -5.0 * a * t**3 / h**2


def _wendland_c4_w(r, h):
    q = r / h
    a = 9.0 / (4.0 * math.pi * h**2)
    t = jnp.clip(1.0 - 0.5 * q, 0.0, None)
    return a * t**6 * ((35.0 / 12.0) * q**2 + 3.0 * q + 1.0)


def _wendland_c4_f(r, h):
    # dW/dq = -(14/3) a q (1 - q/2)^5 (1 + 5q/2),
    # so (dW/dr)/r = -(14/3) a (1 - q/2)^5 (1 + 5q/2) / h^2.
    q = r / h
    a = 9.0 / (4.0 * math.pi * h**2)
    t = jnp.clip(1.0 - 0.5 * q, 0.0, None)
    return -(14.0 / 3.0) * a * t**5 * (1.0 + 2.5 * q) / h**2


WENDLAND = register_kernel(Kernel("wendland", _wendland_w, _wendland_f))
WENDLAND_C4 = register_kernel(Kernel("wendland_c4", _wendland_c4_w, _wendland_c4_f))


def wendland_1d(x, h):
    """1-D Wendland C2 kernel [1/m], support 2h, integral 1: used by free-surface gauges.

    x: signed distance [m]; h: smoothing length [m].
    """
    q = jnp.abs(x) / h
    t = jnp.clip(1.0 - 0.5 * q, 0.0, None)
    return 0.625 / h * t**3 * (1.5 * q + 1.0)
