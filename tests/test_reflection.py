"""``sphjax.reflection`` on synthetic records: incident + reflected waves of known Kr and phase.

Regular: eta_j(t) = a_I cos(omega t - k D_j + p_I) + a_R cos(omega t + k D_j + p_R) at gauges
D_j from the first, sampled at 20 Hz over 30 periods with a mean offset; Kr, heights and
phases must come back within 1e-3 (the least-squares fits are exact up to round-off, and the
window is not a whole number of periods, so the fit's leakage is in the tolerance too).
Irregular: a JONSWAP sea of components on the window's Fourier bins with Kr = 0.3 and random
reflected phases; the band's Kr within 3 %.
"""

import math
import warnings

import numpy as np
import pytest
import xarray as xr

import sphjax
from sphjax._reflection import conditioning

DEPTH, PERIOD = 0.2, 1.0
K = float(sphjax.wavenumber(PERIOD, DEPTH))
L = 2.0 * math.pi / K


def _record(gauge_x, eta, t):
    return xr.DataArray(
        eta,
        coords={"time": t, "gauge_x": ("gauge", np.asarray(gauge_x, float))},
        dims=("time", "gauge"),
    )


def regular_record(gauge_x, kr, p_i=0.4, p_r=-1.1, a_i=0.02, periods=30.3, noise=0.0):
    t = np.arange(0.0, periods * PERIOD, 0.05)
    d = np.asarray(gauge_x) - gauge_x[0]
    w = 2.0 * math.pi / PERIOD
    eta = a_i * np.cos(w * t[:, None] - K * d + p_i)
    eta = eta + kr * a_i * np.cos(w * t[:, None] + K * d + p_r) + 0.003
    if noise:
        eta = eta + noise * np.random.default_rng(1).standard_normal(eta.shape)
    return _record(gauge_x, eta, t)


THREE = [2.0, 2.0 + 0.1 * L, 2.0 + 0.27 * L]
TWO = [2.0, 2.0 + 0.25 * L]


@pytest.mark.parametrize("gauges", [THREE, TWO], ids=["mansard_funke", "goda_suzuki"])
@pytest.mark.parametrize("kr", [0.0, 0.3, 1.0])
def test_regular_kr_heights_and_phases_are_recovered(gauges, kr):
    out = sphjax.reflection(regular_record(gauges, kr), gauges, period=PERIOD, depth=DEPTH)
    assert out.attrs["method"] == ("mansard_funke_1980" if len(gauges) == 3 else "goda_suzuki_1976")
    assert out.attrs["valid"] == 1
    assert float(out.kr) == pytest.approx(kr, abs=1e-3)
    assert float(out.height_incident) == pytest.approx(0.04, rel=1e-3)
    assert float(out.height_reflected) == pytest.approx(0.04 * kr, abs=1e-3 * 0.04)
    assert float(out.phase_incident) == pytest.approx(0.4, abs=1e-3)
    if kr > 0:
        assert float(out.phase_reflected) == pytest.approx(-1.1, abs=1e-3)
    assert out.height_incident.attrs["units"] == "m"
    assert out.kr.attrs["units"] == "1"


def test_three_gauges_with_noise():
    """Noise of 5 % of the amplitude: Mansard & Funke's three gauges keep Kr within 0.01."""
    out = sphjax.reflection(
        regular_record(THREE, 0.3, noise=0.001), THREE, period=PERIOD, depth=DEPTH
    )
    assert float(out.kr) == pytest.approx(0.3, abs=0.01)
    assert float(out.residual) < 1e-3


@pytest.mark.parametrize(
    "gauges",
    [[2.0, 2.0 + 0.5 * L], [2.0, 2.0 + 0.02 * L], [2.0, 2.0 + 0.5 * L, 2.0 + L]],
    ids=["half_wavelength", "too_close", "three_at_half_wavelengths"],
)
def test_invalid_spacing_raises_and_warns_when_asked(gauges):
    rec = regular_record(gauges, 0.3)
    with pytest.raises(ValueError, match="outside the valid range") as error:
        sphjax.reflection(rec, gauges, period=PERIOD, depth=DEPTH)
    assert "D/L = " in str(error.value)
    with pytest.warns(RuntimeWarning, match="ill-conditioned"):
        out = sphjax.reflection(rec, gauges, period=PERIOD, depth=DEPTH, check="warn")
    assert out.attrs["valid"] == 0
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        sphjax.reflection(rec, gauges, period=PERIOD, depth=DEPTH, check="ignore")


