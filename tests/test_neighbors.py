"""Neighbour-list overflow: detected, re-allocated and the chunk redone, identical physics."""

import numpy as np

import sphjax
from sphjax._simulate import prepare, simulate


def _case(capacity):
    return sphjax.Case.from_dict(
        {
            "tank": {"length": 1.2, "depth": 0.2, "dp": 0.02},
            "wavemaker": {"period": 0.8, "stroke": 0.05, "ramp_periods": 0.5},
            "gauges": {"x": [0.4, 0.8]},
            "probes": {"points": [[0.5, -0.1]]},
            "run": {"t_end": 0.4, "output_dt": 0.05, "progress": False, "chunk_steps": 300},
            "solver": {"neighbor_capacity": capacity, "dtype": "float64"},
        }
    )


def test_overflowing_list_is_reallocated_and_matches_ample_capacity():
    small = simulate(prepare(_case(0.6)))
    ample = simulate(prepare(_case(2.0)))
    assert small.facts["neighbor_reallocations"] >= 1
    assert ample.facts["neighbor_reallocations"] == 0
    assert small.facts["complete"] and ample.facts["complete"]
    for name in ("eta", "u", "w", "p", "kinetic_energy"):
        a, b = small.records[name], ample.records[name]
        scale = np.nanmax(np.abs(b)) + 1e-30
        np.testing.assert_allclose(a, b, atol=1e-9 * scale, rtol=1e-7, err_msg=name)
    np.testing.assert_allclose(
        np.asarray(small.state.position), np.asarray(ample.state.position), atol=1e-10
    )


def test_particles_leaving_the_domain_are_parked_and_counted():
    # Throw every other fluid particle far above the flume: those must be parked in the
    # graveyard and counted, the rest must carry on, and the neighbour list must stay valid.
    import jax.numpy as jnp

    # Half the fluid escaping is a blow-up by default (solver.max_escaped_fraction = 0.01,
    # tests/test_boundary.py): allow it here, to test the parking alone.
    setup = prepare(_case(1.5).with_overrides({"solver.max_escaped_fraction": 1.0}))
    nbrs = setup.search.allocate(jnp.asarray(setup.layout.position, setup.dtype))
    state = setup.init_fn(nbrs, setup.params)
    n = setup.layout.n_fluid
    thrown = np.zeros(setup.layout.n_particles, bool)
    thrown[:n:2] = True
    state = state.replace(position=state.position.at[thrown, 1].add(50.0))
    for _ in range(5):
        state, nbrs = setup.step_fn(state, nbrs, setup.params)
    active = np.asarray(state.active)
    np.testing.assert_array_equal(active, ~thrown)
    assert not bool(nbrs.did_buffer_overflow)
    assert int(state.status) == 0
    pos = np.asarray(state.position)
    np.testing.assert_allclose(pos[thrown], setup.layout.graveyard[::2], atol=1e-12)
    # Parked particles are out of reach of every active particle.
    idx = np.asarray(nbrs.idx)
    for a in np.flatnonzero(~thrown)[:50]:
        nb = idx[a][idx[a] < len(pos)]
        assert not thrown[nb][np.linalg.norm(pos[nb] - pos[a], axis=1) < 0.1].any()
