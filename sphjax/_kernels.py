"""SPH smoothing kernels in 2-D (support radius 2h).

Each kernel provides ``w(r, h)`` [1/m^2] and ``grad_factor(r, h)`` = (dW/dr) / r [1/m^4], so that
grad_a W_ab = r_ab * grad_factor(|r_ab|, h). Writing the gradient this way avoids the 0/0 at
r = 0 and keeps pair terms smooth (and differentiable) where W and dW/dr vanish at q = 2.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import NamedTuple

import jax.numpy as jnp


class Kernel(NamedTuple):
    """A 2-D smoothing kernel: ``w(r, h)`` and ``grad_factor(r, h)`` with support ``2 h``."""

    name: str
    w: Callable
    grad_factor: Callable
    support: float = 2.0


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


WENDLAND = Kernel("wendland", _wendland_w, _wendland_f)
WENDLAND_C4 = Kernel("wendland_c4", _wendland_c4_w, _wendland_c4_f)
CUBIC = Kernel("cubic", _cubic_w, _cubic_f)
KERNELS: dict[str, Kernel] = {k.name: k for k in (WENDLAND, WENDLAND_C4, CUBIC)}


def get_kernel(name: str) -> Kernel:
    """The kernel called ``name`` (one of ``KERNELS``)."""
    try:
        return KERNELS[name]
    except KeyError:
        raise ValueError(
            f"kernel = {name!r}: must be one of {', '.join(map(repr, KERNELS))}"
        ) from None


def wendland_1d(x, h):
    """1-D Wendland C2 kernel [1/m], support 2h, integral 1: used by free-surface gauges."""
    q = jnp.abs(x) / h
    t = jnp.clip(1.0 - 0.5 * q, 0.0, None)
    return 0.625 / h * t**3 * (1.5 * q + 1.0)
