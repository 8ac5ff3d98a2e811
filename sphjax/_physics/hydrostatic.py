"""The hydrostatic density profile that the density diffusion leaves alone
(Fourtakas et al. 2019)."""

from __future__ import annotations

import jax.numpy as jnp

from .constants import SPHConstants


def make_hydrostatic_density(const: SPHConstants):
    """Function z [m] -> hydrostatic density [kg/m^3] of the Tait fluid at elevation z, for
    the hydrostatic part of the density diffusion (Fourtakas et al. 2019).

    Only differences rho_h(z_b) - rho_h(z_a) between pair partners enter, so the profile
    continues above the still-water level z = 0 (below rho0 there): water in a crest, in
    run-up or in splash gets the same correction as below it. Fourtakas' pair form,
    rho0 ((1 + rho0 g (z_a - z_b) / B)^(1/gamma) - 1), is the same to first order in
    rho0 g dz / B (~1e-4 per smoothing length). The Tait base is kept above 1/2, which only
    binds more than 0.07 c0^2 / g above still water, far outside any flume.
    """

    def rho_h(z):
        base = 1.0 + const.rho0 * const.gravity * (-z) / const.b
        return const.rho0 * jnp.maximum(base, 0.5) ** (1.0 / const.gamma)

    return rho_h


__all__ = ["make_hydrostatic_density"]
