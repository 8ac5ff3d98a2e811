"""Gaussian kernel (Monaghan 1992; Liu & Liu 2003) in 2-D, truncated at 3h: "gaussian".

W = alpha exp(-q^2) for q = r/h < 3 and 0 beyond, alpha = 1 / (pi h^2 (1 - exp(-9))).
The untruncated Gaussian has alpha = 1 / (pi h^2); the disc q < 3 holds 1 - exp(-9) of its
integral (exp(-9) = 1.2e-4 lies beyond), so alpha is renormalised by that factor and the
truncated kernel integrates to 1 exactly. W is not shifted to vanish at the cut-off: it and
dW/dr jump there by exp(-9) = 1.2e-4 of W(0) and 6 exp(-9) = 7.4e-4 of 1/h W(0), so a pair
entering the support switches on with that small step (the other kernels switch on smoothly).
The support 3h reaches 3 h_factor dp, so walls need more layers than for the 2h kernels:
Adami walls need ceil(3 h_factor - 0.5) of at most 4 layers, so h_factor <= 1.5 with them;
h = 1.3 dp (support 3.9 dp) keeps a still tank with two-layer dynamic walls hydrostatic.
"""

from __future__ import annotations

import math

import jax.numpy as jnp

from ._base import Kernel, register_kernel

SUPPORT = 3.0
_NORM = 1.0 / (math.pi * -math.expm1(-(SUPPORT**2)))  # 1 / (pi (1 - exp(-9)))


def _gaussian_w(r, h):
    q = r / h
    return jnp.where(q < SUPPORT, _NORM / h**2 * jnp.exp(-(q**2)), 0.0)


def _gaussian_f(r, h):
    # dW/dq = -2 q W, so (dW/dr)/r = -2 W / h^2: smooth at r = 0.
    q = r / h
    return jnp.where(q < SUPPORT, -2.0 * _NORM / h**4 * jnp.exp(-(q**2)), 0.0)


GAUSSIAN = register_kernel(Kernel("gaussian", _gaussian_w, _gaussian_f, support=SUPPORT))
