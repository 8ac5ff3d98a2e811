"""After-step treatments of the flume model and its health check.

A treatment is an object with ``needs_neighbors`` (bool) and
``apply(step, pos, vel, rho, active, nbrs) -> (pos, vel, rho, active)``, run by
``FlumeModel.finish`` at the end of every step, after the boundary kinematics are imposed
and before the rates are cached. Those with ``needs_neighbors`` run after the neighbour list
is updated and must not move particles (the list would no longer fit them); the others run
before it and may. The case's zones (``sphjax._zones``: the damping zone) come last, as
more objects in the tuple.
"""

from __future__ import annotations

import jax
import jax.numpy as jnp

from ._geometry import FLUID
from ._physics import shepard_filter
from ._state import DENSITY, ESCAPED, NAN, OK


class EscapeParking:
    """Fluid particles outside the domain [domain_lo, domain_hi] go to the graveyard,
    inactive, at rest, with their initial density (``sphjax._geometry.Layout.graveyard``)."""

    needs_neighbors = False

    def __init__(self, layout, dtype):
        position0 = jnp.asarray(layout.position, dtype)
        self.graveyard = (
            jnp.zeros_like(position0).at[: layout.n_fluid].set(jnp.asarray(layout.graveyard, dtype))
        )
        self.density0 = jnp.asarray(layout.density, dtype)
        self.lo = jnp.asarray(layout.domain_lo, dtype)
        self.hi = jnp.asarray(layout.domain_hi, dtype)
        self.is_fluid = jnp.asarray(layout.kind == FLUID)

    def apply(self, step, pos, vel, rho, active, nbrs):
        inside = jnp.all((pos >= self.lo) & (pos <= self.hi), axis=1)
        active = active & (inside | ~self.is_fluid)
        pos = jnp.where(active[:, None], pos, self.graveyard)
        vel = jnp.where(active[:, None], vel, 0.0)
        rho = jnp.where(active, rho, self.density0)
        return pos, vel, rho, active


class ShepardFilter:
    """The Shepard density filter every ``const.shepard_every`` steps (SPHysics; Colagrossi &
    Landrini 2003), over the neighbours the model's pair sums see."""

    needs_neighbors = True

    def __init__(self, model):
        self.model = model

    def apply(self, step, pos, vel, rho, active, nbrs):
        m, const = self.model, self.model.const
        rho = jax.lax.cond(
            step % const.shepard_every == 0,
            lambda r: shepard_filter(
                pos, r, nbrs.idx, m.sums_active(active), m.mass, m.is_fluid, const, m.execution
            ),
            lambda r: r,
            rho,
        )
        return pos, vel, rho, active


def default_treatments(model) -> tuple:
    """Escape parking, then the Shepard filter when ``const.shepard_every`` > 0, then the
    model's zones (``model.zones``, ``sphjax._zones``; none without a zone section)."""
    treatments = [EscapeParking(model.layout, model.dtype)]
    if model.const.shepard_every > 0:
        treatments.append(ShepardFilter(model))
    treatments.extend(getattr(model, "zones", ()))
    return tuple(treatments)


class Health:
    """The run's health check: (status, fail_step) with the first failure kept.

    max_density_deviation: largest |rho/rho0 - 1| of an active fluid particle [-];
    max_escaped_fraction: fraction of the ``n_fluid`` fluid particles allowed to leave the
    domain [-]; rho0 [kg/m^3].
    """

    def __init__(self, layout, rho0: float, max_density_deviation: float = 0.3,
                 max_escaped_fraction: float = 0.01):  # fmt: skip
        self.rho0, self.max_dev = rho0, max_density_deviation
        self.max_escaped = int(max_escaped_fraction * layout.n_fluid)
        self.is_fluid = jnp.asarray(layout.kind == FLUID)

    def check(self, state, step, pos, vel, rho, active):
        finite = (
            jnp.all(jnp.isfinite(pos)) & jnp.all(jnp.isfinite(vel)) & jnp.all(jnp.isfinite(rho))
        )
        fluid = active & self.is_fluid
        dev = jnp.max(jnp.where(fluid, jnp.abs(rho / self.rho0 - 1.0), 0.0))
        escaped = jnp.sum(self.is_fluid & ~active)
        code = jnp.where(escaped > self.max_escaped, ESCAPED, OK)
        code = jnp.where(~finite, NAN, jnp.where(dev > self.max_dev, DENSITY, code))
        first = (state.status == OK) & (code != OK)
        status = jnp.where(first, code, state.status).astype(jnp.int32)
        fail_step = jnp.where(first, step, state.fail_step).astype(jnp.int32)
        return status, fail_step


__all__ = ["EscapeParking", "Health", "ShepardFilter", "default_treatments"]
