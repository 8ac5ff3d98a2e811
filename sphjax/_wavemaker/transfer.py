"""Transfer functions of paddles: far-field wave height H over the full stroke S [-].

Linear wavemaker theory (Biesel 1951; Dean & Dalrymple 1991, ch. 6): a paddle whose
horizontal displacement amplitude is (S/2) f(s) over the depth (s = z + d, the height above
the bed) makes a progressive wave of height

    H/S = 4 k sinh(kd) Int_0^d f(s) cosh(k s) ds / (sinh(2kd) + 2kd),

k from the dispersion relation omega^2 = g k tanh(kd). S is the full stroke where f = 1, at
the still-water level for both paddles here:

- piston, f = 1: H/S = 2 sinh^2(kd) / (sinh(kd) cosh(kd) + kd) (``piston_transfer``);
- flap hinged at l above the bed, f = max(s - l, 0) / (d - l) (``flap_transfer``):
  H/S = 4 sinh(kd) [k(d - l) sinh(kd) - cosh(kd) + cosh(kl)] / (k (d - l) (sinh(2kd) + 2kd)).

Limits: shallow water, piston kd, flap k(d - l)/2 (kd/2 on the bed); deep water, both 2 (the
flap as 2 (1 - 1/(k(d - l)))); a hinge far below the bed (l -> -inf) gives the piston.
``sphjax._wavemaker.paddle`` calls these through each paddle's ``height_per_stroke``.
"""

from __future__ import annotations

import numpy as np

from .._theory import GRAVITY, biesel_piston, wavenumber

# Beyond kd = 300 the piston's H/S is 2 to 1e-200 (and its sinh^2 would overflow at 355).
_KD_MAX = 300.0


def relative_depth(frequency, depth, g: float = GRAVITY):
    """kd [-] of waves of ``frequency`` [Hz] (> 0) in ``depth`` d [m] (NumPy in, NumPy out)."""
    frequency = np.asarray(frequency, float)
    return np.asarray(wavenumber(1.0 / frequency, depth, g)) * depth


def piston_transfer(kd):
    """Piston H/S [-] at relative depth kd [-] (Biesel 1951, ``sphjax.biesel_piston``):
    kd in shallow water, 2 in deep water. NumPy arrays, any shape; kd > 0."""
    return biesel_piston(np.minimum(np.asarray(kd, float), _KD_MAX))


def flap_transfer(kd, hinge_fraction=0.0):
    """Flap H/S [-] at relative depth kd [-], hinged at l = ``hinge_fraction`` d above the bed.

    The plate turns about the hinge, so its displacement grows linearly from zero at the hinge
    to S/2 at the still-water level (S, the full stroke there); below a hinge above the bed
    (0 < l < d) the wall is fixed. hinge_fraction < 0 is a hinge under the bed (the plate
    reaching down to the bed), which tends to the piston as l -> -inf. Shallow water:
    k(d - l)/2; deep water: 2 (1 - 1/(k (d - l))). NumPy arrays, broadcast; kd > 0,
    hinge_fraction < 1.

    Evaluated as 2 tanh(kd) [k(d - l) - 1/tanh(kd) + cosh(kl')/sinh(kd)] / (k(d - l)
    (1 + 2kd/sinh(2kd))), l' = max(l, 0), with the ratios of hyperbolic functions in
    exponentials, so that it stays finite in deep water.
    """
    kd = np.asarray(kd, float)
    fraction = np.asarray(hinge_fraction, float)
    lever = kd * (1.0 - fraction)  # k (d - l)
    kl = kd * np.maximum(fraction, 0.0)  # the plate covers the bed to l for a hinge under it
    one_minus = -np.expm1(-2.0 * kd)  # 1 - exp(-2 kd)
    ratio = (np.exp(kl - kd) + np.exp(-kl - kd)) / one_minus  # cosh(kl) / sinh(kd)
    b = 4.0 * kd * np.exp(-2.0 * kd) / (-np.expm1(-4.0 * kd))  # 2 kd / sinh(2 kd)
    t = np.tanh(kd)
    return 2.0 * t * (lever - 1.0 / t + ratio) / (lever * (1.0 + b))
