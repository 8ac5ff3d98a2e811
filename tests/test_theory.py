"""Linear wave theory and Biesel transfer functions against check values
(docs/physics.md#transfer-functions)."""

import math

import numpy as np
import pytest

import sphjax


def test_dispersion_check_values():
    # docs/physics.md#transfer-functions: d = 0.66 m, T = 2 s gives L = 4.5237 m,
    # kd = 0.9167, H/S0 = 0.9045.
    k = sphjax.wavenumber(2.0, 0.66)
    assert 2 * math.pi / k == pytest.approx(4.5237, abs=5e-4)
    assert k * 0.66 == pytest.approx(0.9167, abs=5e-4)
    assert sphjax.biesel_piston(k * 0.66) == pytest.approx(0.9045, abs=5e-4)


@pytest.mark.parametrize("period,depth", [(0.5, 2.0), (1.0, 0.4), (2.0, 0.4), (8.0, 0.2)])
def test_dispersion_relation_satisfied(period, depth):
    k = sphjax.wavenumber(period, depth)
    sigma = 2 * math.pi / period
    assert sigma**2 == pytest.approx(9.81 * k * math.tanh(k * depth), rel=1e-12)


def test_biesel_limits():
    # Shallow water: H/S0 -> kd; deep water: H/S0 -> 2.
    for kd in [1e-3, 1e-2]:
        assert sphjax.biesel_piston(kd) == pytest.approx(kd, rel=1e-3)
    assert sphjax.biesel_piston(20.0) == pytest.approx(2.0, rel=1e-9)
    # Flap: -> kd/2 in shallow water, -> 2 in deep water.
    assert sphjax.biesel_flap(1e-3) == pytest.approx(0.5e-3, rel=1e-3)
    assert sphjax.biesel_flap(20.0) == pytest.approx(2.0, rel=0.06)


def test_height_stroke_round_trip():
    s = sphjax.piston_stroke(0.05, 1.3, 0.4)
    assert sphjax.piston_height(s, 1.3, 0.4) == pytest.approx(0.05, rel=1e-12)


def test_deep_and_shallow_limits_of_wavelength():
    assert sphjax.wavelength(1.0, 10.0) == pytest.approx(9.81 / (2 * math.pi), rel=1e-9)
    t, d = 20.0, 0.1
    assert sphjax.wavelength(t, d) == pytest.approx(math.sqrt(9.81 * d) * t, rel=1e-3)
    assert sphjax.group_speed(t, d) == pytest.approx(math.sqrt(9.81 * d), rel=1e-3)


def test_linear_velocities():
    h, t, d = 0.1, 2.0, 0.66
    u_s, w_s = sphjax.linear_velocity_amplitudes(h, t, d, 0.0)
    kd = sphjax.wavenumber(t, d) * d
    sigma = 2 * math.pi / t
    assert u_s == pytest.approx(0.5 * h * sigma / math.tanh(kd), rel=1e-12)
    assert w_s == pytest.approx(0.5 * h * sigma, rel=1e-12)  # w at the surface = d eta / dt
    u_b, w_b = sphjax.linear_velocity_amplitudes(h, t, d, -d)
    assert w_b == pytest.approx(0.0, abs=1e-15)
    assert u_b == pytest.approx(0.5 * h * sigma / math.sinh(kd), rel=1e-12)


def test_breaking_checks_thesis_cases():
    # docs/physics.md#breaking: three of the thesis's four settings (d = 0.4 m) exceed a
    # breaking limit; only T = 2 s, A = 0.125 m stays below both Miche's steepness and the
    # H/d = 0.78 limit.
    flags = {}
    for t, amp in [(1, 0.25), (2, 0.25), (1, 0.125), (2, 0.125)]:
        hgt = sphjax.piston_height(2 * amp, t, 0.4)
        c = sphjax.breaking_checks(hgt, t, 0.4)
        flags[(t, amp)] = c["breaks_steepness"] or c["breaks_depth"]
    assert sum(flags.values()) == 3
    assert not flags[(2, 0.125)]


def test_jax_differentiable():
    import jax

    g = jax.grad(lambda s: sphjax.piston_height(s, 1.5, 0.4))(0.1)
    assert float(g) == pytest.approx(float(sphjax.biesel_piston(sphjax.wavenumber(1.5, 0.4) * 0.4)))
    dk = jax.grad(lambda t: sphjax.wavenumber(t, 0.4))(1.5)
    fd = (sphjax.wavenumber(1.5 + 1e-6, 0.4) - sphjax.wavenumber(1.5 - 1e-6, 0.4)) / 2e-6
    assert float(dk) == pytest.approx(fd, rel=1e-5)
    assert np.isfinite(float(dk))


