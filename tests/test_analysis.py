"""Wave analysis on synthetic records: first-harmonic and zero-crossing heights, the window."""

import numpy as np
import pytest
import xarray as xr

import sphjax

T, H = 0.8, 0.04


def synthetic_dataset(eta_fn, t_end=12.0, dt=0.02):
    case = sphjax.Case.from_dict(
        {
            "tank": {"length": 20.0, "depth": 0.2, "dp": 0.02},
            "wavemaker": {"period": T, "height": H},
            "gauges": {"x": [1.0]},
            "run": {"t_end": t_end, "output_dt": dt},
        }
    )
    t = np.arange(0, t_end + dt / 2, dt)
    return xr.Dataset(
        {"eta": (("time", "gauge"), eta_fn(t)[:, None])},
        {"time": t, "gauge_x": ("gauge", [1.0])},
        {"configuration": case.to_json()},
    )


def test_first_harmonic_height_ignores_harmonics_and_noise():
    rng = np.random.default_rng(0)
    sigma = 2 * np.pi / T

    def eta(t):
        return (
            H / 2 * np.cos(sigma * t + 0.3)
            + 0.2 * H / 2 * np.cos(2 * sigma * t)  # a Stokes-like second harmonic
            + 0.002 * rng.standard_normal(t.shape)
        )

    ds = synthetic_dataset(eta)
    assert sphjax.wave_height(ds, 1.0) == pytest.approx(H, rel=0.01)
    amp, phase, _ = sphjax.first_harmonic(ds.time.values, ds.eta.values[:, 0], T)
    assert phase == pytest.approx(0.3, abs=0.02)


def test_zero_crossing_height_of_a_sinusoid():
    ds = synthetic_dataset(lambda t: H / 2 * np.sin(2 * np.pi * t / T))
    assert sphjax.wave_height(ds, 1.0, method="zero_crossing") == pytest.approx(H, rel=0.01)


def test_window_starts_after_ramp_and_front_and_ends_before_reflection():
    ds = synthetic_dataset(lambda t: np.zeros_like(t))
    config = sphjax.configuration(ds)
    t0, t1 = sphjax.steady_window(config, 1.0)
    cg = float(sphjax.group_speed(T, 0.2))
    assert t0 == pytest.approx(2 * T + 1.0 / cg + T)
    assert t1 == pytest.approx(min(12.0, (2 * 20.0 - 1.0) / cg))
    with pytest.raises(ValueError, match="periods"):
        sphjax.wave_height(ds, 1.0, window=(5.0, 5.5))
