"""The damping zone: passive absorption of waves by relaxing the fluid velocity to zero.

In the zone from x0 = ``damping.start`` to x1 = ``damping.end`` (the end wall by default)
every fluid particle's velocity is reduced at the end of each step by

    v <- v exp(-dt sigma s(x)^2),    s = clip((x - x0) / (x1 - x0), 0, 1),

with sigma = ``damping.strength`` [1/s]: a linear relaxation dv/dt = -sigma s^2 v,
integrated exactly over the step. It is DualSPHysics' damping zone (Altomare et al. 2017,
Coastal Eng. 127, 37-54: v <- v (1 - dt redumax s^2), its default redumax = 10 1/s), to
first order in dt, and never reverses a velocity. The quadratic profile rises smoothly from
zero (zero slope at x0), so the zone's front reflects little; over its length the energy
flux is dissipated at rate sigma s^2 (about half the wave energy is kinetic), and a long
enough zone absorbs it before the end wall reflects it (docs/physics.md#damping-zone).

Both velocity components are relaxed; positions and densities are untouched, so a fluid at
rest stays at rest and the hydrostatic pressure is kept. The zone is a smooth function of
the positions and velocities (differentiable, vmappable); its bounds and the per-step rate
dt sigma are static.
"""

from __future__ import annotations

import jax.numpy as jnp

from sphjax._geometry import FLUID


class DampingZone:
    """Velocity relaxation v <- v exp(-rate s(x)^2) of the fluid particles between ``start``
    and ``end`` [m], rate = dt [s] x strength [1/s] per step; an after-step treatment that
    moves no particle (``needs_neighbors`` False)."""

    needs_neighbors = False

    def __init__(self, start: float, end: float, strength: float, dt: float, is_fluid):
        if not end > start:
            raise ValueError(f"DampingZone: start = {start!r} must be < end = {end!r} [m]")
        self.start, self.end, self.strength, self.dt = start, end, strength, dt
        self.inv_length = 1.0 / (end - start)
        self.rate = float(dt) * float(strength)  # per step [-]
        self.is_fluid = jnp.asarray(is_fluid)

    @classmethod
    def from_case(cls, case, layout, dt: float, dtype) -> DampingZone:
        zone = case.damping
        end = zone.resolved_end(case.tank.length)
        return cls(zone.start, end, zone.strength, dt, layout.kind == FLUID)

    def profile(self, x):
        """s(x)^2: 0 before the zone, rising to 1 at its end, 1 beyond."""
        s = jnp.clip((x - self.start) * self.inv_length, 0.0, 1.0)
        return s * s

    def factor(self, pos):
        """The per-step velocity factor (N,) of particles at ``pos`` (1 for the walls)."""
        f = jnp.exp(-self.rate * self.profile(pos[:, 0]))
        return jnp.where(self.is_fluid, f, 1.0)

    def apply(self, step, pos, vel, rho, active, nbrs):
        return pos, vel * self.factor(pos)[:, None], rho, active


__all__ = ["DampingZone"]
