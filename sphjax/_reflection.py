"""Reflection analysis: incident and reflected waves from an array of gauges in a flume.

Linear, long-crested waves over a flat bed: at frequency f the elevation at gauge j is

    eta_j(t) = Re[Z_j exp(i omega t)],   Z_j = A_I exp(-i k D_j) + A_R exp(+i k D_j),

D_j = x_j - x_1 the distance from the first gauge (the reference, where the phases are
given), k from the dispersion relation. A_I travels towards +x (away from the paddle), A_R
back. With two gauges the two equations are solved exactly (Goda & Suzuki 1976, "Estimation
of incident and reflected waves in random wave experiments", Proc. 15th ICCE, 828-845);
with three the least-squares solution over the three (Mansard & Funke 1980, "The
measurement of incident and reflected spectra using a least squares method", Proc. 17th
ICCE, 154-172), which is less sensitive to noise and to the spacing. With more gauges the
same least squares is used.

Validity: the system is singular when every gauge spacing is a multiple of half a wavelength.
Two gauges: Goda & Suzuki's range 0.05 < D/L < 0.45 (D the spacing, L the wavelength). Three
or more: the normalised determinant of the least-squares normal equations
q = 1 - |sum_j exp(2 i k D_j)|^2 / n^2 (0: singular, 1: best), which for two gauges is
sin^2(k D); the array is valid where q > sin^2(0.1 pi) = 0.0955, the margin of Goda & Suzuki's
range for a pair. Mansard & Funke's design rule (x12 = L/10, L/6 < x13 < L/3, x13 not L/5
nor 3L/10) is reported too.

Regular waves: the complex first-harmonic amplitudes Z_j are least-squares fits (cos, sin,
mean) at the wave period over the window. Irregular waves: Z_j(f) are the discrete Fourier
coefficients of the window (mean removed, no taper), the separation is done per bin, and the
spectra S(f) = |A|^2 / (2 df) are integrated over the valid bins of the band. Pure NumPy.
"""

from __future__ import annotations

import json
import math
import warnings

import numpy as np
import xarray as xr

from ._spectral import _record
from ._theory import GRAVITY, group_speed, wavenumber

Q_MIN = math.sin(0.1 * math.pi) ** 2  # Goda & Suzuki's margin: D/L in (0.05, 0.45)
GODA_SUZUKI_RANGE = (0.05, 0.45)  # D / L
CHECKS = ("raise", "warn", "ignore")


def _design_matrix(k, spacing):
    """(..., n_gauges, 2): exp(-i k D_j), exp(+i k D_j)."""
    phase = np.multiply.outer(np.asarray(k, float), np.asarray(spacing, float))
    return np.stack([np.exp(-1j * phase), np.exp(1j * phase)], axis=-1)


def separate(z, k, spacing):
    """(A_I, A_R) [m] at the first gauge from complex amplitudes ``z`` (..., n_gauges) [m] at
    wavenumbers ``k`` (...) [rad/m], gauge distances ``spacing`` (n_gauges,) [m] from the
    first gauge: the exact (two gauges) or least-squares (three or more) solution."""
    m = _design_matrix(k, spacing)  # (..., n, 2)
    # The pseudo-inverse: the least-squares solution, and a finite one where it is singular.
    a = (np.linalg.pinv(m) @ z[..., None])[..., 0]
    return a[..., 0], a[..., 1]


def conditioning(k, spacing):
    """q = 1 - |sum_j exp(2 i k D_j)|^2 / n^2 in [0, 1]: 0 where the separation is singular
    (every spacing a multiple of L/2); sin^2(k D) for two gauges."""
    phase = 2.0 * np.multiply.outer(np.asarray(k, float), np.asarray(spacing, float))
    n = len(spacing)
    return 1.0 - np.abs(np.exp(1j * phase).sum(axis=-1)) ** 2 / n**2


def _valid(k, spacing):
    """(valid, q) per wavenumber: Goda & Suzuki's range for two gauges, q > Q_MIN else."""
    q = conditioning(k, spacing)
    if len(spacing) == 2:
        ratio = np.asarray(k) * abs(spacing[1]) / (2.0 * math.pi)
        lo, hi = GODA_SUZUKI_RANGE
        return (ratio > lo) & (ratio < hi), q
    return q > Q_MIN, q


def _method(n: int) -> str:
    return "goda_suzuki_1976" if n == 2 else "mansard_funke_1980"


def _config(record):
    attrs = record.attrs if isinstance(record, xr.Dataset | xr.DataArray) else {}
    return json.loads(attrs["configuration"]) if "configuration" in attrs else None