def test_piston_elevation_is_biesels_wave_once_steady_and_quiet_before_its_front():
    """The ramped piston's linear wave train (FFT of the paddle motion, Biesel and dispersion
    per frequency): steady state within 1e-3 H of (H/2) cos(sigma t + theta - k x) from 6
    periods after the ramp and the group-speed arrival, at 0.5 to 2 L; and, before the
    fastest linear waves (sqrt(g d)) could arrive, below 2e-3 H."""
    period, depth, stroke, phase = 0.8, 0.2, 0.03, 0.3
    k = float(sphjax.wavenumber(period, depth))
    height = float(sphjax.piston_height(stroke, period, depth))
    cg = float(sphjax.group_speed(period, depth))
    t = np.arange(0.0, 14.0, period / 40)
    x = np.array([0.5, 1.0, 2.0]) * 2 * np.pi / k
    eta = sphjax.piston_elevation(stroke, period, depth, x, t, phase=phase)
    assert eta.shape == (t.size, x.size)
    for j, xj in enumerate(x):
        steady = t > 2 * period + xj / cg + 6 * period
        expected = 0.5 * height * np.cos(2 * np.pi / period * t[steady] + phase - k * xj)
        assert np.max(np.abs(eta[steady, j] - expected)) < 1e-3 * height
        early = t < xj / np.sqrt(9.81 * depth)
        assert np.max(np.abs(eta[early, j])) < 2e-3 * height
    # A scalar gauge gives a 1-D record, the same as its column.
    np.testing.assert_allclose(
        sphjax.piston_elevation(stroke, period, depth, x[1], t, phase=phase), eta[:, 1]
    )
    with pytest.raises(ValueError, match="uniformly spaced"):
        sphjax.piston_elevation(stroke, period, depth, x, t**1.01)


def test_piston_elevation_of_a_later_window_is_the_same_record():
    t = np.arange(0.0, 6.0, 0.02)
    full = sphjax.piston_elevation(0.03, 1.0, 0.25, 1.2, t)
    np.testing.assert_allclose(
        sphjax.piston_elevation(0.03, 1.0, 0.25, 1.2, t[50:]), full[50:], atol=1e-12
    )
    with pytest.raises(ValueError, match="whole number of steps"):
        sphjax.piston_elevation(0.03, 1.0, 0.25, 1.2, t[50:] + 0.005)


def test_madsen_second_order_tends_to_the_long_wave_flux_stroke():
    """In shallow water Madsen's e2 carries the flux of the bound second harmonic,
    3 H^2 / (32 k^3 d^4) (the bound wave 3 H^2 / (16 k^2 d^3) at speed sqrt(g d)); its
    -2/m1 term is the next order, e2 / limit - 1 = -(2/3) (kd)^2 (with 3 cosh / sinh^3 =
    3 / (kd)^3 (1 + O(kd^4)) and m1 = kd (1 + O(kd^2))): both to 1 %."""
    for period in (40.0, 80.0):
        depth, height = 0.2, 0.001
        k = sphjax.wavenumber(period, depth)
        stroke = sphjax.piston_stroke(height, period, depth)
        e2 = sphjax.madsen_second_order(stroke, period, depth)
        limit = 3 * height**2 / (32 * k**3 * depth**4)
        assert e2 == pytest.approx(limit, rel=1e-2)
        assert (e2 / limit - 1.0) / (k * depth) ** 2 == pytest.approx(-2.0 / 3.0, rel=1e-2)
    # Quadratic in the stroke, and small at kd ~ 1, where the two terms nearly cancel.
    e2 = sphjax.madsen_second_order(0.04, 1.0, 0.2)
    assert sphjax.madsen_second_order(0.08, 1.0, 0.2) == pytest.approx(4 * e2, rel=1e-12)
    assert abs(e2) < 0.01 * 0.02
    # Deep water (kd = 64, where sinh^2 overflows float32): finite, -H^2 / (32 d) with H = 2 S0.
    import jax.numpy as jnp

    deep = sphjax.madsen_second_order(jnp.float32(0.01), jnp.float32(0.25), jnp.float32(1.0))
    assert float(deep) == pytest.approx(-(0.02**2) / 32, rel=1e-4)


def test_stokes_second_harmonic_has_its_deep_and_shallow_water_limits():
    """a2 = (k H^2 / 16) cosh kd (2 + cosh 2kd) / sinh^3 kd tends to k H^2 / 8 in deep water
    (Stokes' k a^2 / 2) and to 3 H^2 / (16 k^2 d^3) in shallow water, both to 1e-3 (the
    shallow correction is O(kd^2)); it is quadratic in H, finite in float32 at kd = 64."""
    import jax.numpy as jnp

    height = 0.01
    k_deep = sphjax.wavenumber(0.5, 2.0)  # kd = 32
    deep = sphjax.stokes_second_harmonic(height, 0.5, 2.0)
    assert deep == pytest.approx(k_deep * height**2 / 8, rel=1e-3)
    k_long = sphjax.wavenumber(60.0, 0.2)  # kd = 0.0075
    shallow = sphjax.stokes_second_harmonic(height, 60.0, 0.2)
    assert shallow == pytest.approx(3 * height**2 / (16 * k_long**2 * 0.2**3), rel=1e-3)
    mid = sphjax.stokes_second_harmonic(height, 1.0, 0.2)
    assert sphjax.stokes_second_harmonic(2 * height, 1.0, 0.2) == pytest.approx(4 * mid, rel=1e-12)
    f32 = sphjax.stokes_second_harmonic(jnp.float32(0.01), jnp.float32(0.25), jnp.float32(1.0))
    assert float(f32) == pytest.approx(float(sphjax.wavenumber(0.25, 1.0)) * 1e-4 / 8, rel=1e-4)


def test_madsen_second_order_is_differentiable():
    import jax

    grad = jax.grad(sphjax.madsen_second_order, argnums=(0, 1))(0.08, 1.5, 0.2)
    eps = 1e-6
    for i, (s, t) in enumerate(((0.08 + eps, 1.5), (0.08, 1.5 + eps))):
        minus = ((0.08 - eps, 1.5), (0.08, 1.5 - eps))[i]
        fd = (sphjax.madsen_second_order(s, t, 0.2) - sphjax.madsen_second_order(*minus, 0.2)) / (
            2 * eps
        )
        assert float(grad[i]) == pytest.approx(fd, rel=1e-6)
