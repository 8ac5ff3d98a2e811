"""Kernels: normalisation in 2-D and gradients against finite differences."""

import jax
import numpy as np
import pytest

from sphjax import KERNELS
from sphjax._kernel import wendland_1d


@pytest.mark.parametrize("name", sorted(KERNELS))
@pytest.mark.parametrize("h", [0.013, 1.0])
def test_kernel_integrates_to_one(name, h):
    k = KERNELS[name]
    r = np.linspace(0.0, 2.0 * h, 200001)
    radial = np.trapezoid(np.asarray(k.w(r, h)) * 2 * np.pi * r, r)
    assert radial == pytest.approx(1.0, abs=1e-6)
    # And as a lattice sum at spacing h/4 (what SPH sums look like), to 1e-3.
    dx = h / 4
    g = np.arange(-2.0 * h, 2.0 * h + dx / 2, dx)
    xx, zz = np.meshgrid(g, g)
    total = np.sum(np.asarray(k.w(np.hypot(xx, zz), h))) * dx**2
    assert total == pytest.approx(1.0, abs=1e-3)


@pytest.mark.parametrize("name", sorted(KERNELS))
def test_kernel_gradient_matches_finite_differences(name):
    k = KERNELS[name]
    h = 0.02
    r = np.linspace(0.05, 1.95, 39) * h
    eps = 1e-7 * h
    fd = (np.asarray(k.w(r + eps, h)) - np.asarray(k.w(r - eps, h))) / (2 * eps)
    analytic = np.asarray(k.grad_factor(r, h)) * r  # dW/dr
    np.testing.assert_allclose(analytic, fd, rtol=1e-5, atol=1e-6 * np.max(np.abs(fd)))
    # And jax.grad of W agrees (what a differentiated rollout uses).
    autodiff = np.asarray(jax.vmap(jax.grad(lambda x: k.w(x, h)))(r))
    np.testing.assert_allclose(autodiff, analytic, rtol=1e-10, atol=1e-12 * np.max(np.abs(fd)))


@pytest.mark.parametrize("name", sorted(KERNELS))
def test_kernel_vanishes_smoothly_at_support(name):
    k = KERNELS[name]
    h = 1.0
    assert float(k.w(2.0 * h, h)) == 0.0
    assert float(k.w(2.5 * h, h)) == 0.0
    assert abs(float(k.grad_factor(2.0 * h - 1e-9, h))) < 1e-6


def test_wendland_1d_integrates_to_one():
    h = 0.03
    x = np.linspace(-2 * h, 2 * h, 100001)
    assert np.trapezoid(np.asarray(wendland_1d(x, h)), x) == pytest.approx(1.0, abs=1e-8)
