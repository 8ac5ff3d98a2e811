"""Regular waves from the piston: generated height against Biesel, at coarse resolution.

Resolution: d = 0.2 m, dp = 0.02 m (10 particles deep), T = 0.8 s (L = 0.96 m, kd = 1.31),
target H = 0.04 m, so H/dp = 2 and L/dp = 48; artificial viscosity alpha = 0.003 (measured
here: H/H_Biesel = 0.93, 0.89, 0.87 at 0.5, 1 and 1.5 L; with the default 0.01: 0.91, 0.87,
0.85). The tank is 3.5 m long; the first-harmonic
height is measured in each gauge's steady window (``sphjax.steady_window``: after the ramp and
the arrival of the wave front at the group speed, before the end-wall reflection returns).
"""

import numpy as np
import pytest

import sphjax

T, D, H = 0.8, 0.2, 0.04


@pytest.fixture(scope="module")
def waves():
    wavelength = float(sphjax.wavelength(T, D))
    case = sphjax.Case.from_dict(
        {
            "tank": {"length": 3.5, "depth": D, "dp": 0.02},
            "wavemaker": {"period": T, "height": H, "ramp_periods": 2.0},
            "gauges": {"x": [wavelength, 1.5 * wavelength]},
            "probes": {"points": [[wavelength, -0.1]]},
            "run": {"t_end": 6.2, "output_dt": 0.02, "progress": False},
            "solver": {"artificial_viscosity": 0.003},
        }
    )
    return wavelength, sphjax.run(case)


@pytest.mark.parametrize("wavelengths", [1.0, 1.5])
def test_wave_height_within_15_percent_of_biesel(waves, wavelengths):
    wavelength, ds = waves
    measured = sphjax.wave_height(ds, gauge_x=wavelengths * wavelength)
    assert measured == pytest.approx(H, rel=0.15)


def test_zero_crossing_and_harmonic_heights_agree(waves):
    wavelength, ds = waves
    h1 = sphjax.wave_height(ds, gauge_x=wavelength)
    hz = sphjax.wave_height(ds, gauge_x=wavelength, method="zero_crossing")
    assert hz == pytest.approx(h1, rel=0.15)


def test_waves_have_the_paddle_period(waves):
    wavelength, ds = waves
    t0, t1 = sphjax.steady_window(sphjax.configuration(ds), wavelength)
    eta = ds.eta.isel(gauge=0).sel(time=slice(t0, t1)).values
    spectrum = np.abs(np.fft.rfft(eta - eta.mean(), n=4096))
    freq = np.fft.rfftfreq(4096, d=float(ds.time[1] - ds.time[0]))
    assert freq[np.argmax(spectrum)] == pytest.approx(1.0 / T, rel=0.08)
