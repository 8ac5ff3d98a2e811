"""Quadratic kernel (Johnson, Stryk & Beissel 1996) in 2-D, support 2h: "quadratic".

W = (2 / (pi h^2)) (3/16 q^2 - 3/4 q + 3/4) = (3 / (8 pi h^2)) (2 - q)^2 for q = r/h <= 2.
W and dW/dr vanish at q = 2, so pairs switch on and off smoothly. Unlike the other kernels,
dW/dr does not vanish at r = 0 (W has a cusp there: Johnson et al. chose a kernel whose slope
grows all the way in, so that a pair's repulsion keeps growing as it closes), so
(dW/dr)/r ~ -3 / (2 pi h^3 r) grows without bound as r -> 0. The cusp also makes its lattice
sums less accurate than the others' (1.8e-3 off 1 at spacing h/4).
"""

from __future__ import annotations

import math

import jax.numpy as jnp

from ._base import Kernel, register_kernel

# Below q = Q_MIN the 1/q of (dW/dr)/r is held at 1/Q_MIN, so that coincident particles get a
# finite factor (and finite derivatives under JAX) instead of inf * 0 = NaN. The factor
# multiplies r_ab, so the gradient it gives, |grad W| < 3 / (2 pi h^3) * q / Q_MIN, still
# goes to 0 at r = 0, as the symmetric pair force must; above Q_MIN it is exact.
Q_MIN = 1e-6


def _quadratic_w(r, h):
    q = r / h
    t = jnp.clip(2.0 - q, 0.0, None)
    return 3.0 / (8.0 * math.pi * h**2) * t**2


def _quadratic_f(r, h):
    # dW/dq = -(3 / (4 pi h^2)) (2 - q), so (dW/dr)/r = -(3 / (4 pi h^4)) (2 - q) / q.
    q = r / h
    t = jnp.clip(2.0 - q, 0.0, None)
    return -3.0 / (4.0 * math.pi * h**4) * t / jnp.maximum(q, Q_MIN)


QUADRATIC = register_kernel(Kernel("quadratic", _quadratic_w, _quadratic_f))