def _default_window(config, gauge_x, period, t_last, min_periods):
    """Steady incident and reflected waves at every gauge: after the ramp, the front's travel
    to the far end (the zone's end or the end wall) and back to the first gauge at the group
    speed, and two periods; to the end of the record."""
    wm, tank = config["wavemaker"], config["tank"]
    cg = float(group_speed(period, tank["depth"], config["solver"]["gravity"]))
    far = tank["length"]
    t0 = wm.get("ramp_periods", 0.0) * period + (2.0 * far - min(gauge_x)) / cg + 2.0 * period
    if t_last - t0 < min_periods * period:
        raise ValueError(
            f"window: the reflected waves are steady at the gauges from t0 = {t0:.3g} s (ramp, "
            f"travel to x = {far:g} m and back at cg = {cg:.3g} m/s, two periods), leaving "
            f"{max(t_last - t0, 0.0) / period:.2f} of the {min_periods:g} periods needed "
            f"before the record ends at {t_last:.3g} s: run longer or pass window=(t0, t1)"
        )
    return t0, t_last


def _check(valid: bool, message: str, check: str) -> None:
    if valid or check == "ignore":
        return
    if check == "raise":
        raise ValueError(message + " (pass check='warn' to get the estimate anyway)")
    warnings.warn(message, RuntimeWarning, stacklevel=3)


def reflection(
    record,
    gauge_x,
    *,
    waves: str | None = None,
    period: float | None = None,
    depth: float | None = None,
    gravity: float | None = None,
    window: tuple[float, float] | None = None,
    band: tuple[float, float] | None = None,
    check: str | None = None,
    min_periods: float = 4.0,
) -> xr.Dataset:
    """Incident and reflected waves and the reflection coefficient Kr from 2 or 3 gauges.

    record: a run's Dataset (``eta`` on (``time``, ``gauge``), ``gauge_x``; depth, gravity,
    period and wave type are read from its configuration) or an elevation DataArray on
    (``time``, ``gauge``) with a ``gauge_x`` coordinate [m] (then pass ``depth``, and
    ``period`` for regular waves). gauge_x: the gauges' positions [m], 2 (Goda & Suzuki 1976)
    or 3 (Mansard & Funke 1980; more are accepted), the first being the reference of the
    phases; each must be a gauge of the record (within dp/2 for a run).
    waves: "regular" (default for a run of regular waves, or when ``period`` is given) or
    "irregular" (the others). period [s]: the regular wave's (default the wavemaker's).
    depth [m], gravity [m/s^2]: default the run's (gravity 9.81 otherwise). window (t0, t1)
    [s]: default, for a run of regular waves, from when the waves reflected at the far end
    are steady at the gauges to the record's end; the whole record otherwise. band (f0, f1)
    [Hz], irregular waves: default the bins holding at least 5 % of the peak of the gauges'
    mean periodogram. check: what an invalid spacing does, "raise" (regular default),
    "warn" (irregular default: invalid bins are dropped from the band) or "ignore".
    min_periods: the least window for regular waves [periods].

    Returns an ``xarray.Dataset`` with units. Regular: ``height_incident``,
    ``height_reflected`` [m] (H = 2 |A|), ``kr`` [-], ``phase_incident``,
    ``phase_reflected`` [rad] (eta_I(x_1, t) = H_I / 2 cos(omega t + phase_I)),
    ``spacing_over_wavelength`` on ``pair`` and ``residual`` [m] (rms misfit of the gauges'
    amplitudes, 0 for two gauges). Irregular, on ``frequency`` [Hz]: ``spectrum_incident``,
    ``spectrum_reflected`` [m^2/Hz], ``kr_frequency`` [-], ``valid``; and ``hm0_incident``,
    ``hm0_reflected`` [m] (4 sqrt(m0) over the valid band) and ``kr`` = sqrt(m0_R / m0_I).
    Attributes: method, gauge_x, window, valid (the spacing check), conditioning (q, see the
    module), the validity rule, and for three gauges Mansard & Funke's design rule.
    """
    gauge_x = [float(x) for x in gauge_x]
    if len(gauge_x) < 2:
        raise ValueError(f"gauge_x = {gauge_x}: at least 2 gauges are needed (2 or 3)")
    if len(set(gauge_x)) != len(gauge_x):
        raise ValueError(f"gauge_x = {gauge_x}: the gauges must be at distinct positions")
    config = _config(record)
    if config is not None:
        depth = config["tank"]["depth"] if depth is None else depth
        gravity = config["solver"]["gravity"] if gravity is None else gravity
        if waves is None:
            waves = config["wavemaker"].get("waves", "regular")
            waves = "regular" if waves == "regular" else "irregular"
        if period is None and waves == "regular":
            period = config["wavemaker"]["period"]
    gravity = GRAVITY if gravity is None else gravity
    if depth is None:
        raise ValueError("depth = None: the record has no configuration; pass depth=... [m]")
    if waves is None:
        waves = "regular" if period is not None else "irregular"
    if waves not in ("regular", "irregular"):
        raise ValueError(f"waves = {waves!r}: must be 'regular' or 'irregular'")
    check = ("raise" if waves == "regular" else "warn") if check is None else check
    if check not in CHECKS:
        raise ValueError(f"check = {check!r}: must be one of {', '.join(map(repr, CHECKS))}")
    if waves == "regular":
        if period is None:
            raise ValueError("period = None: pass the regular wave's period=... [s]")
        if window is None and config is not None:
            t_last = float(np.asarray(record["time"].values)[-1])
            window = _default_window(config, gauge_x, period, t_last, min_periods)
    records = [_record(record, x, window) for x in gauge_x]
    t, _, _, win = records[0]
    eta = np.stack([r[1] for r in records])  # (n, T)
    spacing = np.asarray([r[2] for r in records]) - records[0][2]
    attrs = {
        "method": _method(len(gauge_x)),
        "gauge_x": [float(r[2]) for r in records],
        "window": [float(w) for w in win],
        "depth": float(depth),
        "gravity": float(gravity),
    }
    if waves == "regular":
        return _regular(t, eta, spacing, period, depth, gravity, attrs, check, min_periods)
    return _irregular(t, eta, spacing, depth, gravity, attrs, check, band)


