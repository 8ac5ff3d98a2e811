"""The damping zone (``[damping]``, ``sphjax._zones.damping``): case rules, the profile, a still
tank, the reflection it leaves (``sphjax.reflection``) and gradients through it.

The SPH flume of the reflection test (``benchmarks/damping_kr.py``): depth 0.2 m, dp = 0.025 m,
T = 1 s (L = 1.21 m), H = 0.04 m, gauges at 1.0 m, + 0.1 L and + 0.27 L (Mansard & Funke), the
zone from 1.5 m to the end wall 1.5 L beyond, default strength; against the same tank without
the zone. Measured values are in the test's docstring.
"""

import jax
import jax.numpy as jnp
import numpy as np
import pytest

import sphjax
from sphjax._zones import DampingZone

BASE = {
    "tank": {"length": 4.5, "depth": 0.2, "dp": 0.025},
    "wavemaker": {"period": 1.0, "height": 0.04},
    "gauges": {"x": [2.0, 2.12, 2.3]},
    "run": {"t_end": 1.0, "output_dt": 0.05},
}


def case(**damping):
    return sphjax.Case.from_dict({**BASE, "damping": damping})


# --------------------------------------------------------------------------- case rules


def test_section_defaults_and_resolved_configuration():
    c = case(start=3.0)
    assert c.damping == sphjax.Damping(start=3.0, end=None, strength=10.0)
    assert c.to_dict()["damping"] == {"start": 3.0, "end": None, "strength": 10.0}
    assert sphjax.Case.from_resolved(c.to_dict()) == c
    plain = sphjax.Case.from_dict(BASE)
    assert plain.damping is None and "damping" not in plain.to_dict()
    assert c.with_overrides({"damping": None}) == plain
    assert plain.with_overrides({"damping.start": 3.0}) == c


@pytest.mark.parametrize(
    "damping, message",
    [
        ({"start": 2.1}, "damping.start = 2.1: must be >= the last gauge, gauges.x = 2.3 [m]"),
        ({"start": 3.0, "end": 2.5}, "damping.start = 3.0: must be < damping.end = 2.5 [m]"),
        ({"start": 3.0, "end": 3.0}, "damping.start = 3.0: must be < damping.end = 3 [m]"),
        ({"start": 4.49}, "damping.start = 4.49: leaves a zone 0.01 m long, shorter than one "),
        ({"start": 3.0, "end": 3.01}, "shorter than one particle spacing (tank.dp = 0.025 m)"),
        ({"start": 3.0, "end": 5.0}, "damping.end = 5.0: must be <= tank.length = 4.5 [m]"),
        ({"start": 4.5}, "damping.start = 4.5: must be in (0, tank.length = 4.5) [m]"),
        ({"start": 6.0}, "damping.start = 6.0: must be in (0, tank.length = 4.5) [m]"),
        ({"start": -1.0}, "damping.start = -1.0: must be > 0 [m]"),
        ({"start": 3.0, "strength": 0.0}, "damping.strength = 0.0: must be > 0 [1/s]"),
        ({"end": 4.0}, "missing key 'damping.start'"),
        ({"start": 3.0, "length": 1.0}, "unknown key 'damping.length'"),
    ],
)
def test_bad_zones_are_refused_naming_the_key(damping, message):
    with pytest.raises(sphjax.CaseError) as error:
        case(**damping)
    assert message in str(error.value)


def test_a_zone_needs_fixed_steps():
    with pytest.raises(sphjax.CaseError, match="solver.time_step = 'variable': a damping zone"):
        sphjax.Case.from_dict(
            {**BASE, "damping": {"start": 3.0}, "solver": {"time_step": "variable"}}
        )


# --------------------------------------------------------------------------- the profile


def test_profile_and_factor():
    zone = DampingZone(2.0, 4.0, 10.0, 1e-3, np.array([True, True, True, True, False]))
    x = jnp.array([1.0, 2.0, 3.0, 4.0, 4.0])
    pos = jnp.stack([x, jnp.zeros_like(x)], axis=1)
    np.testing.assert_allclose(zone.profile(x), [0.0, 0.0, 0.25, 1.0, 1.0])
    np.testing.assert_allclose(
        zone.factor(pos), [1.0, 1.0, np.exp(-0.0025), np.exp(-0.01), 1.0], rtol=1e-6
    )
    vel = jnp.ones_like(pos)
    _, damped, _, _ = zone.apply(0, pos, vel, None, None, None)
    np.testing.assert_allclose(damped[:, 1], zone.factor(pos), rtol=1e-6)
    slope = jax.grad(lambda x: zone.profile(x))
    assert float(slope(2.0)) == 0.0  # smooth at the zone's start
    assert float(slope(3.0)) == pytest.approx(0.5)
