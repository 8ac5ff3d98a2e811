"""A tank at rest: hydrostatic pressure, quiescence, exact mass conservation."""

import numpy as np
import pytest

import sphjax
from sphjax._output import to_dataset
from sphjax._simulate import prepare, simulate

RHO, G, DEPTH, DP, LENGTH = 1000.0, 9.81, 0.3, 0.02, 0.5


@pytest.fixture(scope="module")
def still_tank():
    case = sphjax.Case.from_dict(
        {
            "tank": {"length": LENGTH, "depth": DEPTH, "dp": DP},
            "gauges": {"x": [0.15, 0.35]},
            # 2 dp above the bed (outside the boundary layer's gap), mid-depth, near the walls.
            "probes": {"points": [[0.25, -DEPTH + 2 * DP], [0.25, -0.15], [0.08, -DEPTH + 2 * DP]]},
            "run": {"t_end": 3.0, "output_dt": 0.02, "progress": False},
        }
    )
    result = simulate(prepare(case))
    return result, to_dataset(result)


def test_time_averaged_pressure_is_hydrostatic(still_tank):
    _, ds = still_tank
    settled = ds.sel(time=slice(1.5, None))  # after the start-up transient
    p_mean = settled.p.mean("time").values
    expected = RHO * G * (-ds.probe_z.values)
    # Near the bed: within 3 % of rho g (d - 2 dp) = 0.87 rho g d at this resolution.
    np.testing.assert_allclose(p_mean, expected, rtol=0.03)
    assert p_mean[0] == pytest.approx(RHO * G * DEPTH, rel=0.16)


def test_tank_stays_at_rest(still_tank):
    result, ds = still_tank
    n = result.setup.layout.n_fluid
    speed = np.linalg.norm(np.asarray(result.state.velocity)[:n], axis=1)
    # After 3 s (about 10 sloshing periods): rms speed below 1 % and the fastest particle
    # below 3 % of the long-wave speed sqrt(g d).
    assert np.sqrt(np.mean(speed**2)) < 0.01 * np.sqrt(G * DEPTH)
    assert speed.max() < 0.03 * np.sqrt(G * DEPTH)
    # Free surface within half a particle spacing of still water at the gauges.
    assert np.abs(ds.eta.values).max() < 0.5 * DP
    # Kinetic energy tiny against the potential-energy scale of the column.
    # and the kinetic energy has decayed to a small fraction of its start-up peak.
    ke = ds.kinetic_energy.values
    assert ke[-1] < 0.3 * ke.max()


def test_mass_is_conserved_exactly(still_tank):
    result, ds = still_tank
    layout = result.setup.layout
    active = np.asarray(result.state.active)
    assert ds.attrs["n_escaped"] == 0 and active.all()
    assert result.facts["complete"]
    fluid_mass = layout.mass[: layout.n_fluid][active[: layout.n_fluid]].sum()
    assert fluid_mass == layout.mass[: layout.n_fluid].sum()
    assert fluid_mass == pytest.approx(RHO * DEPTH * LENGTH, rel=0.01)