def test_goda_suzuki_range_edges():
    for ratio, ok in [(0.049, False), (0.051, True), (0.449, True), (0.451, False)]:
        gauges = [1.0, 1.0 + ratio * L]
        out = sphjax.reflection(
            regular_record(gauges, 0.3), gauges, period=PERIOD, depth=DEPTH, check="ignore"
        )
        assert out.attrs["valid"] == int(ok), ratio
    assert conditioning(K, [0.0, 0.25 * L]) == pytest.approx(1.0)
    assert conditioning(K, [0.0, 0.5 * L, L]) == pytest.approx(0.0, abs=1e-12)


def test_bad_arguments():
    rec = regular_record(TWO, 0.3)
    with pytest.raises(ValueError, match="at least 2 gauges"):
        sphjax.reflection(rec, TWO[:1], period=PERIOD, depth=DEPTH)
    with pytest.raises(ValueError, match="depth = None"):
        sphjax.reflection(rec, TWO, period=PERIOD)
    with pytest.raises(ValueError, match="not a gauge"):
        sphjax.reflection(rec, [2.0, 2.7], period=PERIOD, depth=DEPTH)
    with pytest.raises(ValueError, match="periods; at least"):
        sphjax.reflection(rec, TWO, period=PERIOD, depth=DEPTH, window=(0.0, 2.0))


def test_irregular_sea_kr_over_the_band():
    """JONSWAP (Tp = 1 s) on the bins of a 200 s record, Kr = 0.3 with random phases."""
    rng = np.random.default_rng(7)
    duration, dt = 200.0, 0.05
    t = np.arange(0.0, duration, dt)
    f = np.arange(1, 200) / duration
    f = f[(f >= 0.5) & (f <= 2.0)]
    fp, sigma = 1.0, np.where(f <= 1.0, 0.07, 0.09)
    s = f**-5 * np.exp(-1.25 * (fp / f) ** 4) * 3.3 ** np.exp(-((f - fp) ** 2) / (2 * sigma**2))
    a = np.sqrt(2.0 * s * (f[1] - f[0]))
    a *= 0.01 / np.sqrt(np.sum(a**2) / 2.0)  # Hm0 = 4 sqrt(m0) = 0.04 m
    k = np.asarray(sphjax.wavenumber(1.0 / f, DEPTH))
    gauges = [3.0, 3.0 + 0.1 * L, 3.0 + 0.27 * L]
    d = np.asarray(gauges) - gauges[0]
    p_i, p_r = rng.uniform(0, 2 * np.pi, (2, f.size))
    w = 2 * np.pi * f
    phase_t = w[None, :] * t[:, None]
    eta = np.stack(
        [
            np.sum(a * np.cos(phase_t - k * dj + p_i), axis=1)
            + np.sum(0.3 * a * np.cos(phase_t + k * dj + p_r), axis=1)
            for dj in d
        ],
        axis=1,
    )
    rec = _record(gauges, eta, t)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # the band's edges fail the check
        out = sphjax.reflection(rec, gauges, depth=DEPTH, band=(0.6, 1.8))
    assert float(out.kr) == pytest.approx(0.3, rel=0.03)
    assert float(out.hm0_incident) == pytest.approx(0.04, rel=0.05)
    s_i = out.spectrum_incident.values
    good = out.valid.values & (s_i > 0.05 * s_i.max())
    np.testing.assert_allclose(out.kr_frequency.values[good], 0.3, rtol=0.03)
    assert out.spectrum_incident.attrs["units"] == "m^2/Hz"
    two = sphjax.reflection(rec, gauges[:2], depth=DEPTH, band=(0.6, 1.8), check="ignore")
    assert float(two.kr) == pytest.approx(0.3, rel=0.03)
