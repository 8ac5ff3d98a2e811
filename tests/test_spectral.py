"""Spectra, spectral and zero-crossing parameters of synthetic records with known answers.

The records are built here with NumPy; the Dataset ones have the layout of ``sphjax.run``
(``sphjax._output``: ``eta`` on (``time``, ``gauge``), ``gauge_x`` on ``gauge``).
"""

import numpy as np
import pytest
import xarray as xr

import sphjax
from sphjax._output import VARIABLES, record_coords

A, T, DT, N_PERIODS = 0.05, 1.28, 0.01, 20  # sine: amplitude [m], period [s], step [s]
G = 9.81


def record(eta, dt=DT, t_start=0.0):
    t = t_start + np.arange(len(eta)) * dt
    return xr.DataArray(eta, {"time": ("time", t, {"units": "s"})}, ("time",), attrs={"units": "m"})


def sine(n_samples, t_start=0.0, phase=0.0):
    t = t_start + np.arange(n_samples) * DT
    return record(A * np.sin(2 * np.pi * t / T + phase), t_start=t_start)


def values(ds):
    return {k: float(v) for k, v in ds.data_vars.items()}


@pytest.mark.parametrize("taper", [None, "hann"])
def test_sine_periodogram_on_whole_periods(taper):
    """m0 = a^2/2 (1e-3 relative; boxcar or Hann with its power correction sum w^2), Hm0 =
    2 sqrt(2) a, the peak in the sine's bin, Tm01 = Tm02 = T (1e-3)."""
    da = sine(N_PERIODS * round(T / DT), phase=0.3)  # 20 whole periods
    spec = sphjax.spectrum(da, method="periodogram", taper=taper)
    assert spec.attrs["units"] == "m^2/Hz" and spec.attrs["method"] == "periodogram"
    assert spec.attrs["n_segments"] == 1 and spec.attrs["degrees_of_freedom"] == 2.0
    df = spec.attrs["df"]
    assert df == pytest.approx(1 / (N_PERIODS * T))
    assert float(spec.sum()) * df == pytest.approx(A**2 / 2, rel=1e-3)
    p = values(sphjax.spectral_parameters(spec))
    assert p["m0"] == pytest.approx(A**2 / 2, rel=1e-3)
    assert p["Hm0"] == pytest.approx(2 * np.sqrt(2) * A, rel=1e-3)
    assert abs(1 / p["Tp"] - 1 / T) <= df and abs(1 / p["Tp_parabolic"] - 1 / T) <= df
    assert p["Tm01"] == pytest.approx(T, rel=1e-3)
    assert p["Tm02"] == pytest.approx(T, rel=1e-3)


