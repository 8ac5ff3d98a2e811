"""Wave components: the linear elevation of a sum of harmonic paddle components, the frequency
grid they sit on, and the piston's transfer function as a callable of the frequency.

Sign and phase convention (the one of ``sphjax.piston_elevation``, linear wavemaker theory,
Biesel 1951): a paddle component x_p = p sin(sigma t + phi) makes, far from the paddle, the
progressive wave

    eta(x, t) = a cos(sigma t + phi - k x),    a = (H/S)(f) p,

in phase with the paddle *velocity* (a quarter period ahead of the displacement), with
H/S the transfer function (wave height over full stroke), sigma = 2 pi f and k from the
dispersion relation sigma^2 = g k tanh(k d). So a ``Harmonics`` paddle signal and the
elevation it makes share their phases phi; only the amplitudes differ, by H/S.
"""

from __future__ import annotations

import math

import numpy as np

from .._theory import GRAVITY, biesel_piston, wavenumber


def piston_transfer(depth: float, g: float = GRAVITY):
    """The piston's transfer function H/S [-] (Biesel 1951) as a callable of the frequency
    f [Hz] (NumPy), for still-water depth ``depth`` [m]: H/S = 2 sinh^2(kd) / (sinh(kd)
    cosh(kd) + kd), k from the dispersion relation. kd is clipped at 20 (deep water, where
    H/S = 2 to 1e-17), so that sinh does not overflow at high frequencies."""

    def transfer(f):
        f = np.asarray(f, float)
        kd = np.minimum(wavenumber(1.0 / f, float(depth), g) * depth, 20.0)
        return biesel_piston(kd)

    return transfer


def frequency_grid(f_min: float, f_max: float, n_components: int):
    """Bin midpoints f_i = f_min + (i + 1/2) df [Hz] of ``n_components`` equal bins of width
    df = (f_max - f_min) / n_components [Hz] over the band [f_min, f_max]; returns (f, df).

    On this grid a sum of components repeats, up to one phase common to all of them, after
    1/df [s]: a record is free of repetition over a duration t_end when df <= 1/t_end."""
    if not (0.0 < f_min < f_max and math.isfinite(f_max)):
        raise ValueError(f"band [{f_min!r}, {f_max!r}] Hz: need 0 < f_min < f_max < inf")
    if int(n_components) != n_components or n_components < 1:
        raise ValueError(f"n_components = {n_components!r}: must be an integer >= 1")
    df = (f_max - f_min) / int(n_components)
    return f_min + (np.arange(int(n_components)) + 0.5) * df, df


def components_for_duration(f_min: float, f_max: float, duration: float) -> int:
    """The fewest components of ``frequency_grid`` whose record does not repeat within
    ``duration`` [s]: ceil((f_max - f_min) duration), so that df <= 1/duration."""
    if not duration > 0:
        raise ValueError(f"duration = {duration!r}: must be > 0 [s]")
    return max(1, math.ceil((f_max - f_min) * duration * (1.0 - 1e-12)))


def linear_elevation_of_components(amplitudes_eta, frequencies, phases, depth, x, t, g=GRAVITY):
    """Linear free-surface elevation eta [m] of a sum of progressive components:

        eta(x, t) = sum_i a_i cos(sigma_i t + phi_i - k_i x),  sigma_i^2 = g k_i tanh(k_i d)

    amplitudes_eta: elevation amplitudes a_i, shape (K,) [m]; frequencies: angular frequencies
    sigma_i, (K,) [rad/s] (as ``Harmonics.frequency``); phases: phi_i, (K,) [rad], the paddle
    signal's own phases (module docstring: the elevation shares them); depth: still-water
    depth d [m]; x: distances from the paddle's rest position [m], scalar or (G,); t: times
    [s], scalar or (M,). Returns shape t.shape + x.shape (NumPy). The paddle's ramp, the
    evanescent modes near the paddle and reflections are left out: this is the steady linear
    far field (cf. ``sphjax.piston_elevation`` for the ramped regular wave).
    """
    a = np.atleast_1d(np.asarray(amplitudes_eta, float))
    sigma = np.atleast_1d(np.asarray(frequencies, float))
    phi = np.atleast_1d(np.asarray(phases, float))
    a, sigma, phi = np.broadcast_arrays(a, sigma, phi)
    if a.ndim != 1:
        raise ValueError(f"components: shape {a.shape}, expected (K,)")
    x, t = np.asarray(x, float), np.asarray(t, float)
    k = wavenumber(2.0 * math.pi / sigma, float(depth), g)
    tt = t.reshape(t.shape + (1,) * x.ndim)
    eta = np.zeros(t.shape + x.shape)
    for ai, si, pi, ki in zip(a, sigma, phi, k, strict=True):  # memory O(M G), not O(M G K)
        eta += ai * np.cos(si * tt + pi - ki * x)
    return eta