def _pairs(spacing):
    n = len(spacing)
    return [(i, j) for i in range(n) for j in range(i + 1, n)]


def _rule_text(n: int) -> str:
    if n == 2:
        return "Goda & Suzuki (1976): 0.05 < D/L < 0.45"
    return f"least-squares conditioning q = 1 - |sum exp(2ikD)|^2/n^2 > {Q_MIN:.4f}"


def _regular(t, eta, spacing, period, depth, gravity, attrs, check, min_periods):
    span = t[-1] - t[0]
    if span < min_periods * period:
        raise ValueError(
            f"window = ({t[0]:.6g}, {t[-1]:.6g}) s holds {span / period:.2f} periods; at least "
            f"{min_periods:g} are needed (run longer or pass a longer window)"
        )
    omega = 2.0 * math.pi / period
    basis = np.stack([np.cos(omega * t), np.sin(omega * t), np.ones_like(t)], axis=1)
    coef, *_ = np.linalg.lstsq(basis, eta.T, rcond=None)  # (3, n)
    z = coef[0] - 1j * coef[1]  # eta = Re(z exp(i omega t))
    k = float(wavenumber(period, depth, gravity))
    length = 2.0 * math.pi / k
    valid, q = _valid(np.asarray(k), spacing)
    valid, q = bool(valid), float(q)
    pairs = _pairs(spacing)
    ratios = np.array([abs(spacing[j] - spacing[i]) / length for i, j in pairs])
    message = (
        f"gauge spacings D/L = {', '.join(f'{r:.3f}' for r in ratios)} (L = {length:.4g} m at "
        f"T = {period:g} s, depth {depth:g} m) are outside the valid range of "
        f"{_rule_text(len(spacing))} (q = {q:.3f}): the separation is ill-conditioned; "
        "avoid spacings near multiples of half a wavelength"
    )
    _check(valid, message, check)
    a_i, a_r = separate(z, k, spacing)
    residual = z - (_design_matrix(k, spacing) @ np.array([a_i, a_r]))
    h_i, h_r = 2.0 * abs(a_i), 2.0 * abs(a_r)
    attrs.update(_validity_attrs(valid, q, len(spacing), ratios, length))
    attrs.update({"waves": "regular", "period": float(period), "wavelength": length})
    pair_labels = [f"{i + 1}-{j + 1}" for i, j in pairs]
    data = {
        "height_incident": ((), h_i, {"units": "m", "long_name": "incident wave height"}),
        "height_reflected": ((), h_r, {"units": "m", "long_name": "reflected wave height"}),
        "kr": ((), h_r / h_i if h_i > 0 else np.nan, {"units": "1", "long_name": "Kr"}),
        "phase_incident": (
            (),
            float(np.angle(a_i)),
            {"units": "rad", "long_name": "incident wave phase at the first gauge"},
        ),
        "phase_reflected": (
            (),
            float(np.angle(a_r)),
            {"units": "rad", "long_name": "reflected wave phase at the first gauge"},
        ),
        "residual": (
            (),
            float(np.sqrt(np.mean(np.abs(residual) ** 2))),
            {"units": "m", "long_name": "rms misfit of the gauges' first-harmonic amplitudes"},
        ),
        "spacing_over_wavelength": (
            ("pair",),
            ratios,
            {"units": "1", "long_name": "gauge spacing over the wavelength D/L"},
        ),
    }
    return xr.Dataset(data, coords={"pair": ("pair", pair_labels)}, attrs=attrs)


