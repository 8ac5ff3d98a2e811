"""The Tait equation of state of weakly-compressible SPH (Monaghan 1994, Crespo et al. 2007).

P = B ((rho / rho0)^gamma - 1) with B = c0^2 rho0 / gamma: pressure [Pa], the local speed of
sound [m/s] and the elastic energy per unit mass [J/kg] of a density [kg/m^3].
"""

from __future__ import annotations

import jax.numpy as jnp

from .constants import SPHConstants


def pressure(density, const: SPHConstants):
    """Tait equation of state P = B ((rho/rho0)^gamma - 1) [Pa]."""
    gamma = int(const.gamma) if float(const.gamma).is_integer() else const.gamma
    return const.b * ((density / const.rho0) ** gamma - 1.0)


def specific_elastic_energy(density, const: SPHConstants):
    """Elastic energy per unit mass e(rho) = int_rho0^rho p(s) / s^2 ds [J/kg] of the Tait
    equation, written so that float32 keeps its precision near rho0:
    (B / rho0) ((x^(gamma-1) - 1) / (gamma - 1) + 1 / x - 1), x = rho / rho0; about
    c0^2 (x - 1)^2 / 2 near rho0."""
    gamma, x1 = const.gamma, density / const.rho0 - 1.0
    if gamma == 1.0:
        power_term = jnp.log1p(x1)
    else:
        power_term = jnp.expm1((gamma - 1.0) * jnp.log1p(x1)) / (gamma - 1.0)
    return const.b / const.rho0 * (power_term - x1 / (1.0 + x1))


def sound_speed(density, const: SPHConstants):
    """Local speed of sound c = c0 (rho/rho0)^((gamma-1)/2) [m/s]."""
    exponent = 0.5 * (const.gamma - 1.0)
    if float(exponent).is_integer():  # gamma = 7: a cube, not a general power
        exponent = int(exponent)
    return const.c0 * (density / const.rho0) ** exponent


__all__ = ["pressure", "sound_speed", "specific_elastic_energy"]
