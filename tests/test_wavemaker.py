"""Piston wavemaker: the prescribed motion, its ramp, and paddle particles following it."""

import jax
import jax.numpy as jnp
import numpy as np
import pytest

import sphjax
from sphjax._geometry import PADDLE
from sphjax._simulate import prepare, simulate


def _params(**kw):
    base = dict(stroke=0.2, period=1.5, phase=0.3, ramp_periods=2.0)
    base.update(kw)
    return sphjax.WavemakerParams.create(**base, dtype=jnp.float64)


def test_motion_after_ramp_is_the_thesis_sinusoid():
    p = _params()
    t = np.linspace(3.0, 9.0, 50)  # after the 2-period ramp (3 s)
    x, v = jax.vmap(lambda s: sphjax.paddle_motion(p, s))(t)
    sigma = 2 * np.pi / 1.5
    np.testing.assert_allclose(x, 0.1 * np.sin(sigma * t + 0.3), atol=1e-12)
    np.testing.assert_allclose(v, 0.1 * sigma * np.cos(sigma * t + 0.3), atol=1e-12)


def test_velocity_is_the_derivative_of_position_through_the_ramp():
    p = _params()
    t = np.linspace(0.0, 4.0, 81)
    _, v = jax.vmap(lambda s: sphjax.paddle_motion(p, s))(t)
    dxdt = jax.vmap(jax.grad(lambda s: sphjax.paddle_motion(p, s)[0]))(t)
    np.testing.assert_allclose(v, dxdt, atol=1e-10)
    x0, v0 = sphjax.paddle_motion(p, 0.0)
    assert float(x0) == 0.0 and float(v0) == pytest.approx(0.0, abs=1e-12)


SECOND = sphjax.PaddleLaw(order=2, depth=0.2)


def test_second_order_motion_adds_madsens_term_with_the_square_of_the_ramp():
    p = _params(stroke=0.08)
    t = np.linspace(0.0, 9.0, 91)
    x1 = jax.vmap(lambda s: sphjax.paddle_motion(p, s)[0])(t)
    x2 = jax.vmap(lambda s: sphjax.paddle_motion(p, s, SECOND)[0])(t)
    e2 = sphjax.madsen_second_order(0.08, 1.5, 0.2)
    assert 0.05 < e2 / 0.04 < 0.15  # shallow water (kd = 0.64): a sizeable correction
    r = np.where(t < 3.0, 0.5 * (1 - np.cos(np.pi * t / 3.0)), 1.0)
    sigma = 2 * np.pi / 1.5
    np.testing.assert_allclose(x2 - x1, r**2 * e2 * np.sin(2 * (sigma * t + 0.3)), atol=1e-14)


@pytest.mark.parametrize("law", [sphjax.PaddleLaw(), SECOND], ids=["first", "second"])
def test_velocity_and_acceleration_are_derivatives_through_the_ramp(law):
    p = _params(stroke=0.08)
    # Not at t = 0 itself, where the ramp's second derivative jumps (autodiff takes the mean
    # of the one-sided values there).
    t = np.linspace(1e-3, 4.5, 91)
    _, v = jax.vmap(lambda s: sphjax.paddle_motion(p, s, law))(t)
    a = jax.vmap(lambda s: sphjax.paddle_acceleration(p, s, law))(t)
    np.testing.assert_allclose(
        v, jax.vmap(jax.grad(lambda s: sphjax.paddle_motion(p, s, law)[0]))(t), atol=1e-12
    )
    np.testing.assert_allclose(
        a, jax.vmap(jax.grad(lambda s: sphjax.paddle_motion(p, s, law)[1]))(t), atol=1e-11
    )


def test_paddle_law_is_validated():
    with pytest.raises(ValueError, match=r"PaddleLaw.order = 3: must be 1 or 2"):
        sphjax.PaddleLaw(order=3)
    with pytest.raises(ValueError, match=r"PaddleLaw.depth = None: order 2 needs a depth"):
        sphjax.PaddleLaw(order=2)


def test_second_order_paddle_gets_room_for_madsens_term():
    """The tank behind the paddle is sized for its largest excursion, S0/2 + |e2|."""

    def layout(order, **sizes):
        case = sphjax.Case.from_dict(
            {
                "tank": {"length": 2.0, "depth": 0.2, "dp": 0.02},
                "wavemaker": {"period": 2.5, "stroke": 0.1, "order": order},
                "run": {"t_end": 1.0, "output_dt": 0.1},
            }
        )
        return prepare(case, **sizes).layout

    e2 = float(sphjax.madsen_second_order(0.1, 2.5, 0.2))
    assert e2 > 0.1 * 0.05
    extra = layout(1).domain_lo[0] - layout(2).domain_lo[0]
    assert extra == pytest.approx(e2, rel=1e-6)
    # A sweep or calibration up to longer periods and larger strokes gets room for those.
    wide = layout(1).domain_lo[0] - layout(2, max_stroke=0.12, max_period=3.0).domain_lo[0]
    e2_wide = float(sphjax.madsen_second_order(0.12, 3.0, 0.2))
    assert wide == pytest.approx(0.01 + e2_wide, rel=1e-6)