def _validity_attrs(valid, q, n, ratios, length) -> dict:
    out = {
        "valid": int(bool(valid)),
        "conditioning": float(q),
        "validity_rule": _rule_text(n),
    }
    if n == 3:
        x12, x13 = ratios[0], ratios[1]
        design = (
            abs(x12 - 0.1) < 0.05
            and 1.0 / 6.0 < x13 < 1.0 / 3.0
            and abs(x13 - 0.2) > 0.01
            and abs(x13 - 0.3) > 0.01
        )
        out["mansard_funke_design"] = int(design)
        out["mansard_funke_rule"] = "x12 ~ L/10, L/6 < x13 < L/3, x13 != L/5, 3L/10"
    return out


def _irregular(t, eta, spacing, depth, gravity, attrs, check, band):
    n_t = eta.shape[1]
    dt = (t[-1] - t[0]) / (n_t - 1)
    y = eta - eta.mean(axis=1, keepdims=True)
    z = 2.0 * np.fft.rfft(y, axis=1).T / n_t  # (F, n): one-sided complex amplitudes
    # numpy's rfft has exp(-i omega t): cos(omega t + p) -> exp(i p) n / 2, as Z above.
    freq = np.fft.rfftfreq(n_t, dt)
    df = freq[1] - freq[0]
    power = np.mean(np.abs(z) ** 2, axis=1)
    if band is None:
        inside = power >= 0.05 * power[1:].max()
        inside[0] = False
        band = (float(freq[inside].min()), float(freq[inside].max()))
    f0, f1 = (float(b) for b in band)
    if not 0.0 < f0 < f1:
        raise ValueError(f"band = ({f0:g}, {f1:g}) Hz: must satisfy 0 < f0 < f1")
    sel = (freq >= f0 - 1e-9 * df) & (freq <= f1 + 1e-9 * df)
    if not sel.any():
        raise ValueError(f"band = ({f0:g}, {f1:g}) Hz holds no frequency bin (df = {df:.4g} Hz)")
    freq, z = freq[sel], z[sel]
    k = np.asarray(wavenumber(1.0 / freq, depth, gravity), float)
    a_i, a_r = separate(z, k, spacing)
    valid, q = _valid(k, spacing)
    if not valid.any():
        raise ValueError(
            f"band = ({f0:g}, {f1:g}) Hz: no frequency satisfies {_rule_text(len(spacing))} "
            f"with gauges at D = {list(np.round(spacing, 6))} m from the first"
        )
    share = 1.0 - valid.mean()
    if share > 0:
        message = (
            f"{share:.0%} of the band's bins ({f0:g}-{f1:g} Hz) fail "
            f"{_rule_text(len(spacing))} and are left out of Hm0 and Kr"
        )
        _check(False, message, check)
    s_i, s_r = np.abs(a_i) ** 2 / (2.0 * df), np.abs(a_r) ** 2 / (2.0 * df)
    m0_i, m0_r = np.sum(s_i[valid]) * df, np.sum(s_r[valid]) * df
    with np.errstate(divide="ignore", invalid="ignore"):
        kr_f = np.abs(a_r) / np.abs(a_i)
    attrs.update(
        {
            "waves": "irregular",
            "band": [f0, f1],
            "df": float(df),
            "valid": float(valid.mean()),
            "conditioning_min": float(q.min()),
            "validity_rule": _rule_text(len(spacing)),
        }
    )
    hz = {"units": "m^2/Hz"}
    coords = {"frequency": ("frequency", freq, {"units": "Hz", "long_name": "frequency"})}
    data = {
        "spectrum_incident": ("frequency", s_i, {**hz, "long_name": "incident spectrum"}),
        "spectrum_reflected": ("frequency", s_r, {**hz, "long_name": "reflected spectrum"}),
        "kr_frequency": ("frequency", kr_f, {"units": "1", "long_name": "Kr per frequency"}),
        "valid": ("frequency", valid, {"long_name": "the spacing is valid at this frequency"}),
        "conditioning": ("frequency", q, {"units": "1", "long_name": "q, see sphjax._reflection"}),
        "hm0_incident": ((), 4.0 * math.sqrt(m0_i), {"units": "m", "long_name": "incident Hm0"}),
        "hm0_reflected": ((), 4.0 * math.sqrt(m0_r), {"units": "m", "long_name": "reflected Hm0"}),
        "kr": ((), math.sqrt(m0_r / m0_i), {"units": "1", "long_name": "Kr = sqrt(m0R / m0I)"}),
    }
    return xr.Dataset(data, coords=coords, attrs=attrs)


__all__ = ["conditioning", "reflection", "separate"]