def test_sine_zero_crossing_waves():
    """A record from T/8 before an up-crossing to T/8 after the 21st holds 20 whole waves:
    H1/3 = Hmax = Hmean = 2a (1e-3: the crest may fall between samples, 1 - cos(pi dt/T)
    = 3e-4 at 128 samples a period), Tz = T (1e-3)."""
    n = round(T / DT)
    da = sine(N_PERIODS * n + 2 * (n // 8) + 1, t_start=-(n // 8) * DT)
    z = values(sphjax.zero_crossing(da))
    assert z["n_waves"] == N_PERIODS
    for key in ("H1_3", "Hmax", "Hmean", "H1_10"):
        assert z[key] == pytest.approx(2 * A, rel=1e-3), key
    assert z["Tz"] == pytest.approx(T, rel=1e-3) and z["T1_3"] == pytest.approx(T, rel=1e-3)
    both = sphjax.spectral_parameters(da, method="periodogram")
    assert int(both["n_waves"]) == N_PERIODS and both["H1_3"].attrs["units"] == "m"
    # The heights are those of sphjax.wave_height(method="zero_crossing").
    assert z["Hmean"] == pytest.approx(sphjax.zero_crossing_height(da.time.values, da.values))


def test_welch_parseval_on_random_noise():
    """The integral of the Welch spectrum (Hann, 50 % overlap) of white noise is its
    variance within 2 %."""
    rng = np.random.default_rng(3)
    da = record(0.02 * rng.standard_normal(2**15) + 0.5, dt=0.1)  # a mean level is removed
    spec = sphjax.spectrum(da)
    assert spec.attrs["method"] == "welch" and spec.attrs["taper"] == "hann"
    assert spec.attrs["n_segments"] == 15
    assert spec.attrs["degrees_of_freedom"] == pytest.approx(15 * 2 / (1 + 2 * (14 / 15) / 36))
    integral = float(spec.sum()) * spec.attrs["df"]
    assert integral == pytest.approx(float(da.var()), rel=0.02)
    assert spec.attrs["variance"] == pytest.approx(float(da.var()))


HS, TP, GAMMA = 0.1, 1.5, 3.3


def jonswap(f, hs=HS, tp=TP, gamma=GAMMA):
    """JONSWAP S(f) [m^2/Hz] (Hasselmann et al. 1973), scaled to 4 sqrt(m0) = hs."""

    def shape(f):
        f = np.asarray(f, float)
        fp = 1 / tp
        sigma = np.where(f <= fp, 0.07, 0.09)
        r = np.exp(-((f - fp) ** 2) / (2 * sigma**2 * fp**2))
        with np.errstate(divide="ignore", over="ignore", invalid="ignore"):
            s = G**2 * (2 * np.pi) ** -4 * f**-5 * np.exp(-1.25 * (fp / f) ** 4) * gamma**r
        return np.where(f > 0, s, 0.0)

    fine = np.linspace(1e-3, F_TOP, 400_001)
    return shape(f) * (hs / 4) ** 2 / np.trapezoid(shape(fine), fine)


F_TOP = 4.0  # [Hz] the synthetic sea's highest component (the tail above holds < 0.1 % of m0)


def jonswap_sea(seed, dt=0.05, n=2**16):
    """Random phases, amplitudes sqrt(2 S(f) df) at f = k df, df = 1 / (n dt): 54.6 min."""
    duration = n * dt
    f = np.arange(1, n // 2) / duration
    f = f[f <= F_TOP]
    rng = np.random.default_rng(seed)
    coef = np.zeros(n // 2 + 1, complex)
    coef[1 : f.size + 1] = np.sqrt(2 * jonswap(f) / duration) * np.exp(
        2j * np.pi * rng.uniform(size=f.size)
    )
    return record(np.fft.irfft(coef * n / 2, n), dt=dt)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_jonswap_sea(seed):
    """Hm0 within 2 % of Hs, Tp within one bin of 1/fp, Tm01 and Tm02 within 3 % of the
    target spectrum's moments (integrated here to F_TOP), the Welch spectrum within 15 % of
    the target on average over the bins of 0.8-1.5 fp. H1/3 within 8 % of Hm0: Rayleigh
    heights give H1/3 = 4.0 sqrt(m0) for a narrow band; the finite bandwidth of a JONSWAP sea
    lowers it a few percent (Goda 2000: H1/3 ~ 0.95 Hm0). Tz within 3 % of Tm02 (Rice)."""
    da = jonswap_sea(seed)
    segment = 64.0  # [s]: 101 segments, df = 1/64 Hz (a third of the peak's width)
    spec = sphjax.spectrum(da, segment=segment)
    df = spec.attrs["df"]
    assert df == pytest.approx(1 / segment) and spec.attrs["n_segments"] == 101
    p = values(sphjax.spectral_parameters(da, segment=segment))
    fine = np.linspace(1e-3, F_TOP, 400_001)
    s = jonswap(fine)
    m0, m1, m2 = (np.trapezoid(fine**k * s, fine) for k in range(3))
    assert 4 * np.sqrt(m0) == pytest.approx(HS, rel=1e-6)
    assert p["Hm0"] == pytest.approx(HS, rel=0.02)
    assert abs(1 / p["Tp"] - 1 / TP) <= df and abs(1 / p["Tp_parabolic"] - 1 / TP) <= df
    assert p["Tm01"] == pytest.approx(m0 / m1, rel=0.03)
    assert p["Tm02"] == pytest.approx(np.sqrt(m0 / m2), rel=0.03)
    f = spec.frequency.values
    band = (f >= 0.8 / TP) & (f <= 1.5 / TP)
    ratio = spec.values[band] / jonswap(f[band])
    assert np.mean(np.abs(ratio - 1)) < 0.15, np.mean(np.abs(ratio - 1))
    assert p["H1_3"] == pytest.approx(p["Hm0"], rel=0.08)
    assert p["Tz"] == pytest.approx(p["Tm02"], rel=0.03)
    # A band: the moments of 0.5-2 fp only.
    inner = sphjax.spectral_parameters(spec, f_min=0.5 / TP, f_max=2 / TP)
    assert inner.attrs["f_min"] >= 0.5 / TP and float(inner["m0"]) < p["m0"]


def run_like_dataset(eta_by_gauge, dt=0.02):
    """A Dataset with the structure of ``sphjax.run``'s (no simulation)."""
    case = sphjax.Case.from_dict(
        {
            "tank": {"length": 8.0, "depth": 0.4, "dp": 0.02},
            "wavemaker": {"period": T, "height": 0.05},
            "gauges": {"x": [0.9, 1.8]},
            "probes": {"points": [[1.0, -0.1]]},
            "run": {"t_end": 40.96, "output_dt": dt},
        }
    )
    times = np.arange(round(case.run.t_end / dt) + 1) * dt
    sizes = {"time": times.size, "gauge": 2, "probe": 1}
    data = {
        name: (dims, np.zeros([sizes[d] for d in dims]), {"units": u, "long_name": ln})
        for name, (dims, u, ln) in VARIABLES.items()
    }
    data["eta"] = (("time", "gauge"), np.stack([fn(times) for fn in eta_by_gauge], 1))
    return xr.Dataset(data, record_coords(case, times), {"configuration": case.to_json()})


def test_spectrum_of_a_run_dataset_picks_the_gauge():
    """On a run's layout, gauge_x selects the gauge (within dp/2), the window the samples."""
    ds = run_like_dataset(
        [lambda t: 0.01 * np.cos(2 * np.pi * t / T), lambda t: A * np.cos(2 * np.pi * t / T)]
    )
    window = (4 * T, 4 * T + 25 * T)  # 25 whole periods of 64 samples (and the last one)
    spec = sphjax.spectrum(ds, 1.8 + 0.004, window=window, method="periodogram")
    assert spec.attrs["gauge_x"] == pytest.approx(1.8) and spec.attrs["window"] == list(window)
    assert spec.frequency.attrs["units"] == "Hz"
    p = sphjax.spectral_parameters(ds, 1.8, window=window)
    assert float(p["Hm0"]) == pytest.approx(2 * np.sqrt(2) * A, rel=0.01)
    assert float(p["Hmax"]) == pytest.approx(2 * A, rel=1e-3)
    assert p.attrs["gauge_x"] == pytest.approx(1.8) and p["Tm01"].attrs["units"] == "s"
    single = ds.eta.isel(gauge=0)  # a one-gauge DataArray keeps its gauge_x coordinate
    assert sphjax.spectrum(single).attrs["gauge_x"] == pytest.approx(0.9)
    path_ok = sphjax.spectrum(ds.eta.sel(gauge=[1]))  # one gauge on a gauge dimension
    assert path_ok.attrs["gauge_x"] == pytest.approx(1.8)


def test_errors_name_the_argument_its_value_and_what_is_allowed():
    ds = run_like_dataset([np.sin, np.cos])
    with pytest.raises(ValueError, match=r"gauge_x = 2.5: not a gauge .*0.9, 1.8"):
        sphjax.spectrum(ds, 2.5)
    with pytest.raises(ValueError, match=r"gauge_x = None: the record has 2 gauges"):
        sphjax.spectral_parameters(ds)
    with pytest.raises(ValueError, match=r"window = \(30, 50\) s: must satisfy 0 <= t0 < t1"):
        sphjax.spectrum(ds, 0.9, window=(30.0, 50.0))
    with pytest.raises(ValueError, match=r"segment = 20 s: .*fit in the window \(5, 15\) s"):
        sphjax.spectrum(ds, 0.9, window=(5.0, 15.0), segment=20.0)
    with pytest.raises(ValueError, match=r"method = 'fft': must be one of 'welch'"):
        sphjax.spectrum(ds, 0.9, method="fft")
    with pytest.raises(ValueError, match=r"taper = 'hamming': must be one of 'hann'"):
        sphjax.spectrum(ds, 0.9, taper="hamming")
    t = np.concatenate([np.arange(100) * 0.02, 2.0 + np.arange(100) * 0.03])
    uneven = xr.DataArray(np.sin(t), {"time": t}, ("time",))
    with pytest.raises(ValueError, match=r"time: a non-uniform time grid.*resample"):
        sphjax.zero_crossing(uneven)
    eta = np.sin(np.arange(1000) * 0.05)
    eta[700:] = np.nan  # a run that blew up at t = 14 s
    with pytest.raises(ValueError, match=r"eta: 300 NaN/inf samples .* first at t = 14 s"):
        sphjax.spectrum(record(eta, dt=0.02))
    assert sphjax.spectrum(record(eta, dt=0.02), window=(0.0, 13.9)).notnull().all()
    spec = sphjax.spectrum(record(eta[:700], dt=0.02))
    with pytest.raises(ValueError, match=r"window = \(1, 2\): applies to a record"):
        sphjax.spectral_parameters(spec, window=(1, 2))
    with pytest.raises(ValueError, match=r"f_min = 30, f_max = 40: the band holds no bin"):
        sphjax.spectral_parameters(spec, f_min=30, f_max=40)


def test_public_and_documented():
    for name in ("spectrum", "spectral_parameters", "zero_crossing"):
        assert name in sphjax.__all__
        doc = getattr(sphjax, name).__doc__
        assert "[m" in doc and "[s]" in doc, name