@pytest.mark.parametrize("order", [1, 2])
def test_paddle_particles_follow_the_prescribed_motion(order):
    case = sphjax.Case.from_dict(
        {
            "tank": {"length": 1.0, "depth": 0.2, "dp": 0.02},
            "wavemaker": {"period": 0.8, "stroke": 0.04, "ramp_periods": 0.5, "order": order},
            "gauges": {"x": [0.5]},
            # Ends at t = T, where the paddle moves at its full speed A sigma.
            "run": {"t_end": 0.8, "output_dt": 0.05, "progress": False},
        }
    )
    result = simulate(prepare(case))
    assert result.facts["complete"]
    t = result.times
    law = sphjax.PaddleLaw() if order == 1 else SECOND
    params = result.setup.params

    def motion(s):
        return sphjax.paddle_motion(params, s, law)

    x_expected = np.asarray(jax.vmap(lambda s: motion(s)[0])(t))
    np.testing.assert_allclose(result.records["paddle_x"], x_expected, atol=1e-6)
    if order == 2:  # the law differs from the first-order one by more than the tolerance
        x_first = np.asarray(jax.vmap(lambda s: sphjax.paddle_motion(params, s)[0])(t))
        assert np.max(np.abs(x_expected - x_first)) > 1e-5
    layout = result.setup.layout
    paddle = layout.kind == PADDLE
    moved = np.asarray(result.state.position)[paddle] - layout.position[paddle]
    x_end, v_end = motion(t[-1])
    np.testing.assert_allclose(moved[:, 0], float(x_end), atol=1e-6)
    np.testing.assert_allclose(moved[:, 1], 0.0, atol=1e-7)
    vel = np.asarray(result.state.velocity)[paddle]
    np.testing.assert_allclose(vel[:, 0], float(v_end), atol=1e-6)
    # The fluid next to the paddle is pushed with it: mean u within a particle spacing of the
    # paddle face follows the paddle velocity to 30 %.
    pos = np.asarray(result.state.position)[: layout.n_fluid]
    near = (pos[:, 0] < float(x_end) + 0.05) & (pos[:, 1] < -0.05)
    u_near = np.asarray(result.state.velocity)[: layout.n_fluid][near, 0].mean()
    assert u_near == pytest.approx(float(v_end), rel=0.3)


def test_the_run_uses_the_stroke_of_the_case_gravity():
    """A target height resolves to the Biesel stroke under solver.gravity, in the run's
    parameters as in the stored configuration (the Moon's 1.62 m/s^2 against 9.81)."""
    from sphjax._simulate import default_params

    case = sphjax.Case.from_dict(
        {
            "tank": {"length": 2.0, "depth": 0.2, "dp": 0.02},
            "wavemaker": {"period": 2.0, "height": 0.02},
            "run": {"t_end": 1.0, "output_dt": 0.1},
            "solver": {"gravity": 1.62},
        }
    )
    expected = float(sphjax.piston_stroke(0.02, 2.0, 0.2, 1.62))
    assert case.to_dict()["wavemaker"]["resolved_stroke"] == pytest.approx(expected)
    assert float(default_params(case).stroke) == pytest.approx(expected, rel=1e-6)
    assert expected != pytest.approx(float(sphjax.piston_stroke(0.02, 2.0, 0.2)), rel=0.01)


@pytest.mark.slow
def test_second_order_paddle_makes_the_stokes_bound_harmonic_without_the_free_one():
    """Shallow water (T = 1.5 s, H = 0.05 m, d = 0.2 m: kd = 0.64, Madsen's e2 = 8 % of S0/2),
    a 10 m flume at dp = 0.02 m, gauges 0.5-4 m (the beat length of the free harmonic is
    4.3 m). With ``wavemaker.order = 2`` the second harmonic at every gauge is the Stokes bound
    amplitude of the local first-harmonic height to 15 % (measured: 0.90-1.08); with a
    first-order paddle it beats along the flume (measured: 0.50-1.69). About 7 minutes.
    ``experiments/validation/intermediate/second_order_generation.py`` is the study."""
    import math

    from sphjax._analysis import first_harmonic, steady_window

    period, height, depth = 1.5, 0.05, 0.2
    gauges = np.arange(0.5, 4.01, 0.5)
    bound_factor = float(sphjax.stokes_second_harmonic(1.0, period, depth)) * 4  # a2 / a1^2
    ratios = {}
    for order in (1, 2):
        case = sphjax.Case.from_dict(
            {
                "tank": {"length": 10.0, "depth": depth, "dp": 0.02},
                "wavemaker": {"period": period, "height": height, "order": order},
                "gauges": {"x": gauges.tolist()},
                "run": {"t_end": 13.5, "output_dt": 0.02, "progress": False},
                "solver": {"artificial_viscosity": 0.003},
            }
        )
        ds = sphjax.run(case)
        t, config = ds.time.values, case.to_dict()
        ratios[order] = []
        for g, x in enumerate(gauges):
            lo, hi = steady_window(config, float(x))
            hi = lo + math.floor((hi - lo) / period) * period
            sel = (t >= lo) & (t <= hi)
            y = ds.eta.values[sel, g]
            a1 = first_harmonic(t[sel], y, period)[0]
            a2 = first_harmonic(t[sel], y, period / 2)[0]
            ratios[order].append(a2 / (bound_factor * a1**2))  # the bound a2 of height 2 a1
    assert np.all(np.abs(np.array(ratios[2]) - 1.0) < 0.15), ratios[2]
    assert max(ratios[1]) - min(ratios[1]) > 0.8, ratios[1]
